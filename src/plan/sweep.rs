//! The breadth-first search's inner loop: every valid action of a state
//! with the set it leads to, in one sweep over the push range.

use super::reach::{Fence, ReachRule};
use super::{ClassSet, PlanOptions, allowed_range};
use crate::angle::{self, ANGLE_TOL, rad};
use crate::mechanics::PushFunction;

/// Every valid action of a state with the set it leads to, in one sweep over
/// the push range (the breadth-first search's inner loop).
///
/// As `alpha` grows past a cut point `s - d`, the orientation `s - alpha`
/// falls below the divergent orientation `d` into the next basin clockwise,
/// so exactly one element's image moves to the previous stable edge. The
/// sweep starts from the image at the widest range's midpoint (computed with
/// [`apply`]) and walks the cut points outwards in both directions, so each
/// range costs `O(1)` plus copying the bitset, instead of `|S| log n`.
pub fn successors(
    pf: &PushFunction,
    state: &[usize],
    opts: &PlanOptions,
) -> Vec<((f64, f64), f64, ClassSet)> {
    Sweeper::new(pf, opts).successors(state)
}

/// Precomputed cut points per class for [`successors`].
pub struct Sweeper<'a> {
    pf: &'a PushFunction,
    lo: f64,
    hi: f64,
    min_w: f64,
    /// Every class's cut points inside the allowed range, with the class,
    /// in increasing order: a state's events are the ones of its classes,
    /// already sorted.
    cuts: Vec<(f64, u32)>,
    /// Each stable edge's class ([`PushFunction::class_of`]).
    class: Vec<usize>,
    /// The fence's reach, when the plan must respect it: actions whose
    /// release some possible orientation cannot make are not visited.
    reach: Option<ReachRule<'a>>,
    /// For parts of at most 64 classes (else empty): `fine[i * q + c]` is
    /// class `c`'s image, as a one-bit word, for pushes in the `i`-th
    /// interval between consecutive cut points of all classes (`cuts`):
    /// a state's successor on one of its ranges is the union of its
    /// members' words on an interval inside it.
    fine: Vec<u64>,
    /// The interval [`Sweeper::reach_span`] found, once asked: the fence's
    /// reach takes no push outside it.
    span: std::cell::Cell<Option<(f64, f64)>>,
}

