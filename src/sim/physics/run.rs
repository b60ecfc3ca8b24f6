//! One physics trial of a plan: the fence program drives the fence, the
//! part does what the physics makes it do, and each step of the plan is
//! watched for what can go wrong in it.

use std::f64::consts::FRAC_PI_2;

use nalgebra::Point2;
use parry2d_f64::math::{Pose, Vector};

use super::body::{Body, Support, worst_support};
use super::world::{FenceShape, State, StepReport, World};
use super::{Physics, Pressure, SLIP_DEG};
use crate::angle::{self, deg, rad};
use crate::machine::{Machine, Pivot};
use crate::mechanics::PushFunction;
use crate::mechanics::stable_push::PushConfig;
use crate::mechanics::tilt::Stop;
use crate::part::Part;
use crate::part::samples::Lcg;
use crate::plan::program::{StepKind, at_stop};
use crate::sim::program::Program;
use crate::sim::track::{FLUSH_TOL, PartMotion, Sample, Track, resting_on};
use crate::sim::{Anomaly, Event, Failure, Perturbation, Run, Start, gauss};
use crate::stability::{Rig, rig::push_angles};

/// Largest step: the time the belt takes to carry the part this fraction of
/// its largest radius, whatever the motion.
const MAX_DT_REACH: f64 = 0.12;
/// The part moves at most this fraction of its largest radius per step
/// (times [`Physics::step`]), and turns at most [`TURN_STEP_DEG`].
const STEP_REACH: f64 = 0.005;
/// Most a step may turn the part, degrees (times [`Physics::step`]).
const TURN_STEP_DEG: f64 = 0.5;
/// While the motion does not change, steps grow up to this many times.
const MAX_BOOST: f64 = 16.0;

/// What a batch of trials of one plan shares: the part's body, the fence,
/// and per stage and stable edge the worst pressure distribution of its
/// push.
pub struct Prepared {
    /// The part's body.
    pub body: Body,
    fence: FenceShape,
    /// `worst[stage][stable]`, when the pressure is [`Pressure::Worst`].
    worst: Vec<Vec<Option<Support>>>,
}

impl Prepared {
    /// Prepare `prog` on `part` for `phys`; `None` when the part has no
    /// body (a shape parry cannot decompose).
    pub fn new(
        part: &Part,
        pf: &PushFunction,
        prog: &Program,
        m: &Machine,
        phys: &Physics,
    ) -> Option<Prepared> {
        let body = Body::of(part, pf)?;
        let fence = FenceShape::new(
            m.fence_len(part),
            body.r_max,
            super::world::stop_height(pf, body.r_max),
        );
        let worst = if phys.pressure == Pressure::Worst {
            let rig = Rig::of(m, part);
            let k = m.belt_speed / rad(m.push_speed_deg);
            prog.stages
                .iter()
                .map(|s| {
                    (0..pf.stable.len())
                        .map(|j| {
                            let cfg = PushConfig::new(part, pf, pf.stable[j].edge, s.tilt.0.stop());
                            worst_of_push(part, pf, &cfg, &rig, s.push, k)
                        })
                        .collect()
                })
                .collect()
        } else {
            Vec::new()
        };
        Some(Prepared { body, fence, worst })
    }
}

/// The distribution that the stable-push program finds most adversarial
/// over a push of `push` (radians) at `k = v / omega`: the maximiser at the
/// fence angle where the worst facet value is largest.
pub fn worst_of_push(
    part: &Part,
    pf: &PushFunction,
    cfg: &PushConfig,
    rig: &Rig,
    push: f64,
    k: f64,
) -> Option<Support> {
    let mut best: Option<(f64, Vec<(usize, f64)>)> = None;
    for th in push_angles(push) {
        let (q, sigma) = rig.center(cfg, push, th, k);
        let (value, _, m) = cfg.exact_worst(q, sigma);
        if value.is_finite() && best.as_ref().is_none_or(|b| value > b.0) {
            best = Some((value, m.support));
        }
    }
    let (_, lp) = best?;
    (!lp.is_empty()).then(|| worst_support(part, pf, cfg, &lp))
}

