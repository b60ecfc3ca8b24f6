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
        Sweeper {
            pf,
            class: (0..pf.stable.len()).map(|j| pf.class_of(j)).collect(),
            lo,
            hi,
            min_w: rad(opts.min_range_deg),
            cuts,
            reach: opts
                .fence_reach
                .then(|| ReachRule::new(pf, Fence::of(&opts.machine, pf))),
        }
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
        self.reach.as_ref().is_none_or(|rr| rr.ok(state, alpha))
    }

    /// [`Sweeper::visit`] without the fence's reach: the caller checks
    /// [`Sweeper::allowed`] for the successors it keeps (the check is the
    /// costly part, and most successors are sets seen before).
    pub fn visit_unchecked(&self, state: &[usize], mut f: impl FnMut((f64, f64), f64, &ClassSet)) {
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
        let valid = |k: usize| {
            let w = bounds[k + 1] - bounds[k];
            w > ANGLE_TOL && w >= min_w - 1e-12
        };
        let Some(start) = (0..nr)
            .filter(|&k| valid(k))
            .max_by(|&a, &b| (bounds[a + 1] - bounds[a]).total_cmp(&(bounds[b + 1] - bounds[b])))
        else {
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
}
