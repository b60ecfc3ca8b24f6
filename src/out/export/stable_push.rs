//! The push that limits the belt speed, after the paper's Figures 8-10.

use std::fmt::Write;

use nalgebra::Point2;

use super::{esc, header};
use crate::angle::out_deg;
use crate::machine::Machine;
use crate::out::speed;
use crate::part::Part;
use crate::stability::LimitingPush;

/// The stable push that limits the plan's belt speed, after the paper's
/// Figures 8-10: the part at its stop in the fence's frame, `V_stable`
/// around it (light: the strict test; dark: the conservative one too), the
/// pivot, and the rotation centers of the push with the belt stopped, at
/// the top belt speed and at the machine's speed (dashed red where they
/// leave `V_stable`).
pub fn stable_push_svg(part: &Part, lim: &LimitingPush, m: &Machine) -> String {
    let (w, h) = (720.0, 460.0);
    let (pw, ph) = (680.0, 340.0);
    let pic = &lim.picture;
    let top = lim.top_belt_speed;
    let i = lim.stage;
    let map = &pic.map;
    let sx = pw / (map.x[1] - map.x[0]);
    let sy = ph / (map.y[1] - map.y[0]);
    let (ox, oy) = (20.0, 60.0);
    let to = |p: Point2<f64>| (ox + (p.x - map.x[0]) * sx, oy + (map.y[1] - p.y) * sy);
    let mut s = header(w, h, &format!("{}: stable push", part.name));
    let top_txt = speed(top, &part.units);
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — limiting push: stage {}, {:+.1}° from {:.1}°, top belt speed {}</text>",
        esc(&part.name),
        i + 1,
        crate::angle::deg(pic.push),
        out_deg(pic.orientation),
        top_txt
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"40\">V_stable (light: strict test; dark: conservative too) and the rotation centers over the belt</text>"
    );
    // V_stable: one rectangle per run of like cells in a row.
    let (cw, ch) = (pw / map.nx as f64, ph / map.ny as f64);
    let _ = writeln!(s, "<g stroke=\"none\">");
    for jj in 0..map.ny {
        let row = &map.cells[jj * map.nx..(jj + 1) * map.nx];
        let mut ii = 0;
        while ii < map.nx {
            let v = row[ii];
            let run = row[ii..].iter().take_while(|&&c| c == v).count();
            if v != 0 {
                let fill = if v == 2 { "#7cb87f" } else { "#cfe8cf" };
                let _ = writeln!(
                    s,
                    "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{fill}\"/>",
                    ox + ii as f64 * cw,
                    oy + ph - (jj + 1) as f64 * ch,
                    run as f64 * cw + 0.05,
                    ch + 0.05
                );
            }
            ii += run;
        }
    }
    let _ = writeln!(s, "</g>");
    let _ = writeln!(
        s,
        "<rect x=\"{ox}\" y=\"{oy}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#888\"/>"
    );
    // Fence (clipped to the frame), stop, part.
    let c = &pic.cfg;
    let (fx0, fy) = to(Point2::new(pic.fence_end.x.max(map.x[0]), 0.0));
    let (fx1, _) = to(Point2::new(c.stop_x, 0.0));
    let _ = writeln!(
        s,
        "<line x1=\"{fx0:.2}\" y1=\"{fy:.2}\" x2=\"{fx1:.2}\" y2=\"{fy:.2}\" stroke=\"#222\" stroke-width=\"3\"/>"
    );
    let top_y = c.hull.iter().map(|p| p.y).fold(0.0, f64::max);
    let (_, sy1) = to(Point2::new(c.stop_x, top_y));
    let _ = writeln!(
        s,
        "<line x1=\"{fx1:.2}\" y1=\"{fy:.2}\" x2=\"{fx1:.2}\" y2=\"{sy1:.2}\" stroke=\"#222\" stroke-width=\"3\"/>"
    );
    for ring in std::iter::once(&c.outline).chain(c.holes.iter()) {
        let pts: Vec<String> = ring
            .iter()
            .map(|p| {
                let (x, y) = to(*p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            s,
            "<polygon points=\"{}\" fill=\"#0b7fab\" fill-opacity=\"0.2\" stroke=\"#0b7fab\" stroke-width=\"1.5\"/>",
            pts.join(" ")
        );
    }
    let (cx, cy) = to(c.center);
    let _ = writeln!(
        s,
        "<circle cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"3\" fill=\"#0b7fab\"/>"
    );
    let (px, py) = to(pic.pivot);
    let _ = writeln!(
        s,
        "<circle cx=\"{px:.2}\" cy=\"{py:.2}\" r=\"4\" fill=\"#222\"/><text x=\"{px:.2}\" y=\"{:.2}\" text-anchor=\"middle\">pivot</text>",
        py + 18.0
    );
    // The curves: belt stopped, top speed, machine speed.
    let styles = [
        ("#555555", "belt stopped (at the pivot)".to_string()),
        ("#2e7d32", format!("top speed {top_txt}")),
        (
            "#c2185b",
            format!(
                "machine: {}",
                crate::out::machine_speed(m.belt_speed, &part.units)
            ),
        ),
    ];
    for (n, (curve, (col, name))) in lim.curves.iter().zip(styles.iter()).enumerate() {
        for wdw in curve.points.windows(2) {
            let (x0, y0) = to(wdw[0].1);
            let (x1, y1) = to(wdw[1].1);
            let (stroke, dash) = if wdw[0].2 && wdw[1].2 {
                (*col, "")
            } else {
                ("#d32f2f", " stroke-dasharray=\"4 3\"")
            };
            let _ = writeln!(
                s,
                "<line x1=\"{x0:.2}\" y1=\"{y0:.2}\" x2=\"{x1:.2}\" y2=\"{y1:.2}\" stroke=\"{stroke}\" stroke-width=\"2.5\"{dash}/>"
            );
        }
        let ly = oy + ph + 22.0 + 18.0 * n as f64;
        let _ = writeln!(
            s,
            "<line x1=\"30\" y1=\"{:.1}\" x2=\"60\" y2=\"{:.1}\" stroke=\"{col}\" stroke-width=\"2.5\"/><text x=\"68\" y=\"{ly:.1}\">{}</text>",
            ly - 4.0,
            ly - 4.0,
            esc(name)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"300\" y=\"{:.1}\">dashed red: outside V_stable (the stop cannot hold it)</text>",
        oy + ph + 22.0
    );
    let _ = writeln!(
        s,
        "<text x=\"300\" y=\"{:.1}\">fence {:.0} {}, {}, pushes {}°/s</text>",
        oy + ph + 40.0,
        lim.fence,
        part.units,
        super::pivot_long(m.pivot),
        m.push_speed_deg
    );
    s.push_str("</svg>\n");
    s
}
