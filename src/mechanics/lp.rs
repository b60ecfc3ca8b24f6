//! The one linear program of stable-push analysis: the largest mean of a
//! function over the distributions of unit mass on given points whose mean
//! is a given center.
//!
//! `max sum_i lambda_i f_i` subject to `lambda >= 0`, `sum lambda_i = 1` and
//! `sum lambda_i d_i = 0` (`d_i = x_i - c`). It has three equality rows, so a
//! basic solution puts mass on at most three points, and it is solved
//! thousands of times per plan: a dense revised simplex with a 3x3 basis
//! inverse does it in microseconds, where a general sparse LP crate spends
//! about 250 µs on setup and factorisation for each (measured with microlp
//! 0.7 on 200 points; the tests check this solver against it and against an
//! enumeration of every triangle of points).
//!
//! The start is a "big-M" basis: an artificial point at the center itself
//! (feasible with all the mass on it) priced below every `f_i`, so it leaves
//! the basis and never comes back. Entering columns by Dantzig's rule, with
//! Bland's rule after a run of degenerate pivots so it cannot cycle.

/// The optimum: its value and the distribution that attains it.
#[derive(Debug, Clone, PartialEq)]
pub struct CenteredMax {
    /// `max sum lambda_i f_i`.
    pub value: f64,
    /// The maximising distribution: `(point index, weight)`, at most three.
    pub support: Vec<(usize, f64)>,
}

const PIVOT_EPS: f64 = 1e-12;
const COST_EPS: f64 = 1e-12;
const MAX_ITER: usize = 20_000;

/// Solve the program for values `f` at points with offsets `d` from the
/// center. `None` when no distribution has that mean (the center is outside
/// the points' hull) or the solver did not converge.
pub fn max_centered_mean(f: &[f64], d: &[[f64; 2]]) -> Option<CenteredMax> {
    max_centered_mean_warm(f, d, &mut None)
}

/// [`max_centered_mean`] starting from `warm`, a basis of three points
/// from an earlier solve over the same points (the constraints do not
/// depend on `f`, so any basis that was feasible is feasible again, and
/// nearby values need few pivots: the stable-push searches solve one
/// program after another for centers a hair apart). A `warm` that is not a
/// feasible basis of these points is ignored. On return it holds the
/// optimal basis, or `None`.
/// A basis of three points, its inverse and its weights (the distribution
/// on those points with mean 0), when the points are distinct, in range
/// and the weights nonnegative (up to rounding, clamped to 0).
fn basis_inverse(d: &[[f64; 2]], b: [usize; 3]) -> Option<([[f64; 3]; 3], [f64; 3])> {
    let distinct = b[0] != b[1] && b[1] != b[2] && b[0] != b[2];
    if !(distinct && b.iter().all(|&i| i < d.len())) {
        return None;
    }
    let binv = inverse3(b.map(|j| [1.0, d[j][0], d[j][1]]))?;
    let xb = [binv[0][0], binv[1][0], binv[2][0]];
    xb.iter()
        .all(|&x| x >= -1e-12)
        .then_some((binv, xb.map(|x| x.max(0.0))))
}

/// The weights of the distribution on basis `b`'s three points with mean
/// 0, when it is one (see [`basis_inverse`]): a feasible point of the
/// program whatever the values, so its value bounds the maximum below.
pub fn basis_weights(d: &[[f64; 2]], b: [usize; 3]) -> Option<[f64; 3]> {
    basis_inverse(d, b).map(|(_, xb)| xb)
}

