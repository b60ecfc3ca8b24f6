//! Kinematic, quasistatic simulation of the sensorless 1JOC: a plan run from
//! a given start, step by step, under the fence's program
//! ([`crate::plan::program`]), with its events, the part's motion and the
//! ways it can physically fail; and trials from random starts (the paper's
//! experiments, at scale).
//!
//! Model (DOMAIN.md, "The primitives" and "Catch dynamics"):
//! - catch: with the fence at 0°, the fence advances relative to the part at
//!   the belt speed `v`; the part turns towards the nearer radius minimum at
//!   `d(theta) = p / (p^2 + rho^2) dY` (`p` the moment arm of the contact
//!   vertex about the center), its lowest vertex on the fence, until an edge
//!   is flush ([`crate::mechanics::catch::CatchPath`]). `rho` is the part's
//!   `rho_c` (mean distance of its area from the center);
//! - tilt: the fence turns at the tilt speed to `phi`; the part slides along
//!   it at `v sin(fence angle)` to the stop; the fence turns back to 0°;
//! - stable push: fence and part turn together about the pivot (fixed, or
//!   rolling on a circle) at the push speed;
//! - release: the fence turns back to 0° at the push speed while the part
//!   drifts with the belt down onto it; then a catch.
//!
//! Each step lasts what the program gives it (a sensorless controller
//! cannot see when the part is done); a catch that is not done within its
//! step fails. The dashboard draws the [`track::Track`] a run records.

pub mod experiment;
pub mod physics;
pub mod program;
pub mod run;
pub mod track;
pub mod trials;

use serde::Serialize;

pub use crate::machine::{Machine, Pivot};
pub use crate::mechanics::catch::{
    METASTABLE_NUDGE, catch_bound, catch_distance, catch_numeric, rho_c,
};
pub use crate::mechanics::tilt::slide_time;
use crate::part::Part;
pub use crate::plan::program::{StepTime, initial_budget};
pub use program::{Program, PushCheck, StageCmd};
pub use run::run;
pub use track::{PartMotion, PartPose, Track};

/// Something that happened in a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// Time, s.
    pub t: f64,
    /// What.
    pub what: String,
}

/// Why a run failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The start was on (within the margin of) a divergent orientation.
    StartOnDivergent,
    /// A catch started on a divergent orientation.
    CatchOnDivergent,
    /// A tilt was steeper than the resting edge's limit: the part pivots.
    TiltTooSteep,
    /// The part landed off the end of the fence.
    OffTheFence,
    /// A catch took longer than the plan's time bound.
    CatchTooLong,
    /// The part ended in another orientation than the plan's.
    WrongOrientation,
    /// A push left `V_stable`: the fence and stop cannot hold the part for
    /// every pressure distribution (checked after [`Program::check_pushes`]).
    UnstablePush,
    /// The fence's return from a tilt left `V_stable` (checked as pushes
    /// are).
    UnstableReturn,
    /// Physics: during a push the part left the fence or turned against it
    /// by more than [`physics::SLIP_DEG`].
    SlippedInPush,
    /// Physics: during a tilt the part turned off the edge it was sliding
    /// on.
    RotatedInTilt,
    /// Physics: the part reached the stop while the fence was still tilting
    /// up, and turned there.
    StopContactInTilt,
    /// Physics: a tilt ended before the part reached the stop.
    SlideUnfinished,
    /// Physics: a catch was not at rest on an edge when the next step
    /// started.
    UnsettledCatch,
    /// Physics: the fence (or a stop), turning back after a push, drove
    /// into the part it had let go.
    StruckInRelease,
}

impl Failure {
    /// Every mode, for reports.
    pub const ALL: [Failure; 14] = [
        Failure::StartOnDivergent,
        Failure::CatchOnDivergent,
        Failure::TiltTooSteep,
        Failure::OffTheFence,
        Failure::CatchTooLong,
        Failure::WrongOrientation,
        Failure::UnstablePush,
        Failure::UnstableReturn,
        Failure::SlippedInPush,
        Failure::RotatedInTilt,
        Failure::StopContactInTilt,
        Failure::SlideUnfinished,
        Failure::UnsettledCatch,
        Failure::StruckInRelease,
    ];

