//! Stable pushes (the paper's Section 3.1.3, Figures 7-10): for which
//! motions of the part relative to the belt do the fence and the stop hold
//! the part fixed, whatever the pressure distribution?
//!
//! A [`PushConfig`] is the part resting on a stable edge against a stop, in
//! that stop's fence frame ([`fence_map`]: the resting edge on `y = 0`, the
//! center at `(0, h)`, the stop on the `+x` side). Its contacts are
//! frictionless: the two ends of the resting edge push along `+y`, the stop
//! pushes along `-x` at the part's extreme point (both ends, when a whole
//! edge of the part touches it). Their nonnegative combinations are the
//! contact wrench cone `W = {w : a_k . w <= 0}`, one row `a_k` per facet
//! ([`Facet`]).
//!
//! A motion relative to the belt is a rotation with sense `sigma` (+1 CCW)
//! about a center `q`. A unit of pressure at support point `x` then needs
//! the contact wrench `w_q(x) = (t, (x - c) x t)`, `t = sigma z x (x - q) /
//! |x - q|` (it opposes the belt friction on the part). `q` is in
//! `V_stable` when, for every pressure distribution with center `c`, the
//! total lies in `W`:
//!
//! - [`PushConfig::exact_value`]: for each facet the largest `a_k . sum
//!   lambda_i w_q(x_i)` over distributions `lambda` on the support points
//!   with mean `c` — a small linear program ([`lp`](super::lp)). The
//!   support points are the corners of the part's pieces of a square grid
//!   ([`sample_cells`]), so this is exact for distributions on those points
//!   and optimistic for the part.
//! - [`PushConfig::strict_test`]: the same program on values raised by what
//!   the part's unsampled area can add ([`PushConfig::strict_values`]: a
//!   curvature bound per cell, the largest value of any direction next to
//!   the rotation center), with cells a quarter the size where that decides:
//!   stable for every distribution on the part. [`PushConfig::stable`] uses
//!   it.
//! - [`PushConfig::conservative`]: a sufficient test after Lynch and Mason's
//!   procedure STABLE, which needs only that the support lies within `r` (the
//!   largest radius) of `c` and has its mean there. Every facet is "the
//!   moment about the point `p` where two contact lines cross has a sign",
//!   or, for parallel contact lines, "the force along a direction has a
//!   sign". Writing `u(x)` for the unit vector from `q` to `x`, the moment
//!   about `p` is `sigma * sum lambda (x - p) . u(x)`, and the bounds are:
//!   - *perpendicular bisector*: `sum lambda (x - p) . u = sum lambda |x - q|
//!     + (q - p) . sum lambda u >= |c - q| - |q - p|`, so a nonnegative
//!     moment is guaranteed when `q` is on `p`'s side of the perpendicular
//!     bisector of `p` and `c`;
//!   - *tip line*: with `D = |c - q| > r`, every `u(x)` is within `delta =
//!     asin(r / D)` of `u_c = u(c)`, so `sum lambda (x - p) . u` is within
//!     `(r + |c - p|) 2 sin(delta / 2)` of `(c - p) . u_c`: the sign is
//!     guaranteed once `q` is far enough beyond the line through `c` (about
//!     `r^2 / |c - p| + r`, Lynch and Mason's `r^2 / p`);
//!   - *friction-cone band*: a force facet holds pointwise when the whole
//!     part is on one side of the line through `q` along the facet's
//!     direction (`q` outside the band the part sweeps), or by the tip bound
//!     on the mean direction.
//!
//!   Both tests see the same contacts, so the exact region always contains
//!   the conservative one (a property test checks it).

use nalgebra::{Point2, Vector2};

use super::PushFunction;
use super::lp::{CenteredMax, basis_weights, max_centered_mean, max_centered_mean_warm};
use super::tilt::{Stop, fence_map};
use crate::part::Part;

/// How far above zero a facet's worst value may be and still count as
/// stable (rounding, in a wrench space of unit-size forces).
pub const STABLE_TOL: f64 = 1e-9;

/// Exact-test answers each thread remembers (then it starts afresh).
const MEMO_SIZE: usize = 1 << 16;

thread_local! {
    static MEMO: std::cell::RefCell<rustc_hash::FxHashMap<(u64, u64, u64, u64), bool>> =
        std::cell::RefCell::new(rustc_hash::FxHashMap::default());
}

/// A configuration's identity for the memo: every one built gets its own
/// (clones share it, as they share their content); it takes no part in
/// comparisons.
#[derive(Debug, Clone, Copy)]
struct Id(u64);

impl Id {
    fn fresh() -> Id {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        Id(NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
    }
}

impl PartialEq for Id {
    fn eq(&self, _: &Id) -> bool {
        true
    }
}

/// Interior grid points of the default support sampling (boundary points
/// come on top, at the same spacing).
pub const SUPPORT_GRID: usize = 120;

/// A frictionless point contact on the part: where, and the direction it
/// pushes the part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point, fence frame.
    pub point: Point2<f64>,
    /// Unit direction of the force on the part.
    pub normal: Vector2<f64>,
}

/// One facet of the contact wrench cone, as geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Facet {
    /// The contact force never has a positive component along `dir`.
    Force {
        /// Unit direction.
        dir: Vector2<f64>,
    },
    /// `sign * (moment about p) <= 0` for every contact wrench.
    Moment {
        /// Where the two contact lines of the facet cross.
        about: Point2<f64>,
        /// +1 or -1.
        sign: f64,
    },
}

