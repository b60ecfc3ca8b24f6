//! Curves to polylines within a stated chordal tolerance: no point of the
//! true curve is farther than `tol` from the polyline (for Béziers and arcs
//! by a closed-form bound, for ellipses and splines by adaptive bisection).

/// A point, in whatever units the caller works in.
pub type P = [f64; 2];

/// Most points one curve may become: a drawing with a hostile tolerance or
/// a curve of astronomic size stays bounded.
pub const MAX_POINTS_PER_CURVE: usize = 20_000;

fn dist(a: P, b: P) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Points of a cubic Bézier `p0..p3` after `p0`, `n` uniform steps with
/// `n = ceil(sqrt(3/4 * M / tol))`, `M` the largest second difference of
/// the control points: the deviation of uniform subdivision is at most
/// `|B''|max / (8 n²)` and `|B''| <= 6 M`.
pub fn cubic(out: &mut Vec<P>, p0: P, p1: P, p2: P, p3: P, tol: f64) {
    let dd = |a: P, b: P, c: P| (a[0] - 2.0 * b[0] + c[0]).hypot(a[1] - 2.0 * b[1] + c[1]);
    let m = dd(p0, p1, p2).max(dd(p1, p2, p3));
    let n = steps((0.75 * m / tol).sqrt());
    for k in 1..=n {
        let t = k as f64 / n as f64;
        let u = 1.0 - t;
        let b = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
        out.push([
            b[0] * p0[0] + b[1] * p1[0] + b[2] * p2[0] + b[3] * p3[0],
            b[0] * p0[1] + b[1] * p1[1] + b[2] * p2[1] + b[3] * p3[1],
        ]);
    }
}

/// Points of a quadratic Bézier after `p0` (`|B''| = 2 M`).
pub fn quad(out: &mut Vec<P>, p0: P, p1: P, p2: P, tol: f64) {
    let m = (p0[0] - 2.0 * p1[0] + p2[0]).hypot(p0[1] - 2.0 * p1[1] + p2[1]);
    let n = steps((0.25 * m / tol).sqrt());
    for k in 1..=n {
        let t = k as f64 / n as f64;
        let u = 1.0 - t;
        out.push([
            u * u * p0[0] + 2.0 * u * t * p1[0] + t * t * p2[0],
            u * u * p0[1] + 2.0 * u * t * p1[1] + t * t * p2[1],
        ]);
    }
}

fn steps(x: f64) -> usize {
    if x.is_finite() {
        (x.ceil() as usize).clamp(1, MAX_POINTS_PER_CURVE)
    } else {
        1
    }
}

/// Points of a circular arc of center `c`, radius `r`, from angle `a0`
/// sweeping `sweep` radians (signed), after the start point. A chord of
/// angle `s` deviates `r (1 - cos(s/2))` from the arc.
pub fn arc(out: &mut Vec<P>, c: P, r: f64, a0: f64, sweep: f64, tol: f64) {
    let n = if r > tol {
        let step = 2.0 * (1.0 - tol / r).acos();
        steps(sweep.abs() / step)
    } else {
        steps(sweep.abs() / std::f64::consts::FRAC_PI_2)
    };
    for k in 1..=n {
        let a = a0 + sweep * k as f64 / n as f64;
        out.push([c[0] + r * a.cos(), c[1] + r * a.sin()]);
    }
}

/// The arc from `p` to `q` with DXF bulge `b` (the tangent of a quarter of
/// the included angle, positive counter-clockwise), after `p`; ends exactly
/// on `q`.
pub fn bulge(out: &mut Vec<P>, p: P, q: P, b: f64, tol: f64) {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let l = dx.hypot(dy);
    if !b.is_finite() || b.abs() < 1e-12 || l == 0.0 {
        out.push(q);
        return;
    }
    let theta = 4.0 * b.atan();
    let h = (l / 2.0) / (theta / 2.0).tan();
    let c = [
        (p[0] + q[0]) / 2.0 - dy / l * h,
        (p[1] + q[1]) / 2.0 + dx / l * h,
    ];
    let r = dist(p, c);
    arc(out, c, r, (p[1] - c[1]).atan2(p[0] - c[0]), theta, tol);
    if let Some(last) = out.last_mut() {
        *last = q;
    }
}

