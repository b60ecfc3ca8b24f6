//! Stable pushes: the contact wrench cone, `V_stable` (exact and
//! conservative), the rotation-center curves, the top belt speed and the
//! shortest fence — against hand calculations, brute force and the paper's
//! qualitative claims.

mod common;

use nalgebra::{Point2, Rotation2, Vector2};
use onejoc::machine::Pivot;
use onejoc::mechanics::PushFunction;
use onejoc::mechanics::lp::{max_centered_mean, max_centered_mean_brute};
use onejoc::mechanics::stable_push::PushConfig;
use onejoc::mechanics::tilt::Stop;
use onejoc::part::Part;
use onejoc::part::samples::{Lcg, jittered_ngon};
use onejoc::stability::{Rig, exit_angle, push_angles, shortest_fence, top_k};

fn load(name: &str) -> (Part, PushFunction) {
    let part =
        onejoc::part::load_part(std::path::Path::new(&format!("parts/{name}.toml"))).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    (part, pf)
}

fn edge_at(pf: &PushFunction, deg: f64) -> usize {
    pf.stable
        .iter()
        .find(|s| common::cdist(s.angle.to_degrees(), deg) < 1e-6)
        .unwrap()
        .edge
}

/// Random convex-ish parts with their push functions.
fn random_parts(n: usize, seed: u64) -> Vec<(Part, PushFunction)> {
    (0..n)
        .filter_map(|i| {
            let v = jittered_ngon(3 + (i % 6), 30.0, 0.6, seed + i as u64);
            let part = Part::new("r", &v, None).ok()?;
            let pf = PushFunction::from_part(&part).ok()?;
            Some((part, pf))
        })
        .collect()
}

/// Random points in a box around the configuration, and some far away.
fn random_centers(cfg: &PushConfig, g: &mut Lcg, n: usize) -> Vec<(Point2<f64>, f64)> {
    let r = cfg.r_max;
    (0..n)
        .map(|i| {
            let scale = if i % 3 == 0 { 30.0 * r } else { 4.0 * r };
            let q = Point2::new(
                cfg.center.x + scale * (2.0 * g.next_f64() - 1.0),
                cfg.center.y + scale * (2.0 * g.next_f64() - 1.0),
            );
            (q, if g.next_f64() < 0.8 { 1.0 } else { -1.0 })
        })
        .collect()
}

#[test]
fn a_rectangle_on_its_long_edge_worked_by_hand() {
    // 60 x 30 on its long edge (theta 270°) at the right stop: the center is
    // at (0, 15), the edge spans x in [-30, 30], the stop is at x = 30.
    let (part, pf) = load("rectangle");
    let cfg = PushConfig::new(&part, &pf, edge_at(&pf, 270.0), Stop::Right);
    assert!((cfg.center - Point2::new(0.0, 15.0)).norm() < 1e-9);
    assert!((cfg.stop_x - 30.0).abs() < 1e-9);
    // Far away along the fence on the side away from the stop, turning
    // CCW: every point moves straight up off the belt, the friction is a
    // force down through the center, which the edge holds. Stable, by both
    // tests.
    let far = Point2::new(-1e4, 0.0);
    assert!(cfg.conservative(far, 1.0));
    assert!(cfg.exact(far, 1.0));
    // Near the stop on the wrong side (just beyond it, on the fence line):
    // every point of the part is left of q, so it moves down into the belt,
    // away from the fence, which cannot pull. Not stable.
    let wrong = Point2::new(35.0, 0.0);
    assert!(!cfg.exact(wrong, 1.0));
    assert!(!cfg.conservative(wrong, 1.0));
    // Far away at height y0: the velocity's along-fence part is -(y - y0)/D
    // for every point, so the friction's pull along the fence averages
    // (y0 - h)/D over any distribution with mean height h = 15. Below the
    // center the part is pressed against the stop; above it, it is pulled
    // away and nothing holds it.
    assert!(cfg.exact(Point2::new(-1e4, 14.0), 1.0));
    assert!(!cfg.exact(Point2::new(-1e4, 16.0), 1.0));
    // The same held the other way round by the sense: turning CW about a
    // far point on the left drives the part into the belt.
    assert!(!cfg.exact(far, -1.0));
}

#[test]
fn the_exact_region_contains_the_conservative_one() {
    let mut g = Lcg::new(5);
    let mut conservative = 0;
    let mut exact_only = 0;
    for (part, pf) in random_parts(24, 100) {
        for s in &pf.stable {
            for stop in [Stop::Left, Stop::Right] {
                let cfg = PushConfig::new(&part, &pf, s.edge, stop);
                for (q, sigma) in random_centers(&cfg, &mut g, 60) {
                    let c = cfg.conservative(q, sigma);
                    let e = cfg.exact(q, sigma);
                    assert!(!c || e, "conservative but not exact at {q:?} ({sigma})");
                    conservative += c as usize;
                    exact_only += (e && !c) as usize;
                }
            }
        }
    }
    // Neither test is vacuous: the conservative region holds points, and
    // the exact one holds more.
    assert!(conservative > 100, "{conservative}");
    assert!(exact_only > 100, "{exact_only}");
}

