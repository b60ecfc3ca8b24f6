//! The most robust shortest plan (issue 8): among all plans of the shortest
//! length under the paper's rule, the one that maximizes, in this order, the
//! narrowest equivalence range over its stages, then the smallest distance
//! from any possible `s - alpha` to a divergent orientation, then the
//! smallest tilt limit of the edges the part may rest on when tilted.
//!
//! Exact, by a bottleneck dynamic program over the breadth-first layers:
//! every state of a shortest plan is visited at its breadth-first depth (a
//! later visit would give a shorter plan), so each state keeps, for the
//! paths that reach it at that depth, the Pareto frontier of their
//! (narrowest range, smallest clearance, smallest tilt limit). A path's
//! figures are minima over its stages and `min` is monotone, so no
//! dominated entry can become best later; at the goal the lexicographic
//! maximum of the frontier is the answer. The number of shortest plans is
//! counted on the way (sums over the layers' edges, saturating).

use rustc_hash::FxHashMap;

use super::backchain::{BoundMemo, Deepening, LowerBound};
use super::set::SetIndex;
use super::{
    ClassSet, Plan, PlanOptions, PlanOutcome, Planner, Sweeper, assemble, explain_failure, members,
    tilt_for_push,
};
use crate::angle::deg;
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, tilt_limit};

/// A plan's robustness figures (degrees): the minima over its stages.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Robustness {
    /// The narrowest equivalence range.
    pub range_deg: f64,
    /// The smallest distance from any possible `s - alpha` to a divergent
    /// orientation.
    pub clearance_deg: f64,
    /// The smallest tilt limit over the edges the part may rest on at a
    /// stage's stop (before the cap).
    pub tilt_deg: f64,
}

impl Robustness {
    /// The figures as `[range, clearance, tilt]`.
    pub fn arr(self) -> [f64; 3] {
        [self.range_deg, self.clearance_deg, self.tilt_deg]
    }

    fn of(a: [f64; 3]) -> Robustness {
        Robustness {
            range_deg: a[0],
            clearance_deg: a[1],
            tilt_deg: a[2],
        }
    }
}

/// The figures of any plan (minima over its stages), as the robust planner
/// compares them.
pub fn robustness(pf: &PushFunction, plan: &Plan) -> Robustness {
    let mut v = [f64::INFINITY; 3];
    for s in &plan.stages {
        let all = members(pf, &s.before);
        let tilt = all
            .iter()
            .map(|&j| deg(tilt_limit(pf, pf.stable[j].edge, s.tilt.stop())))
            .fold(f64::INFINITY, f64::min);
        v[0] = v[0].min(deg(s.width()));
        v[1] = v[1].min(deg(s.clearance));
        v[2] = v[2].min(tilt);
    }
    Robustness::of(v)
}

/// Tilt limits (degrees) of every stable edge at the right and left stops.
fn tilt_table(pf: &PushFunction) -> Vec<[f64; 2]> {
    pf.stable
        .iter()
        .map(|s| {
            [
                deg(tilt_limit(pf, s.edge, Stop::Right)),
                deg(tilt_limit(pf, s.edge, Stop::Left)),
            ]
        })
        .collect()
}

/// One stage's figures for a state: `[range width, clearance, tilt limit]`
/// in degrees, for each of its equivalence ranges.
struct Figures<'a> {
    pf: &'a PushFunction,
    all: &'a [usize],
    allowed: (f64, f64),
    tilt: [f64; 2],
}

impl<'a> Figures<'a> {
    fn new(
        pf: &'a PushFunction,
        all: &'a [usize],
        limits: &[[f64; 2]],
        allowed: (f64, f64),
    ) -> Figures<'a> {
        let side = |k: usize| {
            all.iter()
                .map(|&j| limits[j][k])
                .fold(f64::INFINITY, f64::min)
        };
        Figures {
            pf,
            all,
            allowed,
            tilt: [side(0), side(1)],
        }
    }

    fn of(&self, r: (f64, f64), alpha: f64) -> [f64; 3] {
        // The nearest cut point to a midpoint is half the range away when
        // both ends are cut points; at the ends of the allowed range look
        // it up.
        let clear = if r.0 > self.allowed.0 && r.1 < self.allowed.1 {
            0.5 * (r.1 - r.0)
        } else {
            self.all
                .iter()
                .map(|&j| self.pf.divergent_clearance(self.pf.stable[j].angle - alpha))
                .fold(f64::INFINITY, f64::min)
        };
        let tilt = if tilt_for_push(alpha).stop() == Stop::Right {
            self.tilt[0]
        } else {
            self.tilt[1]
        };
        [deg(r.1 - r.0), deg(clear), tilt]
    }
}

