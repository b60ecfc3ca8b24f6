//! The fence's reach (issue 21): where the part is along the fence, and
//! whether the fence can let it go and catch it again.
//!
//! The planner reasons about orientations; the machine also needs the part
//! on the fence. Under the kinematic model the simulator uses:
//!
//! - a singulated part arrives with its center anywhere in
//!   `[-l/2 + r, l/2 - r]` ([`Fence::start_range`]: its whole circumscribed
//!   circle over the fence), and its initial catch turns it in place;
//! - every stage's tilt slides it to a stop, so before each push its
//!   position is known exactly for each orientation it may be in
//!   ([`Fence::at_stop`]): the interval of positions collapses to a point
//!   per orientation at the first tilt;
//! - the push turns it with the fence about the pivot; at the release the
//!   part drifts straight down the belt (without turning) while the fence
//!   turns back to 0° at the push speed; then it touches the fence at 0°
//!   and is caught, turning in place.
//!
//! [`landing`] follows one release through that model and says where it
//! goes wrong ([`Miss`]): the fence, on its way back, meets the part before
//! it is back at 0° (it would strike the part, or the part would land on a
//! moving fence: either way the free drift the plan relies on is not what
//! happens); the part is under the fence when the fence is back at 0° (the
//! belt carries it away); or some of it lies beyond a fence end (over a
//! stop) when it lands or while it turns in its catch. The least distance
//! from the part to a fence end over a plan's landings is its reach margin.
//! The planner only takes pushes whose every landing is clear
//! ([`ReachRule`]), the replay breaks a plan at the first that is not, and
//! the simulator fails a trial with the same function.

use std::cell::RefCell;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt;

use nalgebra::{Point2, Rotation2, Vector2};
use rustc_hash::FxHashMap;
use serde::Serialize;

use crate::angle::{self, deg, rad};
use crate::machine::{Machine, Pivot};
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, center_offset_from_stop};

/// The fence as the reach analysis needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fence {
    /// How it turns.
    pub pivot: Pivot,
    /// Its length, mm; the stops are at its ends, `±length / 2`.
    pub length: f64,
    /// Belt speed, mm/s.
    pub belt_speed: f64,
    /// Push (and return) speed, rad/s.
    pub push_speed: f64,
}

/// The largest distance from the center of friction to the part: the part's
/// `max_radius` (the farthest point of a polygon is a hull vertex).
pub fn max_radius(pf: &PushFunction) -> f64 {
    pf.hull_radius()
}

impl Fence {
    /// Machine `m`'s fence of length `length` (mm).
    pub fn new(m: &Machine, length: f64) -> Fence {
        Fence {
            pivot: m.pivot,
            length,
            belt_speed: m.belt_speed,
            push_speed: rad(m.push_speed_deg),
        }
    }

    /// Machine `m`'s fence for the part whose push function is `pf` (the
    /// default length is eight of its radii).
    pub fn of(m: &Machine, pf: &PushFunction) -> Fence {
        let l = if m.fence_length > 0.0 {
            m.fence_length
        } else {
            8.0 * max_radius(pf)
        };
        Fence::new(m, l)
    }

    /// Where a part of radius `r` may arrive: its center anywhere in
    /// `[-l/2 + r, l/2 - r]` along the fence, so that it is wholly over the
    /// fence in every orientation (the simulator's starts are uniform in it).
    pub fn start_range(&self, r: f64) -> (f64, f64) {
        (-self.length / 2.0 + r, self.length / 2.0 - r)
    }

    /// Where the center of a part resting on stable edge `j` against `stop`
    /// sits along the fence (from its middle).
    pub fn at_stop(&self, pf: &PushFunction, j: usize, stop: Stop) -> f64 {
        let off = center_offset_from_stop(pf, pf.stable[j].edge, stop);
        match stop {
            Stop::Right => self.length / 2.0 - off,
            Stop::Left => -self.length / 2.0 + off,
        }
    }
}

/// How a release goes wrong.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Miss {
    /// Part of the part is beyond a fence end (over its stop) when it lands
    /// or while it turns in the catch.
    OffTheEnd {
        /// The end.
        end: Stop,
        /// How far beyond it, mm.
        by_mm: f64,
    },
    /// The fence, turning back to 0°, meets the part before it is there.
    Met {
        /// The fence's angle then, degrees.
        fence_deg: f64,
    },
    /// When the fence is back at 0° the part is under it: the belt carries
    /// it away.
    Under,
}

impl Miss {
    /// What the simulator calls it.
    pub fn failure(self) -> crate::sim::Failure {
        match self {
            Miss::OffTheEnd { .. } | Miss::Under => crate::sim::Failure::OffTheFence,
            Miss::Met { .. } => crate::sim::Failure::StruckInRelease,
        }
    }
}

impl fmt::Display for Miss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Miss::OffTheEnd { end, by_mm } => write!(
                f,
                "lands {by_mm:.2} mm over the {} end of the fence",
                end.as_str()
            ),
            Miss::Met { fence_deg } => write!(
                f,
                "is met by the fence turning back, at {fence_deg:.1}°, before the fence is at 0°"
            ),
            Miss::Under => write!(
                f,
                "is under the fence when the fence is back at 0°: the belt carries it away"
            ),
        }
    }
}

/// One release through the model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReachLanding {
    /// The center's position along the fence during the push (at the stop).
    pub x_before: f64,
    /// The center's position along the fence when it lands (and through
    /// the catch).
    pub x: f64,
    /// The part's extent along the fence over the landing and the catch.
    pub extent: (f64, f64),
    /// From the part to the nearer fence end over the landing and the
    /// catch, mm (negative: beyond it).
    pub margin: f64,
    /// That end.
    pub end: Stop,
    /// What goes wrong, if anything.
    pub miss: Option<Miss>,
}

