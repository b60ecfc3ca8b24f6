//! The fence's reach (issue 21): releases followed to their landings, by
//! hand-derived geometry, and the planner's plans against the simulator on
//! the machine they were made for.

mod common;

use common::{catch, radius};

use std::f64::consts::PI;
use std::path::Path;

use onejoc::machine::{Machine, Pivot};
use onejoc::mechanics::PushFunction;
use onejoc::mechanics::tilt::Stop;
use onejoc::part::samples::jittered_ngon;
use onejoc::part::{Part, load_part};
use onejoc::plan::reach::{Fence, Miss, landing};
use onejoc::plan::replay::{BreakReason, Verdict, replay_plan};
use onejoc::plan::{PlanOptions, PlanOutcome, plan_auto};
use onejoc::sim::Program;
use onejoc::sim::trials::{Noise, trials};

fn square(side: f64) -> (Part, PushFunction) {
    let h = side / 2.0;
    let part = Part::new("sq", &[[-h, -h], [h, -h], [h, h], [-h, h]], None).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    (part, pf)
}

/// The stable edge of `pf` at orientation `deg`.
fn edge_at(pf: &PushFunction, deg: f64) -> usize {
    pf.stable
        .iter()
        .position(|s| onejoc::angle::circ_dist(s.angle, deg.to_radians()) < 1e-9)
        .unwrap()
}

#[test]
fn a_square_pushed_a_little_lands_where_the_fence_left_it() {
    // A 20 mm square (half side 10) on a 200 mm fixed-pivot fence, against
    // the right stop: its center is at x = 100 - 10 = 90, 10 above the
    // fence. Pushed 10° CCW about the fence's middle it is at
    // (90 cos 10° - 10 sin 10°, ...); the fence turns back faster than the
    // belt brings it down (90 mm x 30°/s = 47 mm/s against 20 mm/s), so it
    // drifts straight down and lands there. Its relative orientation is
    // 10° off an edge, so through its catch it turns back to flush: its
    // extent along the fence is the larger of the corner's reach at 10°
    // (10 (cos 10° + sin 10°)) and the flush 10.
    let (_, pf) = square(20.0);
    let m = Machine::default();
    let fence = Fence::new(&m, 200.0);
    let j = edge_at(&pf, 270.0);
    let x = fence.at_stop(&pf, j, Stop::Right);
    assert!((x - 90.0).abs() < 1e-9, "{x}");
    let a = 10f64.to_radians();
    let l = landing(&pf, &fence, j, x, a);
    let cx = 90.0 * a.cos() - 10.0 * a.sin();
    assert!((l.x - cx).abs() < 1e-9, "{} vs {cx}", l.x);
    let reach = 10.0 * (a.cos() + a.sin());
    assert!((l.extent.1 - (cx + reach)).abs() < 1e-9, "{:?}", l.extent);
    assert!((l.margin - (100.0 - cx - reach)).abs() < 1e-9);
    assert_eq!(l.end, Stop::Right);
    assert_eq!(l.miss, None);
}

#[test]
fn a_half_turn_on_a_fixed_pivot_leaves_the_part_under_the_fence_or_strikes_it() {
    // Turned 180° about its middle the fence is upside down and the part
    // hangs under it at the other end; turning back, the fence's other
    // half sweeps the lower half-disk the part drifts into. On a fast belt
    // the part is out of that disk before the fence comes round (under the
    // fence at 0°: lost); on a slow one the fence meets it.
    let (_, pf) = square(20.0);
    let j = edge_at(&pf, 270.0);
    let fast = Fence::new(
        &Machine {
            belt_speed: 200.0,
            ..Machine::default()
        },
        200.0,
    );
    let slow = Fence::new(
        &Machine {
            belt_speed: 1.0,
            ..Machine::default()
        },
        200.0,
    );
    let a = PI - 0.01;
    let f = landing(&pf, &fast, j, fast.at_stop(&pf, j, Stop::Right), a);
    assert_eq!(f.miss, Some(Miss::Under), "{f:?}");
    let s = landing(&pf, &slow, j, slow.at_stop(&pf, j, Stop::Right), a);
    assert!(matches!(s.miss, Some(Miss::Met { .. })), "{s:?}");
}

