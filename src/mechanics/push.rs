//! The radius function and the push function (DOMAIN.md, "Radius function,
//! push function"; the paper's Section 4.1, after Goldberg 1993).

use std::f64::consts::TAU;

use nalgebra::{Point2, Vector2};
use thiserror::Error;

use crate::angle::{self, ANGLE_TOL};
use crate::geom::convex_hull;
use crate::part::Part;

/// A hull edge is metastable when the foot of the perpendicular from the
/// center lies within this fraction of the edge's length of one of its ends
/// (DOMAIN.md: "within a tolerance").
pub const METASTABLE_TOL: f64 = 1e-9;

/// Two step structures are the same under rotation when every orientation
/// matches within this many degrees (the symmetry test).
pub const SYMMETRY_TOL_DEG: f64 = 1e-3;

/// Errors of the mechanics (all from degenerate geometry that validation
/// should have rejected).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MechanicsError {
    /// The hull has fewer than three vertices.
    #[error("the part's convex hull is degenerate")]
    DegenerateHull,
    /// The radius function has no extremum or an impossible one.
    #[error("the radius function is degenerate (is the center strictly inside the hull?)")]
    DegenerateRadius,
}

/// A stable edge: a local minimum of the radius function, a convergent
/// orientation of the push function.
#[derive(Debug, Clone, PartialEq)]
pub struct StableEdge {
    /// Hull edge index (edge `i` runs from hull vertex `i` to `i + 1`).
    pub edge: usize,
    /// Orientation `theta` (the edge's outward normal), radians in `[0, 2π)`.
    pub angle: f64,
    /// Open basin `(lo, hi)`: the orientations caught onto this edge, CCW
    /// from `lo` to `hi` (the neighbouring divergent orientations).
    pub basin: (f64, f64),
    /// Where the foot of the center falls on the edge, as a fraction from the
    /// edge's start (in `(0, 1)`).
    pub foot: f64,
    /// Radius `r(theta)` at rest: the height of the center above the fence.
    pub radius: f64,
}

impl StableEdge {
    /// Stability margin: distance of the foot of the center from the nearer
    /// end of the edge, as a fraction of the edge (0.5 at the middle).
    pub fn margin(&self) -> f64 {
        self.foot.min(1.0 - self.foot)
    }
}

/// A divergent orientation: a local maximum of the radius function, where
/// the part balances on a vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergent {
    /// Hull vertex index.
    pub vertex: usize,
    /// Orientation, radians in `[0, 2π)`.
    pub angle: f64,
}

/// A metastable edge: the foot of the center falls on one of its ends.
/// Treated as not stable (DOMAIN.md) and reported.
#[derive(Debug, Clone, PartialEq)]
pub struct MetastableEdge {
    /// Hull edge index.
    pub edge: usize,
    /// The edge's outward normal, radians in `[0, 2π)`.
    pub angle: f64,
    /// The hull vertex the foot falls on.
    pub vertex: usize,
}

/// What a catch does to an orientation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PushOutcome {
    /// Caught onto this stable edge (index into [`PushFunction::stable`]).
    Stable(usize),
    /// Exactly on this divergent orientation (index into
    /// [`PushFunction::divergent`]): an unstable equilibrium.
    Divergent(usize),
}

/// The push function of a part and everything derived from its radius
/// function.
#[derive(Debug, Clone, PartialEq)]
pub struct PushFunction {
    /// Convex hull, CCW.
    pub hull: Vec<Point2<f64>>,
    /// Center of friction.
    pub center: Point2<f64>,
    /// Outward normal angle of each hull edge.
    pub normals: Vec<f64>,
    /// Each normal's CCW distance from the first ([`PushFunction::support_vertex`]
    /// searches them).
    normals_from_first: Vec<f64>,
    /// Stable edges sorted by angle in `[0, 2π)`.
    pub stable: Vec<StableEdge>,
    /// Divergent orientations sorted by angle in `[0, 2π)`.
    pub divergent: Vec<Divergent>,
    /// Metastable edges, by hull edge index.
    pub metastable: Vec<MetastableEdge>,
    /// Symmetry order `k`: the step structure repeats every `2π / k`.
    pub period_k: usize,
    /// The geometric tolerance (length units) it was built with: dips of
    /// the radius function shallower than this were merged into their
    /// deeper neighbours ([`PushFunction::with_tolerance`]).
    pub tolerance: f64,
    /// The radius function varies by less than the tolerance: the part is
    /// round within it, and no orientation can be told from another (one
    /// stable orientation and one divergent one remain).
    pub round: bool,
    /// Stable orientations merged away by the tolerance.
    pub merged: usize,
    /// For the gap between divergent `j - 1` and `j` (gap 0 wraps), the
    /// stable edge inside it.
    gap_stable: Vec<usize>,
    /// The hull's largest distance from the center ([`PushFunction::hull_radius`]).
    hull_radius: f64,
}

fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

impl PushFunction {
    /// The push function of a validated part.
    pub fn from_part(part: &Part) -> Result<PushFunction, MechanicsError> {
        PushFunction::with_tolerance(convex_hull(&part.outline), part.center, part.tolerance)
    }

    /// [`PushFunction::new`] up to a geometric tolerance `tol` (length
    /// units): a stable orientation whose dip below a neighbouring
    /// divergent one is shallower than `tol` cannot hold the part against
    /// a real fence (nor be told apart from its neighbour), so it is merged
    /// with that divergent orientation into the deeper neighbouring basin.
    /// The shallowest dip goes first, so the orientation that stays is
    /// always the lower one: the part rolls through the dip to it. When the
    /// whole radius function varies by less than `tol` the part is
    /// [`round`](PushFunction::round). Symmetry is then looked for up to
    /// the angles `tol` can turn an edge or a vertex by.
    pub fn with_tolerance(
        hull: Vec<Point2<f64>>,
        c: Point2<f64>,
        tol: f64,
    ) -> Result<PushFunction, MechanicsError> {
        let mut pf = PushFunction::new(hull, c)?;
        if tol > 0.0 && tol.is_finite() {
            pf.tolerance = tol;
            pf.merge_shallow(tol);
        }
        Ok(pf)
    }

