//! The status bar and the error banner.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::tui::app::App;
use crate::tui::theme::Theme;

/// Draw the status bar (and the banner, when there is an error).
pub fn draw(f: &mut Frame, status: Rect, banner: Option<Rect>, app: &App, theme: Theme) {
    let file = app
        .part_path
        .as_ref()
        .map_or("(bundled)".to_string(), |p| p.display().to_string());
    let plan = match &app.shown {
        None => "planning…".to_string(),
        Some(s) if s.failure.is_some() => "no plan".to_string(),
        Some(s) => match s.trace.verdict.broken() {
            Some(b) => match b.at {
                crate::plan::replay::BreakAt::Stage(k) => format!("✗ breaks at stage {}", k + 1),
                crate::plan::replay::BreakAt::End => "✗ breaks at the end".to_string(),
            },
            None => crate::plan::stages_word(s.trace.stages.len()),
        },
    };
    let plan = if app.planning && app.shown.is_some() {
        format!("{plan} · replanning…")
    } else {
        plan
    };
    let reload = app
        .last_reload
        .as_ref()
        .map_or(String::new(), |t| format!(" │ reloaded {t}"));
    let msg = app
        .status
        .as_ref()
        .map_or(String::new(), |m| format!(" │ {m}"));
    let play = if app.playing { " │ ▶ playing" } else { "" };
    let text = format!(
        " {} — {} │ {} │ {}{}{}{} │ ? help ",
        app.part.name,
        file,
        app.options_text(),
        plan,
        reload,
        play,
        msg
    );
    f.render_widget(
        Paragraph::new(Line::from(Span::styled(text, theme.status()))).style(theme.status()),
        status,
    );
    if let (Some(b), Some(e)) = (banner, &app.error) {
        f.render_widget(
            Paragraph::new(Line::from(Span::styled(e.clone(), theme.error()))).style(theme.error()),
            b,
        );
    }
}
