//! The velocity solve of one step: the part's velocity `V = (vx, vy, w)`
//! at the end of the step is the minimiser of
//!
//! ```text
//! 1/2 (V - V0)' M (V - V0)                      momentum
//!   + sum_i c_i |A_i V - b|                     belt friction at point i
//!   + sum_k mu_f n_k |d_k . V - e_k|            fence friction at contact k
//! subject to a_k . V >= tau_k                   each contact (speculative)
//! ```
//!
//! where `c_i = mu_b g w_i dt` is the largest friction impulse at support
//! point `i` (pressure weight `w_i`), `A_i V - b` the point's slip over the
//! belt, and `n_k` the contact's normal impulse. This is the implicit
//! (maximum-dissipation) step of Coulomb friction: at the minimiser each
//! point's friction impulse has the full magnitude `c_i` and opposes its
//! slip, or the point sticks. With the fence's friction fixed, the problem
//! is convex in three unknowns, so a Newton method with an active set of
//! contacts solves it in a few iterations whatever the step length (a
//! projected Gauss-Seidel sweep over the points needs tens of sweeps once
//! the step is long enough for friction to dominate the momentum). The
//! fence's friction depends on the normal impulses the solve finds, so it
//! is iterated to a fixed point, warm-started from the last step.
//!
//! `|x|` is smoothed to `sqrt(|x|^2 + eps^2)` with `eps` a millionth of the
//! belt speed, so the part's velocity is right to about that.

use nalgebra::{Matrix3, Vector3};

/// One support point: its arm from the center (world) and its impulse cap.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// Arm `x_i - c`, world.
    pub r: [f64; 2],
    /// `c_i`.
    pub cap: f64,
}

/// One contact row: `a . V >= tau`, and the friction row `d . V - e`.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// Normal row.
    pub a: Vector3<f64>,
    /// Its bound.
    pub tau: f64,
    /// Tangent row.
    pub d: Vector3<f64>,
    /// The fence's tangential velocity at the contact.
    pub e: f64,
}

/// The problem of one step.
pub struct Problem<'a> {
    /// Diagonal of `M`.
    pub mass: Vector3<f64>,
    /// `V0`.
    pub v0: Vector3<f64>,
    /// The support points.
    pub points: &'a [Point],
    /// The belt's velocity `b`.
    pub belt: [f64; 2],
    /// Smoothing.
    pub eps: f64,
    /// The contacts.
    pub rows: &'a [Row],
    /// Fence friction coefficient.
    pub mu_f: f64,
}

/// The solution: the velocity, each contact's normal and tangential
/// impulse, and the Newton iterations it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `V`.
    pub v: Vector3<f64>,
    /// Normal impulses, per row.
    pub normal: Vec<f64>,
    /// Friction impulses along `d`, per row.
    pub friction: Vec<f64>,
    /// Newton iterations, over all fixed-point rounds.
    pub iterations: usize,
}

const MAX_NEWTON: usize = 80;
const MAX_ROUNDS: usize = 6;