pub fn max_centered_mean_warm(
    f: &[f64],
    d: &[[f64; 2]],
    warm: &mut Option<[usize; 3]>,
) -> Option<CenteredMax> {
    let n = f.len();
    assert_eq!(n, d.len(), "one value per point");
    if n == 0 {
        return None;
    }
    let start = warm
        .take()
        .and_then(|b| basis_inverse(d, b).map(|(binv, xb)| (b, binv, xb)));
    if let Some((basis, binv, xb)) = start {
        let big = 1.0 + f.iter().fold(0.0f64, |a, &v| a.max(v.abs())) * 2.0;
        return simplex(f, d, big, basis, binv, xb, warm);
    }
    // The two starting points: the farthest from the center, then the one
    // most off the line through it (a well-conditioned basis).
    let (i0, _) = d
        .iter()
        .enumerate()
        .map(|(i, p)| (i, p[0] * p[0] + p[1] * p[1]))
        .fold((0, -1.0), |a, b| if b.1 > a.1 { b } else { a });
    let cross = |a: &[f64; 2], b: &[f64; 2]| a[0] * b[1] - a[1] * b[0];
    let (i1, w) = d
        .iter()
        .enumerate()
        .map(|(i, p)| (i, cross(&d[i0], p).abs()))
        .fold((0, -1.0), |a, b| if b.1 > a.1 { b } else { a });
    let scale = d
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(0.0, f64::max);
    if w <= 1e-12 * scale * scale {
        return collinear(f, d);
    }
    let big = 1.0 + f.iter().fold(0.0f64, |a, &v| a.max(v.abs())) * 2.0;
    // Column j (j < n: point j; j == n: the artificial point at the center).
    let col = |j: usize| -> [f64; 3] {
        if j == n {
            [1.0, 0.0, 0.0]
        } else {
            [1.0, d[j][0], d[j][1]]
        }
    };
    let basis = [n, i0, i1];
    let binv = inverse3([col(basis[0]), col(basis[1]), col(basis[2])])?;
    // x_B = B^-1 (1, 0, 0): the first column of B^-1.
    let xb = [binv[0][0], binv[1][0], binv[2][0]];
    simplex(f, d, big, basis, binv, xb, warm)
}

/// The revised simplex from a feasible basis (index `f.len()` is the
/// artificial point at the center, priced `-big`).
fn simplex(
    f: &[f64],
    d: &[[f64; 2]],
    big: f64,
    mut basis: [usize; 3],
    mut binv: [[f64; 3]; 3],
    mut xb: [f64; 3],
    warm: &mut Option<[usize; 3]>,
) -> Option<CenteredMax> {
    let n = f.len();
    let col = |j: usize| -> [f64; 3] {
        if j == n {
            [1.0, 0.0, 0.0]
        } else {
            [1.0, d[j][0], d[j][1]]
        }
    };
    let cost = |j: usize| if j == n { -big } else { f[j] };
    let mut degenerate_run = 0;
    for _ in 0..MAX_ITER {
        // Prices: pi = c_B^T B^-1.
        let cb = [cost(basis[0]), cost(basis[1]), cost(basis[2])];
        let pi: [f64; 3] =
            std::array::from_fn(|k| cb[0] * binv[0][k] + cb[1] * binv[1][k] + cb[2] * binv[2][k]);
        let bland = degenerate_run > 50;
        let mut enter = None;
        let mut best = COST_EPS;
        for j in 0..n {
            if basis.contains(&j) {
                continue;
            }
            let rc = f[j] - (pi[0] + pi[1] * d[j][0] + pi[2] * d[j][1]);
            if rc > best {
                enter = Some(j);
                if bland {
                    break;
                }
                best = rc;
            }
        }
        let Some(j) = enter else {
            // Optimal. The artificial point must carry no mass.
            let mut support = Vec::with_capacity(3);
            let mut value = 0.0;
            for r in 0..3 {
                if basis[r] == n {
                    if xb[r] > 1e-9 {
                        return None;
                    }
                } else if xb[r] > 0.0 {
                    support.push((basis[r], xb[r]));
                    value += f[basis[r]] * xb[r];
                }
            }
            if !basis.contains(&n) {
                *warm = Some(basis);
            }
            return Some(CenteredMax { value, support });
        };
        let a = col(j);
        let u: [f64; 3] =
            std::array::from_fn(|r| binv[r][0] * a[0] + binv[r][1] * a[1] + binv[r][2] * a[2]);
        // Ratio test (ties: the smallest basic index, Bland).
        let mut leave: Option<(usize, f64)> = None;
        for r in 0..3 {
            if u[r] > PIVOT_EPS {
                let t = xb[r] / u[r];
                let better = match leave {
                    None => true,
                    Some((lr, lt)) => t < lt - 1e-15 || (t <= lt + 1e-15 && basis[r] < basis[lr]),
                };
                if better {
                    leave = Some((r, t));
                }
            }
        }
        // Unbounded cannot happen (sum lambda = 1 bounds every lambda).
        let (r, t) = leave?;
        if t <= 1e-15 {
            degenerate_run += 1;
        } else {
            degenerate_run = 0;
        }
        // Pivot on u[r].
        let pr = binv[r].map(|v| v / u[r]);
        let xr = xb[r] / u[r];
        for k in 0..3 {
            if k == r {
                binv[k] = pr;
                xb[k] = xr;
            } else {
                let m = u[k];
                binv[k] = std::array::from_fn(|c| binv[k][c] - m * pr[c]);
                xb[k] = (xb[k] - m * xr).max(0.0);
            }
        }
        basis[r] = j;
    }
    None
}