/// A part resting on a stable edge against a stop, ready for stable-push
/// analysis (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PushConfig {
    /// Hull edge on the fence.
    pub edge: usize,
    /// The stop it rests against.
    pub stop: Stop,
    /// Center of friction, fence frame: `(0, h)`.
    pub center: Point2<f64>,
    /// The contacts: the resting edge's two ends, then the stop's.
    pub contacts: Vec<Contact>,
    /// The facets of the contact wrench cone.
    pub facets: Vec<Facet>,
    /// Where the stop is: the part's largest `x`.
    pub stop_x: f64,
    /// The part's outline and holes, fence frame (for drawing).
    pub outline: Vec<Point2<f64>>,
    /// Holes, fence frame.
    pub holes: Vec<Vec<Point2<f64>>>,
    /// The hull, fence frame.
    pub hull: Vec<Point2<f64>>,
    /// Sample points of the part's area (the support of the pressure).
    pub support: Vec<Point2<f64>>,
    /// Largest distance from the center to a point of the part.
    pub r_max: f64,
    /// Facet rows in the scaled wrench space `(Fx, Fy, M_c / r_max)`.
    rows: Vec<[f64; 3]>,
    /// Support offsets from the center.
    offsets: Vec<[f64; 2]>,
    /// The sampling's cells ([`Cell`]): every point of the part lies in
    /// the convex hull of its cell's support points.
    pub cells: Vec<Cell>,
    /// The cells' side.
    pub cell_size: f64,
    /// Each cell's support points (indices), cell after cell.
    members: Vec<u32>,
    /// Whether [`PushConfig::stable`] uses the strict test (the default)
    /// or the sampled one alone (for reference computations).
    pub strict: bool,
    /// The sampling's requested number of cells.
    grid: usize,
    /// Finer samplings ([`REFINE`] times the cells each), made when the
    /// strict test first needs them.
    finer: std::sync::Arc<[std::sync::OnceLock<Sampling>; MAX_LEVEL]>,
    id: Id,
}

/// A sampling of the area ([`sample_cells`]) with its offsets from the
/// center.
#[derive(Debug, Clone, PartialEq)]
struct Sampling {
    support: Vec<Point2<f64>>,
    offsets: Vec<[f64; 2]>,
    cells: Vec<Cell>,
    members: Vec<u32>,
    s: f64,
}

/// A sampling, borrowed.
#[derive(Clone, Copy)]
struct Level<'a> {
    support: &'a [Point2<f64>],
    offsets: &'a [[f64; 2]],
    cells: &'a [Cell],
    members: &'a [u32],
    s: f64,
}

/// What one level of the strict test says.
enum Verdict {
    Yes,
    No,
    /// The samples hold but the slack does not settle it: ask a finer
    /// sampling.
    Finer,
}

/// How many times finer the cells of each refinement are (in number).
const REFINE: usize = 4;

/// A slack this large (in the facet values' unit-force scale) is worth a
/// finer sampling even far from the rotation center.
const LARGE_SLACK: f64 = 5e-3;

/// Refinements the strict test may ask for.
const MAX_LEVEL: usize = 1;

/// One cell of the support sampling: an axis-aligned square of the grid
/// that meets the part, whose support points are the corners of the part's
/// piece in it (the piece lies in their convex hull).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Lower-left corner, fence frame.
    pub min: Point2<f64>,
    /// Largest distance from the center to a point of the cell.
    pub r_far: f64,
    /// Its support points: `members[first..first + len]` of its sampling.
    first: u32,
    len: u32,
}

impl Cell {
    /// Distance from `q` to the cell (side `s`): 0 inside.
    pub fn distance(&self, q: Point2<f64>, s: f64) -> f64 {
        let dx = (self.min.x - q.x).max(q.x - self.min.x - s).max(0.0);
        let dy = (self.min.y - q.y).max(q.y - self.min.y - s).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }
}

impl PushConfig {
    /// The part `part` (push function `pf`) resting on hull edge `edge`
    /// against `stop`, its area sampled with about [`SUPPORT_GRID`]
    /// interior points.
    pub fn new(part: &Part, pf: &PushFunction, edge: usize, stop: Stop) -> PushConfig {
        PushConfig::with_grid(part, pf, edge, stop, SUPPORT_GRID)
    }

    /// As [`PushConfig::new`] with about `grid` interior sample points.
    pub fn with_grid(
        part: &Part,
        pf: &PushFunction,
        edge: usize,
        stop: Stop,
        grid: usize,
    ) -> PushConfig {
        let map = fence_map(pf, edge, stop);
        let fix = |pts: &[Point2<f64>]| -> Vec<Point2<f64>> {
            let mut v: Vec<Point2<f64>> = pts.iter().map(&map).collect();
            if stop == Stop::Left {
                // Mirroring flips the winding; keep everything CCW.
                v.reverse();
            }
            v
        };
        let outline = fix(&part.outline);
        let holes: Vec<Vec<Point2<f64>>> = part.holes.iter().map(|h| fix(h)).collect();
        let hull = fix(&pf.hull);
        let center = map(&pf.center);
        let r_max = outline
            .iter()
            .map(|p| (p - center).norm())
            .fold(0.0, f64::max);
        let tol = 1e-9 * r_max.max(1.0);
        let contacts = contacts_of(&hull, tol);
        let stop_x = hull.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
        let (rows, facets) = facets_of(&contacts, center, r_max);
        let (support, cells, members, cell_size) = sample_cells(&outline, center, grid);
        let offsets = offsets_of(&support, center);
        PushConfig {
            edge,
            stop,
            center,
            contacts,
            facets,
            stop_x,
            outline,
            holes,
            hull,
            support,
            r_max,
            rows,
            offsets,
            cells,
            cell_size,
            members,
            grid,
            strict: true,
            finer: std::sync::Arc::new([const { std::sync::OnceLock::new() }; MAX_LEVEL]),
            id: Id::fresh(),
        }
    }

