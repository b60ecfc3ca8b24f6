//! One run of a plan from a given start: the part's motion under the
//! fence's program, its events, and how it fails if it does.

use std::f64::consts::PI;

use nalgebra::Point2;

use super::program::{Program, PushCheck, StageCmd};
use super::track::{PartMotion, Track};
use super::{Event, Failure, Perturbation, Run, Start, gauss};
use crate::angle::{self, ANGLE_TOL, deg, rad};
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::catch::{CatchPath, rho_c};
use crate::mechanics::tilt::{TiltDir, slide_time, tilt_limit};
use crate::part::Part;
use crate::plan::program::{at_stop, release, tilt_phases};
use crate::plan::reach::{self, Fence, Miss};

/// Where (radians, magnitude) push `alpha` of stage `s` from stable edge
/// `j` of `pf` leaves `V_stable`, if it does before it ends: from the
/// stage's table when it covers the trial (the nominal part, a push within
/// the slack, an orientation the plan expects there), else tested on this
/// part and push.
fn push_leaves(
    part: &Part,
    pf: &PushFunction,
    s: &StageCmd,
    c: &PushCheck,
    j: usize,
    alpha: f64,
) -> Option<f64> {
    let nominal = (part.center - c.center).norm() <= 1e-9 * part.max_radius();
    let within = alpha * s.push > 0.0 && alpha.abs() <= (s.push.abs() + c.slack).min(PI);
    // The table holds the plan's possible orientations (a noisy trial may
    // be in another).
    if nominal && within && s.possible.contains(&j) {
        let lim = s.push_limits.iter().find(|(jj, _)| *jj == j)?.1;
        return (alpha.abs() > lim).then_some(lim);
    }
    let cfg = crate::mechanics::stable_push::PushConfig::new(
        part,
        pf,
        pf.stable[j].edge,
        s.tilt.0.stop(),
    );
    crate::stability::exit_angle(&cfg, &c.rig, alpha, c.k)
}

/// A tilt's return limits as [`Program::check_pushes`] tabled them: the
/// commanded tilt, the limits, the orientations they cover.
type ReturnTable<'a> = ((TiltDir, f64), &'a [(usize, f64)], &'a [usize]);

/// Where (signed fence angle, radians) the fence's return from tilt `phi`
/// in the direction of `cmd` leaves `V_stable` with the part on stable edge
/// `j`, if it does: from `table` (a stage's or the final tilt's return
/// limits, for its `possible` orientations) for the commanded tilt on the
/// nominal part, else tested on this part and tilt.
fn return_leaves(
    part: &Part,
    pf: &PushFunction,
    (cmd, table, possible): ReturnTable<'_>,
    c: &PushCheck,
    j: usize,
    phi: f64,
) -> Option<f64> {
    let nominal = (part.center - c.center).norm() <= 1e-9 * part.max_radius();
    if nominal && (phi - cmd.1).abs() <= 1e-12 && possible.contains(&j) {
        return table.iter().find(|(jj, _)| *jj == j).map(|l| l.1);
    }
    let cfg =
        crate::mechanics::stable_push::PushConfig::new(part, pf, pf.stable[j].edge, cmd.0.stop());
    crate::stability::PushCase::tilt_return(cfg, cmd.0.fence_angle(phi), c.ratio).exit(&c.rig, c.k)
}

/// The run's state as it goes: the clock, where the part is, what it has
/// done.
struct Runner<'a> {
    part: &'a Part,
    pf: &'a PushFunction,
    m: &'a Machine,
    record: bool,
    t: f64,
    events: Vec<Event>,
    track: Track,
    /// The plan step being run.
    step: usize,
    /// A push was not guaranteed (not failed: the check is not strict).
    unguaranteed: bool,
}

