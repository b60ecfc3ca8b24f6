//! `onejoc design`'s report: the Pareto front of throughput against fence
//! length, what limits each design's belt, and the designs rejected.

use serde::Serialize;

use super::export::{limit_words, pivot_words};
use crate::design::{Design, Rejected};
use crate::mechanics::PushFunction;
use crate::part::Part;

/// The JSON report.
#[derive(Serialize)]
struct Report<'a> {
    evaluated: usize,
    front: &'a [Design],
    feeding: &'a [Design],
    rejected: &'a [Rejected],
}

/// The front, every design that feeds the parts (the front's among them)
/// and the rejected designs as JSON.
pub fn json(
    (front, feeding): (&[Design], &[Design]),
    rejected: &[Rejected],
    evaluated: usize,
) -> String {
    super::json(&Report {
        evaluated,
        front,
        feeding,
        rejected,
    })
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
        // Each reason once, with how many designs give it.
        let mut reasons: Vec<(&Rejected, usize)> = Vec::new();
        for r in rejected.iter().filter(|r| r.params.fence_length == longest) {
            match reasons.iter_mut().find(|(q, _)| q.reason == r.reason) {
                Some((_, n)) => *n += 1,
                None => reasons.push((r, 1)),
            }
        }
        for (r, n) in reasons.iter().take(6) {
            let _ = writeln!(
                s,
                "  fence {:.0} mm, {}, push {}°/s, tilt cap {}°{}: {}",
                r.params.fence_length,
                pivot_words(r.params.pivot),
                r.params.push_speed_deg,
                r.params.tilt_cap_deg,
                if *n > 1 {
                    format!(" (and {} more)", n - 1)
                } else {
                    String::new()
                },
                r.reason
            );
        }
        if reasons.len() > 6 {
            let _ = writeln!(s, "  ... {} more reasons", reasons.len() - 6);
        }
        return s;
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "  {:>8}  {:<16} {:>7}  {:>4}  {:>10}  {:>9}  {:>8}  {:>9}  limited by",
        "fence", "pivot", "push", "tilt", "belt", "cycle", "parts/min", "trials"
    );
    for d in front {
        let m = &d.machine;
        let cycle = d.parts.iter().map(|p| p.cycle_s).fold(0.0, f64::max);
        let why = limit_words(parts, d);
        // The trials' successes, the worst part's.
        let trials = d
            .parts
            .iter()
            .filter_map(|p| p.trials)
            .min_by_key(|t| t[1])
            .map_or("-".to_string(), |[n, ok]| format!("{ok}/{n}"));
        let _ = writeln!(
            s,
            "  {:>5.0} mm  {:<16} {:>4.0}°/s  {:>3.0}°  {:>5.2} mm/s  {:>7.1} s  {:>9.2}  {trials:>9}  {why}",
            d.params.fence_length,
            pivot_words(d.params.pivot),
            d.params.push_speed_deg,
            d.params.tilt_cap_deg,
            m.belt_speed,
            cycle,
            d.parts_per_minute,
        );
    }
    let best = crate::design::fastest(front);
    if let Some(b) = best
        && b.limited_by.is_some()
        && let Some(ceiling) = b.belt_on_longest_fence
    {
        let top = b.top_belt_speed;
        let why = limit_words(parts, b);
        if ceiling < 1.25 * top {
            let _ = writeln!(
                s,
                "\na longer fence hardly helps the fastest design's belt: on any fence its plan's {why} is stable only up to {ceiling:.2} mm/s ({top:.2} on this fence): the belt drags the part down the fence once it is steep, so only a slower belt (or a faster push) helps"
            );
        } else {
            let _ = writeln!(
                s,
                "\non a longer fence the fastest design's plan could run its belt up to {ceiling:.2} mm/s ({top:.2} on this fence, set by {why})"
            );
        }
    }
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
    let d0 = &front[0];
    let margin = if d0.machine.belt_speed < d0.top_belt_speed {
        format!(
            "the belt is {:.0}% below the fastest every push and tilt return is stable at (--margin)",
            100.0 * (1.0 - d0.machine.belt_speed / d0.top_belt_speed)
        )
    } else {
        "the belt is the fastest every push and tilt return is stable at, no margin: --margin 10 runs it 10% slower".to_string()
    };
    let _ = writeln!(
        s,
        "\n(tilts at {}°/s, tilt: the plans' tilt cap; trials: of 1000 kinematic runs from random starts, every push and return checked strictly; {margin})",
        d0.machine.tilt_speed_deg
    );
    s
}
