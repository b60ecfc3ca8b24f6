//! What the part view draws at a step and phase: the fence where the
//! plan's program has it, and the part where each of the dashboard's
//! simulated runs has it ([`crate::sim::track`]). No motion is computed
//! here.

use nalgebra::{Point2, Rotation2, Vector2};

use super::app::{App, StepKind};
use crate::machine::Pivot;
use crate::mechanics::tilt::Stop;
use crate::sim::Failure;

/// Whose pose it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseKind {
    /// One of the dashboard's runs (the kinematic model, from a start in
    /// each possible orientation).
    Run,
    /// A physics trial's prediction (the kinematic model from its start).
    Predicted,
    /// The physics trial.
    Physical,
}

/// One drawn pose of the part.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Whose pose it is.
    pub kind: PoseKind,
    /// Which of the dashboard's runs it is.
    pub run: usize,
    /// Symmetry class shown as the label and color (of the stable edge it
    /// rests on or is turning towards).
    pub class: usize,
    /// World position of the center of friction.
    pub center: Point2<f64>,
    /// World rotation applied to `p - c` of part-frame points.
    pub rot: f64,
    /// Hull edge resting on the fence, when flush.
    pub resting: Option<usize>,
    /// The run has failed by now, and how.
    pub failed: Option<Failure>,
}

/// The scene at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Time in the plan's program, s.
    pub time: f64,
    /// Fence angle, radians, CCW positive.
    pub fence_angle: f64,
    /// Fence length.
    pub fence_len: f64,
    /// The pivot.
    pub pivot: Pivot,
    /// The stop the step uses, if any.
    pub stop: Option<Stop>,
    /// The poses.
    pub poses: Vec<Pose>,
    /// Largest distance from the center to the part.
    pub rmax: f64,
}

impl Scene {
    /// The scene of `app`'s current step at `app.phase`.
    pub fn of(app: &App) -> Scene {
        Scene::at(app, app.step, app.phase)
    }

    /// The scene at `step` and `phase` (0: start of the motion, 1: at rest).
    pub fn at(app: &App, step: usize, phase: f64) -> Scene {
        let pf = &app.pf;
        // The machine the runs were simulated on.
        let m = app
            .shown
            .as_ref()
            .map_or(&app.opts.machine, |s| &s.opts.machine);
        let mut sc = Scene {
            time: 0.0,
            fence_angle: 0.0,
            fence_len: m.fence_len(&app.part),
            pivot: m.pivot,
            stop: None,
            poses: vec![],
            rmax: app.part.max_radius(),
        };
        let Some(shown) = &app.shown else {
            return sc;
        };
        let Some(ps) = shown.program().steps.get(step) else {
            return sc;
        };
        sc.time = ps.start + phase.clamp(0.0, 1.0) * ps.duration();
        sc.fence_angle = shown.program().fence_at(sc.time).0;
        sc.stop = match ps.step.kind {
            StepKind::Tilt | StepKind::Push => ps
                .step
                .stage
                .and_then(|k| shown.trace.stages.get(k))
                .map(|s| s.command.tilt.stop()),
            StepKind::FinalTilt => Some(shown.trace.final_tilt.0.stop()),
            _ => None,
        };
        // A physics trial on screen: it, over its prediction.
        if let Some(tr) = app.trial.as_ref().and_then(|t| t.shown.as_ref()) {
            for (kind, run) in [
                (PoseKind::Predicted, &tr.predicted),
                (PoseKind::Physical, &tr.physical),
            ] {
                let Some(track) = &run.track else { continue };
                // The prediction leaves the view after the step where the
                // model fails; the physics stays where it is.
                if kind == PoseKind::Predicted && track.failed.is_some_and(|(s, _, _)| step > s) {
                    continue;
                }
                let Some(p) = track.pose_at(pf, &sc.pivot, sc.time, sc.fence_angle) else {
                    continue;
                };
                sc.poses.push(Pose {
                    kind,
                    run: 0,
                    class: p.toward.map_or(0, |j| pf.class_of(j)),
                    center: p.center,
                    rot: p.rot,
                    resting: p.resting,
                    failed: track
                        .failed
                        .and_then(|(_, at, f)| (sc.time >= at).then_some(f)),
                });
            }
            return sc;
        }
        for (i, r) in shown.runs.iter().enumerate() {
            let Some(track) = &r.run.track else { continue };
            // A run that failed stays where it failed on the fence,
            // marked, until the end of that step; then it is out of the
            // plan (the model cannot say where a part that pivots goes).
            if track.failed.is_some_and(|(s, _, _)| step > s) {
                continue;
            }
            let t = track.failed.map_or(sc.time, |(_, at, _)| sc.time.min(at));
            let Some(p) = track.pose_at(pf, &sc.pivot, t, sc.fence_angle) else {
                continue;
            };
            let pose = Pose {
                kind: PoseKind::Run,
                run: i,
                class: p.toward.map_or(r.class, |j| pf.class_of(j)),
                center: p.center,
                rot: p.rot,
                resting: p.resting,
                failed: track
                    .failed
                    .and_then(|(_, at, f)| (sc.time >= at).then_some(f)),
            };
            // Runs that have come to the same pose (at a stop, after a
            // catch that merged them) are drawn once.
            let same = |q: &Pose| {
                q.class == pose.class
                    && q.failed == pose.failed
                    && (q.center - pose.center).norm() <= 1e-6 * sc.rmax
                    && crate::angle::circ_dist(q.rot, pose.rot) <= 1e-9
            };
            match sc.poses.iter_mut().find(|q| same(q)) {
                // The followed run keeps its own pose drawn.
                Some(q) if app.selected == Some(i) => q.run = i,
                Some(_) => {}
                None => sc.poses.push(pose),
            }
        }
        sc
    }

