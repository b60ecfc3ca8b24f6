//! Stable pushes on the machine (the paper's Figures 9-10): the curve of
//! rotation centers a push traces in the part's frame, whether it stays in
//! `V_stable` ([`crate::mechanics::stable_push`]), the top belt speed that
//! keeps every push of a plan stable, and the shortest fence that does at
//! the machine's belt speed.
//!
//! Kinematics. Put the fence at angle `theta`, turning at `omega` (sign of
//! the push) about its instantaneous center `C`: the joint for a fixed
//! pivot, the point touching the pivot circle for a rolling one (fence
//! coordinate `r theta`). A point `x` of the part, fixed to the fence, moves
//! relative to the belt (which moves at `-v y` in the world) with velocity
//! `omega z x (x - C) + v y`, which is zero at `q = C - (v / omega) x_w`,
//! `x_w` the world's x axis. In the fence frame `x_w = (cos theta, -sin
//! theta)`, so `q = (r theta - (v / omega) cos theta, (v / omega) sin
//! theta)` — DOMAIN.md's rolling-pivot formula, and the joint shifted by
//! `v / omega` against the world's x for a fixed pivot. (DOMAIN.md writes
//! that shift as `-(v/omega) y_hat`; the velocity balance above, and a test
//! that differentiates the motion, say it is across the belt, along `x`.)
//!
//! The fence's middle is its origin and the pivot's place (the simulator's
//! convention); the stops are at `+-L/2`; the part's center sits
//! `L/2 - stop_x` from the middle.
//!
//! Searches. For one configuration and one fence angle the rotation center
//! moves out along a ray as `k = v / |omega|` grows, and in along the fence
//! as the fence grows. The plan's belt speeds are reported as a band of
//! `k` over which every push of the plan, in every orientation it may be
//! in, is in `V_stable` at every sampled fence angle: the band the machine
//! runs in when it is stable at its speed, else the highest band (its top
//! is then the largest stable speed). Its slowest speed is a stopped belt
//! except on short fences, where a stopped belt turns the part about a
//! joint under it. [`stable_band`] finds it: each angle is tested at the
//! band's ends so far and bisected only where that fails (a handful of
//! bisections in all), starting from the machine's speed or from a coarse
//! scan of `k` down from the top. That takes each ray to cross the
//! region's boundary once between the starting speed and the band's ends;
//! tests compare it with plain scans of `k`. The shortest fence is found
//! the same way over `L`.

pub mod band;
pub mod picture;
pub mod rig;

use serde::Serialize;

use band::stable_band_and_machine;
pub use band::{
    Motion, PushCase, SCAN_RATIO, band, shortest_fence, shortest_fence_of, stable_band, top_k,
};
pub use picture::{
    LimitingPush, PushPicture, RegionMap, SpeedCurve, fit_aspect, limiting_push, push_picture,
    region_map,
};
pub use rig::{MIN_SAMPLES, Rig, SAMPLES_PER_DEG, curve, exit_angle, push_angles};

use crate::angle::rad;
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::stable_push::PushConfig;
use crate::mechanics::tilt::{Stop, TiltDir};
use crate::part::Part;

/// One push of a plan: the stop the part is at, the push, and the
/// orientations (stable edge indices) it may be in.
#[derive(Debug, Clone, PartialEq)]
pub struct PushStage {
    /// The stop the tilt sends the part to.
    pub stop: Stop,
    /// Push angle, radians.
    pub push: f64,
    /// The fence's signed angle at the end of the tilt before the push
    /// (radians; CW, negative, for the right stop; 0 for no tilt): the
    /// fence returns from it to 0° with the part at the stop.
    pub tilt: f64,
    /// The plan's final tilt, after its last stage: no push (`push` is 0),
    /// only the fence's return holds the part.
    pub final_tilt: bool,
    /// Possible orientations (indices into the push function's stable
    /// edges, every member of every possible class).
    pub possible: Vec<usize>,
}