#[test]
fn the_exact_test_agrees_with_every_distribution_on_few_points() {
    // A coarse sampling (about 30 support points): the program's optimum
    // against every basic distribution (one, two or three points around the
    // center), facet by facet; and the verdict against random mixtures.
    let mut g = Lcg::new(9);
    for (part, pf) in random_parts(8, 300) {
        let s = &pf.stable[0];
        let cfg = PushConfig::with_grid(&part, &pf, s.edge, Stop::Right, 10);
        assert!(cfg.support.len() < 60);
        let offsets: Vec<[f64; 2]> = cfg
            .support
            .iter()
            .map(|p| [p.x - cfg.center.x, p.y - cfg.center.y])
            .collect();
        for (q, sigma) in random_centers(&cfg, &mut g, 25) {
            let ws: Vec<[f64; 3]> = cfg
                .support
                .iter()
                .map(|&x| cfg.unit_wrench(x, q, sigma))
                .collect();
            let (value, facet, arg) = cfg.exact_worst(q, sigma);
            // Every facet's optimum against the enumeration of every basic
            // distribution; the worst is the one reported.
            let mut worst = f64::NEG_INFINITY;
            for k in 0..cfg.facet_rows().len() {
                let f: Vec<f64> = ws.iter().map(|w| facet_value(&cfg, k, *w)).collect();
                let brute = max_centered_mean_brute(&f, &offsets).unwrap();
                let fast = max_centered_mean(&f, &offsets).unwrap().value;
                assert!((brute - fast).abs() < 1e-9, "{brute} vs {fast}");
                worst = worst.max(brute);
            }
            assert!((worst - value).abs() < 1e-9);
            let f: Vec<f64> = ws.iter().map(|w| facet_value(&cfg, facet, *w)).collect();
            assert!((max_centered_mean_brute(&f, &offsets).unwrap() - value).abs() < 1e-9);
            // The maximising distribution is a real one: mass 1, mean c, and
            // its wrench is outside the cone exactly when q is unstable.
            let total: f64 = arg.support.iter().map(|s| s.1).sum();
            assert!((total - 1.0).abs() < 1e-9);
            let mut w = [0.0; 3];
            for &(i, l) in &arg.support {
                for k in 0..3 {
                    w[k] += l * ws[i][k];
                }
            }
            let stable = cfg.exact(q, sigma);
            assert_eq!(stable, cfg.in_cone(w), "at {q:?}");
            // Random distributions (mixtures of triangles around the
            // center) never leave the cone where the test says stable.
            if stable {
                for _ in 0..50 {
                    let w = random_distribution_wrench(&ws, &offsets, &mut g);
                    if let Some(w) = w {
                        assert!(cfg.in_cone(w), "a distribution escapes at {q:?}");
                    }
                }
            }
        }
    }
}

/// `a_k . w` for facet `k`.
fn facet_value(cfg: &PushConfig, k: usize, w: [f64; 3]) -> f64 {
    cfg.facet_rows()[k].iter().zip(w).map(|(a, b)| a * b).sum()
}

/// The wrench of a random distribution with mean at the center: a random
/// mixture of up to three triangles of support points that contain it.
fn random_distribution_wrench(ws: &[[f64; 3]], d: &[[f64; 2]], g: &mut Lcg) -> Option<[f64; 3]> {
    let n = ws.len();
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let mut total = [0.0; 3];
    let mut mass = 0.0;
    for _ in 0..200 {
        let pick = |g: &mut Lcg| ((g.next_f64() * n as f64) as usize).min(n - 1);
        let (i, j, k) = (pick(g), pick(g), pick(g));
        let area = cross(
            [d[j][0] - d[i][0], d[j][1] - d[i][1]],
            [d[k][0] - d[i][0], d[k][1] - d[i][1]],
        );
        if area.abs() < 1e-9 {
            continue;
        }
        let (wi, wj, wk) = (
            cross(d[j], d[k]) / area,
            cross(d[k], d[i]) / area,
            cross(d[i], d[j]) / area,
        );
        if wi < 0.0 || wj < 0.0 || wk < 0.0 {
            continue;
        }
        let m = g.next_f64();
        for c in 0..3 {
            total[c] += m * (wi * ws[i][c] + wj * ws[j][c] + wk * ws[k][c]);
        }
        mass += m;
        if mass > 1.5 {
            break;
        }
    }
    (mass > 0.0).then(|| total.map(|x| x / mass))
}

#[test]
fn the_conservative_test_holds_for_distributions_off_the_grid() {
    // Where the conservative test says stable, no distribution on random
    // points of the part (not the analysis grid) leaves the cone.
    let mut g = Lcg::new(21);
    let mut checked = 0;
    for (part, pf) in random_parts(10, 500) {
        let s = &pf.stable[pf.stable.len() / 2];
        let cfg = PushConfig::new(&part, &pf, s.edge, Stop::Left);
        // Random points in the part (rejection from its box).
        let (x0, x1) = bounds(cfg.outline.iter().map(|p| p.x));
        let (y0, y1) = bounds(cfg.outline.iter().map(|p| p.y));
        let mut pts = Vec::new();
        while pts.len() < 80 {
            let p = Point2::new(x0 + (x1 - x0) * g.next_f64(), y0 + (y1 - y0) * g.next_f64());
            if onejoc::part::inside(&cfg.outline, p) {
                pts.push(p);
            }
        }
        let d: Vec<[f64; 2]> = pts
            .iter()
            .map(|p| [p.x - cfg.center.x, p.y - cfg.center.y])
            .collect();
        for (q, sigma) in random_centers(&cfg, &mut g, 40) {
            if !cfg.conservative(q, sigma) {
                continue;
            }
            let ws: Vec<[f64; 3]> = pts.iter().map(|&x| cfg.unit_wrench(x, q, sigma)).collect();
            for _ in 0..40 {
                if let Some(w) = random_distribution_wrench(&ws, &d, &mut g) {
                    assert!(cfg.in_cone(w));
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 500, "{checked}");
}

fn bounds(it: impl Iterator<Item = f64>) -> (f64, f64) {
    it.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)))
}

