//! `onejoc design`: the front against a plain scan of the belt speed at
//! every point of the grid, and the front's points against `check`'s
//! replay and the analysis on their own machines.

use onejoc::design::{Belt, Params, evaluate, grid, pareto_front, search};
use onejoc::machine::Pivot;
use onejoc::mechanics::PushFunction;
use onejoc::part::{Part, load_part};
use onejoc::plan::run::{Which, run};
use onejoc::plan::{PlanOptions, PlanOutcome};
use onejoc::stability::{PushStage, analyze};

fn load(name: &str) -> (Part, PushFunction) {
    let part = load_part(std::path::Path::new(&format!("parts/{name}.toml"))).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    (part, pf)
}

/// The parts per minute of design `p` by brute force: the fastest belt of
/// a geometric scan at which every part has a plan this machine can
/// execute that is stable there.
fn brute_force(parts: &[(Part, PushFunction)], p: Params, belt_max: f64) -> Option<f64> {
    let speeds: Vec<f64> = (0..40)
        .map(|i| belt_max * 1e-2 * (100f64).powf(i as f64 / 39.0))
        .collect();
    let mut best = None;
    for &v in &speeds {
        let m = onejoc::machine::Machine {
            belt_speed: v,
            fence_length: p.fence_length,
            pivot: p.pivot,
            push_speed_deg: p.push_speed_deg,
            ..Default::default()
        };
        let mut ppm = f64::INFINITY;
        for (part, pf) in parts {
            let opts = PlanOptions {
                machine: m.clone(),
                tilt_cap_deg: p.tilt_cap_deg,
                ..Default::default()
            };
            let Ok(PlanOutcome::Plan(plan)) = run(pf, &opts, Which::Auto) else {
                ppm = 0.0;
                break;
            };
            if !analyze(part, pf, &PushStage::of_plan(pf, &plan), &m).stable {
                ppm = 0.0;
                break;
            }
            let trace = onejoc::plan::replay::replay_plan(pf, &plan);
            let cycle = onejoc::plan::program::FenceProgram::new(&trace, part, pf, &m).total();
            ppm = ppm.min(60.0 / cycle);
        }
        if ppm > 0.0 {
            best = Some(ppm);
        }
    }
    best
}

#[test]
fn no_design_of_a_plain_scan_beats_the_front() {
    // The triangle over two tilt caps; the pair over one.
    for (names, caps) in [
        (&["right_triangle"][..], &[45.0, 60.0][..]),
        (&["rectangle", "right_triangle"][..], &[45.0][..]),
    ] {
        let parts: Vec<(Part, PushFunction)> = names.iter().map(|n| load(n)).collect();
        let r = parts
            .iter()
            .map(|(p, _)| p.max_radius())
            .fold(0.0, f64::max);
        let belt_max = 60.0;
        let g = grid(
            (4.0 * r, 12.0 * r, 3),
            &[Pivot::Fixed, Pivot::Rolling { radius: 0.25 * r }],
            &[30.0],
            caps,
        );
        let base = PlanOptions::default();
        let (ok, _) = search(&parts, (&base, Which::Auto), &g, Belt::capped(belt_max), 2);
        let front = pareto_front(&ok);
        assert!(!front.is_empty(), "{names:?}");
        // Each design's belt is the fastest a plain scan finds, to the
        // scan's step (12%), and no scanned design dominates the front.
        for &p in &g {
            let brute = brute_force(&parts, p, belt_max);
            let found = ok.iter().find(|d| d.params == p);
            match (brute, found) {
                (None, None) => {}
                (Some(b), Some(d)) => {
                    assert!(
                        b <= d.parts_per_minute * (1.0 + 1e-9),
                        "{names:?} {p:?}: the scan found {b} parts/min, the search {}",
                        d.parts_per_minute
                    );
                }
                (Some(b), None) => panic!(
                    "{names:?} {p:?}: the scan feeds the parts ({b}/min), the search does not"
                ),
                (None, Some(d)) => {
                    // The search found a belt between the scan's speeds:
                    // every part has a plan there, stable there.
                    for ((part, pf), on) in parts.iter().zip(&d.parts) {
                        let st = analyze(part, pf, &PushStage::of_plan(pf, &on.plan), &d.machine);
                        assert!(st.stable, "{names:?} {p:?}");
                    }
                }
            }
            if let Some(b) = brute {
                for d in &front {
                    let dominates = p.fence_length <= d.params.fence_length
                        && b > d.parts_per_minute * (1.0 + 1e-9)
                        || p.fence_length < d.params.fence_length
                            && b >= d.parts_per_minute * (1.0 + 1e-9);
                    assert!(
                        !dominates,
                        "{names:?}: {p:?} ({b}/min) dominates {:?}",
                        d.params
                    );
                }
            }
        }
    }
}

