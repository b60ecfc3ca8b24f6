//! The paper's rule (DOMAIN.md, "The planner's rule"): equivalence ranges
//! of a state, the effect of a push, the tilt a stage needs, and building
//! stages and plans from push angles.

use super::{
    ClassSet, NARROW_RANGE_DEG, NEARLY_UNSTABLE_MARGIN, Plan, PlanOptions, Planner, SMALL_TILT_DEG,
    Stage, Warning,
};
use crate::angle::{self, ANGLE_TOL, deg, out_deg, rad, round_deg};
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, TiltDir, tilt_limit};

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
/// push (the midpoint), widest first (ties: smaller |push| first). With
/// `opts.fence_reach`, only pushes whose every release the fence can make.
pub fn actions(pf: &PushFunction, state: &[usize], opts: &PlanOptions) -> Vec<((f64, f64), f64)> {
    let min_w = rad(opts.min_range_deg);
    let reach = opts
        .fence_reach
        .then(|| super::reach::ReachRule::new(pf, super::reach::Fence::of(&opts.machine, pf)));
    let mut v: Vec<((f64, f64), f64)> = equivalence_ranges(pf, state, allowed_range(opts))
        .into_iter()
        .filter(|(a, b)| b - a > 0.0 && b - a >= min_w - 1e-12)
        .map(|r| (r, 0.5 * (r.0 + r.1)))
        .filter(|&(_, a)| reach.as_ref().is_none_or(|rr| rr.ok(state, a)))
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

pub(crate) fn edge_warnings(
    pf: &PushFunction,
    edges: &[usize],
    tilt_angle: f64,
) -> (f64, Vec<Warning>) {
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
    if pf.round {
        notes.push(format!(
            "the part is round within its tolerance ({}): nothing to orient, every orientation looks the same to a fence",
            crate::out::sig9(pf.tolerance)
        ));
    } else if pf.classes() == 1 {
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
