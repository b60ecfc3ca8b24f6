//! The breadth-first planner on families of random parts with a given number
//! of stable edges: per part the median of repeated runs, then the median
//! and spread over parts. `cargo bench --bench bfs_families`.

use std::time::{Duration, Instant};

use onejoc::mechanics::PushFunction;
use onejoc::part::Part;
use onejoc::part::samples::ridged_d_part;
use onejoc::plan::PlanOptions;
use onejoc::plan::bfs::{BfsResult, plan_bfs};

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument is a filter.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    println!(
        "stable edges | parts | BFS median over parts | fastest | slowest | median stages | robust median | robust/BFS median ratio"
    );
    for n in [8usize, 12, 16, 20, 24] {
        if filter
            .as_ref()
            .is_some_and(|f| !n.to_string().contains(f.as_str()))
        {
            continue;
        }
        let mut per_part = Vec::new();
        let mut robust = Vec::new();
        let mut ratios: Vec<f64> = Vec::new();
        let mut stages = Vec::new();
        let mut seed = 0u64;
        while per_part.len() < 15 && seed < 100_000 {
            seed += 1;
            let v = ridged_d_part(300, n - 1 + (seed % 3) as usize, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let Ok(pf) = PushFunction::from_part(&part) else {
                continue;
            };
            if pf.stable.len() != n || pf.period_k != 1 {
                continue;
            }
            let opts = PlanOptions::default();
            let BfsResult::Found(p) = plan_bfs(&pf, &opts) else {
                continue;
            };
            stages.push(p.stages.len());
            let mut runs: Vec<Duration> = (0..7)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(plan_bfs(&pf, &opts));
                    t.elapsed()
                })
                .collect();
            let bfs_t = median(&mut runs);
            per_part.push(bfs_t);
            let mut runs: Vec<Duration> = (0..7)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(onejoc::plan::robust::plan_robust(&pf, &opts).ok());
                    t.elapsed()
                })
                .collect();
            let rob_t = median(&mut runs);
            robust.push(rob_t);
            ratios.push(rob_t.as_secs_f64() / bfs_t.as_secs_f64());
        }
        stages.sort_unstable();
        let k = per_part.len();
        let m = median(&mut per_part);
        let rm = median(&mut robust);
        ratios.sort_by(f64::total_cmp);
        println!(
            "{n:>12} | {k:>5} | {:>14.2} ms | {:>5.2} ms | {:>7.1} ms | {} | {:>8.2} ms | {:.2}",
            m.as_secs_f64() * 1e3,
            per_part[0].as_secs_f64() * 1e3,
            per_part[k - 1].as_secs_f64() * 1e3,
            stages[k / 2],
            rm.as_secs_f64() * 1e3,
            ratios[k / 2]
        );
    }
}
