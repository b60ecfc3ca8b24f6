//! The plan storyboard (the spirit of the paper's Figure 14).

use std::fmt::Write;

use nalgebra::Rotation2;

use super::{color, esc, header};
use crate::angle::out_deg;
use crate::mechanics::PushFunction;
use crate::out::label;
use crate::part::Part;
use crate::plan::replay::Trace;

/// A plan storyboard (the spirit of Figure 14): one row per stage, each
/// possible orientation drawn resting on the fence before the push, and
/// the push, converging to one.
pub fn storyboard_svg(part: &Part, pf: &PushFunction, trace: &Trace) -> String {
    let r = part.max_radius();
    let cell = 110.0;
    let rows: Vec<(String, Vec<usize>)> = {
        let mut v = vec![("after the initial catch".to_string(), trace.initial.clone())];
        for (k, st) in trace.stages.iter().enumerate() {
            v.push((
                format!(
                    "stage {}: tilt {} {:.1}°, push {:+.2}° → catch",
                    k + 1,
                    st.command.tilt.as_str(),
                    crate::angle::deg(st.command.tilt_angle),
                    crate::angle::deg(st.command.push)
                ),
                st.after.clone(),
            ));
        }
        v
    };
    let cols = trace.initial.len().max(1);
    let (w, h) = (
        (40.0 + cols as f64 * cell).max(640.0),
        50.0 + rows.len() as f64 * (cell + 24.0),
    );
    let mut s = header(w, h, &format!("{}: plan storyboard", part.name));
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-size=\"15\">{} — plan storyboard ({} stages): possible orientations on the fence</text>",
        esc(&part.name),
        trace.stages.len()
    );
    let scale = 0.38 * cell / r;
    for (ri, (title, set)) in rows.iter().enumerate() {
        let top = 40.0 + ri as f64 * (cell + 24.0);
        let _ = writeln!(
            s,
            "<text x=\"10\" y=\"{}\">{}</text>",
            top + 12.0,
            esc(title)
        );
        let fence_y = top + cell + 6.0;
        let _ = writeln!(
            s,
            "<line x1=\"20\" y1=\"{fence_y}\" x2=\"{}\" y2=\"{fence_y}\" stroke=\"#222\" stroke-width=\"2\"/>",
            w - 20.0
        );
        for (ci, &c) in set.iter().enumerate() {
            let st = &pf.stable[c];
            let rot = Rotation2::new(-std::f64::consts::FRAC_PI_2 - st.angle);
            let cx = 20.0 + (ci as f64 + 0.5) * cell;
            let h0 = st.radius;
            let pts: Vec<String> = part
                .outline
                .iter()
                .map(|p| {
                    let q = rot * (p - part.center);
                    format!(
                        "{:.2},{:.2}",
                        cx + q.x * scale,
                        fence_y - (q.y + h0) * scale
                    )
                })
                .collect();
            let col = color(pf.class_of(c));
            let _ = writeln!(
                s,
                "<polygon points=\"{}\" fill=\"{col}\" fill-opacity=\"0.18\" stroke=\"{col}\" stroke-width=\"1.5\"/>",
                pts.join(" ")
            );
            let _ = writeln!(
                s,
                "<text x=\"{cx:.2}\" y=\"{}\" text-anchor=\"middle\" fill=\"{col}\">{} {:.1}°</text>",
                top + 28.0,
                label(pf.class_of(c)),
                out_deg(st.angle)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}
