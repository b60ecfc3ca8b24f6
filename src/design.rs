//! Designing the machine (the paper's closing question of its stable-push
//! section): over the machine's free parameters, the designs whose every
//! push and tilt return is stable for every pressure distribution (the
//! strict analysis, [`crate::stability`]) at the fastest belt that allows,
//! and the Pareto front of throughput (parts per minute, from the cycle
//! time) against fence length (the machine's size).
//!
//! A design is a fence length, a pivot and a push speed; the tilt speed and
//! the planner's options are given. Its belt speed is found, not chosen:
//! the plan depends on the belt (the reach check follows the released part
//! as it drifts), and the belt's top speed on the plan, so each part is
//! planned at a belt speed, analysed, and planned again at the new top until
//! the two agree ([`evaluate`]). Several parts share one machine: the belt
//! is the least of their top speeds, and each part keeps its own plan; the
//! design's throughput is its slowest part's.

use serde::Serialize;

use crate::machine::{Machine, Pivot};
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::plan::program::FenceProgram;
use crate::plan::replay::replay_plan;
use crate::plan::run::{Which, run};
use crate::plan::{Plan, PlanOptions, PlanOutcome};
use crate::stability::{Binding, CAP_RADII, PushStage, analyze_on, belt_speed_band};

/// Rounds of planning and analysing a design's belt speed (each round
/// starts from the last round's top speed).
const ROUNDS: usize = 5;

/// Relative agreement of the belt speed between rounds that ends them.
const AGREE: f64 = 1e-3;

/// The parameters one design fixes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Params {
    /// Fence length, mm.
    pub fence_length: f64,
    /// The pivot.
    pub pivot: Pivot,
    /// Push speed, °/s.
    pub push_speed_deg: f64,
    /// The largest tilt the plans may use, degrees (the planner's tilt
    /// cap).
    pub tilt_cap_deg: f64,
}

/// The belt a design may run: its cap, and the margin it keeps below the
/// top speed every push and return is stable at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Belt {
    /// The fastest belt considered, mm/s.
    pub max: f64,
    /// The fraction of the top speed given up (0: run at the top; 0.1:
    /// 10% below it).
    pub margin: f64,
}

impl Belt {
    /// Capped at `max` mm/s, with no margin.
    pub fn capped(max: f64) -> Self {
        Belt { max, margin: 0.0 }
    }
}

/// One part on a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartOnDesign {
    /// The part's name.
    pub name: String,
    /// Stages of its plan on this machine.
    pub stages: usize,
    /// Its own top belt speed with this plan (mm/s; `None`: unlimited up to
    /// the cap).
    pub top_belt_speed: Option<f64>,
    /// Its cycle time at the design's belt speed, s.
    pub cycle_s: f64,
    /// Parts per minute.
    pub parts_per_minute: f64,
    /// After [`verify`]: the kinematic trials run and how many ended in
    /// the plan's orientation (every push and return checked strictly).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trials: Option<[usize; 2]>,
    /// Its plan.
    #[serde(skip)]
    pub plan: Plan,
}

/// A design that feeds every part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// What it fixes.
    pub params: Params,
    /// The machine, with its belt speed (the top speed less the margin).
    pub machine: Machine,
    /// The fastest belt that feeds the parts on this design, mm/s (the
    /// machine's belt is this less the margin).
    pub top_belt_speed: f64,
    /// Each part.
    pub parts: Vec<PartOnDesign>,
    /// The slowest part's parts per minute.
    pub parts_per_minute: f64,
    /// What kind of limit the belt is at.
    pub limit: Limit,
    /// When a push or return limits it: the part (index) and its stage,
    /// orientation and motion (`None`: the belt cap, or the reach).
    pub limited_by: Option<(usize, Binding)>,
    /// After [`fence_ceiling`]: the top belt speed of the binding part's
    /// plan on a fence of [`CAP_RADII`] part radii, mm/s (what any longer
    /// fence could give this plan; `None`: not computed, or unlimited).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub belt_on_longest_fence: Option<f64>,
}

/// Why a design feeds no part set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rejected {
    /// What it fixes.
    pub params: Params,
    /// Why, in words.
    pub reason: String,
}

