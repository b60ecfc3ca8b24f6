//! `onejoc design`'s report: the Pareto front of throughput against fence
//! length, what limits each design's belt, and the designs rejected.

use serde::Serialize;

use crate::design::{Design, Rejected};
use crate::machine::Pivot;
use crate::mechanics::PushFunction;
use crate::part::Part;

/// The JSON report.
#[derive(Serialize)]
struct Report<'a> {
    evaluated: usize,
    front: &'a [Design],
    rejected: &'a [Rejected],
}

/// The front and the rejected designs as JSON.
pub fn json(front: &[Design], rejected: &[Rejected], evaluated: usize) -> String {
    super::json(&Report {
        evaluated,
        front,
        rejected,
    })
}

fn pivot_words(p: Pivot) -> String {
    match p {
        Pivot::Fixed => "fixed".to_string(),
        Pivot::Rolling { radius } => format!("rolling r {radius:.1}"),
    }
}

/// The front as a table, with what limits each design and why designs were
/// rejected.
pub fn text(
    parts: &[(Part, PushFunction)],
    (front, all): (&[Design], &[Design]),
    rejected: &[Rejected],
    evaluated: usize,
) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let names: Vec<&str> = parts.iter().map(|(p, _)| p.name.as_str()).collect();
    let _ = writeln!(
        s,
        "{}: {} designs tried, {} feed {}, {} on the front (every push and tilt return stable for every pressure distribution)",
        names.join(", "),
        evaluated,
        evaluated - rejected.len(),
        if parts.len() == 1 { "it" } else { "them all" },
        front.len()
    );
    if front.is_empty() {
        // The longest fence's reasons say most (a short fence is rejected
        // for being short).
        let longest = rejected
            .iter()
            .map(|r| r.params.fence_length)
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "no design feeds the parts; on the longest fence tried (--json lists every design):"
        );
        for r in rejected
            .iter()
            .filter(|r| r.params.fence_length == longest)
            .take(6)
        {
            let _ = writeln!(
                s,
                "  fence {:.0} mm, {}, push {}°/s: {}",
                r.params.fence_length,
                pivot_words(r.params.pivot),
                r.params.push_speed_deg,
                r.reason
            );
        }
        return s;
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "  {:>8}  {:<16} {:>7}  {:>10}  {:>9}  {:>8}  {:>9}  limited by",
        "fence", "pivot", "push", "belt", "cycle", "parts/min", "trials"
    );
    for d in front {
        let m = &d.machine;
        let cycle = d.parts.iter().map(|p| p.cycle_s).fold(0.0, f64::max);
        let why = match &d.limited_by {
            None if d.limit == crate::design::Limit::Reach => {
                "the reach: a faster belt leaves no plan the machine can execute".to_string()
            }
            None => "the belt cap".to_string(),
            Some((i, b)) => {
                let what = if b.final_tilt {
                    "final tilt's return".to_string()
                } else {
                    format!("stage {} {}", b.stage, b.motion.as_str())
                };
                let who = if parts.len() > 1 {
                    format!("{}: ", parts[*i].0.name)
                } else {
                    String::new()
                };
                format!("{who}{what} from {:.1}°", b.orientation_deg)
            }
        };
        // The trials' successes, the worst part's.
        let trials = d
            .parts
            .iter()
            .filter_map(|p| p.trials)
            .min_by_key(|t| t[1])
            .map_or("-".to_string(), |[n, ok]| format!("{ok}/{n}"));
        let _ = writeln!(
            s,
            "  {:>5.0} mm  {:<16} {:>4.0}°/s  {:>5.2} mm/s  {:>7.1} s  {:>9.2}  {trials:>9}  {why}",
            d.params.fence_length,
            pivot_words(d.params.pivot),
            d.params.push_speed_deg,
            m.belt_speed,
            cycle,
            d.parts_per_minute,
        );
    }
    let best = front
        .iter()
        .max_by(|a, b| a.parts_per_minute.total_cmp(&b.parts_per_minute));
    if let Some((longest, faster)) = best.and_then(|b| crate::design::longer_fence_costs(all, b)) {
        let _ = writeln!(
            s,
            "\nlonger fences (to {:.0} mm) feed {} too{}, but fewer parts a minute ({:.2} at {:.0} mm): a tilt's hold waits for a slide along the whole fence",
            longest.params.fence_length,
            if parts.len() == 1 { "it" } else { "them" },
            if faster { " at faster belts" } else { "" },
            longest.parts_per_minute,
            longest.params.fence_length
        );
    }
    let _ = writeln!(
        s,
        "\n(tilts at {}°/s; trials: of 1000 kinematic runs from random starts, every push and return checked strictly; the belt is the fastest every push and tilt return is stable at, no margin: run the machine a little slower)",
        front[0].machine.tilt_speed_deg
    );
    s
}