impl Problem<'_> {
    /// The objective, its gradient and Hessian at `v`, for fence-friction
    /// weights `fw` (per row: `mu_f n_k`).
    fn eval(&self, v: &Vector3<f64>, fw: &[f64], hess: bool) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let dv = v - self.v0;
        let md = self.mass.component_mul(&dv);
        let mut f = 0.5 * dv.dot(&md);
        let mut g = md;
        let mut h = Matrix3::from_diagonal(&self.mass);
        let e2 = self.eps * self.eps;
        let (vx, vy, w) = (v[0], v[1], v[2]);
        for p in self.points {
            let (rx, ry) = (p.r[0], p.r[1]);
            let x0 = vx - w * ry - self.belt[0];
            let x1 = vy + w * rx - self.belt[1];
            let psi = (x0 * x0 + x1 * x1 + e2).sqrt();
            f += p.cap * psi;
            let (u0, u1) = (p.cap * x0 / psi, p.cap * x1 / psi);
            g[0] += u0;
            g[1] += u1;
            g[2] += -ry * u0 + rx * u1;
            if hess {
                // S = c (I / psi - x x' / psi^3), then A' S A with A = [I | r_perp].
                let k = p.cap / psi;
                let (s00, s01, s11) = (
                    k * (1.0 - x0 * x0 / (psi * psi)),
                    -k * x0 * x1 / (psi * psi),
                    k * (1.0 - x1 * x1 / (psi * psi)),
                );
                // r_perp = (-ry, rx)
                let (sp0, sp1) = (s00 * -ry + s01 * rx, s01 * -ry + s11 * rx);
                h[(0, 0)] += s00;
                h[(0, 1)] += s01;
                h[(1, 1)] += s11;
                h[(0, 2)] += sp0;
                h[(1, 2)] += sp1;
                h[(2, 2)] += -ry * sp0 + rx * sp1;
            }
        }
        for (r, &wt) in self.rows.iter().zip(fw) {
            if wt <= 0.0 {
                continue;
            }
            let s = r.d.dot(v) - r.e;
            let psi = (s * s + e2).sqrt();
            f += wt * psi;
            g += r.d * (wt * s / psi);
            if hess {
                h += r.d * r.d.transpose() * (wt * e2 / (psi * psi * psi));
            }
        }
        if hess {
            h[(1, 0)] = h[(0, 1)];
            h[(2, 0)] = h[(0, 2)];
            h[(2, 1)] = h[(1, 2)];
        }
        (f, g, h)
    }

    fn objective(&self, v: &Vector3<f64>, fw: &[f64]) -> f64 {
        self.eval(v, fw, false).0
    }

    /// Solve, starting the fence friction's normal impulses at `warm`.
    pub fn solve(&self, warm: &[f64]) -> Solution {
        let n = self.rows.len();
        let mut normal: Vec<f64> = (0..n)
            .map(|k| warm.get(k).copied().unwrap_or(0.0))
            .collect();
        let mut iterations = 0;
        let mut v = self.v0;
        let mut lam = vec![0.0; n];
        let rounds = if self.mu_f > 0.0 && n > 0 {
            MAX_ROUNDS
        } else {
            1
        };
        let mut from: Option<(Vector3<f64>, Vec<usize>)> = None;
        let mut last = vec![0.0; n];
        for _ in 0..rounds {
            let fw: Vec<f64> = normal.iter().map(|x| self.mu_f * x.max(0.0)).collect();
            let (vv, ll, it, work) = self.inner(&fw, from.take());
            from = Some((vv, work));
            iterations += it;
            v = vv;
            lam = ll;
            let scale = lam
                .iter()
                .chain(&normal)
                .fold(1e-300_f64, |a, b| a.max(b.abs()));
            let change = lam
                .iter()
                .zip(&normal)
                .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
            // Coulomb's fixed point can oscillate: damp an update that
            // reverses the last one.
            let step: Vec<f64> = lam.iter().zip(&normal).map(|(y, x)| y - x).collect();
            let reverses = step.iter().zip(&last).any(|(a, b)| a * b < 0.0);
            let damp = if reverses { 0.5 } else { 1.0 };
            for (x, d) in normal.iter_mut().zip(&step) {
                *x += damp * d;
            }
            last = step;
            if change <= 1e-4 * scale {
                break;
            }
        }
        let e2 = self.eps * self.eps;
        let friction = self
            .rows
            .iter()
            .zip(&lam)
            .map(|(r, &ln)| {
                let s = r.d.dot(&v) - r.e;
                -self.mu_f * ln.max(0.0) * s / (s * s + e2).sqrt()
            })
            .collect();
        Solution {
            v,
            normal: lam,
            friction,
            iterations,
        }
    }

    /// The convex problem for fixed fence-friction weights: a feasible
    /// start, then Newton steps within an active set. Returns `V`, the
    /// multipliers, the iterations and the final active set.
    fn inner(
        &self,
        fw: &[f64],
        from: Option<(Vector3<f64>, Vec<usize>)>,
    ) -> (Vector3<f64>, Vec<f64>, usize, Vec<usize>) {
        let rows = self.rows;
        let n = rows.len();
        let inv_m = self.mass.map(|x| 1.0 / x);
        // Start feasible: where the last round ended (the constraints do
        // not change between rounds), or the projected momentum.
        let (mut v, mut work) = from.unwrap_or_else(|| project(&self.v0, &inv_m, rows));
        let vscale = self.belt[0].hypot(self.belt[1]).max(self.eps);
        let mut lam = vec![0.0; n];
        let mut it = 0;
        while it < MAX_NEWTON {
            it += 1;
            let (f, g, h) = self.eval(&v, fw, true);
            let z = null_space(&work.iter().map(|&k| rows[k].a).collect::<Vec<_>>());
            let step = match z.len() {
                0 => Vector3::zeros(),
                k => {
                    // Reduced Newton step -Z (Z'HZ)^-1 Z'g.
                    let zm = nalgebra::Matrix3xX::from_columns(&z);
                    let hr = zm.transpose() * h * &zm;
                    let gr = zm.transpose() * g;
                    match hr.clone().cholesky() {
                        Some(ch) => -(&zm * ch.solve(&gr)),
                        None => {
                            let _ = k;
                            -(&zm * gr) * 1e-6
                        }
                    }
                }
            };
            let dec = -g.dot(&step);
            let small = step.component_mul(&self.mass.map(f64::sqrt)).norm()
                <= 1e-9 * vscale * self.mass.max().sqrt()
                || dec <= 1e-18 * (f.abs() + 1.0);
            if small {
                // Stationary on the working set: are its multipliers >= 0?
                let l = multipliers(&g, &work, rows);
                match l
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| **x < 0.0)
                    .min_by(|a, b| a.1.total_cmp(b.1))
                {
                    Some((i, x)) if *x < -1e-12 * (1.0 + g.norm()) => {
                        work.remove(i);
                        continue;
                    }
                    _ => {
                        for (i, &k) in work.iter().enumerate() {
                            lam[k] = l[i].max(0.0);
                        }
                        return (v, lam, it, work);
                    }
                }
            }
            // The longest step the inactive contacts allow.
            let mut amax = 1.0;
            let mut block = None;
            for (k, r) in rows.iter().enumerate() {
                if work.contains(&k) {
                    continue;
                }
                let s = r.a.dot(&step);
                if s < 0.0 {
                    let a = ((r.a.dot(&v) - r.tau) / -s).max(0.0);
                    if a < amax {
                        amax = a;
                        block = Some(k);
                    }
                }
            }
            let mut alpha = amax;
            let mut backtracked = false;
            while alpha > 1e-14 && self.objective(&(v + step * alpha), fw) > f - 1e-4 * alpha * dec
            {
                alpha *= 0.5;
                backtracked = true;
            }
            if alpha <= 1e-14 {
                alpha = 0.0;
            }
            v += step * alpha;
            if let (false, Some(k)) = (backtracked, block) {
                work.push(k);
            }
        }
        let (_, g, _) = self.eval(&v, fw, false);
        let l = multipliers(&g, &work, rows);
        for (i, &k) in work.iter().enumerate() {
            lam[k] = l[i].max(0.0);
        }
        (v, lam, it, work)
    }
}

