//! Parts: a planar polygon and its center of friction.
//!
//! [`Part::new`] validates raw geometry; [`file`] reads part files (TOML) and
//! turns every validation failure into a diagnostic that points at the
//! offending line.

pub mod file;
mod geometry;
pub mod samples;

pub use file::{PartFileError, load_part, parse_part};
pub use geometry::{GeometryError, MAX_COORD};

use nalgebra::{Point2, Vector2};

/// A validated part: a simple polygon (CCW, no repeated or collinear
/// consecutive vertices) with a center of friction strictly inside its hull.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Display name (the file's `name`, else its stem).
    pub name: String,
    /// Length units of the coordinates (default `mm`).
    pub units: String,
    /// The outline, CCW, collinear runs merged.
    pub outline: Vec<Point2<f64>>,
    /// Center of friction (DOMAIN.md: the file's `center`, else the area
    /// centroid of the polygon, not of its hull).
    pub center: Point2<f64>,
    /// Whether `center` was given explicitly rather than computed.
    pub center_given: bool,
    /// How far the true center of friction may be from `center` (the file's
    /// `center_uncertainty`, 0 if absent): plans must work for the whole disk.
    pub center_uncertainty: f64,
}

impl Part {
    /// Validate raw vertices (either winding) and an optional center.
    ///
    /// Errors name the vertex indices (in the order given) that are at fault,
    /// so a file loader can point at the right line.
    pub fn new(
        name: impl Into<String>,
        vertices: &[[f64; 2]],
        center: Option<[f64; 2]>,
    ) -> Result<Part, GeometryError> {
        let (outline, centroid) = geometry::validate_outline(vertices)?;
        let c = match center {
            Some([x, y]) => {
                geometry::check_coord(x, y).map_err(|_| GeometryError::CenterNotFinite)?;
                Point2::new(x, y)
            }
            None => centroid,
        };
        geometry::check_center_inside(&outline, c)?;
        Ok(Part {
            name: name.into(),
            units: "mm".into(),
            outline,
            center: c,
            center_given: center.is_some(),
            center_uncertainty: 0.0,
        })
    }

    /// Signed area of the outline (positive: the outline is CCW).
    pub fn area(&self) -> f64 {
        geometry::signed_area(&self.outline)
    }

    /// Area centroid of the outline.
    pub fn centroid(&self) -> Point2<f64> {
        geometry::area_centroid(&self.outline).unwrap_or(self.center)
    }

    /// Largest distance from the center of friction to a point of the part
    /// (DOMAIN.md, "Catch dynamics": the worst-case `rho`).
    pub fn max_radius(&self) -> f64 {
        self.outline
            .iter()
            .map(|v| (v - self.center).norm())
            .fold(0.0, f64::max)
    }

    /// The part rotated by `angle` radians about the origin (center too).
    pub fn rotated(&self, angle: f64) -> Part {
        let rot = nalgebra::Rotation2::new(angle);
        Part {
            outline: self.outline.iter().map(|p| rot * p).collect(),
            center: rot * self.center,
            ..self.clone()
        }
    }

    /// The part moved by `d`.
    pub fn translated(&self, d: Vector2<f64>) -> Part {
        Part {
            outline: self.outline.iter().map(|p| p + d).collect(),
            center: self.center + d,
            ..self.clone()
        }
    }
}
