//! A plan as the simulator runs it: the fence program, and per stage what
//! the machine is commanded and which orientations the part may be in.

use std::f64::consts::PI;

use crate::angle::rad;
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::TiltDir;
use crate::part::Part;
use crate::plan::file::PlanFile;
use crate::plan::program::{FenceProgram, StepTime};
use crate::plan::reach::Fence;
use crate::plan::replay::{Commands, Trace, replay, replay_file};
use crate::plan::{Plan, members};

/// One commanded step of a plan for the simulator (angles in radians).
#[derive(Debug, Clone, PartialEq)]
pub struct StageCmd {
    /// Tilt direction and angle.
    pub tilt: (TiltDir, f64),
    /// Push angle.
    pub push: f64,
    /// Time budget of the catch after the push, s (worst case).
    pub catch_budget: f64,
    /// The orientations (stable edge indices) the part may be in before it.
    pub possible: Vec<usize>,
    /// After [`Program::check_pushes`]: for each possible orientation whose
    /// push leaves `V_stable` at the machine's speeds, on the nominal part
    /// and within [`PushCheck::slack`] past the command, the fence angle
    /// (radians, magnitude) where it does. A push that turns farther fails.
    pub push_limits: Vec<(usize, f64)>,
    /// The same for the fence's return from the stage's tilt (at the tilt
    /// speed, the part at the stop): the signed fence angle where it
    /// leaves `V_stable`, for the commanded tilt on the nominal part.
    pub return_limits: Vec<(usize, f64)>,
}

/// How [`Program::check_pushes`] checks pushes: the rig and speeds, and
/// what its table of [`StageCmd::push_limits`] covers. A trial outside it
/// (a moved center of friction, or a push noisier than the slack) is
/// checked on its own part and push as it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushCheck {
    /// The machine's fence and pivot (of the nominal part: the fence does
    /// not change with the part's center of friction).
    pub rig: crate::stability::Rig,
    /// `v / |omega|` of the pushes.
    pub k: f64,
    /// Push speed / tilt speed: a tilt return's `k` per the push's.
    pub ratio: f64,
    /// The nominal center of friction, which the table is for.
    pub center: nalgebra::Point2<f64>,
    /// How far past each commanded push (radians) the table reaches.
    pub slack: f64,
    /// A push that leaves `V_stable` fails the run (else the run only
    /// notes that it was not guaranteed).
    pub strict: bool,
}

/// A plan as the machine runs it.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// The fence's program (its clock is the simulator's).
    pub fence: FenceProgram,
    /// The stages.
    pub stages: Vec<StageCmd>,
    /// The final tilt.
    pub final_tilt: (TiltDir, f64),
    /// The orientations (stable edge indices) the part may be in at the
    /// final tilt.
    pub final_possible: Vec<usize>,
    /// After [`Program::check_pushes`]: the final tilt's return limits, as
    /// [`StageCmd::return_limits`].
    pub final_return_limits: Vec<(usize, f64)>,
    /// The orientation it should end in, radians (modulo `period`).
    pub final_angle: f64,
    /// The symmetry period of the nominal part.
    pub period: f64,
    /// Set by [`Program::check_pushes`]: pushes that leave `V_stable` fail.
    pub push_check: Option<PushCheck>,
}

impl Program {
    /// The program of a replayed plan that should end at `final_angle`.
    pub fn of_trace(
        trace: &Trace,
        final_angle: f64,
        part: &Part,
        pf: &PushFunction,
        m: &Machine,
    ) -> Program {
        let fence = FenceProgram::new(trace, part, pf, m);
        let stages = trace
            .stages
            .iter()
            .zip(&fence.catch_budgets)
            .map(|(s, &budget)| StageCmd {
                tilt: (s.command.tilt, s.command.tilt_angle),
                push: s.command.push,
                catch_budget: budget,
                possible: members(pf, &s.before),
                push_limits: Vec::new(),
                return_limits: Vec::new(),
            })
            .collect();
        Program {
            fence,
            stages,
            final_tilt: trace.final_tilt,
            final_possible: members(pf, &trace.final_set),
            final_return_limits: Vec::new(),
            final_angle,
            period: pf.period(),
            push_check: None,
        }
    }

