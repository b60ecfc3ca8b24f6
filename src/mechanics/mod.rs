//! The mechanics of the sensorless 1JOC: convex hull, radius and push
//! function, symmetry, the compact diagram, tilts and stable pushes.

pub mod catch;
pub mod diagram;
pub mod lp;
pub mod push;
pub mod stable_push;
pub mod tilt;

pub use crate::geom::convex_hull;
pub use diagram::diagram;
pub use push::{Divergent, MechanicsError, MetastableEdge, PushFunction, PushOutcome, StableEdge};
pub use tilt::{Stop, TiltDir, tilt_limit};
