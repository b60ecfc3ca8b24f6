//! One value describing a plan on a part and a machine: its robustness
//! figures, its tolerances and its cycle time. `plan`, `check`, the
//! dashboard and the pictures show this value; none of them computes it.
//! (The stable-push analysis is the other half, in
//! [`crate::stability`].)

use serde::Serialize;

use super::Plan;
use super::program::{FenceProgram, StepTime};
use super::robust::{Robustness, robustness};
use super::tolerance::{center_tolerance, push_tolerance};
use crate::machine::Machine;
use crate::mechanics::PushFunction;

/// The cycle time of a plan on a machine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cycle {
    /// Each row's time; `bound` marks upper bounds (catches, slides) as
    /// opposed to exact fence motions.
    pub steps: Vec<StepTime>,
    /// Total, s (an upper bound).
    pub total_s: f64,
    /// Parts per minute at that cycle time (a lower bound).
    pub parts_per_minute: f64,
    /// The machine.
    pub machine: Machine,
}

impl Cycle {
    /// The cycle of a fence program on machine `m`.
    pub fn of(program: &FenceProgram, m: &Machine) -> Cycle {
        let total = program.total();
        Cycle {
            steps: program.rows(),
            total_s: total,
            parts_per_minute: if total > 0.0 { 60.0 / total } else { 0.0 },
            machine: m.clone(),
        }
    }
}

/// A plan's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFigures {
    /// Narrowest range, smallest clearance, smallest tilt limit (degrees);
    /// `None` for a plan without stages.
    pub robustness: Option<Robustness>,
    /// The largest push error (radians) that changes no stage's outcome;
    /// `None` when any error would do (no stages).
    pub push_tolerance: Option<f64>,
    /// The largest distance of the true center of friction from the
    /// nominal one for which the plan still works (proven for the disk).
    pub center_tolerance: f64,
    /// The same for its pushes and catches alone (ignoring the tilts).
    pub center_tolerance_pushes: f64,
    /// Its cycle time.
    pub cycle: Cycle,
}

impl PlanFigures {
    /// The figures of `plan` (on push function `pf`) with fence program
    /// `program` on machine `m`.
    pub fn of(pf: &PushFunction, plan: &Plan, program: &FenceProgram, m: &Machine) -> PlanFigures {
        let pt = push_tolerance(plan);
        PlanFigures {
            robustness: (!plan.stages.is_empty()).then(|| robustness(pf, plan)),
            push_tolerance: pt.is_finite().then_some(pt),
            center_tolerance: center_tolerance(pf, plan, true),
            center_tolerance_pushes: center_tolerance(pf, plan, false),
            cycle: Cycle::of(program, m),
        }
    }
}
