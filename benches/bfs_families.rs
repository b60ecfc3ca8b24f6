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
    println!("stable edges | parts | median over parts | fastest | slowest | median stages");
    for n in [8usize, 12, 16, 20, 24] {
        if filter
            .as_ref()
            .is_some_and(|f| !n.to_string().contains(f.as_str()))
        {
            continue;
        }
        let mut per_part = Vec::new();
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
            per_part.push(median(&mut runs));
        }
        stages.sort_unstable();
        let k = per_part.len();
        let m = median(&mut per_part);
        println!(
            "{n:>12} | {k:>5} | {:>14.2} ms | {:>5.2} ms | {:>7.1} ms | {}",
            m.as_secs_f64() * 1e3,
            per_part[0].as_secs_f64() * 1e3,
            per_part[k - 1].as_secs_f64() * 1e3,
            stages[k / 2]
        );
    }
}