/// What one round found at one belt speed: each part's plan and its own
/// top speed, the least top and what sets it, whether every plan is stable
/// at that speed.
struct Round {
    plans: Vec<(Plan, Option<f64>)>,
    top: f64,
    limited_by: Option<(usize, Binding)>,
    /// When no speed serves the binding case: why, from its report.
    why: Option<String>,
    stable: bool,
}

/// Plan and analyse every part at belt speed `v`; `Err` names the part no
/// plan this machine can execute orients, and why.
fn round(
    parts: &[(Part, PushFunction)],
    (base, which): (&PlanOptions, Which),
    m: &Machine,
    belt_max: f64,
) -> Result<Round, (usize, String)> {
    let mut r = Round {
        plans: Vec::with_capacity(parts.len()),
        top: belt_max,
        limited_by: None,
        why: None,
        stable: true,
    };
    for (i, (part, pf)) in parts.iter().enumerate() {
        let opts = PlanOptions {
            machine: m.clone(),
            ..base.clone()
        };
        let plan = match run(pf, &opts, which) {
            Ok(PlanOutcome::Plan(p)) => p,
            Ok(PlanOutcome::NotOrientable { reason }) => {
                return Err((i, format!("not orientable: {reason}")));
            }
            Ok(PlanOutcome::SearchLimit { reason, .. }) => return Err((i, reason)),
            Err(e) => return Err((i, e)),
        };
        let st = analyze_on(part, pf, &PushStage::of_plan(pf, &plan), m, 1);
        r.stable &= st.stable;
        let own = st.top_belt_speed.unwrap_or(f64::INFINITY);
        if own < r.top {
            r.top = own;
            r.limited_by = st.limited_by.map(|b| (i, b));
            r.why = st.limited_by.and_then(|b| {
                st.stages
                    .get(b.stage - 1)?
                    .cases
                    .iter()
                    .find(|c| c.orientation_deg == b.orientation_deg)?
                    .why_unstable
                    .clone()
            });
        }
        r.plans.push((plan, st.top_belt_speed));
    }
    Ok(r)
}

/// The slowest belt a design starts from, per mm/s of `belt_max`.
const START: f64 = 1e-2;

/// Bisections of the belt speed between a round that works and one whose
/// plans the machine cannot execute.
const BISECTIONS: usize = 10;

