//! The paper's experiments (Section 5), reproduced in the physics: its two
//! test parts, the plans the planner finds for them at the paper's machine
//! settings (the defaults: fixed pivot, belt 20 mm/s, pushes 30°/s, tilts
//! 6°/s, tilts up to 45°, action ranges at least 5° wide), trials from
//! random starts along the fence, for a range of fence friction
//! coefficients, beside what the paper's prototype did.

use serde::Serialize;

use super::physics::{Physics, Pressure};
use super::trials::{Bench, Model, Noise, TrialReport, trials_on};
use crate::mechanics::PushFunction;
use crate::part::parse_part;
use crate::plan::{PlanOptions, PlanOutcome, plan_auto};
use crate::sim::Program;

/// The paper's two test parts (Figure 17) and what its prototype did with
/// them: `(bundled part file, successes, trials)`.
pub const PAPER: [(&str, usize, usize); 2] = [
    (include_str!("../../parts/right_triangle.toml"), 20, 20),
    (include_str!("../../parts/octagon.toml"), 16, 20),
];

/// What the paper says of its failures.
pub const PAPER_FAILURES: &str = "the 8-gon's 4 failures occurred during tilts, when it rotated \
away from the edge it was sliding on (the paper suspects the fence's friction)";

/// One part's plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartPlan {
    /// The part's name.
    pub part: String,
    /// Stages.
    pub stages: usize,
    /// Push angles, degrees.
    pub pushes_deg: Vec<f64>,
    /// Tilt angles, degrees.
    pub tilts_deg: Vec<f64>,
    /// The paper's successes and trials.
    pub paper: [usize; 2],
}

/// One cell of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// The part's name.
    pub part: String,
    /// The fence friction coefficient.
    pub fence_friction: f64,
    /// The trials.
    pub report: TrialReport,
}

/// The experiment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Experiment {
    /// The plans.
    pub plans: Vec<PartPlan>,
    /// The cells, part by part, friction by friction.
    pub cells: Vec<Cell>,
    /// Trials per cell.
    pub trials: usize,
    /// The seed.
    pub seed: u64,
    /// The physics (its fence friction varies by cell).
    pub physics: Physics,
}

/// Run the experiment: `trials` per part and fence friction in
/// `frictions`, seeded `seed`, with belt friction `belt` and `pressure`;
/// `done` is called after each trial.
pub fn run(
    trials: usize,
    seed: u64,
    frictions: &[f64],
    belt: f64,
    pressure: Pressure,
    done: &(dyn Fn() + Sync),
) -> Result<Experiment, String> {
    let opts = PlanOptions::default();
    let m = &opts.machine;
    let base = Physics {
        belt_friction: belt,
        pressure,
        ..Physics::default()
    };
    let mut plans = Vec::new();
    let mut cells = Vec::new();
    for (toml, ok, n) in PAPER {
        let part = parse_part("bundled", toml, "part").map_err(|e| e.to_string())?;
        let pf = PushFunction::from_part(&part).map_err(|e| e.to_string())?;
        let plan = match plan_auto(&pf, &opts) {
            PlanOutcome::Plan(p) => p,
            PlanOutcome::NotOrientable { reason } | PlanOutcome::SearchLimit { reason, .. } => {
                return Err(format!("{}: no plan ({reason})", part.name));
            }
        };
        let prog = Program::of_plan(&part, &pf, &plan, m);
        plans.push(PartPlan {
            part: part.name.clone(),
            stages: prog.stages.len(),
            pushes_deg: prog
                .stages
                .iter()
                .map(|s| crate::angle::deg(s.push))
                .collect(),
            tilts_deg: prog
                .stages
                .iter()
                .map(|s| crate::angle::deg(s.tilt.1))
                .collect(),
            paper: [ok, n],
        });
        for &mu in frictions {
            let phys = Physics {
                fence_friction: mu,
                ..base
            };
            let bench = Bench::new(&part, &pf, &prog, m, Model::Physics(phys))?;
            let report = trials_on(
                &part,
                &pf,
                &prog,
                m,
                Noise::default(),
                &bench,
                trials,
                seed,
                done,
            );
            cells.push(Cell {
                part: part.name.clone(),
                fence_friction: mu,
                report,
            });
        }
    }
    Ok(Experiment {
        plans,
        cells,
        trials,
        seed,
        physics: base,
    })
}
