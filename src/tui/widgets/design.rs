//! The design view (`D`): the machines that feed the part on screen, parts
//! per minute against fence length, the Pareto front highlighted, and the
//! front's fastest design in words ([`crate::design`], the same search as
//! `onejoc design PART`).

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::Line as TextLine;
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Paragraph};

use crate::machine::Pivot;
use crate::tui::app::App;
use crate::tui::theme::Theme;

/// Draw the view in `area`.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let block = Block::bordered().title(" design: parts/min against fence length ");
    let Some(d) = &app.designs else {
        f.render_widget(
            Paragraph::new(TextLine::from(
                "searching fence lengths, pivots and push speeds for the fastest stable belt ...",
            ))
            .block(block),
            area,
        );
        return;
    };
    let Some(best) = crate::design::fastest(&d.front) else {
        f.render_widget(
            Paragraph::new(TextLine::from(format!(
                "none of {} designs feeds the part: every push and tilt return stable for every pressure distribution at no belt speed, or no plan the machine can execute (onejoc design PART --json says why)",
                d.tried
            )))
            .wrap(ratatui::widgets::Wrap { trim: true })
            .block(block),
            area,
        );
        return;
    };
    let pts = |v: &[crate::design::Design]| -> Vec<(f64, f64)> {
        v.iter()
            .map(|d| (d.params.fence_length, d.parts_per_minute))
            .collect()
    };
    let all = pts(&d.all);
    let front = pts(&d.front);
    let (mut x0, mut x1, mut y1) = (f64::MAX, f64::MIN, 0.0f64);
    for &(x, y) in &all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y1 = y1.max(y);
    }
    let pad = 0.05 * (x1 - x0).max(1.0);
    let (x0, x1, y1) = (x0 - pad, x1 + pad, 1.15 * y1.max(1e-9));
    let (dim, hi) = if theme.color {
        (Color::DarkGray, Color::LightGreen)
    } else {
        (Color::Reset, Color::Reset)
    };
    let datasets = vec![
        Dataset::default()
            .name("feeds the part")
            .marker(Marker::Dot)
            .graph_type(GraphType::Scatter)
            .style(Style::default().fg(dim))
            .data(&all),
        Dataset::default()
            .name("front")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(Style::default().fg(hi))
            .data(&front),
        // Its points, visible when the front is one design.
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(Style::default().fg(hi))
            .data(&front),
    ];
    let pivot = match best.params.pivot {
        Pivot::Fixed => "fixed".to_string(),
        Pivot::Rolling { radius } => format!("rolling r {radius:.0}"),
    };
    let footer = format!(
        " best {:.2}/min: {:.0} mm {pivot} {:.0}°/s belt {:.1} mm/s ",
        best.parts_per_minute,
        best.params.fence_length,
        best.params.push_speed_deg,
        best.machine.belt_speed,
    );
    let title = format!(
        " design: parts/min against fence, {}/{} feed it ",
        d.all.len(),
        d.tried
    );
    // A narrow panel keeps the count.
    let title = if title.chars().count() + 2 > area.width as usize {
        format!(" design · {}/{} feed it ", d.all.len(), d.tried)
    } else {
        title
    };
    let block = Block::bordered().title(title);
    let label = |v: f64, digits: usize| format!("{v:.digits$}");
    let chart = Chart::new(datasets)
        .block(block.title_bottom(TextLine::from(footer)))
        .x_axis(
            Axis::default()
                .title("fence mm")
                .bounds([x0, x1])
                .labels([label(x0.max(0.0), 0), label(x1, 0)]),
        )
        .y_axis(
            Axis::default()
                .title("parts/min")
                .bounds([0.0, y1])
                .labels(["0".to_string(), label(y1, 2)]),
        );
    f.render_widget(chart, area);
}