    /// World coordinates of a part-frame point in a pose.
    pub fn world(app: &App, pose: &Pose, p: Point2<f64>) -> Point2<f64> {
        pose.center + Rotation2::new(pose.rot) * (p - app.part.center)
    }

    /// The fence's two ends (left, right) in the world.
    pub fn fence_ends(&self) -> (Point2<f64>, Point2<f64>) {
        let h = self.fence_len / 2.0;
        (
            self.pivot.fence_point(self.fence_angle, -h, 0.0),
            self.pivot.fence_point(self.fence_angle, h, 0.0),
        )
    }

    /// The fence's direction and its normal (up from it).
    pub fn fence_axes(&self) -> (Vector2<f64>, Vector2<f64>) {
        let dir = Vector2::new(self.fence_angle.cos(), self.fence_angle.sin());
        (dir, Vector2::new(-dir.y, dir.x))
    }

    /// Bounding box of the scene: `(xmin, xmax, ymin, ymax)`.
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut add = |p: Point2<f64>| {
            x0 = x0.min(p.x);
            x1 = x1.max(p.x);
            y0 = y0.min(p.y);
            y1 = y1.max(p.y);
        };
        let (_, nrm) = self.fence_axes();
        let (left, right) = self.fence_ends();
        // At 0° the whole fence and both stops; turned (a push), only the
        // end the part is at, so the part stays large (the rest of the fence
        // and the pivot run off the view).
        let turned = self.fence_angle.abs() > 1e-9;
        let near_right = self
            .poses
            .first()
            .is_none_or(|p| (p.center - right).norm() <= (p.center - left).norm());
        for (end, is_right) in [(left, false), (right, true)] {
            if turned && is_right != near_right {
                continue;
            }
            add(end);
            add(end + nrm * self.rmax);
        }
        for pose in &self.poses {
            add(pose.center + Vector2::repeat(self.rmax));
            add(pose.center - Vector2::repeat(self.rmax));
        }
        (x0, x1, y0, y1)
    }
}
