//! A plan as the machine runs it: the fence's command profile over time.
//!
//! A sensorless machine cannot see when the part is done, so its
//! controller runs a fixed program (the paper's Section 5: "the times for
//! catches and tilts to proceed to completion were found empirically"):
//! fence motions at the commanded speeds, and holds long enough for every
//! orientation the part may be in at that step. The holds are bounds:
//!
//! - the initial catch: the drop from the start height and the worst-case
//!   catch (`rho` = the part's largest radius) from an orientation the
//!   start margin away from a divergent one (the paper's "long enough");
//! - a tilt: up at the tilt speed, held until a slide along the whole
//!   fence would reach the stop ([`slide_time`]), back down;
//! - a push and its release: exact, `|alpha| / omega` each;
//! - the catch after a release: the part's drift down to the fence beyond
//!   the release (it is released at a known place: against the stop) and
//!   the worst-case catch from where the push leaves it.
//!
//! The cycle time, `plan --trajectory` and the simulator's clock are this
//! program. [`release`] is the one place the release geometry is computed.

use nalgebra::Point2;
use serde::Serialize;

use super::members;
use super::replay::Trace;
use crate::angle::{deg, rad};
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::catch::catch_distance;
use crate::mechanics::tilt::{Stop, TiltDir, slide_time};
use crate::part::Part;

/// Most samples a fence profile may have (`plan --trajectory`): beyond it
/// the sample rate is too high for the plan's length.
pub const MAX_PROFILE_SAMPLES: usize = 10_000_000;

/// The kinds of step of a plan (DOMAIN.md, "A plan").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepKind {
    /// The initial catch from an unknown pose.
    InitialCatch,
    /// A stage's tilt.
    Tilt,
    /// A stage's stable push.
    Push,
    /// A stage's release, drift and catch.
    Catch,
    /// The final tilt.
    FinalTilt,
}

/// One step of a plan's timeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Step {
    /// What happens.
    pub kind: StepKind,
    /// The stage it belongs to (0-based; `None` for the initial catch and
    /// the final tilt).
    pub stage: Option<usize>,
}

impl Step {
    /// Its name in reports: `initial catch`, `stage 2 tilt`, `final tilt`.
    pub fn name(&self) -> String {
        let what = match self.kind {
            StepKind::InitialCatch => return "initial catch".into(),
            StepKind::FinalTilt => return "final tilt".into(),
            StepKind::Tilt => "tilt",
            StepKind::Push => "push",
            StepKind::Catch => "catch",
        };
        format!("stage {} {what}", self.stage.map_or(0, |s| s + 1))
    }

    /// The steps of a plan of `n` stages: the initial catch, per stage
    /// tilt, push and catch, the final tilt.
    pub fn all(n: usize) -> Vec<Step> {
        let mut v = vec![Step {
            kind: StepKind::InitialCatch,
            stage: None,
        }];
        for k in 0..n {
            for kind in [StepKind::Tilt, StepKind::Push, StepKind::Catch] {
                v.push(Step {
                    kind,
                    stage: Some(k),
                });
            }
        }
        v.push(Step {
            kind: StepKind::FinalTilt,
            stage: None,
        });
        v
    }
}

/// One stretch of the program: the fence turns from `from` to `to`
/// (radians, CCW) at constant speed over `duration` seconds (holds have
/// `from == to`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phase {
    /// The row of the cycle table it counts in, e.g. `stage 1: tilt`.
    pub row: String,
    /// Seconds.
    pub duration: f64,
    /// Fence angle at its start.
    pub from: f64,
    /// Fence angle at its end.
    pub to: f64,
    /// The duration is a bound (a hold for the part), not an exact motion.
    pub bound: bool,
}

/// A step of the program and when it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramStep {
    /// Which step.
    pub step: Step,
    /// Its start, s.
    pub start: f64,
    /// What the fence does.
    pub phases: Vec<Phase>,
}

impl ProgramStep {
    /// Its duration, s.
    pub fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.duration).sum()
    }

    /// Whether its duration is a bound.
    pub fn bound(&self) -> bool {
        self.phases.iter().any(|p| p.bound)
    }

    /// Its end, s.
    pub fn end(&self) -> f64 {
        self.start + self.duration()
    }
}

/// One row of the cycle table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepTime {
    /// Step label.
    pub step: String,
    /// Duration, s.
    pub seconds: f64,
    /// `true` when the time is a bound (catches, slides), `false` when exact
    /// (fence motions at commanded speeds).
    pub bound: bool,
}