impl Runner<'_> {
    fn ev(&mut self, t: f64, what: String) {
        if self.record {
            self.events.push(Event { t, what });
        }
    }

    fn motion(&mut self, t0: f64, t1: f64, motion: PartMotion) {
        if self.record {
            self.track.push(self.step, t0, t1, motion);
        }
    }

    fn done(mut self, failure: Option<Failure>, final_deg: Option<f64>, at: f64) -> Run {
        if let Some(f) = failure {
            self.track.failed = Some((self.step, at, f));
        }
        Run {
            failure,
            final_deg,
            time: at,
            failed_step: failure.map(|_| self.step),
            unguaranteed: self.unguaranteed,
            anomaly: failure.map(|f| super::Anomaly {
                step: self.step,
                t: at,
                failure: f,
                what: self
                    .events
                    .last()
                    .map_or_else(|| f.name().to_string(), |e| e.what.clone()),
            }),
            events: self.events,
            track: self.record.then_some(self.track),
        }
    }

    /// A catch on the fence at 0° from relative orientation `theta` with the
    /// center at `x`, starting at `t0`: the stable edge and when it is
    /// flush; `None` on a divergent orientation.
    fn catch(&mut self, x: f64, theta: f64, t0: f64) -> Option<(usize, f64)> {
        let path = CatchPath::new(self.pf, theta, rho_c(self.part))?;
        let t1 = t0 + path.distance() / self.m.belt_speed;
        let j = path.stable;
        self.motion(
            t0,
            t1,
            PartMotion::Catch {
                x,
                path: Box::new(path),
                v: self.m.belt_speed,
            },
        );
        Some((j, t1))
    }

    /// A tilt of `phi` in direction `dir` from stable edge `j` with the
    /// center at `x`: the fence's phases, the slide to the stop, the limit.
    /// Returns the new position, or the failure and its time.
    fn tilt(&mut self, dir: TiltDir, phi: f64, j: usize, x: f64) -> Result<f64, (Failure, f64)> {
        let (pf, m) = (self.pf, self.m);
        let l = m.fence_len(self.part);
        let wt = rad(m.tilt_speed_deg);
        let stop = dir.stop();
        let target = at_stop(self.part, pf, m, j, stop);
        let phi_c = phi.max(1e-9);
        let reach = self.t + slide_time((target - x).abs(), phi_c, m.belt_speed, wt);
        let dur: f64 = tilt_phases(dir, phi, l, m, "")
            .iter()
            .map(|p| p.duration)
            .sum();
        let t0 = self.t;
        // At the limit the part still holds (DOMAIN.md: a <= ... <= b);
        // 1e-9 rad absorbs the rounding of saved plans. Beyond it the part
        // pivots once it reaches the stop.
        let fails = phi > tilt_limit(pf, pf.stable[j].edge, stop) + 1e-9;
        self.motion(
            t0,
            if fails { reach } else { t0 + dur },
            PartMotion::OnFence {
                stable: j,
                u0: x,
                u1: target,
                slide: Some((phi_c, m.belt_speed, wt)),
            },
        );
        if fails {
            return Err((Failure::TiltTooSteep, reach));
        }
        self.t = t0 + dur;
        Ok(target)
    }
}

impl Runner<'_> {
    /// The check of the fence's return from the tilt `phi` just run (part
    /// on edge `j` at the stop), under `prog`'s push check: notes it when it
    /// leaves `V_stable`, or, strict, the failure and its time.
    fn tilt_return(
        &mut self,
        prog: &Program,
        table: ReturnTable<'_>,
        j: usize,
        phi: f64,
        name: &str,
    ) -> Option<(Failure, f64)> {
        let c = prog.push_check?;
        let lim = return_leaves(self.part, self.pf, table, &c, j, phi)?;
        let at = self.t - lim.abs() / rad(self.m.tilt_speed_deg);
        let what = format!(
            "{name}: the fence's return from the tilt leaves V_stable at {:.2}°",
            deg(lim)
        );
        if c.strict {
            self.ev(at, format!("{what}: the stop cannot hold the part"));
            return Some((Failure::UnstableReturn, at));
        }
        if !self.unguaranteed {
            self.ev(
                at,
                format!("{what}: not guaranteed for every pressure distribution"),
            );
        }
        self.unguaranteed = true;
        None
    }
}

