//! The simulator: saved plans succeed, physical failures are caught, the
//! dynamics agree with the push function, cycle times add up by hand, and
//! noise costs what the plan's margins predict.

mod common;

use std::path::Path;

use common::*;
use onejoc::angle::{circ_dist, deg, rad};
use onejoc::mechanics::PushFunction;
use onejoc::mechanics::tilt::{Stop, tilt_limit};
use onejoc::part::{Part, load_part};
use onejoc::plan::file::PlanFile;
use onejoc::plan::{PlanOptions, PlanOutcome, apply, plan};
use onejoc::sim::trials::{Noise, one_trial, trials};
use onejoc::sim::{
    Machine, Perturbation, Program, Start, catch_distance, catch_numeric, rho_c, run,
};
use proptest::prelude::*;

fn saved(name: &str) -> (Part, PushFunction, PlanFile) {
    let file = PlanFile::from_toml(&std::fs::read_to_string(format!("plans/{name}.toml")).unwrap())
        .unwrap();
    let part = load_part(&Path::new("plans").join(&file.part)).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    (part, pf, file)
}

/// Every saved plan in `plans/`, with its name, part and push function.
fn saved_all() -> Vec<(String, Part, PushFunction, PlanFile)> {
    std::fs::read_dir("plans")
        .unwrap()
        .map(|e| {
            let name = e
                .unwrap()
                .path()
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let (part, pf, file) = saved(&name);
            (name, part, pf, file)
        })
        .collect()
}

#[test]
fn every_saved_plan_succeeds_in_1000_noise_free_trials() {
    for (name, part, pf, file) in saved_all() {
        let m = &file.options.machine;
        let prog = Program::of_file(&part, &pf, &file, m);
        let rep = trials(&part, &pf, &prog, m, Noise::default(), 1000, 42);
        assert_eq!(rep.successes, 1000, "{name}: {:?}", rep.failures);
        // One final orientation, up to the symmetry period.
        let period = deg(pf.period());
        let finals: Vec<f64> = rep
            .final_deg
            .keys()
            .map(|k| k.parse::<f64>().unwrap().rem_euclid(period))
            .collect();
        assert!(
            finals
                .iter()
                .all(|f| (f - finals[0]).abs() < 1e-2 || (f - finals[0]).abs() > period - 1e-2),
            "{name}: {finals:?}"
        );
    }
}

#[test]
fn too_steep_a_tilt_fails_for_starts_on_that_edge() {
    let (part, pf, mut file) = saved("right_triangle");
    // Stage 1 tilts CW to the right stop. There the 270° edge (the long
    // leg) holds up to atan(40/10) = 75.96°, the hypotenuse up to
    // atan(26.83/8.94) = 71.57°, the short leg any tilt.
    assert_eq!(file.stages[0].tilt.as_str(), "cw");
    file.stages[0].tilt_deg = 80.0;
    let m = Machine::default();
    let prog = Program::of_file(&part, &pf, &file, &m);
    let limit = |j: usize| deg(tilt_limit(&pf, pf.stable[j].edge, Stop::Right));
    let at = |a: f64| {
        pf.stable
            .iter()
            .position(|s| circ_dist(s.angle, rad(a)) < 1e-9)
            .unwrap()
    };
    assert!((limit(at(270.0)) - 75.963_756_532).abs() < 1e-6);
    assert!((limit(at(63.434_948_823)) - 71.565_051_177).abs() < 1e-6);
    assert!((limit(at(180.0)) - 90.0).abs() < 1e-9);
    let mut failed = 0;
    for k in 0..720 {
        let theta0 = rad(k as f64 * 0.5 + 0.25);
        let r = run(
            &part,
            &pf,
            &prog,
            &m,
            Start {
                x: 0.0,
                theta: theta0,
            },
            &Perturbation::default(),
            false,
        );
        let j = pf.push_index(theta0).unwrap();
        if limit(j) < 80.0 {
            assert_eq!(
                r.failure,
                Some(onejoc::sim::Failure::TiltTooSteep),
                "start {}",
                deg(theta0)
            );
            failed += 1;
        } else {
            assert_eq!(r.failure, None, "start {}", deg(theta0));
        }
    }
    assert!(failed > 100 && failed < 720);
    // At 71° every edge holds again.
    file.stages[0].tilt_deg = 71.0;
    let prog = Program::of_file(&part, &pf, &file, &m);
    assert_eq!(
        trials(&part, &pf, &prog, &m, Noise::default(), 500, 3).successes,
        500
    );
}

