//! Tilts: which stop a tilt sends the part to, and the steepest tilt that
//! keeps the part from pivoting at the stop (DOMAIN.md, "Tilt limit at the
//! stop"; the paper's Section 3.1.2 and Figure 6).

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Point2, Rotation2, Vector2};
use serde::{Deserialize, Serialize};

use crate::mechanics::push::PushFunction;

/// A fence stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stop {
    /// The left stop (reached by a CCW tilt; used by CW pushes).
    Left,
    /// The right stop (reached by a CW tilt; used by CCW pushes).
    Right,
}

/// A tilt direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TiltDir {
    /// Clockwise: the part slides to the right stop.
    Cw,
    /// Counter-clockwise: the part slides to the left stop.
    Ccw,
}

impl TiltDir {
    /// The stop this tilt sends the part to.
    pub fn stop(self) -> Stop {
        match self {
            TiltDir::Cw => Stop::Right,
            TiltDir::Ccw => Stop::Left,
        }
    }

    /// The fence's signed angle (CCW positive) tilted by `phi` this way.
    pub fn fence_angle(self, phi: f64) -> f64 {
        match self {
            TiltDir::Cw => -phi,
            TiltDir::Ccw => phi,
        }
    }

    /// `"cw"` or `"ccw"`.
    pub fn as_str(self) -> &'static str {
        match self {
            TiltDir::Cw => "cw",
            TiltDir::Ccw => "ccw",
        }
    }
}

impl Stop {
    /// `"left"` or `"right"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Stop::Left => "left",
            Stop::Right => "right",
        }
    }
}

/// The map from the part frame to the fence frame for resting on hull edge
/// `edge` against `stop`: `x'` along the fence towards `stop`, `y'` up from
/// the fence, the resting edge on `y' = 0` and the center at `(0, h)`. For
/// the left stop `x'` is mirrored, so the stop is always on the `+x'` side.
pub fn fence_map(
    pf: &PushFunction,
    edge: usize,
    stop: Stop,
) -> impl Fn(&Point2<f64>) -> Point2<f64> {
    let n = pf.normals[edge];
    // Rotate the contact normal to point down (-y').
    let rot = Rotation2::new(-FRAC_PI_2 - n);
    let h = pf.radius(n);
    let c = pf.center;
    move |p| {
        let q = rot * (p - c);
        let x = match stop {
            Stop::Right => q.x,
            Stop::Left => -q.x,
        };
        Point2::new(x, q.y + h)
    }
}

/// The part's hull in the fence frame of [`fence_map`].
pub fn fence_frame(pf: &PushFunction, edge: usize, stop: Stop) -> Vec<Point2<f64>> {
    let map = fence_map(pf, edge, stop);
    pf.hull.iter().map(map).collect()
}

/// The steepest tilt (radians, in `(0, π/2]`) at which a part resting on
/// hull edge `edge` stays on that edge against `stop`.
///
/// DOMAIN.md, force balance: with the edge spanning `[a, b]` in `x'`, the
/// center at `(cx, h)` and the stop touching at height `ys`, the tilt `phi`
/// holds iff `a <= cx + (h - ys) tan(phi) <= b`; so `phi_max = atan((b - cx)
/// / (h - ys))` for `ys < h`, `atan((cx - a) / (ys - h))` for `ys > h`, and
/// `π/2` when the stop touches an edge that spans `h`.
pub fn tilt_limit(pf: &PushFunction, edge: usize, stop: Stop) -> f64 {
    let m = pf.hull.len();
    let n = pf.normals[edge];
    let h = pf.radius(n);
    // x' (along the fence towards the stop) in the part frame.
    let dir = match stop {
        Stop::Right => n + FRAC_PI_2,
        Stop::Left => n - FRAC_PI_2,
    };
    let ux = Vector2::new(dir.cos(), dir.sin());
    let un = Vector2::new(n.cos(), n.sin());
    let x_of = |p: Point2<f64>| (p - pf.center).dot(&ux);
    let y_of = |p: Point2<f64>| h - (p - pf.center).dot(&un);
    let (p0, p1) = (pf.hull[edge], pf.hull[(edge + 1) % m]);
    let (a, b) = (x_of(p0).min(x_of(p1)), x_of(p0).max(x_of(p1)));
    let cx = 0.0;
    // The stop touches the support vertex along x', or the whole edge when
    // an edge is perpendicular to the fence; contact may act anywhere on it.
    let v = pf.support_vertex(dir);
    let mut ylo = y_of(pf.hull[v]);
    let mut yhi = ylo;
    for (e, other) in [(v, (v + 1) % m), ((v + m - 1) % m, (v + m - 1) % m)] {
        if crate::angle::circ_eq(pf.normals[e], dir, 1e-9) {
            let y = y_of(pf.hull[other]);
            ylo = ylo.min(y);
            yhi = yhi.max(y);
        }
    }
    let scale = pf.hull_radius().max(h);
    let tol = 1e-9 * scale;
    let ys = h.clamp(ylo, yhi);
    if (ys - h).abs() <= tol {
        FRAC_PI_2
    } else if ys < h {
        ((b - cx) / (h - ys)).atan().clamp(0.0, FRAC_PI_2)
    } else {
        ((cx - a) / (ys - h)).atan().clamp(0.0, FRAC_PI_2)
    }
}