/// A part that comes down onto the fence's face while the fence is within
/// this angle of 0° (and within the landing orientation's clearance from a
/// divergent one, so that the fence's last turn cannot change the edge the
/// catch ends on) lands as on the fence at rest: the remaining turn lifts
/// it by a few percent of its distance from the pivot.
pub const SOFT_LANDING_DEG: f64 = 10.0;

/// Depth (part units) below which the fence and the part only touch.
fn touch_tol(r: f64) -> f64 {
    1e-6 * r.max(1e-9)
}

/// The release of a part resting on stable edge `j` with its center at `x`
/// along fence `fence`, pushed by `alpha` (radians): the fence turns back,
/// the part drifts down, lands and is caught. `pf` is the part's (true)
/// push function.
pub fn landing(pf: &PushFunction, fence: &Fence, j: usize, x: f64, alpha: f64) -> ReachLanding {
    Lander::new(pf).landing(fence, j, x, alpha)
}

/// [`landing`] for many releases of one part: what they share (the hull's
/// polar form, `O(n log n)` to build) is built once.
pub struct Lander<'a> {
    pf: &'a PushFunction,
    polar: Polar,
}

impl<'a> Lander<'a> {
    /// The landings of the part whose push function is `pf`.
    pub fn new(pf: &'a PushFunction) -> Lander<'a> {
        Lander {
            pf,
            polar: polar(pf),
        }
    }

    /// [`landing`].
    pub fn landing(&self, fence: &Fence, j: usize, x: f64, alpha: f64) -> ReachLanding {
        self.landing_with(fence, j, x, alpha, true)
    }

    /// [`landing`], the return's steps all taken and the hull's points
    /// tested at each unless `fast` ([`return_meets`]).
    fn landing_with(
        &self,
        fence: &Fence,
        j: usize,
        x: f64,
        alpha: f64,
        fast: bool,
    ) -> ReachLanding {
        let half = fence.length / 2.0;
        let (miss, xl, theta) = self.return_of(fence, j, x, alpha, fast);
        let (lo, hi) = catch_extent(self.pf, &self.polar, theta);
        let extent = (xl + lo, xl + hi);
        let (margin, end) = end_margin(half, extent);
        let miss = miss.or_else(|| {
            (margin < 0.0).then_some(Miss::OffTheEnd {
                end,
                by_mm: -margin,
            })
        });
        ReachLanding {
            x_before: x,
            x: xl,
            extent,
            margin,
            end,
            miss,
        }
    }

    /// Whether the release lands clear: [`Lander::landing`]'s verdict,
    /// without the catch's extent when the return goes wrong, or when the
    /// part's circumscribed circle about where it lands lies within the
    /// fence (the extent is within it, by more than the rounding of
    /// either).
    fn lands_clear(&self, fence: &Fence, j: usize, x: f64, alpha: f64) -> bool {
        let half = fence.length / 2.0;
        let (miss, xl, theta) = self.return_of(fence, j, x, alpha, true);
        if miss.is_some() {
            return false;
        }
        let r = self.polar.rmax;
        if xl.abs() + r < half - 1e-9 * r {
            return true;
        }
        let (lo, hi) = catch_extent(self.pf, &self.polar, theta);
        end_margin(half, (xl + lo, xl + hi)).0 >= 0.0
    }

    /// The release of a part resting on stable edge `j` with its center at
    /// `x` along the fence, pushed by `alpha`, up to its landing: what goes
    /// wrong on the fence's way back ([`return_meets`]), where its center
    /// lands along the fence, and its orientation relative to the fence
    /// then.
    fn return_of(
        &self,
        fence: &Fence,
        j: usize,
        x: f64,
        alpha: f64,
        fast: bool,
    ) -> (Option<Miss>, f64, f64) {
        let pf = self.pf;
        let s = pf.stable[j].angle;
        let h = self.polar.heights[j];
        let r = self.polar.rmax;
        let tol = touch_tol(r);
        // The center and the fence's origin at the release (`alpha`'s sine
        // and cosine found once).
        let sc = alpha.sin_cos();
        let center0 = fence.pivot.fence_point_sc(alpha, sc, x, h);
        let o0 = fence.pivot.fence_point_sc(alpha, sc, 0.0, 0.0);
        let hull = HullAt::new(pf, s, alpha);
        let theta = s - alpha;
        // (Only asked for when the fence meets the part.)
        let soft = || pf.divergent_clearance(theta).min(rad(SOFT_LANDING_DEG));
        let miss = return_meets(fence, (center0, o0), (&hull, r), alpha, tol, &soft, fast);
        (miss, center0.x, theta)
    }
}

/// The hull's vertices about the center in polar form, for the support
/// function's largest value over an arc of directions in `O(log n)`: their
/// directions in `[0, 2 pi)`, ascending (a convex hull about an inside
/// point turns one way), and a range-maximum table of their distances.
struct Polar {
    /// The hull's largest distance from the center ([`max_radius`]).
    rmax: f64,
    /// The center's height over each stable edge (the radius function at
    /// its orientation).
    heights: Vec<f64>,
    beta: Vec<f64>,
    /// `max[k][i]`: the largest distance of vertices `i .. i + 2^k`.
    max: Vec<Vec<f64>>,
}

fn polar(pf: &PushFunction) -> Polar {
    let mut v: Vec<(f64, f64)> = pf
        .hull
        .iter()
        .map(|p| {
            let d = p - pf.center;
            (angle::wrap_2pi(d.y.atan2(d.x)), d.norm())
        })
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let beta = v.iter().map(|p| p.0).collect();
    let mut max = vec![v.iter().map(|p| p.1).collect::<Vec<f64>>()];
    let mut w = 1;
    while 2 * w <= v.len() {
        let last = &max[max.len() - 1];
        let next = (0..=v.len() - 2 * w)
            .map(|i| last[i].max(last[i + w]))
            .collect();
        max.push(next);
        w *= 2;
    }
    Polar {
        rmax: max_radius(pf),
        heights: pf.stable.iter().map(|st| pf.radius(st.angle)).collect(),
        beta,
        max,
    }
}

impl Polar {
    /// The largest distance of vertices `lo..hi`, or `-inf` when none.
    fn range_max(&self, lo: usize, hi: usize) -> f64 {
        if lo >= hi {
            return f64::NEG_INFINITY;
        }
        let k = (usize::BITS - 1 - (hi - lo).leading_zeros()) as usize;
        self.max[k][lo].max(self.max[k][hi - (1 << k)])
    }