/// Points of a parametric curve `f` on `[t0, t1]` after `f(t0)`, by
/// bisection until the curve's midpoint and quarter points of each piece
/// lie within `tol` of its chord; at least `min` pieces.
pub fn adaptive(out: &mut Vec<P>, f: &dyn Fn(f64) -> P, t0: f64, t1: f64, min: usize, tol: f64) {
    let min = min.clamp(1, MAX_POINTS_PER_CURVE);
    let start = out.len();
    for k in 0..min {
        let a = t0 + (t1 - t0) * k as f64 / min as f64;
        let b = t0 + (t1 - t0) * (k + 1) as f64 / min as f64;
        split(out, f, a, f(a), b, f(b), tol, 0, start);
    }
}

#[allow(clippy::too_many_arguments)]
fn split(
    out: &mut Vec<P>,
    f: &dyn Fn(f64) -> P,
    a: f64,
    pa: P,
    b: f64,
    pb: P,
    tol: f64,
    depth: u32,
    start: usize,
) {
    let off = |p: P| {
        let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
        let l = dx.hypot(dy);
        if l == 0.0 {
            dist(p, pa)
        } else {
            ((p[0] - pa[0]) * dy - (p[1] - pa[1]) * dx).abs() / l
        }
    };
    let m = 0.5 * (a + b);
    let pm = f(m);
    let flat = off(pm) <= tol && off(f(0.5 * (a + m))) <= tol && off(f(0.5 * (m + b))) <= tol;
    if flat || depth >= 24 || out.len() - start >= MAX_POINTS_PER_CURVE {
        out.push(pb);
    } else {
        split(out, f, a, pa, m, pm, tol, depth + 1, start);
        split(out, f, m, pm, b, pb, tol, depth + 1, start);
    }
}

/// Points of an ellipse arc `c + major cos t + minor sin t` from parameter
/// `t0` to `t1` (radians), after the start point.
pub fn ellipse(out: &mut Vec<P>, c: P, major: P, minor: P, t0: f64, t1: f64, tol: f64) {
    let f = |t: f64| {
        let (s, co) = t.sin_cos();
        [
            c[0] + major[0] * co + minor[0] * s,
            c[1] + major[1] * co + minor[1] * s,
        ]
    };
    let min = (((t1 - t0).abs() / (std::f64::consts::PI / 8.0)).ceil() as usize).max(2);
    adaptive(out, &f, t0, t1, min, tol);
}

/// A NURBS curve's point at `t` (de Boor), control points `cp` with weights
/// `w` (all 1 when empty), knot vector `knots`, degree `p`.
pub fn nurbs_point(cp: &[P], w: &[f64], knots: &[f64], p: usize, t: f64) -> P {
    let n = cp.len();
    // The knot span: knots[k] <= t < knots[k + 1], p <= k < n.
    let mut k = p;
    while k + 1 < n && knots[k + 1] <= t {
        k += 1;
    }
    let wt = |i: usize| if w.len() == n { w[i] } else { 1.0 };
    let mut d: Vec<[f64; 3]> = (0..=p)
        .map(|j| {
            let i = j + k - p;
            let wi = wt(i);
            [cp[i][0] * wi, cp[i][1] * wi, wi]
        })
        .collect();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let i = j + k - p;
            let den = knots[i + p + 1 - r] - knots[i];
            let a = if den.abs() < 1e-300 {
                0.0
            } else {
                (t - knots[i]) / den
            };
            let prev = d[j - 1];
            for (x, p) in d[j].iter_mut().zip(prev) {
                *x = (1.0 - a) * p + a * *x;
            }
        }
    }
    let h = d[p][2];
    if h.abs() < 1e-300 {
        cp[k]
    } else {
        [d[p][0] / h, d[p][1] / h]
    }
}