#[test]
fn cycle_time_of_the_triangle_by_hand() {
    let (part, pf, file) = saved("right_triangle");
    let m = Machine::default(); // belt 20 mm/s, pushes 30°/s, tilts 6°/s
    let prog = Program::of_file(&part, &pf, &file, &m);
    let times = prog.step_times();
    let get = |name: &str| times.iter().find(|s| s.step == name).unwrap().seconds;
    // Pushes and releases: |alpha| / 30°/s.
    assert!((get("stage 1: push") - file.stages[0].push_deg.abs() / 30.0).abs() < 1e-9);
    assert!((get("stage 2: release") - file.stages[1].push_deg.abs() / 30.0).abs() < 1e-9);
    assert!((get("stage 1: push") - 70.453070557 / 30.0).abs() < 1e-6); // 2.348 s
    // A 45° tilt: 7.5 s up, held until a slide along the whole fence
    // reaches the stop, 7.5 s down. L = 8 * |(60,0) - (20,10)| = 329.848
    // mm; the part slides from the start of the tilt: during the ramp it
    // covers v (1 - cos 45°) / (6°/s) = 55.94 mm in 7.5 s, the rest at
    // v sin 45° = 14.142 mm/s in 19.368 s. Total 7.5 + 19.368 + 7.5 s.
    let l = 8.0 * (40.0f64 * 40.0 + 100.0).sqrt();
    let ramp = 20.0 * (1.0 - rad(45.0).cos()) / rad(6.0);
    let by_hand = 7.5 + (l - ramp) / (20.0 * rad(45.0).sin()) + 7.5;
    assert!((by_hand - 34.368).abs() < 1e-3);
    assert!((get("stage 1: tilt") - by_hand).abs() < 1e-9);
    assert!((get("final tilt") - by_hand).abs() < 1e-9);
    // Catches are bounds (worst-case rho), and the total adds the steps.
    assert!(
        times
            .iter()
            .filter(|s| s.step.ends_with("catch"))
            .all(|s| s.bound)
    );
    assert!(
        times
            .iter()
            .filter(|s| s.step.ends_with("push"))
            .all(|s| !s.bound)
    );
    let total: f64 = times.iter().map(|s| s.seconds).sum();
    // The machine runs the program: a noise-free trial takes just that.
    let rep = trials(&part, &pf, &prog, &m, Noise::default(), 200, 5);
    assert_eq!(rep.successes, 200);
    assert!(
        (rep.mean_time_s - total).abs() < 1e-6,
        "{} vs {total}",
        rep.mean_time_s
    );
}

#[test]
fn push_noise_costs_what_the_narrowest_range_predicts() {
    let (part, pf, file) = saved("right_triangle");
    let m = Machine::default();
    let prog = Program::of_file(&part, &pf, &file, &m);
    let opts = PlanOptions::default();
    let PlanOutcome::Plan(p) = plan(&pf, &opts) else {
        panic!()
    };
    let n = 4000;
    let mut last = 1.0;
    for sd in [0.0, 1.0, 3.0, 6.0] {
        let rep = trials(
            &part,
            &pf,
            &prog,
            &m,
            Noise {
                push_deg: sd,
                ..Noise::default()
            },
            n,
            11,
        );
        // Each stage keeps its outcome while the error stays within the
        // smallest clearance: a lower bound on the success rate.
        let phi = |z: f64| 0.5 * (1.0 + erf(z / 2f64.sqrt()));
        let predicted: f64 = if sd == 0.0 {
            1.0
        } else {
            p.stages
                .iter()
                .map(|s| 2.0 * phi(deg(s.clearance) / sd) - 1.0)
                .product()
        };
        let se = (predicted * (1.0 - predicted) / n as f64).sqrt();
        assert!(
            rep.success_rate >= predicted - 3.0 * se - 1e-9,
            "sd {sd}: {} < {predicted}",
            rep.success_rate
        );
        assert!(
            rep.success_rate <= last + 1e-9,
            "sd {sd}: success must fall with noise"
        );
        if sd >= 3.0 {
            assert!(rep.success_rate < 1.0, "sd {sd}: some trials fail");
            assert!(rep.failures.contains_key("wrong_orientation"));
        }
        last = rep.success_rate;
    }
}