    /// The largest distance of the vertices whose directions lie in
    /// `[from, from + width]` (CCW).
    fn max_within(&self, from: f64, width: f64) -> f64 {
        let n = self.beta.len();
        if width >= TAU {
            return self.range_max(0, n);
        }
        let a = angle::wrap_2pi(from);
        let b = a + width;
        let lo = self.beta.partition_point(|&x| x < a);
        if b < TAU {
            self.range_max(lo, self.beta.partition_point(|&x| x <= b))
        } else {
            let hi = self.beta.partition_point(|&x| x <= b - TAU);
            self.range_max(lo, n).max(self.range_max(0, hi))
        }
    }
}

/// How far a catch's extent along the fence stays inside the nearer end
/// of a fence `2 half` long (negative: past it), and which end that is.
fn end_margin(half: f64, extent: (f64, f64)) -> (f64, Stop) {
    if half - extent.1 <= extent.0 + half {
        (half - extent.1, Stop::Right)
    } else {
        (extent.0 + half, Stop::Left)
    }
}

/// Whether the fence, turning back from `alpha` to 0° at the push speed,
/// meets the part (`hull` gives its hull points about `center0` at the release,
/// when the fence's origin is at `o0`) drifting down the belt, or leaves it
/// under itself. A part that comes down onto the fence's face within
/// `soft()` (radians) of 0° has landed.
///
/// Every step is taken, and the hull's points tested at each, when `fast`
/// is false: the reference. With `fast`, steps where the part's bounding
/// circle cannot have reached the fence's line yet are passed over (the
/// center's height over the line changes at most at
/// `v + omega (R |alpha| + D)`: belt `v`, push speed `omega`, rolling
/// radius `R`, `D` a bound on the center's distance from the fence's
/// origin over the return, so a gap `g` lasts at least `g / that`
/// seconds), and the support function settles most steps without the
/// points. The answer is the same (a test compares them).
#[allow(clippy::too_many_arguments)]
fn return_meets(
    fence: &Fence,
    (center0, o0): (Point2<f64>, Point2<f64>),
    (hull, r): (&HullAt, f64),
    alpha: f64,
    tol: f64,
    soft: &dyn Fn() -> f64,
    fast: bool,
) -> Option<Miss> {
    let half = fence.length / 2.0;
    let v = fence.belt_speed;
    let w = fence.push_speed;
    let tp = alpha.abs() / w;
    // Steps of at most 0.25° of the fence's turn and 0.5% of the part's
    // radius of drift.
    let n = ((alpha.abs() / rad(0.25)).max(v * tp / (0.005 * r)))
        .ceil()
        .clamp(1.0, 100_000.0) as usize;
    let rolling = match fence.pivot {
        Pivot::Fixed => 0.0,
        Pivot::Rolling { radius } => radius,
    };
    // The fence's origin and the part's center in its frame at angle `a`.
    let frame = |a: f64, p: Point2<f64>| {
        let (sn, cs) = a.sin_cos();
        let o = fence.pivot.fence_point_sc(a, (sn, cs), 0.0, 0.0);
        let d = p - o;
        (d.x * cs + d.y * sn, -d.x * sn + d.y * cs, sn, cs)
    };
    let reach = (center0 - o0).norm() + (v + w * rolling * alpha.abs()) * tp;
    let rate = v + w * (rolling * alpha.abs() + reach);
    // The height's second derivative: with `c` the center and `o` the
    // fence's origin, the height over the fence's line is
    // `w = -c_x sin a + c_y cos a + R (1 - cos a)` (`R` the rolling radius,
    // 0 for a fixed joint), so `w' = s omega (u - R a) - v cos a` (`u` the
    // center along the fence, `s` the sign of the push) and
    // `w'' = -omega^2 (w - R) - 2 s omega v sin a`, at most `curve`.
    let curve = w * w * (reach + rolling) + 2.0 * w * v;
    let dt = tp / n as f64;
    let mut pts: Option<Vec<Vector2<f64>>> = None;
    let mut uw: Vec<(f64, f64)> = Vec::new();
    // Whether the part was wholly on the fence's face side at the last step.
    let mut above = true;
    let mut k = 1;
    while k <= n {
        let t = tp * k as f64 / n as f64;
        let a = alpha - alpha.signum() * w * t;
        let a = if k == n { 0.0 } else { a };
        let c = center0 - Vector2::new(0.0, v * t);
        let (uc, wc, sn, cs) = frame(a, c);
        if wc - r > tol || uc.abs() - r >= half {
            above = wc - r > tol || above;
            // Steps the gap surely lasts through (with a margin for
            // rounding) all take this branch with the gap still open.
            let gap = wc - r - tol;
            let ahead = if fast && gap > 0.0 && rate > 0.0 {
                // By the height's rate, and by its slope and curvature
                // (`gap + w' tau - curve tau^2 / 2 > 0`): the farther.
                let slope = alpha.signum() * w * (uc - rolling * a) - v * cs;
                let bent = lasts(gap - 1e-9 * r, slope, curve);
                (0.9 * (gap / rate).max(bent) / dt).floor().min(n as f64) as usize
            } else {
                0
            };
            k += 1 + ahead;
            continue;
        }
        // The hull's extremes in the fence's frame, from its support
        // function: its lowest and highest points over the fence's line and
        // its extent along it. Where they settle the step (each comparison
        // clear by more than the rounding between the two ways of computing
        // them), the hull's points would say the same (a test compares
        // them); the points decide the rest.
        let eps = 1e-9 * r;
        let wmin = wc - hull.support(a, (sn, cs));
        if fast && wmin > tol + eps {
            above = true;
            // Steps the hull's lowest point surely stays above the line
            // through (by more than the margin): its height has the
            // center's slope and curvature, less the support's turn, at
            // most `omega r`.
            let slope = alpha.signum() * w * (uc - rolling * a) - v * cs - w * r;
            let ahead = (0.9 * lasts(wmin - tol - 2.0 * eps, slope, curve) / dt)
                .floor()
                .min(n as f64) as usize;
            k += 1 + ahead;
            continue;
        }
        if fast {
            let [opposite, left, right] = hull.across(a, (sn, cs));
            let wmax = wc + opposite;
            let (umin, umax) = (uc - left, uc + right);
            let clear = |x: f64, y: f64| (x - y).abs() > eps;
            let crosses = wmin < -tol && wmax > tol;
            let settled = clear(wmin, -tol)
                && clear(wmax, tol)
                // A crossing's chord lies within the hull's extent: within
                // the fence's, it is over the fence.
                && (!crosses || (umax < half - eps && umin > -half + eps))
                && (k != n || wmax > tol || (clear(umin, half) && clear(umax, -half)));
            if settled {
                if crosses {
                    if above && a.abs() <= soft() {
                        return None;
                    }
                    return Some(Miss::Met { fence_deg: deg(a) });
                }
                above = wmin >= -tol;
                if k == n && wmax <= tol && umin < half && umax > -half {
                    return Some(Miss::Under);
                }
                k += 1;
                continue;
            }
            // The fence's line crosses the hull, but the hull's extent
            // along it does not say whether within the fence: the chord
            // does, from the two edges the line crosses (what the points
            // below would find, to the bit, when those edges' ends are
            // clear of the line).
            if clear(wmin, -tol)
                && clear(wmax, tol)
                && wmin < -tol
                && wmax > tol
                && let Some((ulo, uhi)) = chord(hull, a, (uc, wc, sn, cs), eps)
            {
                if ulo < half && uhi > -half {
                    if above && a.abs() <= soft() {
                        return None;
                    }
                    return Some(Miss::Met { fence_deg: deg(a) });
                }
                above = false;
                k += 1;
                continue;
            }
        }
        // The hull in the fence's frame: the part meets the fence when the
        // fence's line crosses it within the fence.
        let (mut wmin, mut wmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut ulo, mut uhi) = (f64::INFINITY, f64::NEG_INFINITY);
        let pts = pts.get_or_insert_with(|| hull.points());
        let m = pts.len();
        uw.clear();
        uw.extend(
            pts.iter()
                .map(|p| (uc + p.x * cs + p.y * sn, wc - p.x * sn + p.y * cs)),
        );
        // Each edge (a point and the next, the last with the first), without
        // a division per point.
        for (i, &(u0, w0)) in uw.iter().enumerate() {
            wmin = wmin.min(w0);
            wmax = wmax.max(w0);
            let (u1, w1) = uw[if i + 1 == m { 0 } else { i + 1 }];
            if w0 == 0.0 && w1 == 0.0 {
                ulo = ulo.min(u0.min(u1));
                uhi = uhi.max(u0.max(u1));
            } else if (w0 <= 0.0) != (w1 <= 0.0) || w0 == 0.0 {
                let u = u0 + (u1 - u0) * (-w0) / (w1 - w0);
                ulo = ulo.min(u);
                uhi = uhi.max(u);
            }
        }
        let crosses = wmin < -tol && wmax > tol && ulo < half && uhi > -half;
        if crosses {
            if above && a.abs() <= soft() {
                return None;
            }
            return Some(Miss::Met { fence_deg: deg(a) });
        }
        above = wmin >= -tol;
        if k == n && wmax <= tol {
            // Wholly on the belt's side of the fence at 0°, within its
            // length: it will never touch it.
            let (xlo, xhi) = uw
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p.0), h.max(p.0))
                });
            if xlo < half && xhi > -half {
                return Some(Miss::Under);
            }
        }
        k += 1;
    }
    None
}