#[test]
fn the_small_lp_agrees_with_microlp() {
    use microlp::{ComparisonOp, OptimizationDirection, Problem, SolveOutcome};
    let mut g = Lcg::new(33);
    for n in [4, 10, 50, 200] {
        for _ in 0..20 {
            let d: Vec<[f64; 2]> = (0..n)
                .map(|_| [2.0 * g.next_f64() - 1.0, 2.0 * g.next_f64() - 1.0])
                .collect();
            let f: Vec<f64> = (0..n).map(|_| g.next_f64() - 0.5).collect();
            let ours = max_centered_mean(&f, &d).map(|m| m.value);
            let mut p = Problem::new(OptimizationDirection::Maximize);
            let vars: Vec<_> = f
                .iter()
                .map(|&c| p.add_var(c, (0.0, f64::INFINITY)))
                .collect();
            p.add_constraint(
                vars.iter().map(|&v| (v, 1.0)).collect::<Vec<_>>(),
                ComparisonOp::Eq,
                1.0,
            );
            for axis in 0..2 {
                p.add_constraint(
                    vars.iter()
                        .zip(&d)
                        .map(|(&v, q)| (v, q[axis]))
                        .collect::<Vec<_>>(),
                    ComparisonOp::Eq,
                    0.0,
                );
            }
            let theirs = match p.solve() {
                Ok(SolveOutcome::Solution(s)) => Some(s.objective()),
                _ => None,
            };
            match (ours, theirs) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-7, "n {n}: {a} vs {b}"),
                (None, None) => {}
                other => panic!("n {n}: {other:?}"),
            }
        }
    }
}

#[test]
fn the_rotation_center_is_where_the_part_does_not_move_over_the_belt() {
    // Differentiate the motion itself: a point fixed to the fence, at
    // fence coordinates (s, y) with the fence at angle theta, for a fixed
    // joint at the origin and for a fence rolling on a circle of radius r
    // centred at (0, r). Relative to the belt (moving at -v in y) its
    // velocity must vanish at the center the rig reports.
    let (part, pf) = load("right_triangle");
    let cfg = PushConfig::new(&part, &pf, pf.stable[0].edge, Stop::Right);
    let (v, w) = (20.0, 30f64.to_radians());
    for pivot in [Pivot::Fixed, Pivot::Rolling { radius: 40.0 }] {
        let rig = Rig {
            fence: 300.0,
            pivot,
        };
        let shift = rig.fence / 2.0 - cfg.stop_x;
        let world = |theta: f64, s: f64, y: f64| -> Vector2<f64> {
            let along = Vector2::new(theta.cos(), theta.sin());
            let up = Vector2::new(-theta.sin(), theta.cos());
            match pivot {
                Pivot::Fixed => along * s + up * y,
                Pivot::Rolling { radius } => {
                    let centre = Vector2::new(0.0, radius);
                    let contact = centre + Rotation2::new(theta) * Vector2::new(0.0, -radius);
                    contact + along * (s - radius * theta) + up * y
                }
            }
        };
        for theta in [0.0, 0.4, 1.2, 2.5] {
            let (q, sigma) = rig.center(&cfg, 1.0, theta, v / w);
            assert_eq!(sigma, 1.0);
            // q is in the part's frame: fence coordinate q.x + shift.
            let (s, y) = (q.x + shift, q.y);
            let dt = 1e-6;
            let pos = |t: f64| world(theta + w * t, s, y) + Vector2::new(0.0, v * t);
            let vel = (pos(dt) - pos(-dt)) / (2.0 * dt);
            assert!(vel.norm() < 1e-4, "{pivot:?} at {theta}: {vel:?}");
        }
    }
}

#[test]
fn the_curve_leaves_v_stable_as_the_belt_speeds_up() {
    let (part, pf) = load("right_triangle");
    let rig = Rig {
        fence: 330.0,
        pivot: Pivot::Fixed,
    };
    for s in &pf.stable {
        let cfg = PushConfig::new(&part, &pf, s.edge, Stop::Right);
        let push = 90f64.to_radians();
        let mut last = 0;
        for i in 0..12 {
            let k = 2.0 * i as f64;
            let bad = push_angles(push)
                .into_iter()
                .filter(|&th| {
                    let (q, sg) = rig.center(&cfg, push, th, k);
                    !cfg.stable(q, sg)
                })
                .count();
            assert!(bad >= last, "fewer unstable angles at k {k}");
            last = bad;
        }
        // Stable with the belt stopped, not at 22 mm per radian.
        assert_eq!(exit_angle(&cfg, &rig, push, 0.0), None);
        assert!(last > 0);
        // The top k is where it starts to leave, and matches a plain scan.
        let top = top_k(&cfg, &rig, push, 1e4);
        assert!(top > 0.0 && top < 22.0);
        assert!(exit_angle(&cfg, &rig, push, top * 0.999).is_none());
        assert!(exit_angle(&cfg, &rig, push, top * 1.01).is_some());
    }
}

#[test]
fn the_top_speed_search_matches_a_plain_scan() {
    // The search takes each ray's first exit for its only one; scan every
    // angle from k = 0 up in small steps and compare.
    for (part, pf) in random_parts(6, 900).into_iter().take(4) {
        let rig = Rig {
            fence: 8.0 * part.max_radius(),
            pivot: Pivot::Rolling { radius: 20.0 },
        };
        let s = &pf.stable[0];
        let cfg = PushConfig::new(&part, &pf, s.edge, Stop::Left);
        let push = -120f64.to_radians();
        let fast = top_k(&cfg, &rig, push, 1e4);
        let step = 0.05;
        let mut slow = f64::INFINITY;
        for th in push_angles(push) {
            let mut k = 0.0;
            loop {
                let (q, sg) = rig.center(&cfg, push, th, k);
                if !cfg.stable(q, sg) || k > 200.0 {
                    break;
                }
                k += step;
            }
            slow = slow.min(k);
        }
        assert!(
            fast <= slow + 1e-9 && fast > slow - step - 1e-9,
            "{fast} vs {slow}"
        );
    }
}

