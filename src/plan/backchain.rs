//! Goldberg's backchaining over arcs of stable orientations, for minimum
//! range 0 (Goldberg 1993; DOMAIN.md, "The planner's rule").
//!
//! Backwards from the single orientations: an arc `A` of consecutive stable
//! orientations (classes, on the circle modulo the symmetry period `T`) has
//! as preimage under a catch the open interval `I_A` from the divergent
//! orientation before its first class to the one after its last. A push
//! `alpha` followed by a catch sends an arc `B` into `A` iff `B - alpha`
//! lies inside `I_A` (modulo `T`), i.e. iff `alpha` lies in an open interval
//! of width `|I_A| - span(B)`, shifted by multiples of `T` and intersected
//! with the allowed push range. The arcs so reached are exact backward sets:
//! a set of orientations is solvable in `n` stages iff it lies in an arc
//! solvable in `n` stages. For each start class only the longest solvable
//! arc matters, so each layer is `O(q^2 log q)` for `q` classes.

use super::{
    ClassSet, Plan, PlanOptions, Planner, Sweeper, allowed_range, apply, assemble,
    equivalence_ranges,
};
use crate::angle;
use crate::mechanics::PushFunction;

/// Why backchaining found no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BackchainError {
    /// No arc grows to the full set with pushes in the allowed range.
    #[error("no plan exists with pushes in the allowed range")]
    NotOrientable,
    /// The forward reconstruction did not follow the backward layers
    /// (a numerical corner case; it should not happen).
    #[error("backchaining could not rebuild the plan forwards")]
    Reconstruction,
    /// The search was cancelled ([`super::control`]).
    #[error("cancelled")]
    Cancelled,
}

/// Arc geometry on the unwrapped circle of classes.
struct Arcs {
    q: usize,
    t: f64,
    s: Vec<f64>,
    bl: Vec<f64>,
    br: Vec<f64>,
    allowed: (f64, f64),
}

impl Arcs {
    fn new(pf: &PushFunction, opts: &PlanOptions) -> Arcs {
        Arcs::within(pf, allowed_range(opts))
    }

    /// The arcs with pushes in `allowed` (radians).
    fn within(pf: &PushFunction, allowed: (f64, f64)) -> Arcs {
        let q = pf.classes();
        let st = &pf.stable[..q];
        Arcs {
            q,
            t: pf.period(),
            s: st.iter().map(|e| e.angle).collect(),
            bl: st
                .iter()
                .map(|e| angle::ccw_dist(e.basin.0, e.angle))
                .collect(),
            br: st
                .iter()
                .map(|e| angle::ccw_dist(e.angle, e.basin.1))
                .collect(),
            allowed,
        }
    }

    /// Unwrapped angle of class index `j` (any `j >= 0`).
    fn at(&self, j: usize) -> f64 {
        self.s[j % self.q] + (j / self.q) as f64 * self.t
    }

    /// Width of the preimage interval `I_A` of arc `(a, la)`.
    fn preimage_width(&self, a: usize, la: usize) -> f64 {
        let last = a + la - 1;
        (self.at(last) + self.br[last % self.q]) - (self.at(a) - self.bl[a % self.q])
    }

    /// The widest open interval of pushes, within the allowed range, that
    /// sends arc `(b, lb)` into arc `(a, la)`.
    fn feasible(&self, b: usize, lb: usize, a: usize, la: usize) -> Option<(f64, f64)> {
        let last_a = a + la - 1;
        let dl = self.at(a) - self.bl[a % self.q];
        let dr = self.at(last_a) + self.br[last_a % self.q];
        let x = self.at(b + lb - 1) - dr;
        let y = self.at(b) - dl;
        if y - x <= 0.0 {
            return None;
        }
        let (lo, hi) = self.allowed;
        let mut z = ((x - hi) / self.t).floor() + 1.0;
        let mut best: Option<(f64, f64)> = None;
        while y - z * self.t > lo {
            let (u, v) = ((x - z * self.t).max(lo), (y - z * self.t).min(hi));
            if v > u && best.is_none_or(|(bu, bv)| v - u > bv - bu) {
                best = Some((u, v));
            }
            z += 1.0;
        }
        best
    }
}