    /// What it means and what to change, for reports.
    pub fn hint(self) -> &'static str {
        match self {
            Failure::StartOnDivergent => {
                "the start was on an unstable orientation, which no catch time bounds (rare)"
            }
            Failure::CatchOnDivergent => {
                "a push left the part on an unstable orientation: the push is at the end of its range"
            }
            Failure::TiltTooSteep => {
                "the tilt is steeper than the resting edge holds at the stop: lower --tilt-cap and plan again"
            }
            Failure::OffTheFence => {
                "the part left the fence: a longer fence (--fence-length), or smaller pushes"
            }
            Failure::CatchTooLong => {
                "a catch took longer than the program waits (a push off its range leaves the part near an unstable orientation): keep the push error within the plan's tolerance, or plan again"
            }
            Failure::WrongOrientation => {
                "the part ended in another orientation: the errors exceed the plan's tolerances (plan shows them), or the plan does not orient this part"
            }
            Failure::UnstablePush => {
                "the fence and stop cannot hold the part for every pressure distribution: slow the belt below the top belt speed, or see how often it matters with --model physics"
            }
            Failure::UnstableReturn => {
                "the fence turning back from a tilt cannot hold the part at its stop for every pressure distribution: a longer fence or a slower tilt (--tilt-speed), or a faster belt (at speed the return is the tilt's own hold); plan shows which motion limits each stage"
            }
            Failure::SlippedInPush => {
                "the belt's friction pulled the part off the fence or the stop during the push: slow the belt (towards the top belt speed), or a longer fence"
            }
            Failure::RotatedInTilt => {
                "the fence's friction turned the part off the edge it slid on (nearly unstable edges are prone): a fence with less friction, or smaller tilts (--tilt-cap)"
            }
            Failure::StopContactInTilt => {
                "the part reached the stop while the fence was still tilting and turned there: smaller tilts, or a faster tilt (--tilt-speed)"
            }
            Failure::SlideUnfinished => {
                "fence friction slows the slide to v (sin(tilt) - mu cos(tilt)), and stops it below atan(mu): steeper tilts or a fence with less friction"
            }
            Failure::UnsettledCatch => {
                "the part was still moving when the next step began: a slower belt, or a fence with less friction"
            }
            Failure::StruckInRelease => {
                "turning back, the fence swept into the part it had let go: a rolling pivot (--rolling-pivot), or smaller pushes"
            }
        }
    }

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Failure::StartOnDivergent => "start_on_divergent",
            Failure::CatchOnDivergent => "catch_on_divergent",
            Failure::TiltTooSteep => "tilt_too_steep",
            Failure::OffTheFence => "off_the_fence",
            Failure::CatchTooLong => "catch_too_long",
            Failure::WrongOrientation => "wrong_orientation",
            Failure::UnstablePush => "unstable_push",
            Failure::UnstableReturn => "unstable_return",
            Failure::SlippedInPush => "slipped_in_push",
            Failure::RotatedInTilt => "rotated_in_tilt",
            Failure::StopContactInTilt => "stop_contact_in_tilt",
            Failure::SlideUnfinished => "slide_unfinished",
            Failure::UnsettledCatch => "unsettled_catch",
            Failure::StruckInRelease => "struck_in_release",
        }
    }
}

/// The result of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// `None`: the part ended where the plan says.
    pub failure: Option<Failure>,
    /// The final orientation (degrees), if it got that far.
    pub final_deg: Option<f64>,
    /// Total time, s.
    pub time: f64,
    /// The plan step (index into [`crate::plan::program::Step::all`]) where
    /// it failed, or where the failure began.
    pub failed_step: Option<usize>,
    /// Kinematic model, pushes checked but not strictly: some push of this
    /// run was not guaranteed stable for every pressure distribution.
    pub unguaranteed: bool,
    /// The first thing that went wrong, also when the part still ended
    /// where the plan says (the physics: it recovered).
    pub anomaly: Option<Anomaly>,
    /// Events, if recorded.
    pub events: Vec<Event>,
    /// The part's motion, if recorded.
    #[serde(skip)]
    pub track: Option<Track>,
}

/// The first thing that went wrong in a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Anomaly {
    /// The plan step (index into [`crate::plan::program::Step::all`]).
    pub step: usize,
    /// When, s.
    pub t: f64,
    /// How.
    pub failure: Failure,
    /// In words, as the run's events have it.
    pub what: String,
}

/// Noise on the commands of one run: each push and tilt gets its own
/// Gaussian draw from the run's own sequence.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Perturbation {
    /// Standard deviation of the push error, radians.
    pub push_sd: f64,
    /// Standard deviation of the tilt error, radians.
    pub tilt_sd: f64,
    /// Seed of the draws.
    pub seed: u64,
}

/// A standard normal draw (Box-Muller).
pub fn gauss(g: &mut crate::part::samples::Lcg) -> f64 {
    let u1 = g.next_f64().max(1e-300);
    let u2 = g.next_f64();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Where a run starts: the center's position along the fence and the
/// orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// Center position along the fence, mm from its middle.
    pub x: f64,
    /// Orientation, radians.
    pub theta: f64,
}

/// Where the part's center may start along the fence: `[lo, hi]`.
pub fn start_range(part: &Part, m: &Machine) -> (f64, f64) {
    crate::plan::reach::Fence::new(m, m.fence_len(part)).start_range(part.max_radius())
}