/// The hull about the center at a release of the part resting on a stable
/// edge at orientation `s`, pushed by `alpha`: its points, and its support
/// toward the fence's line at a fence angle.
struct HullAt<'h> {
    pf: &'h PushFunction,
    rot: Rotation2<f64>,
    /// The part's orientation relative to the fence at the release.
    theta: f64,
    /// `theta`'s sine and cosine.
    sc: (f64, f64),
}

impl<'h> HullAt<'h> {
    fn new(pf: &'h PushFunction, s: f64, alpha: f64) -> HullAt<'h> {
        let theta = s - alpha;
        HullAt {
            pf,
            rot: Rotation2::new(alpha - FRAC_PI_2 - s),
            theta,
            sc: theta.sin_cos(),
        }
    }

    /// Point `i` (built only when the support function cannot settle a
    /// step of the return).
    fn point(&self, i: usize) -> Vector2<f64> {
        self.rot * (self.pf.hull[i] - self.pf.center)
    }

    /// All of them, in order.
    fn points(&self) -> Vec<Vector2<f64>> {
        (0..self.pf.hull.len()).map(|i| self.point(i)).collect()
    }

    /// The one lowest toward the fence's line at fence angle `a`.
    fn lowest(&self, a: f64) -> usize {
        self.pf.support_vertex(self.theta + a)
    }

    /// The relative orientation at fence angle `a` with its sine and
    /// cosine, from `a`'s (`sa`, `ca`) and theta's by the sum of angles:
    /// within rounding of the direct ones, far below the margins the
    /// supports are compared with.
    fn relative(&self, a: f64, (sa, ca): (f64, f64)) -> (f64, f64, f64) {
        let (st, ct) = self.sc;
        (self.theta + a, st * ca + ct * sa, ct * ca - st * sa)
    }

    /// The hull's reach toward the fence's line at fence angle `a` (sine
    /// and cosine `sc`): its support in the part's orientation relative to
    /// the fence then.
    fn support(&self, a: f64, sc: (f64, f64)) -> f64 {
        let (th, sn, cs) = self.relative(a, sc);
        self.pf.radius_along(th, (cs, sn))
    }

    /// Its support opposite that and to either side along the fence.
    fn across(&self, a: f64, sc: (f64, f64)) -> [f64; 3] {
        let (th, sn, cs) = self.relative(a, sc);
        [
            self.pf.radius_along(th + PI, (-cs, -sn)),
            self.pf.radius_along(th - FRAC_PI_2, (sn, -cs)),
            self.pf.radius_along(th + FRAC_PI_2, (-sn, cs)),
        ]
    }
}

/// Where the fence's line at angle `a` crosses the hull (its frame's
/// origin at `(uc, wc)` from the hull's, `(sn, cs)` the angle's sine and
/// cosine): the chord's ends along the fence, by bisection of the hull's
/// two chains between its lowest and highest points (the height over the
/// line rises along one and falls along the other). The scan of every
/// edge finds the same two edges, and so the same ends to the bit, when
/// their points are clear of the line by `eps` (far more than the
/// rounding of the heights); `None` when they are not.
fn chord(
    hull: &HullAt,
    a: f64,
    (uc, wc, sn, cs): (f64, f64, f64, f64),
    eps: f64,
) -> Option<(f64, f64)> {
    let m = hull.pf.hull.len();
    let uw = |i: usize| {
        let p = hull.point(i % m);
        (uc + p.x * cs + p.y * sn, wc - p.x * sn + p.y * cs)
    };
    let (lo, hi) = (hull.lowest(a), hull.lowest(a + PI));
    if m < 3 || lo == hi || uw(lo).1 >= -eps || uw(hi).1 <= eps {
        return None;
    }
    // The first point of the chain from `from` (`len` edges on) whose
    // height is above the line (`up`) or not: the crossing edge ends there.
    let crossing = |from: usize, len: usize, up: bool| {
        let (mut l, mut h) = (1, len);
        while l < h {
            let mid = (l + h) / 2;
            if (uw(from + mid).1 > 0.0) == up {
                h = mid;
            } else {
                l = mid + 1;
            }
        }
        let (p0, p1) = (uw(from + l - 1), uw(from + l));
        (p0.1.abs() > eps && p1.1.abs() > eps && (p0.1 <= 0.0) != (p1.1 <= 0.0))
            .then(|| p0.0 + (p1.0 - p0.0) * (-p0.1) / (p1.1 - p0.1))
    };
    let u1 = crossing(lo, (hi + m - lo) % m, true)?;
    let u2 = crossing(hi, (lo + m - hi) % m, false)?;
    Some((u1.min(u2), u1.max(u2)))
}

/// How long a gap `gap > 0` surely lasts when it changes at `slope` now
/// and its rate at most by `curve` a second: the positive root of
/// `gap + slope t - curve t^2 / 2` (0 without a bound on the curvature).
fn lasts(gap: f64, slope: f64, curve: f64) -> f64 {
    if gap <= 0.0 || curve <= 0.0 {
        return 0.0;
    }
    (slope + (slope * slope + 2.0 * curve * gap).sqrt()) / curve
}

/// The part's extent along the fence (relative to its center) from relative
/// orientation `theta` through its catch to the stable edge it ends on: the
/// orientation sweeps the interval between them within their basin.
fn catch_extent(pf: &PushFunction, polar: &Polar, theta: f64) -> (f64, f64) {
    let (from, width) = match pf.push_index(theta) {
        Some(j) => {
            let st = &pf.stable[j];
            if angle::ccw_dist(st.angle, theta) < angle::ccw_dist(st.angle, st.basin.1) {
                (st.angle, angle::ccw_dist(st.angle, theta))
            } else {
                (theta, angle::ccw_dist(theta, st.angle))
            }
        }
        None => (theta, 0.0),
    };
    // At relative orientation phi the world's +x is the part frame's
    // direction phi + pi/2 (DOMAIN.md's theta: the fence's normal in the part
    // frame); the extent is the support function there and opposite.
    let hi = support_over(pf, polar, from + FRAC_PI_2, width);
    let lo = -support_over(pf, polar, from - FRAC_PI_2, width);
    (lo, hi)
}

/// The largest support value of the hull about its center over the
/// directions `[from, from + width]` (CCW): at an end of the arc, or at a
/// vertex whose direction lies within it (where the support is the
/// vertex's distance). `O(log n)`; [`tests::support_over_slow`] is the
/// per-vertex reference.
fn support_over(pf: &PushFunction, polar: &Polar, from: f64, width: f64) -> f64 {
    pf.radius(from)
        .max(pf.radius(from + width))
        .max(polar.max_within(from, width))
}

/// The planner's filter: a push is an action the machine can take from a
/// state only when every orientation the part may be in lands clear.
/// Verdicts are kept by push, one row of stable edges each (the
/// representative pushes repeat across states).
pub struct ReachRule<'a> {
    lander: Lander<'a>,
    fence: Fence,
    /// Where the part's center is on the fence, resting on each stable
    /// edge against the right and the left stop ([`Fence::at_stop`]).
    at_stop: Vec<[f64; 2]>,
    /// Each push's row in `verdicts`.
    rows: RefCell<FxHashMap<u64, usize>>,
    /// Per push, per stable edge: not known yet, clear, or not.
    verdicts: RefCell<Vec<Verdict>>,
}