/// The result of the robust search.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustPlan {
    /// The plan.
    pub plan: Plan,
    /// Its figures.
    pub robustness: Robustness,
    /// How many shortest plans exist under the rule (representative
    /// actions; saturates at 2^53): exact when `count_exact`, else a lower
    /// bound (dominance pruning skipped some).
    pub shortest_plans: f64,
    /// Whether `shortest_plans` is exact.
    pub count_exact: bool,
}

#[derive(Clone, Copy)]
struct Entry {
    value: [f64; 3],
    parent: usize,
    parent_entry: usize,
    push: f64,
}

struct Node {
    set: ClassSet,
    frontier: Vec<Entry>,
    count: f64,
}

fn dominates(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a[0] >= b[0] && a[1] >= b[1] && a[2] >= b[2]
}

fn insert(frontier: &mut Vec<Entry>, e: Entry) {
    if frontier.iter().any(|f| dominates(&f.value, &e.value)) {
        return;
    }
    frontier.retain(|f| !dominates(&e.value, &f.value));
    frontier.push(e);
}

/// Lexicographic order of figures, to 1e-9°: figures that differ only in
/// rounding are ties, decided by the next figure.
fn lex(a: &[f64; 3], b: &[f64; 3]) -> std::cmp::Ordering {
    let r = |x: f64| (x * 1e9).round();
    r(a[0])
        .total_cmp(&r(b[0]))
        .then(r(a[1]).total_cmp(&r(b[1])))
        .then(r(a[2]).total_cmp(&r(b[2])))
}

/// The most robust shortest plan under the rule, or why there is none.
// Called once per planning request: the size of the error is irrelevant.
#[allow(clippy::result_large_err)]
pub fn plan_robust(pf: &PushFunction, opts: &PlanOptions) -> Result<RobustPlan, PlanOutcome> {
    // A budget of work over every round of the deepening (the
    // breadth-first search's units, for a tenth of the states its exact
    // search with the reach may visit). Past it the search is a large one:
    // the breadth-first search, with its own limits and its fallback,
    // gives the length, and one layered search at it the plan, as before
    // this deepening; a large search loses at most the budget's time.
    let budget = (opts.max_states.min(super::bfs::EXACT_REACH_STATES) / 10) as u64
        * super::bfs::WORK_PER_STATE;
    plan_robust_within(pf, opts, budget, Bound::ReachSpan)
}

/// Which lower bound the layered search prunes by (both exact).
#[derive(Clone, Copy, PartialEq)]
enum Bound {
    /// Over every push in the allowed range (the tests' reference).
    #[cfg(test)]
    Allowed,
    /// Over the pushes the fence's reach may take, once a round has found
    /// nothing ([`Deepening`]).
    ReachSpan,
}

