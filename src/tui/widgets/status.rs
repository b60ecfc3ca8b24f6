//! The status bar, the key hints (or the latest message) and the error
//! banner.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use crate::plan::replay::BreakAt;
use crate::tui::app::App;
use crate::tui::keys::hints;
use crate::tui::theme::Theme;

/// The status bar's fields, the most important first (a narrow bar
/// drops the last ones).
pub fn status_fields(app: &App) -> Vec<String> {
    let file = app
        .part_path
        .as_ref()
        .map_or("(bundled)".to_string(), |p| p.display().to_string());
    let plan = match &app.shown {
        _ if !app.part_ok => "no part yet".to_string(),
        None if app.planning => match app.progress {
            Some(w) if w > 0 => format!("planning… {w} states · Esc cancels"),
            _ => "planning… Esc cancels".to_string(),
        },
        None => "no plan".to_string(),
        Some(s) if s.failure.is_some() => "not orientable".to_string(),
        Some(s) => match s.trace.verdict.broken() {
            Some(b) => match b.at {
                BreakAt::Stage(k) => format!("✗ breaks at stage {}", k + 1),
                BreakAt::End => "✗ breaks at the end".to_string(),
            },
            None => crate::plan::stages_word(s.trace.stages.len()),
        },
    };
    let plan = if app.planning && app.shown.is_some() {
        format!("{plan} · replanning…")
    } else {
        plan
    };
    let mut v = vec![format!(" {}", app.part.name), plan];
    match (&app.saved, app.exploring) {
        (Some(_), true) => v.push("exploring (e: back)".into()),
        (Some(_), false) => v.push("debugging".into()),
        _ => {}
    }
    if app.playing {
        v.push(format!("▶ {}×", app.speed));
    }
    if !app.goto.is_empty() {
        v.push(format!("go to step {}_", app.goto));
    }
    v.push(app.options_text());
    v.push(file);
    if let Some(t) = &app.last_reload {
        v.push(format!("reloaded {t}"));
    }
    v
}

/// `parts` joined by `sep`, as many as fit in `width` columns (the first
/// always), and `last` at the end when given.
fn fit(parts: &[String], sep: &str, width: usize, last: Option<&str>) -> String {
    let mut out = String::new();
    let room = width.saturating_sub(last.map_or(0, |l| l.chars().count() + sep.chars().count()));
    for (i, p) in parts.iter().enumerate() {
        let add = if i == 0 {
            p.clone()
        } else {
            format!("{sep}{p}")
        };
        if i > 0 && out.chars().count() + add.chars().count() > room {
            break;
        }
        out.push_str(&add);
    }
    if let Some(l) = last {
        out.push_str(sep);
        out.push_str(l);
    }
    out
}

/// Draw the status bar, the hints row, and the banner when there is an
/// error.
pub fn draw(
    f: &mut Frame,
    status: Rect,
    hint_row: Rect,
    banner: Option<Rect>,
    app: &App,
    theme: Theme,
) {
    let w = status.width as usize;
    f.render_widget(
        Paragraph::new(Line::from(Span::styled(
            fit(&status_fields(app), " │ ", w, None),
            theme.status(),
        )))
        .style(theme.status()),
        status,
    );
    let line = match &app.status {
        Some((m, true)) => Line::from(Span::styled(format!(" {m}"), theme.error())),
        Some((m, false)) => Line::from(format!(" {m}")),
        None => {
            let mut h: Vec<String> = hints(app.hint_mode())
                .into_iter()
                .filter(|x| *x != "? help")
                .map(str::to_string)
                .collect();
            if app.focus == crate::tui::app::Focus::State {
                h.insert(0, "↑↓ follow".into());
            }
            if let Some(first) = h.first_mut() {
                first.insert(0, ' ');
            }
            Line::from(fit(&h, " · ", hint_row.width as usize, Some("? help")))
        }
    };
    f.render_widget(Paragraph::new(line).wrap(Wrap { trim: false }), hint_row);
    if let (Some(b), Some(e)) = (banner, &app.error) {
        f.render_widget(
            Paragraph::new(Line::from(Span::styled(e.clone(), theme.error())))
                .style(theme.error())
                .wrap(Wrap { trim: false }),
            b,
        );
    }
}