/// A physics trial's result and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The trial, as the kinematic simulator reports one.
    pub run: Run,
    /// Time steps integrated.
    pub steps: usize,
    /// Solver sweeps over all steps.
    pub sweeps: usize,
    /// The deepest penetration of the part into the fence seen, mm.
    pub depth: f64,
}

/// How long the next step may be: as long as the part's motion against
/// the fence and its turning allow, and longer while the motion is steady.
struct Stepper {
    /// Most a step may move the part against the fence.
    reach: f64,
    /// Most a step may turn it, radians.
    turn: f64,
    r_max: f64,
    v: f64,
    max_dt: f64,
    boost: f64,
    prev: (Vector, f64),
}

impl Stepper {
    fn new(body: &Body, phys: &Physics, belt_speed: f64) -> Stepper {
        Stepper {
            reach: STEP_REACH * phys.step * body.r_max,
            turn: rad(TURN_STEP_DEG) * phys.step,
            r_max: body.r_max,
            v: belt_speed,
            max_dt: MAX_DT_REACH * phys.step * body.r_max / belt_speed,
            boost: 1.0,
            prev: (Vector::ZERO, 0.0),
        }
    }

    /// The next step for the part at `s` on a fence whose velocity at the
    /// part's center is `vf`, turning at `omega`.
    fn next(&mut self, s: &State, vf: Vector, omega: f64) -> f64 {
        let rel_speed = (s.v - vf).length() + (s.w - omega).abs() * self.r_max;
        let change = (s.v - self.prev.0).length() + (s.w - self.prev.1).abs() * self.r_max;
        self.boost = if change <= 1e-3 * rel_speed.max(self.v) {
            (self.boost * 2.0).min(MAX_BOOST)
        } else {
            1.0
        };
        self.prev = (s.v, s.w);
        (self.reach * self.boost / rel_speed.max(0.05 * self.v))
            .min(self.turn / s.w.abs().max(1e-300))
            .min(self.max_dt)
    }
}

/// The fence's pose at `angle` on `pivot`.
fn fence_pose(pivot: &Pivot, angle: f64) -> Pose {
    let o = pivot.fence_point(angle, 0.0, 0.0);
    Pose::new(Vector::new(o.x, o.y), angle)
}

/// The fixed point of the fence's motion at `angle` (its instantaneous
/// center of rotation): the joint, or where it touches the pivot circle.
fn icr(pivot: &Pivot, angle: f64) -> Vector {
    match *pivot {
        Pivot::Fixed => Vector::ZERO,
        Pivot::Rolling { radius } => {
            let p = pivot.fence_point(angle, radius * angle, 0.0);
            Vector::new(p.x, p.y)
        }
    }
}

/// The part relative to the fence at `angle`: its center along the fence
/// and up from it, and its orientation `theta`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rel {
    u: f64,
    w: f64,
    theta: f64,
}

fn rel(pivot: &Pivot, angle: f64, s: &State) -> Rel {
    let p = fence_pose(pivot, angle).inverse_transform_point(s.c);
    Rel {
        u: p.x,
        w: p.y,
        theta: angle::wrap_2pi(angle - FRAC_PI_2 - s.rot),
    }
}

/// What one plan step is watched for.
struct Watch {
    /// The most it turned (radians) and moved against the fence.
    turned: f64,
    moved: f64,
    /// When the stop first pushed on the part while the fence was still
    /// tilting up.
    early_stop: Option<f64>,
    /// When it first turned by more than [`SLIP_DEG`].
    turned_at: Option<f64>,
    /// When the fence, turning back after a push, first drove into the
    /// part.
    struck_at: Option<f64>,
}

