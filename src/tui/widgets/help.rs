//! The help overlay, generated from the key table.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph};

use crate::tui::keys::KEYS;

/// Draw the help overlay centred in `area`.
pub fn draw(f: &mut Frame, area: Rect) {
    let mut lines: Vec<Line> = KEYS
        .iter()
        .map(|b| Line::from(format!(" {:<14} {}", b.label, b.help)))
        .collect();
    lines.push(Line::from(
        " mouse          click a timeline step to jump; scroll to step",
    ));
    let w = lines.iter().map(|l| l.width()).max().unwrap_or(20) as u16 + 4;
    let h = lines.len() as u16 + 2;
    let r = Rect::new(
        area.x + area.width.saturating_sub(w) / 2,
        area.y + area.height.saturating_sub(h) / 2,
        w.min(area.width),
        h.min(area.height),
    );
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" keys (? to close) ")),
        r,
    );
}
