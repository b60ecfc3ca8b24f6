//! Planners: shortest sensorless plans of tilts, stable pushes and catches
//! (the paper's Section 4.2; DOMAIN.md, "A plan" and "The planner's rule").
//!
//! A plan is an initial catch, then stages of (tilt towards the stop the push
//! needs, stable push `alpha`, catch), then a final tilt. The state is the set
//! of stable orientations the part may be in, modulo the symmetry period.

pub mod backchain;
pub mod bfs;
pub mod check;
pub mod file;
pub mod options;
pub mod robust;
pub mod set;
pub mod tolerance;
pub mod uncertain;

use serde::Serialize;

use crate::angle::{self, ANGLE_TOL, deg, out_deg, out_deg_signed, rad, round_deg};
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, TiltDir, tilt_limit};
pub use options::{PlanOptions, Preset};
pub use set::ClassSet;

/// A range narrower than this (degrees) is flagged: the push must be precise.
pub const NARROW_RANGE_DEG: f64 = 10.0;
/// A tilt below this (degrees) is flagged: sliding may not finish (Section 5).
pub const SMALL_TILT_DEG: f64 = 10.0;
/// An edge whose center foot lies within this fraction of an end is flagged
/// as nearly unstable (Section 5: such edges let the part rotate in tilts).
pub const NEARLY_UNSTABLE_MARGIN: f64 = 0.1;

/// Which planner produced a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// Breadth-first search under the paper's rule.
    Bfs,
    /// Goldberg's backchaining over arcs (minimum range 0).
    Backchain,
    /// The most robust of the shortest plans under the rule.
    Robust,
}

/// A warning on a stage or on the final tilt.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// The equivalence range is narrow.
    NarrowRange { width_deg: f64 },
    /// The tilt is small: sliding to the stop may not finish.
    SmallTilt { tilt_deg: f64 },
    /// A possible resting edge is nearly unstable.
    NearlyUnstable { orientation_deg: f64, margin: f64 },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NarrowRange { width_deg } => {
                write!(
                    f,
                    "narrow push range ({width_deg:.2}°): the push must be precise"
                )
            }
            Warning::SmallTilt { tilt_deg } => {
                write!(
                    f,
                    "small tilt ({tilt_deg:.2}°): sliding to the stop may not finish"
                )
            }
            Warning::NearlyUnstable {
                orientation_deg,
                margin,
            } => write!(
                f,
                "nearly unstable edge at {orientation_deg:.2}° (center foot {:.0}% from an end)",
                margin * 100.0
            ),
        }
    }
}

/// One stage: tilt, stable push, catch.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Push angle, radians, CCW positive.
    pub push: f64,
    /// The equivalence range holding the push, radians (intersected with the
    /// allowed push range).
    pub range: (f64, f64),
    /// Tilt before the push (CW to the right stop before a CCW push).
    pub tilt: TiltDir,
    /// Tilt angle, radians: the smallest tilt limit over the possible edges,
    /// capped.
    pub tilt_angle: f64,
    /// Possible orientations before the stage (stable edge indices, one per
    /// symmetry class).
    pub before: Vec<usize>,
    /// Possible orientations after the catch.
    pub after: Vec<usize>,
    /// Smallest distance from any possible `s - alpha` to a divergent
    /// orientation, radians.
    pub clearance: f64,
    /// Smallest stability margin of the possible edges.
    pub margin: f64,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

impl Stage {
    /// Width of the equivalence range, radians.
    pub fn width(&self) -> f64 {
        self.range.1 - self.range.0
    }
}

/// A sensorless plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The options it was planned under.
    pub options: PlanOptions,
    /// Which planner made it.
    pub planner: Planner,
    /// The possible orientations after the initial catch (one per class).
    pub initial: Vec<usize>,
    /// The stages.
    pub stages: Vec<Stage>,
    /// The final orientation (stable edge index).
    pub final_stable: usize,
    /// The final tilt.
    pub final_tilt: TiltDir,
    /// The final tilt angle, radians.
    pub final_tilt_angle: f64,
    /// Warnings on the final tilt.
    pub final_warnings: Vec<Warning>,
    /// Remarks for the user (e.g. "already oriented up to symmetry").
    pub notes: Vec<String>,
    /// From the robust planner: how many shortest plans exist, and whether
    /// that count is exact.
    pub shortest_plans: Option<(f64, bool)>,
}