/// [`plan_robust`] with the deepening's budget of work `budget`, pruning by
/// `bound`.
#[allow(clippy::result_large_err)]
fn plan_robust_within(
    pf: &PushFunction,
    opts: &PlanOptions,
    budget: u64,
    bound: Bound,
) -> Result<RobustPlan, PlanOutcome> {
    let q = pf.classes();
    if q == 1 {
        let plan =
            assemble(pf, &[], opts, Planner::Robust).ok_or_else(|| not_orientable(pf, opts))?;
        let robustness = robustness(pf, &plan);
        return Ok(RobustPlan {
            plan,
            robustness,
            shortest_plans: 1.0,
            count_exact: true,
        });
    }
    let not = || not_orientable(pf, opts);
    let sweeper = Sweeper::new(pf, opts);
    // The layers, deepened: a target length prunes the sets that cannot
    // reach one orientation in the stages left (by the minimum-range-0
    // lower bound), exact, and keeps the layers small. A target too short
    // finds nothing; the next is the least length a pruned set still
    // allows (a tight target prunes most), and after a few rounds it
    // grows by doubling steps too (as the breadth-first search's), so a
    // part no plan orients costs few rounds ([`Deepening`]). A target at
    // or past the shortest length gives the same answer: a shortest plan's
    // sets are within it, the goals are taken at the first layer that has
    // one, and sets kept beyond the target reach none there.
    let Some(mut deep) = Deepening::new(pf, opts, &sweeper, bound == Bound::ReachSpan) else {
        return Err(not());
    };
    let limits = tilt_table(pf);
    let mut work = 0u64;
    loop {
        match layered(
            pf,
            opts,
            (&sweeper, &deep.lb, &limits),
            deep.target,
            (&mut work, budget),
            &mut deep.memo,
        ) {
            Layered::Found(r) => return r,
            Layered::Large => {
                return after_bfs(pf, opts, (&sweeper, &deep.lb, &limits), &mut deep.memo);
            }
            Layered::Short { cut: Some(next) } => {
                if !deep.advance(pf, &sweeper, next) {
                    return Err(not());
                }
            }
            Layered::Short { cut: None } => return Err(not()),
        }
    }
}

/// "Not orientable", with what would work.
fn not_orientable(pf: &PushFunction, opts: &PlanOptions) -> PlanOutcome {
    PlanOutcome::NotOrientable {
        reason: explain_failure(pf, opts),
    }
}

/// The most robust plan at the length the breadth-first search finds (for
/// the searches too large to deepen the layered one by).
// Called once per planning request: the size of the error is irrelevant.
#[allow(clippy::result_large_err)]
fn after_bfs(
    pf: &PushFunction,
    opts: &PlanOptions,
    (sweeper, lb, limits): (&Sweeper, &LowerBound, &[[f64; 2]]),
    memo: &mut BoundMemo,
) -> Result<RobustPlan, PlanOutcome> {
    let target = match super::bfs::plan_bfs_using(pf, opts, sweeper) {
        super::bfs::BfsResult::Found(p) => p.stages.len(),
        super::bfs::BfsResult::Exhausted { .. } => {
            return Err(not_orientable(pf, opts));
        }
        super::bfs::BfsResult::Cancelled => {
            return Err(PlanOutcome::SearchLimit {
                states: 0,
                reason: super::control::CANCELLED.to_string(),
            });
        }
        super::bfs::BfsResult::Limit { states } => {
            return Err(PlanOutcome::SearchLimit {
                states,
                reason: format!(
                    "search limit reached after {states} states without a plan; raise --max-states"
                ),
            });
        }
    };
    match layered(
        pf,
        opts,
        (sweeper, lb, limits),
        target,
        (&mut 0, u64::MAX),
        memo,
    ) {
        Layered::Found(r) => r,
        // (Not reached: the breadth-first search found a plan this long.)
        Layered::Short { .. } | Layered::Large => Err(not_orientable(pf, opts)),
    }
}

/// What one deepening of the layered search found.
// (Called a few times per planning request.)
#[allow(clippy::large_enum_variant)]
enum Layered {
    /// The answer: the plan, or why the search stopped.
    Found(Result<RobustPlan, PlanOutcome>),
    /// No plan within the target; the least length a pruned set allows.
    Short { cut: Option<usize> },
    /// The work went past its budget.
    Large,
}