/// The multipliers of the working set's rows at gradient `g`: the least
/// squares solution of `sum lambda_k a_k = g`.
fn multipliers(g: &Vector3<f64>, work: &[usize], rows: &[Row]) -> Vec<f64> {
    let m = work.len();
    if m == 0 {
        return Vec::new();
    }
    let a = nalgebra::DMatrix::from_fn(m, 3, |i, j| rows[work[i]].a[j]);
    let aat = &a * a.transpose();
    let rhs = &a * nalgebra::DVector::from_column_slice(g.as_slice());
    aat.clone()
        .cholesky()
        .map(|c| c.solve(&rhs))
        .or_else(|| aat.pseudo_inverse(1e-12).ok().map(|p| p * rhs))
        .map_or(vec![0.0; m], |x| x.iter().copied().collect())
}

/// An orthonormal basis of the vectors orthogonal to every row.
fn null_space(rows: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let mut q: Vec<Vector3<f64>> = Vec::new();
    for a in rows {
        let mut u = *a;
        for b in &q {
            u -= b * b.dot(&u);
        }
        let len = u.norm();
        if len > 1e-9 * a.norm().max(1e-300) {
            q.push(u / len);
        }
    }
    match q.len() {
        0 => vec![Vector3::x(), Vector3::y(), Vector3::z()],
        1 => {
            let a = q[0];
            let e = if a.x.abs() < 0.6 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            let z1 = (e - a * a.dot(&e)).normalize();
            vec![z1, a.cross(&z1)]
        }
        2 => vec![q[0].cross(&q[1]).normalize()],
        _ => Vec::new(),
    }
}

