//! The design search's front (`export --design`): parts per minute against
//! fence length for every design that feeds the parts, the Pareto front
//! joined, the chosen design ringed and described.

use std::fmt::Write;

use super::{color, esc, header};
use crate::design::Design;
use crate::machine::Pivot;
use crate::mechanics::PushFunction;
use crate::part::Part;

/// A tick step of about `span / n`: 1, 2 or 5 times a power of ten.
fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(f64::MIN_POSITIVE);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

/// What limits a design, in words.
pub(crate) fn limit_words(parts: &[(Part, PushFunction)], d: &Design) -> String {
    match &d.limited_by {
        None if d.limit == crate::design::Limit::Reach => {
            "the reach: a faster belt leaves no plan the machine can execute".to_string()
        }
        None => "the belt cap".to_string(),
        Some((i, b)) => {
            let what = if b.final_tilt {
                "final tilt's return".to_string()
            } else {
                format!("stage {} {}", b.stage, b.motion.as_str())
            };
            let who = if parts.len() > 1 {
                format!("{}: ", parts[*i].0.name)
            } else {
                String::new()
            };
            format!("{who}{what} from {:.1}°", b.orientation_deg)
        }
    }
}

/// The pivot in words: `fixed`, `rolling r 9.2` (to 0.1, as the grid's
/// radii are fractions of the part's).
pub(crate) fn pivot_words(p: Pivot) -> String {
    match p {
        Pivot::Fixed => "fixed".to_string(),
        Pivot::Rolling { radius } => format!("rolling r {}", r1(radius)),
    }
}

/// The pivot in a sentence: `fixed joint`, `rolling pivot r 9.2`.
pub fn pivot_long(p: Pivot) -> String {
    match p {
        Pivot::Fixed => "fixed joint".to_string(),
        Pivot::Rolling { radius } => format!("rolling pivot r {}", r1(radius)),
    }
}

