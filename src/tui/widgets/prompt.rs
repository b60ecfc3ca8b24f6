//! The question before a save replaces a file.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

use std::path::Path;

/// Draw the question: replace `path` (y), save as `free` (n), or not (Esc).
pub fn draw(f: &mut Frame, area: Rect, path: &Path, free: &Path) {
    let lines = vec![
        Line::from(format!(" {} exists.", path.display())),
        Line::from(" y  replace it"),
        Line::from(format!(" n  save as {}", free.display())),
        Line::from(" Esc  do not save"),
    ];
    let w = area
        .width
        .min((lines.iter().map(|l| l.width()).max().unwrap_or(20) as u16 + 4).max(40));
    let h = 6.min(area.height);
    let r = Rect::new(
        area.x + area.width.saturating_sub(w) / 2,
        area.y + area.height.saturating_sub(h) / 2,
        w,
        h,
    );
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(Block::bordered().title(" save the plan ")),
        r,
    );
}
