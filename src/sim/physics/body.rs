//! The part as the physics sees it: its collision shape, its mass and
//! inertia, and the support points over which the belt's friction is
//! spread, with the pressure distributions on them.
//!
//! Coordinates are the part's frame relative to its center of friction
//! (`p - c`), which is also its center of mass: the belt is the ground the
//! part's weight rests on, so the pressure on the belt *is* the weight's
//! distribution (DOMAIN.md: a uniform coefficient puts the center of
//! friction at the center of mass).

use nalgebra::Point2;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::shape::SharedShape;

use crate::geom::polygon::signed_area;
use crate::mechanics::PushFunction;
use crate::mechanics::stable_push::{PushConfig, sample_area};
use crate::part::Part;
use crate::part::samples::Lcg;

/// Support points of the uniform pressure (interior cells of a grid).
pub const UNIFORM_POINTS: usize = 64;

/// Fewest support points a grid may give before it is made finer.
const MIN_POINTS: usize = 16;

/// The part's rigid body: shape, mass properties, supports.
#[derive(Clone)]
pub struct Body {
    /// The collision shape (the hull for a convex part, else a convex
    /// decomposition of the outline), centred on the center of friction.
    pub shape: SharedShape,
    /// `1 / m` (the mass is 1: every force in the model is proportional to
    /// the weight, so the motion does not depend on it).
    pub inv_mass: f64,
    /// `1 / I` about the center, for the uniform area density.
    pub inv_inertia: f64,
    /// Largest distance from the center to a point of the part.
    pub r_max: f64,
    /// The uniform pressure: interior grid cells, weighted to mean `c`.
    pub uniform: Support,
    /// The stable-push analysis's sample points (vertices, boundary,
    /// interior grid; [`sample_area`]), offsets from `c`: the points the
    /// random and the worst distributions live on, so that the analysis is
    /// exact for them.
    pub lp_points: Vec<[f64; 2]>,
}

/// A pressure distribution: points (offsets from the center, part frame)
/// and weights summing to 1 with mean 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Offsets from the center of friction.
    pub points: Vec<[f64; 2]>,
    /// Weights, summing to 1.
    pub weights: Vec<f64>,
}

impl Support {
    /// The weighted mean of the points (0 for a distribution centred on
    /// the center of friction).
    pub fn mean(&self) -> [f64; 2] {
        self.points
            .iter()
            .zip(&self.weights)
            .fold([0.0; 2], |a, (p, w)| [a[0] + w * p[0], a[1] + w * p[1]])
    }
}

