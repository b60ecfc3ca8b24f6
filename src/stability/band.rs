//! Searches over the belt speed and the fence length: the band of belt
//! speeds at which pushes stay in `V_stable`, and the shortest fence.

use nalgebra::Point2;
use serde::Serialize;

use super::rig::{Rig, push_angles};
use crate::machine::Pivot;
use crate::mechanics::stable_push::PushConfig;
use crate::mechanics::tilt::Stop;

/// Relative precision of the bisections.
const REL_TOL: f64 = 1e-6;

/// The band `[lo, hi]` of `k = v / |omega|` around `k_ref`, within
/// `[floor, cap]`, over which one push of one configuration stays in
/// `V_stable` at every sampled angle; `None` when it is not stable at
/// `k_ref` itself. `hi == cap` means no limit was found up to the cap.
///
/// Each angle is tested at the band's ends so far and bisected toward
/// `k_ref` only where an end fails, so the band shrinks monotonically and
/// a band can be narrowed push after push (see [`stable_band`]).
pub fn band(
    cfg: &PushConfig,
    rig: &Rig,
    push: f64,
    k_ref: f64,
    floor: f64,
    cap: f64,
) -> Option<[f64; 2]> {
    if rig.fence < cfg.min_fence() {
        return None;
    }
    band_at(
        &PushCase::new(cfg.clone(), push),
        rig,
        k_ref,
        [floor, cap],
        false,
    )
    .ok()
}

/// [`band`] of one case, the fence already checked (and `k_ref` too when
/// `checked`); `Err` names the first angle (index) not stable at `k_ref`.
///
/// The band's ends are the least of the angles' upper boundaries and the
/// greatest of their lower ones. A first pass goes over the angles with the
/// band so far and bisects an angle's boundary only where the band's end
/// fails there, to [`COARSE_TOL`]; then [`refine`] brings the end to
/// [`REL_TOL`] on the angles that may still hold it. (Bisecting every
/// failing angle to full precision costs as much again: along a push the
/// boundary drops a little from one angle to the next.)
fn band_at(
    c: &PushCase,
    rig: &Rig,
    k_ref: f64,
    [floor, cap]: [f64; 2],
    checked: bool,
) -> Result<[f64; 2], usize> {
    let (mut lo, mut hi) = (floor.min(k_ref), cap.max(k_ref));
    let n = c.angles.len();
    // What each angle is known stable at: its upper boundary is at or above
    // `top[i]`, its lower one at or below `bottom[i]`.
    let (mut top, mut bottom) = (vec![hi; n], vec![lo; n]);
    // The last angle bisected on each side, and its failing side.
    let (mut top_bad, mut bottom_bad) = (None, None);
    // With a fixed pivot and the belt stopped the part turns about the
    // joint at every angle: one test for all of them.
    let mut stopped: Option<bool> = None;
    for (i, &th) in c.angles.iter().enumerate() {
        let ok = |k: f64| c.stable_at(rig, th, k);
        if !checked && !ok(k_ref) {
            return Err(i);
        }
        if hi > k_ref && !ok(hi) {
            let (good, bad) = gallop(hi, k_ref, ok);
            hi = good;
            top_bad = Some((i, bad));
        }
        top[i] = hi;
        if lo < k_ref {
            let lo_ok = if lo == 0.0 && rig.pivot == Pivot::Fixed {
                *stopped.get_or_insert_with(|| ok(0.0))
            } else {
                ok(lo)
            };
            if !lo_ok {
                let (good, bad) = gallop(lo, k_ref, ok);
                lo = good;
                bottom_bad = Some((i, bad));
            }
        }
        bottom[i] = lo;
    }
    let ok_at = |j: usize, k: f64| c.stable_at(rig, c.angles[j], k);
    if let Some((i, bad)) = top_bad {
        hi = refine(&top, (i, hi, bad), ok_at, |known, t| known >= t);
    }
    if let Some((i, bad)) = bottom_bad {
        lo = refine(&bottom, (i, lo, bad), ok_at, |known, t| known <= t);
    }
    Ok([lo, hi])
}

/// Relative precision of the first pass's bisections ([`band_at`],
/// [`shortest_fence_of`]).
const COARSE_TOL: f64 = 1e-2;

