//! Which planner runs, and why no plan exists when none does.

use super::{Plan, PlanOptions, PlanOutcome, backchain, bfs, robust, uncertain};
use crate::angle::deg;
use crate::angle::round_deg;
use crate::mechanics::PushFunction;

/// Plan with the planner the options call for: breadth-first search under
/// the paper's rule, explaining in words what would work when nothing does.
pub fn plan(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    match bfs::plan_bfs(pf, opts) {
        bfs::BfsResult::Found(p) => PlanOutcome::Plan(*p),
        bfs::BfsResult::Exhausted { states: _ } => PlanOutcome::NotOrientable {
            reason: explain_failure(pf, opts),
        },
        bfs::BfsResult::Cancelled => cancelled(),
        bfs::BfsResult::Limit { states } => PlanOutcome::SearchLimit {
            states,
            // (At minimum range 0 already, backchaining's plan was one the
            // fence's reach refused: no use suggesting it.)
            reason: if opts.min_range_deg > 0.0 {
                format!(
                    "search limit reached after {states} states without a plan; raise --max-states, or plan with --min-range 0 (backchaining, polynomial)"
                )
            } else {
                format!(
                    "search limit reached after {states} states without a plan; raise --max-states"
                )
            },
        },
    }
}

/// The planner for interactive use and the CLI's default: backchaining
/// (polynomial, exact, the same shortest length) for minimum range 0; the
/// most robust shortest plan under the rule otherwise (falling back to the
/// breadth-first search if the robust search hits its state bound).
pub fn plan_auto(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    if let Some(out) = too_many_orientations(pf) {
        return out;
    }
    let out = plan_auto_inner(pf, opts);
    if super::control::cancelled() {
        return cancelled();
    }
    out
}

/// The most stable orientations (modulo symmetry) the planners take: a
/// plan must tell them all apart, each stage costs time in their number
/// times the divergent orientations, and a plan can need as many stages.
/// Parts beyond it are almost always dips a fence cannot feel (an exact
/// CAD circle): a tolerance merges them.
pub const MAX_ORIENTATIONS: usize = 500;

/// The answer for a part with more than [`MAX_ORIENTATIONS`] orientations
/// to tell apart, if it has.
pub fn too_many_orientations(pf: &PushFunction) -> Option<PlanOutcome> {
    let q = pf.classes();
    (q > MAX_ORIENTATIONS).then(|| PlanOutcome::SearchLimit {
        states: 0,
        reason: format!(
            "search limit reached: {q} stable orientations to tell apart, more than the planners take ({MAX_ORIENTATIONS}); most must be dips of the radius function no fence can feel: give the part a geometric tolerance (`tolerance` in the part file, or --part-tolerance; now {})",
            crate::out::sig9(pf.tolerance)
        ),
    })
}

/// What a cancelled planner answers.
fn cancelled() -> PlanOutcome {
    PlanOutcome::SearchLimit {
        states: 0,
        reason: super::control::CANCELLED.to_string(),
    }
}

fn plan_auto_inner(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    if opts.center_radius > 0.0 {
        return uncertain::plan_for_radius(pf, opts);
    }
    if opts.min_range_deg == 0.0 {
        // Backchaining knows orientations only: its plan stands when the
        // fence can execute it, else the search with the reach decides.
        return match backchain::plan_backchain(pf, opts) {
            Ok(p) if !opts.fence_reach || super::reach::plan_ok(pf, &p, opts) => {
                PlanOutcome::Plan(p)
            }
            Ok(_) => plan_most_robust(pf, opts),
            Err(_) => PlanOutcome::NotOrientable {
                reason: explain_failure(pf, opts),
            },
        };
    }
    plan_most_robust(pf, opts)
}

/// The most robust shortest plan as a [`PlanOutcome`].
pub fn plan_most_robust(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    match robust::plan_robust(pf, opts) {
        Ok(r) => {
            let mut p = r.plan;
            p.shortest_plans = Some((r.shortest_plans, r.count_exact));
            PlanOutcome::Plan(p)
        }
        Err(PlanOutcome::SearchLimit { .. }) => plan(pf, opts),
        Err(other) => other,
    }
}

/// States each probe for a machine change may visit (a suggestion, not a
/// verdict).
const QUICK_STATES: usize = 20_000;