/// The run in progress.
struct Runner<'a> {
    pf: &'a PushFunction,
    m: &'a Machine,
    record: bool,
    events: Vec<Event>,
    track: Track,
    samples: Vec<Sample>,
    /// The first thing that went wrong.
    first: Option<Anomaly>,
    steps: usize,
    sweeps: usize,
    depth: f64,
}

impl Runner<'_> {
    fn ev(&mut self, t: f64, what: String) {
        if self.record {
            self.events.push(Event { t, what });
        }
    }

    fn sample(&mut self, t: f64, s: &State) {
        if self.record {
            self.samples.push(Sample {
                t,
                center: Point2::new(s.c.x, s.c.y),
                rot: s.rot,
            });
        }
    }

    fn wrong(&mut self, step: usize, t: f64, f: Failure, what: String) {
        if self.first.is_none() {
            self.first = Some(Anomaly {
                step,
                t,
                failure: f,
                what: what.clone(),
            });
        }
        self.ev(t, what);
    }

    fn resting(&self, angle: f64, s: &State) -> Option<usize> {
        let r = rel(&self.m.pivot, angle, s);
        let c = Point2::new(s.c.x, s.c.y);
        resting_on(self.pf, &self.m.pivot, angle, c, r.theta)
    }
}

/// Run `prog` on `part` (push function `pf`) under the physics `phys` from
/// `start`, with the commands perturbed by `noise`, the pressure drawn (if
/// random) from `seed`. With `record`, the run keeps its events and its
/// [`Track`] (sampled poses).
#[allow(clippy::too_many_arguments)]
pub fn run(
    part: &Part,
    pf: &PushFunction,
    prog: &Program,
    m: &Machine,
    prep: &Prepared,
    phys: &Physics,
    start: Start,
    noise: &Perturbation,
    seed: u64,
    record: bool,
) -> Outcome {
    let body = &prep.body;
    let v = m.belt_speed;
    let pivot = m.pivot;
    let l = m.fence_len(part);
    let mut g = Lcg::new(noise.seed);
    let mut draw = |sd: f64| if sd > 0.0 { sd * gauss(&mut g) } else { 0.0 };
    let base = match phys.pressure {
        Pressure::Random => body.random(&mut Lcg::new(seed)),
        _ => body.uniform.clone(),
    };
    let theta0 = start.theta;
    let state = State {
        c: Vector::new(start.x, m.start_height + pf.radius(theta0)),
        rot: -FRAC_PI_2 - theta0,
        v: Vector::new(0.0, -v),
        w: 0.0,
    };
    let mut world = World::new(
        body,
        prep.fence.clone(),
        state,
        v,
        phys.belt_friction,
        phys.fence_friction,
    );
    world.set_support(&base);
    let mut r = Runner {
        pf,
        m,
        record,
        events: Vec::new(),
        track: Track::default(),
        samples: Vec::new(),
        first: None,
        steps: 0,
        sweeps: 0,
        depth: 0.0,
    };
    r.sample(0.0, &world.state);
    // The commands of this run: each push and tilt with its own error.
    let pushes: Vec<f64> = prog
        .stages
        .iter()
        .map(|s| s.push + draw(noise.push_sd))
        .collect();
    let mut tilts: Vec<f64> = prog
        .stages
        .iter()
        .map(|s| s.tilt.1 + draw(noise.tilt_sd))
        .collect();
    tilts.push(prog.final_tilt.1 + draw(noise.tilt_sd));
    let mut t = 0.0;
    let mut stepper = Stepper::new(body, phys, v);
    let mut contact = false;
    let mut gone = false;
    'steps: for (k, ps) in prog.fence.steps.iter().enumerate() {
        let kind = ps.step.kind;
        let stage = ps.step.stage;
        // This step's fence angles, scaled to the run's own commands.
        let scale = match (kind, stage) {
            (StepKind::Tilt, Some(s)) => tilts[s] / prog.stages[s].tilt.1,
            (StepKind::FinalTilt, _) => tilts[tilts.len() - 1] / prog.final_tilt.1,
            (StepKind::Push | StepKind::Catch, Some(s)) => pushes[s] / prog.stages[s].push,
            _ => 1.0,
        };
        let scale = if scale.is_finite() { scale } else { 1.0 };
        let angle0 = ps.phases.first().map_or(0.0, |p| p.from * scale);
        let at_start = rel(&pivot, angle0, &world.state);
        let edge0 = r.resting(angle0, &world.state);
        let mut watch = Watch {
            turned: 0.0,
            moved: 0.0,
            early_stop: None,
            turned_at: None,
            struck_at: None,
        };
        if kind == StepKind::Push
            && phys.pressure == Pressure::Worst
            && let Some(s) = edge0
                .zip(stage)
                .and_then(|(j, s)| prep.worst[s][j].as_ref())
        {
            world.set_support(s);
        }
        let label = |kk: Option<usize>| kk.map_or(String::new(), |s| format!("stage {}: ", s + 1));
        for (pi, phase) in ps.phases.iter().enumerate() {
            let (a0, a1) = (phase.from * scale, phase.to * scale);
            let t0 = t;
            let t1 = t0 + phase.duration;
            let omega = if phase.duration > 0.0 {
                (a1 - a0) / phase.duration
            } else {
                0.0
            };
            let angle_at = |tt: f64| {
                if phase.duration > 0.0 {
                    a0 + (a1 - a0) * ((tt - t0) / phase.duration).clamp(0.0, 1.0)
                } else {
                    a1
                }
            };
            while t < t1 - 1e-12 {
                let s = world.state;
                let a = angle_at(t);
                let vf = (s.c - icr(&pivot, a)).perp() * omega;
                let fence_speed = vf.length() + omega.abs() * body.r_max;
                let mut dt = stepper.next(&s, vf, omega);
                let left = t1 - t;
                if left < 1.5 * dt {
                    dt = if left > dt { left / 2.0 } else { left };
                }
                // Drifting freely with the belt: jump to near the fence.
                let free = (s.v - Vector::new(0.0, -v)).length() <= 1e-9 * v && s.w == 0.0;
                if free && !contact {
                    let f = fence_pose(&pivot, a);
                    let gap = world.gap(&f);
                    let closing = v + fence_speed;
                    let jump = ((gap - 2.0 * stepper.reach) / closing).min(left);
                    if jump > 2.0 * dt {
                        world.state.c += Vector::new(0.0, -v) * jump;
                        t += jump;
                        r.sample(t, &world.state);
                        continue;
                    }
                }
                let f0 = fence_pose(&pivot, a);
                let f1 = fence_pose(&pivot, angle_at(t + dt));
                let rep: StepReport = world.step(dt, &f0, &f1);
                t += dt;
                r.steps += 1;
                r.sweeps += rep.sweeps;
                r.depth = r.depth.max(rep.depth);
                r.sample(t, &world.state);
                if rep.touching && !contact && k == 0 {
                    let th = rel(&pivot, angle_at(t), &world.state).theta;
                    r.ev(t, format!("contact at {:.3}°", angle::deg360(th)));
                }
                contact = rep.touching;
                let s = world.state;
                let now = rel(&pivot, angle_at(t), &s);
                // Carried past the fence, or off its end.
                if now.w < 0.0 || (now.u.abs() > l / 2.0 + body.r_max && !contact) {
                    r.wrong(
                        k,
                        t,
                        Failure::OffTheFence,
                        format!("{}left the fence", label(stage)),
                    );
                    gone = true;
                    break 'steps;
                }
                let turned = angle::wrap_pi(now.theta - at_start.theta).abs();
                watch.turned = watch.turned.max(turned);
                watch.moved = watch
                    .moved
                    .max(((now.u - at_start.u).powi(2) + (now.w - at_start.w).powi(2)).sqrt());
                if turned > rad(SLIP_DEG) && watch.turned_at.is_none() {
                    watch.turned_at = Some(t);
                }
                if kind == StepKind::Catch && pi == 0 && rep.driven && watch.struck_at.is_none() {
                    watch.struck_at = Some(t);
                }
                let tilting_up = pi == 0 && matches!(kind, StepKind::Tilt | StepKind::FinalTilt);
                if tilting_up && rep.stop.is_some() && watch.early_stop.is_none() {
                    watch.early_stop = Some(t);
                }
                // At rest against a still fence: nothing changes until the
                // fence moves again.
                let still = s.v.length() + s.w.abs() * body.r_max <= 1e-7 * v;
                if omega == 0.0 && rep.touching && still && t < t1 {
                    t = t1;
                    r.sample(t, &world.state);
                }
            }
            t = t1;
        }
        if r.record && !r.samples.is_empty() {
            let samples = std::mem::take(&mut r.samples);
            let t0 = samples.first().map_or(ps.start, |q| q.t).min(ps.start);
            r.track.push(k, t0, t, PartMotion::Sampled { samples });
            r.sample(t, &world.state);
        }
        world.set_support(&base);
        // What the step should have done.
        let s = world.state;
        let angle1 = ps.phases.last().map_or(0.0, |p| p.to * scale);
        let now = rel(&pivot, angle1, &s);
        let edge = r.resting(angle1, &s);
        // The fence is still at the end of every step.
        let moving = s.v.length() + s.w.abs() * body.r_max;
        match kind {
            StepKind::InitialCatch | StepKind::Catch => {
                if kind == StepKind::Catch {
                    r.ev(
                        ps.start + ps.phases.first().map_or(0.0, |p| p.duration),
                        format!("{}released", label(stage)),
                    );
                }
                if let Some(at) = watch.struck_at {
                    r.wrong(
                        k,
                        at,
                        Failure::StruckInRelease,
                        format!(
                            "{}the fence struck the part as it turned back after the push",
                            label(stage)
                        ),
                    );
                }
                match edge {
                    Some(j) if moving <= 0.01 * v => r.ev(
                        t,
                        format!(
                            "{}edge flush at {:.3}°",
                            label(stage),
                            deg(pf.stable[j].angle)
                        ),
                    ),
                    _ => {
                        let what = if moving > 0.01 * v {
                            format!("still moving at {:.2} mm/s", moving)
                        } else {
                            format!("at {:.2}°, on no edge", angle::deg360(now.theta))
                        };
                        r.wrong(
                            k,
                            t,
                            Failure::UnsettledCatch,
                            format!("{}the catch did not settle: {what}", label(stage)),
                        );
                    }
                }
            }
            StepKind::Tilt | StepKind::FinalTilt => {
                let stop = match kind {
                    StepKind::Tilt => stage.map(|s| prog.stages[s].tilt.0.stop()),
                    _ => Some(prog.final_tilt.0.stop()),
                }
                .unwrap_or(Stop::Right);
                if watch.turned > rad(SLIP_DEG) {
                    let early = watch
                        .early_stop
                        .zip(watch.turned_at)
                        .is_some_and(|(a, b)| a <= b);
                    let (f, why) = if early {
                        (
                            Failure::StopContactInTilt,
                            "after it reached the stop while the fence was still tilting",
                        )
                    } else {
                        (Failure::RotatedInTilt, "off the edge it slid on")
                    };
                    r.wrong(
                        k,
                        watch.turned_at.unwrap_or(t),
                        f,
                        format!(
                            "{}turned {:.1}° during the tilt, {why}",
                            label(stage),
                            deg(watch.turned)
                        ),
                    );
                } else if let Some(j) = edge {
                    let target = at_stop(part, pf, m, j, stop);
                    let short = (target - now.u).abs();
                    if short > FLUSH_TOL.1 * body.r_max + 1e-3 * l {
                        r.wrong(
                            k,
                            t,
                            Failure::SlideUnfinished,
                            format!(
                                "{}the tilt ended {:.1} mm short of the {} stop",
                                label(stage),
                                short,
                                stop.as_str()
                            ),
                        );
                    } else {
                        r.ev(t, format!("{}at the {} stop", label(stage), stop.as_str()));
                    }
                }
            }
            StepKind::Push => {
                if let Some(s) = stage {
                    let slipped = watch.turned > rad(SLIP_DEG)
                        || watch.moved > FLUSH_TOL.1 * 2.0 * body.r_max;
                    if slipped {
                        r.wrong(
                            k,
                            t,
                            Failure::SlippedInPush,
                            format!(
                                "stage {}: slipped {:.1}° ({:.1} mm) during the push",
                                s + 1,
                                deg(watch.turned),
                                watch.moved
                            ),
                        );
                    } else {
                        r.ev(
                            t,
                            format!("stage {}: pushed {:+.3}°", s + 1, deg(pushes[s])),
                        );
                    }
                }
            }
        }
    }
    // The outcome: the edge it ends on, against the stop.
    let s = world.state;
    let fin = if gone { None } else { r.resting(0.0, &s) };
    let final_deg = fin.map(|j| angle::deg360(pf.stable[j].angle));
    let ok = fin.is_some_and(|j| {
        let d = angle::wrap_period(pf.stable[j].angle - prog.final_angle, prog.period);
        d.min(prog.period - d) < 1e-6
    });
    if !gone {
        match fin {
            Some(j) => r.ev(
                t,
                format!(
                    "final: {:.3}° at the {} stop",
                    angle::deg360(pf.stable[j].angle),
                    prog.final_tilt.0.stop().as_str()
                ),
            ),
            None => r.ev(t, "final: on no edge".into()),
        }
    }
    let failure = if ok {
        None
    } else {
        Some(
            r.first
                .as_ref()
                .map_or(Failure::WrongOrientation, |f| f.failure),
        )
    };
    let failed_step = failure.map(|f| {
        let (step, at) = r
            .first
            .as_ref()
            .map_or((prog.fence.steps.len().saturating_sub(1), t), |x| {
                (x.step, x.t)
            });
        r.track.failed = Some((step, at, f));
        step
    });
    // Checks made at a step's end may report something that began earlier.
    r.events.sort_by(|a, b| a.t.total_cmp(&b.t));
    Outcome {
        run: Run {
            failure,
            final_deg,
            time: t,
            failed_step,
            unguaranteed: false,
            anomaly: r.first,
            events: r.events,
            track: record.then_some(r.track),
        },
        steps: r.steps,
        sweeps: r.sweeps,
        depth: r.depth,
    }
}