impl PushStage {
    /// The push stages of a plan as replayed on a part (a fresh plan or a
    /// saved one): its commanded pushes, from the orientations the replay
    /// says are possible, then its final tilt.
    pub fn of_trace(pf: &PushFunction, trace: &crate::plan::replay::Trace) -> Vec<PushStage> {
        let (dir, phi) = trace.final_tilt;
        trace
            .stages
            .iter()
            .map(|s| PushStage {
                stop: s.command.tilt.stop(),
                push: s.command.push,
                tilt: s.command.tilt.fence_angle(s.command.tilt_angle),
                final_tilt: false,
                possible: crate::plan::members(pf, &s.before),
            })
            .chain(std::iter::once(PushStage::final_of(
                dir,
                phi,
                crate::plan::members(pf, &trace.final_set),
            )))
            .collect()
    }

    /// The push stages of a plan, then its final tilt.
    pub fn of_plan(pf: &PushFunction, plan: &crate::plan::Plan) -> Vec<PushStage> {
        plan.stages
            .iter()
            .map(|s| PushStage {
                stop: s.tilt.stop(),
                push: s.push,
                tilt: s.tilt.fence_angle(s.tilt_angle),
                final_tilt: false,
                possible: crate::plan::members(pf, &s.before),
            })
            .chain(std::iter::once(PushStage::final_of(
                plan.final_tilt,
                plan.final_tilt_angle,
                crate::plan::members(pf, &[plan.final_stable]),
            )))
            .collect()
    }

    /// The final tilt `phi` in direction `dir` from orientations `possible`.
    pub fn final_of(dir: TiltDir, phi: f64, possible: Vec<usize>) -> PushStage {
        PushStage {
            stop: dir.stop(),
            push: 0.0,
            tilt: dir.fence_angle(phi),
            final_tilt: true,
            possible,
        }
    }
}

/// One orientation of one push.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseReport {
    /// Orientation (stable edge's angle), degrees.
    pub orientation_deg: f64,
    /// Index into the push function's stable edges.
    #[serde(skip)]
    pub stable: usize,
    /// Fence angle (degrees, magnitude) where the rotation center leaves
    /// `V_stable` during the push at the machine's speeds; `None` when it
    /// never does.
    pub leaves_at_deg: Option<f64>,
    /// The same for the fence's return from the tilt: the signed fence
    /// angle (degrees, between the tilt's and 0°) where the part leaves
    /// `V_stable` as the fence turns back at the tilt speed; `None` when
    /// it never does (or the stage has no tilt).
    pub return_leaves_at_deg: Option<f64>,
    /// Top belt speed for this orientation (length units / s): the top of
    /// its band of stable speeds over its push and its tilt's return
    /// ([`stable_band`]: the band holding the machine's speed if both are
    /// stable there, else the highest); `None`: stable at any speed up to
    /// the search cap; `0`: at none.
    pub top_belt_speed: Option<f64>,
    /// Which motion sets that top (`None`: the cap does).
    pub limited_by: Option<Motion>,
    /// The slowest belt speed of that band: `0` unless a slower belt makes
    /// the push unstable too (a short fence, whose pivot sits under the
    /// part).
    pub least_belt_speed: f64,
    /// That band in `k = v / |omega|` (`None`: no stable speed).
    #[serde(skip)]
    pub band_k: Option<[f64; 2]>,
    /// When no belt speed makes the push stable: why, in words, and the
    /// fence that would hold it with the belt stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why_unstable: Option<String>,
}

/// Why no belt speed makes a push stable on fence `rig`: it fails with the
/// belt stopped, when the fence turns the part about its own instantaneous
/// center (the joint, or the pivot circle's touching point) and the
/// contacts cannot hold the part for every pressure distribution; `fence`
/// is the shortest fence on which they can (`None` up to the cap).
pub fn why_unstable(cfg: &PushConfig, rig: &Rig, fence: Option<f64>, units: &str) -> String {
    if rig.fence < cfg.min_fence() {
        return format!(
            "the fence ({:.1} {units}) is shorter than the resting edge needs ({:.1} {units})",
            rig.fence,
            cfg.min_fence()
        );
    }
    match fence {
        Some(_) => format!(
            "the fence cannot hold the part even with the belt stopped: {}",
            fence_remedy(fence, units)
        ),
        None => format!(
            "the fence cannot hold the part even with the belt stopped, {}",
            fence_remedy(fence, units)
        ),
    }
}

/// What a longer fence does for a case no belt speed makes stable: the
/// fence `fence` that holds it with the belt stopped, or none up to the
/// cap.
fn fence_remedy(fence: Option<f64>, units: &str) -> String {
    match fence {
        Some(l) => format!(
            "lengthen the fence to {:.1} {units}",
            (l * 10.0).ceil() / 10.0
        ),
        None => format!("on any fence up to {CAP_RADII} part radii"),
    }
}