/// Points of a NURBS curve after its start, or `None` when its data do not
/// define one (too few knots, a knot vector that decreases, a degree out of
/// range).
pub fn nurbs(
    out: &mut Vec<P>,
    cp: &[P],
    w: &[f64],
    knots: &[f64],
    p: usize,
    tol: f64,
) -> Option<P> {
    let n = cp.len();
    if p == 0 || p > 11 || n <= p || knots.len() != n + p + 1 {
        return None;
    }
    if knots.windows(2).any(|k| k[1] < k[0]) || knots.iter().any(|k| !k.is_finite()) {
        return None;
    }
    let (t0, t1) = (knots[p], knots[n]);
    if t1 <= t0 {
        return None;
    }
    let f = |t: f64| nurbs_point(cp, w, knots, p, t.min(t1 - (t1 - t0) * 1e-12));
    let start = f(t0);
    // At least two pieces per knot span, so no span is skipped.
    let spans = knots[p..=n].windows(2).filter(|k| k[1] > k[0]).count();
    let before = out.len();
    adaptive(out, &f, t0, t1, 2 * spans.max(1), tol);
    if out.len() > before
        && let Some(last) = out.last_mut()
    {
        // The curve ends at t1 exactly (clamped knots end on the last point).
        *last = nurbs_point(cp, w, knots, p, t1 - (t1 - t0) * 1e-12);
    }
    Some(start)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest distance from points of a dense sampling of `f` to the
    /// polyline: the stated tolerance, checked independently.
    fn deviation(poly: &[P], f: &dyn Fn(f64) -> P) -> f64 {
        let seg = |p: P, a: P, b: P| {
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l2 = dx * dx + dy * dy;
            let t = if l2 == 0.0 {
                0.0
            } else {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
            };
            dist(p, [a[0] + t * dx, a[1] + t * dy])
        };
        (0..=4000)
            .map(|k| {
                let p = f(k as f64 / 4000.0);
                poly.windows(2)
                    .map(|w| seg(p, w[0], w[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn curves_stay_within_the_tolerance() {
        let tol = 0.01;
        let (p0, p1, p2, p3) = ([0.0, 0.0], [10.0, 40.0], [50.0, -30.0], [60.0, 5.0]);
        let mut v = vec![p0];
        cubic(&mut v, p0, p1, p2, p3, tol);
        let f = |t: f64| {
            let u = 1.0 - t;
            [
                u * u * u * p0[0]
                    + 3.0 * u * u * t * p1[0]
                    + 3.0 * u * t * t * p2[0]
                    + t * t * t * p3[0],
                u * u * u * p0[1]
                    + 3.0 * u * u * t * p1[1]
                    + 3.0 * u * t * t * p2[1]
                    + t * t * t * p3[1],
            ]
        };
        let d = deviation(&v, &f);
        assert!(d <= tol, "cubic deviates {d}");
        assert!(
            d > tol / 10.0,
            "cubic far finer than asked: {d} ({} points)",
            v.len()
        );

        let mut v = vec![[30.0, 0.0]];
        arc(&mut v, [0.0, 0.0], 30.0, 0.0, 5.0, tol);
        let d = deviation(&v, &|t| [30.0 * (5.0 * t).cos(), 30.0 * (5.0 * t).sin()]);
        assert!(d <= tol, "arc deviates {d}");

        let (c, major, ratio) = ([5.0, 5.0], [40.0, 10.0], 0.3);
        let mut v = vec![[45.0, 15.0]];
        ellipse(
            &mut v,
            c,
            major,
            [-major[1] * ratio, major[0] * ratio],
            0.0,
            6.0,
            tol,
        );
        let e = |t: f64| {
            let t = 6.0 * t;
            [
                c[0] + major[0] * t.cos() - major[1] * ratio * t.sin(),
                c[1] + major[1] * t.cos() + major[0] * ratio * t.sin(),
            ]
        };
        assert!(deviation(&v, &e) <= tol);
    }

    #[test]
    fn a_clamped_b_spline_matches_its_bezier() {
        // A clamped cubic B-spline with one span is the Bézier of its control
        // points: an independent formula.
        let cp = [[0.0, 0.0], [10.0, 40.0], [50.0, -30.0], [60.0, 5.0]];
        let knots = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let u = 1.0 - t;
            let b = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
            let want = [
                (0..4).map(|i| b[i] * cp[i][0]).sum::<f64>(),
                (0..4).map(|i| b[i] * cp[i][1]).sum::<f64>(),
            ];
            let got = nurbs_point(&cp, &[], &knots, 3, t.min(1.0 - 1e-12));
            assert!(dist(got, want) < 1e-9, "t {t}: {got:?} vs {want:?}");
        }
        // A rational quadratic with weights 1, √2/2, 1 is a quarter circle.
        let cp = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let w = [1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0];
        let knots = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        let mut v = Vec::new();
        let s = nurbs(&mut v, &cp, &w, &knots, 2, 1e-4).unwrap();
        assert!(dist(s, [1.0, 0.0]) < 1e-12);
        assert!(dist(*v.last().unwrap(), [0.0, 1.0]) < 1e-9);
        for p in &v {
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-9, "{p:?}");
        }
        assert!(nurbs(&mut v, &cp, &w, &[0.0, 1.0], 2, 1e-4).is_none());
    }
}