/// One catch, alone: the part dropped from just above a still fence at 0°
/// in orientation `theta0`, with the belt at `v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatchOutcome {
    /// The stable edge (index into the push function's) it came to rest
    /// flush on, if it did within the time limit.
    pub stable: Option<usize>,
    /// From its first contact to flush, s.
    pub time: f64,
    /// Time steps.
    pub steps: usize,
}

/// Run one catch of `part` from `theta0` on a long still fence with the
/// belt at `v`, for at most `limit` seconds of contact.
pub fn catch_once(
    part: &Part,
    pf: &PushFunction,
    body: &Body,
    phys: &Physics,
    v: f64,
    theta0: f64,
    limit: f64,
) -> CatchOutcome {
    let fence = FenceShape::new(
        8.0 * body.r_max,
        body.r_max,
        super::world::stop_height(pf, body.r_max),
    );
    let _ = part;
    let state = State {
        c: Vector::new(0.0, pf.radius(theta0) + 0.01 * body.r_max),
        rot: -FRAC_PI_2 - theta0,
        v: Vector::new(0.0, -v),
        w: 0.0,
    };
    let mut world = World::new(
        body,
        fence,
        state,
        v,
        phys.belt_friction,
        phys.fence_friction,
    );
    let mut stepper = Stepper::new(body, phys, v);
    let f = Pose::IDENTITY;
    let (mut t, mut first, mut steps) = (0.0, None, 0);
    while t < limit + first.unwrap_or(0.0) {
        let dt = stepper.next(&world.state, Vector::ZERO, 0.0);
        let rep = world.step(dt, &f, &f);
        t += dt;
        steps += 1;
        if rep.touching && first.is_none() {
            first = Some(t);
        }
        let s = world.state;
        let theta = angle::wrap_2pi(-FRAC_PI_2 - s.rot);
        if let Some(j) = resting_on(pf, &Pivot::Fixed, 0.0, Point2::new(s.c.x, s.c.y), theta) {
            return CatchOutcome {
                stable: Some(j),
                time: t - first.unwrap_or(t),
                steps,
            };
        }
    }
    CatchOutcome {
        stable: None,
        time: t - first.unwrap_or(t),
        steps,
    }
}