/// What the planner found.
// One per planning request, never stored in bulk: boxing the plan would
// only add noise at every use.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum PlanOutcome {
    /// A shortest plan.
    Plan(Plan),
    /// No plan exists under these options; the reason says what would work.
    NotOrientable {
        /// Why, in words a user can act on.
        reason: String,
    },
    /// The search hit its state bound before finding a plan.
    SearchLimit {
        /// States visited.
        states: usize,
        /// What to do about it.
        reason: String,
    },
}

/// The stable edges (all of them) in the classes of `classes`.
pub fn members(pf: &PushFunction, classes: &[usize]) -> Vec<usize> {
    let q = pf.classes();
    let mut v: Vec<usize> = classes
        .iter()
        .flat_map(|&c| (0..pf.period_k).map(move |t| c + t * q))
        .collect();
    v.sort_unstable();
    v
}

/// The allowed push range in radians.
pub fn allowed_range(opts: &PlanOptions) -> (f64, f64) {
    (rad(opts.push_range_deg[0]), rad(opts.push_range_deg[1]))
}

/// The equivalence ranges of a state (DOMAIN.md, "The planner's rule"): the
/// push angles at which some possible orientation `s` has `s - alpha` on a
/// divergent orientation cut the allowed range into open intervals; every
/// `alpha` inside one has the same effect. Returns all intervals, valid or
/// not, in increasing order.
pub fn equivalence_ranges(
    pf: &PushFunction,
    state: &[usize],
    allowed: (f64, f64),
) -> Vec<(f64, f64)> {
    let (lo, hi) = allowed;
    let mut cuts: Vec<f64> = Vec::with_capacity(state.len() * pf.divergent.len() + 2);
    cuts.push(lo);
    for &s in state {
        let sa = pf.stable[s].angle;
        for d in &pf.divergent {
            let c = angle::wrap_pi(sa - d.angle);
            if c > lo && c < hi {
                cuts.push(c);
            }
        }
    }
    cuts.push(hi);
    cuts.sort_by(f64::total_cmp);
    cuts.windows(2)
        .filter(|w| w[1] - w[0] > ANGLE_TOL)
        .map(|w| (w[0], w[1]))
        .collect()
}

/// The equivalence range of a state that holds `alpha` (a linear scan of
/// the cut points, no sort), or `(alpha, alpha)` if `alpha` is a cut point
/// or outside the allowed range.
pub fn range_containing(
    pf: &PushFunction,
    state: &[usize],
    alpha: f64,
    allowed: (f64, f64),
) -> (f64, f64) {
    let (mut lo, mut hi) = allowed;
    if !(alpha > lo && alpha < hi) {
        return (alpha, alpha);
    }
    for &s in state {
        let sa = pf.stable[s].angle;
        for d in &pf.divergent {
            let c = angle::wrap_pi(sa - d.angle);
            if (c - alpha).abs() <= ANGLE_TOL {
                return (alpha, alpha);
            }
            if c < alpha && c > lo {
                lo = c;
            } else if c > alpha && c < hi {
                hi = c;
            }
        }
    }
    (lo, hi)
}

/// The valid ranges of a state under the options, with their representative
/// push (the midpoint), widest first (ties: smaller |push| first).
pub fn actions(pf: &PushFunction, state: &[usize], opts: &PlanOptions) -> Vec<((f64, f64), f64)> {
    let min_w = rad(opts.min_range_deg);
    let mut v: Vec<((f64, f64), f64)> = equivalence_ranges(pf, state, allowed_range(opts))
        .into_iter()
        .filter(|(a, b)| b - a > 0.0 && b - a >= min_w - 1e-12)
        .map(|r| (r, 0.5 * (r.0 + r.1)))
        .collect();
    v.sort_by(|x, y| {
        let (wx, wy) = (x.0.1 - x.0.0, y.0.1 - y.0.0);
        wy.total_cmp(&wx).then(x.1.abs().total_cmp(&y.1.abs()))
    });
    v
}