#[test]
fn a_longer_fence_never_shrinks_the_stable_pushes() {
    let mut g = Lcg::new(77);
    for (part, pf) in random_parts(12, 1200) {
        let r = part.max_radius();
        for s in pf.stable.iter().take(3) {
            let stop = if g.next_f64() < 0.5 {
                Stop::Left
            } else {
                Stop::Right
            };
            let cfg = PushConfig::new(&part, &pf, s.edge, stop);
            let push = (if stop == Stop::Right { 1.0 } else { -1.0 }) * (0.2 + 2.8 * g.next_f64());
            let pivot = if g.next_f64() < 0.5 {
                Pivot::Fixed
            } else {
                Pivot::Rolling { radius: 0.5 * r }
            };
            let mut last_top = 0.0;
            let mut last_ok: Vec<bool> = Vec::new();
            for l in [3.0, 5.0, 8.0, 16.0, 40.0] {
                let rig = Rig {
                    fence: l * r,
                    pivot,
                };
                let ok: Vec<bool> = push_angles(push)
                    .into_iter()
                    .flat_map(|th| [0.0, 0.1, 0.3].map(|k| (th, k * r)))
                    .map(|(th, k)| {
                        let (q, sg) = rig.center(&cfg, push, th, k);
                        cfg.stable(q, sg)
                    })
                    .collect();
                for (a, b) in last_ok.iter().zip(&ok) {
                    assert!(!a || *b, "a stable push became unstable on a longer fence");
                }
                let top = top_k(&cfg, &rig, push, 1e3 * r);
                assert!(
                    top >= last_top * (1.0 - 1e-5),
                    "top k fell from {last_top} to {top}"
                );
                last_top = top;
                last_ok = ok;
            }
        }
    }
}

#[test]
fn with_the_belt_stopped_a_long_enough_fence_makes_every_push_stable() {
    // Every stable edge of every shipped part, at both stops, pushed 179°
    // towards its stop's side, on both kinds of pivot.
    for path in common::part_files() {
        let part = onejoc::part::load_part(&path).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let r = part.max_radius();
        for s in &pf.stable {
            for (stop, push) in [
                (Stop::Right, 179f64.to_radians()),
                (Stop::Left, -179f64.to_radians()),
            ] {
                let cfg = PushConfig::new(&part, &pf, s.edge, stop);
                for pivot in [Pivot::Fixed, Pivot::Rolling { radius: r }] {
                    let l = shortest_fence(&cfg, pivot, push, 0.0, 2.0 * r, 1e4 * r)
                        .unwrap_or_else(|| {
                            panic!("{}: no fence holds edge {}", path.display(), s.edge)
                        });
                    let rig = Rig { fence: l, pivot };
                    assert_eq!(
                        exit_angle(&cfg, &rig, push, 0.0),
                        None,
                        "{}",
                        path.display()
                    );
                    // Just shorter than that, some angle fails (it is the
                    // shortest), unless the floor itself was enough.
                    if l > 2.0 * r * 1.001 {
                        let short = Rig {
                            fence: l * 0.99,
                            pivot,
                        };
                        assert!(exit_angle(&cfg, &short, push, 0.0).is_some());
                    }
                }
            }
        }
    }
}

#[test]
fn the_plan_top_speed_is_the_least_over_its_stages() {
    use onejoc::stability::{PushStage, analyze, top_belt_speed};
    for name in ["right_triangle", "l_bracket", "goldberg_quad"] {
        let (part, pf) = load(name);
        let onejoc::plan::PlanOutcome::Plan(p) = onejoc::plan::plan_auto(&pf, &Default::default())
        else {
            panic!()
        };
        let stages = PushStage::of_plan(&pf, &p);
        let m = onejoc::machine::Machine::default();
        let a = analyze(&part, &pf, &stages, &m);
        let least = a
            .stages
            .iter()
            .filter_map(|s| s.top_belt_speed)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(a.top_belt_speed, Some(least));
        let fast = top_belt_speed(&part, &pf, &stages, &m).unwrap();
        assert!(
            (fast - least).abs() < 1e-4 * least,
            "{name}: {fast} vs {least}"
        );
        // At 99% of it every push is stable; at 101% some push is not.
        let at = |v: f64| {
            analyze(
                &part,
                &pf,
                &stages,
                &onejoc::machine::Machine {
                    belt_speed: v,
                    ..m.clone()
                },
            )
        };
        assert!(at(0.99 * least).stable, "{name}");
        assert!(!at(1.01 * least).stable, "{name}");
        // On the shortest fence at 99% of the top speed of the default fence,
        // the pushes are stable; the shortest is no longer than the default.
        let slow = at(0.99 * least);
        let l = slow.shortest_fence.unwrap();
        assert!(l <= slow.fence_length * (1.0 + 1e-6));
        let on = analyze(
            &part,
            &pf,
            &stages,
            &onejoc::machine::Machine {
                belt_speed: 0.99 * least,
                fence_length: l * 1.0001,
                ..m.clone()
            },
        );
        assert!(on.stable, "{name} on {l}");
    }
}

