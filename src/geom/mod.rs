//! Pure planar geometry: the convex hull and polygon primitives. Nothing
//! here knows about parts, fences or plans.

pub mod grid;
pub mod hull;
pub mod polygon;

pub use hull::convex_hull;
pub use polygon::inside;
