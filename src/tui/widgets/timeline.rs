//! The plan timeline: every step, the current one highlighted, warnings
//! marked `!`, the step where a saved plan breaks marked `✗`; with an
//! orientation followed, where that run is after each step.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use crate::angle::deg;
use crate::tui::app::{App, Focus, Step, StepKind};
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
    /// The physics trial on screen parts from the plan's prediction here.
    Differs,
}

/// The mark of step `i`.
pub fn mark_of(app: &App, i: usize) -> Mark {
    let Some(shown) = &app.shown else {
        return Mark::None;
    };
    let Some(st) = shown.steps.get(i) else {
        return Mark::None;
    };
    if shown.break_step() == Some(i) {
        return Mark::Break;
    }
    if app
        .trial
        .as_ref()
        .and_then(|t| t.shown.as_ref()?.differs.as_ref())
        .is_some_and(|d| d.step == i)
    {
        return Mark::Differs;
    }
    let trace = &shown.trace;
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
    if warn { Mark::Warn } else { Mark::None }
}

/// One step as text, long or short (for narrow panels).
pub fn step_text(app: &App, i: usize, st: &Step, short: bool) -> String {
    let Some(shown) = &app.shown else {
        return String::new();
    };
    let trace = &shown.trace;
    let set = |v: &[usize]| v.iter().map(|&c| label(c)).collect::<Vec<_>>().join(" ");
    let stage = st.stage.and_then(|k| trace.stages.get(k));
    let n = st.stage.unwrap_or(0) + 1;
    let text = match (st.kind, stage, short) {
        (StepKind::InitialCatch, _, false) => format!("catch at 0° → {{{}}}", set(&trace.initial)),
        (StepKind::InitialCatch, _, true) => format!("catch → {{{}}}", set(&trace.initial)),
        (StepKind::Tilt, Some(s), false) => format!(
            "stage {n}: tilt {} {:.1}° to the {} stop",
            s.command.tilt.as_str(),
            deg(s.command.tilt_angle),
            s.command.tilt.stop().as_str()
        ),
        (StepKind::Tilt, Some(s), true) => format!(
            "s{n} tilt {} {:.1}° → {}",
            s.command.tilt.as_str(),
            deg(s.command.tilt_angle),
            s.command.tilt.stop().as_str()
        ),
        (StepKind::Push, Some(s), false) => format!(
            "stage {n}: push {:+.2}° (range {:.1}..{:.1}°)",
            deg(s.command.push),
            deg(s.range.0),
            deg(s.range.1)
        ),
        (StepKind::Push, Some(s), true) => format!(
            "s{n} push {:+.2}° [{:.1}, {:.1}]",
            deg(s.command.push),
            deg(s.range.0),
            deg(s.range.1)
        ),
        (StepKind::Catch, Some(s), false) => {
            format!("stage {n}: release, catch → {{{}}}", set(&s.after))
        }
        (StepKind::Catch, Some(s), true) => format!("s{n} catch → {{{}}}", set(&s.after)),
        (StepKind::FinalTilt, _, false) => format!(
            "final tilt {} {:.1}° to the {} stop",
            trace.final_tilt.0.as_str(),
            deg(trace.final_tilt.1),
            trace.final_tilt.0.stop().as_str()
        ),
        (StepKind::FinalTilt, _, true) => format!(
            "final tilt {} {:.1}° → {}",
            trace.final_tilt.0.as_str(),
            deg(trace.final_tilt.1),
            trace.final_tilt.0.stop().as_str()
        ),
        _ => String::new(),
    };
    format!("{:>2} {}", i + 1, text)
}

/// Where the followed run is after step `i`: its label, `✗` where it
/// failed.
fn followed(app: &App, i: usize) -> Option<String> {
    let r = app.selected?;
    let shown = app.shown.as_ref()?;
    let run = shown.runs.get(r)?;
    if let Some((s, _, _)) = run.run.track.as_ref()?.failed {
        if i == s {
            return Some("✗".into());
        }
        if i > s {
            return Some(" ".into());
        }
    }
    app.run_class_at(r, i, 1.0).map(label)
}

/// Draw the timeline.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let rows = area.height.saturating_sub(2) as usize;
    let steps = app.steps();
    let first = first_visible(app.step, steps.len(), rows);
    let mut lines: Vec<Line> = Vec::new();
    let width = area.width.saturating_sub(2) as usize;
    let program = app.shown.as_ref().map(|s| s.program());
    let time_of = |i: usize| {
        program
            .and_then(|p| p.steps.get(i))
            .map_or(String::new(), |s| {
                format!("{}{:.1} s", if s.bound() { "≤" } else { " " }, s.duration())
            })
    };
    // Long labels when every visible one fits, else the short ones.
    let visible = first..(first + rows).min(steps.len());
    let fits = |short: bool| {
        visible.clone().all(|i| {
            step_text(app, i, &steps[i], short).chars().count() + 3 + time_of(i).chars().count()
                <= width
        })
    };
    let short = !fits(false);
    for (i, st) in steps.iter().enumerate().skip(first).take(rows) {
        let text = step_text(app, i, st, short);
        let mark = mark_of(app, i);
        let cursor = if i == app.step { "▶" } else { " " };
        let m = match mark {
            Mark::Break => "✗",
            Mark::Differs => "≠",
            Mark::Warn => "!",
            Mark::None => " ",
        };
        let follow = followed(app, i).map_or(String::new(), |l| format!(" {l}"));
        let time = time_of(i);
        let body = format!("{cursor}{m}{text}");
        let tail = format!("{time}{follow}");
        let pad = width.saturating_sub(body.chars().count() + tail.chars().count());
        let line = if pad >= 1 {
            format!("{body}{}{tail}", " ".repeat(pad))
        } else {
            body.chars().take(width).collect()
        };
        let span = if i == app.step {
            Span::styled(line, theme.highlight())
        } else if matches!(mark, Mark::Break | Mark::Differs) {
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
    if !app.part_ok {
        lines.push(Line::from("no part yet: waiting for a good part file"));
    } else if app.shown.is_none() {
        lines.push(Line::from(if app.planning {
            "planning… (Esc cancels)"
        } else {
            "no plan (r plans again)"
        }));
    }
    let n_stages = app.shown.as_ref().map_or(0, |s| s.trace.stages.len());
    let total = program.map_or(0.0, |p| p.total());
    let kind = match (&app.saved, app.exploring) {
        (Some(_), false) => "saved plan",
        (Some(_), true) => "exploration",
        _ => "plan",
    };
    let mut title = format!(
        " {kind} · {} · cycle ≤ {total:.0} s · step {}/{} ",
        crate::plan::stages_word(n_stages),
        app.step + 1,
        steps.len()
    );
    if title.chars().count() + 2 > area.width as usize {
        title = format!(
            " {kind} · {n_stages} st · ≤{total:.0} s · {}/{} ",
            app.step + 1,
            steps.len()
        );
    }
    let title_style = if app.focus == Focus::Timeline {
        theme.focus()
    } else {
        Style::default()
    };
    let p = Paragraph::new(lines).block(Block::bordered().title(Span::styled(title, title_style)));
    f.render_widget(p, area);
}
