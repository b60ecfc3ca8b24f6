//! Plans for an uncertain center of friction (issue 8): the true center is
//! anywhere within `R` of the nominal one, and the plan must bring the part
//! to the same final edge for every such center.
//!
//! The argument (see [`super::tolerance`]): below the stability radius the
//! stable edges and divergent vertices are the same for every center in the
//! disk, and vertex `v`'s divergent orientation sweeps exactly the arc of
//! half-width `asin(R / |v - c0|)`. So each cut point of the paper's rule
//! widens into a *zone*; a push outside every zone of the possible
//! orientations has the same outcome for every center in the disk (the
//! nominal one), and the equivalence ranges are the gaps between zones.
//! Breadth-first search over those gaps is then exact for the whole disk,
//! not for samples of it. Tilts use a lower bound of each edge's limit over
//! the disk.

use super::tolerance::{stability_radius, tilt_limit_lower};
use super::{
    ClassSet, Plan, PlanOptions, PlanOutcome, Planner, allowed_range, apply, assemble, members,
    tilt_for_push,
};
use crate::angle::{self, deg, rad, round_deg};
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, TiltDir};

/// Half-width of each divergent orientation's zone for radius `r`.
pub fn zone_widths(pf: &PushFunction, r: f64) -> Vec<f64> {
    pf.divergent
        .iter()
        .map(|d| (r / (pf.hull[d.vertex] - pf.center).norm()).min(1.0).asin())
        .collect()
}

/// The gaps between the zones of a state's orientations within the allowed
/// range: the equivalence ranges that hold for every center in the disk.
pub fn gaps(
    pf: &PushFunction,
    state: &[usize],
    allowed: (f64, f64),
    widths: &[f64],
) -> Vec<(f64, f64)> {
    let (lo, hi) = allowed;
    let mut zones: Vec<(f64, f64)> = Vec::new();
    for &s in state {
        let sa = pf.stable[s].angle;
        for (d, &w) in pf.divergent.iter().zip(widths) {
            let c = angle::wrap_pi(sa - d.angle);
            // The zone and its copies one turn away (near the range ends).
            for shift in [-std::f64::consts::TAU, 0.0, std::f64::consts::TAU] {
                let (a, b) = (c + shift - w, c + shift + w);
                if b > lo && a < hi {
                    zones.push((a, b));
                }
            }
        }
    }
    zones.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = Vec::new();
    let mut cur = lo;
    for (a, b) in zones {
        if a > cur + angle::ANGLE_TOL {
            out.push((cur, a.min(hi)));
        }
        cur = cur.max(b);
        if cur >= hi {
            break;
        }
    }
    if hi > cur + angle::ANGLE_TOL {
        out.push((cur, hi));
    }
    out.retain(|(a, b)| b > a);
    out
}

/// Whether some plan works for every center within `opts.center_radius`,
/// and if so the shortest (breadth-first over the gaps, with dominance
/// pruning: a subset has fewer zones, so wider gaps).
fn search(pf: &PushFunction, opts: &PlanOptions) -> Result<Option<Vec<f64>>, usize> {
    let r = opts.center_radius;
    let q = pf.classes();
    if q == 1 {
        return Ok(Some(vec![]));
    }
    let widths = zone_widths(pf, r);
    let allowed = allowed_range(opts);
    // The fence's reach, for the nominal center (as in the other
    // planners); dominance is not exact with it, so it is off then.
    let reach = opts
        .fence_reach
        .then(|| super::reach::ReachRule::new(pf, super::reach::Fence::of(&opts.machine, pf)));
    let prune = reach.is_none();
    let min_w = rad(opts.min_range_deg);
    let start = ClassSet::full(q);
    let mut nodes: Vec<(ClassSet, usize, f64)> = vec![(start.clone(), usize::MAX, 0.0)];
    let mut seen = super::set::SetIndex::new(q);
    seen.insert(&start, 0, 0);
    let mut head = 0;
    while head < nodes.len() {
        let state: Vec<usize> = nodes[head].0.iter().collect();
        let mut cands: Vec<(f64, f64, ClassSet)> = Vec::new();
        for (a, b) in gaps(pf, &state, allowed, &widths) {
            if b - a < min_w - 1e-12 {
                continue;
            }
            let alpha = 0.5 * (a + b);
            if reach.as_ref().is_some_and(|rr| !rr.ok(&state, alpha)) {
                continue;
            }
            if let Some(next) = apply(pf, &state, alpha) {
                cands.push((b - a, alpha, next));
            }
        }
        cands.sort_by(|x, y| x.2.len().cmp(&y.2.len()).then(y.0.total_cmp(&x.0)));
        for (_, alpha, next) in cands {
            if seen.contains(&next)
                || (prune
                    && nodes.iter().any(|(s, _, _)| {
                        s.len() >= 2 && s.len() < next.len() && s.is_subset(&next)
                    }))
            {
                continue;
            }
            seen.insert(&next, nodes.len(), 0);
            let single = next.len() == 1;
            nodes.push((next, head, alpha));
            if single {
                let mut pushes = Vec::new();
                let mut i = nodes.len() - 1;
                while i != 0 {
                    pushes.push(nodes[i].2);
                    i = nodes[i].1;
                }
                pushes.reverse();
                return Ok(Some(pushes));
            }
            if nodes.len() >= opts.max_states {
                return Err(nodes.len());
            }
        }
        head += 1;
    }
    Ok(None)
}