fn erf(x: f64) -> f64 {
    // Abramowitz and Stegun 7.1.26, |error| < 1.5e-7.
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let y = 1.0
        - (((((1.061405429 * t - 1.453152027) * t) + 1.421413741) * t - 0.284496736) * t
            + 0.254829592)
            * t
            * (-x * x).exp();
    if x >= 0.0 { y } else { -y }
}

#[test]
fn trials_are_deterministic_and_replayable() {
    let (part, pf, file) = saved("octagon");
    let m = Machine::default();
    let prog = Program::of_file(&part, &pf, &file, &m);
    let noise = Noise {
        push_deg: 4.0,
        tilt_deg: 1.0,
        center_mm: 0.5,
        ..Noise::default()
    };
    let a = trials(&part, &pf, &prog, &m, noise, 3000, 9);
    let b = trials(&part, &pf, &prog, &m, noise, 3000, 9);
    assert_eq!(a, b);
    assert!(a.successes < 3000);
    for (mode, c) in &a.failures {
        let r = one_trial(&part, &pf, &prog, &m, noise, c.example_seed, true);
        assert_eq!(
            r.failure.map(|f| f.name()),
            Some(mode.as_str()),
            "replay reproduces the failure"
        );
        assert!(!r.events.is_empty());
    }
}

