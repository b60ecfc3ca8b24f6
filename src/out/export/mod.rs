//! Pictures for reports (`onejoc export`): the part, the radius
//! function, the push function, the compact diagram, a plan storyboard in
//! the spirit of the paper's Figure 14 and the push that limits the belt
//! speed after Figures 8-10, as SVG files.
//!
//! The SVG is written directly: a handful of lines, polylines and text
//! elements, deterministic (tests compare the files byte for byte), with no
//! plotting dependency.

mod design;
mod functions;
mod png;
mod stable_push;
mod storyboard;

use std::fmt::Write;

pub use design::design_front_svg;
pub use design::pivot_long;
pub(crate) use design::{limit_words, pivot_words};
pub use functions::{diagram_svg, part_svg, push_svg, radius_svg};
pub use png::svg_to_png;
pub use stable_push::stable_push_svg;
pub use storyboard::storyboard_svg;

use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::plan::replay::Trace;
use crate::stability::LimitingPush;

pub(crate) const PALETTE: [&str; 8] = [
    "#0b7fab", "#c2185b", "#b8860b", "#2e7d32", "#5e35b1", "#d84315", "#00838f", "#6d4c41",
];

/// The color of the design front (`export --design`).
pub fn front_color() -> &'static str {
    color(0)
}

pub(crate) fn color(c: usize) -> &'static str {
    PALETTE[c % PALETTE.len()]
}

pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub(crate) fn header(w: f64, h: f64, title: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n<title>{}</title>\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n",
        esc(title)
    )
}

/// Where a chart goes: bottom-left corner `(x0, y0)`, width and height.
#[derive(Clone, Copy)]
pub(crate) struct Frame {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) w: f64,
    pub(crate) h: f64,
}

/// A chart frame's axes, with x ticks every 45° over `[0, 360]` and y
/// ticks at `ylo`, `yhi`.
pub(crate) fn axes(s: &mut String, f: &Frame, ylabel: &str, ylo: f64, yhi: f64) {
    let Frame { x0, y0, w, h } = *f;
    let _ = writeln!(
        s,
        "<g stroke=\"#444\" fill=\"none\"><line x1=\"{x0}\" y1=\"{y0}\" x2=\"{}\" y2=\"{y0}\"/><line x1=\"{x0}\" y1=\"{y0}\" x2=\"{x0}\" y2=\"{}\"/></g>",
        x0 + w,
        y0 - h
    );
    for k in 0..=8 {
        let x = x0 + w * k as f64 / 8.0;
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{y0}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#444\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{}°</text>",
            y0 + 4.0,
            y0 + 16.0,
            k * 45
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">θ (orientation, degrees)</text>",
        x0 + w / 2.0,
        y0 + 32.0
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{ylo:.1}</text><text x=\"{}\" y=\"{}\" text-anchor=\"end\">{yhi:.1}</text>",
        x0 - 4.0,
        y0,
        x0 - 4.0,
        y0 - h + 4.0
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" transform=\"rotate(-90 {} {})\" text-anchor=\"middle\">{}</text>",
        x0 - 34.0,
        y0 - h / 2.0,
        x0 - 34.0,
        y0 - h / 2.0,
        esc(ylabel)
    );
}

/// A stable orientation's mark: a cross of `size` at `(x, y)` in color `c`,
/// labelled with its angle `dy` below.
pub(crate) fn stable_mark(
    s: &mut String,
    x: f64,
    y: f64,
    size: f64,
    dy: f64,
    c: &str,
    angle_deg: f64,
) {
    let h = size / 2.0;
    let _ = writeln!(
        s,
        "<path d=\"M{} {}l{size} {size}M{} {}l-{size} {size}\" stroke=\"{c}\" stroke-width=\"2.5\"/><text x=\"{x:.2}\" y=\"{}\" fill=\"{c}\" text-anchor=\"middle\">{angle_deg:.1}°</text>",
        x - h,
        y - h,
        x + h,
        y - h,
        y + dy
    );
}

/// What the pictures of a plan need: its replay, the push that limits its
/// belt speed (from the stable-push analysis) and the machine.
#[derive(Debug, Clone, Copy)]
pub struct PlanPictures<'a> {
    /// The plan replayed on the part.
    pub trace: &'a Trace,
    /// The limiting push, when the plan has pushes.
    pub limiting: Option<&'a LimitingPush>,
    /// The machine.
    pub machine: &'a Machine,
}

/// All pictures of a part (and its plan, if any), as `(file name, SVG)`.
pub fn pictures(
    part: &Part,
    pf: &PushFunction,
    plan: Option<PlanPictures>,
) -> Vec<(String, String)> {
    let mut v = vec![
        ("part.svg".to_string(), part_svg(part, pf)),
        ("radius.svg".to_string(), radius_svg(part, pf)),
        ("push.svg".to_string(), push_svg(part, pf)),
        ("diagram.svg".to_string(), diagram_svg(part, pf)),
    ];
    if let Some(p) = plan {
        v.push((
            "storyboard.svg".to_string(),
            storyboard_svg(part, pf, p.trace),
        ));
        if let Some(l) = p.limiting {
            v.push((
                "stable_push.svg".to_string(),
                stable_push_svg(part, l, p.machine),
            ));
        }
    }
    v
}
