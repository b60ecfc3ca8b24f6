//! Breadth-first search under the paper's rule (Section 4.2; DOMAIN.md,
//! "The planner's rule"): exact sets of possible stable orientations modulo
//! the symmetry period, actions the midpoints of the valid equivalence
//! ranges. The first plan found is a shortest one under the rule.
//!
//! [`plan_bfs`] adds two exact speed-ups to the plain search
//! ([`plan_bfs_plain`], kept as the reference the tests compare against):
//! dominance pruning, and an early answer from backchaining when not even
//! minimum range 0 can orient the part.

use super::backchain::{BoundMemo, Deepening, LowerBound};
use super::{ClassSet, Plan, PlanOptions, Planner, Sweeper, assemble};
use crate::mechanics::PushFunction;

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub enum BfsResult {
    /// A shortest plan.
    Found(Box<Plan>),
    /// Every reachable state was visited; none is a single orientation.
    Exhausted {
        /// States visited.
        states: usize,
    },
    /// The state bound was reached first.
    Limit {
        /// States visited.
        states: usize,
    },
    /// The search was cancelled ([`super::control`]).
    Cancelled,
}

struct Node {
    set: ClassSet,
    parent: usize,
    push: f64,
    /// Stages from the start.
    depth: usize,
}

/// Seen sets by size, for the dominance test. Universes of at most 64
/// classes keep one word per set in a flat vector (a tight loop).
struct BySize {
    words: Vec<Vec<u64>>,
    nodes: Vec<Vec<usize>>,
    small: bool,
}

impl BySize {
    fn new(q: usize) -> BySize {
        BySize {
            words: vec![Vec::new(); q + 1],
            nodes: vec![Vec::new(); q + 1],
            small: q <= 64,
        }
    }

    fn add(&mut self, set: &ClassSet, node: usize) {
        let k = set.len();
        if self.small {
            self.words[k].push(set.word0());
        } else {
            self.nodes[k].push(node);
        }
    }

    /// Whether some seen set of 2 or more classes lies inside `t`; `work`
    /// grows by the sets compared.
    fn dominated(&self, t: &ClassSet, nodes: &[Node], work: &mut u64) -> bool {
        let size = t.len();
        let mut seen = 0u64;
        let found = if self.small {
            let tw = !t.word0();
            (2..size).any(|k| {
                seen += self.words[k].len() as u64;
                // In blocks without an early exit inside, which the
                // compiler turns into vector instructions.
                let mut blocks = self.words[k].chunks_exact(32);
                blocks.any(|b| b.iter().fold(false, |acc, w| acc | (w & tw == 0)))
                    || blocks.remainder().iter().any(|w| w & tw == 0)
            })
        } else {
            (2..size).any(|k| {
                seen += self.nodes[k].len() as u64 * (1 + size as u64 / 64);
                self.nodes[k].iter().any(|&i| nodes[i].set.is_subset(t))
            })
        };
        *work += seen;
        found
    }
}

fn pushes_to(nodes: &[Node], mut i: usize) -> Vec<f64> {
    let mut pushes = Vec::new();
    while i != 0 {
        pushes.push(nodes[i].push);
        i = nodes[i].parent;
    }
    pushes.reverse();
    pushes
}

fn found(pf: &PushFunction, opts: &PlanOptions, nodes: &[Node], i: usize) -> BfsResult {
    match assemble(pf, &pushes_to(nodes, i), opts, Planner::Bfs) {
        Some(p) => BfsResult::Found(Box::new(p)),
        None => BfsResult::Exhausted {
            states: nodes.len(),
        },
    }
}

/// Shortest plan by breadth-first search, or why there is none.
///
/// Dominance pruning keeps it exact: breadth-first, every set already seen
/// was reached in at most as many stages, and a set that holds a seen set
/// can do no better than it, because every push sequence that collapses the
/// larger set collapses the smaller one, and the smaller set's equivalence
/// ranges are at least as wide (fewer cut points). Among one state's new
/// successors the widest range (then the smaller |push|) is kept and tried
/// first.
///
/// With the fence's reach (`opts.fence_reach`) dominance is not exact (a
/// smaller set's wider range has another midpoint, whose releases may not
/// be clear), so the search first runs on orientations alone and keeps its
/// plan when the fence can execute it (it is then a shortest one that
/// can); otherwise it searches again with the reach and without dominance,
/// up to [`EXACT_REACH_STATES`] states. Beyond that it answers with the
/// pruned search's plan (one the fence can execute, not proven shortest:
/// the plan says so in a note).
pub fn plan_bfs(pf: &PushFunction, opts: &PlanOptions) -> BfsResult {
    plan_bfs_using(pf, opts, &Sweeper::new(pf, opts))
}