#[derive(Clone, Copy, PartialEq)]
enum Verdict {
    Unknown,
    Clear,
    Missed,
}

impl<'a> ReachRule<'a> {
    /// The rule for `pf` on `fence`.
    pub fn new(pf: &'a PushFunction, fence: Fence) -> ReachRule<'a> {
        let at_stop = (0..pf.stable.len())
            .map(|j| [Stop::Right, Stop::Left].map(|st| fence.at_stop(pf, j, st)))
            .collect();
        ReachRule {
            lander: Lander::new(pf),
            fence,
            at_stop,
            rows: RefCell::new(FxHashMap::default()),
            verdicts: RefCell::new(Vec::new()),
        }
    }

    /// The fence.
    pub fn fence(&self) -> &Fence {
        &self.fence
    }

    /// Push `alpha`'s row of verdicts (a new one of unknowns when first
    /// asked).
    fn row(&self, alpha: f64) -> usize {
        let m = self.lander.pf.stable.len();
        *self
            .rows
            .borrow_mut()
            .entry(alpha.to_bits())
            .or_insert_with(|| {
                let mut v = self.verdicts.borrow_mut();
                let at = v.len();
                v.resize(at + m, Verdict::Unknown);
                at
            })
    }

    /// Whether stable edge `j` pushed by `alpha` lands clear, with
    /// `alpha`'s row at `row`.
    fn clear_at(&self, row: usize, j: usize, alpha: f64) -> bool {
        let known = self.verdicts.borrow()[row + j];
        if known != Verdict::Unknown {
            return known == Verdict::Clear;
        }
        let x = match super::tilt_for_push(alpha).stop() {
            Stop::Right => self.at_stop[j][0],
            Stop::Left => self.at_stop[j][1],
        };
        let ok = self.lander.lands_clear(&self.fence, j, x, alpha);
        self.verdicts.borrow_mut()[row + j] = if ok { Verdict::Clear } else { Verdict::Missed };
        ok
    }

    /// Whether stable edge `j` pushed by `alpha` (from the stop the push
    /// needs) lands clear.
    pub fn edge_ok(&self, j: usize, alpha: f64) -> bool {
        self.clear_at(self.row(alpha), j, alpha)
    }

    /// Whether every member of the classes in `state` lands clear.
    pub fn ok(&self, state: &[usize], alpha: f64) -> bool {
        let q = self.lander.pf.classes();
        let m = self.lander.pf.stable.len();
        let row = self.row(alpha);
        state.iter().all(|&c| {
            (c..m)
                .step_by(q.max(1))
                .all(|j| self.clear_at(row, j, alpha))
        })
    }
}

/// Where a plan's landings come closest to a fence end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReachMargin {
    /// The least distance, mm (negative: beyond the end).
    pub margin_mm: f64,
    /// At this stage (0-based).
    pub stage: usize,
    /// For the part resting on this stable edge before the stage.
    pub stable: usize,
    /// The end.
    pub end: Stop,
}