/// Evaluate one design for `parts` (each with its push function) under
/// `base` (the planner's options and the machine's other speeds) with
/// planner `which`, its belt capped at `belt.max` and run `belt.margin`
/// below its top: the fastest belt speed at which every part has a
/// plan this machine can execute that is stable there, the plans, the
/// cycle times; or why there is none.
///
/// From a slow belt, each round plans every part and moves the belt to the
/// least top speed of the plans; when a faster belt leaves some part
/// without a plan the machine can execute (the released part drifts
/// farther while the fence turns back), the belt is bisected between the
/// last speed that worked and that one.
pub fn evaluate(
    parts: &[(Part, PushFunction)],
    (base, which): (&PlanOptions, Which),
    params: Params,
    belt: Belt,
) -> Result<Design, Rejected> {
    let belt_max = belt.max;
    let base = (
        &PlanOptions {
            tilt_cap_deg: params.tilt_cap_deg,
            ..base.clone()
        },
        which,
    );
    let reject = |reason: String| Rejected { params, reason };
    let machine_at = |v: f64| Machine {
        belt_speed: v,
        fence_length: params.fence_length,
        pivot: params.pivot,
        push_speed_deg: params.push_speed_deg,
        ..base.0.machine.clone()
    };
    let named = |i: usize, why: &str| format!("{}: {why}", parts[i].0.name);
    let mut v = START * belt_max;
    let mut good = match round(parts, base, &machine_at(v), belt_max) {
        Ok(r) => r,
        Err((i, why)) => return Err(reject(named(i, &why))),
    };
    // (Unstable at the slow start but with a top: a short fence whose
    // band lies above it; the rounds move up to the band.)
    if good.top <= 0.0 {
        let what = good.limited_by.map_or(String::new(), |(_, b)| {
            format!(
                " (stage {}, from {:.1}°, its {})",
                b.stage,
                b.orientation_deg,
                b.motion.as_str()
            )
        });
        let i = good.limited_by.map_or(0, |l| l.0);
        let why = good.why.map_or(String::new(), |w| format!(": {w}"));
        return Err(reject(named(
            i,
            &format!("no belt speed makes every push stable{what}{why}"),
        )));
    }
    // The design at the top speed `v` found, less the margin: its plans
    // are planned again at the slower belt (they may differ), and must be
    // stable there too.
    let done = |v: f64, at_top: Round, limit: Limit| -> Result<Design, Rejected> {
        if belt.margin <= 0.0 {
            return Ok(finish(parts, params, (machine_at(v), v), at_top, limit));
        }
        let slow = v * (1.0 - belt.margin);
        match round(parts, base, &machine_at(slow), belt_max) {
            Ok(r) if r.stable => Ok(finish(parts, params, (machine_at(slow), v), r, limit)),
            Ok(r) => Err(reject(format!(
                "{:.0}% below its top belt speed ({v:.2} mm/s) some push or return is not stable{}: a smaller --margin",
                100.0 * belt.margin,
                r.limited_by.map_or(String::new(), |(i, b)| format!(
                    " ({}, stage {}, from {:.1}°, its {})",
                    parts[i].0.name,
                    b.stage,
                    b.orientation_deg,
                    b.motion.as_str()
                ))
            ))),
            Err((i, why)) => Err(reject(named(
                i,
                &format!(
                    "{:.0}% below the top belt speed ({v:.2} mm/s): {why}",
                    100.0 * belt.margin
                ),
            ))),
        }
    };
    let unsettled = || {
        reject(format!(
            "no belt speed found at which every plan is stable (the plans change with the belt) in {ROUNDS} rounds"
        ))
    };
    for _ in 0..ROUNDS {
        let next = good.top.min(belt_max);
        if good.stable && (next - v).abs() <= AGREE * v.max(next) {
            return done(v, good, Limit::Push);
        }
        match round(parts, base, &machine_at(next), belt_max) {
            Ok(r) if r.stable => {
                v = next;
                good = r;
            }
            // No speed known to work yet to bisect from.
            _ if !good.stable => return Err(unsettled()),
            // Faster, some plan the machine can execute is not stable, or
            // there is none: the fastest speed that works lies between.
            _ => {
                let (mut lo, mut hi) = (v, next);
                for _ in 0..BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    match round(parts, base, &machine_at(mid), belt_max) {
                        Ok(r) if r.stable => {
                            lo = mid;
                            good = r;
                        }
                        _ => hi = mid,
                    }
                }
                return done(lo, good, Limit::Reach);
            }
        }
    }
    if good.stable {
        done(v, good, Limit::Push)
    } else {
        Err(unsettled())
    }
}

/// What limits a design's belt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// A push or tilt return's top speed (or the belt cap).
    Push,
    /// A faster belt leaves a part without a plan this machine can execute
    /// stably (its release lands it off the fence, or the plan it gets is
    /// not stable there).
    Reach,
}

/// A design's figures once its belt speed has settled.
fn finish(
    parts: &[(Part, PushFunction)],
    params: Params,
    (m, top): (Machine, f64),
    round: Round,
    limit: Limit,
) -> Design {
    let limited_by = match limit {
        Limit::Push => round.limited_by,
        Limit::Reach => None,
    };
    let on: Vec<PartOnDesign> = parts
        .iter()
        .zip(round.plans)
        .map(|((part, pf), (plan, top))| {
            let cycle = FenceProgram::new(&replay_plan(pf, &plan), part, pf, &m).total();
            PartOnDesign {
                name: part.name.clone(),
                stages: plan.stages.len(),
                top_belt_speed: top,
                cycle_s: cycle,
                parts_per_minute: 60.0 / cycle,
                trials: None,
                plan,
            }
        })
        .collect();
    let ppm = on
        .iter()
        .map(|p| p.parts_per_minute)
        .fold(f64::INFINITY, f64::min);
    Design {
        params,
        machine: m,
        top_belt_speed: top,
        parts: on,
        parts_per_minute: ppm,
        limit,
        limited_by,
        belt_on_longest_fence: None,
    }
}

/// The designs no other beats on both counts: as short a fence and as many
/// parts per minute, one of them strictly. Sorted by fence length.
pub fn pareto_front(designs: &[Design]) -> Vec<Design> {
    let beats = |a: &Design, b: &Design| {
        a.params.fence_length <= b.params.fence_length
            && a.parts_per_minute >= b.parts_per_minute
            && (a.params.fence_length < b.params.fence_length
                || a.parts_per_minute > b.parts_per_minute)
    };
    let mut front: Vec<Design> = designs
        .iter()
        .filter(|d| !designs.iter().any(|o| beats(o, d)))
        .cloned()
        .collect();
    front.sort_by(|a, b| {
        a.params
            .fence_length
            .total_cmp(&b.params.fence_length)
            .then(b.parts_per_minute.total_cmp(&a.parts_per_minute))
    });
    // Equal designs (the same figures) once.
    front.dedup_by(|a, b| {
        a.params.fence_length == b.params.fence_length && a.parts_per_minute == b.parts_per_minute
    });
    front
}