/// [`plan_bfs`] with the caller's sweeper for `opts` (its cache of the
/// fence's reach is then shared with the caller's own search).
pub(super) fn plan_bfs_using(
    pf: &PushFunction,
    opts: &PlanOptions,
    sweeper: &Sweeper,
) -> BfsResult {
    if !opts.fence_reach {
        return deepening(pf, opts, sweeper, true);
    }
    let free = PlanOptions {
        fence_reach: false,
        ..opts.clone()
    };
    match deepening(pf, &free, &Sweeper::new(pf, &free), true) {
        BfsResult::Found(mut p) if super::reach::plan_ok(pf, &p, opts) => {
            p.options = opts.clone();
            BfsResult::Found(p)
        }
        BfsResult::Found(_) => {
            let exact = PlanOptions {
                max_states: opts.max_states.min(EXACT_REACH_STATES),
                ..opts.clone()
            };
            match deepening(pf, &exact, sweeper, false) {
                BfsResult::Limit { states } => match deepening(pf, opts, sweeper, true) {
                    BfsResult::Found(mut p) => {
                        p.options = opts.clone();
                        p.notes.push(format!(
                            "a plan the fence can execute; a shorter one may exist (the exact search with the fence's reach stopped at {states} states)"
                        ));
                        BfsResult::Found(p)
                    }
                    BfsResult::Exhausted { states } => BfsResult::Limit { states },
                    other => other,
                },
                other => other,
            }
        }
        other => other,
    }
}

/// States the exact search with the fence's reach (no dominance) may
/// visit before the pruned one answers instead.
pub const EXACT_REACH_STATES: usize = 100_000;

/// Whether a plan exists under `opts`, and its length, by a quick search
/// that may miss one (with the reach: dominance pruning and at most
/// `states` states): for suggesting what would work, never for a verdict.
pub fn quick_length(pf: &PushFunction, opts: &PlanOptions, states: usize) -> Option<usize> {
    quick_plan(pf, opts, states).map(|p| p.stages.len())
}

/// The plan [`quick_length`] finds.
pub fn quick_plan(pf: &PushFunction, opts: &PlanOptions, states: usize) -> Option<Plan> {
    let o = PlanOptions {
        max_states: opts.max_states.min(states),
        ..opts.clone()
    };
    if opts.fence_reach {
        let free = PlanOptions {
            fence_reach: false,
            ..o.clone()
        };
        match deepening(pf, &free, &Sweeper::new(pf, &free), true) {
            BfsResult::Found(p) if super::reach::plan_ok(pf, &p, opts) => return Some(*p),
            BfsResult::Found(_) => {}
            _ => return None,
        }
    }
    match deepening(pf, &o, &Sweeper::new(pf, &o), true) {
        BfsResult::Found(p) => Some(*p),
        _ => None,
    }
}

/// The search under a stage bound: breadth-first as the paper's rule
/// asks, but a set is not kept when the stages already used plus the
/// minimum-range-0 lower bound of what it still needs (exact on
/// orientations alone, so a lower bound with the reach and any minimum
/// range; with the reach, after a first pass, over the pushes it may take,
/// [`super::backchain::reach_bound`]) exceed `target`. Every plan of at most
/// `target` stages runs through kept sets only, and the kept sets are
/// visited in the order of the unbounded search (the bound is monotone in
/// the set: a set that holds a pruned one is pruned too, so dominance sees
/// the same sets), so it finds exactly the plan the unbounded search
/// finds, when that plan has at most `target` stages.
struct Bounded<'a> {
    lb: &'a LowerBound,
    /// Each set's lower bound, once over every pass.
    memo: &'a mut BoundMemo,
    target: usize,
    /// The least `depth + lower bound` of a set the bound cut, if any: the
    /// next target worth trying.
    cut: Option<usize>,
    /// Work done so far by every pass ([`WORK_PER_STATE`]).
    work: u64,
}

