//! `onejoc analyze`: the JSON object and the table.

use serde::Serialize;

use super::r9;
use crate::angle::{deg, out_deg};
use crate::mechanics::{PushFunction, diagram};
use crate::part::Part;

/// Width of the diagram in `analyze` output.
pub const DIAGRAM_WIDTH: usize = 74;

/// One stable edge in the analysis report.
#[derive(Debug, Serialize)]
pub struct StableOut {
    /// Hull edge index.
    pub edge: usize,
    /// Orientation, degrees in `[0, 360)`.
    pub angle_deg: f64,
    /// Open basin `[lo, hi]`, CCW from `lo` to `hi` (`lo > hi` when it wraps).
    pub basin_deg: [f64; 2],
    /// Width of the basin, degrees.
    pub basin_width_deg: f64,
    /// Foot of the center from the nearer edge end, as a fraction of the edge.
    pub margin: f64,
    /// Height of the center above the fence at rest.
    pub radius: f64,
}

/// One metastable edge in the report.
#[derive(Debug, Serialize)]
pub struct MetastableOut {
    /// Hull edge index.
    pub edge: usize,
    /// The edge's normal, degrees.
    pub angle_deg: f64,
    /// Hull vertex the foot of the center falls on.
    pub vertex: usize,
}

/// The analysis of a part, as `onejoc analyze --json` prints it.
#[derive(Debug, Serialize)]
pub struct AnalysisOut {
    /// Part name.
    pub name: String,
    /// Units of the coordinates.
    pub units: String,
    /// Center of friction.
    pub center: [f64; 2],
    /// Whether the center was given in the file (else the area centroid).
    pub center_given: bool,
    /// Area of the outline.
    pub area: f64,
    /// Number of outline vertices (after merging collinear ones).
    pub outline_vertices: usize,
    /// Number of holes.
    pub holes: usize,
    /// Convex hull, CCW.
    pub hull: Vec<[f64; 2]>,
    /// Stable edges sorted by angle.
    pub stable: Vec<StableOut>,
    /// Metastable edges (listed as not stable).
    pub metastable_deg: Vec<f64>,
    /// Metastable edges with their edge and vertex.
    pub metastable: Vec<MetastableOut>,
    /// Divergent orientations, sorted.
    pub divergent_deg: Vec<f64>,
    /// Symmetry period `360 / k`.
    pub period_deg: f64,
    /// Stable orientations a plan must tell apart (stable edges / k).
    pub classes: usize,
    /// The geometric tolerance, length units.
    pub tolerance: f64,
    /// Shallow stable orientations merged by it.
    pub merged: usize,
    /// Round within the tolerance: nothing to orient.
    pub round: bool,
    /// The compact push-function diagram.
    pub diagram: String,
}

/// Build the analysis report.
pub fn analysis(part: &Part, pf: &PushFunction) -> AnalysisOut {
    AnalysisOut {
        name: part.name.clone(),
        units: part.units.clone(),
        center: [r9(part.center.x), r9(part.center.y)],
        center_given: part.center_given,
        area: r9(part.area().abs()),
        outline_vertices: part.outline.len(),
        holes: part.holes.len(),
        hull: pf.hull.iter().map(|p| [p.x, p.y]).collect(),
        stable: pf
            .stable
            .iter()
            .enumerate()
            .map(|(j, s)| StableOut {
                edge: s.edge,
                angle_deg: out_deg(s.angle),
                basin_deg: [out_deg(s.basin.0), out_deg(s.basin.1)],
                basin_width_deg: r9(deg(pf.basin_width(j))),
                margin: r9(s.margin()),
                radius: r9(s.radius),
            })
            .collect(),
        metastable_deg: pf.metastable.iter().map(|m| out_deg(m.angle)).collect(),
        metastable: pf
            .metastable
            .iter()
            .map(|m| MetastableOut {
                edge: m.edge,
                angle_deg: out_deg(m.angle),
                vertex: m.vertex,
            })
            .collect(),
        divergent_deg: pf.divergent.iter().map(|d| out_deg(d.angle)).collect(),
        period_deg: r9(deg(pf.period())),
        tolerance: pf.tolerance,
        merged: pf.merged,
        round: pf.round,
        classes: pf.classes(),
        diagram: diagram(pf, DIAGRAM_WIDTH),
    }
}

/// The human-readable analysis.
pub fn analysis_text(a: &AnalysisOut) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} ({} vertices, hull {}, area {:.2} {}²)",
        a.name,
        a.outline_vertices,
        a.hull.len(),
        a.area,
        a.units
    );
    let _ = writeln!(
        s,
        "center of friction ({:.4}, {:.4}) {}",
        a.center[0],
        a.center[1],
        if a.center_given {
            "(given)"
        } else {
            "(area centroid)"
        }
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "  stable   edge   basin (CCW)              width   margin   height"
    );
    for st in &a.stable {
        let _ = writeln!(
            s,
            "  {:>7.3}° {:>4}   ({:>8.3}°, {:>8.3}°)   {:>7.3}°   {:>5.3}   {:>7.3}",
            st.angle_deg,
            st.edge,
            st.basin_deg[0],
            st.basin_deg[1],
            st.basin_width_deg,
            st.margin,
            st.radius
        );
    }
    let _ = writeln!(s);
    let div: Vec<String> = a.divergent_deg.iter().map(|d| format!("{d:.3}°")).collect();
    let _ = writeln!(s, "divergent: {}", div.join(", "));
    if a.metastable.is_empty() {
        let _ = writeln!(s, "metastable edges: none");
    } else {
        for m in &a.metastable {
            let _ = writeln!(
                s,
                "metastable edge {} at {:.3}°: the foot of the center falls on vertex {} (treated as not stable)",
                m.edge, m.angle_deg, m.vertex
            );
        }
    }
    let _ = writeln!(
        s,
        "period: {:.3}° ({} stable edges, {} to tell apart)",
        a.period_deg,
        a.stable.len(),
        a.classes
    );
    let _ = writeln!(
        s,
        "{}",
        tolerance_line(a.tolerance, &a.units, a.merged, a.round)
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "push function (x stable, | divergent, o wrap at 360°):");
    let _ = writeln!(s, "  {}", a.diagram);
    let _ = writeln!(
        s,
        "  0°{:>w$}",
        "360°",
        w = a.diagram.chars().count().saturating_sub(2)
    );
    s
}

/// What the geometric tolerance did, in words.
pub fn tolerance_line(tol: f64, units: &str, merged: usize, round: bool) -> String {
    let t = format!("{} {units}", super::sig9(tol));
    if round {
        format!("round within {t}: nothing to orient (every orientation looks the same to a fence)")
    } else if tol == 0.0 {
        "tolerance 0: every dip of the radius function counts".into()
    } else if merged == 0 {
        format!("tolerance {t}: no dip of the radius function is shallower")
    } else {
        format!(
            "tolerance {t}: {merged} stable orientation{} shallower than it merged into deeper neighbours",
            if merged == 1 { "" } else { "s" }
        )
    }
}
