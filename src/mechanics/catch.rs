//! Catch dynamics (DOMAIN.md, "Catch dynamics"): how far the fence must
//! advance, relative to the part, to turn it from an orientation onto its
//! stable edge, with an ellipsoidal limit surface of characteristic length
//! `rho` (the expected `rho_c` of a uniform pressure, or the worst case: the
//! part's largest radius).

use nalgebra::Vector2;

use crate::angle;
use crate::mechanics::PushFunction;
use crate::part::Part;

/// Mean distance of the part's area from its center, `rho_c` (DOMAIN.md:
/// uniform pressure; a disk of radius R gives 2R/3). Exact: a signed fan of
/// triangles from the center, each integrated in polar coordinates,
/// `int R(psi)^3 / 3 dpsi` with `R = h / cos(psi)`.
pub fn rho_c(part: &Part) -> f64 {
    let (mut integral, mut area) = polar_integral(&part.outline, part.center);
    for h in &part.holes {
        let (hi, ha) = polar_integral(h, part.center);
        integral -= hi;
        area -= ha;
    }
    if area == 0.0 {
        0.0
    } else {
        (integral / area).abs()
    }
}

/// `(int |x - c| dA, area)` of a polygon, signed by its winding.
fn polar_integral(poly: &[nalgebra::Point2<f64>], c: nalgebra::Point2<f64>) -> (f64, f64) {
    let n = poly.len();
    let sec3 = |psi: f64| {
        let (s, co) = psi.sin_cos();
        let sec = 1.0 / co;
        0.5 * (sec * (s / co) + (sec + s / co).abs().ln())
    };
    let mut integral = 0.0;
    let mut area = 0.0;
    for i in 0..n {
        let a = poly[i] - c;
        let b = poly[(i + 1) % n] - c;
        let cross = a.x * b.y - a.y * b.x;
        area += cross / 2.0;
        let e = b - a;
        let len = e.norm();
        if len == 0.0 || cross == 0.0 {
            continue;
        }
        let h = cross.abs() / len;
        let t = -a.dot(&e) / (len * len);
        let foot = a + e * t;
        let psi = |p: Vector2<f64>| ((p - foot).dot(&e) / len / h).atan();
        integral += cross.signum() * h.powi(3) / 3.0 * (sec3(psi(b)) - sec3(psi(a))).abs();
    }
    (integral, area)
}

/// Angle (radians) the fence's nudge turns the part past a metastable edge.
pub const METASTABLE_NUDGE: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// One contact vertex's share of a catch: while `vertex` touches the
/// fence the part turns from `from` by `turn` (radians, in the path's
/// sense), and the fence advances from `y0` to `y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatchPiece {
    /// The hull vertex on the fence.
    pub vertex: usize,
    /// Orientation at the start of the piece.
    pub from: f64,
    /// How far it turns (magnitude).
    pub turn: f64,
    /// Fence advance at the start of the piece.
    pub y0: f64,
    /// Fence advance at its end.
    pub y1: f64,
    /// Whether it is the first piece (the start is not nudged).
    first: bool,
}

/// A catch from `theta0` to its stable edge: the orientation as a
/// function of the fence's advance `Y` relative to the part (the rate rule
/// `d(theta) = p / (p^2 + rho^2) dY` integrated in closed form, vertex cone
/// by vertex cone; DOMAIN.md, "Catch dynamics").
#[derive(Debug, Clone, PartialEq)]
pub struct CatchPath {
    /// The stable edge it ends on (index into `pf.stable`).
    pub stable: usize,
    /// The start.
    pub theta0: f64,
    /// Sense of the turn: `+1` CCW, `-1` CW.
    pub dir: f64,
    /// The whole turn (magnitude).
    pub turn: f64,
    /// The pieces, in order.
    pub pieces: Vec<CatchPiece>,
    /// Center to each piece's vertex: `(distance, direction)`.
    arms: Vec<(f64, f64)>,
    rho: f64,
}

/// `ln tan(|p| / 2)`, the integral of the catch's rate rule. Passing a
/// metastable edge (the contact normal through the center at a vertex)
/// would take forever; the machine nudges the fence (Section 3.1.1),
/// modelled as skipping the last [`METASTABLE_NUDGE`] of the turn. The
/// start itself is not clamped: its closeness to a divergent orientation
/// is what makes an unknown-pose catch slow.
fn log_tan(p: f64, start: bool) -> f64 {
    let q = if start {
        p.abs()
    } else {
        p.abs().max(METASTABLE_NUDGE)
    };
    (q / 2.0).tan().ln()
}

