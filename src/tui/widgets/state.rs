//! The state panel: the possible orientations at this step and, per
//! orientation, what the step does to it (the tilt against its edge's
//! limit; `s − α` and where the catch lands, against what the saved plan
//! expected), the stage's figures, and the plan's tolerances. It scrolls
//! (Tab, then PgUp/PgDn); with Tab and ↑/↓ an orientation is followed.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use crate::angle::{deg, deg360};
use crate::plan::replay::{Landing, OrientationStep, StageTrace};
use crate::tui::app::{App, Focus, StepKind};
use crate::tui::text::wrap;
use crate::tui::theme::{Theme, label};

/// The shortest form of [`transition_text`], for narrow panels:
/// `B 180.0° s−α 109.5° → A` (the row's `✗` says it was not expected).
pub fn transition_short(app: &App, o: &OrientationStep) -> String {
    let lands = match o.lands {
        Landing::Stable(c) => label(c),
        Landing::OnDivergent([a, b]) => format!("{} or {} (divergent)", label(a), label(b)),
    };
    format!(
        "{} {:.1}° s−α {:.1}° → {lands}",
        label(o.class),
        app.stable_deg(o.class),
        deg360(o.relative)
    )
}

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

/// One orientation against the stage's tilt: `A 63.4° tilt 45.0° ≤ limit
/// 71.6°`, and whether it is over.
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

/// One logical line of the panel: its text, style, and the orientation
/// (class) it is about, if any.
struct Row {
    text: String,
    style: Style,
    class: Option<usize>,
}

fn rows(app: &App, theme: Theme, width: usize) -> Vec<Row> {
    let narrow = width < 44;
    let row = |text: String, style: Style, class: Option<usize>| Row { text, style, class };
    let mut v: Vec<Row> = Vec::new();
    let Some(shown) = &app.shown else {
        let text = if !app.part_ok {
            "no part yet"
        } else if app.planning {
            "planning…"
        } else {
            "no plan"
        };
        return vec![row(text.into(), Style::default(), None)];
    };
    if let Some(t) = &app.trial {
        let p = &app.physics;
        let head = format!(
            "physics trial, seed {} (fence μ {}, belt μ {}, {} pressure)",
            t.seed,
            p.fence_friction,
            p.belt_friction,
            p.pressure.name()
        );
        v.push(row(head, theme.focus(), None));
        let (text, style) = match (&t.shown, &t.error) {
            (_, Some(e)) => (format!("error: {e}"), theme.error()),
            (None, None) => ("simulating…".to_string(), Style::default()),
            (Some(st), None) => match &st.differs {
                Some(d) => (
                    format!(
                        "≠ step {}: {} (dimmed: the plan's prediction)",
                        d.step + 1,
                        d.what
                    ),
                    theme.error(),
                ),
                None => (
                    format!(
                        "follows the plan's prediction (dimmed) to the end{}",
                        st.physical
                            .final_deg
                            .map_or(String::new(), |f| format!(": {f:.1}°"))
                    ),
                    theme.ok(),
                ),
            },
        };
        v.push(row(text, style, None));
    }
    let possible = app.possible();
    let followed = app
        .selected
        .and_then(|r| app.run_class_at(r, app.step, app.phase));
    if let Some(r) = app.selected
        && let Some(run) = shown.runs.get(r)
    {
        let now = followed.map_or("out (it failed)".to_string(), |c| {
            format!("now {} {:.1}°", label(c), app.stable_deg(c))
        });
        v.push(row(
            format!(
                "following the start in {} {:.1}°: {now}",
                label(run.class),
                app.stable_deg(run.class)
            ),
            theme.focus(),
            None,
        ));
    }
    v.push(row(
        format!(
            "{} possible (period {:.0}°)",
            possible.len(),
            deg(app.pf.period())
        ),
        Style::default(),
        None,
    ));
    let class_style = |c: usize| {
        let s = Style::default().fg(theme.class(c));
        if followed == Some(c) {
            s.add_modifier(Modifier::REVERSED)
        } else {
            s
        }
    };
    let step = app.steps().get(app.step).copied();
    let stage = app.current_stage();
    match (step.map(|s| s.kind), stage) {
        (Some(StepKind::Tilt), Some(st)) => {
            for o in &st.orientations {
                let (text, over) = tilt_text(app, st, o);
                let text = if narrow {
                    text.replace(" limit ", " ")
                } else {
                    text
                };
                let mark = if over { "✗ " } else { "  " };
                let style = if over {
                    theme.error()
                } else {
                    class_style(o.class)
                };
                v.push(row(format!("{mark}{text}"), style, Some(o.class)));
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
                let text = if narrow {
                    transition_short(app, o)
                } else {
                    transition_text(app, st, o)
                };
                v.push(row(format!("{mark}{text}"), style, Some(o.class)));
            }
        }
        _ => {
            for &c in &possible {
                let s = &app.pf.stable[c];
                v.push(row(
                    format!(
                        "  {:<3}{:>8.3}°  edge {:<3} m {:.2}",
                        label(c),
                        app.stable_deg(c),
                        s.edge,
                        s.margin()
                    ),
                    class_style(c),
                    Some(c),
                ));
            }
        }
    }
    if let Some(st) = stage {
        let figures = if narrow {
            format!(
                "range {:.1}° clear {:.1}° m {:.2}",
                deg(st.range.1 - st.range.0),
                deg(st.clearance),
                st.margin
            )
        } else {
            format!(
                "range {:.2}° · clear {:.2}° · m {:.2} · tilt {:.1}°",
                deg(st.range.1 - st.range.0),
                deg(st.clearance),
                st.margin,
                deg(st.command.tilt_angle)
            )
        };
        v.push(row(figures, Style::default(), None));
        for w in &st.warnings {
            v.push(row(format!("! {w}"), theme.warn(), None));
        }
        // Where the release lands on the fence (the replay's reach).
        if let Some((j, l)) = st.worst_landing() {
            let from = format!("{:.1}°", app.stable_deg(app.pf.class_of(j)));
            match l.miss {
                Some(miss) => v.push(row(
                    format!("✗ from {from} the part {miss}"),
                    theme.error(),
                    None,
                )),
                None => v.push(row(
                    format!(
                        "lands {:.1} {} clear of the {} end ({from})",
                        l.margin,
                        app.part.units,
                        l.end.as_str()
                    ),
                    if l.margin < 0.25 * app.part.max_radius() {
                        theme.warn()
                    } else {
                        Style::default()
                    },
                    None,
                )),
            }
        }
        if let (Some(r), Some(all)) = (app.stage_pushes(), &app.pushes) {
            let top = crate::out::speed_band(r.least_belt_speed, r.top_belt_speed, &app.part.units);
            let belt = crate::out::machine_speed(all.belt_speed, &app.part.units);
            if r.stable {
                v.push(row(
                    format!("push stable at {belt} · top {top}"),
                    Style::default(),
                    None,
                ));
            } else {
                v.push(row(
                    format!("! unstable push at {belt} · top {top}"),
                    theme.warn(),
                    None,
                ));
            }
        } else if app.pushes.is_none() && step.is_some_and(|s| s.kind == StepKind::Push) {
            v.push(row(
                "stable pushes: analysing…".into(),
                Style::default(),
                None,
            ));
        }
    }
    if let Some(fig) = &shown.figures
        && !shown.trace.stages.is_empty()
    {
        v.push(row(
            format!(
                "tolerance: push ±{:.2}° · center {:.2} {}",
                fig.push_tolerance.map_or(0.0, deg),
                fig.center_tolerance,
                app.part.units
            ),
            Style::default(),
            None,
        ));
    }
    for n in &shown.notes {
        v.push(row(format!("note: {n}"), Style::default(), None));
    }
    v
}

