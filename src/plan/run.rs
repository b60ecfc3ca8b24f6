//! Running a planner as the command line names it (`--planner`), shared by
//! `plan`, `batch`, `export` and the dashboard's callers.

use crate::mechanics::PushFunction;

use super::{PlanOptions, PlanOutcome, backchain};

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    /// Backchaining for minimum range 0, the most robust shortest plan
    /// under the rule otherwise.
    Auto,
    /// The most robust of the shortest plans under the rule.
    Robust,
    /// Breadth-first search under the paper's rule.
    Bfs,
    /// Goldberg's backchaining (minimum range 0 only).
    Backchain,
}

/// Plan `pf` under `opts` with `which`; an error for options out of range,
/// a fence shorter than the part, or backchaining with a minimum range.
pub fn run(pf: &PushFunction, opts: &PlanOptions, which: Which) -> Result<PlanOutcome, String> {
    opts.validate().map_err(|e| e.to_string())?;
    crate::limits::fence_fits(&opts.machine, super::reach::max_radius(pf))?;
    if let Some(out) = super::search::too_many_orientations(pf) {
        return Ok(out);
    }
    let backchain = || match backchain::plan_backchain(pf, opts) {
        Ok(p) if !opts.fence_reach || super::reach::plan_ok(pf, &p, opts) => PlanOutcome::Plan(p),
        Ok(p) => PlanOutcome::NotOrientable {
            reason: format!(
                "backchaining plans on orientations alone, and this machine cannot execute its {} ({}); plan with --planner auto or bfs (they respect the fence's reach), or --ignore-reach",
                super::stages_word(p.stages.len()),
                super::replay::replay_plan(pf, &p)
                    .verdict
                    .broken()
                    .map_or_else(String::new, ToString::to_string)
            ),
        },
        Err(_) => PlanOutcome::NotOrientable {
            reason: super::explain_failure(pf, opts),
        },
    };
    Ok(match which {
        Which::Backchain => {
            if opts.min_range_deg != 0.0 {
                return Err("backchaining plans with minimum range 0: add --min-range 0".into());
            }
            backchain()
        }
        Which::Bfs => super::plan(pf, opts),
        Which::Auto => super::plan_auto(pf, opts),
        Which::Robust => super::plan_most_robust(pf, opts),
    })
}
