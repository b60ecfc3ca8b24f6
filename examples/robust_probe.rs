use onejoc::mechanics::PushFunction;
use onejoc::part::Part;
use onejoc::part::samples::ridged_d_part;
use onejoc::plan::PlanOptions;
use onejoc::plan::bfs::{BfsResult, plan_bfs};
use onejoc::plan::robust::plan_robust;
fn main() {
    let mut found = 0;
    let mut ratios = vec![];
    for seed in 1..3000u64 {
        let n = 12;
        let v = ridged_d_part(300, n - 1 + (seed % 3) as usize, seed);
        let Ok(part) = Part::new("p", &v, None) else { continue };
        let Ok(pf) = PushFunction::from_part(&part) else { continue };
        if pf.stable.len() != n || pf.period_k != 1 { continue }
        let opts = PlanOptions::default();
        let t = std::time::Instant::now();
        let BfsResult::Found(p) = plan_bfs(&pf, &opts) else { continue };
        let tb = t.elapsed();
        let t = std::time::Instant::now();
        let r = plan_robust(&pf, &opts).unwrap();
        let tr = t.elapsed();
        println!("seed {seed}: {} stages; bfs {:?} robust {:?} ({} plans) range {:.2} vs {:.2}", p.stages.len(), tb, tr, r.shortest_plans, r.robustness.range_deg,
            onejoc::plan::robust::robustness(&pf, &p).range_deg);
        ratios.push(tr.as_secs_f64() / tb.as_secs_f64());
        found += 1;
        if found >= 10 { break }
    }
    ratios.sort_by(f64::total_cmp);
    println!("median ratio {:.2}", ratios[ratios.len()/2]);
}
