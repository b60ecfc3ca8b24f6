//! Part files (TOML) and their diagnostics.
//!
//! ```toml
//! name = "right triangle"        # optional; default: the file's stem
//! units = "mm"                   # optional; default "mm"
//! vertices = [[0, 0], [60, 0], [0, 30]]   # >= 3 points, either winding
//! center = [20, 10]              # optional; default: area centroid
//! tolerance = 0.01               # optional; default 0.01 mm in the units
//! ```
//!
//! Every error names the file, the line and column, shows the line with a
//! caret (through `miette`) and says what to fix.

// A part file error carries the file's text for the caret display; it is made
// once per failed load, so its size on the stack does not matter.
#![allow(clippy::result_large_err)]

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::{GeometryError, Part};
pub use crate::diag::FileError as PartFileError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartFile {
    name: Option<Spanned<String>>,
    units: Option<Spanned<String>>,
    vertices: Spanned<Vec<Spanned<Vec<f64>>>>,
    center: Option<Spanned<Vec<f64>>>,
    center_uncertainty: Option<Spanned<f64>>,
    tolerance: Option<Spanned<f64>>,
    holes: Option<Spanned<Vec<Spanned<Vec<SpannedPoint>>>>>,
}

/// The command line's `--part-tolerance` (or a saved plan's
/// `part_tolerance`), for every part file this process reads (set once,
/// before the first), with where it came from.
static TOLERANCE: std::sync::OnceLock<(f64, String)> = std::sync::OnceLock::new();

/// Make `tol` the geometric tolerance of every part file read from now on
/// (the command line's `--part-tolerance`); only the first call counts.
pub fn override_tolerance(tol: f64) {
    override_tolerance_from(tol, "--part-tolerance");
}

/// [`override_tolerance`], saying where the value comes from (`what`, as
/// the messages name it: `plans/x.toml: part_tolerance`).
pub fn override_tolerance_from(tol: f64, what: &str) {
    let _ = TOLERANCE.set((tol, what.to_string()));
}

/// A point as written in the file, with its place.
type SpannedPoint = Spanned<Vec<f64>>;

/// Read and validate a part file.
/// The error for a CAD drawing given where a part file is wanted (it
/// would fail as TOML at its first line, which says nothing useful).
pub fn drawing_not_part(path: &Path) -> Option<PartFileError> {
    let shown = path.display().to_string();
    crate::part::import::Format::of(path).map(|_| {
        PartFileError::new(
            &shown,
            "",
            None,
            "this is a CAD drawing, not a part file".into(),
            &format!("make a part file from it: onejoc import {shown} -o PART.toml"),
        )
    })
}

