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
    let plan = match (&app.plan.failure, &app.plan.flagged) {
        (Some(_), _) => "no plan".to_string(),
        (_, Some((k, _))) => format!("breaks at stage {}", k + 1),
        _ => crate::plan::stages_word(app.plan.stages.len()),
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