#[test]
fn each_point_of_the_front_is_valid_and_stable_on_its_own_machine() {
    let parts = vec![load("right_triangle")];
    let r = parts[0].0.max_radius();
    let g = grid(
        (4.0 * r, 12.0 * r, 3),
        &[Pivot::Fixed],
        &[30.0, 60.0],
        &[45.0],
    );
    let (ok, _) = search(
        &parts,
        (&PlanOptions::default(), Which::Auto),
        &g,
        Belt::capped(60.0),
        2,
    );
    let front = pareto_front(&ok);
    assert!(!front.is_empty());
    for d in &front {
        let (part, pf) = &parts[0];
        let plan = &d.parts[0].plan;
        // The plan replays to one orientation on its machine.
        let trace = onejoc::plan::replay::replay_plan(pf, plan);
        assert!(
            matches!(trace.verdict, onejoc::plan::replay::Verdict::Valid),
            "{:?}",
            trace.verdict
        );
        // Every push and return is stable at the design's belt, and
        // evaluating the design again finds the same belt.
        let a = analyze(part, pf, &PushStage::of_plan(pf, plan), &d.machine);
        assert!(a.stable, "{:?}", d.params);
        let again = evaluate(
            &parts,
            (&PlanOptions::default(), Which::Auto),
            d.params,
            Belt::capped(60.0),
        )
        .unwrap();
        assert_eq!(again.machine.belt_speed, d.machine.belt_speed);
    }
}

/// The triangle on a fixed joint, a 217 mm fence, pushes of 60°/s.
fn triangle_design(tilt_cap_deg: f64) -> Params {
    Params {
        fence_length: 217.0,
        pivot: Pivot::Fixed,
        push_speed_deg: 60.0,
        tilt_cap_deg,
    }
}

#[test]
fn a_margin_runs_the_belt_below_the_top_and_every_push_stays_stable() {
    let parts = vec![load("right_triangle")];
    let base = PlanOptions::default();
    let top = evaluate(
        &parts,
        (&base, Which::Auto),
        triangle_design(45.0),
        Belt::capped(60.0),
    )
    .unwrap();
    let belt = Belt {
        max: 60.0,
        margin: 0.1,
    };
    let d = evaluate(&parts, (&base, Which::Auto), triangle_design(45.0), belt).unwrap();
    // The same top; the machine 10% below it, and stable there.
    assert_eq!(d.top_belt_speed, top.machine.belt_speed);
    assert!((d.machine.belt_speed - 0.9 * d.top_belt_speed).abs() < 1e-12);
    let (part, pf) = &parts[0];
    let a = analyze(
        part,
        pf,
        &PushStage::of_plan(pf, &d.parts[0].plan),
        &d.machine,
    );
    assert!(a.stable);
    // A slower belt: the part takes longer.
    assert!(d.parts_per_minute < top.parts_per_minute);
}

#[test]
fn each_tilt_cap_is_kept_by_its_plan() {
    let parts = vec![load("right_triangle")];
    for cap in [30.0, 60.0] {
        let d = evaluate(
            &parts,
            (&PlanOptions::default(), Which::Auto),
            triangle_design(cap),
            Belt::capped(60.0),
        )
        .unwrap();
        let plan = &d.parts[0].plan;
        // The plan was made under the cap (a saved plan carries it), and
        // no tilt exceeds it.
        assert_eq!(plan.options.tilt_cap_deg, cap);
        for st in &plan.stages {
            assert!(st.tilt_angle.to_degrees() <= cap + 1e-9);
        }
        assert!(plan.final_tilt_angle.to_degrees() <= cap + 1e-9);
    }
}

#[test]
fn a_longer_fence_raises_the_binding_push_towards_its_ceiling_and_not_past_it() {
    let parts = vec![load("right_triangle")];
    let mut d = evaluate(
        &parts,
        (&PlanOptions::default(), Which::Auto),
        triangle_design(60.0),
        Belt::capped(60.0),
    )
    .unwrap();
    assert!(d.limited_by.is_some());
    onejoc::design::fence_ceiling(&parts, &mut d);
    let ceiling = d.belt_on_longest_fence.unwrap();
    // The same plan's band on fences 1, 4, 16 and 64 times as long: each
    // top at least the last (a longer fence is stabler), none above the
    // ceiling, the longest within 2% of it.
    let (part, pf) = &parts[0];
    let stages = PushStage::of_plan(pf, &d.parts[0].plan);
    let mut last = 0.0;
    for f in [1.0, 4.0, 16.0, 64.0] {
        let m = onejoc::machine::Machine {
            fence_length: f * d.params.fence_length,
            ..d.machine.clone()
        };
        let top = onejoc::stability::belt_speed_band(part, pf, &stages, &m)
            .1
            .unwrap();
        assert!(top >= last * (1.0 - 1e-6), "fence x{f}: {top} < {last}");
        assert!(
            top <= ceiling * (1.0 + 1e-6),
            "fence x{f}: {top} > {ceiling}"
        );
        last = top;
    }
    assert!(last >= 0.98 * ceiling, "{last} vs {ceiling}");
    // The design's own fence is among them: its top is below the ceiling.
    assert!(d.top_belt_speed <= ceiling * (1.0 + 1e-6));
}