/// The least margin over a plan's landings (`stages[k]` the landings of
/// stage `k`, by stable edge), or `None` for a plan without stages.
pub fn least_margin(stages: &[Vec<(usize, ReachLanding)>]) -> Option<ReachMargin> {
    let mut best: Option<ReachMargin> = None;
    for (k, st) in stages.iter().enumerate() {
        for &(j, l) in st {
            if best.is_none_or(|b| l.margin < b.margin_mm) {
                best = Some(ReachMargin {
                    margin_mm: l.margin,
                    stage: k,
                    stable: j,
                    end: l.end,
                });
            }
        }
    }
    best
}

/// Whether the fence of `opts.machine` can make every release of `plan`
/// (from every orientation possible before each stage).
pub fn plan_ok(pf: &PushFunction, plan: &super::Plan, opts: &super::PlanOptions) -> bool {
    let rule = ReachRule::new(pf, Fence::of(&opts.machine, pf));
    plan.stages.iter().all(|s| rule.ok(&s.before, s.push))
}

/// Why no plan the fence can execute exists under `opts` although one of
/// `free_len` stages exists on orientations alone, and which machine change
/// would give one: a longer fence (the shortest that works, to 1 mm), a
/// rolling pivot (the smallest radius of those tried), a slower belt, a
/// narrower push range or minimum range 0. `plan_len` plans under other options.
/// `proven`: the planner searched every plan (else a quick search found
/// none, and the text says so).
pub fn explain(
    pf: &PushFunction,
    opts: &super::PlanOptions,
    free_len: usize,
    proven: bool,
    plan_len: impl Fn(&super::PlanOptions) -> Option<usize>,
) -> String {
    use super::PlanOptions;
    let m = &opts.machine;
    let fence = Fence::of(m, pf);
    let l = fence.length;
    let r = max_radius(pf);
    let with_len = |len: f64| PlanOptions {
        machine: Machine {
            fence_length: len,
            ..m.clone()
        },
        ..opts.clone()
    };
    let mut ways: Vec<String> = Vec::new();
    // A longer fence: the first of a geometric series that works, then
    // bisected down to 1 mm.
    let mut prev = l;
    for k in 1..=12 {
        let len = l * 1.25f64.powi(k);
        if let Some(n) = plan_len(&with_len(len)) {
            let (mut lo, mut hi, mut best) = (prev, len, n);
            while hi - lo > 1.0 {
                let mid = 0.5 * (lo + hi);
                match plan_len(&with_len(mid)) {
                    Some(n) => {
                        hi = mid;
                        best = n;
                    }
                    None => lo = mid,
                }
            }
            ways.push(format!(
                "a fence of at least {:.0} mm (now {l:.0} mm; {})",
                hi.ceil(),
                super::stages_word(best)
            ));
            break;
        }
        prev = len;
    }
    // A rolling pivot on this fence.
    for f in [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0] {
        let radius = f * r;
        let o = PlanOptions {
            machine: Machine {
                pivot: Pivot::Rolling { radius },
                fence_length: l,
                ..m.clone()
            },
            ..opts.clone()
        };
        if let Some(n) = plan_len(&o) {
            ways.push(format!(
                "a rolling pivot of radius {radius:.1} mm ({})",
                super::stages_word(n)
            ));
            break;
        }
    }
    // A slower belt: the part drifts less while the fence turns back.
    for f in [0.5, 0.25, 0.1, 0.05] {
        let o = PlanOptions {
            machine: Machine {
                belt_speed: m.belt_speed * f,
                fence_length: l,
                ..m.clone()
            },
            ..opts.clone()
        };
        if let Some(n) = plan_len(&o) {
            ways.push(format!(
                "a belt of {} mm/s ({})",
                (m.belt_speed * f * 1e3).round() / 1e3,
                super::stages_word(n)
            ));
            break;
        }
    }
    if opts.push_range_deg[1] - opts.push_range_deg[0] > 180.0 {
        let o = PlanOptions {
            push_range_deg: [-90.0, 90.0],
            ..opts.clone()
        };
        if let Some(n) = plan_len(&o) {
            ways.push(format!("pushes in (-90°, 90°) ({})", super::stages_word(n)));
        }
    }
    if opts.min_range_deg > 0.0 {
        let o = PlanOptions {
            min_range_deg: 0.0,
            ..opts.clone()
        };
        if let Some(n) = plan_len(&o) {
            ways.push(format!("minimum range 0° ({})", super::stages_word(n)));
        }
    }
    let miss = format!(
        "a release that lands the part off the {l:.0} mm fence, is met by the fence turning back, or leaves the part under it"
    );
    let why = if proven {
        format!(
            "on orientations alone the shortest plan has {}, but every plan has {miss}",
            super::stages_word(free_len)
        )
    } else {
        format!(
            "the shortest plan on orientations alone ({}) has {miss}",
            super::stages_word(free_len)
        )
    };
    let head = if proven {
        "no plan this machine can execute"
    } else {
        "a quick search found no plan this machine can execute (planning with those options searches them all)"
    };
    if ways.is_empty() {
        format!(
            "{head}, and none with a fence up to {:.0} mm, a rolling pivot up to {:.0} mm, a slower belt or a narrower push range; {why}",
            l * 1.25f64.powi(12),
            4.0 * r
        )
    } else {
        format!("{head}; one exists with {}; {why}", ways.join(", or "))
    }
}

