//! Stable-push benchmarks. `cargo bench --bench stability`.
//!
//! The figure: the top belt speed of a 4-stage plan for a 50-vertex
//! part, on two parts.
//!
//! - `comb`: a jittered pentagon (seed 7) with 44 vertices of inward teeth
//!   along one side and a notch in another: 50 vertices, 5 on the hull, 5
//!   stable edges, a 4-stage plan with 14 (push, orientation) cases, on the
//!   default machine.
//! - `ridged`: `ridged_d_part(61, 2, 5)` (its flat cut merges eleven
//!   vertices: 50 remain, all on the hull, 25 stable edges), planned with
//!   the default options. Its short edges need a long fence even with the
//!   belt stopped (the default 8 radii holds none of them: the top speed
//!   there is 0, found in about 1 ms), so the machine is the default one
//!   with a 100 m fence, on which the top speed is 21 mm/s.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point2;
use onejoc::machine::Machine;
use onejoc::mechanics::PushFunction;
use onejoc::mechanics::stable_push::PushConfig;
use onejoc::part::Part;
use onejoc::plan::{PlanOptions, PlanOutcome, plan_auto};
use onejoc::stability::{PushStage, analyze, top_belt_speed};

/// The `comb` part (module docs).
fn comb() -> Vec<[f64; 2]> {
    let sides = 5;
    let hull = onejoc::part::samples::jittered_ngon(sides, 40.0, 0.7, 7);
    let mut v = Vec::new();
    for i in 0..sides {
        let (a, b) = (hull[i], hull[(i + 1) % sides]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        // Inward (left of a CCW side) unit normal.
        let n = [-d[1] / len, d[0] / len];
        let at = |s: f64, depth: f64| {
            [
                a[0] + d[0] * s + n[0] * depth,
                a[1] + d[1] * s + n[1] * depth,
            ]
        };
        v.push(a);
        if i == 0 {
            for t in 0..22 {
                v.push(at((t as f64 + 0.3) / 22.0, 1.0));
                v.push(at((t as f64 + 0.7) / 22.0, 5.0));
            }
        }
        if i == 2 {
            v.push(at(0.5, 2.0));
        }
    }
    v
}

fn planned(v: &[[f64; 2]]) -> (Part, PushFunction, Vec<PushStage>) {
    let part = Part::new("bench", v, None).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    let PlanOutcome::Plan(p) = plan_auto(&pf, &PlanOptions::default()) else {
        panic!("no plan")
    };
    assert_eq!(part.outline.len(), 50);
    assert_eq!(p.stages.len(), 4);
    let stages = PushStage::of_plan(&pf, &p);
    (part, pf, stages)
}

/// The figure and the full report, for one plan on one machine.
fn plan_benches(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    part: &Part,
    pf: &PushFunction,
    stages: &[PushStage],
    m: &Machine,
) {
    g.sample_size(20);
    g.bench_function("top_belt_speed_4_stage_50_vertex", |b| {
        b.iter(|| top_belt_speed(black_box(part), pf, stages, m))
    });
    g.bench_function("full_report_4_stage_50_vertex", |b| {
        b.iter(|| analyze(black_box(part), pf, stages, m))
    });
}

fn comb_bench(c: &mut Criterion) {
    let (part, pf, stages) = planned(&comb());
    let m = Machine::default();
    let cases: usize = stages.iter().map(|s| s.possible.len()).sum();
    eprintln!(
        "comb: {} hull vertices, {cases} cases, top belt speed {:?}",
        pf.hull.len(),
        top_belt_speed(&part, &pf, &stages, &m)
    );
    let mut g = c.benchmark_group("stability_comb");
    plan_benches(&mut g, &part, &pf, &stages, &m);
    g.finish();
}

fn stability(c: &mut Criterion) {
    let (part, pf, stages) = planned(&onejoc::part::samples::ridged_d_part(61, 2, 5));
    // Its shortest edges need about 66 m of fence at a standstill (beyond
    // the analysis's cap of a thousand radii): run it on 100 m.
    let m = Machine {
        fence_length: 1e5,
        ..Machine::default()
    };
    let cases: usize = stages.iter().map(|s| s.possible.len()).sum();
    eprintln!(
        "4 stages, {cases} (push, orientation) cases, fence {:.0}, top belt speed {:?}",
        m.fence_length,
        top_belt_speed(&part, &pf, &stages, &m)
    );
    let mut g = c.benchmark_group("stability_ridged");
    plan_benches(&mut g, &part, &pf, &stages, &m);
    let cfg = PushConfig::new(&part, &pf, pf.stable[0].edge, stages[0].stop);
    let near = Point2::new(-3.0 * cfg.r_max, 0.3 * cfg.r_max);
    g.bench_function("exact_test_one_center", |b| {
        b.iter(|| cfg.exact(black_box(near), 1.0))
    });
    g.bench_function("conservative_test_one_center", |b| {
        b.iter(|| cfg.conservative(black_box(near), 1.0))
    });
    g.bench_function("config_setup", |b| {
        b.iter(|| PushConfig::new(black_box(&part), &pf, pf.stable[0].edge, stages[0].stop))
    });
    g.finish();
}

criterion_group!(benches, comb_bench, stability);
criterion_main!(benches);