impl CatchPath {
    /// The catch from `theta0` with characteristic length `rho`; `None` on
    /// a divergent orientation (unbounded).
    pub fn new(pf: &PushFunction, theta0: f64, rho: f64) -> Option<CatchPath> {
        let j = pf.push_index(theta0)?;
        let s = &pf.stable[j];
        let (dir, total) = if angle::ccw_dist(s.angle, theta0) < angle::ccw_dist(s.angle, s.basin.1)
        {
            (-1.0, angle::ccw_dist(s.angle, theta0))
        } else {
            (1.0, angle::ccw_dist(theta0, s.angle))
        };
        let m = pf.hull.len();
        let mut path = CatchPath {
            stable: j,
            theta0,
            dir,
            turn: total,
            pieces: Vec::new(),
            arms: Vec::new(),
            rho,
        };
        let mut t = 0.0;
        let mut y = 0.0;
        let mut guard = 0;
        while t < total - 1e-15 && guard <= 2 * m + 2 {
            guard += 1;
            let theta = theta0 + dir * t;
            let v = pf.support_vertex(theta + dir * 1e-12);
            let bound = if dir > 0.0 {
                pf.normals[v]
            } else {
                pf.normals[(v + m - 1) % m]
            };
            let to_bound = if dir > 0.0 {
                angle::ccw_dist(theta, bound)
            } else {
                angle::ccw_dist(bound, theta)
            };
            let step = to_bound.max(1e-15).min(total - t);
            let d = pf.hull[v] - pf.center;
            let arm = (d.norm(), d.y.atan2(d.x));
            if t == 0.0 && angle::wrap_pi(theta - arm.1).abs() < 1e-15 {
                return None; // starting on a divergent orientation
            }
            let mut piece = CatchPiece {
                vertex: v,
                from: theta,
                turn: step,
                y0: y,
                y1: y,
                first: t == 0.0,
            };
            piece.y1 = y + path.advance(&piece, arm, step);
            y = piece.y1;
            path.pieces.push(piece);
            path.arms.push(arm);
            t += step;
        }
        Some(path)
    }

    /// The fence's advance within `piece` (arm `(rv, phi)`) when the part
    /// has turned `by` of it.
    fn advance(&self, piece: &CatchPiece, (rv, phi): (f64, f64), by: f64) -> f64 {
        let p1 = angle::wrap_pi(piece.from - phi);
        let p2 = angle::wrap_pi(piece.from + self.dir * by - phi);
        rv * (p1.cos() - p2.cos()).abs()
            + self.rho * self.rho / rv * (log_tan(p2, false) - log_tan(p1, piece.first)).abs()
    }

    /// The fence's whole advance `Y` relative to the part.
    pub fn distance(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.y1)
    }

    /// The orientation when the fence has advanced `y` (clamped to the
    /// catch), and the vertex on the fence then.
    pub fn at(&self, y: f64) -> (f64, Option<usize>) {
        let Some(k) = self.pieces.iter().position(|p| y <= p.y1) else {
            let end = self.theta0 + self.dir * self.turn;
            return (end, None);
        };
        let piece = &self.pieces[k];
        if y <= piece.y0 {
            return (piece.from, Some(piece.vertex));
        }
        // The advance grows monotonically with the turn: bisect.
        let (mut lo, mut hi) = (0.0, piece.turn);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if piece.y0 + self.advance(piece, self.arms[k], mid) < y {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (piece.from + self.dir * 0.5 * (lo + hi), Some(piece.vertex))
    }
}

/// The fence-advance distance `Y` for a catch from `theta0` to its stable
/// edge, with characteristic length `rho`, and the stable edge. `None` on a
/// divergent orientation (unbounded).
pub fn catch_distance(pf: &PushFunction, theta0: f64, rho: f64) -> Option<(usize, f64)> {
    CatchPath::new(pf, theta0, rho).map(|p| (p.stable, p.distance()))
}

/// Worst-case fence-advance distance for a catch from `theta0` (DOMAIN.md:
/// `rho` replaced by the largest distance from the center to the part).
pub fn catch_bound(pf: &PushFunction, part: &Part, theta0: f64) -> Option<f64> {
    catch_distance(pf, theta0, part.max_radius()).map(|(_, y)| y)
}

/// Reference catch, independent of the push function's basins: Euler steps
/// of the rate rule `d(theta) = p / (p^2 + rho^2) dY`, turning against the
/// sign of `r'` (the moment of the contact force), until an edge is flush
/// (`r'` changes sign). Returns the final orientation and `Y`.
pub fn catch_numeric(pf: &PushFunction, theta0: f64, rho: f64, dy: f64) -> (f64, f64) {
    catch_numeric_until(pf, theta0, rho, dy, f64::INFINITY)
}