/// Why no plan exists under `opts`, and what would work instead.
pub fn explain_failure(pf: &PushFunction, opts: &PlanOptions) -> String {
    if opts.fence_reach {
        let free = PlanOptions {
            fence_reach: false,
            ..opts.clone()
        };
        if let Some(p) = backchain_or_bfs(pf, &free) {
            return super::reach::explain(pf, opts, p.stages.len(), true, |o| {
                bfs::quick_length(pf, o, QUICK_STATES)
            });
        }
    }
    let what = format!(
        "no plan with pushes in {} and {}° minimum range",
        opts.range_text(),
        round_deg(opts.min_range_deg)
    );
    let mut alternatives: Vec<(String, PlanOptions)> = Vec::new();
    let full = PlanOptions {
        push_range_deg: [-180.0, 180.0],
        ..opts.clone()
    };
    if opts.push_range_deg != [-180.0, 180.0] {
        alternatives.push(("with the full range (-180°, 180°)".into(), full.clone()));
    }
    if opts.min_range_deg > 0.0 {
        alternatives.push((
            format!("in {} with minimum range 0°", opts.range_text()),
            PlanOptions {
                min_range_deg: 0.0,
                ..opts.clone()
            },
        ));
    }
    for (label, alt) in &alternatives {
        if let Some(p) = backchain_or_bfs(pf, alt) {
            return format!("{what}; a {}-stage plan exists {label}", p.stages.len());
        }
    }
    // Plans that exist on orientations alone but not on this fence.
    if opts.fence_reach {
        for (label, alt) in &alternatives {
            let free = PlanOptions {
                fence_reach: false,
                ..alt.clone()
            };
            if let Some(p) = backchain_or_bfs(pf, &free) {
                let how = super::reach::explain(pf, alt, p.stages.len(), false, |o| {
                    bfs::quick_length(pf, o, QUICK_STATES)
                });
                return format!(
                    "{what}; a {}-stage plan exists {label} on orientations alone, but {how}",
                    p.stages.len()
                );
            }
        }
    }
    if opts.push_range_deg != [-180.0, 180.0] || opts.min_range_deg > 0.0 {
        let both = PlanOptions {
            push_range_deg: [-180.0, 180.0],
            min_range_deg: 0.0,
            ..opts.clone()
        };
        if let Some(p) = backchain_or_bfs(pf, &both) {
            return format!(
                "{what}; a {}-stage plan exists with the full range (-180°, 180°) and minimum range 0° (its narrowest range is {:.3}°)",
                p.stages.len(),
                p.stages
                    .iter()
                    .map(|s| deg(s.width()))
                    .fold(f64::INFINITY, f64::min)
            );
        }
    }
    what
}

/// A plan under `opts` if one exists, for suggestions: backchaining for
/// minimum range 0 when its plan respects the options' reach, else the
/// search (with the reach: the quick search, which may miss one).
fn backchain_or_bfs(pf: &PushFunction, opts: &PlanOptions) -> Option<Plan> {
    if opts.min_range_deg == 0.0
        && let Ok(p) = backchain::plan_backchain(pf, opts)
        && (!opts.fence_reach || super::reach::plan_ok(pf, &p, opts))
    {
        return Some(p);
    }
    if opts.fence_reach {
        return bfs::quick_plan(pf, opts, QUICK_STATES);
    }
    match bfs::plan_bfs(pf, opts) {
        bfs::BfsResult::Found(p) => Some(*p),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;
    use crate::part::samples::jittered_ngon;

    #[test]
    fn a_search_limit_suggests_minimum_range_0_only_above_it() {
        let part = Part::new("p", &jittered_ngon(7, 40.0, 0.6, 3), None).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        for (min, suggests) in [(5.0, true), (0.0, false)] {
            let opts = PlanOptions {
                min_range_deg: min,
                max_states: 2,
                ..PlanOptions::default()
            };
            let PlanOutcome::SearchLimit { reason, .. } = plan(&pf, &opts) else {
                panic!("min {min}: no search limit at 2 states");
            };
            assert!(reason.starts_with("search limit reached"), "{reason}");
            assert_eq!(reason.contains("--min-range 0"), suggests, "{reason}");
        }
    }
}
