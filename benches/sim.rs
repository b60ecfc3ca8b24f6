//! Simulation benchmarks. `cargo bench --bench sim`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use onejoc::mechanics::PushFunction;
use onejoc::plan::{PlanOptions, PlanOutcome, plan};
use onejoc::sim::trials::{Noise, trials};
use onejoc::sim::{Machine, Program};

fn trials_bench(c: &mut Criterion) {
    let part = onejoc::default_part();
    let pf = PushFunction::from_part(&part).unwrap();
    let PlanOutcome::Plan(p) = plan(&pf, &PlanOptions::default()) else {
        panic!()
    };
    let m = Machine::default();
    let prog = Program::of_plan(&part, &pf, &p, &m);
    let mut g = c.benchmark_group("sim");
    g.sample_size(10);
    g.bench_function("100k_trials_right_triangle_noise_free", |b| {
        b.iter(|| {
            trials(
                black_box(&part),
                &pf,
                &prog,
                &m,
                Noise::default(),
                100_000,
                7,
            )
        })
    });
    let noise = Noise {
        push_deg: 2.0,
        tilt_deg: 1.0,
        center_mm: 0.5,
        ..Noise::default()
    };
    g.bench_function("100k_trials_right_triangle_with_noise", |b| {
        b.iter(|| trials(black_box(&part), &pf, &prog, &m, noise, 100_000, 7))
    });
    // As `onejoc simulate` runs them by default: every push checked
    // against V_stable (counted, not failed, so every trial runs to its
    // end).
    let mut checked = prog.clone();
    checked.check_pushes(&part, &pf, &m, false);
    g.bench_function("100k_trials_right_triangle_pushes_checked", |b| {
        b.iter(|| {
            trials(
                black_box(&part),
                &pf,
                &checked,
                &m,
                Noise::default(),
                100_000,
                7,
            )
        })
    });
    g.finish();
}

/// The physics: one trial of the triangle's plan (one core), 20 on both
/// cores, and the paper's protocol (2 parts x 20 trials, default fence
/// friction).
fn physics_bench(c: &mut Criterion) {
    use onejoc::sim::physics::{DEFAULT_BELT_FRICTION, DEFAULT_FENCE_FRICTION, Physics, Pressure};
    use onejoc::sim::trials::{Bench, Model, one_trial_on, trial_seed, trials_on};
    let part = onejoc::default_part();
    let pf = PushFunction::from_part(&part).unwrap();
    let PlanOutcome::Plan(p) = plan(&pf, &PlanOptions::default()) else {
        panic!()
    };
    let m = Machine::default();
    let prog = Program::of_plan(&part, &pf, &p, &m);
    let phys = Physics::default();
    let bench = Bench::new(&part, &pf, &prog, &m, Model::Physics(phys)).unwrap();
    let mut g = c.benchmark_group("physics");
    g.sample_size(10);
    let mut i = 0;
    g.bench_function("one_trial_right_triangle", |b| {
        b.iter(|| {
            i += 1;
            one_trial_on(
                black_box(&part),
                &pf,
                &prog,
                &m,
                Noise::default(),
                &bench,
                trial_seed(1, i % 64),
                false,
            )
        })
    });
    g.bench_function("20_trials_right_triangle", |b| {
        b.iter(|| {
            trials_on(
                black_box(&part),
                &pf,
                &prog,
                &m,
                Noise::default(),
                &bench,
                20,
                1,
                &|| {},
            )
        })
    });
    g.bench_function("paper_protocol_2_parts_x_20_trials", |b| {
        b.iter(|| {
            onejoc::sim::experiment::run(
                20,
                1,
                &[DEFAULT_FENCE_FRICTION],
                DEFAULT_BELT_FRICTION,
                Pressure::Uniform,
                &|| {},
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, trials_bench, physics_bench);
criterion_main!(benches);
