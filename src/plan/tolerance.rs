//! How much error a plan can take (issue 8): its **push tolerance** (the
//! largest push-angle error that leaves every stage's outcome unchanged)
//! and its **center tolerance** (the largest radius `R` such that the plan
//! still works for every center of friction within `R` of the nominal one).
//!
//! The center tolerance is proven for the whole disk, not sampled:
//! - while `R` is below every edge's distance from its stable/unstable
//!   switch (the foot of the center leaving or entering the edge) the set of
//!   stable edges and of divergent vertices is the same for every center in
//!   the disk;
//! - the divergent orientation of vertex `v` is the direction from the
//!   center to `v`; over the disk it sweeps exactly the arc of half-width
//!   `asin(R / |v - c0|)` around the nominal one. A push keeps an
//!   orientation's outcome for every center iff `s - alpha` avoids all those
//!   arcs: then it lies between the same two divergent vertices for every
//!   center, so it is caught on the same stable edge;
//! - tilt limits move with the center (its height and position along the
//!   fence shift by at most `R`): a lower bound of the limit over the disk
//!   must still hold the plan's tilt.
//!
//! Each condition only gets harder as `R` grows, so bisection on `R` finds
//! the largest radius that passes them all.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Point2, Vector2};

use super::{Plan, members};
use crate::angle;
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::Stop;

/// The push tolerance of a plan, radians: the smallest distance from any
/// stage's push to a cut point of its possible orientations.
pub fn push_tolerance(plan: &Plan) -> f64 {
    plan.stages
        .iter()
        .map(|s| s.clearance)
        .fold(f64::INFINITY, f64::min)
}

/// The largest `R` below which no edge changes between stable and
/// unstable and the center stays inside the hull.
pub fn stability_radius(pf: &PushFunction) -> f64 {
    let m = pf.hull.len();
    let mut r = f64::INFINITY;
    for i in 0..m {
        let (a, b) = (pf.hull[i], pf.hull[(i + 1) % m]);
        let d = b - a;
        let len = d.norm();
        let t = (pf.center - a).dot(&d) / (len * len);
        // Distance (along the edge) of the foot from the nearer end, inside
        // or outside: moving the center by R moves the foot by at most R.
        let to_switch = (t.abs().min((t - 1.0).abs())) * len;
        r = r.min(to_switch);
        // Distance from the center to the edge's line.
        let dist = (d.x * (pf.center.y - a.y) - d.y * (pf.center.x - a.x)).abs() / len;
        r = r.min(dist);
    }
    r
}

/// A lower bound of the tilt limit of hull edge `edge` at `stop` over every
/// center within `r` of the nominal one (same model as
/// [`crate::mechanics::tilt_limit`], with the center's height and its
/// position along the fence each off by up to `r`).
pub fn tilt_limit_lower(pf: &PushFunction, edge: usize, stop: Stop, r: f64) -> f64 {
    let m = pf.hull.len();
    let n = pf.normals[edge];
    let dir = match stop {
        Stop::Right => n + FRAC_PI_2,
        Stop::Left => n - FRAC_PI_2,
    };
    let ux = Vector2::new(dir.cos(), dir.sin());
    let un = Vector2::new(n.cos(), n.sin());
    let h = pf.radius(n);
    let x_of = |p: Point2<f64>| (p - pf.center).dot(&ux);
    let y_of = |p: Point2<f64>| h - (p - pf.center).dot(&un);
    let (p0, p1) = (pf.hull[edge], pf.hull[(edge + 1) % m]);
    let (a, b) = (x_of(p0).min(x_of(p1)), x_of(p0).max(x_of(p1)));
    let v = pf.support_vertex(dir);
    let (mut ylo, mut yhi) = (y_of(pf.hull[v]), y_of(pf.hull[v]));
    for (e, other) in [(v, (v + 1) % m), ((v + m - 1) % m, (v + m - 1) % m)] {
        if angle::circ_eq(pf.normals[e], dir, 1e-9) {
            let y = y_of(pf.hull[other]);
            ylo = ylo.min(y);
            yhi = yhi.max(y);
        }
    }
    // The stop edge holds any tilt if it spans the center's height for
    // every center: [ylo, yhi] must contain [h - r, h + r].
    if ylo <= h - r && yhi >= h + r && yhi > ylo {
        return FRAC_PI_2;
    }
    let ys_gap = if h + r < ylo {
        ylo - h - r
    } else if h - r > yhi {
        h - r - yhi
    } else {
        0.0
    };
    // Worst lever arms: the center r closer to the pivoting end, the height
    // gap r larger.
    let arm = (ys_gap + 2.0 * r).max(1e-12);
    let above = if yhi < h - r {
        Some(((b - r) / (h - yhi + r)).max(0.0).atan())
    } else {
        None
    };
    let below = if ylo > h + r {
        Some(((-a - r) / (ylo - h + r)).max(0.0).atan())
    } else {
        None
    };
    match (above, below) {
        (Some(x), _) | (None, Some(x)) => x,
        (None, None) => ((b - r).min(-a - r) / arm).max(0.0).atan(),
    }
}

/// Whether `plan` works for every center within `r` of the nominal one
/// (with `tilts`, also that no tilt exceeds any edge's limit).
pub fn works_for_radius(pf: &PushFunction, plan: &Plan, r: f64, tilts: bool) -> bool {
    works_within(pf, plan, (r, stability_radius(pf)), tilts)
}

/// [`works_for_radius`] with the part's [`stability_radius`] `limit` given
/// (a pass over the hull, which a bisection need not repeat).
fn works_within(pf: &PushFunction, plan: &Plan, (r, limit): (f64, f64), tilts: bool) -> bool {
    if r >= limit {
        return false;
    }
    let zones: Vec<(f64, f64)> = pf
        .divergent
        .iter()
        .map(|d| {
            let dist = (pf.hull[d.vertex] - pf.center).norm();
            (d.angle, (r / dist).min(1.0).asin())
        })
        .collect();
    for s in &plan.stages {
        for &j in &members(pf, &s.before) {
            let theta = pf.stable[j].angle - s.push;
            if zones
                .iter()
                .any(|&(a, w)| angle::circ_dist(theta, a) <= w + angle::ANGLE_TOL)
            {
                return false;
            }
            if tilts
                && tilt_limit_lower(pf, pf.stable[j].edge, s.tilt.stop(), r) + 1e-12 < s.tilt_angle
            {
                return false;
            }
        }
    }
    !tilts
        || members(pf, &[pf.class_of(plan.final_stable)])
            .iter()
            .all(|&j| {
                tilt_limit_lower(pf, pf.stable[j].edge, plan.final_tilt.stop(), r) + 1e-12
                    >= plan.final_tilt_angle
            })
}

/// The center tolerance of `plan`: the largest radius for which
/// [`works_for_radius`] holds (bisection to 1e-6 of the part's size).
/// A tilt at exactly an edge's limit (the planner's rule when the limit is
/// below the cap) has no tolerance at all; `tilts = false` gives the
/// tolerance of the pushes and catches alone.
pub fn center_tolerance(pf: &PushFunction, plan: &Plan, tilts: bool) -> f64 {
    let hi0 = stability_radius(pf);
    if !works_within(pf, plan, (0.0, hi0), tilts) {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, hi0);
    let size = pf.hull_radius();
    while hi - lo > 1e-6 * size {
        let mid = 0.5 * (lo + hi);
        if works_within(pf, plan, (mid, hi0), tilts) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}
