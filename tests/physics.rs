//! The physics held to what it must agree with: the push function and the
//! catch dynamics on random parts, the stable-push analysis's guarantee
//! (and its worst distribution), the kinematic model where every push is
//! stable, and itself at half the time step.
//!
//! The full sizes of the issue run with `ONEJOC_LONG=1`; by default each
//! test runs a share of them that keeps the suite fast.

use std::path::Path;

use onejoc::angle::{circ_dist, deg, rad};
use onejoc::machine::Machine;
use onejoc::mechanics::PushFunction;
use onejoc::mechanics::catch::{CatchPath, rho_c};
use onejoc::mechanics::stable_push::PushConfig;
use onejoc::part::samples::{Lcg, jittered_ngon};
use onejoc::part::{Part, load_part};
use onejoc::plan::file::PlanFile;
use onejoc::sim::physics::run::{catch_once, worst_of_push};
use onejoc::sim::physics::{Body, Physics};
use onejoc::sim::trials::{Bench, Model, Noise, one_trial_on};
use onejoc::sim::{Program, trials};
use onejoc::stability::{Rig, exit_angle};

fn long() -> bool {
    std::env::var_os("ONEJOC_LONG").is_some()
}

/// A random part: convex (a jittered n-gon) for even `k`, a star for odd.
fn random_part(k: u64) -> Option<(Part, PushFunction)> {
    let mut g = Lcg::new(1000 + k);
    let v = if k.is_multiple_of(2) {
        let n = 3 + (g.next_f64() * 6.0) as usize;
        jittered_ngon(n, 40.0, 0.7, 77 + k)
    } else {
        let n = 5 + (g.next_f64() * 4.0) as usize;
        let (outer, inner) = (35.0 + 15.0 * g.next_f64(), 18.0 + 10.0 * g.next_f64());
        (0..2 * n)
            .map(|i| {
                let a = (i as f64 + 0.3 * (g.next_f64() - 0.5)) * std::f64::consts::PI / n as f64;
                let r = if i % 2 == 0 { outer } else { inner } * (0.85 + 0.3 * g.next_f64());
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    };
    let part = Part::new(format!("random {k}"), &v, None).ok()?;
    let pf = PushFunction::from_part(&part).ok()?;
    Some((part, pf))
}

#[test]
fn a_catch_ends_where_the_push_function_says_in_the_time_the_catch_dynamics_give() {
    let (parts, starts) = if long() { (30, 200) } else { (30, 24) };
    let phys = Physics {
        fence_friction: 0.0,
        ..Physics::default()
    };
    let v = 20.0;
    let (mut ok, mut total, mut used) = (0, 0, 0);
    let mut ratios = Vec::new();
    let mut k = 0;
    while used < parts {
        k += 1;
        let Some((part, pf)) = random_part(k) else {
            continue;
        };
        let Some(body) = Body::of(&part, &pf) else {
            continue;
        };
        used += 1;
        let mut g = Lcg::new(k);
        let mut n = 0;
        while n < starts {
            let th = std::f64::consts::TAU * g.next_f64();
            if pf.divergent_clearance(th) <= rad(2.0) {
                continue;
            }
            n += 1;
            let want = pf.push_index(th).unwrap();
            let c = catch_once(&part, &pf, &body, &phys, v, th, 600.0);
            total += 1;
            if c.stable == Some(want) {
                ok += 1;
                let path = CatchPath::new(&pf, th, rho_c(&part)).unwrap();
                let model = path.distance() / v;
                if model > 0.05 {
                    ratios.push(c.time / model);
                }
            } else {
                eprintln!(
                    "{}: from {:.2}° the physics ends on {:?}, the push function on {} ({:.2}°)",
                    part.name,
                    deg(th),
                    c.stable.map(|j| deg(pf.stable[j].angle)),
                    want,
                    deg(pf.stable[want].angle)
                );
            }
        }
    }
    let rate = ok as f64 / total as f64;
    assert!(
        rate >= 0.99,
        "{ok} of {total} catches end on the predicted edge"
    );
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    let within = ratios.iter().filter(|r| (**r - 1.0).abs() <= 0.2).count();
    eprintln!(
        "catch time physics / model: median {median:.3}, {within} of {} within 20%, range {:.3}..{:.3}",
        ratios.len(),
        ratios[0],
        ratios[ratios.len() - 1]
    );
    // The catch dynamics' ellipsoidal limit surface is the paper's
    // approximation: near pure translation (starts near a divergent
    // orientation) the true one turns the part faster (see the next test),
    // so the physics is never much slower and can be several times faster.
    assert!((median - 1.0).abs() <= 0.2, "median ratio {median}");
    assert!(
        ratios[ratios.len() - 1] <= 1.2,
        "slowest {}",
        ratios[ratios.len() - 1]
    );
}

/// Near pure translation the exact limit surface of a pressure
/// distribution turns a part pushed at arm `p` at `omega / v = p / <r_n^2>`
/// (`r_n` the support's offsets along the push, first order in `p`), where
/// the catch dynamics' ellipsoid says `p / (p^2 + rho_c^2)`: for a disk
/// 16/9 times slower. The physics must follow the exact one.
#[test]
fn near_pure_translation_the_physics_turns_the_part_as_the_exact_limit_surface_does() {
    use onejoc::sim::physics::world::{FenceShape, State, World};
    use parry2d_f64::math::{Pose, Vector};
    let n = 40;
    let v = onejoc::part::samples::jittered_ngon(n, 30.0, 0.0, 0); // a regular n-gon
    let part = Part::new("disk", &v, None).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    let body = Body::of(&part, &pf).unwrap();
    let mut checked = 0;
    for d in &pf.divergent {
        for off in [0.5_f64, 1.0, 2.0] {
            let th = d.angle + rad(off);
            let fence = FenceShape::new(300.0, body.r_max, body.r_max);
            let rot = -std::f64::consts::FRAC_PI_2 - th;
            let st = State {
                c: Vector::new(0.0, pf.radius(th) + 1e-4 * body.r_max),
                rot,
                v: Vector::ZERO,
                w: 0.0,
            };
            // A high belt friction makes the part's response quick (the
            // turning's time constant `I v / (mu g <r_n^2>)` is 4 ms), so
            // after 0.05 s it turns at the quasistatic rate of the pose it
            // has, to within about 1%.
            let mut w = World::new(&body, fence, st, 20.0, 1.0, 0.0);
            let mut rot = rot;
            for _ in 0..10 {
                rot = w.state.rot;
                w.step(0.005, &Pose::IDENTITY, &Pose::IDENTITY);
            }
            let s = w.state;
            // The contact vertex's arm along the fence, and the support's
            // second moment across it (along the push), at the step's
            // middle.
            let mid = rot + 0.5 * (s.rot - rot);
            let vx = pf.hull[pf.support_vertex(-std::f64::consts::FRAC_PI_2 - mid)] - pf.center;
            let (sn, cs) = mid.sin_cos();
            let arm = cs * vx.x - sn * vx.y;
            let m2: f64 = body
                .uniform
                .points
                .iter()
                .zip(&body.uniform.weights)
                .map(|(p, wt)| wt * (sn * p[0] + cs * p[1]).powi(2))
                .sum();
            let want = arm.abs() / m2 * 20.0;
            let got = s.w.abs();
            eprintln!(
                "{off}°: physics {got:.5}, exact {want:.5} ({:+.2}%)",
                100.0 * (got / want - 1.0)
            );
            assert!(
                (got - want).abs() <= 0.05 * want,
                "{:.2}° from a divergent orientation: turns at {got:.5} rad/s, the exact limit surface says {want:.5}",
                off
            );
            let rho = rho_c(&part);
            let ellipsoid = arm.abs() / (arm * arm + rho * rho) * 20.0;
            assert!(
                got > 1.5 * ellipsoid,
                "{got} vs the ellipsoid's {ellipsoid}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 9);
}

fn saved_all() -> Vec<(String, Part, PushFunction, PlanFile)> {
    let mut v: Vec<_> = std::fs::read_dir("plans")
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let file = PlanFile::from_toml(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let part = load_part(&Path::new("plans").join(&file.part)).unwrap();
            let pf = PushFunction::from_part(&part).unwrap();
            (name, part, pf, file)
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

#[test]
fn the_stable_push_analysis_holds_in_the_physics_and_its_worst_case_slips() {
    let randoms = if long() { 50 } else { 6 };
    let phys = Physics {
        fence_friction: 0.0,
        ..Physics::default()
    };
    // How far (in the analysis's wrench space, where the belt's friction
    // has size 1) a push must leave V_stable to count as clearly unstable.
    const MARKED: f64 = 0.04;
    let (mut stable_cases, mut unstable_cases, mut marked, mut barely) = (0, 0, 0, 0);
    let (mut worst_slip, mut barely_slip): (f64, f64) = (0.0, 0.0);
    for (name, part, pf, file) in saved_all() {
        let body = Body::of(&part, &pf).unwrap();
        let m0 = file.options.machine.clone();
        let prog = Program::of_file(&part, &pf, &file, &m0);
        let mut g = Lcg::new(5);
        for s in &prog.stages {
            let stop = s.tilt.0.stop();
            for &j in &s.possible {
                let cfg = PushConfig::new(&part, &pf, pf.stable[j].edge, stop);
                for v in [1.0, 4.0, 20.0] {
                    let m = Machine {
                        belt_speed: v,
                        ..m0.clone()
                    };
                    let rig = Rig::of(&m, &part);
                    let k = v / rad(m.push_speed_deg);
                    match exit_angle(&cfg, &rig, s.push, k) {
                        None => {
                            stable_cases += 1;
                            for _ in 0..randoms {
                                let sup = body.random(&mut g);
                                let o = onejoc::sim::physics::run::push_once(
                                    &part, &pf, &body, &phys, &m, j, stop, s.push, &sup,
                                );
                                let slip = o.turned.max(o.moved / body.r_max);
                                worst_slip = worst_slip.max(slip);
                                assert!(
                                    slip < 1e-3,
                                    "{name}: push {:.2}° from {:.2}° at {v} mm/s is stable, yet it turned {:.4}° and moved {:.4} mm",
                                    deg(s.push),
                                    deg(pf.stable[j].angle),
                                    deg(o.turned),
                                    o.moved
                                );
                            }
                        }
                        Some(at) => {
                            // Too near its end to show: the push leaves the
                            // region in its last degree.
                            if s.push.abs() - at < rad(1.0) {
                                continue;
                            }
                            unstable_cases += 1;
                            let viol = onejoc::stability::rig::push_angles(s.push)
                                .into_iter()
                                .map(|th| {
                                    let (q, sg) = rig.center(&cfg, s.push, th, k);
                                    cfg.exact_worst(q, sg).0
                                })
                                .fold(f64::NEG_INFINITY, f64::max);
                            let worst = worst_of_push(&part, &pf, &cfg, &rig, s.push, k).unwrap();
                            let o = onejoc::sim::physics::run::push_once(
                                &part, &pf, &body, &phys, &m, j, stop, s.push, &worst,
                            );
                            let slip = o.turned.max(o.moved / body.r_max);
                            if viol < MARKED {
                                barely += 1;
                                barely_slip = barely_slip.max(slip);
                                continue;
                            }
                            marked += 1;
                            assert!(
                                slip > 2e-3,
                                "{name}: push {:.2}° from {:.2}° at {v} mm/s leaves V_stable {:.2}° in, yet under the worst distribution it turned {:.4}° and moved {:.4} mm",
                                deg(s.push),
                                deg(pf.stable[j].angle),
                                deg(at),
                                deg(o.turned),
                                o.moved
                            );
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "{stable_cases} stable cases x {randoms} random distributions: largest slip {worst_slip:.2e} (radians, or radii); \
         {unstable_cases} unstable: {marked} by at least {MARKED} all slip more than 2e-3 under the worst distribution, \
         {barely} barely (largest slip {barely_slip:.2e})"
    );
    assert!(
        stable_cases >= 50 && marked >= 30,
        "{stable_cases} {marked}"
    );
}

/// The first `n` trial seeds of a batch seeded 7.
fn seeds(n: usize) -> Vec<u64> {
    (0..n as u64).map(|i| trials::trial_seed(7, i)).collect()
}

#[test]
fn where_every_push_is_stable_the_physics_ends_where_the_kinematic_model_does() {
    // At 1 mm/s every shipped plan's pushes hold; with the kinematic
    // model's assumptions (a frictionless fence, uniform pressure), and a
    // tilt slow enough that the fence's end does not sink faster than the
    // belt carries the part after it (0.3°/s on these fences: at 6°/s the
    // end of a 330 mm fence sinks at 17 mm/s and leaves the part behind,
    // which the kinematic model does not know).
    let n = if long() { 100 } else { 10 };
    let phys = Physics {
        fence_friction: 0.0,
        ..Physics::default()
    };
    let (mut compared, mut plans) = (0, Vec::new());
    for (name, part, pf, file) in saved_all() {
        let m = Machine {
            belt_speed: 1.0,
            tilt_speed_deg: 0.3,
            ..file.options.machine.clone()
        };
        let prog = Program::of_file(&part, &pf, &file, &m);
        // Plans with a push that no belt speed makes stable on their fence
        // (short stable edges) are not in this regime.
        let top = onejoc::stability::top_belt_speed(&part, &pf, &prog.push_stages(), &m);
        if !prog.stages.is_empty() && top.is_none_or(|t| t < 1.0) {
            eprintln!("{name}: not every push is stable at 1 mm/s (top belt speed {top:?})");
            continue;
        }
        plans.push(name.clone());
        let kin = Bench::new(&part, &pf, &prog, &m, Model::Kinematic).unwrap();
        let phy = Bench::new(&part, &pf, &prog, &m, Model::Physics(phys)).unwrap();
        for ts in seeds(n) {
            let a = one_trial_on(&part, &pf, &prog, &m, Noise::default(), &kin, ts, false);
            let b = one_trial_on(&part, &pf, &prog, &m, Noise::default(), &phy, ts, false);
            let same = match (a.final_deg, b.final_deg) {
                (Some(x), Some(y)) => circ_dist(rad(x), rad(y)) < 1e-6,
                _ => false,
            };
            assert!(
                same,
                "{name}, seed {ts}: kinematic {:?} ({:?}), physics {:?} ({:?})",
                a.final_deg, a.failure, b.final_deg, b.failure
            );
            compared += 1;
        }
    }
    eprintln!("compared {compared} trials on {}", plans.join(", "));
    // Nine of the thirteen shipped plans (half_turn's rolling pivot on a
    // 310 mm fence holds no push at any belt speed).
    assert!(plans.len() >= 9, "{plans:?}");
}

#[test]
fn halving_the_time_step_changes_no_trials_outcome_on_the_shipped_plans() {
    let n = if long() { 100 } else { 8 };
    let mut outcomes = 0;
    for (name, part, pf, file) in saved_all() {
        let m = &file.options.machine;
        let prog = Program::of_file(&part, &pf, &file, m);
        let run = |step: f64, ts: u64| {
            let phys = Physics {
                step,
                ..Physics::default()
            };
            let bench = Bench::new(&part, &pf, &prog, m, Model::Physics(phys)).unwrap();
            one_trial_on(&part, &pf, &prog, m, Noise::default(), &bench, ts, false)
        };
        for ts in seeds(n) {
            // The outcome: where it first went wrong (after a slip the
            // rest is chaos: a part that slid 100 mm and was struck may
            // land anywhere), else where it ended.
            let outcome = |r: &onejoc::sim::Run| match &r.anomaly {
                Some(a) => (Some((a.step, a.failure)), None),
                None => (None, r.final_deg.map(|x| (x * 1e3).round())),
            };
            let (a, b) = (run(1.0, ts), run(0.5, ts));
            assert_eq!(outcome(&a), outcome(&b), "{name}, seed {ts}");
            outcomes += 1;
        }
    }
    assert!(outcomes >= 8 * 13);
}