/// The layered search with target length `target`.
fn layered(
    pf: &PushFunction,
    opts: &PlanOptions,
    (sweeper, lb, limits): (&Sweeper, &LowerBound, &[[f64; 2]]),
    target: usize,
    (work, budget): (&mut u64, u64),
    memo: &mut BoundMemo,
) -> Layered {
    let q = pf.classes();
    let not = || not_orientable(pf, opts);
    let mut cut: Option<usize> = None;
    let mut members_buf: Vec<usize> = Vec::with_capacity(q);
    let allowed = super::allowed_range(opts);
    let start = ClassSet::full(q);
    let mut nodes = vec![Node {
        set: start.clone(),
        frontier: vec![Entry {
            value: [f64::INFINITY; 3],
            parent: usize::MAX,
            parent_entry: 0,
            push: 0.0,
        }],
        count: 1.0,
    }];
    let mut index = SetIndex::new(q);
    index.insert(&start, 0, 0);
    let mut layer = vec![0usize];
    let mut depth = 0;
    // No pruning by dominance between sets: it made the search slower here,
    // and without it the count of shortest plans is exact.
    let pruned = false;
    let mut state: Vec<usize> = Vec::with_capacity(q);
    // Buffers reused by every node: its edges, an edge group's Pareto-best
    // values, the node's frontier values.
    let mut succ: Vec<(f64, [f64; 3], ClassSet)> = Vec::new();
    let mut edges: Vec<Entry> = Vec::new();
    let mut from: Vec<[f64; 3]> = Vec::new();
    loop {
        let mut next: Vec<usize> = Vec::new();
        for &i in &layer {
            if super::control::checkpoint(1) {
                return Layered::Found(Err(PlanOutcome::SearchLimit {
                    states: nodes.len(),
                    reason: super::control::CANCELLED.to_string(),
                }));
            }
            if *work > budget {
                return Layered::Large;
            }
            state.clear();
            state.extend(nodes[i].set.iter());
            // The units the breadth-first search counts: sweep events,
            // successors, classes bounded, members landed.
            *work += (state.len() * pf.divergent.len()) as u64;
            let all = members(pf, &state);
            let figures = Figures::new(pf, &all, limits, allowed);
            succ.clear();
            sweeper.visit_unchecked(&state, |r, alpha, set| {
                *work += 1;
                match index.get(set) {
                    // Sets already reached as early are not on a shortest
                    // plan through this state.
                    Some((_, d)) if d <= depth => return,
                    Some(_) => {}
                    // Nor are new sets that cannot reach a single
                    // orientation in the stages left.
                    None => {
                        *work += set.len() as u64;
                        let need = depth + 1 + memo.of(lb, set, &mut members_buf);
                        if need > target {
                            cut = Some(cut.map_or(need, |c| c.min(need)));
                            return;
                        }
                    }
                }
                *work += state.len() as u64;
                if !sweeper.allowed(&state, alpha) {
                    return;
                }
                let e = figures.of(r, alpha);
                succ.push((alpha, e, set.clone()));
            });
            // Edges to the same set from this state: their count, and only
            // their Pareto-best values matter.
            succ.sort_by(|x, y| x.2.cmp(&y.2));
            let mut k0 = 0;
            while k0 < succ.len() {
                let mut k1 = k0 + 1;
                while k1 < succ.len() && succ[k1].2 == succ[k0].2 {
                    k1 += 1;
                }
                edges.clear();
                for (alpha, e, _) in &succ[k0..k1] {
                    insert(
                        &mut edges,
                        Entry {
                            value: *e,
                            parent: i,
                            parent_entry: 0,
                            push: *alpha,
                        },
                    );
                }
                let set = succ[k0].2.clone();
                let n_edges = (k1 - k0) as f64;
                k0 = k1;
                let id = match index.get(&set) {
                    Some((id, _)) => id,
                    None => {
                        let id = nodes.len();
                        index.insert(&set, id, depth + 1);
                        nodes.push(Node {
                            set,
                            frontier: Vec::new(),
                            count: 0.0,
                        });
                        next.push(id);
                        if nodes.len() >= opts.max_states {
                            return Layered::Found(Err(PlanOutcome::SearchLimit {
                                states: nodes.len(),
                                reason: format!(
                                    "search limit reached after {} states without a plan; raise --max-states",
                                    nodes.len()
                                ),
                            }));
                        }
                        id
                    }
                };
                let count =
                    (nodes[id].count + n_edges * nodes[i].count).min(9_007_199_254_740_992.0);
                nodes[id].count = count;
                from.clear();
                from.extend(nodes[i].frontier.iter().map(|f| f.value));
                for (k, v) in from.iter().enumerate() {
                    for e in &edges {
                        let value = [
                            v[0].min(e.value[0]),
                            v[1].min(e.value[1]),
                            v[2].min(e.value[2]),
                        ];
                        insert(
                            &mut nodes[id].frontier,
                            Entry {
                                value,
                                parent: i,
                                parent_entry: k,
                                push: e.push,
                            },
                        );
                    }
                }
            }
        }
        depth += 1;
        let goals: Vec<usize> = next
            .iter()
            .copied()
            .filter(|&i| nodes[i].set.len() == 1)
            .collect();
        if !goals.is_empty() {
            let total: f64 = goals
                .iter()
                .map(|&g| nodes[g].count)
                .sum::<f64>()
                .min(9_007_199_254_740_992.0);
            let gk = goals
                .iter()
                .flat_map(|&g| (0..nodes[g].frontier.len()).map(move |k| (g, k)))
                .max_by(|a, b| {
                    lex(
                        &nodes[a.0].frontier[a.1].value,
                        &nodes[b.0].frontier[b.1].value,
                    )
                })
                .ok_or_else(not);
            let (g, k) = match gk {
                Ok(gk) => gk,
                Err(e) => return Layered::Found(Err(e)),
            };
            let mut pushes = Vec::new();
            let (mut n, mut e) = (g, k);
            while n != 0 {
                let en = nodes[n].frontier[e];
                pushes.push(en.push);
                n = en.parent;
                e = en.parent_entry;
            }
            pushes.reverse();
            let value = nodes[g].frontier[k].value;
            let plan = assemble(pf, &pushes, opts, Planner::Robust).ok_or_else(not);
            return Layered::Found(plan.map(|plan| RobustPlan {
                plan,
                robustness: Robustness::of(value),
                shortest_plans: total,
                count_exact: !pruned,
            }));
        }
        // Nothing deeper within the target: too short (or, with nothing
        // pruned, no plan at all).
        if next.is_empty() {
            return Layered::Short { cut };
        }
        layer = next;
    }
}