/// One push of a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageReport {
    /// 1-based stage number (the final tilt: one past the last stage).
    pub stage: usize,
    /// The plan's final tilt: no push, only the return from the tilt.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub final_tilt: bool,
    /// Push, degrees.
    pub push_deg: f64,
    /// The fence's signed angle at the end of the stage's tilt, degrees:
    /// the return starts there.
    pub tilt_deg: f64,
    /// The push and the tilt's return are stable at the machine's speeds
    /// for every possible orientation.
    pub stable: bool,
    /// The push alone is.
    pub push_stable: bool,
    /// The tilt's return alone is (at the tilt speed).
    pub return_stable: bool,
    /// The stage's top belt speed, of its band for every possible
    /// orientation, over the push and the return (as for the plan).
    pub top_belt_speed: Option<f64>,
    /// Which motion sets that top (`None`: the cap does).
    pub limited_by: Option<Motion>,
    /// The slowest belt speed of the stage's band.
    pub least_belt_speed: f64,
    /// Each possible orientation.
    pub cases: Vec<CaseReport>,
}

/// The stable-push analysis of a plan on a machine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanStability {
    /// The machine's belt speed.
    pub belt_speed: f64,
    /// The machine's push speed, degrees / s.
    pub push_speed_deg: f64,
    /// The machine's tilt speed, degrees / s: the fence's return from each
    /// tilt, with the part at the stop, is analysed at it.
    pub tilt_speed_deg: f64,
    /// The fence length analysed.
    pub fence_length: f64,
    /// Per stage.
    pub stages: Vec<StageReport>,
    /// Every push stable at the machine's speeds.
    pub stable: bool,
    /// The plan's top belt speed: the top of the band of speeds at which
    /// every push is stable in every orientation it may be in
    /// ([`stable_band`]: the band the machine runs in when it is stable,
    /// else the highest, whose top is the largest stable speed). `None`: no
    /// push limits it up to the cap; `0`: no speed is stable.
    pub top_belt_speed: Option<f64>,
    /// The slowest belt speed of that band (`0` but for short fences).
    pub least_belt_speed: f64,
    /// What sets the top: the first stage (1-based), orientation and
    /// motion whose limit it is (`None`: the cap).
    pub limited_by: Option<Binding>,
    /// The shortest fence that keeps every push and tilt return stable at
    /// the machine's belt speed (`None`: none up to a thousand part radii).
    pub shortest_fence: Option<f64>,
}

/// The (stage, orientation, motion) whose limit is a band's top.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Binding {
    /// 1-based stage number (one past the last stage: the final tilt).
    pub stage: usize,
    /// It is the final tilt's return.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub final_tilt: bool,
    /// Orientation (stable edge's angle), degrees.
    pub orientation_deg: f64,
    /// The push or the tilt's return.
    pub motion: Motion,
}

/// The motions that hold the part at its stop in one orientation of one
/// stage: the push, then the tilt's return when the stage tilts.
/// `ratio` is push speed / tilt speed (the return's `k` per the push's).
pub fn motions(cfg: PushConfig, st: &PushStage, ratio: f64) -> Vec<PushCase> {
    if st.final_tilt {
        return vec![PushCase::tilt_return(cfg, st.tilt, ratio)];
    }
    let ret = (st.tilt != 0.0).then(|| PushCase::tilt_return(cfg.clone(), st.tilt, ratio));
    std::iter::once(PushCase::new(cfg, st.push))
        .chain(ret)
        .collect()
}

/// Push speed / tilt speed on machine `m`: the `k` of a tilt's return per
/// the push's.
pub fn return_ratio(m: &Machine) -> f64 {
    m.push_speed_deg / m.tilt_speed_deg
}

/// The search caps: belt speeds up to this many part radii per radian of
/// push, fences up to this many part radii.
pub const CAP_RADII: f64 = 1000.0;

