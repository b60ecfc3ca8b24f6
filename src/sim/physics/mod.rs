//! Physics: a planar rigid-body simulation of the top view, to see how
//! often a plan works on a real machine and where it fails.
//!
//! The kinematic simulator ([`crate::sim::run`]) replays the planner's own
//! model. This one does not know the plan's intent: the part is a rigid
//! body on the belt, the fence and its two stops one kinematic body driven
//! by the plan's fence program ([`crate::plan::program::FenceProgram`],
//! the profile `plan --trajectory` exports), and the outcome is measured
//! from where the part ends up.
//!
//! - Geometry and contacts: parry (dimforge's collision library, the one
//!   rapier is built on): the part's hull, or a convex decomposition of a
//!   non-convex outline, against the fence's slab and stops.
//! - Friction: the belt's is spread over support points by a pressure
//!   distribution ([`Pressure`]), the fence's is Coulomb at each contact;
//!   both are solved together in one velocity solve per step
//!   ([`world`]; why together is explained there).
//! - Time: steps as long as the motion allows (the part and the fence
//!   move at most [`Physics::step`] times `0.005 r_max` per step), and
//!   none at all while the part rests against a still fence or drifts
//!   freely with the belt.
//!
//! Outcomes: the final edge against the stop, compared with the plan's,
//! and, when it is wrong, the first thing that went wrong on the way
//! ([`crate::sim::Failure`]'s physics modes).

pub mod body;
pub mod compare;
pub mod run;
pub mod solve;
pub mod world;

use serde::Serialize;

pub use body::{Body, Support};
pub use run::{Outcome, Prepared, run};

/// How far (degrees) a part may turn against the fence during a push, or
/// off its edge during a tilt, before it counts as slipped.
pub const SLIP_DEG: f64 = 2.0;

/// Fence friction by default: the paper's fence was plexiglass (PMMA) and
/// its parts delrin (acetal); handbook coefficients for acetal on acrylic
/// and similar polymers are about 0.15 to 0.3, so the middle of the range.
pub const DEFAULT_FENCE_FRICTION: f64 = 0.2;

/// Belt friction by default, a delrin part on a PVC or rubber conveyor
/// belt. Every force in the model (the belt's drive, the contacts'
/// reactions, the fence's friction) scales with it, so outcomes hardly
/// depend on it; it sets how quickly the part reaches the belt's speed.
pub const DEFAULT_BELT_FRICTION: f64 = 0.3;

/// How the part's weight presses on the belt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Pressure {
    /// Uniform over the part's area (holes excluded), tilted to the part
    /// file's center of friction when that is not the area centroid.
    Uniform,
    /// Each trial its own random distribution with the part's center of
    /// friction.
    Random,
    /// During each push, the distribution the stable-push linear program
    /// finds most adversarial for it (uniform otherwise).
    Worst,
}

impl Pressure {
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Pressure::Uniform => "uniform",
            Pressure::Random => "random",
            Pressure::Worst => "worst",
        }
    }
}

/// The physics' parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Physics {
    /// Coulomb coefficient between the part and the fence and stops.
    pub fence_friction: f64,
    /// Coulomb coefficient between the part and the belt.
    pub belt_friction: f64,
    /// The pressure distribution.
    pub pressure: Pressure,
    /// Step length scale: 1 is the default; 0.5 halves every step.
    pub step: f64,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            fence_friction: DEFAULT_FENCE_FRICTION,
            belt_friction: DEFAULT_BELT_FRICTION,
            pressure: Pressure::Uniform,
            step: 1.0,
        }
    }
}

/// Check the parameters: `Err` names the flag and the range.
pub fn check(p: &Physics) -> Result<(), String> {
    for (name, x, hi) in [
        ("--fence-friction", p.fence_friction, 2.0),
        ("--belt-friction", p.belt_friction, 2.0),
    ] {
        if !(x.is_finite() && (0.0..=hi).contains(&x)) {
            return Err(format!(
                "{name} must be a friction coefficient from 0 to {hi}, not {x}"
            ));
        }
    }
    if p.belt_friction == 0.0 {
        return Err("--belt-friction must be above 0: the belt drives the part by friction".into());
    }
    if !(p.step.is_finite() && p.step >= 0.01 && p.step <= 10.0) {
        return Err(format!(
            "--time-step must be from 0.01 to 10, not {}",
            p.step
        ));
    }
    Ok(())
}
