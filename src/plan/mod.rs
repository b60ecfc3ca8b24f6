//! Planners: shortest sensorless plans of tilts, stable pushes and catches
//! (the paper's Section 4.2; DOMAIN.md, "A plan" and "The planner's rule").
//!
//! A plan is an initial catch, then stages of (tilt towards the stop the push
//! needs, stable push `alpha`, catch), then a final tilt. The state is the set
//! of stable orientations the part may be in, modulo the symmetry period.

pub mod backchain;
pub mod bfs;
pub mod check;
pub mod control;
pub mod file;
pub mod options;
pub mod program;
pub mod reach;
pub mod replay;
pub mod report;
pub mod robust;
mod rule;
pub mod run;
mod search;
pub mod set;
mod sweep;
pub mod tolerance;
pub mod uncertain;

use serde::Serialize;

use crate::angle::{out_deg, out_deg_signed};
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::TiltDir;
pub use options::{PlanOptions, Preset};
pub(crate) use rule::edge_warnings;
pub use rule::{
    actions, allowed_range, apply, assemble, build_stage, equivalence_ranges, final_tilt, members,
    range_containing, stage_tilt, tilt_for_push,
};
pub use search::{explain_failure, plan, plan_auto, plan_most_robust};
pub use set::ClassSet;
pub use sweep::{Sweeper, successors};

/// A range narrower than this (degrees) is flagged: the push must be precise.
pub const NARROW_RANGE_DEG: f64 = 10.0;
/// A tilt below this (degrees) is flagged: sliding may not finish (Section 5).
pub const SMALL_TILT_DEG: f64 = 10.0;
/// An edge whose center foot lies within this fraction of an end is flagged
/// as nearly unstable (Section 5: such edges let the part rotate in tilts).
pub const NEARLY_UNSTABLE_MARGIN: f64 = 0.1;

/// Which planner produced a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// Breadth-first search under the paper's rule.
    Bfs,
    /// Goldberg's backchaining over arcs (minimum range 0).
    Backchain,
    /// The most robust of the shortest plans under the rule.
    Robust,
}

/// A warning on a stage or on the final tilt.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// The equivalence range is narrow.
    NarrowRange { width_deg: f64 },
    /// The tilt is small: sliding to the stop may not finish.
    SmallTilt { tilt_deg: f64 },
    /// A possible resting edge is nearly unstable.
    NearlyUnstable { orientation_deg: f64, margin: f64 },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NarrowRange { width_deg } => {
                write!(
                    f,
                    "narrow push range ({width_deg:.2}°): the push must be precise"
                )
            }
            Warning::SmallTilt { tilt_deg } => {
                write!(
                    f,
                    "small tilt ({tilt_deg:.2}°): sliding to the stop may not finish"
                )
            }
            Warning::NearlyUnstable {
                orientation_deg,
                margin,
            } => write!(
                f,
                "nearly unstable edge at {orientation_deg:.2}° (center foot {:.0}% from an end)",
                margin * 100.0
            ),
        }
    }
}

/// One stage: tilt, stable push, catch.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Push angle, radians, CCW positive.
    pub push: f64,
    /// The equivalence range holding the push, radians (intersected with the
    /// allowed push range).
    pub range: (f64, f64),
    /// Tilt before the push (CW to the right stop before a CCW push).
    pub tilt: TiltDir,
    /// Tilt angle, radians: the smallest tilt limit over the possible edges,
    /// capped.
    pub tilt_angle: f64,
    /// Possible orientations before the stage (stable edge indices, one per
    /// symmetry class).
    pub before: Vec<usize>,
    /// Possible orientations after the catch.
    pub after: Vec<usize>,
    /// Smallest distance from any possible `s - alpha` to a divergent
    /// orientation, radians.
    pub clearance: f64,
    /// Smallest stability margin of the possible edges.
    pub margin: f64,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

impl Stage {
    /// Width of the equivalence range, radians.
    pub fn width(&self) -> f64 {
        self.range.1 - self.range.0
    }
}

/// A sensorless plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The options it was planned under.
    pub options: PlanOptions,
    /// Which planner made it.
    pub planner: Planner,
    /// The possible orientations after the initial catch (one per class).
    pub initial: Vec<usize>,
    /// The stages.
    pub stages: Vec<Stage>,
    /// The final orientation (stable edge index).
    pub final_stable: usize,
    /// The final tilt.
    pub final_tilt: TiltDir,
    /// The final tilt angle, radians.
    pub final_tilt_angle: f64,
    /// Warnings on the final tilt.
    pub final_warnings: Vec<Warning>,
    /// Remarks for the user (e.g. "already oriented up to symmetry").
    pub notes: Vec<String>,
    /// From the robust planner: how many shortest plans exist, and whether
    /// that count is exact.
    pub shortest_plans: Option<(f64, bool)>,
}

/// What the planner found.
// One per planning request, never stored in bulk: boxing the plan would
// only add noise at every use.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum PlanOutcome {
    /// A shortest plan.
    Plan(Plan),
    /// No plan exists under these options; the reason says what would work.
    NotOrientable {
        /// Why, in words a user can act on.
        reason: String,
    },
    /// The search hit its state bound before finding a plan.
    SearchLimit {
        /// States visited.
        states: usize,
        /// What to do about it.
        reason: String,
    },
}

/// "1 stage", "2 stages".
pub fn stages_word(n: usize) -> String {
    if n == 1 {
        "1 stage".into()
    } else {
        format!("{n} stages")
    }
}

/// Degrees of a stage's before/after sets, for output.
pub fn degs(pf: &PushFunction, set: &[usize]) -> Vec<f64> {
    set.iter().map(|&j| out_deg(pf.stable[j].angle)).collect()
}

/// Signed degrees for output.
pub fn sdeg(a: f64) -> f64 {
    out_deg_signed(a)
}
