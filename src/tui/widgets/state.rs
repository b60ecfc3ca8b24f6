//! The state panel: in debugger mode the verdict (`check`'s words), then
//! the possible orientations at this step and, per orientation, what the
//! step does to it (the tilt against its edge's limit; `s − α` and where
//! the catch lands, against what the saved plan expected), the stage's
//! figures, and the plan's tolerances.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Wrap};

use crate::angle::{deg, deg360};
use crate::out::check::verdict_line;
use crate::plan::check::CheckStatus;
use crate::plan::replay::{Landing, OrientationStep, StageTrace};
use crate::tui::app::{App, StepKind};
use crate::tui::theme::{Theme, label};

/// One orientation through a stage's push and catch:
/// `B 180.0° → s−α 109.5° → lands 118.8° (expected 63.4°)`.
pub fn transition_text(app: &App, st: &StageTrace, o: &OrientationStep) -> String {
    let d = |c: usize| app.stable_deg(c);
    let lands = match o.lands {
        Landing::Stable(c) => format!("lands {} {:.1}°", label(c), d(c)),
        Landing::OnDivergent([a, b]) => format!(
            "on a divergent orientation: {} {:.1}° or {} {:.1}°",
            label(a),
            d(a),
            label(b),
            d(b)
        ),
    };
    let expected = match (&st.expected_after, o.as_expected) {
        (Some(e), false) => {
            let v: Vec<String> = e.iter().map(|x| format!("{x:.1}°")).collect();
            format!(" (expected {})", v.join(" or "))
        }
        _ => String::new(),
    };
    format!(
        "{} {:.1}° → s−α {:.1}° → {lands}{expected}",
        label(o.class),
        d(o.class),
        deg360(o.relative)
    )
}

/// One orientation against the stage's tilt: `A 63.4° tilt 45.0° ≤ 71.6°`.
pub fn tilt_text(app: &App, st: &StageTrace, o: &OrientationStep) -> (String, bool) {
    let over = st.command.tilt_angle > o.tilt_limit + 1e-6f64.to_radians();
    (
        format!(
            "{} {:.1}° tilt {:.1}° {} limit {:.1}°",
            label(o.class),
            app.stable_deg(o.class),
            deg(st.command.tilt_angle),
            if over { ">" } else { "≤" },
            deg(o.tilt_limit)
        ),
        over,
    )
}

/// Draw the state panel.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let mut lines: Vec<Line> = Vec::new();
    let Some(shown) = &app.shown else {
        f.render_widget(
            Paragraph::new("planning…").block(Block::bordered().title(" state ")),
            area,
        );
        return;
    };
    if app.saved.is_some() {
        let status = CheckStatus::of(&shown.trace.verdict);
        let (text, style) = match &status {
            CheckStatus::Valid => ("✓ valid".to_string(), Style::default()),
            s => (format!("✗ {}", verdict_line(s)), theme.error()),
        };
        lines.push(Line::from(Span::styled(text, style)));
    }
    let possible = app.possible();
    lines.push(Line::from(format!(
        "{} possible (period {:.0}°)",
        possible.len(),
        deg(app.pf.period())
    )));
    let step = app.steps().get(app.step).copied();
    let stage = app.current_stage();
    let class_style = |c: usize| Style::default().fg(theme.class(c));
    match (step.map(|s| s.kind), stage) {
        (Some(StepKind::Tilt), Some(st)) => {
            for o in &st.orientations {
                let (text, over) = tilt_text(app, st, o);
                let mark = if over { "✗ " } else { "  " };
                let style = if over {
                    theme.error()
                } else {
                    class_style(o.class)
                };
                lines.push(Line::from(Span::styled(format!("{mark}{text}"), style)));
            }
        }
        (Some(StepKind::Push | StepKind::Catch), Some(st)) => {
            for o in &st.orientations {
                let bad = !o.as_expected || matches!(o.lands, Landing::OnDivergent(_));
                let mark = if bad { "✗ " } else { "  " };
                let style = if bad {
                    theme.error()
                } else {
                    class_style(o.class)
                };
                lines.push(Line::from(Span::styled(
                    format!("{mark}{}", transition_text(app, st, o)),
                    style,
                )));
            }
        }
        _ => {
            for &c in &possible {
                let s = &app.pf.stable[c];
                lines.push(Line::from(vec![
                    Span::styled(format!("  {:<3}", label(c)), class_style(c)),
                    Span::raw(format!(
                        "{:>8.3}°  edge {:<3} m {:.2}",
                        app.stable_deg(c),
                        s.edge,
                        s.margin()
                    )),
                ]));
            }
        }
    }
    if let Some(st) = stage {
        lines.push(Line::from(format!(
            "range {:.2}° · clear {:.2}° · m {:.2} · tilt {:.1}°",
            deg(st.range.1 - st.range.0),
            deg(st.clearance),
            st.margin,
            deg(st.command.tilt_angle)
        )));
        for w in &st.warnings {
            lines.push(Line::from(Span::styled(format!("! {w}"), theme.warn())));
        }
        if let (Some(r), Some(all)) = (app.stage_pushes(), &app.pushes) {
            let top = crate::out::speed_band(r.least_belt_speed, r.top_belt_speed, &app.part.units);
            let belt = format!("{} {}/s", all.belt_speed, app.part.units);
            if r.stable {
                lines.push(Line::from(format!("push stable at {belt} · top {top}")));
            } else {
                lines.push(Line::from(Span::styled(
                    format!("! unstable push at {belt} · top {top}"),
                    theme.warn(),
                )));
            }
        }
    }
    if let Some(fig) = &shown.figures
        && !shown.trace.stages.is_empty()
    {
        lines.push(Line::from(format!(
            "tolerance: push ±{:.2}° · center {:.2} {}",
            fig.push_tolerance.map_or(0.0, deg),
            fig.center_tolerance,
            app.part.units
        )));
    }
    for n in &shown.notes {
        lines.push(Line::from(format!("note: {n}")));
    }
    let p = Paragraph::new(lines)
        .block(Block::bordered().title(" state "))
        .wrap(Wrap { trim: false });
    f.render_widget(p, area);
}