    /// A reference configuration for tests and comparisons: the sampled
    /// test alone ([`PushConfig::exact`], no slack) on the older sampling
    /// of the area (its vertices, its boundary and an interior grid at the
    /// spacing of about `grid` points, [`sample_area`]). Dense, it
    /// converges to the true region from outside.
    pub fn sampled(
        part: &Part,
        pf: &PushFunction,
        edge: usize,
        stop: Stop,
        grid: usize,
    ) -> PushConfig {
        let mut cfg = PushConfig::with_grid(part, pf, edge, stop, 4);
        cfg.support = sample_area(&cfg.outline, &cfg.holes, grid);
        // (No cells: it has no strict test.)
        cfg.cells.clear();
        cfg.members.clear();
        cfg.offsets = offsets_of(&cfg.support, cfg.center);
        cfg.strict = false;
        cfg.id = Id::fresh();
        cfg
    }

    /// Sampling `level`: 0 the configuration's own, then finer ones.
    fn level(&self, level: usize) -> Level<'_> {
        if level == 0 {
            return Level {
                support: &self.support,
                offsets: &self.offsets,
                cells: &self.cells,
                members: &self.members,
                s: self.cell_size,
            };
        }
        let smp = self.finer[level - 1].get_or_init(|| {
            let grid = self.grid * REFINE.pow(level as u32);
            let (support, cells, members, s) = sample_cells(&self.outline, self.center, grid);
            let offsets = offsets_of(&support, self.center);
            Sampling {
                support,
                offsets,
                cells,
                members,
                s,
            }
        });
        Level {
            support: &smp.support,
            offsets: &smp.offsets,
            cells: &smp.cells,
            members: &smp.members,
            s: smp.s,
        }
    }

    /// The shortest fence that holds the whole resting edge against the
    /// stop: from the stop to the edge's far end.
    pub fn min_fence(&self) -> f64 {
        let a = self
            .contacts
            .iter()
            .filter(|k| k.normal.y > 0.5)
            .map(|k| k.point.x)
            .fold(f64::INFINITY, f64::min);
        (self.stop_x - a).max(0.0)
    }

    /// The contact wrench a unit of pressure at `x` needs when the part
    /// turns with sense `sigma` about `q`, in the scaled wrench space
    /// `(Fx, Fy, M_c / r_max)`. Zero at `q` itself.
    pub fn unit_wrench(&self, x: Point2<f64>, q: Point2<f64>, sigma: f64) -> [f64; 3] {
        let d = x - q;
        let len = d.norm();
        if len <= 1e-12 * self.r_max {
            return [0.0; 3];
        }
        let t = Vector2::new(-d.y, d.x) * (sigma / len);
        let r = x - self.center;
        [t.x, t.y, (r.x * t.y - r.y * t.x) / self.r_max]
    }

    /// The facet rows `a_k` of `W = {w : a_k . w <= 0}` in the scaled
    /// wrench space, in the order of [`PushConfig::facets`].
    pub fn facet_rows(&self) -> &[[f64; 3]] {
        &self.rows
    }

    /// Whether a contact wrench (scaled space) lies in the cone `W`.
    pub fn in_cone(&self, w: [f64; 3]) -> bool {
        self.rows.iter().all(|a| dot3(a, &w) <= STABLE_TOL)
    }

    /// The worst facet value over every distribution on the support points
    /// with mean `c`: `<= 0` (within [`STABLE_TOL`]) iff `q` is in
    /// `V_stable`. Also the facet and the distribution that attain it.
    pub fn exact_worst(&self, q: Point2<f64>, sigma: f64) -> (f64, usize, CenteredMax) {
        let mut worst: Option<(f64, usize, CenteredMax)> = None;
        let ws: Vec<[f64; 3]> = self
            .support
            .iter()
            .map(|&x| self.unit_wrench(x, q, sigma))
            .collect();
        for (k, a) in self.rows.iter().enumerate() {
            let f: Vec<f64> = ws.iter().map(|w| dot3(a, w)).collect();
            // The center is inside the part's hull, so this is feasible; a
            // failure to solve counts as unstable.
            let m = max_centered_mean(&f, &self.offsets).unwrap_or(CenteredMax {
                value: f64::INFINITY,
                support: Vec::new(),
            });
            if worst.as_ref().is_none_or(|w| m.value > w.0) {
                worst = Some((m.value, k, m));
            }
        }
        worst.unwrap_or((
            f64::INFINITY,
            0,
            CenteredMax {
                value: f64::INFINITY,
                support: Vec::new(),
            },
        ))
    }

    /// The exact test's worst facet value (see [`PushConfig::exact_worst`]).
    pub fn exact_value(&self, q: Point2<f64>, sigma: f64) -> f64 {
        self.exact_worst(q, sigma).0
    }

    /// The sampled test: `q` (sense `sigma`) is in `V_stable` for every
    /// distribution on the support points. Optimistic: the part holds more
    /// distributions than its samples ([`PushConfig::strict_test`]).
    pub fn exact(&self, q: Point2<f64>, sigma: f64) -> bool {
        self.exact_memo(q, sigma, false)
    }

    /// The strict test: `q` is in `V_stable` for every pressure
    /// distribution on the part. Each facet's sampled maximum plus
    /// [`PushConfig::slack`], the most the part's unsampled area can add,
    /// must stay within the tolerance.
    pub fn strict_test(&self, q: Point2<f64>, sigma: f64) -> bool {
        self.exact_memo(q, sigma, true)
    }

    /// The strict test's values for facet `a` at `q`: each support point's
    /// sampled value `f` raised so that the program on them bounds every
    /// distribution on the part. Every point `x` of the part lies in its
    /// cell's hull, `x = sum beta_i v_i` over the cell's points, so a
    /// distribution `mu` on the part moves to one on the points (weights
    /// `sum beta_i(x) mu(x)`) with the same mass and mean, a feasible one of
    /// the program; it is enough that `f(x) <= sum beta_i val(v_i)` on
    /// every cell. Away from `q` (a cell at distance `d >= s`, its side):
    /// by Taylor, `f(x) <= sum beta_i f(v_i) + H s^2 / 4` (the points
    /// within `s / sqrt 2` of the cell's middle), `H` a bound on `f`'s
    /// second derivative there, `|a_F| (2/sqrt 3) / d^2 + |a_M| (2 / d +
    /// (2/sqrt 3) r / d^2) / r_max` (`r` the cell's farthest point from the
    /// center; the unit vector from `q` has second derivative at most
    /// `2/sqrt 3 / d^2`, first `1 / d`), and never more than twice the
    /// largest `|f|` there: the cell's points get `f + e`. Near `q`, where
    /// the wrench's direction turns too fast, `f(x) <= F(x) = |a_F + a_M (x -
    /// c)^perp / r_max|`, the most any direction gives, convex in `x`, so
    /// `F(x) <= sum beta_i F(v_i)`: the cell's points get `F`. A point of
    /// several cells gets the largest.
    fn strict_values(
        &self,
        lv: Level<'_>,
        terms: &[[f64; 3]],
        a: &[f64; 3],
        f: &[f64],
        out: &mut Vec<f64>,
    ) {
        let af = (a[0] * a[0] + a[1] * a[1]).sqrt();
        let am = a[2].abs();
        out.clear();
        out.extend_from_slice(f);
        for (c, t) in lv.cells.iter().zip(terms) {
            let pts = &lv.members[c.first as usize..(c.first + c.len) as usize];
            if t[0] < 0.0 {
                for &i in pts {
                    let i = i as usize;
                    let big = self.near_value(a, lv.support[i]);
                    out[i] = out[i].max(big);
                }
            } else {
                let osc = 2.0 * (af + am * c.r_far / self.r_max);
                let e = (af * t[0] + am * t[1]).min(osc);
                for &i in pts {
                    let i = i as usize;
                    out[i] = out[i].max(f[i] + e);
                }
            }
        }
    }

    /// Per cell, the parts of [`PushConfig::strict_values`]'s slack that do
    /// not depend on the facet: `s^2 / 4` times the second-derivative
    /// bound's coefficients of `|a_F|` and `|a_M|`; `-1` for a cell near
    /// `q` (within a side).
    fn slack_terms(&self, lv: Level<'_>, q: Point2<f64>, out: &mut Vec<[f64; 3]>) {
        const D2U: f64 = 1.2; // >= 2 / sqrt(3)
        let s = lv.s;
        let quarter = s * s / 4.0;
        out.clear();
        out.extend(lv.cells.iter().map(|c| {
            let d = c.distance(q, s);
            if d < s {
                [-1.0, 0.0, 0.0]
            } else {
                let d2 = d * d;
                [
                    quarter * D2U / d2,
                    quarter * (2.0 / d + D2U * c.r_far / d2) / self.r_max,
                    0.0,
                ]
            }
        }));
    }

    /// The most any direction of the friction at `x` gives facet `a`:
    /// `|a_F + a_M (x - c)^perp / r_max|` ([`PushConfig::strict_values`]).
    fn near_value(&self, a: &[f64; 3], x: Point2<f64>) -> f64 {
        let r = x - self.center;
        let gx = a[0] - a[2] * r.y / self.r_max;
        let gy = a[1] + a[2] * r.x / self.r_max;
        (gx * gx + gy * gy).sqrt()
    }

    /// [`PushConfig::exact`] or, with `strict`, [`PushConfig::strict_test`],
    /// remembered per thread: the searches over the belt speed, the fence
    /// angle and the fence length ask for many of the same centers.
    fn exact_memo(&self, q: Point2<f64>, sigma: f64, strict: bool) -> bool {
        let key = (
            self.id.0 * 2 + u64::from(strict),
            q.x.to_bits(),
            q.y.to_bits(),
            sigma.to_bits(),
        );
        if let Some(v) = MEMO.with_borrow(|m| m.get(&key).copied()) {
            return v;
        }
        let mut level = 0;
        let v = loop {
            match self.exact_uncached(q, sigma, strict, level) {
                Verdict::Yes => break true,
                Verdict::No => break false,
                Verdict::Finer if level < MAX_LEVEL => level += 1,
                Verdict::Finer => break false,
            }
        };
        MEMO.with_borrow_mut(|m| {
            if m.len() >= MEMO_SIZE {
                m.clear();
            }
            m.insert(key, v);
        });
        v
    }

    fn exact_uncached(&self, q: Point2<f64>, sigma: f64, strict: bool, level: usize) -> Verdict {
        let lv = self.level(level);
        thread_local! {
            // The wrenches and one facet's values, reused: the test runs
            // thousands of times per analysis. And each facet's last optimal
            // basis, for the configuration last tested on this thread: the
            // searches test one center after another a hair apart, and a
            // warm start needs few pivots (a stale basis is checked and
            // dropped by the solver).
            #[allow(clippy::type_complexity)]
            static SCRATCH: std::cell::RefCell<(Vec<[f64; 3]>, Vec<f64>, Vec<f64>, Vec<[f64; 3]>, Vec<f64>)> =
                const { std::cell::RefCell::new((Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new())) };
            static WARM: std::cell::RefCell<rustc_hash::FxHashMap<u64, Vec<Option<[usize; 3]>>>> =
                std::cell::RefCell::new(rustc_hash::FxHashMap::default());
        }
        // Per configuration and level (a few at a time: the group searches
        // go round the cases of a stage; the strict test visits the finer
        // levels and comes back).
        let me = self.id.0 * 4 + level as u64;
        SCRATCH.with_borrow_mut(|(ws, f, vals, terms, sampled)| {
            WARM.with_borrow_mut(|bases| {
                if !bases.contains_key(&me) && bases.len() >= 64 {
                    bases.clear();
                }
                let warm = bases.entry(me).or_default();
                if warm.len() != self.rows.len() {
                    warm.clear();
                    warm.resize(self.rows.len(), None);
                }
                // A facet whose last worst distribution is still too much
                // at `q` settles the test (the maximum is at least its
                // value): three wrenches instead of all of them. (A margin
                // over the tolerance for the weights' rounding.)
                for (a, start) in self.rows.iter().zip(warm.iter()) {
                    let Some(b) = *start else { continue };
                    let Some(x) = basis_weights(lv.offsets, b) else {
                        continue;
                    };
                    let v: f64 = (0..3)
                        .map(|j| x[j] * dot3(a, &self.unit_wrench(lv.support[b[j]], q, sigma)))
                        .sum();
                    if v > 2.0 * STABLE_TOL {
                        return Verdict::No;
                    }
                }
                ws.clear();
                ws.extend(lv.support.iter().map(|&x| self.unit_wrench(x, q, sigma)));
                // Every facet's values, facet after facet.
                let n = ws.len();
                f.clear();
                f.resize(n * self.rows.len(), 0.0);
                // First the samples, every facet (a center they fail is not
                // stable, and most failures are found here cheaply); each
                // facet's values and sampled maximum are kept for the strict
                // pass.
                sampled.clear();
                for (k, (a, start)) in self.rows.iter().zip(warm.iter_mut()).enumerate() {
                    let f = &mut f[k * n..(k + 1) * n];
                    // A facet whose every support value is <= 0 needs no
                    // program.
                    let mut top = f64::NEG_INFINITY;
                    for (fi, w) in f.iter_mut().zip(ws.iter()) {
                        *fi = dot3(a, w);
                        top = top.max(*fi);
                    }
                    let m = if top <= STABLE_TOL {
                        top
                    } else {
                        match max_centered_mean_warm(f, lv.offsets, start) {
                            Some(m) => m.value,
                            None => return Verdict::No,
                        }
                    };
                    if m > STABLE_TOL {
                        return Verdict::No;
                    }
                    sampled.push(m);
                }
                if !strict {
                    return Verdict::Yes;
                }
                // Strict: the program on the raised values bounds every
                // distribution on the part.
                self.slack_terms(lv, q, terms);
                let near = terms.iter().any(|t| t[0] < 0.0);
                for (k, (a, start)) in self.rows.iter().zip(warm.iter_mut()).enumerate() {
                    // Far from every cell, the raised values are at most the
                    // sampled ones plus the largest slack: a maximum well
                    // inside settles the facet without a second program.
                    let (af, am) = ((a[0] * a[0] + a[1] * a[1]).sqrt(), a[2].abs());
                    if !near {
                        let emax = terms
                            .iter()
                            .zip(lv.cells)
                            .map(|(t, c)| {
                                (af * t[0] + am * t[1]).min(2.0 * (af + am * c.r_far / self.r_max))
                            })
                            .fold(0.0, f64::max);
                        if sampled[k] + emax <= STABLE_TOL {
                            continue;
                        }
                    }
                    self.strict_values(lv, terms, a, &f[k * n..(k + 1) * n], vals);
                    let vtop = vals.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
                    if vtop <= STABLE_TOL {
                        continue;
                    }
                    let bound = match max_centered_mean_warm(vals, lv.offsets, start) {
                        Some(m) => m.value,
                        None => return Verdict::No,
                    };
                    if bound <= STABLE_TOL {
                        continue;
                    }
                    // Not proven, though the samples hold: cells a quarter
                    // the size (a slack a quarter as large) may prove it.
                    // Worth it where the rotation center is among the cells
                    // (the slack is large there); elsewhere it costs a few
                    // tenths of a percent of the speeds, and the searches'
                    // bisections would otherwise refine every step.
                    let m = sampled[k];
                    let hope = (near || bound - m > LARGE_SLACK)
                        && m + (bound - m) / REFINE as f64 <= STABLE_TOL;
                    return if hope { Verdict::Finer } else { Verdict::No };
                }
                Verdict::Yes
            })
        })
    }

    /// The conservative test (after Lynch and Mason's STABLE; module docs):
    /// when it says yes, `q` is in `V_stable` for every distribution within
    /// `r_max` of the center.
    pub fn conservative(&self, q: Point2<f64>, sigma: f64) -> bool {
        let c = self.center;
        let r = self.r_max;
        let dc = c - q;
        let big_d = dc.norm();
        // The tip bound's slack: sum lambda u(x) is within 2 sin(delta/2)
        // of u_c.
        let spread = if big_d > r * (1.0 + 1e-9) {
            let delta = (r / big_d).asin();
            Some((dc / big_d, 2.0 * (delta / 2.0).sin()))
        } else {
            None
        };
        let tol = 1e-12 * r.max(1.0);
        self.facets.iter().all(|f| match *f {
            Facet::Force { dir } => {
                // F = sigma * sum lambda R90 u; F . dir = sum lambda u . n
                // with n = sigma R(-90) dir. Need <= 0.
                let n = Vector2::new(dir.y, -dir.x) * sigma;
                let band = self.outline.iter().all(|x| (x - q).dot(&n) <= tol);
                band || spread.is_some_and(|(uc, s)| uc.dot(&n) + s <= 0.0)
            }
            Facet::Moment { about: p, sign } => {
                // sign * M_p <= 0 with M_p = sigma * Phi, Phi = sum lambda
                // (x - p) . u(x): need kappa * Phi >= 0, kappa = -sign*sigma.
                let kappa = -sign * sigma;
                let cp = c - p;
                let tip = spread.is_some_and(|(uc, s)| {
                    let slack = (r + cp.norm()) * s;
                    kappa * cp.dot(&uc) - slack >= 0.0
                });
                let bisector = kappa > 0.0 && (q - p).norm() <= big_d - tol;
                tip || bisector
            }
        })
    }

    /// `V_stable` membership as fast as it comes: the conservative test,
    /// then the exact one.
    pub fn stable(&self, q: Point2<f64>, sigma: f64) -> bool {
        self.conservative(q, sigma)
            || if self.strict {
                self.strict_test(q, sigma)
            } else {
                self.exact(q, sigma)
            }
    }
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The contacts of a hull resting on `y = 0` against a stop at its largest
/// `x`: the resting edge's ends (up), the stop's touching points (left).
fn contacts_of(hull: &[Point2<f64>], tol: f64) -> Vec<Contact> {
    let mut v = Vec::with_capacity(4);
    let up = Vector2::new(0.0, 1.0);
    let left = Vector2::new(-1.0, 0.0);
    let on_fence: Vec<&Point2<f64>> = hull.iter().filter(|p| p.y.abs() <= tol).collect();
    let by = |f: fn(&Point2<f64>) -> f64, pts: &[&Point2<f64>], max: bool| -> Point2<f64> {
        let it = pts.iter().map(|p| **p);
        if max {
            it.max_by(|a, b| f(a).total_cmp(&f(b))).unwrap()
        } else {
            it.min_by(|a, b| f(a).total_cmp(&f(b))).unwrap()
        }
    };
    if !on_fence.is_empty() {
        v.push(Contact {
            point: by(|p| p.x, &on_fence, false),
            normal: up,
        });
        v.push(Contact {
            point: by(|p| p.x, &on_fence, true),
            normal: up,
        });
    }
    let xs = hull.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
    let at_stop: Vec<&Point2<f64>> = hull.iter().filter(|p| p.x >= xs - tol).collect();
    let lo = by(|p| p.y, &at_stop, false);
    let hi = by(|p| p.y, &at_stop, true);
    v.push(Contact {
        point: lo,
        normal: left,
    });
    if (hi.y - lo.y).abs() > tol {
        v.push(Contact {
            point: hi,
            normal: left,
        });
    }
    v
}