/// One push, alone: how far the part slipped on the fence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushOutcome {
    /// The most it turned against the fence, radians.
    pub turned: f64,
    /// The most its center moved against the fence, mm.
    pub moved: f64,
    /// Time steps.
    pub steps: usize,
}

/// Run one push of `alpha` (radians) on machine `m`: the part resting on
/// stable edge `j` against `stop` (settled there for half a second on the
/// still fence), its weight spread by `support`, the fence turning at the
/// machine's push speed.
#[allow(clippy::too_many_arguments)]
pub fn push_once(
    part: &Part,
    pf: &PushFunction,
    body: &Body,
    phys: &Physics,
    m: &Machine,
    j: usize,
    stop: Stop,
    alpha: f64,
    support: &Support,
) -> PushOutcome {
    let l = m.fence_len(part);
    let fence = FenceShape::new(l, body.r_max, super::world::stop_height(pf, body.r_max));
    let st = &pf.stable[j];
    let u = at_stop(part, pf, m, j, stop);
    let h = pf.radius(st.angle);
    let state = State {
        c: Vector::new(u, h + 1e-4 * body.r_max),
        rot: -FRAC_PI_2 - st.angle,
        v: Vector::ZERO,
        w: 0.0,
    };
    let v = m.belt_speed;
    let mut world = World::new(
        body,
        fence,
        state,
        v,
        phys.belt_friction,
        phys.fence_friction,
    );
    world.set_support(support);
    let mut stepper = Stepper::new(body, phys, v);
    let pivot = m.pivot;
    let omega = alpha.signum() * rad(m.push_speed_deg);
    let settle = 0.5;
    let end = settle + alpha.abs() / omega.abs();
    let angle_at = |t: f64| {
        if t <= settle {
            0.0
        } else {
            omega * (t - settle).min(end - settle)
        }
    };
    let (mut t, mut steps) = (0.0, 0);
    let mut at_start = None;
    let (mut turned, mut moved): (f64, f64) = (0.0, 0.0);
    while t < end - 1e-12 {
        let a = angle_at(t);
        let w = if t < settle { 0.0 } else { omega };
        let vf = (world.state.c - icr(&pivot, a)).perp() * w;
        let edge = if t < settle { settle } else { end };
        let mut dt = stepper.next(&world.state, vf, w);
        let left = edge - t;
        if left < 1.5 * dt {
            dt = if left > dt { left / 2.0 } else { left };
        }
        world.step(
            dt,
            &fence_pose(&pivot, a),
            &fence_pose(&pivot, angle_at(t + dt)),
        );
        t += dt;
        steps += 1;
        let now = rel(&pivot, angle_at(t), &world.state);
        if t >= settle - 1e-12 {
            let s0 = *at_start.get_or_insert(now);
            turned = turned.max(angle::wrap_pi(now.theta - s0.theta).abs());
            moved = moved.max(((now.u - s0.u).powi(2) + (now.w - s0.w).powi(2)).sqrt());
        }
    }
    PushOutcome {
        turned,
        moved,
        steps,
    }
}
