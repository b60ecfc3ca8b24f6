//! The motion of one run, as the simulator computed it: the part's pose at
//! any time of the program. The dashboard draws these poses; it has no
//! motion model of its own.

use std::f64::consts::FRAC_PI_2;

use nalgebra::Point2;

use super::Failure;
use crate::machine::Pivot;
use crate::mechanics::PushFunction;
use crate::mechanics::catch::CatchPath;
use crate::mechanics::tilt::slide_distance;

/// What the part does during one stretch of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum PartMotion {
    /// Drifting down with the belt, not turning: its center from `from`
    /// straight down by at most `drop`, at the belt speed; its orientation
    /// relative to a fence at 0° is `theta`.
    Drift {
        /// Center at the start.
        from: Point2<f64>,
        /// Orientation relative to the fence at 0°.
        theta: f64,
        /// Largest distance it drifts (then it is on the fence).
        drop: f64,
        /// Belt speed.
        v: f64,
    },
    /// A catch on the fence at 0°: the part turns as the fence advances
    /// relative to it at the belt speed, its lowest vertex on the fence.
    Catch {
        /// Center's position along the fence.
        x: f64,
        /// The catch.
        path: Box<CatchPath>,
        /// Belt speed.
        v: f64,
    },
    /// Resting on stable edge `stable`, fixed to the fence (which moves as
    /// the program says), its center at fence coordinate `u0`, or sliding
    /// from `u0` to `u1` as a tilt of `phi` at tilt speed `wt` makes it.
    OnFence {
        /// Index into the push function's stable edges.
        stable: usize,
        /// Where the center is along the fence at the start.
        u0: f64,
        /// Where a slide ends (the stop), or `u0`.
        u1: f64,
        /// A slide: `(tilt angle, belt speed, tilt speed)`.
        slide: Option<(f64, f64, f64)>,
    },
    /// Physics: the part's pose as the rigid-body simulation found it,
    /// sampled through the stretch (in time order; interpolated between).
    Sampled {
        /// The samples.
        samples: Vec<Sample>,
    },
}

/// One sample of a physics run's motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The center of friction in the world.
    pub center: Point2<f64>,
    /// The world rotation of the part frame (applied to `p - c`).
    pub rot: f64,
}

/// How close (radians) a part's orientation must be to a stable one, and
/// (as a fraction of its largest radius) its center's height to that
/// edge's, for it to count as resting on the edge.
pub const FLUSH_TOL: (f64, f64) = (0.5 * std::f64::consts::PI / 180.0, 0.01);

/// One stretch of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The plan step it belongs to (index into [`crate::plan::program::Step::all`]).
    pub step: usize,
    /// When it starts, s.
    pub t0: f64,
    /// When it ends, s.
    pub t1: f64,
    /// What the part does.
    pub motion: PartMotion,
}

/// Where the part is at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartPose {
    /// Its center of friction in the world.
    pub center: Point2<f64>,
    /// The world rotation of the part frame (applied to `p - c`).
    pub rot: f64,
    /// Its orientation relative to the fence (DOMAIN.md's `theta`).
    pub theta: f64,
    /// The hull edge flush on the fence, when it rests.
    pub resting: Option<usize>,
    /// The stable edge it rests on, or is turning or drifting towards
    /// (index into the push function's stable edges); `None` exactly on a
    /// divergent orientation.
    pub toward: Option<usize>,
}

/// A run's motion, stretch by stretch, and how it ended.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Track {
    /// The stretches, in time order, without gaps.
    pub segments: Vec<Segment>,
    /// The step and time at which it failed, and how.
    pub failed: Option<(usize, f64, Failure)>,
}

impl Track {
    /// Add a stretch of `motion` from `t0` to `t1` in plan step `step`.
    pub fn push(&mut self, step: usize, t0: f64, t1: f64, motion: PartMotion) {
        if t1 >= t0 {
            self.segments.push(Segment {
                step,
                t0,
                t1,
                motion,
            });
        }
    }