#[test]
fn a_finer_support_sampling_barely_moves_the_top_speed() {
    // The exact test is exact for distributions on the sample points; the
    // part's area is a continuum. Four times the points must not change
    // the answer by more than 1% (measured: 0.03% at most).
    for name in ["right_triangle", "rectangle", "l_bracket"] {
        let (part, pf) = load(name);
        let rig = Rig {
            fence: 8.0 * part.max_radius(),
            pivot: Pivot::Fixed,
        };
        for s in &pf.stable {
            let push = 60f64.to_radians();
            let coarse = PushConfig::new(&part, &pf, s.edge, Stop::Right);
            let fine = PushConfig::with_grid(
                &part,
                &pf,
                s.edge,
                Stop::Right,
                4 * onejoc::mechanics::stable_push::SUPPORT_GRID,
            );
            assert!(fine.support.len() > 3 * coarse.support.len());
            let (a, b) = (
                top_k(&coarse, &rig, push, 1e4),
                top_k(&fine, &rig, push, 1e4),
            );
            eprintln!(
                "{name} edge {}: {a:.4} vs {b:.4} ({:+.2}%)",
                s.edge,
                100.0 * (b - a) / a
            );
            assert!((b - a).abs() <= 0.01 * a, "{name}: {a} vs {b}");
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Non-convex parts, centers anywhere: wherever the conservative test
    /// says stable, so does the exact one.
    #[test]
    fn conservative_implies_exact_on_star_parts(
        v in common::star_polygon(12),
        pick in 0usize..64,
        right in proptest::bool::ANY,
        qs in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0, 0.0f64..1.0, proptest::bool::ANY), 30),
    ) {
        let Ok(part) = Part::new("p", &v, None) else { return Ok(()) };
        let Ok(pf) = PushFunction::from_part(&part) else { return Ok(()) };
        let s = &pf.stable[pick % pf.stable.len()];
        let cfg = PushConfig::new(&part, &pf, s.edge, if right { Stop::Right } else { Stop::Left });
        for (x, y, far, ccw) in qs {
            let scale = cfg.r_max * (2.0 + 40.0 * far * far);
            let q = Point2::new(cfg.center.x + scale * x, cfg.center.y + scale * y);
            let sigma = if ccw { 1.0 } else { -1.0 };
            if cfg.conservative(q, sigma) {
                proptest::prop_assert!(cfg.exact(q, sigma), "at {:?} ({})", q, sigma);
            }
        }
    }
}

/// The part proptest found (CI, 2026-12-14): on a short fence with a
/// rolling pivot, a stopped belt turns the part about a point under it,
/// while the machine's belt holds it to the fence.
fn short_fence_case() -> (Part, PushFunction, onejoc::machine::Machine) {
    let v = [
        [51.59626768754456, 4.459013089752963],
        [11.907541720513484, 55.510247357168204],
        [-12.05975868909212, 52.837255134303085],
        [-9.00968867902419, 4.338837391175582],
        [-21.435362630674046, -10.322726587867995],
        [18.25533452661401, -43.45439147443243],
        [33.51960975269413, -42.03226116381041],
    ];
    let part = Part::new("p", &v, None).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    let r = part.max_radius();
    let m = onejoc::machine::Machine {
        belt_speed: 3.6683701227101952,
        push_speed_deg: 3.312378766719713,
        fence_length: 5.587739917120666 * r,
        pivot: Pivot::Rolling {
            radius: 3.8326015433812253 * r,
        },
        ..Default::default()
    };
    (part, pf, m)
}

#[test]
fn on_a_short_fence_the_stable_belt_speeds_start_above_zero() {
    use onejoc::stability::{PushCase, analyze, stable_band};
    let (part, pf, m) = short_fence_case();
    let onejoc::plan::PlanOutcome::Plan(p) = onejoc::plan::plan_auto(&pf, &Default::default())
    else {
        panic!()
    };
    let stages = onejoc::stability::PushStage::of_plan(&pf, &p);
    let a = analyze(&part, &pf, &stages, &m);
    let rig = Rig::of(&m, &part);
    let omega = m.push_speed_deg.to_radians();
    let k_m = m.belt_speed / omega;
    let cap = 1e3 * part.max_radius();
    // The push and the tilt's return.
    let stable_at = |cs: &[PushCase], k: f64| cs.iter().all(|c| c.exit(&rig, k).is_none());
    let ratio = onejoc::stability::return_ratio(&m);
    let mut some_lifted = false;
    for (st, rep) in stages.iter().zip(&a.stages) {
        for (&j, c) in st.possible.iter().zip(&rep.cases) {
            let case = onejoc::stability::motions(
                PushConfig::new(&part, &pf, pf.stable[j].edge, st.stop),
                st,
                ratio,
            );
            // The report is the band the search finds.
            let b = stable_band(&case, &rig, k_m, None, cap);
            assert_eq!(c.band_k, b);
            // Stable at the machine's speed: its band holds it.
            if c.leaves_at_deg.is_none() && c.return_leaves_at_deg.is_none() {
                let [lo, hi] = b.unwrap();
                assert!(lo <= k_m && k_m <= hi);
            }
            let Some([lo, hi]) = b else {
                // No stable speed: none on a plain scan either.
                let mut k = 0.0;
                while k < 3.0 * k_m {
                    assert!(!stable_at(&case, k), "stable at {k}");
                    k += 0.01 * k_m;
                }
                continue;
            };
            // Its ends against a plain scan of k over the whole push.
            assert!(stable_at(&case, lo) && stable_at(&case, hi.min(cap)));
            assert!(stable_at(&case, lo + 0.5 * (hi - lo)));
            if hi < cap {
                assert!(!stable_at(&case, hi * 1.001));
            }
            if lo > 0.0 {
                some_lifted = true;
                assert!(!stable_at(&case, lo * 0.999) && !stable_at(&case, 0.0));
            }
        }
    }
    // The case proptest found: a stopped belt is not stable, the machine's
    // belt is.
    assert!(some_lifted);
    let lifted = a.stages[0]
        .cases
        .iter()
        .find(|c| c.least_belt_speed > 0.0)
        .unwrap();
    assert!(lifted.leaves_at_deg.is_none());
    assert!(lifted.least_belt_speed < m.belt_speed);
    assert!(lifted.top_belt_speed.unwrap() >= m.belt_speed);
}

