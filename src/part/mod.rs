//! Parts: a planar polygon and its center of friction.
//!
//! [`Part::new`] validates raw geometry; [`file`] reads part files (TOML) and
//! turns every validation failure into a diagnostic that points at the
//! offending line.

pub mod file;
pub mod import;
pub mod samples;
mod validate;

pub use crate::geom::inside;
pub use file::{PartFileError, load_part, parse_part};
pub use validate::{GeometryError, MAX_COORD};

use nalgebra::{Point2, Vector2};

use crate::geom::polygon;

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
    /// Holes (each CCW): they move the area centroid, not the hull.
    pub holes: Vec<Vec<Point2<f64>>>,
    /// Geometric tolerance, length units: features of the radius function
    /// shallower than this are merged ([`crate::mechanics::PushFunction::with_tolerance`]).
    /// 0 (exact) for parts built in code; part files default to
    /// [`default_tolerance`] of their units.
    pub tolerance: f64,
}

/// The default geometric tolerance: 0.01 mm in the part's units (about
/// what a machined or moulded part holds, and below what a fence can feel),
/// or, for units it does not know, 2e-4 of the part's largest radius (0.01
/// on a part of radius 50). `None` names no known unit.
pub fn default_tolerance(units: &str, max_radius: f64) -> (f64, bool) {
    let mm = match units.trim().to_ascii_lowercase().as_str() {
        "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => Some(1.0),
        "cm" => Some(10.0),
        "m" | "meter" | "meters" | "metre" | "metres" => Some(1000.0),
        "um" | "µm" | "micron" | "microns" => Some(1e-3),
        "in" | "inch" | "inches" | "\"" => Some(25.4),
        "mil" | "thou" => Some(0.0254),
        "ft" | "foot" | "feet" => Some(304.8),
        "pt" => Some(25.4 / 72.0),
        _ => None,
    };
    match mm {
        Some(per) => (0.01 / per, true),
        None => (2e-4 * max_radius, false),
    }
}

/// Largest geometric tolerance accepted, as a fraction of the part's
/// largest radius (beyond it the tolerance would merge the part's shape).
pub const MAX_TOLERANCE_RADII: f64 = 0.1;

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
        Part::with_holes(name, vertices, &[], center)
    }

    /// A part with holes: each hole a simple polygon strictly inside the
    /// outline, crossing neither it nor another hole. Holes change the area
    /// centroid (the default center of friction), not the hull.
    pub fn with_holes(
        name: impl Into<String>,
        vertices: &[[f64; 2]],
        holes: &[Vec<[f64; 2]>],
        center: Option<[f64; 2]>,
    ) -> Result<Part, GeometryError> {
        let (outline, outer_centroid) = validate::validate_outline(vertices)?;
        let mut hole_pts = Vec::with_capacity(holes.len());
        let (mut area, mut moment) = (
            polygon::signed_area(&outline).abs(),
            outer_centroid.coords * polygon::signed_area(&outline).abs(),
        );
        let mut checker = validate::HoleChecker::new(&outline, holes.len());
        for (k, h) in holes.iter().enumerate() {
            let (hp, hc) = validate::validate_outline(h).map_err(|e| GeometryError::BadHole {
                hole: k,
                why: e.to_string(),
            })?;
            checker.add(hp.clone(), k)?;
            let a = polygon::signed_area(&hp).abs();
            area -= a;
            moment -= hc.coords * a;
            hole_pts.push(hp);
        }
        let centroid = if hole_pts.is_empty() {
            outer_centroid
        } else {
            Point2::from(moment / area)
        };
        let c = match center {
            Some([x, y]) => {
                validate::check_coord(x, y).map_err(|_| GeometryError::CenterNotFinite)?;
                Point2::new(x, y)
            }
            None => centroid,
        };
        validate::check_center_inside(&outline, c)?;
        Ok(Part {
            name: name.into(),
            units: "mm".into(),
            outline,
            center: c,
            center_given: center.is_some(),
            center_uncertainty: 0.0,
            tolerance: 0.0,
            holes: hole_pts,
        })
    }

    /// Area of the part: the outline's less its holes'.
    pub fn area(&self) -> f64 {
        polygon::signed_area(&self.outline)
            - self
                .holes
                .iter()
                .map(|h| polygon::signed_area(h))
                .sum::<f64>()
    }

    /// Area centroid of the outline.
    pub fn centroid(&self) -> Point2<f64> {
        polygon::area_centroid(&self.outline).unwrap_or(self.center)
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
            holes: self
                .holes
                .iter()
                .map(|h| h.iter().map(|p| rot * p).collect())
                .collect(),
            center: rot * self.center,
            ..self.clone()
        }
    }

    /// The part moved by `d`.
    pub fn translated(&self, d: Vector2<f64>) -> Part {
        Part {
            outline: self.outline.iter().map(|p| p + d).collect(),
            holes: self
                .holes
                .iter()
                .map(|h| h.iter().map(|p| p + d).collect())
                .collect(),
            center: self.center + d,
            ..self.clone()
        }
    }
}
