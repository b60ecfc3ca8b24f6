//! Parts from CAD drawings (SVG and DXF). Each format has a reader that
//! turns the file into pieces of geometry in mm with their sources
//! ([`svg`], [`dxf`]); [`assemble`] joins, cleans and nests them into
//! candidate parts, the same way for both; this module picks the part (or
//! refuses, listing the candidates, when the drawing holds several and none
//! is clearly the part) and checks it is a valid part, naming the drawing's
//! element when it is not.

pub mod assemble;
pub mod dxf;
pub mod flatten;
pub mod svg;

use std::collections::HashSet;

use assemble::{Assembled, Candidate, Drawing, Ring};
use flatten::P;

/// A length unit for `--units`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    Mm,
    Cm,
    M,
    In,
    Ft,
    Pt,
    Px,
}

impl Units {
    pub fn parse(s: &str) -> Option<Units> {
        Some(match s {
            "mm" => Units::Mm,
            "cm" => Units::Cm,
            "m" => Units::M,
            "in" | "inch" | "inches" => Units::In,
            "ft" | "feet" => Units::Ft,
            "pt" => Units::Pt,
            "px" => Units::Px,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Units::Mm => "millimetre",
            Units::Cm => "centimetre",
            Units::M => "metre",
            Units::In => "inch",
            Units::Ft => "foot",
            Units::Pt => "point (1/72 in)",
            Units::Px => "CSS pixel (1/96 in)",
        }
    }

    pub fn mm(self) -> f64 {
        match self {
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::M => 1000.0,
            Units::In => 25.4,
            Units::Ft => 304.8,
            Units::Pt => 25.4 / 72.0,
            Units::Px => 25.4 / 96.0,
        }
    }
}

/// The drawing's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Dxf,
}

impl Format {
    /// From a file name's extension.
    pub fn of(path: &std::path::Path) -> Option<Format> {
        match path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .as_deref()
        {
            Some("svg") => Some(Format::Svg),
            Some("dxf") => Some(Format::Dxf),
            _ => None,
        }
    }
}

/// How to read a drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// Multiplies every coordinate after units.
    pub scale: f64,
    /// Chordal tolerance of flattened curves, and the distance within which
    /// ends join and points snap (mm).
    pub tolerance: f64,
    /// Keep only geometry on this layer (DXF layer, SVG group id or label).
    pub layer: Option<String>,
    /// Keep only geometry with this id (SVG element or group id, DXF handle).
    pub id: Option<String>,
    /// Take the N-th candidate (1-based, as `--list` numbers them).
    pub pick: Option<usize>,
    /// The drawing's unit, overriding what it says or what is assumed.
    pub units: Option<Units>,
    /// Pixels per inch for an SVG without absolute units (default 96).
    pub dpi: Option<f64>,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            scale: 1.0,
            tolerance: 0.05,
            layer: None,
            id: None,
            pick: None,
            units: None,
            dpi: None,
        }
    }
}

/// One candidate, as `--list` shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Listed {
    /// 1-based, largest first.
    pub index: usize,
    /// The source of its outline.
    pub what: String,
    pub layer: Option<String>,
    pub width: f64,
    pub height: f64,
    /// Area of material (holes taken out), mm².
    pub area: f64,
    pub holes: usize,
}

/// Everything the drawing held, before a part is picked.
#[derive(Debug, Clone)]
pub struct Survey {
    pub drawing: Drawing,
    pub assembled: Assembled,
    pub listed: Vec<Listed>,
}

/// What an import produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The outline, in mm (y up), rounded to 1e-6 mm.
    pub outline: Vec<P>,
    /// Holes, in mm.
    pub holes: Vec<Vec<P>>,
    /// Where the outline came from in the drawing.
    pub source: String,
    /// Which candidate it is and why it was taken.
    pub choice: String,
    /// Assumptions made (units).
    pub notes: Vec<String>,
    /// What cleaning did.
    pub cleaned: Vec<String>,
    /// What was not imported, one line a kind, counted.
    pub ignored: Vec<String>,
    /// Outline points that are interior points of flattened curves (as
    /// rounded): hull edges touching one are facets of a curve.
    pub curve_points: HashSet<(u64, u64)>,
}