#[test]
fn closed_form_catch_matches_the_rate_rule_on_the_shipped_parts() {
    for name in ["right_triangle", "octagon", "l_bracket", "goldberg_quad"] {
        let part = load_part(Path::new(&format!("parts/{name}.toml"))).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let rho = rho_c(&part);
        for k in 0..24 {
            let th = rad(k as f64 * 15.0 + 7.0);
            if pf.divergent_clearance(th) < rad(2.0) {
                continue;
            }
            let (j, y) = catch_distance(&pf, th, rho).unwrap();
            let (fin, yn) = catch_numeric(&pf, th, rho, 2e-4);
            assert!(circ_dist(fin, pf.stable[j].angle) < 1e-3, "{name} {k}");
            assert!((y - yn).abs() <= 1e-3 * y + 1e-3, "{name} {k}: {y} vs {yn}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The simulated catch (the rate rule, integrated step by step) ends
    /// where the push function says, for random parts and starts.
    #[test]
    fn simulated_catch_ends_where_the_push_function_says(verts in star_polygon(20), pick in 0usize..20, t in 0.0f64..0.8, th in 0.0f64..std::f64::consts::TAU) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        prop_assume!(pf.divergent_clearance(th) > rad(1.0));
        prop_assume!(pf.metastable.is_empty());
        let (fin, _) = catch_numeric(&pf, th, rho_c(&part), 1e-3);
        let j = pf.push_index(th).unwrap();
        prop_assert!(circ_dist(fin, pf.stable[j].angle) < 1e-3, "{} vs {}", deg(fin), deg(pf.stable[j].angle));
    }

    /// A whole noise-free run ends in the orientation the push-function
    /// executor predicts for that start.
    #[test]
    fn simulated_runs_agree_with_the_executor(verts in convex_polygon(8), pick in 0usize..8, t in 0.0f64..0.5, th in 0.0f64..std::f64::consts::TAU, x in -1.0f64..1.0) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions::default();
        let PlanOutcome::Plan(p) = plan(&pf, &opts) else { return Ok(()) };
        prop_assume!(pf.divergent_clearance(th) > rad(0.5));
        // A long fence: this compares the dynamics, not the fence length.
        let m = Machine { fence_length: 40.0 * part.max_radius(), ..Machine::default() };
        let prog = Program::of_plan(&part, &pf, &p, &m);
        let (lo, hi) = onejoc::sim::start_range(&part, &m);
        let r = run(&part, &pf, &prog, &m, Start { x: lo + (hi - lo) * (x + 1.0) / 2.0, theta: th }, &Perturbation::default(), false);
        prop_assert_eq!(r.failure, None);
        let mut cls = vec![pf.class_of(pf.push_index(th).unwrap())];
        for s in &p.stages {
            cls = apply(&pf, &cls, s.push).unwrap().to_vec();
        }
        prop_assert_eq!(cls, vec![p.final_stable]);
    }
}

#[test]
fn a_plan_for_a_center_radius_survives_centers_anywhere_in_the_disk() {
    let part = load_part(Path::new("parts/right_triangle.toml")).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    let r = 3.0;
    // A long fence, so that the big pushes land on it (a fixed pivot at the
    // middle swings the part far); this compares orientations, not fences.
    // Both plans are made for it (their releases land on it).
    let m = Machine {
        fence_length: 20.0 * part.max_radius(),
        ..Machine::default()
    };
    let base = PlanOptions {
        machine: m.clone(),
        ..PlanOptions::default()
    };
    let opts = PlanOptions {
        center_radius: r,
        ..base.clone()
    };
    let PlanOutcome::Plan(for_r) = onejoc::plan::plan_auto(&pf, &opts) else {
        panic!()
    };
    let PlanOutcome::Plan(plain) = onejoc::plan::plan_auto(&pf, &base) else {
        panic!()
    };
    // The plain plan's proven tolerance is below R; the R plan's is at least R.
    assert!(onejoc::plan::tolerance::center_tolerance(&pf, &plain, true) < r);
    // (At least R to the bisection's resolution, 1e-6 of the part's size:
    // a tilt at the disk's lower limit makes it exactly R.)
    assert!(
        onejoc::plan::tolerance::center_tolerance(&pf, &for_r, true)
            >= r - 1e-6 * part.max_radius()
    );
    let noise = Noise {
        center_disk_mm: r,
        ..Noise::default()
    };
    let rep = trials(
        &part,
        &pf,
        &Program::of_plan(&part, &pf, &for_r, &m),
        &m,
        noise,
        5000,
        21,
    );
    assert_eq!(rep.successes, 5000, "{:?}", rep.failures);
    let rep = trials(
        &part,
        &pf,
        &Program::of_plan(&part, &pf, &plain, &m),
        &m,
        noise,
        5000,
        21,
    );
    assert!(
        rep.successes < 5000,
        "the plain plan fails for some centers in the disk"
    );
    assert!(rep.failures.contains_key("wrong_orientation"));
}

#[test]
fn below_the_top_belt_speed_every_saved_plan_survives_the_push_check() {
    use onejoc::stability::top_belt_speed;
    let mut limited = 0;
    for (name, part, pf, file) in saved_all() {
        let m = &file.options.machine;
        let prog = Program::of_file(&part, &pf, &file, m);
        let stages = prog.push_stages();
        let Some(top) = top_belt_speed(&part, &pf, &stages, m) else {
            continue;
        };
        if top <= 0.0 {
            // Not stable on this fence at any speed (short stable edges):
            // every start whose orientation meets such a push fails.
            let mut p = prog.clone();
            p.check_pushes(&part, &pf, m, true);
            let rep = trials(&part, &pf, &p, m, Noise::default(), 200, 3);
            assert!(rep.failures.contains_key("unstable_push"), "{name}");
            continue;
        }
        limited += 1;
        let at = |v: f64| {
            let mv = Machine {
                belt_speed: v,
                ..m.clone()
            };
            let mut p = Program::of_file(&part, &pf, &file, &mv);
            p.check_pushes(&part, &pf, &mv, true);
            trials(&part, &pf, &p, &mv, Noise::default(), 300, 5)
        };
        let slow = at(0.99 * top);
        assert_eq!(
            slow.successes,
            300,
            "{name} at {:.3}: {:?}",
            0.99 * top,
            slow.failures
        );
        let fast = at(1.2 * top);
        assert!(
            fast.failures.contains_key("unstable_push"),
            "{name} at {:.3}",
            1.2 * top
        );
    }
    assert!(limited >= 5, "{limited}");
}

#[test]
fn a_trial_with_a_moved_center_is_checked_on_its_own_part() {
    // Just below the nominal top belt speed every push the plan expects is
    // stable; a part whose true center is off by a few mm has its own
    // V_stable, and its trials are checked against that.
    use onejoc::part::samples::Lcg;
    use onejoc::sim::{Failure, start_range};
    use onejoc::stability::{PushStage, analyze, top_belt_speed};
    let (part, pf, file) = saved("right_triangle");
    let m0 = Machine {
        // The physical fence, whatever the true center.
        fence_length: file.options.machine.fence_len(&part),
        ..file.options.machine.clone()
    };
    let stages = Program::of_file(&part, &pf, &file, &m0).push_stages();
    let top = top_belt_speed(&part, &pf, &stages, &m0).unwrap();
    let m = Machine {
        belt_speed: 0.97 * top,
        ..m0
    };
    let mut prog = Program::of_file(&part, &pf, &file, &m);
    prog.check_pushes(&part, &pf, &m, true);
    let mut g = Lcg::new(9);
    let (mut sound, mut caught) = (0, 0);
    for _ in 0..24 {
        let c = [
            part.center.x + 6.0 * (g.next_f64() - 0.5),
            part.center.y + 6.0 * (g.next_f64() - 0.5),
        ];
        let Some((tp, tpf)) = onejoc::sim::trials::moved_part(&part, c) else {
            continue;
        };
        // Every push of the plan from every stable edge of the moved part.
        let every: Vec<PushStage> = prog
            .stages
            .iter()
            .map(|s| PushStage {
                stop: s.tilt.0.stop(),
                push: s.push,
                tilt: s.tilt.0.fence_angle(s.tilt.1),
                final_tilt: false,
                possible: (0..tpf.stable.len()).collect(),
            })
            .collect();
        let stable = analyze(&tp, &tpf, &every, &m).stable;
        let (lo, hi) = start_range(&tp, &m);
        let unstable = (0..40)
            .filter(|&i| {
                let start = Start {
                    x: lo + (hi - lo) * ((i % 5) as f64 + 0.5) / 5.0,
                    theta: std::f64::consts::TAU * (i as f64 + 0.5) / 40.0,
                };
                let r = run(&tp, &tpf, &prog, &m, start, &Perturbation::default(), false);
                matches!(
                    r.failure,
                    Some(Failure::UnstablePush | Failure::UnstableReturn)
                )
            })
            .count();
        if stable {
            assert_eq!(unstable, 0, "center {c:?}");
            sound += 1;
        } else if unstable > 0 {
            caught += 1;
        }
    }
    // Both kinds were met: moved parts whose pushes all hold, and moved
    // parts whose pushes the nominal table would have passed but fail.
    eprintln!("moved centers: {sound} all stable, {caught} caught");
    assert!(sound > 0 && caught > 0, "{sound} {caught}");
}

#[test]
fn a_moved_center_keeps_the_parts_holes() {
    // The trials' true part: the same outline and holes, another center.
    let part = load_part(Path::new("parts/plate_dxf.toml")).unwrap();
    assert!(!part.holes.is_empty());
    let c = [part.center.x + 1.5, part.center.y - 0.5];
    let (tp, tpf) = onejoc::sim::trials::moved_part(&part, c).unwrap();
    assert_eq!(tp.outline, part.outline);
    assert_eq!(tp.holes, part.holes);
    assert_eq!(tp.units, part.units);
    assert!((tp.center.x - c[0]).abs() < 1e-12 && (tp.center.y - c[1]).abs() < 1e-12);
    // Its catch speed sees the holes: close to the nominal part's, not to
    // the solid plate's.
    let raw: Vec<[f64; 2]> = part.outline.iter().map(|p| [p.x, p.y]).collect();
    let solid = Part::new("solid", &raw, Some(c)).unwrap();
    let (rt, rn, rs) = (rho_c(&tp), rho_c(&part), rho_c(&solid));
    assert!((rt - rn).abs() < (rs - rn).abs(), "{rt} {rn} {rs}");
    assert!(!tpf.stable.is_empty());
    // A center outside the part gives none.
    assert!(onejoc::sim::trials::moved_part(&part, [1e6, 0.0]).is_none());
}

#[test]
fn a_moved_center_runs_on_the_same_fence() {
    // A default fence is 8 radii of the nominal part; a trial whose true
    // center is elsewhere runs on that same fence, so naming its length
    // changes nothing (the slides, landings and times are the same).
    let (part, pf, file) = saved("l_bracket");
    let m = Machine {
        fence_length: 0.0,
        ..file.options.machine.clone()
    };
    let named = Machine {
        fence_length: m.fence_len(&part),
        ..m.clone()
    };
    let prog = Program::of_file(&part, &pf, &file, &m);
    let noise = Noise {
        center_mm: 2.0,
        ..Noise::default()
    };
    for seed in 0..40 {
        let a = one_trial(&part, &pf, &prog, &m, noise, seed, false);
        let b = one_trial(&part, &pf, &prog, &named, noise, seed, false);
        assert_eq!(
            (a.failure, a.final_deg),
            (b.failure, b.final_deg),
            "seed {seed}"
        );
        assert!(
            (a.time - b.time).abs() <= 1e-12 * a.time.max(1.0),
            "seed {seed}"
        );
    }
}

#[test]
fn a_run_fails_where_the_analysis_says_the_tilt_return_does() {
    // The octagon on a 200 mm fence with a 90°/s tilt: the analysis says
    // some returns from the tilts leave V_stable (stable_push::analyze);
    // the kinematic runs fail there, in the tilt step, at the angle the
    // analysis gives, and nowhere else in that stage before the push.
    use onejoc::stability::analyze;
    let part = load_part(Path::new("parts/octagon.toml")).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    let m = Machine {
        fence_length: 200.0,
        tilt_speed_deg: 90.0,
        ..Default::default()
    };
    let PlanOutcome::Plan(p) = plan(&pf, &PlanOptions::default()) else {
        panic!()
    };
    let mut prog = Program::of_plan(&part, &pf, &p, &m);
    let a = analyze(&part, &pf, &prog.push_stages(), &m);
    let bad: Vec<(f64, f64)> = a.stages[0]
        .cases
        .iter()
        .filter_map(|c| Some((c.orientation_deg, c.return_leaves_at_deg?)))
        .collect();
    assert!(!bad.is_empty());
    prog.check_pushes(&part, &pf, &m, true);
    let (lo, hi) = onejoc::sim::start_range(&part, &m);
    let mut failed_in_return = 0;
    for i in 0..120 {
        let start = Start {
            x: 0.5 * (lo + hi),
            theta: std::f64::consts::TAU * (i as f64 + 0.5) / 120.0,
        };
        let r = run(&part, &pf, &prog, &m, start, &Perturbation::default(), true);
        if r.failed_step != Some(1) {
            continue;
        }
        // Stage 1's tilt: only the orientations the analysis names.
        assert_eq!(r.failure, Some(onejoc::sim::Failure::UnstableReturn));
        let what = &r.anomaly.as_ref().unwrap().what;
        assert!(what.contains("return from the tilt"), "{what}");
        assert!(
            bad.iter()
                .any(|(_, at)| what.contains(&format!("{at:.2}°"))),
            "{what} vs {bad:?}"
        );
        failed_in_return += 1;
    }
    assert!(failed_in_return > 0);
}
