//! The plan on screen, as the core computes it: its replay on the part,
//! the fence's program, its figures, and one simulated run from a start in
//! each possible orientation. The dashboard draws these values; it derives
//! nothing of its own.

use std::path::PathBuf;

use crate::angle;
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::TiltDir;
use crate::part::Part;
use crate::plan::file::PlanFile;
use crate::plan::program::{FenceProgram, Step, StepKind};
use crate::plan::reach::Fence;
use crate::plan::replay::{Commands, Trace, replay, replay_file};
use crate::plan::report::PlanFigures;
use crate::plan::{self, Plan, PlanOptions, PlanOutcome, Planner};
use crate::sim::physics::Physics;
use crate::sim::physics::compare::{Difference, first_difference};
use crate::sim::trials::{Bench, Model, Noise, one_trial_on};
use crate::sim::{Perturbation, Program, Run, Start, run, start_range};

/// A saved plan being debugged.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    /// Its file.
    pub path: PathBuf,
    /// Its content.
    pub file: PlanFile,
}

/// One simulated run the part view draws: from a start in one possible
/// orientation, noise-free, with its recorded motion.
#[derive(Debug, Clone, PartialEq)]
pub struct ShownRun {
    /// The possible orientation it starts in (symmetry class).
    pub class: usize,
    /// Its start.
    pub start: Start,
    /// The run, with its track.
    pub run: Run,
}

/// A physics trial on screen: the trial and the planner's prediction from
/// the same start (the kinematic model), both recorded, and where they
/// first differ.
#[derive(Debug, Clone, PartialEq)]
pub struct ShownTrial {
    /// The seed (as `simulate --replay` takes it).
    pub seed: u64,
    /// The physics it ran under.
    pub physics: Physics,
    /// The physics trial.
    pub physical: Run,
    /// The prediction.
    pub predicted: Run,
    /// Where the trial first parts from the prediction.
    pub differs: Option<Difference>,
}

impl ShownTrial {
    /// Run trial `seed` of `prog` under `physics`, and the prediction.
    pub fn new(
        part: &Part,
        pf: &PushFunction,
        prog: &Program,
        m: &Machine,
        physics: Physics,
        seed: u64,
    ) -> Result<ShownTrial, String> {
        let noise = Noise::default();
        let phys = Bench::new(part, pf, prog, m, Model::Physics(physics))?;
        let kin = Bench::new(part, pf, prog, m, Model::Kinematic)?;
        let physical = one_trial_on(part, pf, prog, m, noise, &phys, seed, true);
        let predicted = one_trial_on(part, pf, prog, m, noise, &kin, seed, true);
        let differs = first_difference(pf, &prog.fence, &m.pivot, &physical, &predicted);
        Ok(ShownTrial {
            seed,
            physics,
            physical,
            predicted,
            differs,
        })
    }
}

/// The plan on screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// The options it was planned under (a saved plan's own).
    pub opts: PlanOptions,
    /// Which planner made it, and how many shortest plans exist.
    pub planner: Planner,
    /// The replay on the part.
    pub trace: Trace,
    /// Why there is no plan (a fresh plan that is not orientable).
    pub failure: Option<String>,
    /// The plan as a value (a fresh plan, or a saved one that still
    /// orients the part), for its figures and for saving.
    pub plan: Option<Plan>,
    /// The plan as the simulators run it (its fence program is the
    /// timeline's clock).
    pub sim: Program,
    /// Tolerances, robustness and cycle time, when there is a plan.
    pub figures: Option<PlanFigures>,
    /// One run per possible orientation at the start.
    pub runs: Vec<ShownRun>,
    /// The timeline's steps.
    pub steps: Vec<Step>,
    /// Remarks (symmetry, where a saved plan comes from, deviations).
    pub notes: Vec<String>,
}

