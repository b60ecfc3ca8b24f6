//! The part view: the fence and its stops at the current angle, the belt,
//! and the part in every orientation it may be in.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::Line as TextLine;
use ratatui::widgets::Block;
use ratatui::widgets::canvas::{Canvas, Line, Points};

use crate::plan::program::StepKind;
use crate::tui::app::App;
use crate::tui::scene::{PoseKind, Scene};
use crate::tui::theme::{Theme, label};

/// Draw the part view.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let scene = Scene::of(app);
    // While playing, fit the whole step's motion so the view does not jump
    // within a step; at rest, fit what is on screen.
    let mut b = scene.bounds();
    if app.playing {
        for ph in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let (x0, x1, y0, y1) = Scene::at(app, app.step, ph).bounds();
            b = (b.0.min(x0), b.1.max(x1), b.2.min(y0), b.3.max(y1));
        }
    }
    let r = scene.rmax;
    let (mut x0, mut x1, mut y0, mut y1) =
        (b.0 - 0.3 * r, b.1 + 0.3 * r, b.2 - 0.3 * r, b.3 + 1.0 * r);
    // Keep proportions: a cell is about twice as tall as it is wide.
    let inner_w = area.width.saturating_sub(2).max(1) as f64;
    let inner_h = area.height.saturating_sub(2).max(1) as f64;
    let want = inner_w / (2.0 * inner_h); // physical width / height of the area
    let (w, h) = (x1 - x0, y1 - y0);
    if w / h > want {
        let nh = w / want;
        let mid = 0.5 * (y0 + y1);
        y0 = mid - nh / 2.0;
        y1 = mid + nh / 2.0;
    } else {
        let nw = h * want;
        let mid = 0.5 * (x0 + x1);
        x0 = mid - nw / 2.0;
        x1 = mid + nw / 2.0;
    }
    if !app.part_ok {
        let msg = app.part_path.as_ref().map_or_else(
            || "no part".to_string(),
            |p| {
                format!(
                    "waiting for a good part file: {} (it is watched: save it)",
                    p.display()
                )
            },
        );
        f.render_widget(
            ratatui::widgets::Paragraph::new(msg)
                .wrap(ratatui::widgets::Wrap { trim: true })
                .block(Block::bordered().title(" part ")),
            area,
        );
        return;
    }
    let mut title = format!(
        " part: {} · fence {:+.1}° ",
        app.part.name,
        crate::angle::deg(scene.fence_angle) + 0.0
    );
    // The belt's direction, where the title has room for it.
    if title.chars().count() + 10 < area.width as usize {
        title.push_str("· belt ↓ ");
    }
    let canvas = Canvas::default()
        .block(Block::bordered().title(title))
        .marker(Marker::Braille)
        .x_bounds([x0, x1])
        .y_bounds([y0, y1])
        .paint(|ctx| {
            // Belt: arrows pointing down (-y) along the top (and in the title).
            let n_arrows = 5;
            for i in 0..n_arrows {
                let x = x0 + (i as f64 + 0.5) * (x1 - x0) / n_arrows as f64;
                ctx.print(x, y1 - 0.04 * (y1 - y0), TextLine::styled("↓", theme.dim()));
            }
            // Fence and stops.
            let (_, nrm) = scene.fence_axes();
            let (a, bb) = scene.fence_ends();
            ctx.draw(&Line::new(a.x, a.y, bb.x, bb.y, theme.fence()));
            for (end, stop) in [
                (a, crate::mechanics::Stop::Left),
                (bb, crate::mechanics::Stop::Right),
            ] {
                let top = end + nrm * 0.7 * r;
                ctx.draw(&Line::new(end.x, end.y, top.x, top.y, theme.fence()));
                if scene.stop == Some(stop) {
                    let q = end + nrm * 0.9 * r;
                    ctx.print(q.x, q.y, TextLine::styled("■", theme.fence()));
                }
            }
            ctx.print(0.0, -0.25 * r, TextLine::styled("◦", theme.dim()));
            // In a stage's catch: where its releases land, under the fence
            // end they come closest to (the replay's reach).
            let releasing = app
                .steps()
                .get(app.step)
                .is_some_and(|s| s.kind == StepKind::Catch);
            if releasing && let Some((_, l)) = app.current_stage().and_then(|s| s.worst_landing()) {
                let end = if l.end == crate::mechanics::Stop::Left {
                    a
                } else {
                    bb
                };
                // A text row below the fence's end.
                let q = end - nrm * (2.0 * (y1 - y0) / inner_h);
                let (text, style) = match l.miss {
                    Some(crate::plan::reach::Miss::OffTheEnd { by_mm, .. }) => (
                        format!("✗ lands {by_mm:.1} {} over", app.part.units),
                        theme.error(),
                    ),
                    Some(_) => ("✗ release misses".to_string(), theme.error()),
                    None if l.margin < 0.25 * r => (
                        format!("! {:.1} {} to spare", l.margin, app.part.units),
                        theme.warn(),
                    ),
                    None => (
                        format!("{:.0} {} to spare", l.margin, app.part.units),
                        ratatui::style::Style::default().fg(theme.dim()),
                    ),
                };
                // Inwards from the end (the canvas clips beyond it): one
                // character is about (x1 - x0) / (inner width) wide.
                let cell = (x1 - x0) / inner_w;
                let x = if l.end == crate::mechanics::Stop::Left {
                    q.x
                } else {
                    q.x - cell * text.chars().count() as f64
                };
                ctx.print(x, q.y, TextLine::styled(text, style));
            }
            ctx.layer();
            // The part in each possible orientation.
            let outline = &app.part.outline;
            let hull = &app.pf.hull;
            for (k, pose) in scene.poses.iter().enumerate() {
                // With a run followed, the others are dimmed; a physics
                // trial's prediction is dimmed under it.
                let color = match (pose.kind, app.selected) {
                    (PoseKind::Predicted, _) => theme.dim(),
                    (PoseKind::Run, Some(r)) if r != pose.run => theme.dim(),
                    _ => theme.class(pose.class),
                };
                // Poses on top of each other (at a stop): fan the labels out.
                let twins = scene.poses[..k]
                    .iter()
                    .filter(|p| (p.center - pose.center).norm() < 0.6 * r)
                    .count();
                for ring in std::iter::once(outline).chain(app.part.holes.iter()) {
                    let n = ring.len();
                    for i in 0..n {
                        let p = Scene::world(app, pose, ring[i]);
                        let q = Scene::world(app, pose, ring[(i + 1) % n]);
                        ctx.draw(&Line::new(p.x, p.y, q.x, q.y, color));
                    }
                }
                // Stable edges: a dot at the foot of the center on each.
                let feet: Vec<(f64, f64)> = app
                    .pf
                    .stable
                    .iter()
                    .map(|s| {
                        let m = hull.len();
                        let (h0, h1) = (hull[s.edge], hull[(s.edge + 1) % m]);
                        let foot = h0 + (h1 - h0) * s.foot;
                        let w = Scene::world(app, pose, foot);
                        (w.x, w.y)
                    })
                    .collect();
                ctx.draw(&Points {
                    coords: &feet,
                    color,
                });
                // The resting edge, doubled just inside the part.
                if let Some(e) = pose.resting {
                    let m = hull.len();
                    let (h0, h1) = (hull[e], hull[(e + 1) % m]);
                    let inward = (app.part.center - (h0 + (h1 - h0) * 0.5)).normalize() * 0.04 * r;
                    let p = Scene::world(app, pose, h0 + inward);
                    let q = Scene::world(app, pose, h1 + inward);
                    ctx.draw(&Line::new(p.x, p.y, q.x, q.y, color));
                }
                let c = pose.center;
                let mark = if pose.failed.is_some() { "✗" } else { "+" };
                ctx.print(c.x, c.y, TextLine::styled(mark, color));
                let lx = c.x + 0.12 * r + 0.3 * r * (twins % 8) as f64;
                // A trial's prediction is labelled below its center, the
                // trial above (they are often on top of each other).
                let ly = match pose.kind {
                    PoseKind::Predicted => c.y - 0.45 * r,
                    _ => c.y + 0.35 * r + 0.3 * r * (twins / 8) as f64,
                };
                let text = match pose.kind {
                    PoseKind::Run => label(pose.class),
                    PoseKind::Predicted => "plan".to_string(),
                    PoseKind::Physical => format!("{} physics", label(pose.class)),
                };
                ctx.print(lx, ly, TextLine::styled(text, color));
            }
        });
    f.render_widget(canvas, area);
}
