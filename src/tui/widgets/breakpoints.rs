//! The breakpoint menu: conditions that stop playing (space) and `c` at a
//! step. ↑/↓ choose, space toggles, +/- change the number, Esc closes.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph};

use crate::tui::app::App;
use crate::tui::theme::Theme;

/// The menu's rows.
pub fn rows(app: &App) -> [String; 4] {
    let b = &app.breakpoints;
    let on = |x: bool| if x { "[x]" } else { "[ ]" };
    [
        format!(
            "{} the set of possible orientations does not shrink at a catch",
            on(b.no_shrink)
        ),
        format!(
            "{} a push is not stable (the stable-push analysis)",
            on(b.unstable_push)
        ),
        match b.tilt_margin {
            Some(m) => format!(
                "{} a tilt is within {m:.0}° of an edge's limit (+/-)",
                on(true)
            ),
            None => format!("{} a tilt is within N° of an edge's limit", on(false)),
        },
        match b.narrow_range {
            Some(m) => format!("{} a push's range is narrower than {m:.0}° (+/-)", on(true)),
            None => format!("{} a push's range is narrower than N°", on(false)),
        },
    ]
}

/// Draw the menu with `cursor` on a row.
pub fn draw(f: &mut Frame, area: Rect, app: &App, cursor: usize, theme: Theme) {
    let rs = rows(app);
    let w = (rs.iter().map(|r| r.chars().count()).max().unwrap_or(20) as u16 + 6).min(area.width);
    let h = (rs.len() as u16 + 2).min(area.height);
    let r = Rect::new(
        area.x + area.width.saturating_sub(w) / 2,
        area.y + area.height.saturating_sub(h) / 2,
        w,
        h,
    );
    let lines: Vec<Line> = rs
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let text = format!("{} {t}", if i == cursor { "▶" } else { " " });
            if i == cursor {
                Line::from(Span::styled(text, theme.highlight()))
            } else {
                Line::from(text)
            }
        })
        .collect();
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(lines).block(
            Block::bordered()
                .title(" breakpoints: play and c stop there (space toggles, Esc closes) "),
        ),
        r,
    );
}
