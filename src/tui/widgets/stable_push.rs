//! The stable-push view (the paper's Figures 8-10): for the current stage's
//! push and one possible orientation, the part at its stop in the fence's
//! frame, `V_stable` around it, and the curve of rotation centers the push
//! traces at the machine's speeds.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line as TextLine, Span};
use ratatui::widgets::canvas::{Canvas, Line, Points};
use ratatui::widgets::{Block, Paragraph, Wrap};

use crate::angle::{deg, out_deg};
use crate::stability::fit_aspect;
use crate::tui::app::App;
use crate::tui::theme::Theme;

/// Draw the view into `area` (the function plots' place).
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let Some((stage, case, pic)) = &app.push_picture else {
        let msg = if app.shown.as_ref().is_none_or(|s| s.trace.stages.is_empty()) {
            "stable-push view: this plan has no pushes (v: back)"
        } else {
            "stable-push view: nothing to show (v: back)"
        };
        f.render_widget(
            Paragraph::new(msg)
                .wrap(Wrap { trim: true })
                .block(Block::bordered().title(" stable push ")),
            area,
        );
        return;
    };
    let units = &app.part.units;
    let n_cases = app
        .shown
        .as_ref()
        .and_then(|s| s.trace.stages.get(*stage))
        .map_or(1, |s| crate::plan::members(&app.pf, &s.before).len());
    let title = format!(
        " stable push {}: {:+.1}° from {:.1}° [{}/{} o] ",
        stage + 1,
        deg(pic.push),
        out_deg(pic.orientation),
        case + 1,
        n_cases
    );
    let verdict = match (pic.exit, pic.return_exit) {
        (None, None) => "stable".to_string(),
        (Some(a), None) => format!("leaves at {:.1}°", deg(a)),
        (None, Some(r)) => format!("the return leaves at {:.1}°", deg(r)),
        (Some(a), Some(r)) => format!("leaves at {:.1}°, return at {:.1}°", deg(a), deg(r)),
    };
    let top = crate::out::speed_band(pic.least_belt_speed, pic.top_belt_speed, units);
    let mut footer = format!(
        " {}: {verdict} · top {top} ",
        crate::out::machine_speed(app.opts.machine.belt_speed, units)
    );
    // A narrow panel keeps the verdict and the top speed.
    if footer.chars().count() + 2 > area.width as usize {
        footer = format!(" {verdict} · top {top} ");
    }
    let m = &pic.map;
    // Keep proportions (a cell is about twice as tall as wide); the map is
    // framed for this panel already, unless the size changed since.
    let inner_w = area.width.saturating_sub(2).max(1) as f64;
    let inner_h = area.height.saturating_sub(2).max(1) as f64;
    let ([x0, x1], [y0, y1]) = fit_aspect(m.x, m.y, inner_w / (2.0 * inner_h));
    let (exact_c, cons_c, bad_c, good_c) = if theme.color {
        (
            Color::DarkGray,
            Color::Green,
            Color::LightRed,
            Color::LightCyan,
        )
    } else {
        (Color::Reset, Color::Reset, Color::Reset, Color::Reset)
    };
    let mut exact_pts = Vec::new();
    let mut cons_pts = Vec::new();
    for j in 0..m.ny {
        for i in 0..m.nx {
            let p = m.at(i, j);
            // Conservative cells get a second dot, so the two regions
            // differ without color too.
            let (dx, dy) = (
                0.5 * (m.x[1] - m.x[0]) / m.nx as f64,
                0.5 * (m.y[1] - m.y[0]) / m.ny as f64,
            );
            match m.cells[j * m.nx + i] {
                2 => {
                    cons_pts.push((p.x, p.y));
                    cons_pts.push((p.x + dx, p.y + dy));
                }
                1 => exact_pts.push((p.x, p.y)),
                _ => {}
            }
        }
    }
    let canvas = Canvas::default()
        .block(
            Block::bordered()
                .title(title)
                .title_bottom(TextLine::from(footer)),
        )
        .marker(Marker::Braille)
        .x_bounds([x0, x1])
        .y_bounds([y0, y1])
        .paint(|ctx| {
            ctx.draw(&Points {
                coords: &exact_pts,
                color: exact_c,
            });
            ctx.draw(&Points {
                coords: &cons_pts,
                color: cons_c,
            });
            ctx.layer();
            // The fence (to its far end or the frame's edge) and the stop.
            let c = &pic.cfg;
            let left = pic.fence_end.x.max(x0);
            ctx.draw(&Line::new(left, 0.0, c.stop_x, 0.0, theme.fence()));
            let top_y = c.hull.iter().map(|p| p.y).fold(0.0, f64::max);
            ctx.draw(&Line::new(c.stop_x, 0.0, c.stop_x, top_y, theme.fence()));
            // The part.
            for ring in std::iter::once(&c.outline).chain(c.holes.iter()) {
                for k in 0..ring.len() {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    ctx.draw(&Line::new(a.x, a.y, b.x, b.y, theme.fg()));
                }
            }
            ctx.print(c.center.x, c.center.y, TextLine::styled("+", theme.fg()));
            // The return from the tilt (its own speed: farther out), dim
            // where it holds.
            for w in pic.return_curve.windows(2) {
                let col = if w[0].2 && w[1].2 { theme.dim() } else { bad_c };
                ctx.draw(&Line::new(w[0].1.x, w[0].1.y, w[1].1.x, w[1].1.y, col));
            }
            // The rotation-center curve: in V_stable, then out of it.
            for w in pic.curve.windows(2) {
                let col = if w[0].2 && w[1].2 { good_c } else { bad_c };
                ctx.draw(&Line::new(w[0].1.x, w[0].1.y, w[1].1.x, w[1].1.y, col));
            }
            if let Some(first) = pic.curve.first() {
                ctx.print(
                    first.1.x,
                    first.1.y,
                    TextLine::styled("0°", Style::default().fg(good_c)),
                );
            }
            if let Some(bad) = pic.curve.iter().find(|c| !c.2) {
                ctx.print(
                    bad.1.x,
                    bad.1.y,
                    TextLine::styled("×", Style::default().fg(bad_c)),
                );
            }
            ctx.print(
                pic.pivot.x,
                pic.pivot.y,
                TextLine::styled("◆ pivot", theme.dim()),
            );
            let legend = TextLine::from(vec![
                Span::styled("⣿ V_stable ", Style::default().fg(exact_c)),
                Span::styled("⣿ conservative ", Style::default().fg(cons_c)),
                Span::styled("─ push ", Style::default().fg(good_c)),
                Span::styled("× leaves ", Style::default().fg(bad_c)),
                Span::styled("─ return", Style::default().fg(theme.dim())),
            ]);
            ctx.print(x0 + 0.01 * (x1 - x0), y1 - 0.02 * (y1 - y0), legend);
        });
    f.render_widget(canvas, area);
}