fn bfs_with(
    pf: &PushFunction,
    opts: &PlanOptions,
    prune: bool,
    sweeper: &Sweeper,
    bound: &mut Bounded,
) -> BfsResult {
    let q = pf.classes();
    let start = ClassSet::full(q);
    let mut nodes: Vec<Node> = vec![Node {
        set: start.clone(),
        parent: usize::MAX,
        push: 0.0,
        depth: 0,
    }];
    let mut seen = super::set::SetIndex::new(q);
    seen.insert(&start, 0, 0);
    let mut by_size = BySize::new(q);
    let mut state: Vec<usize> = Vec::with_capacity(q);
    let mut members: Vec<usize> = Vec::with_capacity(q);
    // New successors of one state: (width, |push|, push, set).
    let mut batch: Vec<(f64, f64, f64, ClassSet)> = Vec::new();
    let mut head = 0;
    let mut work = 0u64;
    while head < nodes.len() {
        if super::control::checkpoint(1) {
            return BfsResult::Cancelled;
        }
        if bound.work + work > opts.max_states as u64 * WORK_PER_STATE {
            bound.work += work;
            return BfsResult::Limit {
                states: nodes.len(),
            };
        }
        work += (state.len() * pf.divergent.len()) as u64;
        state.clear();
        state.extend(nodes[head].set.iter());
        let depth = nodes[head].depth + 1;
        batch.clear();
        sweeper.visit_unchecked(&state, |r, alpha, next| {
            work += 1;
            if seen.contains(next) || (prune && by_size.dominated(next, &nodes, &mut work)) {
                return;
            }
            work += next.len() as u64;
            let need = depth + bound.memo.of(bound.lb, next, &mut members);
            if need > bound.target {
                // Whether the fence could take this push is not asked: it
                // costs a landing per cut set, and a next target too low
                // (or a pass more where no cut set was executable) costs
                // only time; every pass finds the same plan.
                bound.cut = Some(bound.cut.map_or(need, |c| c.min(need)));
                return;
            }
            let w = r.1 - r.0;
            let better = |b: &(f64, f64, f64, ClassSet)| (w, -alpha.abs()) > (b.0, -b.1);
            let at = batch.iter().position(|b| &b.3 == next);
            if at.is_some_and(|k| !better(&batch[k])) || !sweeper.allowed(&state, alpha) {
                return;
            }
            match at {
                Some(k) => batch[k] = (w, alpha.abs(), alpha, next.clone()),
                None => batch.push((w, alpha.abs(), alpha, next.clone())),
            }
        });
        // Smaller sets first (so dominance inside the batch is seen), then
        // the widest range, then the smaller |push|.
        batch.sort_by(|x, y| {
            x.3.len()
                .cmp(&y.3.len())
                .then(y.0.total_cmp(&x.0))
                .then(x.1.total_cmp(&y.1))
        });
        for (_, _, alpha, next) in batch.drain(..) {
            if prune && by_size.dominated(&next, &nodes, &mut work) {
                continue;
            }
            let single = next.len() == 1;
            let id = nodes.len();
            by_size.add(&next, id);
            seen.insert(&next, id, depth);
            nodes.push(Node {
                set: next,
                parent: head,
                push: alpha,
                depth,
            });
            if single {
                return found(pf, opts, &nodes, id);
            }
            if nodes.len() >= opts.max_states {
                return BfsResult::Limit {
                    states: nodes.len(),
                };
            }
        }
        head += 1;
    }
    bound.work += work;
    BfsResult::Exhausted {
        states: nodes.len(),
    }
}

/// The work one search may do per state of its bound (`max_states`), over
/// all its passes: successors looked at, seen sets compared for dominance,
/// sweep events, classes bounded. A search that reaches it ends as if it
/// had reached its state bound: a part with many orientations to tell
/// apart can cost a great deal per state, and the state bound alone would
/// not bound the time. At the default million states, a few seconds.
pub const WORK_PER_STATE: u64 = 3000;

/// The search by deepening stage bounds: the bound starts at the lower
/// bound of the whole set and moves to the least value the previous pass
/// cut, for [`super::backchain::TIGHT_ROUNDS`] passes, then past it by
/// steps that double (any bound at least the plan's length finds the same
/// plan, see [`Bounded`], so overshooting costs only time, and doubling
/// keeps the passes of a part with no plan few; [`Deepening`]). Each pass visits
/// only sets that can still make it in time. The state bound applies to
/// each pass.
fn deepening(pf: &PushFunction, opts: &PlanOptions, sweeper: &Sweeper, prune: bool) -> BfsResult {
    let q = pf.classes();
    if q == 1 {
        return assemble(pf, &[], opts, Planner::Bfs)
            .map_or(BfsResult::Exhausted { states: 1 }, |p| {
                BfsResult::Found(Box::new(p))
            });
    }
    // When not even minimum range 0 orients the part (backchaining, exact
    // and polynomial), no plan exists under any positive minimum range.
    let Some(mut deep) = Deepening::new(pf, opts, sweeper, true) else {
        return BfsResult::Exhausted { states: 0 };
    };
    let mut work = 0;
    loop {
        let mut bound = Bounded {
            lb: &deep.lb,
            memo: &mut deep.memo,
            target: deep.target,
            cut: None,
            work,
        };
        let found = bfs_with(pf, opts, prune, sweeper, &mut bound);
        let cut = bound.cut;
        work = bound.work;
        match found {
            BfsResult::Exhausted { states } => match cut {
                Some(next) if deep.advance(pf, sweeper, next) => {}
                _ => return BfsResult::Exhausted { states },
            },
            other => return other,
        }
    }
}