/// [`catch_numeric`] stopped early once the fence has advanced `y_max`.
pub fn catch_numeric_until(
    pf: &PushFunction,
    theta0: f64,
    rho: f64,
    dy: f64,
    y_max: f64,
) -> (f64, f64) {
    let r1 = |th: f64| {
        let v = pf.hull[pf.support_vertex(th)] - pf.center;
        v.dot(&Vector2::new(-th.sin(), th.cos()))
    };
    let mut th = theta0;
    let mut y = 0.0;
    let s0 = r1(th).signum();
    for _ in 0..50_000_000 {
        let d = r1(th);
        if d.signum() != s0 || d == 0.0 || y >= y_max {
            break;
        }
        let p = d.abs();
        th -= s0 * p / (p * p + rho * rho) * dy;
        y += dy;
    }
    (angle::wrap_2pi(th), y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::rad;

    #[test]
    fn the_path_inverts_the_advance() {
        let part = Part::new("t", &[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let rho = rho_c(&part);
        for start in [100.0f64, 150.0, 200.0, 300.0, 350.0, 10.0] {
            let path = CatchPath::new(&pf, rad(start), rho).unwrap();
            let y = path.distance();
            // The ends, and in between the orientation moves monotonically
            // from the start to the stable edge.
            assert!(angle::circ_dist(path.at(0.0).0, rad(start)) < 1e-12);
            assert!(angle::circ_dist(path.at(y).0, pf.stable[path.stable].angle) < 1e-9);
            let mut last = 0.0;
            for k in 1..=50 {
                let (th, _) = path.at(y * k as f64 / 50.0);
                let turned = path.dir * (th - rad(start));
                assert!(turned >= last - 1e-12 && turned <= path.turn + 1e-12);
                last = turned;
            }
            // Euler steps of the rate rule reach the same orientation at
            // the same advance (half way through the catch).
            let (half, _) = path.at(y / 2.0);
            let (th, yy) = catch_numeric_until(&pf, rad(start), rho, 1e-4, y / 2.0);
            assert!((yy - y / 2.0).abs() < 1e-3, "{start}");
            assert!(
                angle::circ_dist(th, half) < 2e-3,
                "start {start}: {th} vs {half}"
            );
        }
    }

    #[test]
    fn rho_c_of_a_disk_is_two_thirds_of_its_radius() {
        let n = 2000;
        let v = crate::part::samples::jittered_ngon(n, 30.0, 0.0, 0); // a regular n-gon
        let part = Part::new("disk", &v, None).unwrap();
        assert!((rho_c(&part) - 20.0).abs() < 1e-3, "{}", rho_c(&part));
    }

    #[test]
    fn rho_c_of_a_square_by_sampling() {
        let part = Part::new(
            "sq",
            &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
            Some([3.0, 4.0]),
        )
        .unwrap();
        let n = 400;
        let mut s = 0.0;
        for i in 0..n {
            for k in 0..n {
                let x = (i as f64 + 0.5) * 10.0 / n as f64;
                let y = (k as f64 + 0.5) * 10.0 / n as f64;
                s += ((x - 3.0).powi(2) + (y - 4.0).powi(2)).sqrt();
            }
        }
        let brute = s / (n * n) as f64;
        assert!(
            (rho_c(&part) - brute).abs() < 1e-3,
            "{} vs {brute}",
            rho_c(&part)
        );
    }

    #[test]
    fn catch_distance_matches_numeric_integration() {
        let part = Part::new("t", &[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let rho = rho_c(&part);
        for start in [100.0f64, 150.0, 200.0, 300.0, 350.0, 10.0] {
            let th0 = rad(start);
            let (j, y) = catch_distance(&pf, th0, rho).unwrap();
            // Euler integration of d(theta) = p / (p^2 + rho^2) dY.
            let mut th = th0;
            let mut yy = 0.0;
            let dy = 1e-4;
            let target = pf.stable[j].angle;
            for _ in 0..10_000_000 {
                if angle::circ_dist(th, target) < 1e-6 {
                    break;
                }
                let v = pf.hull[pf.support_vertex(th)] - pf.center;
                let u1 = Vector2::new(-th.sin(), th.cos());
                let r1 = v.dot(&u1); // r'(theta)
                let p = r1.abs();
                let dth = p / (p * p + rho * rho) * dy;
                th -= r1.signum() * dth.min(angle::circ_dist(th, target));
                yy += dy;
            }
            assert!((yy - y).abs() / y < 1e-3, "start {start}: {yy} vs {y}");
        }
    }
}
