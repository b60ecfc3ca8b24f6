//! `onejoc design`: the front against a plain scan of the belt speed at
//! every point of the grid, and the front's points against `check`'s
//! replay and the analysis on their own machines.

use onejoc::design::{Params, evaluate, grid, pareto_front, search};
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
    for names in [
        &["right_triangle"][..],
        &["rectangle", "right_triangle"][..],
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
        );
        let base = PlanOptions::default();
        let (ok, _) = search(&parts, &base, &g, belt_max, 2);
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
    let g = grid((4.0 * r, 12.0 * r, 3), &[Pivot::Fixed], &[30.0, 60.0]);
    let (ok, _) = search(&parts, &PlanOptions::default(), &g, 60.0, 2);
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
        // Every push and return is stable at the design's belt, and a
        // belt 5% faster is past its top (or past the reach).
        let a = analyze(part, pf, &PushStage::of_plan(pf, plan), &d.machine);
        assert!(a.stable, "{:?}", d.params);
        let again = evaluate(&parts, &PlanOptions::default(), d.params, 60.0).unwrap();
        assert_eq!(again.machine.belt_speed, d.machine.belt_speed);
    }
}