/// The largest candidate is clearly the part when the others together have
/// less than this fraction of its area.
pub const CLEARLY_THE_PART: f64 = 0.05;

/// A part outside this size (its larger extent, mm) gets a warning: it is
/// unlikely on a conveyor, and most likely read at the wrong scale.
pub const PLAUSIBLE_MM: (f64, f64) = (2.0, 2000.0);

/// Read and assemble a drawing.
pub fn survey(bytes: &[u8], format: Format, o: &ImportOptions) -> Result<Survey, String> {
    let mut drawing = match format {
        Format::Svg => {
            let text = std::str::from_utf8(bytes)
                .map_err(|_| "not an SVG file: it is not UTF-8 text (a compressed .svgz is not supported; unzip it)".to_string())?;
            svg::read(text, o)?
        }
        Format::Dxf => dxf::read(bytes, o)?,
    };
    for (name, what) in [(&o.layer, "layer"), (&o.id, "id")] {
        if let Some(n) = name
            && drawing.keep_named(n, what) == 0
        {
            let mut known: Vec<&str> = drawing
                .sources
                .iter()
                .filter_map(|s| {
                    if what == "layer" {
                        s.layer.as_deref()
                    } else {
                        s.names.first().map(String::as_str)
                    }
                })
                .collect();
            known.sort_unstable();
            known.dedup();
            let shown: Vec<String> = known.iter().take(12).map(|k| format!("{k:?}")).collect();
            return Err(format!(
                "nothing in the drawing is on {what} {n:?}; {}",
                if shown.is_empty() {
                    "it has no named geometry".to_string()
                } else {
                    format!(
                        "it has {}{}",
                        shown.join(", "),
                        if known.len() > 12 { ", …" } else { "" }
                    )
                }
            ));
        }
    }
    let assembled = assemble::assemble(&drawing, o.tolerance);
    let listed = assembled
        .candidates
        .iter()
        .enumerate()
        .map(|(i, c)| Listed {
            index: i + 1,
            what: drawing.sources[c.outline.srcs[0]].what.clone(),
            layer: drawing.sources[c.outline.srcs[0]].layer.clone(),
            width: c.outline.width(),
            height: c.outline.height(),
            area: c.area(),
            holes: c.holes.len(),
        })
        .collect();
    Ok(Survey {
        drawing,
        assembled,
        listed,
    })
}

/// The candidates as a table, for `--list` and for the refusal.
pub fn list_text(listed: &[Listed]) -> String {
    let mut s = String::from("   #  size (mm)              area (mm²)  holes  outline\n");
    for l in listed {
        s.push_str(&format!(
            "{:>4}  {:>9.2} x {:<9.2}  {:>11.2}  {:>5}  {}{}\n",
            l.index,
            l.width,
            l.height,
            l.area,
            l.holes,
            l.what,
            match &l.layer {
                Some(layer) if !l.what.contains(&format!("{layer:?}")) =>
                    format!(" (in {layer:?})"),
                _ => String::new(),
            }
        ));
    }
    s
}

fn round6(p: P) -> P {
    // `+ 0.0` turns -0 into 0.
    [
        (p[0] * 1e6).round() / 1e6 + 0.0,
        (p[1] * 1e6).round() / 1e6 + 0.0,
    ]
}