/// The classes the part may be in after pushing by `alpha` and catching,
/// or `None` if some `s - alpha` is on a divergent orientation.
pub fn apply(pf: &PushFunction, state: &[usize], alpha: f64) -> Option<ClassSet> {
    let mut next = ClassSet::empty(pf.classes());
    for &s in state {
        let j = pf.push_index(pf.stable[s].angle - alpha)?;
        next.insert(pf.class_of(j));
    }
    Some(next)
}

/// The tilt direction a push needs: CW (to the right stop) before a CCW push
/// in `[0, 180)`, CCW (to the left stop) before a CW push (Section 4.2).
pub fn tilt_for_push(alpha: f64) -> TiltDir {
    if alpha >= 0.0 {
        TiltDir::Cw
    } else {
        TiltDir::Ccw
    }
}

/// Smallest tilt limit over `edges` (stable indices, all members) at `stop`,
/// capped.
pub fn stage_tilt(pf: &PushFunction, edges: &[usize], stop: Stop, cap: f64) -> f64 {
    edges
        .iter()
        .map(|&j| tilt_limit(pf, pf.stable[j].edge, stop))
        .fold(cap, f64::min)
}

fn edge_warnings(pf: &PushFunction, edges: &[usize], tilt_angle: f64) -> (f64, Vec<Warning>) {
    let mut w = Vec::new();
    let mut margin = f64::INFINITY;
    for &j in edges {
        let s = &pf.stable[j];
        margin = margin.min(s.margin());
        if s.margin() < NEARLY_UNSTABLE_MARGIN {
            w.push(Warning::NearlyUnstable {
                orientation_deg: out_deg(s.angle),
                margin: s.margin(),
            });
        }
    }
    if deg(tilt_angle) < SMALL_TILT_DEG {
        w.push(Warning::SmallTilt {
            tilt_deg: round_deg(deg(tilt_angle)),
        });
    }
    (margin, w)
}

/// Build the stage that pushes `state` by `alpha`, with its range, tilt,
/// robustness figures and warnings. `None` if `alpha` is a cut point.
pub fn build_stage(
    pf: &PushFunction,
    state: &[usize],
    alpha: f64,
    opts: &PlanOptions,
) -> Option<Stage> {
    let after = apply(pf, state, alpha)?.to_vec();
    let range = range_containing(pf, state, alpha, allowed_range(opts));
    let all = members(pf, state);
    let tilt = tilt_for_push(alpha);
    let tilt_angle = stage_tilt(pf, &all, tilt.stop(), rad(opts.tilt_cap_deg));
    let clearance = all
        .iter()
        .map(|&j| pf.divergent_clearance(pf.stable[j].angle - alpha))
        .fold(f64::INFINITY, f64::min);
    let (margin, mut warnings) = edge_warnings(pf, &all, tilt_angle);
    let width = range.1 - range.0;
    if deg(width) < NARROW_RANGE_DEG {
        warnings.insert(
            0,
            Warning::NarrowRange {
                width_deg: round_deg(deg(width)),
            },
        );
    }
    Some(Stage {
        push: alpha,
        range,
        tilt,
        tilt_angle,
        before: state.to_vec(),
        after,
        clearance,
        margin,
        warnings,
    })
}

/// Assemble a plan from its push angles: build each stage from the state the
/// previous one leaves, then the final tilt. `None` if the pushes do not
/// collapse the set or hit a cut point.
pub fn assemble(
    pf: &PushFunction,
    pushes: &[f64],
    opts: &PlanOptions,
    planner: Planner,
) -> Option<Plan> {
    let initial: Vec<usize> = (0..pf.classes()).collect();
    let mut state = initial.clone();
    let mut stages = Vec::with_capacity(pushes.len());
    for &a in pushes {
        let st = build_stage(pf, &state, a, opts)?;
        state = st.after.clone();
        stages.push(st);
    }
    if state.len() != 1 {
        return None;
    }
    let final_stable = state[0];
    let (final_tilt, final_tilt_angle) = final_tilt(pf, final_stable, rad(opts.tilt_cap_deg));
    let all = members(pf, &state);
    let (_, final_warnings) = edge_warnings(pf, &all, final_tilt_angle);
    let mut notes = Vec::new();
    if pf.classes() == 1 {
        notes.push(format!(
            "the push function has period {}°: the part is already oriented up to symmetry after the first catch",
            round_deg(deg(pf.period()))
        ));
    } else if pf.period_k > 1 {
        notes.push(format!(
            "the push function has period {}°: the part is oriented up to that symmetry",
            round_deg(deg(pf.period()))
        ));
    }
    Some(Plan {
        options: opts.clone(),
        planner,
        initial,
        stages,
        final_stable,
        final_tilt,
        final_tilt_angle,
        final_warnings,
        notes,
        shortest_plans: None,
    })
}