    /// The merging of [`PushFunction::with_tolerance`]: over the circle of
    /// alternating minima (stable) and maxima (divergent), repeatedly
    /// remove the adjacent pair with the smallest height difference while
    /// it is under `tol` (a heap of pairs, checked when popped).
    fn merge_shallow(&mut self, tol: f64) {
        // The extrema in angular order: (height, stable?, index).
        let mut ext: Vec<(f64, f64, bool, usize)> = self
            .stable
            .iter()
            .enumerate()
            .map(|(i, s)| (s.angle, s.radius, true, i))
            .chain(
                self.divergent
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (d.angle, self.radius(d.angle), false, i)),
            )
            .collect();
        ext.sort_by(|a, b| a.0.total_cmp(&b.0));
        let n = ext.len();
        let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
        let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
        let mut alive = vec![true; n];
        let mut left = n;
        let gap = |a: usize, b: usize| (ext[a].1 - ext[b].1).abs();
        let key = |g: f64| std::cmp::Reverse(g.to_bits());
        let mut heap: std::collections::BinaryHeap<(std::cmp::Reverse<u64>, usize, usize)> = (0..n)
            .map(|i| (key(gap(i, (i + 1) % n)), i, (i + 1) % n))
            .collect();
        while left > 2 {
            let Some((std::cmp::Reverse(bits), a, b)) = heap.pop() else {
                break;
            };
            if f64::from_bits(bits) >= tol {
                break;
            }
            if !(alive[a] && alive[b] && next[a] == b) {
                continue;
            }
            // Remove a and b; their outer neighbours become adjacent.
            let (p, q) = (prev[a], next[b]);
            alive[a] = false;
            alive[b] = false;
            left -= 2;
            next[p] = q;
            prev[q] = p;
            heap.push((key(gap(p, q)), p, q));
        }
        if left == n {
            return;
        }
        let kept: Vec<usize> = (0..n).filter(|&i| alive[i]).collect();
        let heights: Vec<f64> = kept.iter().map(|&i| ext[i].1).collect();
        let spread = heights.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
            - heights.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        self.merged = self.stable.len() - (left / 2);
        let stable: Vec<StableEdge> = kept
            .iter()
            .filter(|&&i| ext[i].2)
            .map(|&i| self.stable[ext[i].3].clone())
            .collect();
        let divergent: Vec<Divergent> = kept
            .iter()
            .filter(|&&i| !ext[i].2)
            .map(|&i| self.divergent[ext[i].3].clone())
            .collect();
        self.stable = stable;
        self.divergent = divergent;
        self.round = left == 2 && spread < tol;
        self.link_basins();
        self.period_k = if self.round {
            1
        } else {
            self.compute_symmetry()
        };
    }

    /// Each stable edge's basin and each gap's stable edge, from the sorted
    /// lists.
    fn link_basins(&mut self) {
        let nd = self.divergent.len();
        let mut gap_stable = vec![0; nd];
        for (i, s) in self.stable.iter_mut().enumerate() {
            let j = self.divergent.partition_point(|d| d.angle < s.angle);
            s.basin = (
                self.divergent[(j + nd - 1) % nd].angle,
                self.divergent[j % nd].angle,
            );
            gap_stable[j % nd] = i;
        }
        self.gap_stable = gap_stable;
    }

    /// The push function of a convex hull (CCW, no collinear triples) about
    /// center `c`, which must lie strictly inside it.
    ///
    /// Method (DOMAIN.md, "Radius function"): along the circle, `r'` just
    /// before the normal of edge `i` has the sign of `-t_i`, and just after
    /// it the sign of `1 - t_i`, where `t_i` is where the foot of `c` falls
    /// on the edge. Within a vertex's normal cone `r'` strictly decreases
    /// (`r'' = -r`). Extrema are the sign changes of this cyclic sequence:
    /// `-` to `+` at an edge normal is a stable edge, `+` to `-` inside a cone
    /// is a divergent orientation. Because both come from one sequence they
    /// alternate by construction, whatever the rounding.
    pub fn new(hull: Vec<Point2<f64>>, c: Point2<f64>) -> Result<PushFunction, MechanicsError> {
        let m = hull.len();
        if m < 3 {
            return Err(MechanicsError::DegenerateHull);
        }
        let edge = |i: usize| hull[(i + 1) % m] - hull[i];
        let normals: Vec<f64> = (0..m)
            .map(|i| {
                let d = edge(i);
                angle::wrap_2pi(f64::atan2(-d.x, d.y))
            })
            .collect();
        // Foot of the center on each edge, snapped to the ends within the
        // metastable tolerance.
        let foot: Vec<f64> = (0..m)
            .map(|i| {
                let d = edge(i);
                let t = (c - hull[i]).dot(&d) / d.norm_squared();
                if t.abs() <= METASTABLE_TOL {
                    0.0
                } else if (t - 1.0).abs() <= METASTABLE_TOL {
                    1.0
                } else {
                    t
                }
            })
            .collect();
        // seq[2i] = sign of r' just before normal i, seq[2i+1] just after.
        let seq: Vec<i8> = (0..m)
            .flat_map(|i| [sign(-foot[i]), sign(1.0 - foot[i])])
            .collect();
        let len = seq.len();
        let Some(start) = seq.iter().rposition(|&s| s != 0) else {
            return Err(MechanicsError::DegenerateRadius);
        };
        let mut prev = seq[start];
        let mut prev_pos = start;
        let mut stable_edges: Vec<usize> = Vec::new();
        let mut divergent_vertices: Vec<(usize, Option<usize>)> = Vec::new();
        for step in 1..=len {
            let p = (start + step) % len;
            let s = seq[p];
            if s == 0 || s == prev {
                if s != 0 {
                    prev_pos = p;
                }
                continue;
            }
            let adjacent = (prev_pos + 1) % len == p;
            // Where the change happens: an edge normal when p is an "after"
            // entry, or when zeros (feet on a vertex) lie in between.
            let at_edge = if adjacent {
                (p % 2 == 1).then_some(p / 2)
            } else {
                Some(((prev_pos + 1) % len) / 2)
            };
            match (prev, s, at_edge) {
                (-1, 1, Some(e)) => stable_edges.push(e),
                (1, -1, None) => divergent_vertices.push((p / 2, None)),
                (1, -1, Some(e)) => divergent_vertices.push(((e + 1) % m, Some(e))),
                _ => return Err(MechanicsError::DegenerateRadius),
            }
            prev = s;
            prev_pos = p;
        }
        if stable_edges.is_empty() || stable_edges.len() != divergent_vertices.len() {
            return Err(MechanicsError::DegenerateRadius);
        }
        let metastable: Vec<MetastableEdge> = (0..m)
            .filter(|i| (foot[*i] == 0.0 || foot[*i] == 1.0) && !stable_edges.contains(i))
            .map(|i| MetastableEdge {
                edge: i,
                angle: normals[i],
                vertex: if foot[i] == 0.0 { i } else { (i + 1) % m },
            })
            .collect();
        let mut divergent: Vec<Divergent> = divergent_vertices
            .iter()
            .map(|&(v, at_edge)| {
                let a = match at_edge {
                    Some(e) => normals[e],
                    None => {
                        // Clamp the vertex direction into its normal cone.
                        let lo = normals[(v + m - 1) % m];
                        let hi = normals[v];
                        let d = hull[v] - c;
                        let phi = f64::atan2(d.y, d.x);
                        let span = angle::ccw_dist(lo, hi);
                        let off = angle::ccw_dist(lo, phi).min(span);
                        lo + off
                    }
                };
                Divergent {
                    vertex: v,
                    angle: angle::wrap_2pi(a),
                }
            })
            .collect();
        divergent.sort_by(|a, b| a.angle.total_cmp(&b.angle));
        let mut stable: Vec<StableEdge> = stable_edges
            .iter()
            .map(|&e| {
                let n = normals[e];
                StableEdge {
                    edge: e,
                    angle: n,
                    basin: (0.0, 0.0),
                    foot: foot[e],
                    radius: (hull[e] - c).dot(&Vector2::new(n.cos(), n.sin())),
                }
            })
            .collect();
        stable.sort_by(|a, b| a.angle.total_cmp(&b.angle));
        let normals_from_first = normals
            .iter()
            .map(|&n| angle::ccw_dist(normals[0], n))
            .collect();
        let hull_radius = hull.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
        let mut pf = PushFunction {
            hull_radius,
            hull,
            center: c,
            normals,
            normals_from_first,
            stable,
            divergent,
            metastable,
            period_k: 1,
            tolerance: 0.0,
            round: false,
            merged: 0,
            gap_stable: Vec::new(),
        };
        pf.link_basins();
        pf.period_k = pf.compute_symmetry();
        Ok(pf)
    }

    /// The hull's largest distance from the center (the part's, as every
    /// farthest point of a polygon is a vertex of its hull).
    pub fn hull_radius(&self) -> f64 {
        self.hull_radius
    }

    /// Largest `k` such that rotating the step structure by `2π/k` maps it
    /// onto itself within [`SYMMETRY_TOL_DEG`] (DOMAIN.md, "Symmetry").
    fn compute_symmetry(&self) -> usize {
        let m = self.stable.len();
        // A length tolerance turns an edge by up to 2 tol / its length and
        // moves a vertex's direction by tol / its distance.
        let turn = if self.tolerance > 0.0 {
            let mh = self.hull.len();
            let shortest = self
                .stable
                .iter()
                .map(|s| (self.hull[(s.edge + 1) % mh] - self.hull[s.edge]).norm())
                .fold(f64::INFINITY, f64::min);
            let nearest = self
                .divergent
                .iter()
                .map(|d| (self.hull[d.vertex] - self.center).norm())
                .fold(f64::INFINITY, f64::min);
            (2.0 * self.tolerance / shortest).max(self.tolerance / nearest)
        } else {
            0.0
        };
        let tol = angle::rad(SYMMETRY_TOL_DEG).max(turn);
        (1..=m)
            .rev()
            .find(|&k| {
                if !m.is_multiple_of(k) {
                    return false;
                }
                let q = m / k;
                let t = TAU / k as f64;
                let ok = |a: &[f64]| (0..m).all(|j| angle::circ_eq(a[(j + q) % m] - a[j], t, tol));
                let s: Vec<f64> = self.stable.iter().map(|s| s.angle).collect();
                let d: Vec<f64> = self.divergent.iter().map(|d| d.angle).collect();
                ok(&s) && ok(&d)
            })
            .unwrap_or(1)
    }

    /// The symmetry period `T = 2π / k`, radians.
    pub fn period(&self) -> f64 {
        TAU / self.period_k as f64
    }

    /// Number of stable orientations that plans must tell apart: the stable
    /// edges modulo the symmetry period.
    pub fn classes(&self) -> usize {
        self.stable.len() / self.period_k
    }

    /// The symmetry class of stable edge `j` (stable edges `q` apart in the
    /// sorted list are the same orientation modulo the period).
    pub fn class_of(&self, j: usize) -> usize {
        j % self.classes()
    }

    /// The radius function `r(theta) = max_v (v - c) . (cos theta, sin theta)`
    /// over hull vertices (DOMAIN.md), evaluated in `O(log n)`.
    pub fn radius(&self, theta: f64) -> f64 {
        let v = self.hull[self.support_vertex(theta)] - self.center;
        v.dot(&Vector2::new(theta.cos(), theta.sin()))
    }

    /// [`PushFunction::radius`] with `theta`'s cosine and sine given.
    pub fn radius_along(&self, theta: f64, (cos, sin): (f64, f64)) -> f64 {
        let v = self.hull[self.support_vertex(theta)] - self.center;
        v.dot(&Vector2::new(cos, sin))
    }

    /// The hull vertex touching a fence whose contact normal is `theta`
    /// (the vertex whose normal cone holds `theta`).
    pub fn support_vertex(&self, theta: f64) -> usize {
        let x = angle::ccw_dist(self.normals[0], theta);
        // Normals increase CCW from n0; vertex i's cone is (n[i-1], n[i]].
        let m = self.normals.len();
        self.normals_from_first.partition_point(|&d| d < x) % m
    }

    /// The push function `p(theta)`: where a catch from orientation `theta`
    /// comes to rest (DOMAIN.md, "The primitives": catch). A `theta` within
    /// [`ANGLE_TOL`] of a divergent orientation is an unstable equilibrium.
    pub fn push(&self, theta: f64) -> PushOutcome {
        let a = angle::wrap_2pi(theta);
        let nd = self.divergent.len();
        let j = self.divergent.partition_point(|d| d.angle < a);
        for cand in [(j + nd - 1) % nd, j % nd] {
            if angle::circ_eq(self.divergent[cand].angle, a, ANGLE_TOL) {
                return PushOutcome::Divergent(cand);
            }
        }
        PushOutcome::Stable(self.gap_stable[j % nd])
    }

    /// `p(theta)` as a stable edge index, `None` on a divergent orientation.
    pub fn push_index(&self, theta: f64) -> Option<usize> {
        match self.push(theta) {
            PushOutcome::Stable(i) => Some(i),
            PushOutcome::Divergent(_) => None,
        }
    }

    /// The width of stable edge `j`'s basin, radians.
    pub fn basin_width(&self, j: usize) -> f64 {
        if self.divergent.len() == 1 {
            return TAU;
        }
        let b = self.stable[j].basin;
        angle::ccw_dist(b.0, b.1)
    }

    /// The stable edges (indices) whose basins are narrower than `width`
    /// radians: facets of a flattened curve, which the real, smooth part
    /// does not rest on, and which short fences cannot push stably.
    pub fn narrow_basins(&self, width: f64) -> Vec<usize> {
        (0..self.stable.len())
            .filter(|&j| self.basin_width(j) < width)
            .collect()
    }

    /// Distance from `theta` to the nearest divergent orientation, radians.
    pub fn divergent_clearance(&self, theta: f64) -> f64 {
        let a = angle::wrap_2pi(theta);
        let nd = self.divergent.len();
        let j = self.divergent.partition_point(|d| d.angle < a);
        let d1 = angle::circ_dist(self.divergent[(j + nd - 1) % nd].angle, a);
        let d2 = angle::circ_dist(self.divergent[j % nd].angle, a);
        d1.min(d2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{deg360, rad};

    fn pf(v: &[[f64; 2]], c: Option<[f64; 2]>) -> PushFunction {
        PushFunction::from_part(&Part::new("t", v, c).unwrap()).unwrap()
    }

    fn close(a: f64, b_deg: f64) -> bool {
        (deg360(a) - b_deg).abs() < 1e-4 || (deg360(a) - b_deg).abs() > 360.0 - 1e-4
    }

    #[test]
    fn right_triangle_matches_the_issue() {
        let p = pf(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None);
        let s: Vec<(usize, f64)> = p.stable.iter().map(|s| (s.edge, deg360(s.angle))).collect();
        assert_eq!(s.len(), 3);
        assert_eq!((s[0].0, s[1].0, s[2].0), (1, 2, 0));
        assert!(close(p.stable[0].angle, 63.4349));
        assert!(close(p.stable[1].angle, 180.0));
        assert!(close(p.stable[2].angle, 270.0));
        assert!(close(p.stable[0].basin.0, 345.9638) && close(p.stable[0].basin.1, 135.0));
        assert!(close(p.stable[1].basin.0, 135.0) && close(p.stable[1].basin.1, 206.5651));
        assert!(close(p.stable[2].basin.0, 206.5651) && close(p.stable[2].basin.1, 345.9638));
        let d: Vec<f64> = p.divergent.iter().map(|d| deg360(d.angle)).collect();
        assert!(
            close(rad(d[0]), 135.0) && close(rad(d[1]), 206.5651) && close(rad(d[2]), 345.9638)
        );
        assert_eq!(p.period_k, 1);
        assert!(p.metastable.is_empty());
    }

    #[test]
    fn push_and_radius() {
        let p = pf(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None);
        assert_eq!(p.push(rad(100.0)), PushOutcome::Stable(0));
        assert_eq!(p.push(rad(350.0)), PushOutcome::Stable(0));
        assert_eq!(p.push(rad(200.0)), PushOutcome::Stable(1));
        assert_eq!(p.push(rad(300.0)), PushOutcome::Stable(2));
        assert_eq!(p.push(rad(135.0)), PushOutcome::Divergent(0));
        // Resting on the long leg the center is 10 above the fence.
        assert!((p.radius(rad(270.0)) - 10.0).abs() < 1e-12);
        assert!((p.radius(rad(180.0)) - 20.0).abs() < 1e-12);
        // At a divergent orientation r is the distance to the vertex.
        assert!((p.radius(rad(135.0)) - (800.0f64).sqrt()).abs() < 1e-9);
        for k in 0..720 {
            let t = rad(k as f64 * 0.5);
            let brute = p
                .hull
                .iter()
                .map(|v| (v - p.center).dot(&Vector2::new(t.cos(), t.sin())))
                .fold(f64::NEG_INFINITY, f64::max);
            assert!((p.radius(t) - brute).abs() < 1e-9, "at {k}");
        }
    }

    #[test]
    fn symmetry_periods() {
        let sq = pf(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]], None);
        assert_eq!(sq.period_k, 4);
        assert_eq!(sq.classes(), 1);
        let rect = pf(&[[0.0, 0.0], [20.0, 0.0], [20.0, 10.0], [0.0, 10.0]], None);
        assert_eq!(rect.period_k, 2);
        let hex: Vec<[f64; 2]> = (0..6)
            .map(|i| {
                let a = rad(60.0 * i as f64);
                [30.0 * a.cos(), 30.0 * a.sin()]
            })
            .collect();
        assert_eq!(pf(&hex, None).period_k, 6);
        let off = pf(
            &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
            Some([4.0, 4.5]),
        );
        assert_eq!(off.period_k, 1);
    }

    #[test]
    fn metastable_edge_is_reported_not_stable() {
        // Foot of (55, 5) on the top edge (0,40)-(60,20) is exactly (60, 20).
        let p = pf(
            &[[0.0, 0.0], [60.0, 0.0], [60.0, 20.0], [0.0, 40.0]],
            Some([55.0, 5.0]),
        );
        assert_eq!(p.metastable.len(), 1);
        assert_eq!(p.metastable[0].edge, 2);
        assert_eq!(p.metastable[0].vertex, 2);
        assert!(p.stable.iter().all(|s| s.edge != 2));
        assert_eq!(p.stable.len(), p.divergent.len());
    }
}