/// The panel's rows as drawn (wrapped to `width`), with the orientation
/// each is about.
fn drawn(app: &App, theme: Theme, width: usize) -> Vec<(String, Style, Option<usize>)> {
    rows(app, theme, width)
        .into_iter()
        .flat_map(|r| {
            wrap(&r.text, width)
                .into_iter()
                .map(move |t| (t, r.style, r.class))
        })
        .collect()
}

/// For each row inside the panel's border (from its top, before the
/// scroll), the orientation it is about: for mouse clicks.
pub fn row_classes(app: &App) -> Vec<Option<usize>> {
    let width = app
        .areas()
        .map_or(40, |a| a.state.width.saturating_sub(2) as usize);
    drawn(app, crate::tui::theme::Theme::new(app.palette), width)
        .into_iter()
        .map(|r| r.2)
        .collect()
}

/// Draw the state panel.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let width = area.width.saturating_sub(2) as usize;
    let height = area.height.saturating_sub(2) as usize;
    let all = drawn(app, theme, width);
    let max_scroll = all.len().saturating_sub(height);
    let scroll = (app.state_scroll as usize).min(max_scroll);
    let lines: Vec<Line> = all
        .iter()
        .skip(scroll)
        .take(height)
        .map(|(t, s, _)| Line::from(Span::styled(t.clone(), *s)))
        .collect();
    let more = match (scroll > 0, scroll < max_scroll) {
        (true, true) => " ↑↓ more ",
        (true, false) => " ↑ more ",
        (false, true) => " ↓ more (Tab, PgDn) ",
        _ => "",
    };
    let title_style = if app.focus == Focus::State {
        theme.focus()
    } else {
        Style::default()
    };
    let block = Block::bordered()
        .title(Span::styled(" state ", title_style))
        .title_bottom(Line::from(more));
    f.render_widget(Paragraph::new(lines).block(block), area);
}