    /// The part's pose at time `t` with the fence at `fence_angle` (from
    /// the program) on `pivot`; past the track's end, where it ended.
    pub fn pose_at(
        &self,
        pf: &PushFunction,
        pivot: &Pivot,
        t: f64,
        fence_angle: f64,
    ) -> Option<PartPose> {
        let k = self
            .segments
            .partition_point(|s| s.t1 < t)
            .min(self.segments.len().checked_sub(1)?);
        let s = &self.segments[k];
        let dt = (t - s.t0).clamp(0.0, (s.t1 - s.t0).max(0.0));
        Some(match &s.motion {
            PartMotion::Drift {
                from,
                theta,
                drop,
                v,
            } => PartPose {
                center: Point2::new(from.x, from.y - (v * dt).min(*drop)),
                rot: -FRAC_PI_2 - theta,
                theta: *theta,
                resting: None,
                toward: pf.push_index(*theta),
            },
            PartMotion::Catch { x, path, v } => {
                let (theta, _) = path.at(v * dt);
                let flush = v * dt >= path.distance();
                PartPose {
                    center: Point2::new(*x, pf.radius(theta)),
                    rot: -FRAC_PI_2 - theta,
                    theta,
                    resting: flush.then(|| pf.stable[path.stable].edge),
                    toward: Some(path.stable),
                }
            }
            PartMotion::OnFence {
                stable,
                u0,
                u1,
                slide,
            } => {
                let st = &pf.stable[*stable];
                let u = match slide {
                    Some((phi, v, wt)) => {
                        let d = slide_distance(dt, *phi, *v, *wt).min((u1 - u0).abs());
                        u0 + d * (u1 - u0).signum()
                    }
                    None => *u0,
                };
                PartPose {
                    center: pivot.fence_point(fence_angle, u, pf.radius(st.angle)),
                    rot: fence_angle - FRAC_PI_2 - st.angle,
                    theta: st.angle,
                    resting: Some(st.edge),
                    toward: Some(*stable),
                }
            }
            PartMotion::Sampled { samples } => {
                let i = samples.partition_point(|q| q.t < t);
                let (center, rot) = match (i.checked_sub(1).map(|k| samples[k]), samples.get(i)) {
                    (Some(a), Some(b)) if b.t > a.t => {
                        let f = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
                        (
                            a.center + (b.center - a.center) * f,
                            a.rot + (b.rot - a.rot) * f,
                        )
                    }
                    (Some(a), _) => (a.center, a.rot),
                    (None, Some(b)) => (b.center, b.rot),
                    (None, None) => return None,
                };
                let theta = crate::angle::wrap_2pi(fence_angle - FRAC_PI_2 - rot);
                let rest = resting_on(pf, pivot, fence_angle, center, theta);
                PartPose {
                    center,
                    rot,
                    theta,
                    resting: rest.map(|j| pf.stable[j].edge),
                    toward: pf.push_index(theta),
                }
            }
        })
    }

    /// When the track ends.
    pub fn end(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.t1)
    }
}

/// The stable edge (index into `pf.stable`) a part with its center at
/// `center` and orientation `theta` relative to the fence rests on, if it
/// is flush on the fence at `fence_angle` ([`FLUSH_TOL`]).
pub fn resting_on(
    pf: &PushFunction,
    pivot: &Pivot,
    fence_angle: f64,
    center: Point2<f64>,
    theta: f64,
) -> Option<usize> {
    let o = pivot.fence_point(fence_angle, 0.0, 0.0);
    let up = nalgebra::Vector2::new(-fence_angle.sin(), fence_angle.cos());
    let w = (center - o).dot(&up);
    let r_max = pf.hull_radius();
    pf.stable.iter().position(|s| {
        crate::angle::circ_dist(theta, s.angle) <= FLUSH_TOL.0
            && (w - pf.radius(s.angle)).abs() <= FLUSH_TOL.1 * r_max
    })
}