/// The largest arc length in `[from, max]` for which `ok` holds, given that
/// `ok` only gets harder as the arc grows (`from` is taken as known).
fn longest(from: usize, max: usize, ok: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (from, max);
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    lo
}

/// The backward layers: `layers[n][b]` is the length of the longest arc
/// starting at class `b` that `n` stages can collapse to one orientation.
/// Ends at the first layer with a full-length arc.
fn layers(ar: &Arcs) -> Result<Vec<Vec<usize>>, BackchainError> {
    let q = ar.q;
    let mut layers = vec![vec![1usize; q]];
    // When the allowed range is at least a period wide every shift is
    // available, so only lengths matter (Goldberg's original setting): an arc
    // is solvable in one more stage iff its span is below the widest
    // preimage `|I_A|` of the arcs solvable now.
    let any_shift = ar.allowed.1 - ar.allowed.0 >= ar.t;
    loop {
        let prev = layers.last().cloned().unwrap_or_default();
        if prev.contains(&q) {
            return Ok(layers);
        }
        if super::control::checkpoint(q as u64) {
            return Err(BackchainError::Cancelled);
        }
        let mut next = prev.clone();
        if any_shift {
            let w = (0..q)
                .map(|a| ar.preimage_width(a, prev[a]))
                .fold(0.0, f64::max);
            for (b, nb) in next.iter_mut().enumerate() {
                *nb = longest(*nb, q, |l| ar.at(b + l - 1) - ar.at(b) < w);
            }
            if next == prev {
                return Err(BackchainError::NotOrientable);
            }
            layers.push(next);
            continue;
        }
        for (b, nb) in next.iter_mut().enumerate() {
            for (a, &la) in prev.iter().enumerate() {
                *nb = longest(*nb, q, |l| ar.feasible(b, l, a, la).is_some());
            }
        }
        if next == prev {
            return Err(BackchainError::NotOrientable);
        }
        layers.push(next);
    }
}

/// Length of the shortest plan (minimum range 0), or `None` if none exists
/// with pushes in the allowed range.
pub fn backchain_length(pf: &PushFunction, opts: &PlanOptions) -> Option<usize> {
    let ar = Arcs::new(pf, opts);
    layers(&ar).ok().map(|l| l.len() - 1)
}

