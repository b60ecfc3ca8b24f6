//! Benchmarks of the core: analysis, planners. `cargo bench --bench core`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use onejoc::mechanics::PushFunction;
use onejoc::part::Part;
use onejoc::part::samples::{jittered_ngon, wobbly_circle};
use onejoc::plan::backchain::plan_backchain;
use onejoc::plan::bfs::plan_bfs;
use onejoc::plan::{PlanOptions, plan};

fn analyze(c: &mut Criterion) {
    let verts = wobbly_circle(10_000, 40, 7);
    let part = Part::new("10k", &verts, None).unwrap();
    c.bench_function("analyze/push_function_10k", |b| {
        b.iter(|| PushFunction::from_part(black_box(&part)).unwrap())
    });
    c.bench_function("analyze/validate_and_push_function_10k", |b| {
        b.iter(|| {
            let p = Part::new("10k", black_box(&verts), None).unwrap();
            PushFunction::from_part(&p).unwrap()
        })
    });
}

/// A part with exactly `n` stable edges and no symmetry.
fn part_with_stable(n: usize) -> PushFunction {
    for seed in 0..1000 {
        let v = jittered_ngon(n, 40.0, 0.5, seed);
        let Ok(part) = Part::new("p", &v, None) else {
            continue;
        };
        let pf = PushFunction::from_part(&part).unwrap();
        if pf.stable.len() == n && pf.period_k == 1 {
            return pf;
        }
    }
    panic!("no {n}-stable part");
}

fn bfs(c: &mut Criterion) {
    let mut g = c.benchmark_group("bfs_shipped");
    for name in ["right_triangle", "goldberg_quad", "octagon", "l_bracket"] {
        let part =
            onejoc::part::load_part(std::path::Path::new(&format!("parts/{name}.toml"))).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions::default();
        g.bench_with_input(BenchmarkId::from_parameter(name), &pf, |b, pf| {
            b.iter(|| plan_bfs(black_box(pf), &opts))
        });
    }
    g.finish();
    // The same on orientations alone (no fence reach): what the reach costs.
    let mut g = c.benchmark_group("bfs_shipped_free");
    for name in ["right_triangle", "goldberg_quad", "octagon", "l_bracket"] {
        let part =
            onejoc::part::load_part(std::path::Path::new(&format!("parts/{name}.toml"))).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions {
            fence_reach: false,
            ..PlanOptions::default()
        };
        g.bench_with_input(BenchmarkId::from_parameter(name), &pf, |b, pf| {
            b.iter(|| plan_bfs(black_box(pf), &opts))
        });
    }
    g.finish();
    // The default planner (the most robust shortest plan), with and without.
    let mut g = c.benchmark_group("plan_auto_reach");
    for name in ["right_triangle", "octagon", "plate_dxf"] {
        let part =
            onejoc::part::load_part(std::path::Path::new(&format!("parts/{name}.toml"))).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        for reach in [true, false] {
            let opts = PlanOptions {
                fence_reach: reach,
                ..PlanOptions::default()
            };
            let id = format!("{name}/{}", if reach { "reach" } else { "free" });
            g.bench_with_input(BenchmarkId::from_parameter(id), &pf, |b, pf| {
                b.iter(|| onejoc::plan::plan_auto(black_box(pf), &opts))
            });
        }
    }
    g.finish();
    // One release followed to its landing (the planner's inner check).
    let part = onejoc::part::load_part(std::path::Path::new("parts/octagon.toml")).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    let fence = onejoc::plan::reach::Fence::of(&onejoc::machine::Machine::default(), &pf);
    let x = fence.at_stop(&pf, 0, onejoc::mechanics::Stop::Right);
    for deg in [40.0f64, 150.0] {
        c.bench_function(&format!("reach/landing_octagon_{deg}deg"), |b| {
            b.iter(|| onejoc::plan::reach::landing(black_box(&pf), &fence, 0, x, deg.to_radians()))
        });
    }
    let part = onejoc::default_part();
    let pf = PushFunction::from_part(&part).unwrap();
    c.bench_function("replan/default_part_analyze_and_plan", |b| {
        b.iter(|| {
            let pf = PushFunction::from_part(black_box(&part)).unwrap();
            plan(&pf, &PlanOptions::default())
        })
    });
    let _ = pf;
}