/// The facets of the cone spanned by the contacts' wrenches (moments about
/// `c`, divided by `scale`): rows `a` with `a . g <= 0` for every generator,
/// and their geometry.
fn facets_of(contacts: &[Contact], c: Point2<f64>, scale: f64) -> (Vec<[f64; 3]>, Vec<Facet>) {
    let gens: Vec<[f64; 3]> = contacts
        .iter()
        .map(|k| {
            let r = k.point - c;
            [
                k.normal.x,
                k.normal.y,
                (r.x * k.normal.y - r.y * k.normal.x) / scale,
            ]
        })
        .collect();
    let mut rows: Vec<[f64; 3]> = Vec::new();
    for i in 0..gens.len() {
        for j in i + 1..gens.len() {
            let (a, b) = (gens[i], gens[j]);
            let mut n = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            let len = dot3(&n, &n).sqrt();
            if len < 1e-12 {
                continue;
            }
            n = n.map(|x| x / len);
            let side: Vec<f64> = gens.iter().map(|g| dot3(&n, g)).collect();
            let row = if side.iter().all(|&s| s <= 1e-12) {
                n
            } else if side.iter().all(|&s| s >= -1e-12) {
                n.map(|x| -x)
            } else {
                continue;
            };
            if !rows.iter().any(|r| dot3(r, &row) > 1.0 - 1e-9) {
                rows.push(row);
            }
        }
    }
    let facets = rows
        .iter()
        .map(|a| {
            // a . w = a_f . F + a_m M_c / scale. With k = a_m / scale,
            // a . w = k M_p for p - c = (-a_f.y / k, a_f.x / k).
            let k = a[2] / scale;
            let af = Vector2::new(a[0], a[1]);
            if a[2].abs() < 1e-9 {
                Facet::Force {
                    dir: af.normalize(),
                }
            } else {
                Facet::Moment {
                    about: c + Vector2::new(-af.y / k, af.x / k),
                    sign: k.signum(),
                }
            }
        })
        .collect();
    (rows, facets)
}