/// All points on one line through the center (a degenerate support): the
/// best point at the center, or pair straddling it.
fn collinear(f: &[f64], d: &[[f64; 2]]) -> Option<CenteredMax> {
    let dir = d
        .iter()
        .copied()
        .max_by(|a, b| (a[0].hypot(a[1])).total_cmp(&b[0].hypot(b[1])))?;
    let len = dir[0].hypot(dir[1]);
    let s: Vec<f64> = d
        .iter()
        .map(|p| {
            if len == 0.0 {
                0.0
            } else {
                (p[0] * dir[0] + p[1] * dir[1]) / len
            }
        })
        .collect();
    let mut best: Option<CenteredMax> = None;
    let mut offer = |value: f64, support: Vec<(usize, f64)>| {
        if best.as_ref().is_none_or(|b| value > b.value) {
            best = Some(CenteredMax { value, support });
        }
    };
    for i in 0..f.len() {
        if s[i].abs() <= 1e-12 * len.max(1.0) {
            offer(f[i], vec![(i, 1.0)]);
        }
        for j in 0..f.len() {
            if s[i] < 0.0 && s[j] > 0.0 {
                let wi = s[j] / (s[j] - s[i]);
                offer(wi * f[i] + (1.0 - wi) * f[j], vec![(i, wi), (j, 1.0 - wi)]);
            }
        }
    }
    best
}

fn inverse3(cols: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    // m[r][c] = cols[c][r].
    let m = |r: usize, c: usize| cols[c][r];
    let det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
    if det.abs() < 1e-300 {
        return None;
    }
    let cof = |r: usize, c: usize| {
        // The other two rows and columns, in order.
        let others = |k: usize| match k {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        };
        let (rs, cs) = (others(r), others(c));
        let minor = m(rs[0], cs[0]) * m(rs[1], cs[1]) - m(rs[0], cs[1]) * m(rs[1], cs[0]);
        if (r + c).is_multiple_of(2) {
            minor
        } else {
            -minor
        }
    };
    // inverse[r][c] = cof(c, r) / det.
    Some(std::array::from_fn(|r| {
        std::array::from_fn(|c| cof(c, r) / det)
    }))
}

