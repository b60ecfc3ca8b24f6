//! Screen layout, shared by the view and by mouse hit-testing.
//!
//! From the top: the part view beside the radius and push functions; the
//! compact diagram; in debugger mode the verdict bar (`check`'s words);
//! the timeline beside the state panel; the error banner (wrapped); the
//! status bar; the key hints (or the latest message). Below 30 rows (or
//! 100 columns) the diagram gives its rows to the timeline, which then
//! holds a whole short plan.

use ratatui::layout::{Constraint, Layout, Rect};

use super::app::App;

/// Smallest terminal the dashboard draws in.
pub const MIN_SIZE: (u16, u16) = (80, 24);

/// Where each panel goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Areas {
    /// The part, the fence, the belt.
    pub part: Rect,
    /// Radius function chart.
    pub radius: Rect,
    /// Push function step plot.
    pub push: Rect,
    /// Compact diagram with overlays (not on small screens).
    pub diagram: Option<Rect>,
    /// The verdict bar in debugger mode.
    pub verdict: Option<Rect>,
    /// Plan timeline.
    pub timeline: Rect,
    /// The timeline's rows (inside its border), for mouse clicks.
    pub timeline_inner: Rect,
    /// Possible orientations and robustness figures.
    pub state: Rect,
    /// Error banner, when there is an error.
    pub banner: Option<Rect>,
    /// Status bar.
    pub status: Rect,
    /// Key hints, or the latest message.
    pub hints: Rect,
}

/// Rows a text of `len` characters takes wrapped in `width` columns, at
/// most `max`.
fn rows_for(len: usize, width: u16, max: u16) -> u16 {
    let w = width.max(1) as usize;
    (len.div_ceil(w) as u16).clamp(1, max)
}

/// Whether a `w x h` screen uses the compact layout.
pub fn compact(w: u16, h: u16) -> bool {
    h < 30 || w < 100
}

impl Areas {
    /// The layout of a `w x h` terminal for `app`, or `None` when it is
    /// too small.
    pub fn new(w: u16, h: u16, app: &App) -> Option<Areas> {
        if w < MIN_SIZE.0 || h < MIN_SIZE.1 {
            return None;
        }
        let full = Rect::new(0, 0, w, h);
        let banner_rows = app
            .error
            .as_ref()
            .map_or(0, |e| rows_for(e.chars().count(), w, 3));
        let verdict_rows = if app.debugging() {
            rows_for(super::widgets::verdict::text(app).chars().count() + 2, w, 2)
        } else {
            0
        };
        // A message wraps (up to three rows) where the hints were.
        let hint_rows = app
            .status
            .as_ref()
            .map_or(1, |(m, _)| rows_for(m.chars().count() + 1, w, 3));
        let [body, verdict, banner, status, hints] = Layout::vertical([
            Constraint::Min(6),
            Constraint::Length(verdict_rows),
            Constraint::Length(banner_rows),
            Constraint::Length(1),
            Constraint::Length(hint_rows),
        ])
        .areas(full);
        let small = compact(w, h);
        let steps = app.steps().len() as u16;
        let (top, diagram, lower) = if small {
            // The timeline holds a whole short plan; the part view keeps
            // at least 7 rows.
            let want = (steps + 2).clamp(6, 14);
            let lower_h = want.min(body.height.saturating_sub(7));
            let [top, lower] =
                Layout::vertical([Constraint::Min(7), Constraint::Length(lower_h)]).areas(body);
            (top, None, lower)
        } else {
            let top_h = (body.height.saturating_sub(6) * 3 / 5).max(8);
            let [top, diagram, lower] = Layout::vertical([
                Constraint::Length(top_h),
                Constraint::Length(6),
                Constraint::Min(4),
            ])
            .areas(body);
            (top, Some(diagram), lower)
        };
        let [part, funcs] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(top);
        let [radius, push] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(funcs);
        let [timeline, state] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                .areas(lower);
        let timeline_inner = Rect::new(
            timeline.x + 1,
            timeline.y + 1,
            timeline.width.saturating_sub(2),
            timeline.height.saturating_sub(2),
        );
        Some(Areas {
            part,
            radius,
            push,
            diagram,
            verdict: (verdict_rows > 0).then_some(verdict),
            timeline,
            timeline_inner,
            state,
            banner: (banner_rows > 0).then_some(banner),
            status,
            hints,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_fit_inside_the_screen() {
        let (mut app, _) = App::new(crate::tui::app::Init::new(
            crate::default_part(),
            None,
            Default::default(),
        ))
        .unwrap();
        for (w, h) in [
            (80, 24),
            (120, 40),
            (200, 60),
            (300, 100),
            (81, 25),
            (99, 29),
        ] {
            for banner in [false, true] {
                app.error = banner.then(|| "error: ".repeat(60));
                let a = Areas::new(w, h, &app).unwrap();
                let mut all = vec![a.part, a.radius, a.push, a.timeline, a.state, a.status];
                all.extend(a.diagram);
                all.extend(a.banner);
                for r in all {
                    assert!(r.right() <= w && r.bottom() <= h, "{w}x{h} {r:?}");
                    assert!(r.width > 0 && r.height > 0, "{w}x{h} {r:?}");
                }
                assert_eq!(a.diagram.is_none(), compact(w, h));
            }
        }
        assert!(Areas::new(79, 40, &app).is_none());
        assert!(Areas::new(100, 23, &app).is_none());
    }
}