/// Whether a plan exists for radius `r` (under `opts`' other options).
fn exists(pf: &PushFunction, opts: &PlanOptions, r: f64) -> bool {
    r < stability_radius(pf)
        && matches!(
            search(
                pf,
                &PlanOptions {
                    center_radius: r,
                    ..opts.clone()
                }
            ),
            Ok(Some(_))
        )
}

/// The largest center radius for which a plan exists (bisection).
pub fn largest_radius(pf: &PushFunction, opts: &PlanOptions) -> f64 {
    if !exists(pf, opts, 0.0) {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, stability_radius(pf));
    let size = pf.hull_radius();
    while hi - lo > 1e-4 * size {
        let mid = 0.5 * (lo + hi);
        if exists(pf, opts, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The shortest plan that works for every center within
/// `opts.center_radius`, with its ranges as gaps between zones and its
/// tilts below every edge's limit over the disk.
pub fn plan_for_radius(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    let r = opts.center_radius;
    let units = "";
    let limit = stability_radius(pf);
    if r >= limit {
        return PlanOutcome::NotOrientable {
            reason: format!(
                "within a center radius of {r}{units} the part's stable edges change (an edge's center foot reaches its end, or the center its hull): the radius must stay below {:.4}; a plan exists up to {:.4}",
                limit,
                largest_radius(pf, opts)
            ),
        };
    }
    let pushes = match search(pf, opts) {
        Ok(Some(p)) => p,
        Ok(None) => {
            return PlanOutcome::NotOrientable {
                reason: format!(
                    "no plan with pushes in {} and {}° minimum range works for every center within {r}; the largest radius with a plan is {:.4}",
                    opts.range_text(),
                    round_deg(opts.min_range_deg),
                    largest_radius(pf, opts)
                ),
            };
        }
        Err(states) => {
            return PlanOutcome::SearchLimit {
                states,
                reason: format!("search limit reached after {states} states; raise --max-states"),
            };
        }
    };
    let loose = PlanOptions {
        min_range_deg: 0.0,
        ..opts.clone()
    };
    let Some(mut plan) = assemble(pf, &pushes, &loose, Planner::Robust) else {
        return PlanOutcome::NotOrientable {
            reason: "the plan for the disk did not replay on the nominal part".into(),
        };
    };
    plan.options = opts.clone();
    let widths = zone_widths(pf, r);
    let cap = rad(opts.tilt_cap_deg);
    for st in &mut plan.stages {
        let g = gaps(pf, &st.before, allowed_range(opts), &widths);
        st.range = g
            .into_iter()
            .find(|(a, b)| st.push > *a && st.push < *b)
            .unwrap_or(st.range);
        st.clearance = (st.push - st.range.0).min(st.range.1 - st.push);
        let stop = tilt_for_push(st.push).stop();
        st.tilt_angle = members(pf, &st.before)
            .iter()
            .map(|&j| tilt_limit_lower(pf, pf.stable[j].edge, stop, r))
            .fold(cap, f64::min);
    }
    let fin = members(pf, &[pf.class_of(plan.final_stable)]);
    let lower = |stop: Stop| {
        fin.iter()
            .map(|&j| tilt_limit_lower(pf, pf.stable[j].edge, stop, r))
            .fold(cap, f64::min)
    };
    let (right, left) = (lower(Stop::Right), lower(Stop::Left));
    (plan.final_tilt, plan.final_tilt_angle) = if left > right + 1e-12 {
        (TiltDir::Ccw, left)
    } else {
        (TiltDir::Cw, right)
    };
    plan.notes.push(format!(
        "planned for every center of friction within {r} of the nominal one (proven for the whole disk); the narrowest range is {:.3}°",
        plan.stages.iter().map(|s| deg(s.width())).fold(f64::INFINITY, f64::min)
    ));
    PlanOutcome::Plan(plan)
}

/// The plan (for tests and reports): whether `plan` is one for radius `r`.
pub fn is_for_radius(pf: &PushFunction, plan: &Plan, r: f64) -> bool {
    super::tolerance::works_for_radius(pf, plan, r, true)
}