/// The slow reference: the best distribution on one, two or three points
/// (every basic solution), by enumeration. O(n^3): tests only.
pub fn max_centered_mean_brute(f: &[f64], d: &[[f64; 2]]) -> Option<f64> {
    let n = f.len();
    let mut best: Option<f64> = None;
    let mut offer = |v: f64| {
        if best.is_none_or(|b| v > b) {
            best = Some(v);
        }
    };
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let tol = 1e-12;
    for i in 0..n {
        if d[i][0].abs() < tol && d[i][1].abs() < tol {
            offer(f[i]);
        }
        for j in i + 1..n {
            // c on the segment ij.
            let c = cross(d[i], d[j]);
            let dot = d[i][0] * d[j][0] + d[i][1] * d[j][1];
            if c.abs() < tol && dot < 0.0 {
                let li = d[i][0].hypot(d[i][1]);
                let lj = d[j][0].hypot(d[j][1]);
                let wi = lj / (li + lj);
                offer(wi * f[i] + (1.0 - wi) * f[j]);
            }
            for k in j + 1..n {
                // Barycentric weights of the origin in triangle ijk.
                let area = cross(
                    [d[j][0] - d[i][0], d[j][1] - d[i][1]],
                    [d[k][0] - d[i][0], d[k][1] - d[i][1]],
                );
                if area.abs() < tol {
                    continue;
                }
                let wi = cross(d[j], d[k]) / area;
                let wj = cross(d[k], d[i]) / area;
                let wk = cross(d[i], d[j]) / area;
                if wi >= -1e-12 && wj >= -1e-12 && wk >= -1e-12 {
                    offer(wi * f[i] + wj * f[j] + wk * f[k]);
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::samples::Lcg;

    fn random_case(g: &mut Lcg, n: usize) -> (Vec<f64>, Vec<[f64; 2]>) {
        let d: Vec<[f64; 2]> = (0..n)
            .map(|_| [g.next_f64() * 2.0 - 1.0, g.next_f64() * 2.0 - 1.0])
            .collect();
        let f: Vec<f64> = (0..n).map(|_| g.next_f64() - 0.5).collect();
        (f, d)
    }

    #[test]
    fn agrees_with_enumerating_every_triangle() {
        let mut g = Lcg::new(7);
        for n in [3, 4, 5, 8, 13, 25, 40] {
            for _ in 0..60 {
                let (f, d) = random_case(&mut g, n);
                let fast = max_centered_mean(&f, &d).map(|m| m.value);
                let slow = max_centered_mean_brute(&f, &d);
                match (fast, slow) {
                    (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "n {n}: {a} vs {b}"),
                    (None, None) => {}
                    other => panic!("n {n}: feasibility differs: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn a_warm_start_from_any_basis_gives_the_cold_answer() {
        // Warm from the last solve (nearby values), from a basis of other
        // points (stale), and from nonsense: the value is the cold one, the
        // enumeration's.
        let mut g = Lcg::new(23);
        for n in [4, 9, 30, 120] {
            let (f0, d) = random_case(&mut g, n);
            let mut warm = None;
            let _ = max_centered_mean_warm(&f0, &d, &mut warm);
            for step in 0..40 {
                // The next values a hair (or, every 10th, a lot) away.
                let f: Vec<f64> = f0
                    .iter()
                    .map(|v| {
                        v + if step % 10 == 9 {
                            g.next_f64() - 0.5
                        } else {
                            1e-3 * (g.next_f64() - 0.5)
                        }
                    })
                    .collect();
                if step % 7 == 3 {
                    warm = Some([n + 5, 0, 1]);
                }
                if step % 11 == 5 {
                    warm = Some([0, 0, 1]);
                }
                let hot = max_centered_mean_warm(&f, &d, &mut warm).map(|m| m.value);
                let cold = max_centered_mean(&f, &d).map(|m| m.value);
                let slow = if n <= 30 {
                    max_centered_mean_brute(&f, &d)
                } else {
                    cold
                };
                match (hot, cold, slow) {
                    (Some(a), Some(b), Some(c)) => {
                        assert!(
                            (a - b).abs() < 1e-9 && (a - c).abs() < 1e-9,
                            "n {n}: {a} {b} {c}"
                        )
                    }
                    (None, None, None) => {}
                    other => panic!("n {n}: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn the_support_is_a_distribution_with_the_right_mean() {
        let mut g = Lcg::new(11);
        for _ in 0..200 {
            let (f, d) = random_case(&mut g, 30);
            let m = max_centered_mean(&f, &d).unwrap();
            let total: f64 = m.support.iter().map(|s| s.1).sum();
            let mx: f64 = m.support.iter().map(|&(i, w)| w * d[i][0]).sum();
            let my: f64 = m.support.iter().map(|&(i, w)| w * d[i][1]).sum();
            let v: f64 = m.support.iter().map(|&(i, w)| w * f[i]).sum();
            assert!(m.support.len() <= 3);
            assert!((total - 1.0).abs() < 1e-9 && mx.abs() < 1e-9 && my.abs() < 1e-9);
            assert!((v - m.value).abs() < 1e-12);
        }
    }

    #[test]
    fn a_center_outside_the_points_is_infeasible() {
        let d = [[1.0, 1.0], [2.0, 1.0], [1.5, 2.0]];
        assert_eq!(max_centered_mean(&[0.0, 1.0, 2.0], &d), None);
        assert_eq!(max_centered_mean_brute(&[0.0, 1.0, 2.0], &d), None);
    }

    #[test]
    fn collinear_points_straddling_the_center() {
        // Points on the x axis: the best pair around 0.
        let d = [[-1.0, 0.0], [2.0, 0.0], [-2.0, 0.0], [1.0, 0.0]];
        let f = [0.0, 3.0, 1.0, 0.5];
        let m = max_centered_mean(&f, &d).unwrap();
        // (-1, 2): weights 2/3, 1/3 -> 1.0; (-2, 2): 1/2, 1/2 -> 2.0;
        // (-1, 1): 0.25; (-2, 1): 1/3*1 + 2/3*0.5 = 0.667.
        assert!((m.value - 2.0).abs() < 1e-12, "{m:?}");
    }
}