/// The final tilt for a final orientation: towards the stop whose tilt limit
/// (over the class's edges) is larger, CW on a tie.
pub fn final_tilt(pf: &PushFunction, final_stable: usize, cap: f64) -> (TiltDir, f64) {
    let all = members(pf, &[pf.class_of(final_stable)]);
    let right = stage_tilt(pf, &all, Stop::Right, cap);
    let left = stage_tilt(pf, &all, Stop::Left, cap);
    if left > right + 1e-12 {
        (TiltDir::Ccw, left)
    } else {
        (TiltDir::Cw, right)
    }
}

/// Plan with the planner the options call for: breadth-first search under
/// the paper's rule, explaining in words what would work when nothing does.
pub fn plan(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    match bfs::plan_bfs(pf, opts) {
        bfs::BfsResult::Found(p) => PlanOutcome::Plan(*p),
        bfs::BfsResult::Exhausted { states: _ } => PlanOutcome::NotOrientable {
            reason: explain_failure(pf, opts),
        },
        bfs::BfsResult::Limit { states } => PlanOutcome::SearchLimit {
            states,
            reason: format!(
                "search limit reached after {states} states without a plan; raise --max-states, or plan with --min-range 0 (backchaining, polynomial)"
            ),
        },
    }
}

/// The planner for interactive use and the CLI's default: backchaining
/// (polynomial, exact, the same shortest length) for minimum range 0; the
/// most robust shortest plan under the rule otherwise (falling back to the
/// breadth-first search if the robust search hits its state bound).
pub fn plan_auto(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    if opts.center_radius > 0.0 {
        return uncertain::plan_for_radius(pf, opts);
    }
    if opts.min_range_deg == 0.0 {
        return match backchain::plan_backchain(pf, opts) {
            Ok(p) => PlanOutcome::Plan(p),
            Err(_) => PlanOutcome::NotOrientable {
                reason: explain_failure(pf, opts),
            },
        };
    }
    plan_most_robust(pf, opts)
}

/// The most robust shortest plan as a [`PlanOutcome`].
pub fn plan_most_robust(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    match robust::plan_robust(pf, opts) {
        Ok(r) => {
            let mut p = r.plan;
            p.shortest_plans = Some((r.shortest_plans, r.count_exact));
            PlanOutcome::Plan(p)
        }
        Err(PlanOutcome::SearchLimit { .. }) => plan(pf, opts),
        Err(other) => other,
    }
}

/// Why no plan exists under `opts`, and what would work instead.
pub fn explain_failure(pf: &PushFunction, opts: &PlanOptions) -> String {
    let what = format!(
        "no plan with pushes in {} and {}° minimum range",
        opts.range_text(),
        round_deg(opts.min_range_deg)
    );
    let mut alternatives: Vec<(String, PlanOptions)> = Vec::new();
    let full = PlanOptions {
        push_range_deg: [-180.0, 180.0],
        ..opts.clone()
    };
    if opts.push_range_deg != [-180.0, 180.0] {
        alternatives.push(("with the full range (-180°, 180°)".into(), full.clone()));
    }
    if opts.min_range_deg > 0.0 {
        alternatives.push((
            format!("in {} with minimum range 0°", opts.range_text()),
            PlanOptions {
                min_range_deg: 0.0,
                ..opts.clone()
            },
        ));
    }
    for (label, alt) in &alternatives {
        if let Some(p) = backchain_or_bfs(pf, alt) {
            return format!("{what}; a {}-stage plan exists {label}", p.stages.len());
        }
    }
    if opts.push_range_deg != [-180.0, 180.0] || opts.min_range_deg > 0.0 {
        let both = PlanOptions {
            push_range_deg: [-180.0, 180.0],
            min_range_deg: 0.0,
            ..opts.clone()
        };
        if let Some(p) = backchain_or_bfs(pf, &both) {
            return format!(
                "{what}; a {}-stage plan exists with the full range (-180°, 180°) and minimum range 0° (its narrowest range is {:.3}°)",
                p.stages.len(),
                p.stages
                    .iter()
                    .map(|s| deg(s.width()))
                    .fold(f64::INFINITY, f64::min)
            );
        }
    }
    what
}