fn backchain(c: &mut Criterion) {
    let opts = PlanOptions {
        min_range_deg: 0.0,
        ..PlanOptions::default()
    };
    let verts = wobbly_circle(1000, 30, 3);
    let pf = PushFunction::from_part(&Part::new("near circle", &verts, None).unwrap()).unwrap();
    eprintln!("near circle: {} stable edges", pf.stable.len());
    c.bench_function("backchain/near_circle_1000", |b| {
        b.iter(|| plan_backchain(black_box(&pf), &opts).unwrap())
    });
    let mut g = c.benchmark_group("backchain_scaling");
    g.sample_size(20);
    for n in [8, 16, 32, 64, 128, 256] {
        let pf = part_with_stable(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &pf, |b, pf| {
            b.iter(|| plan_backchain(black_box(pf), &opts).unwrap())
        });
    }
    g.finish();
}

fn process(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("10k.toml");
    let verts = wobbly_circle(10_000, 40, 7);
    let body: Vec<String> = verts
        .iter()
        .map(|[x, y]| format!("[{x:.9}, {y:.9}]"))
        .collect();
    std::fs::write(&path, format!("vertices = [{}]\n", body.join(", "))).unwrap();
    let exe = env!("CARGO_BIN_EXE_onejoc");
    c.bench_function("process/analyze_json_10k", |b| {
        b.iter(|| {
            let out = std::process::Command::new(exe)
                .args(["analyze", "--json"])
                .arg(&path)
                .output()
                .unwrap();
            assert!(out.status.success());
        })
    });
}

fn uncertain(c: &mut Criterion) {
    use onejoc::part::samples::ridged_d_part;
    let mut g = c.benchmark_group("center_radius");
    g.sample_size(10);
    let mut done = 0;
    for seed in 1..400u64 {
        let Ok(part) = Part::new(
            "p",
            &ridged_d_part(300, 11 + (seed % 3) as usize, seed),
            None,
        ) else {
            continue;
        };
        let pf = PushFunction::from_part(&part).unwrap();
        if pf.stable.len() != 12 || pf.period_k != 1 {
            continue;
        }
        let largest = onejoc::plan::uncertain::largest_radius(&pf, &PlanOptions::default());
        if largest <= 0.0 {
            continue;
        }
        let opts = PlanOptions {
            center_radius: 0.5 * largest,
            ..PlanOptions::default()
        };
        g.bench_function(format!("plan_12_stable_edges_seed{seed}"), |b| {
            b.iter(|| onejoc::plan::uncertain::plan_for_radius(black_box(&pf), &opts))
        });
        done += 1;
        if done == 3 {
            break;
        }
    }
    g.finish();
}

/// CAD import (issue 17): real drawings, and a perforated plate of 20,000
/// holes (the hole checks and the loop nesting are near-linear).
fn import(c: &mut Criterion) {
    use onejoc::part::import::{Format, ImportOptions, import};
    let o = ImportOptions::default();
    for (name, path, format) in [
        ("bracket_svg", "parts/bracket.svg", Format::Svg),
        (
            "prusa_front_plate_dxf",
            "tests/cad/prusa/MK3-front-plate.dxf",
            Format::Dxf,
        ),
        (
            "boxes_rectangular_wall_svg",
            "tests/cad/boxes.py/RectangularWall.svg",
            Format::Svg,
        ),
    ] {
        let bytes = std::fs::read(path).unwrap();
        let o = ImportOptions {
            pick: (name == "boxes_rectangular_wall_svg").then_some(1),
            ..o.clone()
        };
        c.bench_function(&format!("import/{name}"), |b| {
            b.iter(|| import(&bytes, format, &o).unwrap())
        });
    }
    let mut svg = String::from(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="1000mm" height="500mm" viewBox="0 0 1000 500"><rect width="1000" height="500" fill="none" stroke="black"/>"#,
    );
    for i in 0..200 {
        for j in 0..100 {
            svg.push_str(&format!(
                r#"<circle cx="{:.2}" cy="{:.2}" r="1.5" fill="none" stroke="black"/>"#,
                5.0 + i as f64 * 4.95,
                5.0 + j as f64 * 4.9
            ));
        }
    }
    svg.push_str("</svg>");
    let mut g = c.benchmark_group("import_large");
    g.sample_size(10);
    g.bench_function("perforated_plate_20k_holes", |b| {
        b.iter(|| {
            let imp = import(svg.as_bytes(), Format::Svg, &o).unwrap();
            assert_eq!(imp.holes.len(), 20_000);
        })
    });
    g.finish();
}

criterion_group!(benches, analyze, bfs, backchain, process, uncertain, import);
criterion_main!(benches);