/// The strict test's support sampling: a square grid of about `grid`
/// cells over the part's area, and for each cell that meets the outline
/// the corners of the outline clipped to it (Sutherland-Hodgman: the cell
/// is convex, so the clipped polygon's hull holds the part's piece of the
/// cell). Interior cells give their four corners, shared with their
/// neighbours. The points, the cells and their side.
pub fn sample_cells(
    outline: &[Point2<f64>],
    center: Point2<f64>,
    grid: usize,
) -> (Vec<Point2<f64>>, Vec<Cell>, Vec<u32>, f64) {
    let n = outline.len();
    let area = (0..n)
        .map(|i| {
            let (a, b) = (outline[i], outline[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        .abs()
        / 2.0;
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in outline {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    // About 4 times `grid` cells over the box at most (a sliver at an angle
    // has a box far larger than its area: fewer cells meet it, and the
    // slack is larger, never wrong), and as many along its longer side.
    let most = 4.0 * grid.max(1) as f64;
    let s = (area / grid.max(1) as f64)
        .sqrt()
        .max(((x1 - x0) * (y1 - y0) / most).sqrt())
        .max((x1 - x0).max(y1 - y0) / most)
        .max(1e-9 * (x1 - x0).max(y1 - y0));
    let nx = (((x1 - x0) / s).ceil() as usize).max(1);
    let ny = (((y1 - y0) / s).ceil() as usize).max(1);
    let mut index: rustc_hash::FxHashMap<(u64, u64), usize> = rustc_hash::FxHashMap::default();
    let mut pts: Vec<Point2<f64>> = Vec::new();
    let mut cells = Vec::new();
    let mut members: Vec<u32> = Vec::new();
    let mut poly: Vec<Point2<f64>> = Vec::with_capacity(n + 8);
    let mut tmp: Vec<Point2<f64>> = Vec::with_capacity(n + 8);
    for j in 0..ny {
        let (ya, yb) = (y0 + s * j as f64, y0 + s * (j + 1) as f64);
        for i in 0..nx {
            let (xa, xb) = (x0 + s * i as f64, x0 + s * (i + 1) as f64);
            poly.clear();
            poly.extend_from_slice(outline);
            // Keep x >= xa, x <= xb, y >= ya, y <= yb in turn.
            for (axis, bound, keep_above) in
                [(0, xa, true), (0, xb, false), (1, ya, true), (1, yb, false)]
            {
                clip_half(&poly, axis, bound, keep_above, &mut tmp);
                std::mem::swap(&mut poly, &mut tmp);
                if poly.is_empty() {
                    break;
                }
            }
            if poly.len() < 3 {
                continue;
            }
            let corners = [
                Point2::new(xa, ya),
                Point2::new(xb, ya),
                Point2::new(xa, yb),
                Point2::new(xb, yb),
            ];
            let r_far = corners
                .iter()
                .map(|p| (p - center).norm())
                .fold(0.0, f64::max);
            let first = members.len() as u32;
            for &p in &poly {
                // Points on the cell's lines are the same point for both
                // neighbours (the clipping puts the bound exactly).
                let key = (p.x.to_bits(), p.y.to_bits());
                let k = *index.entry(key).or_insert_with(|| {
                    pts.push(p);
                    pts.len() - 1
                });
                members.push(k as u32);
            }
            cells.push(Cell {
                min: Point2::new(xa, ya),
                r_far,
                first,
                len: members.len() as u32 - first,
            });
        }
    }
    (pts, cells, members, s)
}

/// Support points as offsets from the center, for the programs.
fn offsets_of(points: &[Point2<f64>], c: Point2<f64>) -> Vec<[f64; 2]> {
    points.iter().map(|p| [p.x - c.x, p.y - c.y]).collect()
}

/// One Sutherland-Hodgman step: the part of `poly` with coordinate `axis`
/// at least (`keep_above`) or at most `bound`, into `out`. Points on the
/// line get the bound exactly.
fn clip_half(
    poly: &[Point2<f64>],
    axis: usize,
    bound: f64,
    keep_above: bool,
    out: &mut Vec<Point2<f64>>,
) {
    out.clear();
    let n = poly.len();
    let inside = |p: &Point2<f64>| {
        if keep_above {
            p[axis] >= bound
        } else {
            p[axis] <= bound
        }
    };
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        let (ia, ib) = (inside(&a), inside(&b));
        if ia {
            out.push(a);
        }
        if ia != ib {
            let t = (bound - a[axis]) / (b[axis] - a[axis]);
            let mut p = a + (b - a) * t;
            p[axis] = bound;
            out.push(p);
        }
    }
}

/// Sample points of a polygon with holes: its vertices, its boundary at the
/// grid spacing, and a grid inside (about `grid` points).
pub fn sample_area(
    outline: &[Point2<f64>],
    holes: &[Vec<Point2<f64>>],
    grid: usize,
) -> Vec<Point2<f64>> {
    let area = |p: &[Point2<f64>]| {
        let n = p.len();
        (0..n)
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % n]);
                a.x * b.y - b.x * a.y
            })
            .sum::<f64>()
            .abs()
            / 2.0
    };
    let total = area(outline) - holes.iter().map(|h| area(h)).sum::<f64>();
    let h = (total / grid.max(1) as f64).sqrt().max(1e-12);
    let mut pts = Vec::new();
    for ring in std::iter::once(outline).chain(holes.iter().map(|v| v.as_slice())) {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            // (Bounded: a sliver's spacing is tiny beside its edges.)
            let steps = ((b - a).norm() / h).ceil().clamp(1.0, 4096.0) as usize;
            for s in 0..steps {
                pts.push(a + (b - a) * (s as f64 / steps as f64));
            }
        }
    }
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in outline {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    // The interior grid over the bounding box: at most a million cells (a
    // sliver at an angle has a box far larger than its area; the fuzzer
    // found one that hung here).
    let h = h.max(((x1 - x0) * (y1 - y0) / 1e6).sqrt());
    let mut y = y0 + h / 2.0;
    while y < y1 {
        let mut x = x0 + h / 2.0;
        while x < x1 {
            let p = Point2::new(x, y);
            if crate::part::inside(outline, p) && !holes.iter().any(|hl| crate::part::inside(hl, p))
            {
                pts.push(p);
            }
            x += h;
        }
        y += h;
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> (Part, PushFunction) {
        let part = Part::new(
            "r",
            &[[0.0, 0.0], [60.0, 0.0], [60.0, 20.0], [0.0, 20.0]],
            None,
        )
        .unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        (part, pf)
    }

    #[test]
    fn a_rectangle_on_its_long_edge_has_the_expected_cone() {
        let (part, pf) = rect();
        // Long edge (0,0)-(60,0): outward normal 270°.
        let e = pf
            .stable
            .iter()
            .find(|s| crate::angle::circ_eq(s.angle, 1.5 * std::f64::consts::PI, 1e-9))
            .unwrap()
            .edge;
        let cfg = PushConfig::new(&part, &pf, e, Stop::Right);
        assert!((cfg.center - Point2::new(0.0, 10.0)).norm() < 1e-9);
        assert!((cfg.stop_x - 30.0).abs() < 1e-9);
        // Edge ends up at x = -30 and 30; the stop touches the whole side.
        assert_eq!(cfg.contacts.len(), 4);
        // A force through the center straight up is in the cone; one
        // pulling down, or one pushing towards the stop, is not.
        assert!(cfg.in_cone([0.0, 1.0, 0.0]));
        assert!(!cfg.in_cone([0.0, -1.0, 0.0]));
        assert!(!cfg.in_cone([0.5, 1.0, 0.0]));
        // A force up and away from the stop through the center: the stop
        // and the edge can give it.
        assert!(cfg.in_cone([-0.5, 1.0, 0.0]));
    }

    #[test]
    fn remembered_and_warm_answers_are_the_cold_ones() {
        // Centres a hair apart along rays (as the searches test them),
        // each asked twice and interleaved between two configurations and
        // two parts, so the memo, the warm bases and the early refusal all
        // serve: every answer must be the cold program's.
        let parts = [rect(), {
            let v = crate::part::samples::jittered_ngon(9, 40.0, 0.5, 3);
            let part = Part::new("n", &v, None).unwrap();
            let pf = PushFunction::from_part(&part).unwrap();
            (part, pf)
        }];
        let cfgs: Vec<PushConfig> = parts
            .iter()
            .flat_map(|(part, pf)| {
                [Stop::Left, Stop::Right]
                    .map(|stop| PushConfig::new(part, pf, pf.stable[0].edge, stop))
            })
            .collect();
        let (mut stable, mut unstable) = (0, 0);
        for ray in 0..24 {
            let dir = Vector2::new((ray as f64 * 0.7).cos(), (ray as f64 * 0.7).sin());
            for step in 0..80 {
                let q = Point2::new(0.0, 10.0) + dir * (2.0 + 4.0 * step as f64);
                for sigma in [1.0, -1.0] {
                    for cfg in &cfgs {
                        let cold = cfg.exact_value(q, sigma) <= STABLE_TOL;
                        assert_eq!(cfg.exact(q, sigma), cold, "{q:?} {sigma}");
                        assert_eq!(cfg.exact(q, sigma), cold, "{q:?} {sigma} again");
                        if cold {
                            stable += 1;
                        } else {
                            unstable += 1;
                        }
                    }
                }
            }
        }
        assert!(stable > 1000 && unstable > 1000, "{stable} {unstable}");
    }
}