/// The trade-off between plan length and robustness: for each length from
/// the shortest to `extra` stages more, the best figures of any plan of
/// exactly that length (a layered dynamic program over all sets reachable
/// in exactly `d` stages, each with the Pareto frontier of its paths).
/// `None` when no plan exists or the layers outgrow `max_states`.
pub fn tradeoff(
    pf: &PushFunction,
    opts: &PlanOptions,
    extra: usize,
) -> Option<Vec<(usize, Robustness)>> {
    let q = pf.classes();
    if q == 1 {
        return Some(vec![(0, Robustness::of([f64::INFINITY; 3]))]);
    }
    LowerBound::new(pf, opts)?;
    let limits = tilt_table(pf);
    let sweeper = Sweeper::new(pf, opts);
    let allowed = super::allowed_range(opts);
    let mut layer: FxHashMap<ClassSet, Vec<[f64; 3]>> = FxHashMap::default();
    layer.insert(ClassSet::full(q), vec![[f64::INFINITY; 3]]);
    let mut out = Vec::new();
    let mut shortest: Option<usize> = None;
    let mut state = Vec::with_capacity(q);
    for d in 1.. {
        if shortest.is_some_and(|l| d > l + extra) || d > 4 * q + extra + 8 {
            break;
        }
        let mut next: FxHashMap<ClassSet, Vec<[f64; 3]>> = FxHashMap::default();
        for (set, vals) in &layer {
            state.clear();
            state.extend(set.iter());
            let all = members(pf, &state);
            let figures = Figures::new(pf, &all, &limits, allowed);
            sweeper.visit(&state, |r, alpha, nset| {
                let e = figures.of(r, alpha);
                let slot = next.entry(nset.clone()).or_default();
                for v in vals {
                    let value = [v[0].min(e[0]), v[1].min(e[1]), v[2].min(e[2])];
                    if slot.iter().any(|f| dominates(f, &value)) {
                        continue;
                    }
                    slot.retain(|f| !dominates(&value, f));
                    slot.push(value);
                }
            });
        }
        if next.len() > opts.max_states {
            return None;
        }
        let best = next
            .iter()
            .filter(|(s, _)| s.len() == 1)
            .flat_map(|(_, v)| v.iter().copied())
            .max_by(lex);
        if let Some(b) = best {
            shortest.get_or_insert(d);
            out.push((d, Robustness::of(b)));
        }
        next.retain(|s, _| s.len() > 1);
        if next.is_empty() {
            break;
        }
        layer = next;
    }
    shortest.map(|_| out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;

    #[test]
    fn triangle_robust_plan_is_no_worse_than_the_plain_one() {
        let part = Part::new("t", &[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions::default();
        let r = plan_robust(&pf, &opts).unwrap();
        let PlanOutcome::Plan(p) = super::super::plan(&pf, &opts) else {
            panic!()
        };
        assert_eq!(r.plan.stages.len(), p.stages.len());
        let plain = robustness(&pf, &p);
        assert!(
            lex(&r.robustness.arr(), &plain.arr()) != std::cmp::Ordering::Less
                || (r.robustness.range_deg - plain.range_deg).abs() < 1e-9
        );
        let again = robustness(&pf, &r.plan).arr();
        for (a, b) in again.iter().zip(r.robustness.arr()) {
            assert!((a - b).abs() < 1e-9);
        }
        assert!(r.shortest_plans >= 1.0);
    }

    /// Whether two searches both found a plan, after asserting they found
    /// the same (plan, figures and count), or failed alike.
    #[allow(clippy::result_large_err)]
    fn same(
        a: Result<RobustPlan, PlanOutcome>,
        b: Result<RobustPlan, PlanOutcome>,
        what: &str,
    ) -> bool {
        match (a, b) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.plan, b.plan, "{what}");
                assert_eq!(a.robustness, b.robustness, "{what}");
                assert_eq!(a.shortest_plans, b.shortest_plans, "{what}");
                true
            }
            (Err(a), Err(b)) => {
                assert_eq!(a, b, "{what}");
                false
            }
            (a, b) => panic!("{what}: {:?} vs {:?}", a.is_ok(), b.is_ok()),
        }
    }

    #[test]
    fn the_deepened_search_and_the_search_after_the_breadth_first_one_agree() {
        // No budget: every part goes the breadth-first way at once.
        let mut compared = 0;
        for seed in 0..40 {
            let v = crate::part::samples::jittered_ngon(4 + seed as usize % 7, 40.0, 0.7, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let Ok(pf) = PushFunction::from_part(&part) else {
                continue;
            };
            for min in [0.0, 5.0] {
                let opts = PlanOptions {
                    min_range_deg: min,
                    ..PlanOptions::default()
                };
                let deep = plan_robust(&pf, &opts);
                let after = plan_robust_within(&pf, &opts, 0, Bound::ReachSpan);
                compared += usize::from(same(deep, after, &format!("seed {seed} min {min}")));
            }
        }
        assert!(compared > 30, "{compared}");
    }

    #[test]
    fn the_bound_over_the_reachs_pushes_changes_no_plan() {
        // Pruning by the bound over the pushes the fence's reach leaves
        // finds what pruning by the bound over every push finds: the same
        // most robust plan, figures and count of shortest plans. Short
        // fences and slow returns make the reach bind.
        let (mut compared, mut stronger) = (0, 0);
        for seed in 0..36 {
            let v = crate::part::samples::jittered_ngon(4 + seed as usize % 6, 40.0, 0.7, seed);
            let Ok(part) = Part::new("p", &v, None) else {
                continue;
            };
            let Ok(pf) = PushFunction::from_part(&part) else {
                continue;
            };
            let r = super::super::reach::max_radius(&pf);
            for (min, fence) in [(0.0, 0.0), (5.0, 0.0), (0.0, 4.0 * r), (2.0, 5.0 * r)] {
                let mut opts = PlanOptions {
                    min_range_deg: min,
                    ..PlanOptions::default()
                };
                opts.machine.fence_length = fence;
                let full = LowerBound::new(&pf, &opts)
                    .map(|l| l.of(&(0..pf.classes()).collect::<Vec<_>>()));
                let span = super::super::backchain::reach_bound(&pf, &Sweeper::new(&pf, &opts))
                    .map(|l| l.of(&(0..pf.classes()).collect::<Vec<_>>()));
                if span != full {
                    stronger += 1;
                }
                let a = plan_robust_within(&pf, &opts, u64::MAX, Bound::ReachSpan);
                let b = plan_robust_within(&pf, &opts, u64::MAX, Bound::Allowed);
                let what = format!("seed {seed} min {min} fence {fence}");
                compared += usize::from(same(a, b, &what));
            }
        }
        assert!(compared > 60, "{compared}");
        assert!(
            stronger > 10,
            "the reach's bound was stronger {stronger} times"
        );
    }
}