impl<'a> Sweeper<'a> {
    /// Precompute the cut points of every class.
    pub fn new(pf: &'a PushFunction, opts: &PlanOptions) -> Sweeper<'a> {
        let (lo, hi) = allowed_range(opts);
        let mut cuts: Vec<(f64, u32)> = (0..pf.classes())
            .flat_map(|c| {
                let sa = pf.stable[c].angle;
                pf.divergent
                    .iter()
                    .map(move |d| (angle::wrap_pi(sa - d.angle), c as u32))
                    .filter(|&(x, _)| x > lo && x < hi)
            })
            .collect();
        cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let class: Vec<usize> = (0..pf.stable.len()).map(|j| pf.class_of(j)).collect();
        Sweeper {
            pf,
            fine: fine_images(pf, &class, &cuts, (lo, hi)),
            class,
            lo,
            hi,
            min_w: rad(opts.min_range_deg),
            cuts,
            reach: opts
                .fence_reach
                .then(|| ReachRule::new(pf, Fence::of(&opts.machine, pf))),
            span: std::cell::Cell::new(None),
        }
    }

    /// An interval holding every push the search may take from any state
    /// when the fence's reach filters them (the allowed range otherwise,
    /// or for more than 4,095 cut points).
    ///
    /// A push taken is the midpoint of a valid range of its state, whose
    /// ends are the allowed range's ends or cut points of the state's
    /// classes, and every class of the state lands clear at it. So a
    /// midpoint of two ends at which the classes of those ends do not
    /// both land clear (or whose range is too narrow to be valid) is no
    /// state's push. Scanning the midpoints from each end of the allowed
    /// range inwards, the first one that may be a push bounds them all.
    pub fn reach_span(&self) -> (f64, f64) {
        self.reach_span_within(16)
    }

    /// [`Sweeper::reach_span`] with a scan of at most `per_end` steps per
    /// end of a range, per end of the allowed range.
    fn reach_span_within(&self, per_end: usize) -> (f64, f64) {
        let (lo, hi) = (self.lo, self.hi);
        let Some(rule) = &self.reach else {
            return (lo, hi);
        };
        // The ends: lo, every cut point (with its class), hi.
        let ends: Vec<(f64, Option<usize>)> = std::iter::once((lo, None))
            .chain(self.cuts.iter().map(|&(c, s)| (c, Some(s as usize))))
            .chain(std::iter::once((hi, None)))
            .collect();
        let n = ends.len();
        // A bounded scan (each step may land the part once or twice); one
        // cut short bounds the pushes by the midpoints it has not reached.
        let budget = per_end * n;
        if n > 1 << 12 {
            return (lo, hi);
        }
        // Each class's cut points, in order.
        let mut own: Vec<Vec<f64>> = vec![Vec::new(); self.pf.classes()];
        for &(c, s) in &self.cuts {
            own[s as usize].push(c);
        }
        let min_w = self.min_w;
        let may_push = |i: usize, j: usize| {
            let (a, b) = (ends[i], ends[j]);
            if !valid_width(b.0 - a.0, min_w) {
                return false;
            }
            // A cut point of either class between the ends (past the
            // grouping of nearby cut points) would end a range there.
            let (x, y) = (a.0 + 2.0 * ANGLE_TOL, b.0 - 2.0 * ANGLE_TOL);
            let inside = |c: usize| {
                let k = own[c].partition_point(|&t| t <= x);
                own[c].get(k).is_some_and(|&t| t < y)
            };
            if [a.1, b.1].iter().flatten().any(|&c| inside(c)) {
                return false;
            }
            let alpha = 0.5 * (a.0 + b.0);
            [a.1, b.1].iter().flatten().all(|&c| rule.ok(&[c], alpha))
        };
        // Downwards from hi: pairs by decreasing sum, each end i with its
        // partners j from the top.
        let top = || {
            let mut heap: std::collections::BinaryHeap<Pair> = (0..n - 1)
                .map(|i| Pair::new(ends[i].0 + ends[n - 1].0, i, n - 1))
                .collect();
            for _ in 0..budget {
                let p = heap.pop()?;
                if may_push(p.i, p.j) {
                    return Some(0.5 * p.sum);
                }
                if p.j > p.i + 1 {
                    heap.push(Pair::new(ends[p.i].0 + ends[p.j - 1].0, p.i, p.j - 1));
                }
            }
            heap.peek().map(|p| 0.5 * p.sum)
        };
        // Upwards from lo: by increasing sum (a max-heap of negated sums).
        let bottom = || {
            let mut heap: std::collections::BinaryHeap<Pair> = (1..n)
                .map(|j| Pair::new(-(ends[0].0 + ends[j].0), 0, j))
                .collect();
            for _ in 0..budget {
                let p = heap.pop()?;
                if may_push(p.i, p.j) {
                    return Some(-0.5 * p.sum);
                }
                if p.i + 1 < p.j {
                    heap.push(Pair::new(-(ends[p.i + 1].0 + ends[p.j].0), p.i + 1, p.j));
                }
            }
            heap.peek().map(|p| -0.5 * p.sum)
        };
        let (bottom, top) = (bottom(), top());
        // (The pair of the range's own ends takes no landing, so a scan
        // ends there at the latest; the margin covers any rounding in
        // later uses.)
        let span = (
            bottom.map_or(lo, |b| (b - 1e-9).max(lo)),
            top.map_or(hi, |t| (t + 1e-9).min(hi)),
        );
        self.span.set(Some(span));
        span
    }

    /// Whether actions are filtered by the fence's reach.
    pub fn respects_reach(&self) -> bool {
        self.reach.is_some()
    }

    /// The valid actions of `state` (class indices) with their ranges and
    /// successor sets, widest first (ties: smaller |push| first).
    pub fn successors(&self, state: &[usize]) -> Vec<((f64, f64), f64, ClassSet)> {
        let mut out = Vec::new();
        self.visit(state, |r, a, set| out.push((r, a, set.clone())));
        out.sort_by(|x, y| {
            let (wx, wy) = (x.0.1 - x.0.0, y.0.1 - y.0.0);
            wy.total_cmp(&wx).then(x.1.abs().total_cmp(&y.1.abs()))
        });
        out
    }

    /// Call `f(range, push, successor)` for every valid range of `state`,
    /// in sweep order, without allocating per range.
    pub fn visit(&self, state: &[usize], mut f: impl FnMut((f64, f64), f64, &ClassSet)) {
        self.visit_unchecked(state, |r, alpha, set| {
            if self.allowed(state, alpha) {
                f(r, alpha, set);
            }
        });
    }

    /// Whether the fence can take push `alpha` from `state` (always, when
    /// the plan ignores the fence's reach).
    pub fn allowed(&self, state: &[usize], alpha: f64) -> bool {
        self.reach.as_ref().is_none_or(|rr| {
            // (Outside the span, once found, no state's push is taken:
            // no landing needed to say so.)
            self.span
                .get()
                .is_none_or(|(lo, hi)| lo <= alpha && alpha <= hi)
                && rr.ok(state, alpha)
        })
    }

    /// [`Sweeper::visit`] without the fence's reach: the caller checks
    /// [`Sweeper::allowed`] for the successors it keeps (the check is the
    /// costly part, and most successors are sets seen before).
    pub fn visit_unchecked(&self, state: &[usize], f: impl FnMut((f64, f64), f64, &ClassSet)) {
        if self.fine.is_empty() {
            self.visit_moving(state, f);
        } else {
            self.visit_words(state, f);
        }
    }

    /// [`Sweeper::visit_unchecked`] by the table of images ([`fine_images`]):
    /// each valid range's successor is its members' images on one interval
    /// of the finest partition inside it.
    fn visit_words(&self, state: &[usize], mut f: impl FnMut((f64, f64), f64, &ClassSet)) {
        let q = self.pf.classes();
        let (lo, hi, min_w) = (self.lo, self.hi, self.min_w);
        let word = state.iter().fold(0u64, |w, &s| w | 1 << s);
        // The ranges' bounds (lo, the state's distinct cut points, hi), as
        // [`Sweeper::visit_moving`] groups them, and for each range the
        // finest interval just past its lower bound's last cut point (so
        // past every cut point of the state up to it).
        let mut bounds: Vec<f64> = Vec::with_capacity(state.len() * self.pf.divergent.len() + 2);
        let mut fine_at: Vec<u32> = Vec::with_capacity(bounds.capacity());
        // The state's cut points (gathered without a branch).
        let mut ev: Vec<u32> = vec![0; self.cuts.len()];
        let mut len = 0;
        for (g, &(_, s)) in self.cuts.iter().enumerate() {
            ev[len] = g as u32;
            len += (word >> s & 1) as usize;
        }
        bounds.push(lo);
        fine_at.push(0);
        for &g in &ev[..len] {
            let (g, c) = (g as usize, self.cuts[g as usize].0);
            if c - bounds.last().copied().unwrap_or(lo) > ANGLE_TOL {
                bounds.push(c);
                fine_at.push(g as u32 + 1);
            } else if let Some(last) = fine_at.last_mut() {
                *last = g as u32 + 1;
            }
        }
        bounds.push(hi);
        let nr = fine_at.len();
        let valid = |k: usize| valid_range(&bounds, k, min_w);
        let Some(start) = widest_valid(&bounds, min_w) else {
            return;
        };
        let mut set = ClassSet::empty(q);
        // The sweep's order: the widest range, then outwards forwards and
        // backwards.
        for k in std::iter::once(start)
            .chain(start + 1..nr)
            .chain((0..start).rev())
        {
            if !valid(k) {
                continue;
            }
            let row = &self.fine[fine_at[k] as usize * q..][..q];
            set.set_word0(state.iter().fold(0u64, |w, &s| w | row[s]));
            let r = (bounds[k], bounds[k + 1]);
            f(r, 0.5 * (r.0 + r.1), &set);
        }
    }

    /// [`Sweeper::visit_unchecked`] by moving the members' images across
    /// the cut points (for parts of more than 64 classes).
    fn visit_moving(&self, state: &[usize], mut f: impl FnMut((f64, f64), f64, &ClassSet)) {
        let pf = self.pf;
        let class = &self.class;
        let (lo, hi, min_w) = (self.lo, self.hi, self.min_w);
        let m = pf.stable.len();
        let q = pf.classes();
        // The events: each cut point of the state's classes, with the
        // element's place in `state`.
        let mut place = vec![u32::MAX; q];
        for (i, &s) in state.iter().enumerate() {
            place[s] = i as u32;
        }
        // (Written without a branch: membership is a coin toss to the
        // processor.)
        let mut ev: Vec<(f64, u32)> = vec![(0.0, 0); self.cuts.len() + 1];
        let mut len = 0;
        for &(c, s) in &self.cuts {
            let i = place[s as usize];
            ev[len] = (c, i);
            len += usize::from(i != u32::MAX);
        }
        ev.truncate(len);
        // Boundaries of the ranges: lo, distinct event angles, hi. Range k
        // lies between bounds[k] and bounds[k + 1]; the events at bounds[k]
        // are ev[group_start[k]..group_start[k + 1]].
        let mut bounds: Vec<f64> = Vec::with_capacity(ev.len() + 2);
        let mut group_start: Vec<usize> = Vec::with_capacity(ev.len() + 2);
        bounds.push(lo);
        group_start.push(0);
        for (k, &(c, _)) in ev.iter().enumerate() {
            if c - bounds.last().copied().unwrap_or(lo) > ANGLE_TOL {
                bounds.push(c);
                group_start.push(k);
            }
        }
        group_start.push(ev.len());
        bounds.push(hi);
        let nr = bounds.len() - 1;
        let valid = |k: usize| valid_range(&bounds, k, min_w);
        let Some(start) = widest_valid(&bounds, min_w) else {
            return;
        };
        let mid = 0.5 * (bounds[start] + bounds[start + 1]);
        // Image (stable index) of each element at the start range.
        let mut img: Vec<usize> = Vec::with_capacity(state.len());
        for &s in state {
            match pf.push_index(pf.stable[s].angle - mid) {
                Some(j) => img.push(j),
                None => return,
            }
        }
        let mut count = vec![0u32; q];
        let mut set = ClassSet::empty(q);
        for &j in &img {
            let c = class[j];
            count[c] += 1;
            set.insert(c);
        }
        let mut record = |k: usize, set: &ClassSet| {
            if valid(k) {
                let r = (bounds[k], bounds[k + 1]);
                f(r, 0.5 * (r.0 + r.1), set);
            }
        };
        let mv = |i: u32, up: bool, img: &mut [usize], count: &mut [u32], set: &mut ClassSet| {
            let i = i as usize;
            let old = img[i];
            let new = match (up, old) {
                (true, o) if o + 1 == m => 0,
                (true, o) => o + 1,
                (false, 0) => m - 1,
                (false, o) => o - 1,
            };
            img[i] = new;
            let (co, cn) = (class[old], class[new]);
            count[co] -= 1;
            set.assign(co, count[co] != 0);
            count[cn] += 1;
            set.insert(cn);
        };
        record(start, &set);
        // Forwards: crossing the events at bounds[k] moves elements clockwise.
        {
            let (mut img, mut count, mut set) = (img.clone(), count.clone(), set.clone());
            for k in start + 1..nr {
                for &(_, i) in &ev[group_start[k]..group_start[k + 1]] {
                    mv(i, false, &mut img, &mut count, &mut set);
                }
                record(k, &set);
            }
        }
        // Backwards: un-crossing the events at bounds[k + 1] moves them back.
        for k in (0..start).rev() {
            for &(_, i) in &ev[group_start[k + 1]..group_start[k + 2]] {
                mv(i, true, &mut img, &mut count, &mut set);
            }
            record(k, &set);
        }
    }
}

/// Whether range `k` of a sweep, from `bounds[k]` to `bounds[k + 1]`, is
/// valid: wider than the angle tolerance and at least `min_w`.
fn valid_range(bounds: &[f64], k: usize, min_w: f64) -> bool {
    valid_width(bounds[k + 1] - bounds[k], min_w)
}

/// Whether a range `w` wide is valid: wider than the angle tolerance and
/// at least `min_w`.
fn valid_width(w: f64, min_w: f64) -> bool {
    w > ANGLE_TOL && w >= min_w - 1e-12
}

/// The widest valid range of a sweep (the last of equals), where it starts.
fn widest_valid(bounds: &[f64], min_w: f64) -> Option<usize> {
    // (A plain loop, faster in the profile. Valid ranges are wider than
    // the angle tolerance, so `>=` orders them as `total_cmp` does, and it
    // keeps the last of equals as `max_by` did.)
    let mut best: Option<(usize, f64)> = None;
    for (k, b) in bounds.windows(2).enumerate() {
        let w = b[1] - b[0];
        if valid_range(bounds, k, min_w) && best.is_none_or(|(_, bw)| w >= bw) {
            best = Some((k, w));
        }
    }
    best.map(|(k, _)| k)
}

/// Two ends of ranges by the sum of their angles (ties: by index, so the
/// scan's order is fixed).
struct Pair {
    sum: f64,
    i: usize,
    j: usize,
}

impl Pair {
    fn new(sum: f64, i: usize, j: usize) -> Pair {
        Pair { sum, i, j }
    }
}

impl PartialEq for Pair {
    fn eq(&self, other: &Pair) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}

impl Eq for Pair {}

impl PartialOrd for Pair {
    fn partial_cmp(&self, other: &Pair) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Pair {
    fn cmp(&self, other: &Pair) -> std::cmp::Ordering {
        self.sum
            .total_cmp(&other.sum)
            .then(other.i.cmp(&self.i))
            .then(other.j.cmp(&self.j))
    }
}

/// The image of every class on every interval between consecutive cut
/// points `cuts` (all classes', sorted) in `allowed`, as one-bit words
/// (`fine[i * q + c]`, interval `i` lying past cut points `0..i`); empty
/// for more than 64 classes. A class's image moves to the previous stable
/// edge at each of its own cut points, from its image at the middle of its
/// widest interval between them.
fn fine_images(
    pf: &PushFunction,
    class: &[usize],
    cuts: &[(f64, u32)],
    (lo, hi): (f64, f64),
) -> Vec<u64> {
    let q = pf.classes();
    let m = pf.stable.len();
    if q > 64 || m == 0 {
        return Vec::new();
    }
    let nf = cuts.len() + 1;
    let mut fine = vec![0u64; nf * q];
    let mut own: Vec<usize> = Vec::new();
    for c in 0..q {
        own.clear();
        own.extend((0..cuts.len()).filter(|&g| cuts[g].1 as usize == c));
        // The class's own intervals: gap t lies between its cut points
        // t - 1 and t (lo and hi at the ends).
        let edge = |t: usize| match t {
            0 => lo,
            t if t > own.len() => hi,
            t => cuts[own[t - 1]].0,
        };
        let widest = (0..=own.len())
            .max_by(|&a, &b| (edge(a + 1) - edge(a)).total_cmp(&(edge(b + 1) - edge(b))))
            .unwrap_or(0);
        let mid = 0.5 * (edge(widest) + edge(widest + 1));
        let Some(j0) = pf.push_index(pf.stable[c].angle - mid) else {
            return Vec::new();
        };
        let mut t = 0;
        for i in 0..nf {
            while t < own.len() && own[t] < i {
                t += 1;
            }
            // Past `t` of its cut points: `t - widest` steps down from j0.
            let j = (j0 as isize - (t as isize - widest as isize)).rem_euclid(m as isize) as usize;
            fine[i * q + c] = 1 << class[j];
        }
    }
    fine
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;
    use crate::part::samples::jittered_ngon;
    use crate::plan::{Preset, actions, apply};

    #[test]
    fn sweep_matches_apply() {
        for seed in 0..40 {
            let v = jittered_ngon(5 + seed as usize % 9, 40.0, 0.6, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            for preset in Preset::ALL {
                for min in [0.0, 5.0] {
                    let opts = PlanOptions {
                        min_range_deg: min,
                        ..PlanOptions::with_preset(preset)
                    };
                    let q = pf.classes();
                    // The full set and a few subsets.
                    for mask in [u64::MAX, 0b1011, 0b110, 0b10101] {
                        let state: Vec<usize> = (0..q).filter(|i| mask & (1 << i) != 0).collect();
                        if state.is_empty() {
                            continue;
                        }
                        let a = actions(&pf, &state, &opts);
                        let s = successors(&pf, &state, &opts);
                        assert_eq!(a.len(), s.len());
                        for (r, alpha, set) in &s {
                            assert_eq!(
                                apply(&pf, &state, *alpha).as_ref(),
                                Some(set),
                                "seed {seed} {r:?}"
                            );
                            assert!(a.iter().any(|(r2, a2)| r2 == r && a2 == alpha));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn every_push_the_fence_can_take_lies_in_the_reach_span() {
        // Every valid action of every state (all subsets of the classes),
        // with the reach, against the span the scan finds.
        let (mut narrowed, mut pushes, mut short) = (0, 0, 0);
        for seed in 0..30 {
            let v = jittered_ngon(4 + seed as usize % 5, 40.0, 0.6, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            let q = pf.classes();
            if q > 9 {
                continue;
            }
            let r = crate::plan::reach::max_radius(&pf);
            for (min, fence) in [(0.0, 0.0), (5.0, 0.0), (0.0, 3.0 * r)] {
                let mut opts = PlanOptions {
                    min_range_deg: min,
                    ..PlanOptions::default()
                };
                opts.machine.fence_length = fence;
                // A scan cut short bounds the pushes too, by less.
                let (slo, shi) = Sweeper::new(&pf, &opts).reach_span_within(1);
                let sw = Sweeper::new(&pf, &opts);
                let (lo, hi) = sw.reach_span();
                let (alo, ahi) = allowed_range(&opts);
                assert!(alo <= lo && lo <= hi && hi <= ahi);
                assert!(alo <= slo && slo <= lo && hi <= shi && shi <= ahi);
                if (slo, shi) != (lo, hi) {
                    short += 1;
                }
                if lo > alo || hi < ahi {
                    narrowed += 1;
                }
                for mask in 1u32..(1 << q) {
                    let state: Vec<usize> = (0..q).filter(|i| mask >> i & 1 == 1).collect();
                    sw.visit(&state, |_, alpha, _| {
                        pushes += 1;
                        assert!(
                            lo <= alpha && alpha <= hi,
                            "seed {seed}: push {alpha} outside {lo}..{hi}"
                        );
                    });
                    // (The short scan's span holds the full one's, so it
                    // holds these pushes too.)
                }
            }
        }
        assert!(narrowed > 20, "{narrowed}");
        assert!(pushes > 1000, "{pushes}");
        assert!(short > 5, "{short}");
    }
}
