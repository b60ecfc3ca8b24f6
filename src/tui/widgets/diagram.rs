//! The compact push-function diagram (Figure 13) with the possible
//! orientations and the current push's equivalence range overlaid.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use crate::angle::deg;
use crate::mechanics::diagram::{diagram, diagram_cell};
use crate::tui::app::App;
use crate::tui::theme::{Theme, label};

/// Draw the diagram panel.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let width = area.width.saturating_sub(2) as usize;
    if width < 3 {
        return;
    }
    let inner = width - 2;
    let mut lines = vec![Line::from(diagram(&app.pf, width))];
    // Row: the possible orientations, by label, at their angles.
    let mut now: Vec<Span> = vec![Span::raw(" "); inner + 2];
    for c in app.possible() {
        let cell = diagram_cell(app.pf.stable[c].angle, width) + 1;
        let l = label(c);
        now[cell] = Span::styled(
            l.chars().next().unwrap_or('?').to_string(),
            Style::default().fg(theme.class(c)),
        );
    }
    lines.push(Line::from(now));
    // Row: where the push lands each of them, as '=' over s - range.
    let mut push: Vec<Span> = vec![Span::raw(" "); inner + 2];
    let mut caption = String::from("now: possible orientations");
    if let Some(st) = app.current_stage() {
        for &c in &st.before {
            let s = app.pf.stable[c].angle;
            let (a, b) = (s - st.range.1, s - st.range.0);
            let steps = ((b - a) / std::f64::consts::TAU * inner as f64)
                .ceil()
                .clamp(1.0, inner as f64 + 1.0) as usize;
            for k in 0..=steps {
                let x = a + (b - a) * k as f64 / steps as f64;
                let cell = diagram_cell(x, width) + 1;
                push[cell] = Span::styled("=", Style::default().fg(theme.class(c)));
            }
            let cell = diagram_cell(s - st.command.push, width) + 1;
            let l = label(c);
            push[cell] = Span::styled(
                l.chars().next().unwrap_or('?').to_string(),
                Style::default().fg(theme.class(c)),
            );
        }
        caption = format!(
            "push {:+.2}° in [{:.2}°, {:.2}°]: = landing window before the catch",
            deg(st.command.push),
            deg(st.range.0),
            deg(st.range.1)
        );
    }
    lines.push(Line::from(push));
    lines.push(Line::from(format!(
        " x stable | divergent o 0°/360° · {caption}"
    )));
    let p = Paragraph::new(lines).block(Block::bordered().title(" compact push-function diagram "));
    f.render_widget(p, area);
}