/// The fence's program for a plan on a machine.
#[derive(Debug, Clone, PartialEq)]
pub struct FenceProgram {
    /// The steps, in order, one per step of [`Step::all`].
    pub steps: Vec<ProgramStep>,
    /// Per stage: how long the catch after its release may take (the
    /// drift beyond the release, then the catch), s.
    pub catch_budgets: Vec<f64>,
}

/// Where the part is when the fence lets it go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Release {
    /// Its center of friction in the world.
    pub center: Point2<f64>,
    /// Its orientation relative to the fence at 0°: `s − alpha`.
    pub theta: f64,
    /// How far it drifts down before it touches the fence at 0°.
    pub drop: f64,
}

/// Where the center of a part resting on stable edge `j` against `stop`
/// sits along the fence (from its middle).
pub fn at_stop(part: &Part, pf: &PushFunction, m: &Machine, j: usize, stop: Stop) -> f64 {
    super::reach::Fence::new(m, m.fence_len(part)).at_stop(pf, j, stop)
}

/// The release after pushing `alpha` from stable edge `j` with the part's
/// center at `x` along the fence: the fence turned part and all about its
/// pivot; now the part is left on the belt.
pub fn release(pf: &PushFunction, m: &Machine, j: usize, x: f64, alpha: f64) -> Release {
    let h = pf.radius(pf.stable[j].angle);
    let center = m.pivot.fence_point(alpha, x, h);
    let theta = pf.stable[j].angle - alpha;
    Release {
        center,
        theta,
        drop: (center.y - pf.radius(theta)).max(0.0),
    }
}

/// The phases of a tilt of `phi` (radians) in direction `dir` on a fence
/// of length `l`: up, held for the slide along the whole fence, down.
pub fn tilt_phases(dir: TiltDir, phi: f64, l: f64, m: &Machine, row: &str) -> Vec<Phase> {
    let wt = rad(m.tilt_speed_deg);
    let a = dir.fence_angle(phi);
    let up = phi.max(0.0) / wt;
    let hold = (slide_time(l, phi, m.belt_speed, wt) - up).max(0.0);
    let p = |duration: f64, from: f64, to: f64| Phase {
        row: row.to_string(),
        duration,
        from,
        to,
        bound: true,
    };
    vec![p(up, 0.0, a), p(hold, a, a), p(up, a, 0.0)]
}

/// Time budget of the initial catch: drifting down from the start height,
/// then the worst-case catch from a start at the margin from any divergent
/// orientation (the paper's "long enough").
pub fn initial_budget(part: &Part, pf: &PushFunction, m: &Machine) -> f64 {
    let margin = rad(m.start_margin_deg);
    // (The worst case's `rho`, DOMAIN.md: [`crate::mechanics::catch::catch_bound`]'s.)
    let rho = part.max_radius();
    let worst = pf
        .divergent
        .iter()
        .flat_map(|d| [d.angle + margin, d.angle - margin])
        .filter_map(|t| catch_distance(pf, t, rho).map(|(_, y)| y))
        .fold(0.0, f64::max);
    (worst + m.start_height) / m.belt_speed
}