pub fn load_part(path: &Path) -> Result<Part, PartFileError> {
    let shown = path.display().to_string();
    if let Some(e) = drawing_not_part(path) {
        return Err(e);
    }
    let bytes = std::fs::read(path).map_err(|e| PartFileError::io(&shown, "part", &e))?;
    let text = String::from_utf8(bytes).map_err(|_| {
        PartFileError::new(
            &shown,
            "",
            None,
            "the part file is not UTF-8 text".into(),
            "save it as UTF-8",
        )
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "part".into());
    parse_part(&shown, &text, &stem)
}

/// Parse and validate the text of a part file. `path` is used in messages
/// and `default_name` when the file has no `name`.
pub fn parse_part(path: &str, text: &str, default_name: &str) -> Result<Part, PartFileError> {
    let file: PartFile = toml::from_str(text).map_err(|e| {
        let msg = e.message().trim().to_string();
        let help = if looks_like_a_plan(text) {
            "this is a plan file (onejoc plan --out): give it with --plan FILE, or give the part file it names"
        } else {
            toml_help(&msg)
        };
        PartFileError::new(path, text, e.span(), msg, help)
    })?;
    let err = |span: Option<Range<usize>>, msg: String, help: &str| {
        PartFileError::new(path, text, span, msg, help)
    };
    let pair = |v: &Spanned<Vec<f64>>, what: &str| match v.get_ref().as_slice() {
        [x, y] => Ok([*x, *y]),
        other => Err(err(
            Some(v.span()),
            format!("{what} has {} numbers, expected 2", other.len()),
            "write a point as [x, y]",
        )),
    };
    let mut verts: Vec<[f64; 2]> = Vec::with_capacity(file.vertices.get_ref().len());
    let count = file.vertices.get_ref().len()
        + file
            .holes
            .as_ref()
            .map_or(0, |hs| hs.get_ref().iter().map(|h| h.get_ref().len()).sum());
    if count > crate::limits::MAX_VERTICES {
        return Err(err(
            Some(file.vertices.span()),
            format!(
                "{count} vertices: a part has at most {} (outline and holes together)",
                crate::limits::MAX_VERTICES
            ),
            "simplify the outline (import with a coarser --tolerance)",
        ));
    }
    for (i, v) in file.vertices.get_ref().iter().enumerate() {
        verts.push(pair(v, &format!("vertex {i}"))?);
    }
    let vspan = |i: usize| file.vertices.get_ref().get(i).map(|v| v.span());
    let all = Some(file.vertices.span());
    let center = match &file.center {
        Some(c) => Some(pair(c, "center")?),
        None => None,
    };
    let mut holes: Vec<Vec<[f64; 2]>> = Vec::new();
    if let Some(hs) = &file.holes {
        for (k, h) in hs.get_ref().iter().enumerate() {
            let mut v = Vec::with_capacity(h.get_ref().len());
            for (i, p) in h.get_ref().iter().enumerate() {
                v.push(pair(p, &format!("hole {k} vertex {i}"))?);
            }
            holes.push(v);
        }
    }
    let hole_span = |k: usize| {
        file.holes
            .as_ref()
            .and_then(|hs| hs.get_ref().get(k).map(|h| h.span()))
    };
    let mut part = Part::with_holes(
        file.name
            .as_ref()
            .map_or(default_name.to_string(), |n| n.get_ref().clone()),
        &verts,
        &holes,
        center,
    )
    .map_err(|g| {
        let msg = g.to_string();
        match g {
            GeometryError::TooFewVertices { .. } => {
                err(all.clone(), msg, "list at least three [x, y] points")
            }
            GeometryError::NotFinite { index } => {
                err(vspan(index), msg, "use finite numbers (no nan or inf)")
            }
            GeometryError::TooLarge { index, .. } => err(
                vspan(index),
                msg,
                "rescale the part: change units or move it near the origin",
            ),
            GeometryError::RepeatedVertex { index, previous } => err(
                vspan(index),
                msg,
                if index + 1 == verts.len() && previous == 0 {
                    "the outline closes by itself: do not repeat the first vertex at the end"
                } else {
                    "remove the duplicate"
                },
            ),
            GeometryError::Collinear => err(all.clone(), msg, "the vertices must outline a region"),
            GeometryError::Spike { index } => err(
                vspan(index),
                msg,
                "remove this vertex or correct its coordinates",
            ),
            GeometryError::ZeroArea { .. } => {
                err(all.clone(), msg, "the vertices must outline a region")
            }
            GeometryError::SelfIntersecting { a, b } => {
                let span = match (vspan(a), vspan(b)) {
                    (Some(x), Some(y)) => Some(x.start..y.end.max(x.start)),
                    (x, _) => x,
                };
                err(
                    span,
                    msg,
                    "list the vertices in order around the outline, so no two edges cross",
                )
            }
            GeometryError::BadHole { hole, .. } => err(
                hole_span(hole),
                msg,
                "a hole is a list of at least three [x, y] points, in order, not crossing itself",
            ),
            GeometryError::HoleOutside { hole } => err(
                hole_span(hole),
                msg,
                "holes must lie strictly inside the outline and apart from each other",
            ),
            GeometryError::CenterOutside { .. } | GeometryError::CenterNotFinite => err(
                file.center.as_ref().map(|c| c.span()),
                msg,
                "move `center` inside the outline, or remove it to use the area centroid",
            ),
        }
    })?;
    if let Some(u) = &file.center_uncertainty {
        let r = *u.get_ref();
        if !(r.is_finite() && (0.0..=super::MAX_COORD).contains(&r)) {
            return Err(err(
                Some(u.span()),
                format!("`center_uncertainty` must be a length >= 0, found {r}"),
                "give the radius (in the part's units) within which the true center may lie",
            ));
        }
        part.center_uncertainty = r;
    }
    if let Some(u) = &file.units {
        let u = u.get_ref().trim();
        if u.is_empty() {
            return Err(err(
                file.units.as_ref().map(|s| s.span()),
                "`units` is empty".into(),
                "write e.g. units = \"mm\"",
            ));
        }
        part.units = u.to_string();
    }
    let r = part.max_radius();
    part.tolerance = super::default_tolerance(&part.units, r).0;
    if let Some((v, what)) = TOLERANCE.get() {
        let v = *v;
        if v > super::MAX_TOLERANCE_RADII * r {
            return Err(err(
                None,
                format!(
                    "{what} {v} is more than a tenth of the part's largest radius ({})",
                    crate::out::sig9(r)
                ),
                "give the part's geometric tolerance in its units, e.g. --part-tolerance 0.01 (0: exact)",
            ));
        }
        part.tolerance = v;
    } else if let Some(t) = &file.tolerance {
        let v = *t.get_ref();
        if !(v.is_finite() && v >= 0.0 && v <= super::MAX_TOLERANCE_RADII * r) {
            return Err(err(
                Some(t.span()),
                format!(
                    "`tolerance` must be a length from 0 to {} (a tenth of the part's largest radius), found {v}",
                    crate::out::sig9(super::MAX_TOLERANCE_RADII * r)
                ),
                "give the part's geometric tolerance in its units, e.g. tolerance = 0.01 (0: exact)",
            ));
        }
        part.tolerance = v;
    }
    Ok(part)
}

/// A saved plan given where a part file was expected: it names its part
/// and the part's digest.
fn looks_like_a_plan(text: &str) -> bool {
    text.parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("part_sha256") && t.contains_key("part"))
}