/// Run `prog` on the part whose true push function is `pf` (its center may
/// differ from the one the plan was made for), from `start`, under the
/// fence's program: every step lasts what the program gives it, and the
/// part must be done within it. With `record`, the run keeps its events
/// and its [`Track`].
pub fn run(
    part: &Part,
    pf: &PushFunction,
    prog: &Program,
    m: &Machine,
    start: Start,
    noise: &Perturbation,
    record: bool,
) -> Run {
    let Start {
        x: x0,
        theta: theta0,
    } = start;
    let v = m.belt_speed;
    let wp = rad(m.push_speed_deg);
    let l = m.fence_len(part);
    let mut g = crate::part::samples::Lcg::new(noise.seed);
    // Every release's landing by the reach analysis's model, from one
    // polar form of the hull.
    let lander = reach::Lander::new(pf);
    let mut draw = |sd: f64| if sd > 0.0 { sd * gauss(&mut g) } else { 0.0 };
    let mut r = Runner {
        part,
        pf,
        m,
        record,
        t: 0.0,
        events: Vec::new(),
        track: Track::default(),
        step: 0,
        unguaranteed: false,
    };
    // Drift onto the fence, then the initial catch.
    let touch = m.start_height / v;
    r.motion(
        0.0,
        touch,
        PartMotion::Drift {
            from: Point2::new(x0, m.start_height + pf.radius(theta0)),
            theta: theta0,
            drop: m.start_height,
            v,
        },
    );
    r.ev(touch, format!("contact at {:.3}°", angle::deg360(theta0)));
    if pf.divergent_clearance(theta0) <= rad(m.start_margin_deg) {
        return r.done(Some(Failure::StartOnDivergent), None, touch);
    }
    let Some((mut j, flush)) = r.catch(x0, theta0, touch) else {
        return r.done(Some(Failure::StartOnDivergent), None, touch);
    };
    let budget = prog.initial_budget();
    if flush > budget + 1e-9 {
        return r.done(Some(Failure::CatchTooLong), None, flush);
    }
    r.ev(
        flush,
        format!("edge flush at {:.3}°", angle::deg360(pf.stable[j].angle)),
    );
    let rest = |r: &mut Runner, j: usize, x: f64, t0: f64, t1: f64| {
        r.motion(
            t0,
            t1,
            PartMotion::OnFence {
                stable: j,
                u0: x,
                u1: x,
                slide: None,
            },
        );
    };
    rest(&mut r, j, x0, flush, budget);
    r.t = budget;
    let mut x = x0;
    for (k, s) in prog.stages.iter().enumerate() {
        // Tilt to the stop.
        r.step = 1 + 3 * k;
        let phi = s.tilt.1 + draw(noise.tilt_sd);
        match r.tilt(s.tilt.0, phi, j, x) {
            Ok(at) => x = at,
            Err((f, at)) => {
                r.ev(
                    at,
                    format!("stage {}: tilt of {:.2}° is too steep", k + 1, deg(phi)),
                );
                return r.done(Some(f), None, at);
            }
        }
        // The fence's return from the tilt, the part at the stop.
        let table = (s.tilt, &s.return_limits[..], &s.possible[..]);
        if let Some((f, at)) = r.tilt_return(prog, table, j, phi, &format!("stage {}", k + 1)) {
            return r.done(Some(f), None, at);
        }
        r.ev(
            r.t,
            format!("stage {}: at the {} stop", k + 1, s.tilt.0.stop().as_str()),
        );
        // The stable push.
        r.step = 2 + 3 * k;
        let alpha = s.push + draw(noise.push_sd);
        let tp = alpha.abs() / wp;
        let t0 = r.t;
        let leaves = prog
            .push_check
            .and_then(|c| push_leaves(part, pf, s, &c, j, alpha).map(|lim| (lim, c.strict)));
        if let Some((lim, false)) = leaves {
            if !r.unguaranteed {
                r.ev(
                    t0 + lim / wp,
                    format!(
                        "stage {}: the push leaves V_stable {:.2}° into it: not guaranteed for every pressure distribution",
                        k + 1,
                        deg(lim)
                    ),
                );
            }
            r.unguaranteed = true;
        }
        if let Some((lim, true)) = leaves {
            rest(&mut r, j, x, t0, t0 + lim / wp);
            r.ev(
                t0 + lim / wp,
                format!(
                    "stage {}: the push leaves V_stable {:.2}° into it: the stop cannot hold the part",
                    k + 1,
                    deg(lim)
                ),
            );
            return r.done(Some(Failure::UnstablePush), None, t0 + lim / wp);
        }
        rest(&mut r, j, x, t0, t0 + tp);
        r.t = t0 + tp;
        r.ev(r.t, format!("stage {}: pushed {:+.3}°", k + 1, deg(alpha)));
        // Release: the fence turns back while the part drifts down onto it.
        r.step = 3 + 3 * k;
        let rel = release(pf, m, j, x, alpha);
        let t0 = r.t;
        let land = t0 + tp.max(rel.drop / v);
        r.motion(
            t0,
            land,
            PartMotion::Drift {
                from: rel.center,
                theta: rel.theta,
                drop: rel.drop,
                v,
            },
        );
        // The reach analysis's model of the release (the planner's and
        // the replay's): clear of the returning fence, over the fence at
        // 0°, wholly between its ends through the catch.
        let fence = Fence::new(m, l);
        if let Some(miss) = lander.landing(&fence, j, x, alpha).miss {
            let at = match miss {
                Miss::Met { fence_deg } => t0 + (alpha - rad(fence_deg)).abs() / wp,
                _ => land,
            };
            r.ev(at, format!("stage {}: the part {miss}", k + 1));
            return r.done(Some(miss.failure()), None, at);
        }
        x = rel.center.x;
        r.ev(
            land,
            format!(
                "stage {}: released, contact at {:.3}°",
                k + 1,
                angle::deg360(rel.theta)
            ),
        );
        if pf.divergent_clearance(rel.theta) <= ANGLE_TOL {
            return r.done(Some(Failure::CatchOnDivergent), None, land);
        }
        let Some((nj, flush)) = r.catch(x, rel.theta, land) else {
            return r.done(Some(Failure::CatchOnDivergent), None, land);
        };
        j = nj;
        r.ev(
            flush,
            format!(
                "stage {}: edge flush at {:.3}°",
                k + 1,
                angle::deg360(pf.stable[j].angle)
            ),
        );
        let end = t0 + tp + s.catch_budget;
        if flush > end + 1e-9 {
            return r.done(
                Some(Failure::CatchTooLong),
                Some(angle::deg360(pf.stable[j].angle)),
                flush,
            );
        }
        rest(&mut r, j, x, flush, end);
        r.t = end;
    }
    r.step = 1 + 3 * prog.stages.len();
    let phi = prog.final_tilt.1 + draw(noise.tilt_sd);
    if let Err((f, at)) = r.tilt(prog.final_tilt.0, phi, j, x) {
        r.ev(at, format!("final tilt of {:.2}° is too steep", deg(phi)));
        return r.done(Some(f), None, at);
    }
    let table = (
        prog.final_tilt,
        &prog.final_return_limits[..],
        &prog.final_possible[..],
    );
    if let Some((f, at)) = r.tilt_return(prog, table, j, phi, "final tilt") {
        return r.done(Some(f), None, at);
    }
    let fin = pf.stable[j].angle;
    r.ev(
        r.t,
        format!(
            "final: {:.3}° at the {} stop",
            angle::deg360(fin),
            prog.final_tilt.0.stop().as_str()
        ),
    );
    let d = angle::wrap_period(fin - prog.final_angle, prog.period);
    let ok = d.min(prog.period - d) < 1e-6;
    let at = r.t;
    r.done(
        (!ok).then_some(Failure::WrongOrientation),
        Some(angle::deg360(fin)),
        at,
    )
}