/// A shortest plan with minimum range 0 by backchaining, rebuilt forwards:
/// at each stage the widest push interval that sends the current set into
/// an arc solvable in one stage fewer, and within it the widest equivalence
/// range's midpoint.
pub fn plan_backchain(pf: &PushFunction, opts: &PlanOptions) -> Result<Plan, BackchainError> {
    let ar = Arcs::new(pf, opts);
    let q = ar.q;
    let layers = layers(&ar)?;
    let n = layers.len() - 1;
    let mut cur: Vec<usize> = (0..q).collect();
    let mut pushes = Vec::with_capacity(n);
    for k in (1..=n).rev() {
        if super::control::checkpoint(q as u64) {
            return Err(BackchainError::Cancelled);
        }
        let target = &layers[k - 1];
        let mut best: Option<(f64, f64)> = None;
        // With every shift available only the widest target and the
        // tightest arc around the current set matter.
        let any_shift = ar.allowed.1 - ar.allowed.0 >= ar.t;
        let widest = (0..q)
            .max_by(|&x, &y| {
                ar.preimage_width(x, target[x])
                    .total_cmp(&ar.preimage_width(y, target[y]))
            })
            .unwrap_or(0);
        let span_from = |b: usize| cur.iter().map(|&c| (c + q - b) % q).max().unwrap_or(0) + 1;
        let starts: Vec<usize> = if any_shift {
            cur.iter()
                .copied()
                .min_by(|&x, &y| {
                    let sx = ar.at(x + span_from(x) - 1) - ar.at(x);
                    let sy = ar.at(y + span_from(y) - 1) - ar.at(y);
                    sx.total_cmp(&sy)
                })
                .into_iter()
                .collect()
        } else {
            cur.clone()
        };
        for &b in &starts {
            let lb = span_from(b);
            let targets: Vec<(usize, usize)> = if any_shift {
                vec![(widest, target[widest])]
            } else {
                target.iter().copied().enumerate().collect()
            };
            for (a, la) in targets {
                if let Some((u, v)) = ar.feasible(b, lb, a, la)
                    && best.is_none_or(|(bu, bv)| v - u > bv - bu)
                {
                    best = Some((u, v));
                }
            }
        }
        let (u, v) = best.ok_or(BackchainError::Reconstruction)?;
        // The widest equivalence range inside the feasible interval.
        let alpha = equivalence_ranges(pf, &cur, (u, v))
            .into_iter()
            .max_by(|x, y| (x.1 - x.0).total_cmp(&(y.1 - y.0)))
            .map(|(x, y)| 0.5 * (x + y))
            .ok_or(BackchainError::Reconstruction)?;
        cur = apply(pf, &cur, alpha)
            .ok_or(BackchainError::Reconstruction)?
            .to_vec();
        pushes.push(alpha);
    }
    let zero = PlanOptions {
        min_range_deg: 0.0,
        ..opts.clone()
    };
    assemble(pf, &pushes, &zero, Planner::Backchain).ok_or(BackchainError::Reconstruction)
}

/// Exact shortest plan lengths with minimum range 0 for any set of classes,
/// from the backward layers: a lower bound on the length under any positive
/// minimum range (whose valid pushes are a subset), used to guide the
/// search under the paper's rule.
pub struct LowerBound {
    q: usize,
    layers: Vec<Vec<usize>>,
    /// `first[b * (q + 1) + len]`: the first layer whose longest arc from
    /// class `b` covers `len` classes (the last layer when none does); for
    /// up to [`LowerBound::TABLED`] classes (else a binary search over the
    /// layers finds it).
    first: Option<Vec<u16>>,
}

impl LowerBound {
    /// The most classes whose first layers are tabled (a table of
    /// `q (q + 1)` entries).
    pub const TABLED: usize = 1000;

    /// The layers for `pf` under the options' push range; `None` when even
    /// minimum range 0 cannot orient the part (then no plan exists at all).
    pub fn new(pf: &PushFunction, opts: &PlanOptions) -> Option<LowerBound> {
        LowerBound::within(pf, allowed_range(opts))
    }

    /// The layers with pushes in `allowed` (radians): a lower bound for any
    /// search whose pushes all lie in it.
    pub fn within(pf: &PushFunction, allowed: (f64, f64)) -> Option<LowerBound> {
        let ar = Arcs::within(pf, allowed);
        let layers = layers(&ar).ok()?;
        let q = ar.q;
        let last = layers.len().saturating_sub(1);
        let first = (q <= Self::TABLED && last <= usize::from(u16::MAX)).then(|| {
            let mut first = vec![last as u16; q * (q + 1)];
            for b in 0..q {
                // The longest arc from b only grows with the layers.
                let mut n = 0;
                for len in 0..=q {
                    while n < last && layers[n][b] < len {
                        n += 1;
                    }
                    if layers[n][b] >= len {
                        first[b * (q + 1) + len] = n as u16;
                    }
                }
            }
            first
        });
        Some(LowerBound { q, layers, first })
    }