#[test]
fn the_stable_band_matches_a_plain_scan_of_the_belt_speed() {
    // Short fences, where a stopped belt is often unstable and the stable
    // speeds can make a band away from zero (or none at all): the search's
    // band against the runs of stable speeds of a fine scan of k (the run
    // holding the machine's speed when it is stable, else the highest).
    use onejoc::stability::{PushCase, SCAN_RATIO, stable_band};
    let mut g = Lcg::new(2026);
    let (mut lifted, mut from_zero, mut none) = (0, 0, 0);
    for seed in 0..8 {
        let v = jittered_ngon(6, 40.0, 0.35, 1214 + seed);
        let Ok(part) = Part::new("p", &v, None) else {
            continue;
        };
        let Ok(pf) = PushFunction::from_part(&part) else {
            continue;
        };
        let r = part.max_radius();
        for _ in 0..4 {
            let fence = r * (3.5 + 3.5 * g.next_f64());
            let pivot = if g.next_f64() < 0.5 {
                Pivot::Fixed
            } else {
                Pivot::Rolling {
                    radius: r * 4.0 * g.next_f64(),
                }
            };
            let rig = Rig { fence, pivot };
            let n = pf.stable.len();
            let s = &pf.stable[(g.next_f64() * n as f64) as usize % n];
            let stop = if g.next_f64() < 0.5 {
                Stop::Left
            } else {
                Stop::Right
            };
            let sign = if stop == Stop::Left { -1.0 } else { 1.0 };
            let push = sign * (20.0 + 140.0 * g.next_f64()).to_radians();
            let case = PushCase::new(PushConfig::new(&part, &pf, s.edge, stop), push);
            let top = 3.0 * r;
            let k_m = 0.3 * r;
            let at_machine = exit_angle(&case.cfg, &rig, push, k_m).is_none();
            let b = stable_band(std::slice::from_ref(&case), &rig, k_m, Some(top), 1e3 * r);
            let step = 0.01 * r;
            let ok: Vec<bool> = (0..=(top / step) as usize)
                .map(|i| exit_angle(&case.cfg, &rig, push, i as f64 * step).is_none())
                .collect();
            // The scan's runs of stable speeds, [first, last] in k.
            let mut runs: Vec<[f64; 2]> = Vec::new();
            for (i, &x) in ok.iter().enumerate() {
                let k = i as f64 * step;
                match (x, runs.last_mut()) {
                    (true, Some(run)) if run[1] + 1.5 * step > k => run[1] = k,
                    (true, _) => runs.push([k, k]),
                    _ => {}
                }
            }
            // A run narrower than the search's grid there may be missed
            // (a window of speeds under 5% wide is of no use anyway).
            let narrow =
                |run: &[f64; 2]| run[1] - run[0] + 2.0 * step < run[1] * (1.0 - 1.0 / SCAN_RATIO);
            let Some([lo, hi]) = b else {
                assert!(!at_machine, "seed {seed}");
                assert!(runs.iter().all(narrow), "seed {seed}: missed {runs:?}");
                none += 1;
                continue;
            };
            let at = runs
                .iter()
                .position(|run| (lo - run[0]).abs() <= step && hi >= run[1] - step)
                .unwrap_or_else(|| panic!("seed {seed}: [{lo}, {hi}] is none of {runs:?}"));
            if at_machine {
                assert!(
                    lo <= k_m && k_m <= hi,
                    "seed {seed}: [{lo}, {hi}] lacks {k_m}"
                );
            } else {
                let above = &runs[at + 1..];
                assert!(above.iter().all(narrow), "seed {seed}: missed {runs:?}");
            }
            // Its top within a step (above the scan's last speed it is
            // not bounded).
            if runs[at][1] < top - step {
                assert!(
                    (hi - runs[at][1]).abs() <= step,
                    "seed {seed}: hi {hi} vs {:?}",
                    runs[at]
                );
            }
            if lo > 0.0 {
                lifted += 1;
            } else {
                from_zero += 1;
            }
        }
    }
    // The sample holds every kind of answer.
    eprintln!("bands above zero {lifted}, from zero {from_zero}, none {none}");
    assert!(
        lifted > 0 && from_zero > 0 && none > 0,
        "{lifted} {from_zero} {none}"
    );
}