fn toml_help(msg: &str) -> &'static str {
    if msg.contains("unknown field") {
        "the keys of a part file are name, units, vertices, holes, center, center_uncertainty and tolerance"
    } else if msg.contains("missing field") {
        "add vertices = [[x, y], ...] with at least three points"
    } else if msg.contains("invalid length") || msg.contains("expected an array") {
        "each vertex is a pair [x, y]"
    } else if msg.contains("invalid type") {
        "coordinates are numbers, vertices are [x, y] pairs"
    } else {
        "fix the TOML syntax here"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_example() {
        let p = parse_part(
            "t.toml",
            "name = \"right triangle\"\nunits = \"mm\"\nvertices = [[0, 0], [60, 0], [0, 30]]\ncenter = [20, 10]\n",
            "t",
        )
        .unwrap();
        assert_eq!(p.name, "right triangle");
        assert_eq!(p.units, "mm");
        assert_eq!(p.outline.len(), 3);
        assert!(p.center_given);
    }

    #[test]
    fn default_name_and_center() {
        let p = parse_part("x.toml", "vertices = [[0, 0], [60, 0], [0, 30]]", "x").unwrap();
        assert_eq!(p.name, "x");
        assert!(!p.center_given);
        assert!((p.center.x - 20.0).abs() < 1e-12);
    }

    fn err(text: &str) -> PartFileError {
        parse_part("bad.toml", text, "bad").unwrap_err()
    }

    #[test]
    fn errors_point_at_the_line() {
        let e = err("vertices = [[0, 0], [60, 0], [0, 30]]\ncentre = [1, 1]\n");
        assert_eq!(e.line, 2);
        assert!(e.message.contains("unknown field"), "{}", e.message);
        let e = err("name = \"x\"\n");
        assert!(e.message.contains("missing field"), "{}", e.message);
        let e = err("vertices = [[0, 0],\n [60, 0],\n [60, 0],\n [0, 30]]\n");
        assert_eq!((e.line, e.column), (3, 2));
        assert!(e.message.contains("repeats"));
        let e = err("vertices = [[0, 0], [60, 0], [0, 30]]\ncenter = [70, 70]\n");
        assert_eq!(e.line, 2);
        assert!(e.message.contains("not strictly inside"));
        let e = err("vertices = [[0, 0], [60, 0], [0, 30], [0, 0]]\n");
        assert!(
            e.help
                .as_deref()
                .unwrap()
                .contains("do not repeat the first")
        );
        let e = err("vertices = [[0, 0], [60, 0], [0, nan]]\n");
        assert!(e.message.contains("not a finite"));
        let e = err("vertices = [[0, 0], [60, 0, 1], [0, 30]]\n");
        assert_eq!(e.line, 1);
        let e = err("vertices = [[0, 0], [60, 0], [0, 30]\n");
        assert!(e.line >= 1);
        let e = err("vertices = [[0, 0], [10, 10], [10, 0], [0, 10]]\n");
        assert!(e.message.contains("intersects itself"));
    }
}