    /// The first layer whose longest arc from class `b` covers `len`
    /// classes, if one does.
    fn first_layer(&self, b: usize, len: usize) -> Option<usize> {
        if let Some(first) = &self.first {
            let n = usize::from(first[b * (self.q + 1) + len]);
            return (self.layers[n][b] >= len).then_some(n);
        }
        let (mut lo, mut hi) = (0, self.layers.len().checked_sub(1)?);
        if self.layers[hi][b] < len {
            return None;
        }
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.layers[mid][b] >= len {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        Some(lo)
    }

    /// Stages needed (with minimum range 0) to collapse `set` (sorted class
    /// indices) to one orientation.
    pub fn of(&self, set: &[usize]) -> usize {
        let q = self.q;
        let mut best = self.layers.len().saturating_sub(1);
        let k = set.len();
        for (i, &b) in set.iter().enumerate() {
            // The arc from b must reach the farthest member CCW: in a
            // sorted set, the one just before b (cyclically).
            let p = if i == 0 { set[k - 1] } else { set[i - 1] };
            let len = if p >= b { p - b } else { p + q - b } + 1;
            if let Some(n) = self.first_layer(b, len) {
                best = best.min(n);
            }
        }
        best
    }
}

/// The lower bound of each set, computed once over every round of a
/// deepening search (the robust one's, the breadth-first one's): a table
/// of `2^q` entries for at most [`super::set::DENSE_CLASSES`] classes
/// (`u16::MAX`: not yet), none otherwise.
pub(crate) struct BoundMemo(Vec<u16>);

impl BoundMemo {
    pub(crate) fn new(q: usize) -> BoundMemo {
        BoundMemo(if q <= super::set::DENSE_CLASSES {
            vec![u16::MAX; 1 << q]
        } else {
            Vec::new()
        })
    }

    /// The lower bound of `set` (`members`: a buffer for its classes).
    pub(crate) fn of(
        &mut self,
        lb: &LowerBound,
        set: &ClassSet,
        members: &mut Vec<usize>,
    ) -> usize {
        let mut compute = || {
            members.clear();
            members.extend(set.iter());
            lb.of(members)
        };
        let Some(slot) = self.0.get_mut(set.word0() as usize) else {
            return compute();
        };
        if *slot == u16::MAX {
            *slot = compute().min(usize::from(u16::MAX - 1)) as u16;
        }
        usize::from(*slot)
    }
}

/// Rounds of a deepening search that take the next target as tight as
/// the pruned sets allow, before the steps double.
pub(crate) const TIGHT_ROUNDS: usize = 3;

/// The most classes for which the lower bound is taken over the pushes
/// the fence's reach leaves: backchaining over part of the push range
/// costs `O(q^2 log q)` per stage, over all of it `O(q log q)`.
const SPAN_CLASSES: usize = 64;

/// The bound over the pushes the fence's reach may take from any state
/// ([`Sweeper::reach_span`]): every push a search with `sweeper` takes lies
/// there, so it holds for the search, and like the bound over every push
/// it grows with the set. `None` when no plan exists even so.
pub(crate) fn reach_bound(pf: &PushFunction, sweeper: &Sweeper) -> Option<LowerBound> {
    LowerBound::within(pf, sweeper.reach_span())
}

/// The stage bounds a deepening search (the robust one's rounds, the
/// breadth-first one's passes) tries, and the lower bound it prunes by.
///
/// The target starts at the lower bound of the whole set. After a round
/// that found nothing it moves to the least `depth + bound` the round cut,
/// for [`TIGHT_ROUNDS`] rounds, then past it by steps that double (any
/// target at least the plan's length finds the same plan, so overshooting
/// costs only time, and doubling keeps the rounds of a part with no plan
/// few). The bound is backchaining's over every push; with the fence's
/// reach, once a round has found nothing, it becomes the stronger one over
/// the reach's pushes ([`reach_bound`]; finding them costs landings, which a
/// part the first round settles does not pay).
pub(crate) struct Deepening {
    /// The bound pruned by.
    pub(crate) lb: LowerBound,
    /// Each set's bound, once over the rounds that use it.
    pub(crate) memo: BoundMemo,
    /// The stage bound of the next round.
    pub(crate) target: usize,
    round: usize,
    step: usize,
    /// Whether the bound over the reach's pushes is still to be taken.
    span_pending: bool,
}

impl Deepening {
    /// The first round's, for a search with `sweeper`; the bound over the
    /// reach's pushes is taken later when `span` and the sweeper respects
    /// the reach. `None` when not even minimum range 0 orients the part.
    pub(crate) fn new(
        pf: &PushFunction,
        opts: &PlanOptions,
        sweeper: &Sweeper,
        span: bool,
    ) -> Option<Deepening> {
        let q = pf.classes();
        let lb = LowerBound::new(pf, opts)?;
        Some(Deepening {
            target: lb.of(&(0..q).collect::<Vec<_>>()),
            lb,
            memo: BoundMemo::new(q),
            round: 0,
            step: 1,
            span_pending: span && sweeper.respects_reach() && q <= SPAN_CLASSES,
        })
    }