#[test]
fn a_fence_shorter_than_the_resting_edge_holds_nothing() {
    let (part, pf) = load("rectangle");
    let cfg = PushConfig::new(&part, &pf, edge_at(&pf, 270.0), Stop::Right);
    // The long edge is 60 long, from the stop to its far end.
    assert!((cfg.min_fence() - 60.0).abs() < 1e-9);
    let push = 30f64.to_radians();
    let short = Rig {
        fence: 59.0,
        pivot: Pivot::Fixed,
    };
    assert_eq!(exit_angle(&cfg, &short, push, 0.0), Some(0.0));
    assert_eq!(top_k(&cfg, &short, push, 1e4), 0.0);
    // The shortest fence search never answers below it.
    let l = shortest_fence(&cfg, Pivot::Fixed, push, 0.0, 1.0, 1e6).unwrap();
    assert!(l >= 60.0);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// Any part, any machine: the analysis answers (no panic, no NaN), and
    /// its figures are consistent.
    #[test]
    fn the_analysis_survives_any_part_and_machine(
        v in common::star_polygon(10),
        fence in 0.5f64..50.0,
        rolling in proptest::option::of(0.01f64..5.0),
        belt in 0.01f64..100.0,
        push_speed in 1.0f64..120.0,
    ) {
        use onejoc::stability::{PushStage, analyze};
        let Ok(part) = Part::new("p", &v, None) else { return Ok(()) };
        let Ok(pf) = PushFunction::from_part(&part) else { return Ok(()) };
        let onejoc::plan::PlanOutcome::Plan(p) = onejoc::plan::plan_auto(&pf, &Default::default()) else {
            return Ok(());
        };
        let r = part.max_radius();
        let m = onejoc::machine::Machine {
            belt_speed: belt,
            push_speed_deg: push_speed,
            fence_length: fence * r,
            pivot: rolling.map_or(Pivot::Fixed, |k| Pivot::Rolling { radius: k * r }),
            ..Default::default()
        };
        let a = analyze(&part, &pf, &PushStage::of_plan(&pf, &p), &m);
        // Every stage, then the final tilt.
        proptest::prop_assert_eq!(a.stages.len(), p.stages.len() + 1);
        proptest::prop_assert!(a.stages.last().is_some_and(|s| s.final_tilt));
        for s in &a.stages {
            for c in &s.cases {
                if let Some(x) = c.leaves_at_deg {
                    proptest::prop_assert!(x.is_finite() && (0.0..=180.0).contains(&x));
                }
                // The return runs from the tilt to 0°.
                if let Some(x) = c.return_leaves_at_deg {
                    proptest::prop_assert!(x.abs() <= s.tilt_deg.abs() + 1e-9 && x * s.tilt_deg >= 0.0);
                }
                let held = c.leaves_at_deg.is_none() && c.return_leaves_at_deg.is_none();
                if let Some(t) = c.top_belt_speed {
                    proptest::prop_assert!(t.is_finite() && t >= 0.0);
                    // Stable at the machine's speed means the top speed is
                    // not below it (within the bisection's precision).
                    if held {
                        proptest::prop_assert!(t >= belt * (1.0 - 1e-4), "{} < {}", t, belt);
                    }
                }
                // The band holds the machine's speed exactly when the push
                // is stable there.
                let least = c.least_belt_speed;
                proptest::prop_assert!(least.is_finite() && least >= 0.0);
                let top = c.top_belt_speed.unwrap_or(f64::INFINITY);
                if held {
                    proptest::prop_assert!(least <= belt * (1.0 + 1e-4));
                } else {
                    let inside = least * (1.0 + 1e-4) < belt && belt < top * (1.0 - 1e-4);
                    proptest::prop_assert!(!inside, "unstable at {} inside [{}, {}]", belt, least, top);
                }
            }
        }
        if let (Some(t), true) = (a.top_belt_speed, a.stable) {
            proptest::prop_assert!(t >= belt * (1.0 - 1e-4));
        }
        if a.stable {
            proptest::prop_assert!(a.least_belt_speed <= belt * (1.0 + 1e-4));
        }
        // The fast plan-level search gives the report's band.
        let (least, top) = onejoc::stability::belt_speed_band(&part, &pf, &PushStage::of_plan(&pf, &p), &m);
        let scale = belt.max(a.top_belt_speed.unwrap_or(0.0));
        proptest::prop_assert!((least - a.least_belt_speed).abs() <= 1e-5 * scale, "{} vs {}", least, a.least_belt_speed);
        match (top, a.top_belt_speed) {
            (Some(x), Some(y)) => proptest::prop_assert!((x - y).abs() <= 1e-5 * scale.max(y), "{} vs {}", x, y),
            (x, y) => proptest::prop_assert_eq!(x, y),
        }
        if let Some(l) = a.shortest_fence {
            proptest::prop_assert!(l.is_finite() && l > 0.0);
        }
    }
}

#[test]
fn the_strict_test_is_never_above_dense_sampling_and_close_to_it() {
    // Random parts, stops, pushes and machines (fixed and rolling pivots,
    // short and long fences): the top belt speed (in k = v / omega) of the
    // shipped strict test against the sampled test on about 3,000 points
    // (vertices, boundary, grid: the older, independent sampling), which
    // converges to the true value from above. The strict one must never be
    // above it and within 5% of it.
    let mut g = Lcg::new(19);
    let mut compared = 0;
    let mut worst: f64 = 1.0;
    let mut zero = 0;
    for (part, pf) in random_parts(60, 1900) {
        let r = part.max_radius();
        for (k, s) in pf.stable.iter().enumerate() {
            let stop = if k % 2 == 0 { Stop::Right } else { Stop::Left };
            let strict = PushConfig::new(&part, &pf, s.edge, stop);
            let dense = PushConfig::sampled(&part, &pf, s.edge, stop, 3000);
            let push = (if g.next_f64() < 0.5 { 1.0 } else { -1.0 })
                * (10.0 + 50.0 * g.next_f64()).to_radians();
            let rig = Rig {
                fence: [3.0, 8.0][compared % 2] * r + strict.min_fence(),
                pivot: if compared % 3 == 0 {
                    Pivot::Rolling { radius: 0.3 * r }
                } else {
                    Pivot::Fixed
                },
            };
            let cap = 1000.0 * r;
            let a = top_k(&strict, &rig, push, cap);
            let b = top_k(&dense, &rig, push, cap);
            assert!(a <= b * (1.0 + 1e-6) + 1e-9, "strict {a} above dense {b}");
            zero += usize::from(b == 0.0 && a == 0.0);
            if b > 0.0 && b < cap {
                worst = worst.min(a / b);
                assert!(a >= 0.95 * b, "strict {a} more than 5% under dense {b}");
                compared += 1;
            }
        }
    }
    eprintln!(
        "{compared} cases ({zero} unstable at every speed both ways); strict top speed at least {worst:.4} of the dense one"
    );
    assert!(compared > 40, "{compared}");
}

/// The fixed pivot's rotation center, by hand (DOMAIN.md): the joint moved
/// `v / omega` against the world's x, in the configuration's frame (the
/// joint `L/2 - stop_x` left of the part's center, `x'` toward the right
/// stop) at fence angle `theta`, for a CCW turn.
fn center_by_hand(cfg: &PushConfig, fence: f64, theta: f64, k: f64) -> Point2<f64> {
    Point2::new(
        -(fence / 2.0 - cfg.stop_x) - k * theta.cos(),
        k * theta.sin(),
    )
}