/// [`tilt_limit`] computed slowly from the whole hull in the fence frame
/// (the reference the fast one is tested against).
pub fn tilt_limit_slow(pf: &PushFunction, edge: usize, stop: Stop) -> f64 {
    let pts = fence_frame(pf, edge, stop);
    let m = pts.len();
    let (p0, p1) = (pts[edge], pts[(edge + 1) % m]);
    let (a, b) = (p0.x.min(p1.x), p0.x.max(p1.x));
    let h = pf.radius(pf.normals[edge]);
    let xmax = pts.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
    let scale = pts
        .iter()
        .map(|p| p.coords.norm())
        .fold(0.0, f64::max)
        .max(h);
    let tol = 1e-9 * scale;
    let (ylo, yhi) = pts
        .iter()
        .filter(|p| p.x >= xmax - tol)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        });
    let ys = h.clamp(ylo, yhi);
    if (ys - h).abs() <= tol {
        FRAC_PI_2
    } else if ys < h {
        (b / (h - ys)).atan().clamp(0.0, FRAC_PI_2)
    } else {
        (-a / (ys - h)).atan().clamp(0.0, FRAC_PI_2)
    }
}

/// Where the part's center sits along the fence when it rests against
/// `stop`: the distance from the stop face to the center, along the fence.
pub fn center_offset_from_stop(pf: &PushFunction, edge: usize, stop: Stop) -> f64 {
    let pts = fence_frame(pf, edge, stop);
    pts.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max)
}

/// Time to slide `d` along a fence tilting at `wt` rad/s up to `phi` at
/// belt speed `v`, from the start of the tilt (DOMAIN.md: the part slides
/// at `v sin(phi)`; along the ramp the fence's angle is `wt t`).
pub fn slide_time(d: f64, phi: f64, v: f64, wt: f64) -> f64 {
    if d <= 0.0 || phi <= 0.0 {
        return 0.0;
    }
    let ramp = v * (1.0 - phi.cos()) / wt;
    if d <= ramp {
        (1.0 - d * wt / v).clamp(-1.0, 1.0).acos() / wt
    } else {
        phi / wt + (d - ramp) / (v * phi.sin())
    }
}