/// The extreme over angles of their boundaries, to [`REL_TOL`], from a
/// first pass at coarse precision: `known[j]` is a value angle `j` is
/// stable at (`covers(known[j], t)`: so it is at `t` too, each ray crossing
/// the region's boundary once), angle `i`'s boundary lies between `good`
/// (the first pass's answer) and `bad`. Angle `i` is bisected to full
/// precision, then each angle not known to hold there is tested and, where
/// it fails, bisected.
fn refine(
    known: &[f64],
    (i, good, bad): (usize, f64, f64),
    ok: impl Fn(usize, f64) -> bool,
    covers: impl Fn(f64, f64) -> bool,
) -> f64 {
    let mut t = boundary(good, bad, |k| ok(i, k));
    for (j, &kn) in known.iter().enumerate() {
        if j != i && !covers(kn, t) && !ok(j, t) {
            t = boundary(kn, t, |k| ok(j, k));
        }
    }
    t
}

/// The boundary between `bad`, where `ok` fails, and `good`, where it
/// holds, to [`COARSE_TOL`], searched from `bad`: the boundary is usually a
/// hair past it (the last angle's), so the steps toward `good` start at
/// [`COARSE_TOL`] of the way and double. `(good, bad)` sides.
fn gallop(bad: f64, good: f64, ok: impl Fn(f64) -> bool) -> (f64, f64) {
    let mut last_bad = bad;
    let mut step = COARSE_TOL;
    loop {
        if step >= 0.5 {
            return bracket(good, last_bad, ok, COARSE_TOL);
        }
        let x = bad + (good - bad) * step;
        if ok(x) {
            return bracket(x, last_bad, ok, COARSE_TOL);
        }
        last_bad = x;
        step *= 2.0;
    }
}

/// The boundary between `good`, where `ok` holds, and `bad`, where it does
/// not, to the bisections' relative precision: its `good` side.
fn boundary(good: f64, bad: f64, ok: impl Fn(f64) -> bool) -> f64 {
    bracket(good, bad, ok, REL_TOL).0
}

/// [`boundary`] to relative precision `tol`: `(good, bad)` sides.
fn bracket(mut good: f64, mut bad: f64, ok: impl Fn(f64) -> bool, tol: f64) -> (f64, f64) {
    while (bad - good).abs() > tol * good.abs().max(bad.abs()) {
        let mid = 0.5 * (good + bad);
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    (good, bad)
}

/// The largest `k = v / |omega|`, up to `cap`, for which one push of one
/// configuration stays in `V_stable` at every sampled angle for every
/// slower belt down to a stopped one; `0` when it is unstable even with the
/// belt stopped.
pub fn top_k(cfg: &PushConfig, rig: &Rig, push: f64, cap: f64) -> f64 {
    band(cfg, rig, push, 0.0, 0.0, cap).map_or(0.0, |b| b[1])
}

/// Grid ratio of the belt-speed scan of [`stable_band`].
pub const SCAN_RATIO: f64 = 1.05;
/// The scan's slowest nonzero `k`, in part radii (below it: a stopped belt).
const SCAN_FLOOR_RADII: f64 = 1e-3;

/// Which motion of the fence holds the part at its stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// The stage's stable push, from 0° to the push angle at the push
    /// speed.
    Push,
    /// The fence's return from the tilt to 0°, at the tilt speed, with the
    /// part already at the stop (the paper's Figure 9 below 0°): a push
    /// like any other, turning the same way as the stage's push.
    TiltReturn,
}

impl Motion {
    /// Its name in reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Push => "push",
            Motion::TiltReturn => "tilt return",
        }
    }
}

/// One motion of the fence holding one configuration at its stop, ready
/// for the belt-speed searches: a push, or a tilt's return.
///
/// Every search runs in the push's `k = v / |omega_push|`; a motion at
/// another speed scales it by `ratio` (a tilt's return at `omega_tilt`
/// has `k_return = k * omega_push / omega_tilt`).
#[derive(Debug, Clone, PartialEq)]
pub struct PushCase {
    /// The part at its stop.
    pub cfg: PushConfig,
    /// The push, radians (for a tilt return: the signed fence angle it
    /// starts from).
    pub push: f64,
    /// Which motion.
    pub motion: Motion,
    /// Sense of the fence's turn, +1 CCW.
    sense: f64,
    /// This motion's `k` per push `k`.
    ratio: f64,
    /// The sampled fence angles, in the order the fence passes them.
    angles: Vec<f64>,
}

impl PushCase {
    /// Push `push` of `cfg`.
    pub fn new(cfg: PushConfig, push: f64) -> PushCase {
        PushCase {
            angles: push_angles(push),
            cfg,
            push,
            motion: Motion::Push,
            sense: if push >= 0.0 { 1.0 } else { -1.0 },
            ratio: 1.0,
        }
    }

