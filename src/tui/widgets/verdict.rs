//! The verdict bar in debugger mode: `check`'s verdict on the saved plan,
//! word for word, above the timeline (like a debugger's stop reason).

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use crate::out::check::verdict_line;
use crate::plan::check::CheckStatus;
use crate::tui::app::App;
use crate::tui::theme::Theme;

/// The verdict as the bar shows it: `✓ valid: …` or `✗ no longer
/// orients: …`, with where the plan comes from.
pub fn text(app: &App) -> String {
    let Some(shown) = &app.shown else {
        return "replaying the saved plan…".to_string();
    };
    let path = app
        .saved
        .as_ref()
        .map_or(String::new(), |s| s.path.display().to_string());
    match CheckStatus::of(&shown.trace.verdict) {
        CheckStatus::Valid => format!(
            "✓ valid: {path} orients {} ({})",
            app.part.name,
            crate::plan::stages_word(shown.trace.stages.len())
        ),
        s => format!("✗ {}", verdict_line(&s)),
    }
}

/// Draw the bar.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let t = text(app);
    let broken = app
        .shown
        .as_ref()
        .is_some_and(|s| s.trace.verdict.broken().is_some());
    let style = if broken { theme.error() } else { theme.ok() };
    f.render_widget(
        Paragraph::new(Line::from(Span::styled(t, style)))
            .style(style)
            .wrap(Wrap { trim: false }),
        area,
    );
}
