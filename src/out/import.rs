//! `onejoc import`: what was imported, what was left out, and warnings.

use crate::angle::{deg, out_deg};
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::part::import::Imported;

/// Stable edges with a basin narrower than this (degrees) get a warning on
/// import (the planner warns of ranges under it too).
pub const NARROW_BASIN_DEG: f64 = crate::plan::NARROW_RANGE_DEG;

/// The summary lines for standard error: the outline's size, what was
/// ignored, and the narrow basins of `pf` (when it could be computed).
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
    for i in &imp.ignored {
        s.push_str(&format!("ignored: {i}\n"));
    }
    if let Some(pf) = pf {
        let narrow: Vec<String> = pf
            .narrow_basins(NARROW_BASIN_DEG.to_radians())
            .into_iter()
            .map(|j| {
                let st = &pf.stable[j];
                let (a, b) = (pf.hull[st.edge], pf.hull[(st.edge + 1) % pf.hull.len()]);
                format!(
                    "{:.3}° (edge {}, {:.2} mm, basin {:.2}°)",
                    out_deg(st.angle),
                    st.edge,
                    (b - a).norm(),
                    deg(pf.basin_width(j))
                )
            })
            .collect();
        if !narrow.is_empty() {
            s.push_str(&format!(
                "warning: {} stable edge{} with a basin under {NARROW_BASIN_DEG}°: {}. Facets of a flattened curve are not where the real, smooth part rests, and short ones cannot be pushed stably on a short fence; a finer --tolerance makes them smaller.\n",
                narrow.len(),
                if narrow.len() == 1 { "" } else { "s" },
                narrow.join(", ")
            ));
        }
    }
    s
}