    /// The return of `cfg` to 0° from a tilt that left the fence at signed
    /// angle `from` (CW, negative, for the right stop), at `ratio` = push
    /// speed / tilt speed. The fence turns back toward 0°: CCW at the
    /// right stop, CW at the left, as the stage's push does.
    pub fn tilt_return(cfg: PushConfig, from: f64, ratio: f64) -> PushCase {
        let sense = match cfg.stop {
            Stop::Right => 1.0,
            Stop::Left => -1.0,
        };
        // The fence passes `from` first.
        let mut angles = push_angles(from);
        angles.reverse();
        PushCase {
            angles,
            cfg,
            push: from,
            motion: Motion::TiltReturn,
            sense,
            ratio,
        }
    }

    /// The sampled fence angles, in the order the fence passes them.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// The part's rotation center and its sense at fence angle `th` for
    /// push `k` ([`Rig::center`] at this motion's own `k`).
    pub fn center(&self, rig: &Rig, th: f64, k: f64) -> (Point2<f64>, f64) {
        rig.center(&self.cfg, self.sense, th, k * self.ratio)
    }

    /// The rotation-center curve at push `k`: `(fence angle, center,
    /// stable?)` at each sampled angle, in the order the fence passes them.
    pub fn curve(&self, rig: &Rig, k: f64) -> Vec<(f64, Point2<f64>, bool)> {
        self.angles
            .iter()
            .map(|&th| {
                let (q, sigma) = self.center(rig, th, k);
                (th, q, self.cfg.stable(q, sigma))
            })
            .collect()
    }

    /// Whether the part is held at fence angle `th` for push `k`.
    pub fn stable_at(&self, rig: &Rig, th: f64, k: f64) -> bool {
        let (q, sigma) = self.center(rig, th, k);
        self.cfg.stable(q, sigma)
    }

    /// The first fence angle (signed, in the order the fence passes them)
    /// at which the motion leaves `V_stable` at push `k`, refined between
    /// samples; `None` if it never does. A fence shorter than the resting
    /// edge fails at once.
    pub fn exit(&self, rig: &Rig, k: f64) -> Option<f64> {
        let short = rig.fence < self.cfg.min_fence();
        super::rig::first_exit(&self.angles, short, |th| self.stable_at(rig, th, k))
    }
}

/// The band of belt speeds, in `k = v / |omega|` up to `cap`, over which
/// every push of `cases` stays in `V_stable` at every sampled angle: the
/// band around the machine's `k_machine` when every push is stable there
/// (the band the machine runs in), else the highest band; `[lo, hi]`,
/// `hi == cap` when no limit was found up to `cap`, `None` when no speed
/// passes the scan. A caller that knows the band lies below some `k` (the
/// least top of a group's members) passes it as `bound`.
///
/// Around the machine's speed, each angle is tested at the band's ends so
/// far and bisected toward `k_machine` only where an end fails ([`band`]).
/// Else the search keeps a speed `k` that no common band lies above,
/// starting at the top. For each push in turn it finds that push's highest
/// band at or below `k`: a scan down a geometric grid from `k` (ratio
/// [`SCAN_RATIO`], down to a stopped belt), each point tested first at the
/// angle that failed last, then [`band`] around the first point where the
/// push is stable at every angle. When that band tops out below `k`, `k`
/// drops to its top and the pushes whose bands no longer hold `k` are
/// looked at again, until every band holds it; the answer is their
/// intersection. When the pushes' bands all reach down to the same speeds
/// (the usual case) each push is searched once. A band narrower than the
/// grid can be missed.
pub fn stable_band(
    cases: &[PushCase],
    rig: &Rig,
    k_machine: f64,
    bound: Option<f64>,
    cap: f64,
) -> Option<[f64; 2]> {
    stable_band_and_machine(cases, rig, k_machine, bound, cap).band
}

/// What [`stable_band`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Found {
    /// The band (as [`stable_band`] returns it).
    pub band: Option<[f64; 2]>,
    /// Every motion is stable at the machine's speed (so the band is the
    /// machine's).
    pub at_machine: bool,
    /// The case (index) whose limit is the band's top, when one is (not
    /// the cap or the bound).
    pub binding: Option<usize>,
}