/// The plan's band of stable belt speeds alone (length units / s), as in
/// [`PlanStability`]: `(slowest, top)`, `top` `None` when no push limits
/// it up to the cap. One [`stable_band`] over every push and orientation.
pub fn belt_speed_band(
    part: &Part,
    pf: &PushFunction,
    stages: &[PushStage],
    m: &Machine,
) -> (f64, Option<f64>) {
    let rig = Rig::of(m, part);
    let omega = rad(m.push_speed_deg);
    let cap = CAP_RADII * part.max_radius();
    let ratio = return_ratio(m);
    let cases: Vec<PushCase> = stages
        .iter()
        .flat_map(|st| {
            st.possible.iter().flat_map(move |&j| {
                motions(
                    PushConfig::new(part, pf, pf.stable[j].edge, st.stop),
                    st,
                    ratio,
                )
            })
        })
        .collect();
    let b = stable_band(&cases, &rig, m.belt_speed / omega, None, cap);
    speeds(b, omega, cap)
}

/// A band in `k` in words: "from 12.8 to 36.5 mm/s", "up to 36.5 mm/s",
/// "from 12.8 mm/s up".
fn band_words(b: [f64; 2], omega: f64, cap: f64, units: &str) -> String {
    let (lo, hi) = (b[0] * omega, b[1] * omega);
    match (lo > 0.0, b[1] < cap) {
        (true, true) => format!("from {lo:.1} to {hi:.1} {units}/s"),
        (false, true) => format!("up to {hi:.1} {units}/s"),
        (true, false) => format!("only from {lo:.1} {units}/s up"),
        (false, false) => "at any speed".to_string(),
    }
}

/// A band in `k` as belt speeds `(slowest, top)`: `top` `None` at the cap,
/// `Some(0)` for no band.
fn speeds(b: Option<[f64; 2]>, omega: f64, cap: f64) -> (f64, Option<f64>) {
    match b {
        Some([lo, hi]) => (lo * omega, (hi < cap).then_some(hi * omega)),
        None => (0.0, Some(0.0)),
    }
}

/// The plan's top belt speed alone: [`belt_speed_band`]'s top.
pub fn top_belt_speed(
    part: &Part,
    pf: &PushFunction,
    stages: &[PushStage],
    m: &Machine,
) -> Option<f64> {
    belt_speed_band(part, pf, stages, m).1
}

/// Analyse every push of `stages` on machine `m`. The (push, orientation)
/// cases are independent and shared out over the machine's cores.
pub fn analyze(part: &Part, pf: &PushFunction, stages: &[PushStage], m: &Machine) -> PlanStability {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    analyze_on(part, pf, stages, m, cores)
}

/// One (push, orientation) case of [`analyze_on`]: its report, what the
/// shortest-fence search needs of it, and its motions for the group
/// searches.
type CaseResult = (CaseReport, CaseFence, Vec<PushCase>);

/// What the shortest-fence search needs of one case.
struct CaseFence {
    /// The part's width along the fence: it must fit on it.
    width: f64,
    /// Stable at the machine's speed (on the machine's fence).
    at_machine: bool,
}

/// [`analyze`] on at most `threads` threads (the dashboard's background
/// analysis takes one, leaving the rest to the screen).
pub fn analyze_on(
    part: &Part,
    pf: &PushFunction,
    stages: &[PushStage],
    m: &Machine,
    threads: usize,
) -> PlanStability {
    let never = crate::plan::control::Control::default();
    analyze_with(part, pf, stages, m, threads, &never).unwrap_or_else(|| {
        // Not cancelled, so never reached; an empty report rather than a panic.
        PlanStability {
            belt_speed: m.belt_speed,
            push_speed_deg: m.push_speed_deg,
            tilt_speed_deg: m.tilt_speed_deg,
            fence_length: m.fence_len(part),
            stages: vec![],
            stable: true,
            top_belt_speed: None,
            least_belt_speed: 0.0,
            limited_by: None,
            shortest_fence: None,
        }
    })
}