impl Shown {
    /// Plan `pf` under `opts`, or replay `saved` on it (`part_sha256` is
    /// the part file's digest, for "the part changed").
    pub fn new(
        part: &Part,
        pf: &PushFunction,
        opts: &PlanOptions,
        saved: Option<&PlanFile>,
        part_sha256: &str,
    ) -> Shown {
        match saved {
            Some(file) => {
                // The saved plan on the machine asked for (its own, but for
                // the machine flags given on the command line).
                let opts = PlanOptions {
                    machine: opts.machine.clone(),
                    ..file.options.clone()
                };
                let fence = Fence::new(&opts.machine, opts.machine.fence_len(part));
                let trace = replay_file(pf, file, &part.name, part_sha256, Some(&fence));
                let plan = trace.plan(&file.options, file.planner);
                let final_angle = angle::rad(file.fin.orientation_deg);
                let notes = trace.notes();
                Shown::of(
                    part,
                    pf,
                    opts,
                    file.planner,
                    trace,
                    None,
                    plan,
                    final_angle,
                    notes,
                )
            }
            None => match plan::plan_auto(pf, opts) {
                PlanOutcome::Plan(p) => {
                    let fence = Fence::new(&opts.machine, opts.machine.fence_len(part));
                    let trace = replay(
                        pf,
                        &Commands::of_plan(&p),
                        opts.push_range_deg,
                        None,
                        Some(&fence),
                    );
                    let final_angle = pf.stable[p.final_stable].angle;
                    let notes = p.notes.clone();
                    Shown::of(
                        part,
                        pf,
                        opts.clone(),
                        p.planner,
                        trace,
                        None,
                        Some(p),
                        final_angle,
                        notes,
                    )
                }
                PlanOutcome::NotOrientable { reason } | PlanOutcome::SearchLimit { reason, .. } => {
                    let commands = Commands {
                        stages: vec![],
                        final_tilt: (TiltDir::Cw, angle::rad(opts.tilt_cap_deg)),
                    };
                    let trace = replay(pf, &commands, opts.push_range_deg, None, None);
                    Shown::of(
                        part,
                        pf,
                        opts.clone(),
                        Planner::Robust,
                        trace,
                        Some(reason),
                        None,
                        0.0,
                        vec![],
                    )
                }
            },
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn of(
        part: &Part,
        pf: &PushFunction,
        opts: PlanOptions,
        planner: Planner,
        trace: Trace,
        failure: Option<String>,
        plan: Option<Plan>,
        final_angle: f64,
        notes: Vec<String>,
    ) -> Shown {
        let m = &opts.machine;
        let program = Program::of_trace(&trace, final_angle, part, pf, m);
        // A cancelled job's answer is dropped: stop working on it.
        let cancelled = crate::plan::control::cancelled;
        let figures = plan
            .as_ref()
            .filter(|_| !cancelled())
            .map(|p| PlanFigures::of(pf, p, &program.fence, m));
        let runs = starts(part, pf, m, &trace.initial)
            .into_iter()
            .take_while(|_| !cancelled())
            .map(|(class, start)| ShownRun {
                class,
                start,
                run: run(part, pf, &program, m, start, &Perturbation::default(), true),
            })
            .collect();
        let steps = if failure.is_some() {
            vec![Step {
                kind: StepKind::InitialCatch,
                stage: None,
            }]
        } else {
            Step::all(trace.stages.len())
        };
        Shown {
            opts,
            planner,
            trace,
            failure,
            plan,
            sim: program,
            figures,
            runs,
            steps,
            notes,
        }
    }

    /// The fence's program.
    pub fn program(&self) -> &FenceProgram {
        &self.sim.fence
    }

    /// The possible orientations (classes) after step `i`.
    pub fn possible_at(&self, i: usize) -> &[usize] {
        let t = &self.trace;
        match self.steps.get(i) {
            Some(Step {
                kind: StepKind::Tilt | StepKind::Push,
                stage: Some(k),
            }) => t.stages.get(*k).map_or(&[], |s| &s.before),
            Some(Step {
                kind: StepKind::Catch,
                stage: Some(k),
            }) => t.stages.get(*k).map_or(&[], |s| &s.after),
            Some(Step {
                kind: StepKind::FinalTilt,
                ..
            }) => &t.final_set,
            _ => &t.initial,
        }
    }

    /// The timeline index of the step where the plan breaks, if it does.
    pub fn break_step(&self) -> Option<usize> {
        let b = self.trace.verdict.broken()?;
        let want = b.step();
        self.steps.iter().position(|s| *s == want)
    }
}

/// Where the dashboard's runs start: one per possible orientation, inside
/// its basin (past its stable edge, 0.6 of the way to the basin's end),
/// spread evenly over the part of the fence a part may arrive on
/// ([`start_range`]).
pub fn starts(
    part: &Part,
    pf: &PushFunction,
    m: &Machine,
    classes: &[usize],
) -> Vec<(usize, Start)> {
    let (lo, hi) = start_range(part, m);
    let n = classes.len();
    classes
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let s = &pf.stable[c];
            let theta = s.angle + 0.6 * angle::ccw_dist(s.angle, s.basin.1);
            let x = lo + (i as f64 + 1.0) * (hi - lo) / (n as f64 + 1.0);
            (c, Start { x, theta })
        })
        .collect()
}

/// The design view's answer: every design of the standard grid that feeds
/// the part, and their Pareto front of parts per minute against fence
/// length ([`crate::design`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignShown {
    /// Designs tried.
    pub tried: usize,
    /// The ones that feed the part.
    pub all: Vec<crate::design::Design>,
    /// Their front, by fence length.
    pub front: Vec<crate::design::Design>,
}