    /// Move to the next round after one that found nothing and cut sets
    /// needing at least `next` stages; `false` when the bound over the
    /// reach's pushes shows that no plan exists.
    pub(crate) fn advance(&mut self, pf: &PushFunction, sweeper: &Sweeper, next: usize) -> bool {
        self.round += 1;
        self.target = if self.round <= TIGHT_ROUNDS {
            next
        } else {
            self.step *= 2;
            next.max(self.target + self.step)
        };
        if self.span_pending {
            self.span_pending = false;
            let Some(lb) = reach_bound(pf, sweeper) else {
                return false;
            };
            let q = pf.classes();
            self.target = self.target.max(lb.of(&(0..q).collect::<Vec<_>>()));
            self.lb = lb;
            self.memo = BoundMemo::new(q);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;
    use crate::part::samples::jittered_ngon;

    /// [`LowerBound::of`] as first written: every member against every
    /// other for the arc each must cover.
    fn of_slow(lb: &LowerBound, set: &[usize]) -> usize {
        let q = lb.q;
        let mut best = lb.layers.len().saturating_sub(1);
        for &b in set {
            let need = set.iter().map(|&c| (c + q - b) % q).max().unwrap_or(0) + 1;
            if let Some(n) = (0..=best).find(|&n| lb.layers[n][b] >= need) {
                best = best.min(n);
            }
        }
        best
    }

    #[test]
    fn the_lower_bound_takes_each_members_predecessor_as_the_slow_one_takes_all() {
        // Both ways of finding a member's first layer: the table, and the
        // binary search for parts with too many classes to table.
        let mut compared = 0;
        for seed in 0..30 {
            let v = jittered_ngon(5 + seed as usize % 9, 40.0, 0.7, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let Ok(pf) = PushFunction::from_part(&part) else {
                continue;
            };
            let Some(lb) = LowerBound::new(&pf, &PlanOptions::default()) else {
                continue;
            };
            assert!(lb.first.is_some());
            let searched = LowerBound {
                first: None,
                ..LowerBound::new(&pf, &PlanOptions::default()).unwrap()
            };
            let q = lb.q;
            // Every subset for small q, a spread of them otherwise.
            let masks: Vec<u64> = if q <= 10 {
                (1..(1u64 << q)).collect()
            } else {
                (1..2000u64)
                    .map(|i| i.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (64 - q))
                    .collect()
            };
            for m in masks {
                let set: Vec<usize> = (0..q).filter(|&c| m >> c & 1 == 1).collect();
                if set.is_empty() {
                    continue;
                }
                let slow = of_slow(&lb, &set);
                assert_eq!(lb.of(&set), slow, "seed {seed} set {set:?}");
                assert_eq!(searched.of(&set), slow, "seed {seed} set {set:?}");
                compared += 1;
            }
        }
        assert!(compared > 1000, "{compared}");
    }
}