/// [`stable_band`], with whether every motion is stable at the machine's
/// speed and which one sets the top.
pub(crate) fn stable_band_and_machine(
    cases: &[PushCase],
    rig: &Rig,
    k_machine: f64,
    bound: Option<f64>,
    cap: f64,
) -> Found {
    let none = |binding| Found {
        band: None,
        at_machine: false,
        binding,
    };
    if cases.is_empty() {
        return Found {
            band: Some([0.0, cap]),
            at_machine: true,
            binding: None,
        };
    }
    if let Some(i) = cases.iter().position(|c| rig.fence < c.cfg.min_fence()) {
        return none(Some(i));
    }
    let r_max = cases.iter().map(|c| c.cfg.r_max).fold(0.0, f64::max);
    let floor = SCAN_FLOOR_RADII * r_max;
    let top = bound.map_or(cap, |b| b.min(cap));
    // The band the machine runs in, when every push is stable at its speed.
    let at_machine = |c: &PushCase| c.angles.iter().all(|&th| c.stable_at(rig, th, k_machine));
    if k_machine <= top && cases.iter().all(at_machine) {
        let mut b = [0.0, top];
        let mut binding = None;
        for (i, c) in cases.iter().enumerate() {
            match band_at(c, rig, k_machine, b, true) {
                Ok(nb) => {
                    if nb[1] < b[1] {
                        binding = Some(i);
                    }
                    b = nb;
                }
                Err(_) => return none(Some(i)),
            }
        }
        return Found {
            band: Some(b),
            at_machine: true,
            binding,
        };
    }
    // No common band reaches above `k`; it is the least top of the bands
    // found so far, and every band found holds it or lowers it.
    let mut k = top;
    let mut binding = None;
    let mut bands: Vec<Option<[f64; 2]>> = vec![None; cases.len()];
    let mut hints = vec![0usize; cases.len()];
    loop {
        let mut moved = false;
        for (i, c) in cases.iter().enumerate() {
            if bands[i].is_some_and(|b| b[0] <= k && k <= b[1]) {
                continue;
            }
            let Some(b) = case_band_below(c, rig, k, floor, &mut hints[i]) else {
                return none(Some(i));
            };
            bands[i] = Some(b);
            if b[1] < k {
                k = b[1];
                binding = Some(i);
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    let lo = bands.iter().flatten().map(|b| b[0]).fold(0.0, f64::max);
    Found {
        band: Some([lo, k]),
        at_machine: false,
        binding,
    }
}

/// One push's highest band at or below `k` (its top at most `k`): the
/// scan of [`stable_band`], with `hint` the angle that failed last.
fn case_band_below(
    c: &PushCase,
    rig: &Rig,
    k: f64,
    floor: f64,
    hint: &mut usize,
) -> Option<[f64; 2]> {
    let ok = |th: f64, k: f64| c.stable_at(rig, th, k);
    let mut stable_at = |k: f64| {
        if !ok(c.angles[*hint], k) {
            return false;
        }
        match c.angles.iter().position(|&th| !ok(th, k)) {
            Some(a) => {
                *hint = a;
                false
            }
            None => true,
        }
    };
    let (mut g, mut above) = (k, k);
    loop {
        if stable_at(g) {
            break;
        }
        if g <= 0.0 {
            return None;
        }
        // The band's top lies below the last grid point that failed.
        above = g;
        let next = g / SCAN_RATIO;
        g = if next < floor { 0.0 } else { next };
    }
    band_at(c, rig, g, [0.0, above], true).ok()
}

/// The shortest fence, from `floor` up to `cap`, on which the push stays in
/// `V_stable` at every sampled angle at `k`; `None` if even `cap` is too
/// short.
pub fn shortest_fence(
    cfg: &PushConfig,
    pivot: Pivot,
    push: f64,
    k: f64,
    floor: f64,
    cap: f64,
) -> Option<f64> {
    shortest_fence_of(&PushCase::new(cfg.clone(), push), pivot, k, floor, cap)
}

/// [`shortest_fence`] of one motion, at push `k`.
pub fn shortest_fence_of(c: &PushCase, pivot: Pivot, k: f64, floor: f64, cap: f64) -> Option<f64> {
    let mut best = floor.max(c.cfg.min_fence()).max(1e-9 * c.cfg.r_max);
    let ok_at = |j: usize, l: f64| c.stable_at(&Rig { fence: l, pivot }, c.angles[j], k);
    // As in [`band_at`]: a coarse pass, then [`refine`]. Each angle holds on
    // every fence from `known[j]` up.
    let mut known = vec![best; c.angles.len()];
    let mut last = None;
    for (j, kn) in known.iter_mut().enumerate() {
        let ok = |l: f64| ok_at(j, l);
        if !ok(best) {
            if best >= cap {
                return None;
            }
            // The fence needed is usually a hair past the last angle's.
            let (mut bad, mut hi) = (best, (best * (1.0 + COARSE_TOL)).min(cap));
            while !ok(hi) {
                if hi >= cap {
                    return None;
                }
                bad = hi;
                hi = (hi * 2.0).min(cap);
            }
            let (good, bad) = bracket(hi, bad, ok, COARSE_TOL);
            best = good;
            last = Some((j, bad));
        }
        *kn = best;
    }
    if let Some((i, bad)) = last {
        best = refine(&known, (i, best, bad), ok_at, |kn, t| kn <= t);
    }
    Some(best)
}
