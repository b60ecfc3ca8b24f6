//! The help overlay: the key table and a legend of the symbols, scrolled
//! with ↑/↓ when the terminal is small; `?` or Esc closes it (`q` quits,
//! as everywhere).

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph};

use crate::tui::keys::KEYS;

/// What the symbols on screen mean.
pub const LEGEND: &[(&str, &str)] = &[
    ("▶", "the current step"),
    (
        "!",
        "a warning: narrow range, small tilt, nearly unstable edge, or a push the stop cannot hold",
    ),
    (
        "✗",
        "where a saved plan breaks (timeline, state panel, verdict); a run that failed (part view)",
    ),
    (
        "≤",
        "a time that is a bound (a hold for the part), not an exact motion",
    ),
    (
        "x ^",
        "stable (radius minimum) and divergent (maximum) orientations in the plots",
    ),
    (
        "| o",
        "divergent orientations and the wrap at 0°/360° in the compact diagram",
    ),
    (
        "=",
        "where a push's range lands each orientation before the catch (diagram)",
    ),
    (
        "A B C",
        "possible orientations: each its label and color everywhere",
    ),
    (
        "m",
        "stability margin: where the center's foot falls on the edge (0.5: its middle)",
    ),
    ("■", "the stop the step uses"),
    (
        "+ ◦",
        "the part's center of friction; the fence's pivot at rest",
    ),
];

/// The help's entries: keys (or a symbol) and what they do.
pub fn entries() -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = KEYS
        .iter()
        .map(|b| (b.label.to_string(), b.help.to_string()))
        .collect();
    v.push((
        "mouse".into(),
        "click a step to go to it, an orientation to follow it; scroll to step".into(),
    ));
    v.push((String::new(), String::new()));
    v.push(("symbols".into(), String::new()));
    v.extend(LEGEND.iter().map(|(s, w)| (s.to_string(), w.to_string())));
    v
}

/// The help as lines of text (each entry on one line).
pub fn lines() -> Vec<String> {
    entries()
        .iter()
        .map(|(k, w)| format!(" {k:<10} {w}"))
        .collect()
}

/// Draw the help overlay over `area`, scrolled by `scroll` lines.
pub fn draw(f: &mut Frame, area: Rect, scroll: u16) {
    let longest = lines()
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(20) as u16;
    let w = (longest + 4).min(area.width);
    let inner_w = w.saturating_sub(2) as usize;
    // Long descriptions wrap under their column.
    let all: Vec<String> = entries()
        .iter()
        .flat_map(|(k, what)| {
            let rows = crate::tui::text::wrap(what, inner_w.saturating_sub(12));
            rows.into_iter().enumerate().map(move |(i, r)| {
                let key = if i == 0 { k.as_str() } else { "" };
                format!(" {key:<10} {}", r.trim_start())
            })
        })
        .collect();
    let h = (all.len() as u16 + 2).min(area.height);
    let rows = h.saturating_sub(2) as usize;
    let max = all.len().saturating_sub(rows);
    let first = (scroll as usize).min(max);
    let shown: Vec<Line> = all
        .iter()
        .skip(first)
        .take(rows)
        .map(|l| Line::from(l.chars().take(inner_w).collect::<String>()))
        .collect();
    let r = Rect::new(
        area.x + area.width.saturating_sub(w) / 2,
        area.y + area.height.saturating_sub(h) / 2,
        w,
        h,
    );
    let more = if first < max {
        " ↓ more (↑/↓, PgDn) "
    } else if first > 0 {
        " ↑ more "
    } else {
        ""
    };
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(shown).block(
            Block::bordered()
                .title(" keys and symbols (? or Esc closes, q quits) ")
                .title_bottom(Line::from(more)),
        ),
        r,
    );
}
