//! `onejoc import`: what was imported, what was left out, and warnings.

use crate::angle::{deg, out_deg};
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::part::import::Imported;

/// Stable edges with a basin narrower than this (degrees) get a warning on
/// import (the planner warns of ranges under it too).
pub const NARROW_BASIN_DEG: f64 = crate::plan::NARROW_RANGE_DEG;

/// The summary lines for standard error: the outline's size and source,
/// the assumptions, what was cleaned and ignored, and warnings (a size
/// unlikely on a conveyor; narrow basins of flattened curves, in one line).
pub fn summary(source: &str, imp: &Imported, part: &Part, pf: Option<&PushFunction>) -> String {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &part.outline {
        (x0, x1, y0, y1) = (x0.min(p.x), x1.max(p.x), y0.min(p.y), y1.max(p.y));
    }
    let mut s = format!(
        "imported {source}: outline of {} vertices, {} hole{}, {:.2} x {:.2} mm (x {x0:.2}..{x1:.2}, y {y0:.2}..{y1:.2}), area {:.2} mm²\n",
        imp.outline.len(),
        imp.holes.len(),
        if imp.holes.len() == 1 { "" } else { "s" },
        x1 - x0,
        y1 - y0,
        part.area()
    );
    s.push_str(&format!("outline: {} ({})\n", imp.source, imp.choice));
    for n in &imp.notes {
        s.push_str(&format!("assumed: {n}\n"));
    }
    if !imp.cleaned.is_empty() {
        s.push_str(&format!("cleaned: {}\n", imp.cleaned.join(", ")));
    }
    if !imp.ignored.is_empty() {
        s.push_str(&format!("not imported: {}\n", imp.ignored.join(", ")));
    }
    let size = (x1 - x0).max(y1 - y0);
    let (lo, hi) = crate::part::import::PLAUSIBLE_MM;
    if size < lo || size > hi {
        s.push_str(&format!(
            "warning: the part is {size:.3} mm across, {} for a part on a conveyor: check the units (--units, --dpi) or --scale\n",
            if size < lo { "very small" } else { "very large" }
        ));
    }
    if let Some(pf) = pf {
        let curve =
            |p: &nalgebra::Point2<f64>| imp.curve_points.contains(&(p.x.to_bits(), p.y.to_bits()));
        let narrow: Vec<(f64, usize)> = pf
            .narrow_basins(NARROW_BASIN_DEG.to_radians())
            .into_iter()
            .filter(|&j| {
                let e = pf.stable[j].edge;
                curve(&pf.hull[e]) || curve(&pf.hull[(e + 1) % pf.hull.len()])
            })
            .map(|j| (deg(pf.basin_width(j)), j))
            .collect();
        if let Some(&(w, j)) = narrow.iter().min_by(|a, b| a.0.total_cmp(&b.0)) {
            let st = &pf.stable[j];
            let (a, b) = (pf.hull[st.edge], pf.hull[(st.edge + 1) % pf.hull.len()]);
            s.push_str(&format!(
                "warning: {} stable facet{} of flattened curves ha{} a basin under {NARROW_BASIN_DEG}° (narrowest {w:.2}°, at {:.3}°, {:.2} mm long). A flattened curve does not rest where the real, smooth part rests, and short facets cannot be pushed stably on a short fence; a finer --tolerance makes them smaller.\n",
                narrow.len(),
                if narrow.len() == 1 { "" } else { "s" },
                if narrow.len() == 1 { "s" } else { "ve" },
                out_deg(st.angle),
                (b - a).norm(),
            ));
        }
        if pf.merged > 0 || pf.round {
            s.push_str(&crate::out::analyze::tolerance_line(
                pf.tolerance,
                "mm",
                pf.merged,
                pf.round,
            ));
            s.push('\n');
        }
    }
    s
}

/// What `--list` says on standard error before the table.
pub fn survey_notes(source: &str, s: &crate::part::import::Survey) -> String {
    let mut out = format!(
        "{source}: {} closed outline{}\n",
        s.listed.len(),
        if s.listed.len() == 1 { "" } else { "s" }
    );
    for n in &s.drawing.notes {
        out.push_str(&format!("assumed: {n}\n"));
    }
    if !s.assembled.cleaned.is_empty() {
        out.push_str(&format!("cleaned: {}\n", s.assembled.cleaned.join(", ")));
    }
    out
}