/// `x` to one decimal, without a trailing `.0`.
fn r1(x: f64) -> String {
    let s = format!("{x:.1}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_string)
}

/// The front of a design search as SVG: every design of `feeding` (dots: a
/// fixed joint; diamonds: a rolling pivot), the `front` joined in order of
/// fence length, and `chosen` ringed, with its figures below the chart.
pub fn design_front_svg(
    parts: &[(Part, PushFunction)],
    (feeding, front): (&[Design], &[Design]),
    chosen: &Design,
) -> String {
    let (w, h) = (720.0, 480.0);
    let (x0, y0, cw, ch) = (80.0, 370.0, 600.0, 290.0);
    let names: Vec<&str> = parts.iter().map(|(p, _)| p.name.as_str()).collect();
    let mut s = header(w, h, &format!("{}: machine designs", names.join(", ")));
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — parts per minute against fence length</text>",
        esc(&names.join(", "))
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"40\">{} designs feed {} (every push and tilt return stable for every pressure distribution); {} on the front</text>",
        feeding.len(),
        if parts.len() == 1 { "it" } else { "them all" },
        front.len()
    );
    // Ranges: from 0 parts a minute; the fence lengths padded.
    let (mut lo, mut hi, mut top) = (f64::INFINITY, 0.0f64, 0.0f64);
    for d in feeding {
        lo = lo.min(d.params.fence_length);
        hi = hi.max(d.params.fence_length);
        top = top.max(d.parts_per_minute);
    }
    if !lo.is_finite() {
        (lo, hi) = (chosen.params.fence_length, chosen.params.fence_length);
    }
    let xs = nice_step((hi - lo).max(hi * 0.1).max(1.0), 6.0);
    // (Padded, so no point sits on an axis.)
    let pad = 0.04 * (hi - lo).max(hi * 0.1);
    let (xlo, xhi) = (
        ((lo - pad) / xs).floor() * xs,
        ((hi + pad) / xs).ceil() * xs,
    );
    let (xlo, xhi) = if xhi > xlo {
        (xlo, xhi)
    } else {
        (xlo - xs, xhi + xs)
    };
    let ys = nice_step(top.max(1e-9), 5.0);
    let yhi = ((top / ys).ceil() * ys).max(ys);
    let px = |x: f64| x0 + cw * (x - xlo) / (xhi - xlo);
    let py = |y: f64| y0 - ch * y / yhi;
    let _ = writeln!(
        s,
        "<g stroke=\"#444\" fill=\"none\"><line x1=\"{x0}\" y1=\"{y0}\" x2=\"{}\" y2=\"{y0}\"/><line x1=\"{x0}\" y1=\"{y0}\" x2=\"{x0}\" y2=\"{}\"/></g>",
        x0 + cw,
        y0 - ch
    );
    let mut x = xlo;
    while x <= xhi + xs * 1e-6 {
        let xp = px(x);
        let _ = writeln!(
            s,
            "<line x1=\"{xp:.1}\" y1=\"{y0}\" x2=\"{xp:.1}\" y2=\"{}\" stroke=\"#444\"/><text x=\"{xp:.1}\" y=\"{}\" text-anchor=\"middle\">{x:.0}</text>",
            y0 + 4.0,
            y0 + 16.0
        );
        x += xs;
    }
    let mut y = 0.0;
    while y <= yhi + ys * 1e-6 {
        let yp = py(y);
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{yp:.1}\" x2=\"{x0}\" y2=\"{yp:.1}\" stroke=\"#444\"/><line x1=\"{x0}\" y1=\"{yp:.1}\" x2=\"{}\" y2=\"{yp:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            x0 - 4.0,
            x0 + cw,
            x0 - 6.0,
            yp + 4.0,
            trim(y, ys)
        );
        y += ys;
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">fence length, {}</text>",
        x0 + cw / 2.0,
        y0 + 34.0,
        esc(&parts
            .first()
            .map_or("mm".to_string(), |(p, _)| p.units.clone()))
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" transform=\"rotate(-90 {} {})\" text-anchor=\"middle\">parts per minute (the slowest part's)</text>",
        x0 - 50.0,
        y0 - ch / 2.0,
        x0 - 50.0,
        y0 - ch / 2.0
    );
    // Every design: grey; the front's in color.
    let mark = |s: &mut String, d: &Design, fill: &str, size: f64| {
        let (xp, yp) = (px(d.params.fence_length), py(d.parts_per_minute));
        let _ = match d.params.pivot {
            Pivot::Fixed => writeln!(
                s,
                "<circle cx=\"{xp:.2}\" cy=\"{yp:.2}\" r=\"{size}\" fill=\"{fill}\"/>"
            ),
            Pivot::Rolling { .. } => writeln!(
                s,
                "<path d=\"M{xp:.2} {:.2}l{size} {size}l-{size} {size}l-{size} -{size}z\" fill=\"{fill}\"/>",
                yp - size
            ),
        };
    };
    for d in feeding {
        mark(&mut s, d, "#b0b0b0", 3.5);
    }
    let front_color = super::front_color();
    if front.len() > 1 {
        let pts: Vec<String> = front
            .iter()
            .map(|d| {
                format!(
                    "{:.2},{:.2}",
                    px(d.params.fence_length),
                    py(d.parts_per_minute)
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{front_color}\" stroke-width=\"2\"/>",
            pts.join(" ")
        );
    }
    for d in front {
        mark(&mut s, d, front_color, 4.5);
    }
    let (cx, cy) = (px(chosen.params.fence_length), py(chosen.parts_per_minute));
    let _ = writeln!(
        s,
        "<circle cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"9\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>",
        color(1)
    );
    // The legend, and the chosen design in words.
    let ly = y0 + 56.0;
    let _ = writeln!(
        s,
        "<circle cx=\"20\" cy=\"{}\" r=\"3.5\" fill=\"#b0b0b0\"/><text x=\"30\" y=\"{ly}\">fixed joint</text><path d=\"M120 {}l3.5 3.5l-3.5 3.5l-3.5 -3.5z\" fill=\"#b0b0b0\"/><text x=\"130\" y=\"{ly}\">rolling pivot</text><line x1=\"230\" y1=\"{}\" x2=\"250\" y2=\"{}\" stroke=\"{front_color}\" stroke-width=\"2\"/><text x=\"256\" y=\"{ly}\">the front</text><circle cx=\"340\" cy=\"{}\" r=\"6\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/><text x=\"352\" y=\"{ly}\">chosen</text>",
        ly - 4.0,
        ly - 7.5,
        ly - 4.0,
        ly - 4.0,
        ly - 4.0,
        color(1)
    );
    let m = &chosen.machine;
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"{}\">chosen: fence {:.0} mm, {}, push {}°/s, tilt cap {}°, belt {:.2} mm/s: {:.2} parts/min</text>",
        ly + 22.0,
        chosen.params.fence_length,
        pivot_long(chosen.params.pivot),
        chosen.params.push_speed_deg,
        chosen.params.tilt_cap_deg,
        m.belt_speed,
        chosen.parts_per_minute
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"{}\">its belt is limited by {}</text>",
        ly + 40.0,
        esc(&limit_words(parts, chosen))
    );
    s.push_str("</svg>\n");
    s
}

/// A tick label: as many decimals as the step needs.
fn trim(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step(600.0, 6.0), 100.0);
        assert_eq!(nice_step(0.23, 5.0), 0.05);
        assert_eq!(nice_step(7.0, 6.0), 2.0);
        assert_eq!(trim(0.15, 0.05), "0.15");
        assert_eq!(trim(300.0, 100.0), "300");
    }
}