/// The momentum `v0` projected (in the mass metric) on the contacts'
/// half-spaces, and the rows it ends on: a dual active set, adding the most
/// violated row and dropping rows whose multiplier turns negative.
fn project(v0: &Vector3<f64>, inv_m: &Vector3<f64>, rows: &[Row]) -> (Vector3<f64>, Vec<usize>) {
    let mut work: Vec<usize> = Vec::new();
    let mut v = *v0;
    for _ in 0..4 * rows.len() + 4 {
        let worst = rows
            .iter()
            .enumerate()
            .filter(|(k, _)| !work.contains(k))
            .map(|(k, r)| (k, r.tau - r.a.dot(&v)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((k, viol)) = worst else { break };
        let tol = 1e-12 * (1.0 + rows[k].tau.abs() + rows[k].a.norm() * v.norm());
        if viol <= tol {
            break;
        }
        work.push(k);
        loop {
            let m = work.len();
            let a = nalgebra::DMatrix::from_fn(m, 3, |i, j| rows[work[i]].a[j]);
            let ami = nalgebra::DMatrix::from_fn(m, 3, |i, j| rows[work[i]].a[j] * inv_m[j]);
            let s = &ami * a.transpose();
            let rhs =
                nalgebra::DVector::from_fn(m, |i, _| rows[work[i]].tau - rows[work[i]].a.dot(v0));
            let Some(l) = s
                .clone()
                .cholesky()
                .map(|c| c.solve(&rhs))
                .or_else(|| s.pseudo_inverse(1e-12).ok().map(|p| p * &rhs))
            else {
                work.pop();
                break;
            };
            if let Some((i, _)) = l
                .iter()
                .enumerate()
                .filter(|(_, x)| **x < 0.0)
                .min_by(|a, b| a.1.total_cmp(b.1))
            {
                work.remove(i);
                continue;
            }
            v = v0 + ami.transpose() * l;
            break;
        }
    }
    (v, work)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four points at the corners of a square about the center.
    fn square(cap: f64) -> Vec<Point> {
        [[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]]
            .iter()
            .map(|&r| Point { r, cap })
            .collect()
    }

    #[test]
    fn free_on_the_belt_it_sticks_to_it() {
        let pts = square(10.0);
        let p = Problem {
            mass: Vector3::new(1.0, 1.0, 100.0),
            v0: Vector3::new(3.0, 0.0, 0.2),
            points: &pts,
            belt: [0.0, -20.0],
            eps: 1e-6,
            rows: &[],
            mu_f: 0.0,
        };
        let s = p.solve(&[]);
        assert!(
            (s.v - Vector3::new(0.0, -20.0, 0.0)).norm() < 1e-5,
            "{:?}",
            s.v
        );
    }

    #[test]
    fn with_small_caps_friction_slows_the_part_by_the_cap() {
        // Caps totalling 1 against a momentum of 20: the velocity drops by
        // exactly 1 towards the belt.
        let pts = square(0.25);
        let p = Problem {
            mass: Vector3::new(1.0, 1.0, 100.0),
            v0: Vector3::new(0.0, 0.0, 0.0),
            points: &pts,
            belt: [0.0, -20.0],
            eps: 1e-6,
            rows: &[],
            mu_f: 0.0,
        };
        let s = p.solve(&[]);
        assert!(
            (s.v - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-6,
            "{:?}",
            s.v
        );
    }

    #[test]
    fn a_contact_holds_the_part_and_bears_the_belts_friction() {
        // A wall below the part (normal +y) through both lower corners.
        let pts = square(5.0);
        let rows: Vec<Row> = [[-10.0, -10.0], [10.0, -10.0]]
            .iter()
            .map(|r: &[f64; 2]| Row {
                a: Vector3::new(0.0, 1.0, r[0]),
                tau: 0.0,
                d: Vector3::new(1.0, 0.0, -r[1]),
                e: 0.0,
            })
            .collect();
        let p = Problem {
            mass: Vector3::new(1.0, 1.0, 100.0),
            v0: Vector3::new(0.0, -5.0, 0.0),
            points: &pts,
            belt: [0.0, -20.0],
            eps: 1e-6,
            rows: &rows,
            mu_f: 0.2,
        };
        let s = p.solve(&[]);
        assert!(s.v.norm() < 1e-6, "{:?}", s.v);
        // The belt's full friction (4 x 5) plus the momentum (5) on the two
        // contacts, evenly.
        let total: f64 = s.normal.iter().sum();
        assert!((total - 25.0).abs() < 1e-6, "{total}");
        assert!((s.normal[0] - s.normal[1]).abs() < 1e-6);
    }
}