/// How far the part has slid `t` seconds into a tilt (the inverse of
/// [`slide_time`], before the part reaches the stop).
pub fn slide_distance(t: f64, phi: f64, v: f64, wt: f64) -> f64 {
    if t <= 0.0 || phi <= 0.0 {
        return 0.0;
    }
    let up = phi / wt;
    if t <= up {
        v * (1.0 - (wt * t).cos()) / wt
    } else {
        v * (1.0 - phi.cos()) / wt + v * phi.sin() * (t - up)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{deg, rad};
    use crate::part::Part;

    fn pf(v: &[[f64; 2]], c: Option<[f64; 2]>) -> PushFunction {
        PushFunction::from_part(&Part::new("t", v, c).unwrap()).unwrap()
    }

    fn edge_at(p: &PushFunction, theta_deg: f64) -> usize {
        p.stable
            .iter()
            .find(|s| crate::angle::circ_eq(s.angle, rad(theta_deg), 1e-9))
            .unwrap()
            .edge
    }

    #[test]
    fn triangle_on_its_short_leg() {
        // DOMAIN.md's worked example: resting on the 30-long leg (180°) it
        // holds any tilt at the right stop and 45° at the left stop.
        let p = pf(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None);
        let e = edge_at(&p, 180.0);
        assert!((deg(tilt_limit(&p, e, Stop::Right)) - 90.0).abs() < 1e-9);
        assert!((deg(tilt_limit(&p, e, Stop::Left)) - 45.0).abs() < 1e-9);
    }

    #[test]
    fn triangle_on_its_long_leg() {
        // On the 60-long leg (270°), edge x' in [-20, 40], center at (0, 10).
        // Right stop: the stop touches the acute corner (40, 0): ys = 0 < h,
        // phi = atan(40 / 10). Left stop: the leg x = 0 spans y' in [0, 30]
        // which holds h = 10: any tilt.
        let p = pf(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None);
        let e = edge_at(&p, 270.0);
        assert!((tilt_limit(&p, e, Stop::Right) - (4.0f64).atan()).abs() < 1e-9);
        assert!((deg(tilt_limit(&p, e, Stop::Left)) - 90.0).abs() < 1e-9);
    }

    #[test]
    fn fast_matches_slow() {
        for seed in 0..60 {
            let v = crate::part::samples::jittered_ngon(3 + seed as usize % 12, 40.0, 0.8, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let p = PushFunction::from_part(&part).unwrap();
            for s in &p.stable {
                for stop in [Stop::Left, Stop::Right] {
                    let (f, sl) = (
                        tilt_limit(&p, s.edge, stop),
                        tilt_limit_slow(&p, s.edge, stop),
                    );
                    assert!((f - sl).abs() < 1e-9, "seed {seed}: {f} vs {sl}");
                }
            }
        }
        let p = pf(&[[0.0, 0.0], [60.0, 0.0], [60.0, 30.0], [0.0, 30.0]], None);
        for s in &p.stable {
            for stop in [Stop::Left, Stop::Right] {
                assert_eq!(
                    tilt_limit(&p, s.edge, stop),
                    tilt_limit_slow(&p, s.edge, stop)
                );
                assert_eq!(tilt_limit(&p, s.edge, stop), FRAC_PI_2);
            }
        }
    }

    #[test]
    fn slide_times() {
        // Long slide: ramp then constant speed.
        let (v, wt, phi) = (20.0, rad(6.0), rad(45.0));
        let ramp = v * (1.0 - phi.cos()) / wt;
        let t = slide_time(ramp + 100.0, phi, v, wt);
        assert!((t - (phi / wt + 100.0 / (v * phi.sin()))).abs() < 1e-9);
        // Short slide: done within the ramp.
        let t = slide_time(ramp / 2.0, phi, v, wt);
        assert!(t < phi / wt);
        let back = v * (1.0 - (wt * t).cos()) / wt;
        assert!((back - ramp / 2.0).abs() < 1e-9);
        // The distance inverts the time, on the ramp and after it.
        for d in [1.0, ramp / 3.0, ramp, ramp + 1.0, 300.0] {
            let t = slide_time(d, phi, v, wt);
            assert!((slide_distance(t, phi, v, wt) - d).abs() < 1e-9, "{d}");
        }
    }

    #[test]
    fn stop_above_the_center() {
        // A trapezoid leaning over the right stop: resting on the bottom
        // (0,0)-(10,0), its top reaches out to (14, 10). Center (5, 4):
        // the stop touches (14, 10) at ys = 10 > h = 4, so
        // phi = atan((cx - a) / (ys - h)) = atan(5 / 6).
        let p = pf(
            &[[0.0, 0.0], [10.0, 0.0], [14.0, 10.0], [0.0, 10.0]],
            Some([5.0, 4.0]),
        );
        let e = edge_at(&p, 270.0);
        assert!((tilt_limit(&p, e, Stop::Right) - (5.0f64 / 6.0).atan()).abs() < 1e-9);
        // Left stop: the vertical side spans [0, 10] ∋ 4: any tilt.
        assert!((deg(tilt_limit(&p, e, Stop::Left)) - 90.0).abs() < 1e-9);
    }
}