    /// The program of a fresh plan.
    pub fn of_plan(part: &Part, pf: &PushFunction, plan: &Plan, m: &Machine) -> Program {
        let trace = replay(
            pf,
            &Commands::of_plan(plan),
            plan.options.push_range_deg,
            None,
            Some(&Fence::new(m, m.fence_len(part))),
        );
        Program::of_trace(&trace, pf.stable[plan.final_stable].angle, part, pf, m)
    }

    /// The program of a saved plan, as the file commands it (its own tilt
    /// angles, even where the part changed), ending where the file says.
    pub fn of_file(part: &Part, pf: &PushFunction, file: &PlanFile, m: &Machine) -> Program {
        let trace = replay_file(
            pf,
            file,
            &part.name,
            "",
            Some(&Fence::new(m, m.fence_len(part))),
        );
        Program::of_trace(&trace, rad(file.fin.orientation_deg), part, pf, m)
    }

    /// Time budget of the initial catch, s.
    pub fn initial_budget(&self) -> f64 {
        self.fence.steps.first().map_or(0.0, |s| s.duration())
    }

    /// The cycle time, row by row.
    pub fn step_times(&self) -> Vec<StepTime> {
        self.fence.rows()
    }

    /// Check every push on machine `m` (the stable-push analysis, at the
    /// machine's belt and push speeds), so that [`run`] notes a push that
    /// leaves `V_stable` (not guaranteed for every pressure distribution),
    /// or, `strict`, fails it: fill each stage's [`StageCmd::push_limits`]
    /// for the nominal part, 10° past the command (for push noise), and
    /// its [`StageCmd::return_limits`] for the tilt's return. A trial
    /// on a moved center of friction, or with a push noisier than that, is
    /// checked as it runs ([`PushCheck`]).
    ///
    /// [`run`]: crate::sim::run
    pub fn check_pushes(&mut self, part: &Part, pf: &PushFunction, m: &Machine, strict: bool) {
        use crate::mechanics::stable_push::PushConfig;
        use crate::stability::{Rig, exit_angle};
        let rig = Rig::of(m, part);
        let k = m.belt_speed / rad(m.push_speed_deg);
        let slack = rad(10.0);
        let ratio = crate::stability::return_ratio(m);
        self.push_check = Some(PushCheck {
            rig,
            k,
            ratio,
            center: part.center,
            slack,
            strict,
        });
        for s in &mut self.stages {
            let reach = s.push.signum() * (s.push.abs() + slack).min(PI);
            s.push_limits = s
                .possible
                .iter()
                .filter_map(|&j| {
                    let cfg = PushConfig::new(part, pf, pf.stable[j].edge, s.tilt.0.stop());
                    exit_angle(&cfg, &rig, reach, k).map(|a| (j, a))
                })
                .collect();
            s.return_limits = return_limits(part, pf, s.tilt, &s.possible, &rig, k, ratio);
        }
        self.final_return_limits = return_limits(
            part,
            pf,
            self.final_tilt,
            &self.final_possible,
            &rig,
            k,
            ratio,
        );
    }

    /// The push stages of the program, then its final tilt, for the
    /// stable-push analysis.
    pub fn push_stages(&self) -> Vec<crate::stability::PushStage> {
        self.stages
            .iter()
            .map(|c| crate::stability::PushStage {
                stop: c.tilt.0.stop(),
                push: c.push,
                tilt: c.tilt.0.fence_angle(c.tilt.1),
                final_tilt: false,
                possible: c.possible.clone(),
            })
            .chain(std::iter::once(crate::stability::PushStage::final_of(
                self.final_tilt.0,
                self.final_tilt.1,
                self.final_possible.clone(),
            )))
            .collect()
    }
}

/// Where the fence's return from `tilt` leaves `V_stable` for each of the
/// orientations `possible` (signed fence angle), at push `k`.
fn return_limits(
    part: &Part,
    pf: &PushFunction,
    (dir, phi): (TiltDir, f64),
    possible: &[usize],
    rig: &crate::stability::Rig,
    k: f64,
    ratio: f64,
) -> Vec<(usize, f64)> {
    use crate::mechanics::stable_push::PushConfig;
    possible
        .iter()
        .filter_map(|&j| {
            let cfg = PushConfig::new(part, pf, pf.stable[j].edge, dir.stop());
            crate::stability::PushCase::tilt_return(cfg, dir.fence_angle(phi), ratio)
                .exit(rig, k)
                .map(|a| (j, a))
        })
        .collect()
}