impl Body {
    /// The body of `part`; `None` when its shape cannot be decomposed.
    pub fn of(part: &Part, pf: &PushFunction) -> Option<Body> {
        let c = part.center;
        let rel = |p: &Point2<f64>| Vector::new(p.x - c.x, p.y - c.y);
        let convex = part.holes.is_empty() && part.outline.len() == pf.hull.len() && {
            // Every outline vertex is a hull vertex.
            part.outline.iter().all(|p| {
                pf.hull
                    .iter()
                    .any(|h| (h - p).norm() <= 1e-9 * part.max_radius())
            })
        };
        let shape = if convex {
            SharedShape::convex_polyline(pf.hull.iter().map(rel).collect())?
        } else {
            let mut pts: Vec<Vector> = part.outline.iter().map(rel).collect();
            if signed_area(&part.outline) < 0.0 {
                pts.reverse();
            }
            let n = pts.len() as u32;
            let idx: Vec<[u32; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
            let s = SharedShape::convex_decomposition(&pts, &idx);
            if s.as_compound().is_none_or(|k| k.shapes().is_empty()) {
                return None;
            }
            s
        };
        let r_max = part.max_radius();
        let cells = grid_cells(part, UNIFORM_POINTS);
        if cells.is_empty() {
            return None;
        }
        let n = cells.len() as f64;
        let offsets: Vec<[f64; 2]> = cells.iter().map(|p| [p.x - c.x, p.y - c.y]).collect();
        // The uniform area density's polar moment about the center.
        let inertia = offsets
            .iter()
            .map(|d| d[0] * d[0] + d[1] * d[1])
            .sum::<f64>()
            / n;
        let uniform = centred(&offsets, &vec![1.0; offsets.len()])?;
        let lp_points = sample_area(
            &part.outline,
            &part.holes,
            crate::mechanics::stable_push::SUPPORT_GRID,
        )
        .iter()
        .map(|p| [p.x - c.x, p.y - c.y])
        .collect();
        Some(Body {
            shape,
            inv_mass: 1.0,
            inv_inertia: 1.0 / inertia.max(1e-12 * r_max * r_max),
            r_max,
            uniform,
            lp_points,
        })
    }

    /// A random distribution on the analysis's points with mean `c`:
    /// log-normal weights, tilted to the center.
    pub fn random(&self, g: &mut Lcg) -> Support {
        let w: Vec<f64> = self
            .lp_points
            .iter()
            .map(|_| (1.5 * crate::sim::gauss(g)).exp())
            .collect();
        centred(&self.lp_points, &w).unwrap_or_else(|| self.uniform.clone())
    }

    /// The collision shape's convex pieces with their poses (one for a
    /// convex part).
    pub fn pieces(&self) -> Vec<(Pose, Vec<Vector>)> {
        if let Some(k) = self.shape.as_compound() {
            k.shapes()
                .iter()
                .filter_map(|(pose, s)| Some((*pose, s.as_convex_polygon()?.points().to_vec())))
                .collect()
        } else {
            self.shape
                .as_convex_polygon()
                .map(|p| vec![(Pose::IDENTITY, p.points().to_vec())])
                .unwrap_or_default()
        }
    }
}

/// The worst distribution of a push (the stable-push linear program's
/// maximiser), as a [`Support`] in the part frame: `cfg` is the part on
/// its resting edge against the stop, `(value, distribution)` from
/// [`PushConfig::exact_worst`] over the push.
pub fn worst_support(
    part: &Part,
    pf: &PushFunction,
    cfg: &PushConfig,
    lp: &[(usize, f64)],
) -> Support {
    // Invert the fence map (crate::mechanics::tilt::fence_map).
    let n = pf.normals[cfg.edge];
    let h = pf.radius(n);
    let rot = nalgebra::Rotation2::new(std::f64::consts::FRAC_PI_2 + n);
    let mirror = match cfg.stop {
        crate::mechanics::tilt::Stop::Right => 1.0,
        crate::mechanics::tilt::Stop::Left => -1.0,
    };
    let _ = part;
    let points = lp
        .iter()
        .map(|&(i, _)| {
            let x = cfg.support[i];
            let q = rot * nalgebra::Vector2::new(mirror * x.x, x.y - h);
            [q.x, q.y]
        })
        .collect();
    let total: f64 = lp.iter().map(|&(_, w)| w).sum::<f64>().max(1e-300);
    Support {
        points,
        weights: lp.iter().map(|&(_, w)| w / total).collect(),
    }
}

/// Cell centres of a square grid inside the part (outside its holes), about
/// `n` of them, made finer until there are at least [`MIN_POINTS`].
fn grid_cells(part: &Part, n: usize) -> Vec<Point2<f64>> {
    let area = part.area().abs().max(1e-300);
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in &part.outline {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    // Cells fitted to the bounding box, so a symmetric part gets a
    // symmetric grid.
    let mut h = (area / n as f64).sqrt();
    for _ in 0..8 {
        // (Bounded: a sliver's cells would otherwise number in millions.)
        let nx = ((x1 - x0) / h).round().clamp(1.0, 1024.0) as usize;
        let ny = ((y1 - y0) / h).round().clamp(1.0, 1024.0) as usize;
        let (hx, hy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
        let mut pts = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let p = Point2::new(x0 + hx * (i as f64 + 0.5), y0 + hy * (j as f64 + 0.5));
                if crate::part::inside(&part.outline, p)
                    && !part.holes.iter().any(|hl| crate::part::inside(hl, p))
                {
                    pts.push(p);
                }
            }
        }
        if pts.len() >= MIN_POINTS {
            return pts;
        }
        h /= 2.0;
    }
    Vec::new()
}

/// Weights `w` tilted (exponentially, the least change in the
/// Kullback-Leibler sense) so that their mean over `points` is 0; `None`
/// when 0 is not strictly inside the points' hull.
pub fn centred(points: &[[f64; 2]], w: &[f64]) -> Option<Support> {
    let scale = points
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(0.0, f64::max)
        .max(1e-300);
    let d: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [p[0] / scale, p[1] / scale])
        .collect();
    let total: f64 = w.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let weights_at = |a: [f64; 2]| -> Vec<f64> {
        let e: Vec<f64> = d.iter().map(|p| a[0] * p[0] + a[1] * p[1]).collect();
        let top = e.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let v: Vec<f64> = e
            .iter()
            .zip(w)
            .map(|(x, wi)| wi * (x - top).exp())
            .collect();
        let s: f64 = v.iter().sum();
        v.into_iter().map(|x| x / s).collect()
    };
    // Newton on the convex log-partition function; its gradient is the
    // mean and its Hessian the covariance.
    let mut a = [0.0; 2];
    for _ in 0..100 {
        let l = weights_at(a);
        let (mut m, mut c) = ([0.0; 2], [0.0; 3]);
        for (p, li) in d.iter().zip(&l) {
            m[0] += li * p[0];
            m[1] += li * p[1];
        }
        for (p, li) in d.iter().zip(&l) {
            let (x, y) = (p[0] - m[0], p[1] - m[1]);
            c[0] += li * x * x;
            c[1] += li * x * y;
            c[2] += li * y * y;
        }
        if m[0].abs().max(m[1].abs()) < 1e-13 {
            return Some(Support {
                points: points.to_vec(),
                weights: l,
            });
        }
        let det = c[0] * c[2] - c[1] * c[1];
        if det.is_nan() || det <= 1e-300 {
            return None;
        }
        let step = [
            (c[2] * m[0] - c[1] * m[1]) / det,
            (c[0] * m[1] - c[1] * m[0]) / det,
        ];
        // Damped: halve until the mean shrinks.
        let norm = |m: [f64; 2]| m[0] * m[0] + m[1] * m[1];
        let mut t = 1.0;
        loop {
            let b = [a[0] - t * step[0], a[1] - t * step[1]];
            let l2 = weights_at(b);
            let m2 = d
                .iter()
                .zip(&l2)
                .fold([0.0; 2], |s, (p, li)| [s[0] + li * p[0], s[1] + li * p[1]]);
            if norm(m2) < norm(m) || t < 1e-6 {
                a = b;
                break;
            }
            t /= 2.0;
        }
        if !(a[0].is_finite() && a[1].is_finite()) || a[0].abs().max(a[1].abs()) > 1e6 {
            return None;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(v: &[[f64; 2]], c: Option<[f64; 2]>) -> (Part, PushFunction) {
        let p = Part::new("t", v, c).unwrap();
        let pf = PushFunction::from_part(&p).unwrap();
        (p, pf)
    }

    #[test]
    fn the_uniform_pressure_is_centred_on_the_center_of_friction() {
        for c in [None, Some([30.0, 8.0]), Some([10.0, 5.0])] {
            let (p, pf) = part(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], c);
            let b = Body::of(&p, &pf).unwrap();
            let m = b.uniform.mean();
            assert!(m[0].abs() < 1e-9 && m[1].abs() < 1e-9, "{m:?}");
            assert!((b.uniform.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(b.uniform.points.len() >= MIN_POINTS);
        }
        // Centred already: the weights stay equal.
        let (p, pf) = part(&[[0.0, 0.0], [40.0, 0.0], [40.0, 20.0], [0.0, 20.0]], None);
        let b = Body::of(&p, &pf).unwrap();
        let w0 = b.uniform.weights[0];
        assert!(b.uniform.weights.iter().all(|w| (w - w0).abs() < 1e-9));
        // Its inertia: a 40 x 20 rectangle's polar moment per unit mass is
        // (40² + 20²) / 12 = 166.7; the grid's cell centres come within 3%.
        let i = 1.0 / b.inv_inertia;
        assert!((i - 2000.0 / 12.0).abs() < 0.03 * 2000.0 / 12.0, "{i}");
    }

    #[test]
    fn random_distributions_keep_the_center_and_vary() {
        let (p, pf) = part(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None);
        let b = Body::of(&p, &pf).unwrap();
        let mut g = Lcg::new(7);
        let a = b.random(&mut g);
        let c = b.random(&mut g);
        for s in [&a, &c] {
            let m = s.mean();
            assert!(m[0].abs() < 1e-9 && m[1].abs() < 1e-9);
            assert!(s.weights.iter().all(|w| *w >= 0.0));
        }
        assert_ne!(a.weights, c.weights);
        // No distribution has a mean outside the points' hull.
        assert!(centred(&[[1.0, 0.0], [2.0, 1.0], [2.0, -1.0]], &[1.0; 3]).is_none());
    }

    #[test]
    fn a_non_convex_part_is_decomposed_within_its_outline() {
        let (p, pf) = part(
            &[
                [0.0, 0.0],
                [50.0, 0.0],
                [50.0, 12.0],
                [12.0, 12.0],
                [12.0, 40.0],
                [0.0, 40.0],
            ],
            None,
        );
        let b = Body::of(&p, &pf).unwrap();
        let pieces = b.pieces();
        assert!(pieces.len() >= 2, "{}", pieces.len());
        let c = p.center;
        // Every piece's vertex lies in the L (within 0.5% of its size), and
        // the pieces' areas add up to the L's.
        let mut area = 0.0;
        for (pose, pts) in &pieces {
            let w: Vec<Point2<f64>> = pts
                .iter()
                .map(|v| {
                    let q = pose.transform_point(*v);
                    Point2::new(q.x + c.x, q.y + c.y)
                })
                .collect();
            area += signed_area(&w).abs();
            for q in &w {
                let near = crate::part::inside(&p.outline, *q)
                    || p.outline.iter().enumerate().any(|(i, a)| {
                        let bb = p.outline[(i + 1) % p.outline.len()];
                        let t = ((q - a).dot(&(bb - a)) / (bb - a).norm_squared()).clamp(0.0, 1.0);
                        (a + (bb - a) * t - q).norm() < 0.005 * 50.0
                    });
                assert!(near, "{q:?}");
            }
        }
        assert!(
            (area - p.area().abs()).abs() < 0.01 * p.area().abs(),
            "{area}"
        );
    }
}