impl FenceProgram {
    /// The program of a replayed plan on machine `m`: its commands as the
    /// trace gives them, holds for the orientations possible at each step.
    pub fn new(trace: &Trace, part: &Part, pf: &PushFunction, m: &Machine) -> FenceProgram {
        let l = m.fence_len(part);
        // (What every catch's bound and release share, found once: the
        // part's largest radius takes a pass over its outline.)
        let rho = part.max_radius();
        let fence = super::reach::Fence::new(m, l);
        let v = m.belt_speed;
        let wp = rad(m.push_speed_deg);
        let mut steps = Vec::with_capacity(3 * trace.stages.len() + 2);
        let mut catch_budgets = Vec::with_capacity(trace.stages.len());
        let mut t = 0.0;
        let mut push = |step: Step, phases: Vec<Phase>, t: &mut f64| {
            let s = ProgramStep {
                step,
                start: *t,
                phases,
            };
            *t = s.end();
            steps.push(s);
        };
        let hold = |row: &str, duration: f64| Phase {
            row: row.to_string(),
            duration,
            from: 0.0,
            to: 0.0,
            bound: true,
        };
        push(
            Step {
                kind: StepKind::InitialCatch,
                stage: None,
            },
            vec![hold("initial catch", initial_budget(part, pf, m))],
            &mut t,
        );
        for (k, s) in trace.stages.iter().enumerate() {
            let c = s.command;
            let stage = Some(k);
            let row = |what: &str| format!("stage {}: {what}", k + 1);
            push(
                Step {
                    kind: StepKind::Tilt,
                    stage,
                },
                tilt_phases(c.tilt, c.tilt_angle, l, m, &row("tilt")),
                &mut t,
            );
            let tp = c.push.abs() / wp;
            push(
                Step {
                    kind: StepKind::Push,
                    stage,
                },
                vec![Phase {
                    row: row("push"),
                    duration: tp,
                    from: 0.0,
                    to: c.push,
                    bound: false,
                }],
                &mut t,
            );
            let stop = c.tilt.stop();
            let budget = members(pf, &s.before)
                .iter()
                .map(|&j| {
                    let r = release(pf, m, j, fence.at_stop(pf, j, stop), c.push);
                    let drift = (r.drop / v - tp).max(0.0);
                    catch_distance(pf, r.theta, rho).map_or(0.0, |(_, y)| drift + y / v)
                })
                .fold(0.0, f64::max);
            catch_budgets.push(budget);
            push(
                Step {
                    kind: StepKind::Catch,
                    stage,
                },
                vec![
                    Phase {
                        row: row("release"),
                        duration: tp,
                        from: c.push,
                        to: 0.0,
                        bound: false,
                    },
                    hold(&row("catch"), budget),
                ],
                &mut t,
            );
        }
        let (dir, phi) = trace.final_tilt;
        push(
            Step {
                kind: StepKind::FinalTilt,
                stage: None,
            },
            tilt_phases(dir, phi, l, m, "final tilt"),
            &mut t,
        );
        FenceProgram {
            steps,
            catch_budgets,
        }
    }

    /// The whole program's length, s: the plan's cycle time (an upper
    /// bound on the part's, since every hold is a bound).
    pub fn total(&self) -> f64 {
        self.steps.last().map_or(0.0, ProgramStep::end)
    }

    /// The cycle table: one row per fence motion or hold of the plan.
    pub fn rows(&self) -> Vec<StepTime> {
        let mut v: Vec<StepTime> = Vec::new();
        for p in self.steps.iter().flat_map(|s| &s.phases) {
            match v.last_mut() {
                Some(last) if last.step == p.row => {
                    last.seconds += p.duration;
                    last.bound |= p.bound;
                }
                _ => v.push(StepTime {
                    step: p.row.clone(),
                    seconds: p.duration,
                    bound: p.bound,
                }),
            }
        }
        v
    }

    /// The fence's angle (radians) and angular velocity (rad/s) at time
    /// `t` of the program, and the row of the phase it is in.
    pub fn fence_at(&self, t: f64) -> (f64, f64, &str) {
        let mut last = (0.0, 0.0, "");
        for s in &self.steps[self.step_at(t)..] {
            let mut start = s.start;
            for p in &s.phases {
                let (f, w) = if p.duration > 0.0 {
                    (
                        ((t - start) / p.duration).clamp(0.0, 1.0),
                        (p.to - p.from) / p.duration,
                    )
                } else {
                    (1.0, 0.0)
                };
                last = (p.from + (p.to - p.from) * f, w, p.row.as_str());
                if t <= start + p.duration {
                    return last;
                }
                start += p.duration;
            }
        }
        last
    }

    /// The fence command profile a controller would run, sampled at `rate`
    /// Hz: `(time s, fence angle °, angular velocity °/s, row)`. `Err` with
    /// the number of samples it would take when that exceeds
    /// [`MAX_PROFILE_SAMPLES`].
    pub fn sample(&self, rate: f64) -> Result<Vec<(f64, f64, f64, String)>, f64> {
        let total = self.total();
        let n = (total * rate).ceil();
        if !(n.is_finite() && n < MAX_PROFILE_SAMPLES as f64) {
            return Err(n);
        }
        let n = n as usize;
        Ok((0..=n)
            .map(|k| {
                let t = (k as f64 / rate).min(total);
                let (a, w, row) = self.fence_at(t);
                (t, deg(a), deg(w), row.to_string())
            })
            .collect())
    }

    /// The program step at time `t`.
    pub fn step_at(&self, t: f64) -> usize {
        self.steps
            .partition_point(|s| s.end() < t)
            .min(self.steps.len().saturating_sub(1))
    }
}
