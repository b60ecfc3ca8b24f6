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
    g.finish();
}

criterion_group!(benches, trials_bench);
criterion_main!(benches);