/// The reach of a replayed plan for reports (`plan`, `check`, JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReachOut {
    /// The fence's length, mm.
    pub fence_length: f64,
    /// The least distance from the part to a fence end at any landing
    /// (through its catch), mm; negative: beyond the end.
    pub margin: f64,
    /// Where: the stage (1-based).
    pub stage: usize,
    /// The orientation the part is released from, degrees.
    pub orientation_deg: f64,
    /// The fence end it comes closest to.
    pub end: Stop,
}

impl ReachOut {
    /// The summary of `trace` (`None` without stages or without a fence).
    pub fn of(trace: &super::replay::Trace, pf: &PushFunction) -> Option<ReachOut> {
        let fence = trace.fence?;
        let m = trace.reach_margin()?;
        let r = |x: f64| (x * 1e6).round() / 1e6;
        Some(ReachOut {
            fence_length: r(fence.length),
            margin: r(m.margin_mm),
            stage: m.stage + 1,
            orientation_deg: crate::angle::out_deg(pf.stable[m.stable].angle),
            end: m.end,
        })
    }

    /// One line of text: `fence reach: the closest landing is 12.300 mm
    /// from the left end of the 255.0 mm fence (stage 2, from 45.000°)`.
    pub fn line(&self, units: &str) -> String {
        format!(
            "fence reach: the closest landing is {:.3} {units} from the {} end of the {:.1} {units} fence (stage {}, from {:.3}°)",
            self.margin,
            self.end.as_str(),
            self.fence_length,
            self.stage,
            self.orientation_deg
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;
    use crate::part::samples::jittered_ngon;

    /// The support over an arc, vertex by vertex: a vertex whose direction
    /// lies in the arc reaches its distance, another one its projection on
    /// the nearer end (the reference for [`support_over`]).
    pub(super) fn support_over_slow(pf: &PushFunction, from: f64, width: f64) -> f64 {
        let (s0, c0) = from.sin_cos();
        let (s1, c1) = (from + width).sin_cos();
        pf.hull
            .iter()
            .map(|p| {
                let d = p - pf.center;
                let n = d.norm();
                if n == 0.0 {
                    0.0
                } else if angle::ccw_dist(from, d.y.atan2(d.x)) <= width {
                    n
                } else {
                    (d.x * c0 + d.y * s0).max(d.x * c1 + d.y * s1)
                }
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn the_support_over_an_arc_is_the_vertex_by_vertex_maximum() {
        let mut checked = 0;
        for seed in 0..40 {
            let n = [3, 5, 8, 40, 300][seed as usize % 5];
            let v = jittered_ngon(n, 40.0, 0.6, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let Ok(pf) = PushFunction::from_part(&part) else {
                continue;
            };
            let polar = polar(&pf);
            for i in 0..60 {
                // Arcs from every quarter of the circle, from a sliver to
                // more than half of it, some across 0 and 2 pi.
                let from = -7.0 + 0.37 * i as f64 + 0.011 * seed as f64;
                for width in [0.0, 1e-3, 0.2, 1.1, 2.5, 3.5, 6.2] {
                    let fast = support_over(&pf, &polar, from, width);
                    let slow = support_over_slow(&pf, from, width);
                    assert!(
                        (fast - slow).abs() <= 1e-9 * slow.abs().max(1.0),
                        "seed {seed} from {from} width {width}: {fast} vs {slow}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
    }

    #[test]
    fn the_support_function_is_the_hulls_lowest_point_over_the_fence() {
        // What `return_meets` reads from `support`: the least height of the
        // hull's points (as `Lander::return_of` turns them) over the fence's
        // line at each fence angle on the way back.
        let mut n = 0;
        for seed in 0..30u64 {
            let v = jittered_ngon(3 + seed as usize % 9, 30.0, 0.8, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            let r = max_radius(&pf);
            for j in 0..pf.stable.len() {
                let s = pf.stable[j].angle;
                for i in 0..19 {
                    let alpha = rad(-171.0 + 19.0 * i as f64);
                    let rot = Rotation2::new(alpha - FRAC_PI_2 - s);
                    let pts: Vec<Vector2<f64>> =
                        pf.hull.iter().map(|p| rot * (p - pf.center)).collect();
                    for t in 0..=10 {
                        let a = alpha * (1.0 - t as f64 / 10.0);
                        let (sn, cs) = a.sin_cos();
                        let lowest = pts
                            .iter()
                            .map(|p| -p.x * sn + p.y * cs)
                            .fold(f64::INFINITY, f64::min);
                        let depth = pf.radius(s - alpha + a);
                        assert!((lowest + depth).abs() < 1e-9 * r, "{lowest} vs {depth}");
                        n += 1;
                    }
                }
            }
        }
        assert!(n > 1000);
    }

    #[test]
    fn the_chords_bisection_finds_the_scans_ends() {
        // The chord of random lines through near-circles' and polygons'
        // hulls, by bisection and by the scan of every edge (the return's
        // reference): the same ends, to the bit, whenever the bisection
        // answers, and it answers for most lines.
        let (mut answered, mut lines) = (0, 0);
        for seed in 0..24u64 {
            let v = if seed % 2 == 0 {
                crate::part::samples::wobbly_circle(60 + 20 * seed as usize, 5, seed)
            } else {
                jittered_ngon(3 + seed as usize % 9, 30.0, 0.8, seed)
            };
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            let r = max_radius(&pf);
            let mut g = crate::part::samples::Lcg::new(seed);
            for _ in 0..200 {
                let (alpha, s) = (g.next_f64() * 6.0 - 3.0, pf.stable[0].angle);
                let a = g.next_f64() * 3.0 - 1.5;
                let (sn, cs) = a.sin_cos();
                let (uc, wc) = (r * (g.next_f64() - 0.5), r * (1.6 * g.next_f64() - 0.8));
                let hull = HullAt::new(&pf, s, alpha);
                // The scan, as the return's reference does it.
                let uw: Vec<(f64, f64)> = hull
                    .points()
                    .iter()
                    .map(|p| (uc + p.x * cs + p.y * sn, wc - p.x * sn + p.y * cs))
                    .collect();
                let m = uw.len();
                let (mut ulo, mut uhi) = (f64::INFINITY, f64::NEG_INFINITY);
                for (i, &(u0, w0)) in uw.iter().enumerate() {
                    let (u1, w1) = uw[(i + 1) % m];
                    if (w0 <= 0.0) != (w1 <= 0.0) || w0 == 0.0 {
                        let u = u0 + (u1 - u0) * (-w0) / (w1 - w0);
                        ulo = ulo.min(u);
                        uhi = uhi.max(u);
                    }
                }
                let crossed = ulo.is_finite();
                lines += usize::from(crossed);
                if let Some(c) = chord(&hull, a, (uc, wc, sn, cs), 1e-9 * r) {
                    assert!(
                        crossed,
                        "seed {seed}: a chord where the line misses the hull"
                    );
                    assert_eq!(c, (ulo, uhi), "seed {seed} alpha {alpha} a {a}");
                    answered += 1;
                }
            }
        }
        assert!(answered * 10 > lines * 9, "{answered} of {lines}");
    }

    #[test]
    fn the_fast_return_changes_no_landing() {
        // Skipped steps and steps the support function settles against the
        // reference, which tests the hull's points at every step: every
        // kind of landing must occur, and on short fences too, where a
        // crossing's chord runs past a fence end.
        let mut kinds = [0usize; 4];
        for seed in 0..48u64 {
            // (The last ones near-circles of many points, whose chords
            // the bisection finds.)
            let v = if seed < 40 {
                jittered_ngon(3 + seed as usize % 9, 30.0, 0.8, seed)
            } else {
                crate::part::samples::wobbly_circle(
                    120 + 40 * (seed as usize % 3),
                    5 + seed as usize % 4,
                    seed,
                )
            };
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            for (k, pivot) in [Pivot::Fixed, Pivot::Rolling { radius: 12.0 }]
                .into_iter()
                .enumerate()
            {
                let m = Machine {
                    pivot,
                    belt_speed: [20.0, 60.0][(seed as usize + k) % 2],
                    ..Machine::default()
                };
                let lander = Lander::new(&pf);
                for length in [2.2, 4.0, 8.0] {
                    let fence = Fence::new(&m, length * max_radius(&pf));
                    for j in 0..pf.stable.len() {
                        for i in 0..37 {
                            let alpha = rad(-180.0 + 10.0 * i as f64 + 0.37);
                            let stop = crate::plan::tilt_for_push(alpha).stop();
                            let x = fence.at_stop(&pf, j, stop);
                            let a = lander.landing_with(&fence, j, x, alpha, false);
                            let b = lander.landing_with(&fence, j, x, alpha, true);
                            assert_eq!(a, b, "seed {seed} edge {j} push {i} length {length}");
                            assert_eq!(
                                lander.lands_clear(&fence, j, x, alpha),
                                a.miss.is_none(),
                                "seed {seed} edge {j} push {i} length {length}"
                            );
                            kinds[match a.miss {
                                None => 0,
                                Some(Miss::Met { .. }) => 1,
                                Some(Miss::Under) => 2,
                                Some(Miss::OffTheEnd { .. }) => 3,
                            }] += 1;
                        }
                    }
                }
            }
        }
        let total: usize = kinds.iter().sum();
        assert!(
            kinds.iter().all(|&n| n > 0) && kinds[1] > total / 20,
            "clear, met, under, off the end: {kinds:?}"
        );
    }
}
