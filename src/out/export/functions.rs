//! The part and its functions: outline and stable edges, the radius
//! function, the push function, the compact diagram.

use std::fmt::Write;

use nalgebra::{Point2, Vector2};

use super::{Frame, axes, color, esc, header, stable_mark};
use crate::angle::deg360;
use crate::mechanics::PushFunction;
use crate::out::label;
use crate::part::Part;

/// The part: outline, hull, center of friction, stable edges (with their
/// orientations) and the feet of the center on them.
pub fn part_svg(part: &Part, pf: &PushFunction) -> String {
    let (w, h) = (640.0, 420.0);
    let pts: Vec<Point2<f64>> = part.outline.clone();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &pts {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    let scale = (440.0 / (x1 - x0).max(1e-9)).min(300.0 / (y1 - y0).max(1e-9));
    let ox = (w - (x1 - x0) * scale) / 2.0;
    let oy = 40.0 + (300.0 - (y1 - y0) * scale) / 2.0;
    let map = |p: Point2<f64>| (ox + (p.x - x0) * scale, oy + (y1 - p.y) * scale);
    let mut s = header(
        w,
        h,
        &format!("{}: part, hull, center, stable edges", part.name),
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — hull dashed, center +, stable edges colored</text>",
        esc(&part.name)
    );
    let poly = |v: &[Point2<f64>]| {
        v.iter()
            .map(|p| {
                let (x, y) = map(*p);
                format!("{x:.2},{y:.2}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(
        s,
        "<polygon points=\"{}\" fill=\"#eef3f7\" stroke=\"#222\" stroke-width=\"1.5\"/>",
        poly(&pts)
    );
    for h in &part.holes {
        let _ = writeln!(
            s,
            "<polygon points=\"{}\" fill=\"white\" stroke=\"#222\" stroke-width=\"1.5\"/>",
            poly(h)
        );
    }
    let _ = writeln!(
        s,
        "<polygon points=\"{}\" fill=\"none\" stroke=\"#777\" stroke-dasharray=\"5 4\"/>",
        poly(&pf.hull)
    );
    let m = pf.hull.len();
    for (j, st) in pf.stable.iter().enumerate() {
        let (a, b) = (pf.hull[st.edge], pf.hull[(st.edge + 1) % m]);
        let (ax, ay) = map(a);
        let (bx, by) = map(b);
        let c = color(pf.class_of(j));
        let _ = writeln!(
            s,
            "<line x1=\"{ax:.2}\" y1=\"{ay:.2}\" x2=\"{bx:.2}\" y2=\"{by:.2}\" stroke=\"{c}\" stroke-width=\"4\" opacity=\"0.8\"/>"
        );
        let foot = a + (b - a) * st.foot;
        let (fx, fy) = map(foot);
        let n = Vector2::new(st.angle.cos(), st.angle.sin());
        let (tx, ty) = map(foot + n * (14.0 / scale));
        let _ = writeln!(
            s,
            "<circle cx=\"{fx:.2}\" cy=\"{fy:.2}\" r=\"3\" fill=\"{c}\"/><text x=\"{tx:.2}\" y=\"{ty:.2}\" fill=\"{c}\" text-anchor=\"middle\">{} {:.1}°</text>",
            label(pf.class_of(j)),
            deg360(st.angle)
        );
    }
    let (cx, cy) = map(part.center);
    let _ = writeln!(
        s,
        "<path d=\"M{} {cy:.2}h12M{cx:.2} {}v12\" stroke=\"black\" stroke-width=\"2\"/>",
        cx - 6.0,
        cy - 6.0
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"{}\">center ({:.2}, {:.2}) {} · {} stable edges · period {:.1}° · units {}</text>",
        h - 12.0,
        part.center.x,
        part.center.y,
        if part.center_given {
            "given"
        } else {
            "area centroid"
        },
        pf.stable.len(),
        crate::angle::deg(pf.period()),
        esc(&part.units)
    );
    s.push_str("</svg>\n");
    s
}

/// The radius function `r(theta)` with its minima (stable) and maxima
/// (divergent) marked.
pub fn radius_svg(part: &Part, pf: &PushFunction) -> String {
    let (w, h) = (640.0, 340.0);
    let (x0, y0, cw, ch) = (60.0, 280.0, 560.0, 230.0);
    let samples: Vec<(f64, f64)> = (0..=720)
        .map(|i| (i as f64 * 0.5, pf.radius((i as f64 * 0.5).to_radians())))
        .collect();
    let lo = samples.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    let hi = samples
        .iter()
        .map(|s| s.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let pad = (hi - lo).max(1e-9) * 0.08;
    let (ylo, yhi) = (lo - pad, hi + pad);
    let map = |d: f64, r: f64| (x0 + cw * d / 360.0, y0 - ch * (r - ylo) / (yhi - ylo));
    let mut s = header(w, h, &format!("{}: radius function", part.name));
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — radius function r(θ); minima ✕ are stable, maxima ▲ divergent</text>",
        esc(&part.name)
    );
    let frame = Frame {
        x0,
        y0,
        w: cw,
        h: ch,
    };
    axes(&mut s, &frame, &format!("r(θ) [{}]", part.units), ylo, yhi);
    let path: Vec<String> = samples
        .iter()
        .map(|&(d, r)| {
            let (x, y) = map(d, r);
            format!("{x:.2},{y:.2}")
        })
        .collect();
    let _ = writeln!(
        s,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#222\" stroke-width=\"1.5\"/>",
        path.join(" ")
    );
    for (j, st) in pf.stable.iter().enumerate() {
        let (x, y) = map(deg360(st.angle), st.radius);
        let c = color(pf.class_of(j));
        stable_mark(&mut s, x, y, 8.0, 18.0, c, deg360(st.angle));
    }
    for d in &pf.divergent {
        let (x, y) = map(deg360(d.angle), pf.radius(d.angle));
        let _ = writeln!(
            s,
            "<path d=\"M{x:.2} {}l5 8h-10z\" fill=\"#444\"/>",
            y - 6.0
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The push function as a step plot.
pub fn push_svg(part: &Part, pf: &PushFunction) -> String {
    let (w, h) = (640.0, 340.0);
    let (x0, y0, cw, ch) = (60.0, 280.0, 560.0, 230.0);
    let map = |a: f64, b: f64| (x0 + cw * a / 360.0, y0 - ch * b / 360.0);
    let mut s = header(w, h, &format!("{}: push function", part.name));
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — push function p(θ): each basin is caught on its stable edge</text>",
        esc(&part.name)
    );
    axes(
        &mut s,
        &Frame {
            x0,
            y0,
            w: cw,
            h: ch,
        },
        "p(θ) (degrees)",
        0.0,
        360.0,
    );
    for (j, st) in pf.stable.iter().enumerate() {
        let y = deg360(st.angle);
        let (a, b) = (deg360(st.basin.0), deg360(st.basin.1));
        let c = color(pf.class_of(j));
        let segs: Vec<(f64, f64)> = if a < b {
            vec![(a, b)]
        } else {
            vec![(a, 360.0), (0.0, b)]
        };
        for (u, v) in segs {
            let (x1, yy) = map(u, y);
            let (x2, _) = map(v, y);
            let _ = writeln!(
                s,
                "<line x1=\"{x1:.2}\" y1=\"{yy:.2}\" x2=\"{x2:.2}\" y2=\"{yy:.2}\" stroke=\"{c}\" stroke-width=\"3\"/>"
            );
        }
    }
    for d in &pf.divergent {
        let (x, _) = map(deg360(d.angle), 0.0);
        let _ = writeln!(
            s,
            "<line x1=\"{x:.2}\" y1=\"{y0}\" x2=\"{x:.2}\" y2=\"{}\" stroke=\"#999\" stroke-dasharray=\"3 3\"/>",
            y0 - ch
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The compact diagram (Figure 13): x at stable, | at divergent, a wrap
/// mark at the ends.
pub fn diagram_svg(part: &Part, pf: &PushFunction) -> String {
    let (w, h) = (640.0, 120.0);
    let (x0, y, len) = (40.0, 60.0, 560.0);
    let mut s = header(
        w,
        h,
        &format!("{}: compact push-function diagram", part.name),
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — compact push-function diagram (✕ stable, | divergent, ○ wrap at 360°)</text>",
        esc(&part.name)
    );
    let _ = writeln!(
        s,
        "<line x1=\"{x0}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#222\" stroke-width=\"1.5\"/><circle cx=\"{x0}\" cy=\"{y}\" r=\"5\" fill=\"white\" stroke=\"#222\"/><circle cx=\"{}\" cy=\"{y}\" r=\"5\" fill=\"white\" stroke=\"#222\"/>",
        x0 + len,
        x0 + len
    );
    for (j, st) in pf.stable.iter().enumerate() {
        let x = x0 + len * deg360(st.angle) / 360.0;
        let c = color(pf.class_of(j));
        stable_mark(&mut s, x, y, 10.0, 24.0, c, deg360(st.angle));
    }
    for d in &pf.divergent {
        let x = x0 + len * deg360(d.angle) / 360.0;
        let _ = writeln!(
            s,
            "<line x1=\"{x:.2}\" y1=\"{}\" x2=\"{x:.2}\" y2=\"{}\" stroke=\"#222\" stroke-width=\"2\"/>",
            y - 12.0,
            y + 12.0
        );
    }
    s.push_str("</svg>\n");
    s
}
