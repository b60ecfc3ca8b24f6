//! Screen layout, shared by the view and by mouse hit-testing.

use ratatui::layout::{Constraint, Layout, Rect};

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
    /// Compact diagram with overlays.
    pub diagram: Rect,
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
}

impl Areas {
    /// The layout of a `w x h` terminal, or `None` when it is too small.
    pub fn new(w: u16, h: u16, banner: bool) -> Option<Areas> {
        if w < MIN_SIZE.0 || h < MIN_SIZE.1 {
            return None;
        }
        let full = Rect::new(0, 0, w, h);
        let [body, banner_r, status] = Layout::vertical([
            Constraint::Min(10),
            Constraint::Length(if banner { 1 } else { 0 }),
            Constraint::Length(1),
        ])
        .areas(full);
        let top_h = (body.height.saturating_sub(6) * 3 / 5).max(8);
        let [top, diagram, bottom] = Layout::vertical([
            Constraint::Length(top_h),
            Constraint::Length(6),
            Constraint::Min(4),
        ])
        .areas(body);
        let [part, funcs] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(top);
        let [radius, push] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(funcs);
        let [timeline, state] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                .areas(bottom);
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
            timeline,
            timeline_inner,
            state,
            banner: banner.then_some(banner_r),
            status,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_fit_inside_the_screen() {
        for (w, h) in [(80, 24), (120, 40), (200, 60), (300, 100), (81, 25)] {
            for banner in [false, true] {
                let a = Areas::new(w, h, banner).unwrap();
                for r in [
                    a.part, a.radius, a.push, a.diagram, a.timeline, a.state, a.status,
                ] {
                    assert!(r.right() <= w && r.bottom() <= h, "{w}x{h} {r:?}");
                    assert!(r.width > 0 && r.height > 0, "{w}x{h} {r:?}");
                }
            }
        }
        assert!(Areas::new(79, 40, false).is_none());
        assert!(Areas::new(100, 23, false).is_none());
    }
}
