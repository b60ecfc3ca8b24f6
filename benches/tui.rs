//! Dashboard benchmarks: one frame of a 1,000-vertex part at 200x60 into a
//! TestBackend. `cargo bench --bench tui`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use onejoc::part::Part;
use onejoc::part::samples::{jittered_ngon, ridged_d_part};
use onejoc::plan::PlanOptions;
use onejoc::tui::app::{App, Init, Msg};
use onejoc::tui::view;
use onejoc::tui::{open, send};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn frame(c: &mut Criterion) {
    // A 1,000-vertex part with a plan under the paper's rule.
    let mut app = (1..200)
        .find_map(|seed| {
            let part = Part::new("D 1000", &ridged_d_part(1000, 8, seed), None).ok()?;
            let app = open(Init::new(part, None, PlanOptions::default())).ok()?;
            (app.shown.as_ref()?.trace.stages.len() >= 3).then_some(app)
        })
        .unwrap();
    send(&mut app, Msg::Resize(200, 60));
    eprintln!(
        "1000-vertex part: {} stable edges, {} steps",
        app.pf.stable.len(),
        app.steps().len()
    );
    let Ok(mut term) = Terminal::new(TestBackend::new(200, 60));
    c.bench_function("tui/frame_1000_vertices_200x60", |b| {
        b.iter(|| {
            term.draw(|f| view(black_box(&app), f)).unwrap();
        })
    });
    let step = app.steps().len() / 2;
    send(&mut app, Msg::Seek { step, phase: 0.5 });
    c.bench_function("tui/frame_1000_vertices_200x60_mid_step", |b| {
        b.iter(|| {
            term.draw(|f| view(black_box(&app), f)).unwrap();
        })
    });
    // A plan of 20+ stages (minimum range 0, backchaining).
    let mut long = open(Init::new(
        Part::new("24-gon", &jittered_ngon(24, 40.0, 0.5, 1), None).unwrap(),
        None,
        PlanOptions {
            min_range_deg: 0.0,
            ..PlanOptions::default()
        },
    ))
    .unwrap();
    send(&mut long, Msg::Resize(200, 60));
    eprintln!(
        "24-gon: {} stages",
        long.shown.as_ref().map_or(0, |s| s.trace.stages.len())
    );
    let step = long.steps().len() / 2;
    send(&mut long, Msg::Seek { step, phase: 1.0 });
    c.bench_function("tui/frame_20plus_stages_200x60", |b| {
        b.iter(|| {
            term.draw(|f| view(black_box(&long), f)).unwrap();
        })
    });
    let tri: App = open(Init::new(
        onejoc::default_part(),
        None,
        PlanOptions::default(),
    ))
    .unwrap();
    c.bench_function("tui/frame_default_part_120x40", |b| {
        let Ok(mut t) = Terminal::new(TestBackend::new(120, 40));
        b.iter(|| {
            t.draw(|f| view(black_box(&tri), f)).unwrap();
        })
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