/// Import a drawing: the part, or an error that says what to do.
pub fn import(bytes: &[u8], format: Format, o: &ImportOptions) -> Result<Imported, String> {
    let s = survey(bytes, format, o)?;
    let cands = &s.assembled.candidates;
    let n = cands.len();
    if n == 0 {
        return Err(nothing_closed(&s, o));
    }
    let (k, choice) = match o.pick {
        Some(p) if p == 0 || p > n => {
            return Err(format!(
                "--pick {p}: the drawing has {n} outline{} (numbered 1 to {n} by --list)",
                if n == 1 { "" } else { "s" }
            ));
        }
        Some(p) => (p - 1, format!("outline {p} of {n} (--pick {p})")),
        None if n == 1 => (0, "the only closed outline".to_string()),
        None => {
            let rest: f64 = cands[1..].iter().map(|c| c.outline.area.abs()).sum();
            if rest < CLEARLY_THE_PART * cands[0].outline.area.abs() {
                (
                    0,
                    format!(
                        "outline 1 of {n}: the other {} together have under a twentieth of its area (--list shows them, --pick N takes another)",
                        n - 1
                    ),
                )
            } else {
                return Err(format!(
                    "the drawing holds {n} separate outlines and none is clearly the part:\n{}pick one with --pick N (or narrow the drawing with --layer NAME or --id ID)",
                    list_text(&s.listed)
                ));
            }
        }
    };
    let c: &Candidate = &cands[k];
    // Open lines longer than the outline and reaching beyond it: the real
    // outline is most likely among them, not closed.
    if o.pick.is_none()
        && let Some(ob) = s.assembled.open_bbox
    {
        let r = &c.outline;
        let perimeter: f64 = (0..r.pts.len())
            .map(|i| {
                let (a, b) = (r.pts[i], r.pts[(i + 1) % r.pts.len()]);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum();
        let m = 0.05 * r.width().max(r.height());
        let beyond = ob[0] < r.bbox[0] - m
            || ob[1] < r.bbox[1] - m
            || ob[2] > r.bbox[2] + m
            || ob[3] > r.bbox[3] + m;
        if beyond && s.assembled.open_length > perimeter {
            return Err(format!(
                "the drawing's open lines ({} pieces, {:.1} mm in all, spanning {:.2} x {:.2} mm) are longer than its closed outline ({:.2} x {:.2} mm, {}) and reach beyond it: the part's outline is most likely among them and not closed. Close it in the drawing (or give a larger --tolerance if its ends nearly meet, now {} mm), or take the closed outline anyway with --pick {}",
                s.assembled.open.len(),
                s.assembled.open_length,
                ob[2] - ob[0],
                ob[3] - ob[1],
                r.width(),
                r.height(),
                s.listed[k].what,
                o.tolerance,
                k + 1
            ));
        }
    }
    let outline: Vec<P> = c.outline.pts.iter().map(|p| round6(*p)).collect();
    let curve_points: HashSet<(u64, u64)> = c
        .outline
        .pts
        .iter()
        .filter(|p| s.drawing.curve_points.contains(&assemble::key(**p)))
        .map(|p| assemble::key(round6(*p)))
        .collect();
    let holes: Vec<Vec<P>> = c
        .holes
        .iter()
        .map(|h| h.pts.iter().map(|p| round6(*p)).collect())
        .collect();
    let vertices = outline.len() + holes.iter().map(Vec::len).sum::<usize>();
    if vertices > crate::limits::MAX_VERTICES {
        return Err(format!(
            "the part would have {vertices} vertices (outline and holes), over the limit of {}; a larger --tolerance flattens its curves into fewer",
            crate::limits::MAX_VERTICES
        ));
    }
    let what = |r: &Ring| s.drawing.sources[r.srcs[0]].what.clone();
    let source = what(&c.outline);
    // The part must be valid: say which element of the drawing is not.
    if let Err(e) = crate::part::Part::with_holes("import", &outline, &holes, None) {
        use crate::part::GeometryError as G;
        let at = |v: &[P], i: usize| {
            let p = v[i.min(v.len() - 1)];
            format!("({:.3}, {:.3}) mm", p[0], p[1])
        };
        let msg = match &e {
            G::SelfIntersecting { a, .. } => format!(
                "{source}: the outline crosses or touches itself near {}; fix the drawing there{}",
                at(&outline, *a),
                if c.outline.srcs.len() > 1 {
                    format!(
                        " (the loop was joined from {} pieces; a smaller --tolerance keeps close ends apart)",
                        c.outline.srcs.len()
                    )
                } else {
                    String::new()
                }
            ),
            G::BadHole { hole, why } => format!(
                "{}: this hole is not a valid outline: {why}",
                what(&c.holes[*hole])
            ),
            G::HoleOutside { hole } => format!(
                "{}: this hole touches or crosses the outline ({source}) or another hole; a part needs material around each hole",
                what(&c.holes[*hole])
            ),
            other => format!("{source}: {other}"),
        };
        return Err(msg);
    }
    let ignored: Vec<String> = s
        .drawing
        .skipped
        .iter()
        .map(|(what, n)| format!("{n} × {what}"))
        .chain((!s.assembled.open.is_empty()).then(|| {
            format!(
                "{} × open pieces that close no loop (construction lines, open cuts), e.g. {}",
                s.assembled.open.len(),
                s.drawing.sources[s.assembled.open[0]].what
            )
        }))
        .chain((n > 1).then(|| format!("{} × other closed outlines (--list shows them)", n - 1)))
        .collect();
    Ok(Imported {
        outline,
        holes,
        source,
        choice,
        notes: s.drawing.notes.clone(),
        cleaned: s.assembled.cleaned.clone(),
        ignored,
        curve_points,
    })
}

/// Why nothing closed, with the first open piece named.
fn nothing_closed(s: &Survey, o: &ImportOptions) -> String {
    let kinds: Vec<String> = s
        .drawing
        .skipped
        .iter()
        .map(|(k, n)| format!("{n} × {k}"))
        .collect();
    let mut m = String::from("no closed outline found");
    if let Some(&first) = s.assembled.open.first() {
        m.push_str(&format!(
            ": {} open piece{} did not close into a loop within the tolerance of {} mm (the first: {}); close the outline in the drawing, or give a larger --tolerance if its ends nearly meet",
            s.assembled.open.len(),
            if s.assembled.open.len() == 1 { "" } else { "s" },
            o.tolerance,
            s.drawing.sources[first].what
        ));
    } else if s.drawing.pieces.is_empty() {
        m.push_str(": the drawing has no lines, curves or shapes");
    }
    if !s.assembled.cleaned.is_empty() {
        m.push_str(&format!("; cleaning: {}", s.assembled.cleaned.join(", ")));
    }
    if !kinds.is_empty() {
        m.push_str(&format!("; not imported: {}", kinds.join(", ")));
    }
    m
}

/// The imported part as a part file, with where it came from and what was
/// assumed and cleaned in its comment.
pub fn to_part_toml(name: &str, imp: &Imported, file: &str) -> String {
    let pts = |v: &[P]| {
        v.iter()
            .map(|[x, y]| format!("[{x:.6}, {y:.6}]"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // A comment is one line: no control characters from the drawing.
    let line = |t: &str| t.replace(|c: char| c.is_control(), " ");
    let mut s = format!(
        "# Imported from {} by onejoc import.\n# outline: {} ({})\n",
        line(file),
        line(&imp.source),
        line(&imp.choice)
    );
    for n in &imp.notes {
        s.push_str(&format!("# {}\n", line(n)));
    }
    if !imp.cleaned.is_empty() {
        s.push_str(&format!("# cleaned: {}\n", line(&imp.cleaned.join(", "))));
    }
    s.push_str(&format!(
        "name = {:?}\nunits = \"mm\"\nvertices = [{}]\n",
        name,
        pts(&imp.outline)
    ));
    if !imp.holes.is_empty() {
        let hs: Vec<String> = imp.holes.iter().map(|h| format!("[{}]", pts(h))).collect();
        s.push_str(&format!("holes = [{}]\n", hs.join(", ")));
    }
    s
}