fn backchain_or_bfs(pf: &PushFunction, opts: &PlanOptions) -> Option<Plan> {
    if opts.min_range_deg == 0.0 {
        return backchain::plan_backchain(pf, opts).ok();
    }
    match bfs::plan_bfs(pf, opts) {
        bfs::BfsResult::Found(p) => Some(*p),
        _ => None,
    }
}

/// "1 stage", "2 stages".
pub fn stages_word(n: usize) -> String {
    if n == 1 {
        "1 stage".into()
    } else {
        format!("{n} stages")
    }
}

/// Degrees of a stage's before/after sets, for output.
pub fn degs(pf: &PushFunction, set: &[usize]) -> Vec<f64> {
    set.iter().map(|&j| out_deg(pf.stable[j].angle)).collect()
}

/// Signed degrees for output.
pub fn sdeg(a: f64) -> f64 {
    out_deg_signed(a)
}

/// Every valid action of a state with the set it leads to, in one sweep over
/// the push range (the breadth-first search's inner loop).
///
/// As `alpha` grows past a cut point `s - d`, the orientation `s - alpha`
/// falls below the divergent orientation `d` into the next basin clockwise,
/// so exactly one element's image moves to the previous stable edge. The
/// sweep starts from the image at the widest range's midpoint (computed with
/// [`apply`]) and walks the cut points outwards in both directions, so each
/// range costs `O(1)` plus copying the bitset, instead of `|S| log n`.
pub fn successors(
    pf: &PushFunction,
    state: &[usize],
    opts: &PlanOptions,
) -> Vec<((f64, f64), f64, ClassSet)> {
    Sweeper::new(pf, opts).successors(state)
}

/// Precomputed cut points per class for [`successors`].
pub struct Sweeper<'a> {
    pf: &'a PushFunction,
    lo: f64,
    hi: f64,
    min_w: f64,
    /// For each class, its cut points inside the allowed range, sorted.
    cuts: Vec<Vec<f64>>,
}

