//! Work slower than a frame, done off the UI thread (after gitui's
//! `asyncgit`): planning (or replaying a saved plan, with its simulated
//! runs), the stable-push analysis, and the stable-push view's picture.
//! Each job carries the generation of the plan it is for; an answer for an
//! older plan is dropped. The runner keeps one job of each kind running
//! and at most one waiting (a newer request replaces it).

use std::path::PathBuf;

use super::model::Shown;
use super::msg::Msg;
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::plan::PlanOptions;
use crate::plan::file::PlanFile;
use crate::stability::{PlanStability, PushPicture, PushStage};

pub use crate::plan::control::Control as Cancel;

/// What kind of work a job is (one of each runs at a time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JobKind {
    /// Planning or replaying.
    Plan,
    /// The stable-push analysis.
    Analysis,
    /// The stable-push view's picture.
    Picture,
    /// A physics trial.
    Trial,
    /// The design view's search.
    Design,
}

/// Plan the part (or replay the saved plan) and simulate the runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanJob {
    /// The plan it is for.
    pub generation: u64,
    /// The part.
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// The planner's options.
    pub opts: PlanOptions,
    /// A saved plan to replay instead, with its path.
    pub saved: Option<(PathBuf, PlanFile)>,
    /// The part file's digest.
    pub part_sha256: String,
}

/// The stable-push analysis of the plan on screen.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisJob {
    /// The plan it is for.
    pub generation: u64,
    /// The part.
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// The pushes.
    pub stages: Vec<PushStage>,
    /// The machine.
    pub machine: Machine,
}

/// The stable-push view's picture of one push and orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureJob {
    /// The plan it is for.
    pub generation: u64,
    /// The stage (0-based).
    pub stage: usize,
    /// Which possible orientation of the stage (index into its members).
    pub case: usize,
    /// The part.
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// The push.
    pub push: PushStage,
    /// The stable edge of the orientation.
    pub stable: usize,
    /// The machine.
    pub machine: Machine,
    /// Region map grid.
    pub grid: (usize, usize),
    /// Aspect to frame the picture to.
    pub aspect: Option<f64>,
    /// The terminal size it was framed for.
    pub size: (u16, u16),
}

/// One physics trial of the plan on screen, and the planner's prediction
/// from the same start.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialJob {
    /// The plan it is for.
    pub generation: u64,
    /// The part.
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// The plan as the simulators run it.
    pub program: crate::sim::Program,
    /// The machine.
    pub machine: Machine,
    /// The physics.
    pub physics: crate::sim::physics::Physics,
    /// The trial's seed (as `simulate --replay` takes it).
    pub seed: u64,
}

/// The design view's search: the machines that feed the part on screen
/// (`design`'s standard grid) and their front.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignJob {
    /// The plan it is for.
    pub generation: u64,
    /// The part.
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// The planner's options and the machine's other speeds.
    pub opts: PlanOptions,
}

/// A job.
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    /// Planning.
    Plan(Box<PlanJob>),
    /// The stable-push analysis.
    Analysis(Box<AnalysisJob>),
    /// A picture.
    Picture(Box<PictureJob>),
    /// A physics trial.
    Trial(Box<TrialJob>),
    /// The design view's search.
    Design(Box<DesignJob>),
}

/// A job's answer.
#[derive(Debug, Clone, PartialEq)]
pub enum JobDone {
    /// The plan on screen.
    Planned {
        /// For which plan.
        generation: u64,
        /// It.
        shown: Box<Shown>,
    },
    /// The stable-push analysis.
    Analysis {
        /// For which plan.
        generation: u64,
        /// It.
        report: Box<PlanStability>,
    },
    /// A stable-push picture.
    Picture {
        /// For which plan.
        generation: u64,
        /// Its stage.
        stage: usize,
        /// Its orientation's index.
        case: usize,
        /// The size it was framed for.
        size: (u16, u16),
        /// It.
        picture: Box<PushPicture>,
    },
    /// A physics trial and the prediction.
    Trial {
        /// For which plan.
        generation: u64,
        /// The trial's seed.
        seed: u64,
        /// The trial, or why there is none.
        trial: Result<Box<super::model::ShownTrial>, String>,
    },
    /// The design view's designs.
    Design {
        /// For which plan.
        generation: u64,
        /// Every design that feeds the part, and the front of them.
        designs: Box<super::model::DesignShown>,
    },
    /// The job was cancelled.
    Cancelled(JobKind),
}

impl Job {
    /// Its kind.
    pub fn kind(&self) -> JobKind {
        match self {
            Job::Plan(_) => JobKind::Plan,
            Job::Analysis(_) => JobKind::Analysis,
            Job::Picture(_) => JobKind::Picture,
            Job::Trial(_) => JobKind::Trial,
            Job::Design(_) => JobKind::Design,
        }
    }

    /// Do it (on the calling thread), as the message that carries the
    /// answer; it stops early, answering [`JobDone::Cancelled`], when
    /// `cancel` is set.
    pub fn run(self, cancel: &Cancel) -> Msg {
        let kind = self.kind();
        let done = crate::plan::control::with(cancel, || self.work(cancel));
        if cancel.is_cancelled() {
            return Msg::Job(JobDone::Cancelled(kind));
        }
        Msg::Job(done)
    }

    fn work(self, cancel: &Cancel) -> JobDone {
        match self {
            Job::Plan(j) => {
                let shown = Shown::new(
                    &j.part,
                    &j.pf,
                    &j.opts,
                    j.saved.as_ref().map(|s| &s.1),
                    &j.part_sha256,
                );
                JobDone::Planned {
                    generation: j.generation,
                    shown: Box::new(shown),
                }
            }
            Job::Analysis(j) => {
                match crate::stability::analyze_with(
                    &j.part, &j.pf, &j.stages, &j.machine, 1, cancel,
                ) {
                    Some(report) => JobDone::Analysis {
                        generation: j.generation,
                        report: Box::new(report),
                    },
                    None => JobDone::Cancelled(JobKind::Analysis),
                }
            }
            Job::Trial(j) => JobDone::Trial {
                generation: j.generation,
                seed: j.seed,
                trial: super::model::ShownTrial::new(
                    &j.part, &j.pf, &j.program, &j.machine, j.physics, j.seed,
                )
                .map(Box::new),
            },
            Job::Design(j) => {
                use crate::design::{
                    BELT_MAX, Belt, FENCE_MAX_RADII, FENCES, PUSH_SPEED_MAX, PivotSet,
                    default_tilt_caps, pareto_front, search, standard_grid,
                };
                // `onejoc design PART`'s defaults.
                let r = j.part.max_radius();
                let grid = standard_grid(
                    r,
                    (FENCE_MAX_RADII * r, FENCES),
                    PivotSet::Both,
                    PUSH_SPEED_MAX,
                    &default_tilt_caps(j.opts.tilt_cap_deg),
                );
                let parts = [(j.part, j.pf)];
                let (all, _) = search(
                    &parts,
                    (&j.opts, crate::plan::run::Which::Auto),
                    &grid,
                    Belt::capped(BELT_MAX),
                    1,
                );
                let front = pareto_front(&all);
                JobDone::Design {
                    generation: j.generation,
                    designs: Box::new(super::model::DesignShown {
                        tried: grid.len(),
                        all,
                        front,
                    }),
                }
            }
            Job::Picture(j) => JobDone::Picture {
                generation: j.generation,
                stage: j.stage,
                case: j.case,
                size: j.size,
                picture: Box::new(crate::stability::push_picture(
                    &j.part, &j.pf, &j.push, j.stable, &j.machine, j.grid, j.aspect,
                )),
            },
        }
    }
}
