//! The radius function chart and the push function step plot.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::Line as TextLine;
use ratatui::widgets::Block;
use ratatui::widgets::canvas::{Canvas, Line};

use crate::angle::deg360;
use crate::tui::app::App;
use crate::tui::theme::{Theme, label};

/// `r(theta)` over `[0, 360)` with minima (`x`, stable) and maxima (`^`,
/// divergent) marked, and the possible orientations labelled.
pub fn draw_radius(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let (lo, hi) = app.radius_bounds();
    let pad = (hi - lo).max(1e-9) * 0.15;
    let (y0, y1) = (lo - 2.0 * pad, hi + pad);
    let possible = app.possible();
    let canvas = Canvas::default()
        .block(Block::bordered().title(format!(
            " radius r(θ) [{}]: x stable, ^ divergent ",
            app.part.units
        )))
        .marker(Marker::Braille)
        .x_bounds([0.0, 360.0])
        .y_bounds([y0, y1])
        .paint(|ctx| {
            for w in app.radius_samples.windows(2) {
                ctx.draw(&Line::new(w[0].0, w[0].1, w[1].0, w[1].1, theme.fg()));
            }
            ctx.layer();
            for d in &app.pf.divergent {
                ctx.print(
                    deg360(d.angle),
                    app.pf.radius(d.angle),
                    TextLine::styled("^", theme.fence()),
                );
            }
            for (j, s) in app.pf.stable.iter().enumerate() {
                let c = app.pf.class_of(j);
                let on = possible.contains(&c);
                let style = if on { theme.class(c) } else { theme.fence() };
                ctx.print(deg360(s.angle), s.radius, TextLine::styled("x", style));
                if on {
                    ctx.print(
                        deg360(s.angle),
                        y0 + 0.3 * pad,
                        TextLine::styled(label(c), theme.class(c)),
                    );
                }
            }
        });
    f.render_widget(canvas, area);
}

/// The push function as a step plot: each basin maps to its stable
/// orientation.
pub fn draw_push(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let canvas = Canvas::default()
        .block(Block::bordered().title(" push function p(θ): θ → stable orientation "))
        .marker(Marker::Braille)
        .x_bounds([0.0, 360.0])
        .y_bounds([-10.0, 370.0])
        .paint(|ctx| {
            for (j, s) in app.pf.stable.iter().enumerate() {
                let y = deg360(s.angle);
                let (a, b) = (deg360(s.basin.0), deg360(s.basin.1));
                let color = theme.class(app.pf.class_of(j));
                if a < b {
                    ctx.draw(&Line::new(a, y, b, y, color));
                } else {
                    ctx.draw(&Line::new(a, y, 360.0, y, color));
                    ctx.draw(&Line::new(0.0, y, b, y, color));
                }
            }
            if let Some(st) = app.current_stage() {
                // Where the current push sends each possible orientation.
                for &j in &st.before {
                    let x = deg360(app.pf.stable[j].angle - st.command.push);
                    if let Some(to) = app.pf.push_index(app.pf.stable[j].angle - st.command.push) {
                        let c = app.pf.class_of(j);
                        ctx.print(
                            x,
                            deg360(app.pf.stable[to].angle),
                            TextLine::styled(label(c), theme.class(c)),
                        );
                    }
                }
            }
        });
    f.render_widget(canvas, area);
}