#[test]
fn a_fast_tilt_return_can_leave_no_belt_speed_the_push_allows() {
    use onejoc::stability::{Motion, PushStage, analyze};
    // The octagon on a short fence (200 mm): with the belt stopped its
    // part at 153.4° turns about a joint that cannot hold it, so the push
    // needs some belt speed, and so does the fence's return from the tilt,
    // which at 90°/s needs v / omega_tilt as large, a belt three times as
    // fast: more than the push allows.
    let (part, pf) = load("octagon");
    let m = onejoc::machine::Machine {
        fence_length: 200.0,
        tilt_speed_deg: 90.0,
        ..Default::default()
    };
    let onejoc::plan::PlanOutcome::Plan(p) = onejoc::plan::plan_auto(&pf, &Default::default())
    else {
        panic!()
    };
    let mut st = PushStage::of_plan(&pf, &p).remove(0);
    let j = pf
        .stable
        .iter()
        .position(|s| common::cdist(s.angle.to_degrees(), 153.434948823) < 1e-6)
        .unwrap();
    st.possible = vec![j];
    assert_eq!(st.stop, Stop::Right);
    assert!(st.push > 0.0 && st.tilt < 0.0);
    // By hand: scan the belt speed over both motions' angles.
    let cfg = PushConfig::new(&part, &pf, pf.stable[j].edge, st.stop);
    let held = |from: f64, to: f64, k: f64| {
        (0..=60).all(|i| {
            let th = from + (to - from) * i as f64 / 60.0;
            cfg.stable(center_by_hand(&cfg, 200.0, th, k), 1.0)
        })
    };
    let (wp, wt) = (30f64.to_radians(), 90f64.to_radians());
    let speeds: Vec<f64> = (1..=400).map(|i| 0.5 * i as f64).collect();
    let push_ok: Vec<bool> = speeds.iter().map(|&v| held(0.0, st.push, v / wp)).collect();
    let return_ok: Vec<bool> = speeds.iter().map(|&v| held(st.tilt, 0.0, v / wt)).collect();
    assert!(push_ok.iter().any(|&b| b), "the push alone has speeds");
    assert!(return_ok.iter().any(|&b| b), "the return alone has speeds");
    assert!(
        push_ok.iter().zip(&return_ok).all(|(&p, &r)| !(p && r)),
        "no speed holds both"
    );
    let a = analyze(&part, &pf, std::slice::from_ref(&st), &m);
    let s = &a.stages[0];
    assert_eq!(s.top_belt_speed, Some(0.0));
    assert_eq!(s.limited_by, Some(Motion::TiltReturn));
    assert!(s.push_stable && !s.return_stable && !s.stable);
    let c = &s.cases[0];
    assert_eq!(c.leaves_at_deg, None);
    assert!(c.return_leaves_at_deg.is_some());
    let why = c.why_unstable.as_deref().unwrap();
    assert!(
        why.contains("the tilt's return (at 90°/s) only from"),
        "{why}"
    );
    assert_eq!(a.limited_by.map(|b| b.motion), Some(Motion::TiltReturn));
    // At the tilt speed of the paper the return is slow enough: the band
    // is the push's, cut below where the return needs the belt.
    let slow = onejoc::machine::Machine {
        tilt_speed_deg: 6.0,
        ..m.clone()
    };
    let a = analyze(&part, &pf, std::slice::from_ref(&st), &slow);
    let (lo, hi) = (a.least_belt_speed, a.top_belt_speed.unwrap());
    let wt = 6f64.to_radians();
    for &v in &speeds {
        let both = held(0.0, st.push, v / wp) && held(st.tilt, 0.0, v / wt);
        // The hand scan's angles are finer than the analysis's, so allow
        // a grid step at the ends.
        if v > lo + 0.5 && v < hi - 0.5 {
            assert!(both, "{v} in [{lo}, {hi}]");
        }
        if v < lo - 0.5 || v > hi + 0.5 {
            assert!(!both, "{v} outside [{lo}, {hi}]");
        }
    }
}

#[test]
fn at_high_belt_speeds_the_tilt_return_is_the_tilt_hold() {
    use onejoc::mechanics::tilt::tilt_limit;
    use onejoc::stability::PushCase;
    // With the belt far faster than the fence turns, the part barely turns
    // relative to the belt: the return is the tilt's hold at each angle it
    // passes, which DOMAIN.md's tilt limit decides (frictionless contacts,
    // the center of friction). Below the limit the return holds; well past
    // it, it does not.
    let mut checked = 0;
    for (part, pf) in random_parts(30, 77) {
        let rig = Rig {
            fence: 8.0 * part.max_radius(),
            pivot: Pivot::Fixed,
        };
        let k = 1e5 * part.max_radius();
        for s in &pf.stable {
            for stop in [Stop::Left, Stop::Right] {
                let lim = tilt_limit(&pf, s.edge, stop);
                let sign = if stop == Stop::Right { -1.0 } else { 1.0 };
                let cfg = PushConfig::new(&part, &pf, s.edge, stop);
                let under = PushCase::tilt_return(cfg.clone(), sign * 0.97 * lim.min(1.4), 1.0);
                assert_eq!(under.exit(&rig, k), None, "{} {stop:?}", s.angle);
                if lim < 1.2 {
                    let over = PushCase::tilt_return(cfg, sign * (lim + 0.15), 1.0);
                    let at = over.exit(&rig, k).expect("past the limit");
                    // It leaves where the hold would fail: past the limit.
                    assert!(at.abs() > lim - 0.02, "{at} vs {lim}");
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 20, "{checked}");
}
