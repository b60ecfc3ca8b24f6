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
pub use band::{PushCase, SCAN_RATIO, band, shortest_fence, stable_band, top_k};
pub use picture::{
    LimitingPush, PushPicture, RegionMap, SpeedCurve, fit_aspect, limiting_push, push_picture,
    region_map,
};
pub use rig::{MIN_SAMPLES, Rig, SAMPLES_PER_DEG, curve, exit_angle, push_angles};

use crate::angle::rad;
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::stable_push::PushConfig;
use crate::mechanics::tilt::Stop;
use crate::part::Part;

/// One push of a plan: the stop the part is at, the push, and the
/// orientations (stable edge indices) it may be in.
#[derive(Debug, Clone, PartialEq)]
pub struct PushStage {
    /// The stop the tilt sends the part to.
    pub stop: Stop,
    /// Push angle, radians.
    pub push: f64,
    /// Possible orientations (indices into the push function's stable
    /// edges, every member of every possible class).
    pub possible: Vec<usize>,
}

impl PushStage {
    /// The push stages of a plan as replayed on a part (a fresh plan or a
    /// saved one): its commanded pushes, from the orientations the replay
    /// says are possible.
    pub fn of_trace(pf: &PushFunction, trace: &crate::plan::replay::Trace) -> Vec<PushStage> {
        trace
            .stages
            .iter()
            .map(|s| PushStage {
                stop: s.command.tilt.stop(),
                push: s.command.push,
                possible: crate::plan::members(pf, &s.before),
            })
            .collect()
    }

    /// The push stages of a plan.
    pub fn of_plan(pf: &PushFunction, plan: &crate::plan::Plan) -> Vec<PushStage> {
        plan.stages
            .iter()
            .map(|s| PushStage {
                stop: s.tilt.stop(),
                push: s.push,
                possible: crate::plan::members(pf, &s.before),
            })
            .collect()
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
    /// `V_stable` at the machine's speeds; `None` when it never does.
    pub leaves_at_deg: Option<f64>,
    /// Top belt speed for this orientation (length units / s): the top of
    /// its band of stable speeds ([`stable_band`]: the band holding the
    /// machine's speed if the push is stable there, else the highest);
    /// `None`: stable at any speed up to the search cap; `0`: at none.
    pub top_belt_speed: Option<f64>,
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
        Some(l) => format!(
            "the fence cannot hold the part even with the belt stopped: lengthen the fence to {:.1} {units}",
            (l * 10.0).ceil() / 10.0
        ),
        None => format!(
            "the fence cannot hold the part even with the belt stopped, on any fence up to {CAP_RADII} part radii"
        ),
    }
}

/// One push of a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageReport {
    /// 1-based stage number.
    pub stage: usize,
    /// Push, degrees.
    pub push_deg: f64,
    /// Stable at the machine's speeds for every possible orientation.
    pub stable: bool,
    /// The stage's top belt speed, of its band for every possible
    /// orientation (as for the plan).
    pub top_belt_speed: Option<f64>,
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
    /// The shortest fence that keeps every push stable at the machine's belt
    /// speed (`None`: none up to a thousand part radii).
    pub shortest_fence: Option<f64>,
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
    let cases: Vec<PushCase> = stages
        .iter()
        .flat_map(|st| {
            st.possible.iter().map(|&j| {
                PushCase::new(
                    PushConfig::new(part, pf, pf.stable[j].edge, st.stop),
                    st.push,
                )
            })
        })
        .collect();
    let b = stable_band(&cases, &rig, m.belt_speed / omega, None, cap);
    speeds(b, omega, cap)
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

/// One (push, orientation) case of [`analyze_on`]: its report, the fence
/// it needs at the machine's speed, and the case for the group searches.
type CaseResult = (CaseReport, Option<f64>, PushCase);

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
            fence_length: m.fence_len(part),
            stages: vec![],
            stable: true,
            top_belt_speed: None,
            least_belt_speed: 0.0,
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
    // One case: (report, the fence it needs at the machine's speed).
    let one = |&(i, j): &(usize, usize)| -> CaseResult {
        let st = &stages[i];
        let cfg = PushConfig::new(part, pf, pf.stable[j].edge, st.stop);
        let case = PushCase::new(cfg, st.push);
        let (band_k, at_machine) =
            stable_band_and_machine(std::slice::from_ref(&case), &rig, k_machine, None, k_cap);
        let leaves = if at_machine {
            None
        } else {
            exit_angle(&case.cfg, &rig, st.push, k_machine)
        };
        let (least, top) = speeds(band_k, omega, k_cap);
        let cfg = &case.cfg;
        // The part must fit on the fence: its width along it.
        let width = cfg.stop_x - cfg.hull.iter().map(|p| p.x).fold(f64::MAX, f64::min);
        let fence = shortest_fence(cfg, m.pivot, st.push, k_machine, width, CAP_RADII * r);
        let why = band_k.is_none().then(|| {
            let stopped = shortest_fence(cfg, m.pivot, st.push, 0.0, width, CAP_RADII * r);
            why_unstable(cfg, &rig, stopped, &part.units)
        });
        let report = CaseReport {
            orientation_deg: crate::angle::out_deg(pf.stable[j].angle),
            stable: j,
            leaves_at_deg: leaves.map(crate::angle::deg),
            top_belt_speed: top,
            least_belt_speed: least,
            band_k,
            why_unstable: why,
        };
        (report, fence, case)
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
    let shortest = results
        .iter()
        .try_fold(0.0f64, |acc, (_, f, _)| f.map(|f| acc.max(f)));
    let (reports, cases): (Vec<CaseReport>, Vec<PushCase>) =
        results.into_iter().map(|(r, _, c)| (r, c)).unzip();
    // A group's band lies under the least top of its members': scan from
    // there.
    let least_top = |bands: &mut dyn Iterator<Item = Option<[f64; 2]>>| {
        Some(bands.map(|b| b.map_or(0.0, |b| b[1])).fold(k_cap, f64::min))
    };
    let mut from = 0;
    let mut stage_bands = Vec::with_capacity(stages.len());
    let out: Vec<StageReport> = stages
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let n = st.possible.len();
            let rs = &reports[from..from + n];
            let b = stable_band(
                &cases[from..from + n],
                &rig,
                k_machine,
                least_top(&mut rs.iter().map(|r| r.band_k)),
                k_cap,
            );
            stage_bands.push(b);
            let (least, top) = speeds(b, omega, k_cap);
            from += n;
            StageReport {
                stage: i + 1,
                push_deg: crate::angle::out_deg_signed(st.push),
                stable: rs.iter().all(|c| c.leaves_at_deg.is_none()),
                top_belt_speed: top,
                least_belt_speed: least,
                cases: rs.to_vec(),
            }
        })
        .collect();
    let bound = least_top(&mut stage_bands.into_iter());
    let (least, top) = speeds(
        stable_band(&cases, &rig, k_machine, bound, k_cap),
        omega,
        k_cap,
    );
    Some(PlanStability {
        belt_speed: m.belt_speed,
        push_speed_deg: m.push_speed_deg,
        fence_length: rig.fence,
        stable: out.iter().all(|s| s.stable),
        top_belt_speed: top,
        least_belt_speed: least,
        stages: out,
        shortest_fence: shortest,
    })
}
