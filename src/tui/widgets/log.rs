//! The message log: every message and error since the dashboard started,
//! in full, the newest at the bottom; ↑/↓ scroll back.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

use crate::tui::app::App;
use crate::tui::theme::Theme;

/// Draw the log over `area`, `back` lines up from the newest.
pub fn draw(f: &mut Frame, area: Rect, app: &App, back: u16, theme: Theme) {
    let r = Rect::new(
        area.x + 2,
        area.y + 1,
        area.width.saturating_sub(4),
        area.height.saturating_sub(2),
    );
    let mut lines: Vec<Line> = app
        .log
        .iter()
        .map(|e| {
            let at = e.at.as_ref().map_or(String::new(), |t| format!("{t} "));
            let text = format!("{at}{}", e.text);
            if e.error {
                Line::from(Span::styled(text, theme.warn()))
            } else {
                Line::from(text)
            }
        })
        .collect();
    if lines.is_empty() {
        lines.push(Line::from("nothing yet"));
    }
    // Wrapped rows are at most the width; show the newest at the bottom.
    let inner = r.height.saturating_sub(2) as usize;
    let skip = lines.len().saturating_sub(inner + back as usize);
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(lines.into_iter().skip(skip).collect::<Vec<_>>())
            .wrap(Wrap { trim: false })
            .block(Block::bordered().title(format!(
                " message log: {} (↑/↓ scroll, Esc closes) ",
                app.log.len()
            ))),
        r,
    );
}