/// The design of `front` with the most parts per minute (the one `design
/// --out`, `export --design` and the dashboard's `u` take by default).
pub fn fastest(front: &[Design]) -> Option<&Design> {
    front
        .iter()
        .max_by(|a, b| a.parts_per_minute.total_cmp(&b.parts_per_minute))
}

/// The grid of designs to search: `fences` fence lengths from `fence_min`
/// to `fence_max` in geometric steps, a fixed joint and rolling pivots of
/// the given radii, push speeds `push_speeds` and tilt caps `tilt_caps`.
pub fn grid(
    (fence_min, fence_max, fences): (f64, f64, usize),
    pivots: &[Pivot],
    push_speeds: &[f64],
    tilt_caps: &[f64],
) -> Vec<Params> {
    let n = fences.max(1);
    let ratio = if n > 1 {
        (fence_max / fence_min).powf(1.0 / (n - 1) as f64)
    } else {
        1.0
    };
    let mut out = Vec::new();
    for i in 0..n {
        let fence_length = if n > 1 {
            fence_min * ratio.powi(i as i32)
        } else {
            fence_max
        };
        for &pivot in pivots {
            for &push_speed_deg in push_speeds {
                for &tilt_cap_deg in tilt_caps {
                    out.push(Params {
                        fence_length,
                        pivot,
                        push_speed_deg,
                        tilt_cap_deg,
                    });
                }
            }
        }
    }
    out
}

/// The pivots [`standard_grid`] tries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PivotSet {
    /// A fixed joint at the fence's middle.
    Fixed,
    /// Rolling pivots of a quarter and half the largest part radius.
    Rolling,
    /// Both.
    Both,
}

/// The default longest fence, in part radii.
pub const FENCE_MAX_RADII: f64 = 16.0;
/// The shortest fence searched, in part radii.
pub const FENCE_MIN_RADII: f64 = 2.5;
/// The default fastest belt, mm/s.
pub const BELT_MAX: f64 = 200.0;
/// The default number of fence lengths.
pub const FENCES: usize = 6;
/// The default fastest push, °/s.
pub const PUSH_SPEED_MAX: f64 = 60.0;
/// The default tilt caps tried, degrees (the paper's 45° among them): a
/// steeper tilt slides the part to the stop sooner, but its hold and its
/// return ask more of the fence.
pub const TILT_CAPS: [f64; 3] = [30.0, 45.0, 60.0];

/// The tilt caps a search tries when none are asked for: the planner's cap
/// alone when it is not the default (the user chose it), else
/// [`TILT_CAPS`].
pub fn default_tilt_caps(planner_cap: f64) -> Vec<f64> {
    if planner_cap == crate::plan::options::DEFAULT_TILT_CAP_DEG {
        TILT_CAPS.to_vec()
    } else {
        vec![planner_cap]
    }
}

/// The grid `design` and the dashboard's design view search for parts of
/// largest radius `r`: `fences` fence lengths from [`FENCE_MIN_RADII`] radii
/// to `fence_max`, the pivots of `pivots`, pushes of `push_max` and half of
/// it, and the tilt caps `tilt_caps`.
pub fn standard_grid(
    r: f64,
    (fence_max, fences): (f64, usize),
    pivots: PivotSet,
    push_max: f64,
    tilt_caps: &[f64],
) -> Vec<Params> {
    let rolling = [0.25 * r, 0.5 * r].map(|radius| Pivot::Rolling { radius });
    let pivots: Vec<Pivot> = match pivots {
        PivotSet::Fixed => vec![Pivot::Fixed],
        PivotSet::Rolling => rolling.to_vec(),
        PivotSet::Both => std::iter::once(Pivot::Fixed).chain(rolling).collect(),
    };
    grid(
        (FENCE_MIN_RADII * r, fence_max, fences),
        &pivots,
        &[push_max / 2.0, push_max],
        tilt_caps,
    )
}