impl<'a> Sweeper<'a> {
    /// Precompute the cut points of every class.
    pub fn new(pf: &'a PushFunction, opts: &PlanOptions) -> Sweeper<'a> {
        let (lo, hi) = allowed_range(opts);
        let cuts = (0..pf.classes())
            .map(|c| {
                let sa = pf.stable[c].angle;
                let mut v: Vec<f64> = pf
                    .divergent
                    .iter()
                    .map(|d| angle::wrap_pi(sa - d.angle))
                    .filter(|&x| x > lo && x < hi)
                    .collect();
                v.sort_by(f64::total_cmp);
                v
            })
            .collect();
        Sweeper {
            pf,
            lo,
            hi,
            min_w: rad(opts.min_range_deg),
            cuts,
        }
    }

    /// The valid actions of `state` (class indices) with their ranges and
    /// successor sets, widest first (ties: smaller |push| first).
    pub fn successors(&self, state: &[usize]) -> Vec<((f64, f64), f64, ClassSet)> {
        let mut out = Vec::new();
        self.visit(state, |r, a, set| out.push((r, a, set.clone())));
        out.sort_by(|x, y| {
            let (wx, wy) = (x.0.1 - x.0.0, y.0.1 - y.0.0);
            wy.total_cmp(&wx).then(x.1.abs().total_cmp(&y.1.abs()))
        });
        out
    }

    /// Call `f(range, push, successor)` for every valid range of `state`,
    /// in sweep order, without allocating per range.
    pub fn visit(&self, state: &[usize], mut f: impl FnMut((f64, f64), f64, &ClassSet)) {
        let pf = self.pf;
        let (lo, hi, min_w) = (self.lo, self.hi, self.min_w);
        let m = pf.stable.len();
        let q = pf.classes();
        let mut ev: Vec<(f64, u32)> = Vec::with_capacity(state.len() * pf.divergent.len());
        for (i, &s) in state.iter().enumerate() {
            ev.extend(self.cuts[s].iter().map(|&c| (c, i as u32)));
        }
        ev.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        // Boundaries of the ranges: lo, distinct event angles, hi. Range k
        // lies between bounds[k] and bounds[k + 1]; the events at bounds[k]
        // are ev[group_start[k]..group_start[k + 1]].
        let mut bounds: Vec<f64> = Vec::with_capacity(ev.len() + 2);
        let mut group_start: Vec<usize> = Vec::with_capacity(ev.len() + 2);
        bounds.push(lo);
        group_start.push(0);
        for (k, &(c, _)) in ev.iter().enumerate() {
            if c - bounds.last().copied().unwrap_or(lo) > ANGLE_TOL {
                bounds.push(c);
                group_start.push(k);
            }
        }
        group_start.push(ev.len());
        bounds.push(hi);
        let nr = bounds.len() - 1;
        let valid = |k: usize| {
            let w = bounds[k + 1] - bounds[k];
            w > ANGLE_TOL && w >= min_w - 1e-12
        };
        let Some(start) = (0..nr)
            .filter(|&k| valid(k))
            .max_by(|&a, &b| (bounds[a + 1] - bounds[a]).total_cmp(&(bounds[b + 1] - bounds[b])))
        else {
            return;
        };
        let mid = 0.5 * (bounds[start] + bounds[start + 1]);
        // Image (stable index) of each element at the start range.
        let mut img: Vec<usize> = Vec::with_capacity(state.len());
        for &s in state {
            match pf.push_index(pf.stable[s].angle - mid) {
                Some(j) => img.push(j),
                None => return,
            }
        }
        let mut count = vec![0u32; q];
        let mut set = ClassSet::empty(q);
        for &j in &img {
            let c = pf.class_of(j);
            count[c] += 1;
            set.insert(c);
        }
        let mut record = |k: usize, set: &ClassSet| {
            if valid(k) {
                let r = (bounds[k], bounds[k + 1]);
                f(r, 0.5 * (r.0 + r.1), set);
            }
        };
        let mv = |i: u32, up: bool, img: &mut [usize], count: &mut [u32], set: &mut ClassSet| {
            let i = i as usize;
            let old = img[i];
            let new = if up { (old + 1) % m } else { (old + m - 1) % m };
            img[i] = new;
            let (co, cn) = (pf.class_of(old), pf.class_of(new));
            count[co] -= 1;
            if count[co] == 0 {
                set.remove(co);
            }
            count[cn] += 1;
            set.insert(cn);
        };
        record(start, &set);
        // Forwards: crossing the events at bounds[k] moves elements clockwise.
        {
            let (mut img, mut count, mut set) = (img.clone(), count.clone(), set.clone());
            for k in start + 1..nr {
                for &(_, i) in &ev[group_start[k]..group_start[k + 1]] {
                    mv(i, false, &mut img, &mut count, &mut set);
                }
                record(k, &set);
            }
        }
        // Backwards: un-crossing the events at bounds[k + 1] moves them back.
        for k in (0..start).rev() {
            for &(_, i) in &ev[group_start[k + 1]..group_start[k + 2]] {
                mv(i, true, &mut img, &mut count, &mut set);
            }
            record(k, &set);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;
    use crate::part::samples::jittered_ngon;

    #[test]
    fn sweep_matches_apply() {
        for seed in 0..40 {
            let v = jittered_ngon(5 + seed as usize % 9, 40.0, 0.6, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            for preset in Preset::ALL {
                for min in [0.0, 5.0] {
                    let opts = PlanOptions {
                        min_range_deg: min,
                        ..PlanOptions::with_preset(preset)
                    };
                    let q = pf.classes();
                    // The full set and a few subsets.
                    for mask in [u64::MAX, 0b1011, 0b110, 0b10101] {
                        let state: Vec<usize> = (0..q).filter(|i| mask & (1 << i) != 0).collect();
                        if state.is_empty() {
                            continue;
                        }
                        let a = actions(&pf, &state, &opts);
                        let s = successors(&pf, &state, &opts);
                        assert_eq!(a.len(), s.len());
                        for (r, alpha, set) in &s {
                            assert_eq!(
                                apply(&pf, &state, *alpha).as_ref(),
                                Some(set),
                                "seed {seed} {r:?}"
                            );
                            assert!(a.iter().any(|(r2, a2)| r2 == r && a2 == alpha));
                        }
                    }
                }
            }
        }
    }
}