/// Plain breadth-first search over the same states and actions (no
/// dominance, no early answer): the slow reference for tests.
pub fn plan_bfs_plain(pf: &PushFunction, opts: &PlanOptions) -> BfsResult {
    let q = pf.classes();
    if q == 1 {
        return assemble(pf, &[], opts, Planner::Bfs)
            .map_or(BfsResult::Exhausted { states: 1 }, |p| {
                BfsResult::Found(Box::new(p))
            });
    }
    let start = ClassSet::full(q);
    let mut nodes: Vec<Node> = vec![Node {
        set: start.clone(),
        parent: usize::MAX,
        push: 0.0,
        depth: 0,
    }];
    let mut seen = super::set::SetIndex::new(q);
    seen.insert(&start, 0, 0);
    let mut head = 0;
    let mut state: Vec<usize> = Vec::with_capacity(q);
    while head < nodes.len() {
        state.clear();
        state.extend(nodes[head].set.iter());
        for (_, alpha) in super::actions(pf, &state, opts) {
            let Some(next) = super::apply(pf, &state, alpha) else {
                continue;
            };
            if seen.contains(&next) {
                continue;
            }
            let single = next.len() == 1;
            seen.insert(&next, nodes.len(), 0);
            nodes.push(Node {
                set: next,
                parent: head,
                push: alpha,
                depth: nodes[head].depth + 1,
            });
            if single {
                return found(pf, opts, &nodes, nodes.len() - 1);
            }
            if nodes.len() >= opts.max_states {
                return BfsResult::Limit {
                    states: nodes.len(),
                };
            }
        }
        head += 1;
    }
    BfsResult::Exhausted {
        states: nodes.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;
    use crate::part::samples::jittered_ngon;
    use crate::plan::Preset;

    /// The unbounded search the deepening one stands for.
    fn unbounded(pf: &PushFunction, opts: &PlanOptions, prune: bool) -> BfsResult {
        let lb = LowerBound::new(pf, opts).unwrap();
        let mut memo = BoundMemo::new(pf.classes());
        let mut bound = Bounded {
            lb: &lb,
            memo: &mut memo,
            target: usize::MAX,
            cut: None,
            work: 0,
        };
        let r = bfs_with(pf, opts, prune, &Sweeper::new(pf, opts), &mut bound);
        assert_eq!(bound.cut, None);
        r
    }

    #[test]
    fn deepening_finds_the_plan_the_unbounded_search_finds() {
        let mut compared = 0;
        for seed in 0..60 {
            let v = jittered_ngon(4 + seed as usize % 7, 40.0, 0.7, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let pf = PushFunction::from_part(&part).unwrap();
            if pf.classes() == 1 || LowerBound::new(&pf, &PlanOptions::default()).is_none() {
                continue;
            }
            for preset in [Preset::Full, Preset::Right] {
                // (A fence of four radii, as well as the default eight,
                // makes the reach's bound over its pushes bind harder.)
                let r = crate::plan::reach::max_radius(&pf);
                for (min, reach, fence) in [
                    (0.0, false, 0.0),
                    (4.0, false, 0.0),
                    (0.0, true, 0.0),
                    (4.0, true, 0.0),
                    (0.0, true, 4.0 * r),
                ] {
                    let mut opts = PlanOptions {
                        min_range_deg: min,
                        fence_reach: reach,
                        max_states: 50_000,
                        ..PlanOptions::with_preset(preset)
                    };
                    opts.machine.fence_length = fence;
                    if LowerBound::new(&pf, &opts).is_none() {
                        continue;
                    }
                    for prune in [true, false] {
                        let sweeper = Sweeper::new(&pf, &opts);
                        let a = deepening(&pf, &opts, &sweeper, prune);
                        let b = unbounded(&pf, &opts, prune);
                        match (&a, &b) {
                            (BfsResult::Found(x), BfsResult::Found(y)) => {
                                let px: Vec<f64> = x.stages.iter().map(|s| s.push).collect();
                                let py: Vec<f64> = y.stages.iter().map(|s| s.push).collect();
                                assert_eq!(
                                    px, py,
                                    "seed {seed} {preset:?} min {min} reach {reach}"
                                );
                                compared += 1;
                            }
                            (BfsResult::Exhausted { .. }, BfsResult::Exhausted { .. }) => {}
                            (BfsResult::Limit { .. }, _) | (_, BfsResult::Limit { .. }) => {}
                            _ => panic!("seed {seed} {preset:?} min {min}: {a:?} vs {b:?}"),
                        }
                    }
                }
            }
        }
        assert!(compared > 200, "only {compared} plans compared");
    }
}