/// [`analyze_on`] that stops when `ctl` is cancelled (checked between the
/// (push, orientation) cases): `None` then.
pub fn analyze_with(
    part: &Part,
    pf: &PushFunction,
    stages: &[PushStage],
    m: &Machine,
    threads: usize,
    ctl: &crate::plan::control::Control,
) -> Option<PlanStability> {
    let rig = Rig::of(m, part);
    let omega = rad(m.push_speed_deg);
    let k_machine = m.belt_speed / omega;
    let r = part.max_radius();
    let k_cap = CAP_RADII * r;
    let jobs: Vec<(usize, usize)> = stages
        .iter()
        .enumerate()
        .flat_map(|(i, st)| st.possible.iter().map(move |&j| (i, j)))
        .collect();
    let ratio = return_ratio(m);
    // One case: its report, what the fence search needs, its motions.
    let one = |&(i, j): &(usize, usize)| -> CaseResult {
        let st = &stages[i];
        let cfg = PushConfig::new(part, pf, pf.stable[j].edge, st.stop);
        let cases = motions(cfg, st, ratio);
        let found = stable_band_and_machine(&cases, &rig, k_machine, None, k_cap);
        let exit = |which: Motion| {
            let c = cases.iter().find(|c| c.motion == which)?;
            if found.at_machine {
                None
            } else {
                c.exit(&rig, k_machine)
            }
        };
        let leaves = exit(Motion::Push).map(f64::abs);
        let return_leaves = exit(Motion::TiltReturn);
        let (least, top) = speeds(found.band, omega, k_cap);
        let cfg = &cases[0].cfg;
        // The part must fit on the fence: its width along it.
        let width = cfg.stop_x - cfg.hull.iter().map(|p| p.x).fold(f64::MAX, f64::min);
        let fence_at = |k: f64| {
            cases.iter().try_fold(0.0f64, |acc, c| {
                shortest_fence_of(c, m.pivot, k, width, CAP_RADII * r).map(|f| acc.max(f))
            })
        };
        let fence = CaseFence {
            width,
            at_machine: found.at_machine,
        };
        let why = found.band.is_none().then(|| {
            let stopped = fence_at(0.0);
            // Each motion alone may have speeds, just not the same ones.
            let alone: Vec<_> = cases
                .iter()
                .map(|c| stable_band(std::slice::from_ref(c), &rig, k_machine, None, k_cap))
                .collect();
            match alone[..] {
                [Some(p), Some(r)] => format!(
                    "the push holds the part at belt speeds {}, the tilt's return (at {}°/s) {}: no speed does both; {}",
                    band_words(p, omega, k_cap, &part.units),
                    m.tilt_speed_deg,
                    band_words(r, omega, k_cap, &part.units),
                    fence_remedy(stopped, &part.units)
                ),
                _ => why_unstable(cfg, &rig, stopped, &part.units),
            }
        });
        let report = CaseReport {
            orientation_deg: crate::angle::out_deg(pf.stable[j].angle),
            stable: j,
            leaves_at_deg: leaves.map(crate::angle::deg),
            return_leaves_at_deg: return_leaves.map(crate::angle::deg),
            top_belt_speed: top,
            limited_by: found.binding.map(|b| cases[b].motion),
            least_belt_speed: least,
            band_k: found.band,
            why_unstable: why,
        };
        (report, fence, cases)
    };
    let threads = threads.clamp(1, jobs.len().max(1));
    // Workers take the next case as they finish (cases differ a lot in
    // cost), then the results go back in order.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut done: Vec<(usize, CaseResult)> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                sc.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        if ctl.is_cancelled() {
                            break;
                        }
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(job) = jobs.get(i) else { break };
                        mine.push((i, one(job)));
                    }
                    mine
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    if ctl.is_cancelled() {
        return None;
    }
    done.sort_by_key(|d| d.0);
    let results: Vec<CaseResult> = done.into_iter().map(|d| d.1).collect();
    // The shortest fence at the machine's speed, the most any case needs:
    // case after case from the most demanding (the lowest top speed), so
    // that most cases only confirm the fence so far. A case stable at the
    // machine's speed is stable on every fence at least the machine's (a
    // longer fence is stabler), so it cannot raise a fence that long.
    let mut order: Vec<usize> = (0..results.len()).collect();
    let top_of = |i: usize| results[i].0.band_k.map_or(0.0, |b| b[1]);
    order.sort_by(|&a, &b| top_of(a).total_cmp(&top_of(b)).then(a.cmp(&b)));
    let mut shortest = Some(0.0f64);
    for &i in &order {
        let Some(best) = shortest else { break };
        let (_, f, cs) = &results[i];
        if f.at_machine && best >= rig.fence {
            continue;
        }
        shortest = cs.iter().try_fold(best, |acc, c| {
            shortest_fence_of(c, m.pivot, k_machine, f.width.max(acc), CAP_RADII * r)
        });
    }
    // Each motion's (stage, report) for naming what binds.
    let mut owner: Vec<(usize, usize)> = Vec::new();
    let mut reports: Vec<CaseReport> = Vec::with_capacity(results.len());
    let mut cases: Vec<PushCase> = Vec::new();
    for (n, (rep, _, cs)) in results.into_iter().enumerate() {
        owner.extend(std::iter::repeat_n((jobs[n].0, n), cs.len()));
        reports.push(rep);
        cases.extend(cs);
    }
    let binding = |b: Option<usize>, offset: usize| {
        b.map(|b| {
            let (stage, n) = owner[offset + b];
            Binding {
                stage: stage + 1,
                final_tilt: stages[stage].final_tilt,
                orientation_deg: reports[n].orientation_deg,
                motion: cases[offset + b].motion,
            }
        })
    };
    // A group's band lies under the least top of its members': scan from
    // there.
    let least_top = |bands: &mut dyn Iterator<Item = Option<[f64; 2]>>| {
        Some(bands.map(|b| b.map_or(0.0, |b| b[1])).fold(k_cap, f64::min))
    };
    let (mut from, mut from_case) = (0, 0);
    let mut stage_bands = Vec::with_capacity(stages.len());
    let mut stage_binds = Vec::with_capacity(stages.len());
    let out: Vec<StageReport> = stages
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let n = st.possible.len();
            let rs = &reports[from..from + n];
            let nc = owner[from_case..].iter().take_while(|o| o.0 == i).count();
            // A member without a band leaves the stage none.
            let bandless = rs.iter().find(|r| r.band_k.is_none());
            let found = match bandless {
                Some(_) => band::Found {
                    band: None,
                    at_machine: false,
                    binding: None,
                },
                None => stable_band_and_machine(
                    &cases[from_case..from_case + nc],
                    &rig,
                    k_machine,
                    least_top(&mut rs.iter().map(|r| r.band_k)),
                    k_cap,
                ),
            };
            stage_bands.push(found.band);
            let named = |r: &CaseReport| {
                Some(Binding {
                    stage: i + 1,
                    final_tilt: st.final_tilt,
                    orientation_deg: r.orientation_deg,
                    motion: r.limited_by?,
                })
            };
            // With the band at the bound its top is a member's own.
            let bind = bandless
                .and_then(named)
                .or_else(|| binding(found.binding, from_case))
                .or_else(|| {
                    let hi = found.band?[1];
                    named(rs.iter().find(|r| r.band_k.is_some_and(|b| b[1] == hi))?)
                });
            stage_binds.push(bind);
            let (least, top) = speeds(found.band, omega, k_cap);
            let push_stable = rs.iter().all(|c| c.leaves_at_deg.is_none());
            let return_stable = rs.iter().all(|c| c.return_leaves_at_deg.is_none());
            let rep = StageReport {
                stage: i + 1,
                final_tilt: st.final_tilt,
                push_deg: crate::angle::out_deg_signed(st.push),
                tilt_deg: crate::angle::out_deg_signed(st.tilt),
                stable: push_stable && return_stable,
                push_stable,
                return_stable,
                top_belt_speed: top,
                limited_by: bind.map(|b| b.motion),
                least_belt_speed: least,
                cases: rs.to_vec(),
            };
            from += n;
            from_case += nc;
            rep
        })
        .collect();
    let bound = least_top(&mut stage_bands.iter().copied());
    let bandless = stage_bands.iter().position(Option::is_none);
    let found = match bandless {
        Some(_) => band::Found {
            band: None,
            at_machine: false,
            binding: None,
        },
        None => stable_band_and_machine(&cases, &rig, k_machine, bound, k_cap),
    };
    let limited_by = bandless
        .and_then(|i| stage_binds[i])
        .or_else(|| binding(found.binding, 0))
        .or_else(|| {
            let hi = found.band?[1];
            let i = stage_bands
                .iter()
                .position(|b| b.is_some_and(|b| b[1] == hi))?;
            stage_binds[i]
        });
    let (least, top) = speeds(found.band, omega, k_cap);
    Some(PlanStability {
        belt_speed: m.belt_speed,
        push_speed_deg: m.push_speed_deg,
        tilt_speed_deg: m.tilt_speed_deg,
        fence_length: rig.fence,
        stable: out.iter().all(|s| s.stable),
        top_belt_speed: top,
        least_belt_speed: least,
        limited_by,
        stages: out,
        shortest_fence: shortest,
    })
}