/// The slow reference: the part in the fence's frame at the stop built
/// from its raw outline, carried by the fence to `alpha`, then moved down
/// the belt while the fence turns back, on a time grid 20 times finer than
/// the fast one; a crossing is a stretch of the fence segment inside the
/// polygon (clipped, Cyrus-Beck), and the catch's sweep comes from a
/// numerical descent of the radius function.
struct Slow {
    /// The first crossing: fence angle, and whether the part was wholly
    /// on the fence's face side just before.
    crossing: Option<(f64, bool)>,
    /// Wholly on the belt side of the fence at 0°, within its length.
    under: bool,
    /// The center's landing x and the extent through the catch.
    x: f64,
    extent: (f64, f64),
}

fn slow(part: &Part, pf: &PushFunction, fence: &Fence, j: usize, alpha: f64) -> Slow {
    use nalgebra::{Point2, Rotation2, Vector2};
    let verts: Vec<[f64; 2]> = part.outline.iter().map(|p| [p.x, p.y]).collect();
    let c = [part.center.x, part.center.y];
    let hull = &pf.hull;
    let s = pf.stable[j].angle;
    let stop = if alpha >= 0.0 {
        Stop::Right
    } else {
        Stop::Left
    };
    // Resting on the edge at 0°: normal down; against the stop.
    let rot = Rotation2::new(-std::f64::consts::FRAC_PI_2 - s);
    let q: Vec<Vector2<f64>> = hull.iter().map(|p| rot * (p - part.center)).collect();
    let miny = q.iter().map(|v| v.y).fold(f64::INFINITY, f64::min);
    let half = fence.length / 2.0;
    let shift = match stop {
        Stop::Right => half - q.iter().map(|v| v.x).fold(f64::NEG_INFINITY, f64::max),
        Stop::Left => -half - q.iter().map(|v| v.x).fold(f64::INFINITY, f64::min),
    };
    let at = |a: f64, v: &Vector2<f64>| fence.pivot.fence_point(a, v.x + shift, v.y - miny);
    let world: Vec<Point2<f64>> = q.iter().map(|v| at(alpha, v)).collect();
    let center = at(alpha, &Vector2::new(0.0, 0.0));
    let r = part.max_radius();
    let tp = alpha.abs() / fence.push_speed;
    let n = 20
        * ((alpha.abs() / 0.25f64.to_radians()).max(fence.belt_speed * tp / (0.005 * r))).ceil()
            as usize;
    let mut crossing = None;
    let mut above = true;
    let mut under = false;
    for k in 1..=n.max(1) {
        let t = tp * k as f64 / n.max(1) as f64;
        let a = if k == n.max(1) {
            0.0
        } else {
            alpha - alpha.signum() * fence.push_speed * t
        };
        let pts: Vec<Point2<f64>> = world
            .iter()
            .map(|p| p - Vector2::new(0.0, fence.belt_speed * t))
            .collect();
        let (e0, e1) = (
            fence.pivot.fence_point(a, -half, 0.0),
            fence.pivot.fence_point(a, half, 0.0),
        );
        // Cyrus-Beck clip of e0..e1 by the CCW convex polygon.
        let d = e1 - e0;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let m = pts.len();
        for i in 0..m {
            let (p0, p1) = (pts[i], pts[(i + 1) % m]);
            let edge = p1 - p0;
            let nrm = Vector2::new(edge.y, -edge.x); // outward for CCW
            let num = nrm.dot(&(p0 - e0));
            let den = nrm.dot(&d);
            if den.abs() < 1e-15 {
                if num < 0.0 {
                    t1 = -1.0;
                }
            } else if den > 0.0 {
                t1 = t1.min(num / den);
            } else {
                t0 = t0.max(num / den);
            }
        }
        let inside = (t1 - t0) * d.norm();
        // Side of the part relative to the fence's line.
        let up = Vector2::new(-a.sin(), a.cos());
        let o = fence.pivot.fence_point(a, 0.0, 0.0);
        let ws: Vec<f64> = pts.iter().map(|p| (p - o).dot(&up)).collect();
        let wmin = ws.iter().copied().fold(f64::INFINITY, f64::min);
        let wmax = ws.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if crossing.is_none() && inside > 0.0 && wmin < -1e-4 * r && wmax > 1e-4 * r {
            crossing = Some((a, above));
        }
        above = wmin >= -1e-4 * r;
        if k == n.max(1) {
            let xs = pts.iter().map(|p| p.x);
            let (lo, hi) = (
                xs.clone().fold(f64::INFINITY, f64::min),
                xs.fold(f64::NEG_INFINITY, f64::max),
            );
            under = wmax <= 1e-9 * r && lo < half && hi > -half;
        }
    }
    // The catch: from theta, descending the radius to its minimum; the
    // extent along the fence over the orientations passed.
    let theta = (s - alpha).rem_euclid(std::f64::consts::TAU);
    let end = catch(&verts, c, theta);
    let mut dphi = (end - theta).rem_euclid(std::f64::consts::TAU);
    if radius(&verts, c, theta + 1e-7) >= radius(&verts, c, theta - 1e-7) {
        dphi -= std::f64::consts::TAU;
    }
    let steps = 4000;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..=steps {
        let phi = theta + dphi * k as f64 / steps as f64;
        let rr = Rotation2::new(-std::f64::consts::FRAC_PI_2 - phi);
        for v in &verts {
            let x = (rr * (Vector2::new(v[0], v[1]) - Vector2::new(c[0], c[1]))).x;
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    Slow {
        crossing,
        under,
        x: center.x,
        extent: (center.x + lo, center.x + hi),
    }
}

#[test]
fn landings_agree_with_a_slow_independent_reference() {
    use onejoc::part::samples::Lcg;
    let mut g = Lcg::new(21);
    let (mut cases, mut met, mut under, mut off, mut clear) = (0, 0, 0, 0, 0);
    for k in 0..400u64 {
        let n = 3 + (k as usize % 9);
        let Ok(part) = Part::new("p", &jittered_ngon(n, 30.0, 0.7, 500 + k), None) else {
            continue;
        };
        let pf = PushFunction::from_part(&part).unwrap();
        let r = part.max_radius();
        let m = Machine {
            belt_speed: 1.0 + 40.0 * g.next_f64(),
            pivot: if g.next_f64() < 0.5 {
                Pivot::Fixed
            } else {
                Pivot::Rolling {
                    radius: 0.2 * r + 2.0 * r * g.next_f64(),
                }
            },
            ..Machine::default()
        };
        // Every other case a long fence and a big push: the swings that
        // land near the far end.
        let far = k % 2 == 1;
        let fence = if far {
            Fence::new(&m, (8.0 + 14.0 * g.next_f64()) * r)
        } else {
            Fence::new(&m, (2.2 + 8.0 * g.next_f64()) * r)
        };
        let j = (g.next_f64() * pf.stable.len() as f64) as usize % pf.stable.len();
        let alpha = if far {
            (120.0 + 59.0 * g.next_f64()).to_radians() * if g.next_f64() < 0.5 { 1.0 } else { -1.0 }
        } else {
            (2.0 * g.next_f64() - 1.0) * 179.0f64.to_radians()
        };
        let theta = pf.stable[j].angle - alpha;
        // Starts near a divergent orientation turn either way: skipped.
        if pf.divergent_clearance(theta) < 1f64.to_radians() {
            continue;
        }
        let stop = if alpha >= 0.0 {
            Stop::Right
        } else {
            Stop::Left
        };
        let fast = landing(&pf, &fence, j, fence.at_stop(&pf, j, stop), alpha);
        let slo = slow(&part, &pf, &fence, j, alpha);
        if std::env::var("DBG").is_ok_and(|v| v == k.to_string()) {
            eprintln!(
                "case {k}: fence {fence:?} j {j} alpha {} theta {} clearance {} fast {fast:?} slow crossing {:?} under {} x {} extent {:?}",
                alpha.to_degrees(),
                theta.to_degrees(),
                pf.divergent_clearance(theta).to_degrees(),
                slo.crossing,
                slo.under,
                slo.x,
                slo.extent
            );
        }
        cases += 1;
        let tol = 1e-6 * r;
        assert!(
            (fast.x - slo.x).abs() < tol,
            "case {k}: x {} vs {}",
            fast.x,
            slo.x
        );
        assert!(
            (fast.extent.0 - slo.extent.0).abs() < 1e-4 * r
                && (fast.extent.1 - slo.extent.1).abs() < 1e-4 * r,
            "case {k}: extent {:?} vs {:?}",
            fast.extent,
            slo.extent
        );
        let soft = pf.divergent_clearance(theta).min(10f64.to_radians());
        match fast.miss {
            Some(Miss::Met { fence_deg }) => {
                met += 1;
                let (a, above) = slo.crossing.expect("the slow reference finds no crossing");
                assert!(
                    (a.to_degrees() - fence_deg).abs() < 1.0,
                    "case {k}: met at {fence_deg}° vs {}°",
                    a.to_degrees()
                );
                assert!(
                    !(above && a.abs() <= soft - 1e-3),
                    "case {k}: a soft landing"
                );
            }
            Some(Miss::Under) => {
                under += 1;
                assert!(
                    slo.under
                        && slo
                            .crossing
                            .is_none_or(|(a, ab)| ab && a.abs() <= soft + 1e-3)
                );
            }
            other => {
                // No crossing (but a soft landing), not under: the landing
                // is judged on its extent.
                assert!(
                    slo.crossing
                        .is_none_or(|(a, ab)| ab && a.abs() <= soft + 1e-2),
                    "case {k}: {other:?} but the slow reference crosses at {:?}",
                    slo.crossing
                );
                let margin =
                    (fence.length / 2.0 - slo.extent.1).min(slo.extent.0 + fence.length / 2.0);
                if margin < -1e-3 * r {
                    assert!(matches!(other, Some(Miss::OffTheEnd { .. })), "case {k}");
                    off += 1;
                } else if margin > 1e-3 * r {
                    assert_eq!(other, None, "case {k}");
                    clear += 1;
                }
            }
        }
    }
    eprintln!("{cases} cases: met {met}, under {under}, off the end {off}, clear {clear}");
    assert!(
        cases >= 300 && met >= 50 && under >= 5 && off >= 2 && clear >= 50,
        "{cases} {met} {under} {off} {clear}"
    );
}

/// 30 random parts: jittered n-gons of 3 to 12 corners.
fn random_parts() -> Vec<Part> {
    (0..30u64)
        .filter_map(|k| {
            let n = 3 + (k as usize * 7) % 10;
            Part::new(
                format!("p{k}"),
                &jittered_ngon(n, 40.0, 0.6, 1000 + k),
                None,
            )
            .ok()
        })
        .collect()
}

#[test]
fn on_thirty_random_parts_every_noise_free_trial_of_the_default_plan_succeeds() {
    // The criterion: with the default machine, the default plan's
    // noise-free kinematic trials (2000, no push check) all succeed, or
    // `plan` says beforehand that no plan can. Planned on orientations
    // alone, some of the same parts lose trials off the fence or to the
    // returning fence: the reach is what makes the difference.
    let parts = random_parts();
    assert_eq!(parts.len(), 30);
    let (mut planned, mut refused, mut free_lost) = (0, 0, 0);
    for part in &parts {
        let pf = PushFunction::from_part(part).unwrap();
        let opts = PlanOptions::default();
        let m = &opts.machine;
        match plan_auto(&pf, &opts) {
            PlanOutcome::Plan(p) => {
                planned += 1;
                let prog = Program::of_plan(part, &pf, &p, m);
                let rep = trials(part, &pf, &prog, m, Noise::default(), 2000, 5);
                assert_eq!(
                    rep.successes, 2000,
                    "{}: {:?} ({:?})",
                    part.name, rep.failures, p
                );
                let t = replay_plan(&pf, &p);
                assert_eq!(t.verdict, Verdict::Valid);
                assert!(t.reach_margin().is_none_or(|r| r.margin_mm >= 0.0));
            }
            PlanOutcome::NotOrientable { reason } => {
                refused += 1;
                assert!(reason.contains("cannot execute") || reason.contains("no plan"));
            }
            PlanOutcome::SearchLimit { reason, .. } => panic!("{}: {reason}", part.name),
        }
        let free = PlanOptions {
            fence_reach: false,
            ..PlanOptions::default()
        };
        if let PlanOutcome::Plan(p) = plan_auto(&pf, &free) {
            let prog = Program::of_plan(part, &pf, &p, m);
            let rep = trials(part, &pf, &prog, m, Noise::default(), 2000, 5);
            if rep.successes < 2000 {
                free_lost += 1;
                // The lost trials are the ones the replay foresees.
                let t = replay_plan(&pf, &p);
                assert!(
                    matches!(
                        t.verdict.broken().map(|b| &b.reason),
                        Some(BreakReason::Reach { .. })
                    ),
                    "{}: {:?}",
                    part.name,
                    t.verdict
                );
            }
        }
    }
    eprintln!(
        "planned {planned}, refused {refused}; on orientations alone {free_lost} of 30 plans lose trials"
    );
    assert!(planned >= 20, "{planned}");
    assert!(
        free_lost >= 1,
        "the reach changed no plan: the test checks nothing"
    );
}

fn half_turn() -> (Part, PushFunction) {
    let part = load_part(Path::new("parts/half_turn.toml")).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    (part, pf)
}

#[test]
fn a_push_near_180_needs_a_rolling_pivot_on_a_short_fence() {
    // The half turn collapses only with pushes in (130°, 180°) or (-180°,
    // -170°). On a 310 mm fence with a slow belt (2 mm/s) a fixed pivot
    // cannot release such a push (the part hangs under the fence's far
    // end: it lands over the left end or the fence sweeps into it); a
    // rolling pivot of 35 mm lifts the fence 2r at the half turn and the
    // same push lands.
    let (part, pf) = half_turn();
    let fixed = PlanOptions {
        machine: Machine {
            belt_speed: 2.0,
            fence_length: 310.0,
            ..Machine::default()
        },
        ..PlanOptions::default()
    };
    let PlanOutcome::NotOrientable { reason } = plan_auto(&pf, &fixed) else {
        panic!("a fixed pivot planned the half turn")
    };
    assert!(
        reason.contains("no plan this machine can execute"),
        "{reason}"
    );
    assert!(reason.contains("rolling pivot"), "{reason}");
    // On orientations alone the plan pushes 155° and the simulator loses
    // every trial off the fence, as the replay says.
    let free = PlanOptions {
        fence_reach: false,
        ..fixed.clone()
    };
    let PlanOutcome::Plan(fp) = plan_auto(&pf, &free) else {
        panic!()
    };
    assert!(fp.stages[0].push.to_degrees() > 130.0);
    let prog = Program::of_plan(&part, &pf, &fp, &free.machine);
    let rep = trials(&part, &pf, &prog, &free.machine, Noise::default(), 2000, 3);
    assert_eq!(rep.successes, 0, "{:?}", rep.failures);
    assert!(
        rep.failures.contains_key("off_the_fence"),
        "{:?}",
        rep.failures
    );
    // A rolling pivot: the same push, every trial on the fence.
    let rolling = PlanOptions {
        machine: Machine {
            pivot: Pivot::Rolling { radius: 35.0 },
            ..fixed.machine.clone()
        },
        ..fixed.clone()
    };
    let PlanOutcome::Plan(rp) = plan_auto(&pf, &rolling) else {
        panic!()
    };
    assert_eq!(rp.stages.len(), 1);
    assert!((rp.stages[0].push - fp.stages[0].push).abs() < 1e-12);
    let prog = Program::of_plan(&part, &pf, &rp, &rolling.machine);
    let rep = trials(
        &part,
        &pf,
        &prog,
        &rolling.machine,
        Noise::default(),
        2000,
        3,
    );
    assert_eq!(rep.successes, 2000, "{:?}", rep.failures);
}
