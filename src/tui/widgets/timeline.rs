//! The plan timeline: every step, the current one highlighted, warnings
//! marked `!`, the step where a saved plan breaks marked `✗`.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use crate::angle::deg;
use crate::tui::app::{App, Step, StepKind};
use crate::tui::theme::{Theme, label};

/// First step shown when `n` steps scroll in `rows` rows around `current`.
pub fn first_visible(current: usize, n: usize, rows: usize) -> usize {
    if rows == 0 || n <= rows {
        return 0;
    }
    current.saturating_sub(rows / 2).min(n - rows)
}

/// How a step is marked in the timeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// Nothing to say.
    None,
    /// A warning (narrow range, small tilt, nearly unstable edge, a push
    /// the stop cannot hold at the machine's speed).
    Warn,
    /// The saved plan breaks here.
    Break,
}

/// One step as text, and its mark.
pub fn step_text(app: &App, i: usize, st: &Step) -> (String, Mark) {
    let Some(shown) = &app.shown else {
        return (String::new(), Mark::None);
    };
    let trace = &shown.trace;
    let set = |v: &[usize]| v.iter().map(|&c| label(c)).collect::<Vec<_>>().join(" ");
    let stage = st.stage.and_then(|k| trace.stages.get(k));
    // A push the stable-push analysis says the stop cannot hold.
    let unstable = st.kind == StepKind::Push
        && st
            .stage
            .and_then(|k| app.pushes.as_ref()?.stages.get(k))
            .is_some_and(|r| !r.stable);
    let warn = unstable
        || (st.kind != StepKind::Catch && stage.is_some_and(|s| !s.warnings.is_empty()))
        || (st.kind == StepKind::FinalTilt && !trace.final_warnings.is_empty());
    let mark = if shown.break_step() == Some(i) {
        Mark::Break
    } else if warn {
        Mark::Warn
    } else {
        Mark::None
    };
    let n = st.stage.unwrap_or(0) + 1;
    let text = match (st.kind, stage) {
        (StepKind::InitialCatch, _) => format!("catch at 0° → {{{}}}", set(&trace.initial)),
        (StepKind::Tilt, Some(s)) => format!(
            "stage {n}: tilt {} {:.1}° to the {} stop",
            s.command.tilt.as_str(),
            deg(s.command.tilt_angle),
            s.command.tilt.stop().as_str()
        ),
        (StepKind::Push, Some(s)) => format!(
            "stage {n}: push {:+.2}° (range {:.1}..{:.1}°)",
            deg(s.command.push),
            deg(s.range.0),
            deg(s.range.1)
        ),
        (StepKind::Catch, Some(s)) => {
            format!("stage {n}: release, catch → {{{}}}", set(&s.after))
        }
        (StepKind::FinalTilt, _) => format!(
            "final tilt {} {:.1}° to the {} stop",
            trace.final_tilt.0.as_str(),
            deg(trace.final_tilt.1),
            trace.final_tilt.0.stop().as_str()
        ),
        _ => String::new(),
    };
    (format!("{:>2} {}", i + 1, text), mark)
}

/// Draw the timeline.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let rows = area.height.saturating_sub(2) as usize;
    let steps = app.steps();
    let first = first_visible(app.step, steps.len(), rows);
    let mut lines: Vec<Line> = Vec::new();
    let width = area.width.saturating_sub(2) as usize;
    let program = app.shown.as_ref().map(|s| &s.program);
    for (i, st) in steps.iter().enumerate().skip(first).take(rows) {
        let (text, mark) = step_text(app, i, st);
        let cursor = if i == app.step { "▶" } else { " " };
        let m = match mark {
            Mark::Break => "✗",
            Mark::Warn => "!",
            Mark::None => " ",
        };
        let time = program
            .and_then(|p| p.steps.get(i))
            .map_or(String::new(), |s| {
                format!("{}{:.1} s", if s.bound() { "≤" } else { " " }, s.duration())
            });
        let body = format!("{cursor}{m}{text}");
        let pad = width.saturating_sub(body.chars().count() + time.chars().count());
        let line = if pad >= 1 {
            format!("{body}{}{time}", " ".repeat(pad))
        } else {
            body
        };
        let span = if i == app.step {
            Span::styled(line, theme.highlight())
        } else if mark == Mark::Break {
            Span::styled(line, theme.error())
        } else if mark == Mark::Warn {
            Span::styled(line, theme.warn())
        } else {
            Span::raw(line)
        };
        lines.push(Line::from(span));
    }
    if let Some(reason) = app.shown.as_ref().and_then(|s| s.failure.as_ref()) {
        lines.push(Line::from(Span::styled(
            format!("not orientable: {reason}"),
            theme.warn(),
        )));
    }
    if app.shown.is_none() {
        lines.push(Line::from("planning…"));
    }
    let n_stages = app.shown.as_ref().map_or(0, |s| s.trace.stages.len());
    let total = program.map_or(0.0, |p| p.total());
    let cycle = format!("cycle ≤ {total:.0} s · ");
    let kind = if app.saved.is_some() {
        "saved plan"
    } else {
        "plan"
    };
    let title = format!(
        " {kind} · {} · {cycle}step {}/{} ",
        crate::plan::stages_word(n_stages),
        app.step + 1,
        steps.len()
    );
    let p = Paragraph::new(lines).block(Block::bordered().title(title));
    f.render_widget(p, area);
}