/// Evaluate every design of `grid` on `threads` threads: the designs that
/// feed the parts and the ones rejected, each in the grid's order.
pub fn search(
    parts: &[(Part, PushFunction)],
    base: (&PlanOptions, Which),
    grid: &[Params],
    belt: Belt,
    threads: usize,
) -> (Vec<Design>, Vec<Rejected>) {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut done: Vec<(usize, Result<Design, Rejected>)> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..threads.clamp(1, grid.len().max(1)))
            .map(|_| {
                sc.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        // (The dashboard's design view can be left.)
                        if crate::plan::control::cancelled() {
                            break;
                        }
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&p) = grid.get(i) else { break };
                        mine.push((i, evaluate(parts, base, p, belt)));
                    }
                    mine
                })
            })
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    done.sort_by_key(|d| d.0);
    let mut ok = Vec::new();
    let mut bad = Vec::new();
    for (_, r) in done {
        match r {
            Ok(d) => ok.push(d),
            Err(r) => bad.push(r),
        }
    }
    (ok, bad)
}

/// Check each part's plan on design `d` as `check` does (the replay ends in
/// one orientation) and run `n` kinematic trials of it from random starts
/// with every push and tilt return checked strictly (a push that leaves
/// `V_stable` fails the trial): fills each part's
/// [`PartOnDesign::trials`]. `false` when some plan does not replay to one
/// orientation.
pub fn verify(parts: &[(Part, PushFunction)], d: &mut Design, n: usize, seed: u64) -> bool {
    let mut valid = true;
    for ((part, pf), on) in parts.iter().zip(d.parts.iter_mut()) {
        let trace = replay_plan(pf, &on.plan);
        valid &= matches!(trace.verdict, crate::plan::replay::Verdict::Valid);
        let mut prog = crate::sim::Program::of_plan(part, pf, &on.plan, &d.machine);
        prog.check_pushes(part, pf, &d.machine, true);
        let rep = crate::sim::trials::trials(
            part,
            pf,
            &prog,
            &d.machine,
            crate::sim::trials::Noise::default(),
            n,
            seed,
        );
        on.trials = Some([n, rep.successes]);
    }
    valid
}

/// Why a longer fence stops helping, from the designs found: among those
/// with `best`'s pivot, push speed and tilt cap, the longest fence beyond `best`'s,
/// when every one of them feeds fewer parts a minute. `(that design, its
/// belt is faster than best's)`.
pub fn longer_fence_costs<'a>(all: &'a [Design], best: &Design) -> Option<(&'a Design, bool)> {
    let same = |d: &&Design| {
        d.params.pivot == best.params.pivot
            && d.params.push_speed_deg == best.params.push_speed_deg
            && d.params.tilt_cap_deg == best.params.tilt_cap_deg
            && d.params.fence_length > best.params.fence_length
    };
    let longer: Vec<&Design> = all.iter().filter(same).collect();
    if longer.is_empty()
        || longer
            .iter()
            .any(|d| d.parts_per_minute >= best.parts_per_minute)
    {
        return None;
    }
    let longest = longer
        .into_iter()
        .max_by(|a, b| a.params.fence_length.total_cmp(&b.params.fence_length))?;
    Some((
        longest,
        longest.machine.belt_speed > best.machine.belt_speed,
    ))
}

/// What a longer fence could give design `d`, whose belt a push or tilt
/// return limits: the binding part's plan, the same pushes, analysed on a
/// fence of [`CAP_RADII`] part radii (fills
/// [`Design::belt_on_longest_fence`]). On a steep push the rotation center
/// rises `v / omega * sin(theta)` above the fence, whatever its length,
/// and `V_stable` above the fence is a band of bounded height: the belt
/// drags the part down the fence, and the top speed tends to a ceiling
/// that only a slower belt (or a faster push) respects.
pub fn fence_ceiling(parts: &[(Part, PushFunction)], d: &mut Design) {
    let Some((i, _)) = d.limited_by else { return };
    let Some(((part, pf), on)) = parts.get(i).zip(d.parts.get(i)) else {
        return;
    };
    let m = Machine {
        fence_length: CAP_RADII * part.max_radius(),
        ..d.machine.clone()
    };
    d.belt_on_longest_fence = belt_speed_band(part, pf, &PushStage::of_plan(pf, &on.plan), &m).1;
}
