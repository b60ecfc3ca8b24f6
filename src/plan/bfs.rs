//! Breadth-first search under the paper's rule (Section 4.2; DOMAIN.md,
//! "The planner's rule"): exact sets of possible stable orientations modulo
//! the symmetry period, actions the midpoints of the valid equivalence
//! ranges. The first plan found is a shortest one under the rule.

use std::collections::HashMap;

use super::{ClassSet, Plan, PlanOptions, Planner, actions, apply, assemble};
use crate::mechanics::PushFunction;

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub enum BfsResult {
    /// A shortest plan.
    Found(Plan),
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
}

struct Node {
    set: ClassSet,
    parent: usize,
    push: f64,
}

/// Shortest plan by breadth-first search, or why there is none.
pub fn plan_bfs(pf: &PushFunction, opts: &PlanOptions) -> BfsResult {
    let q = pf.classes();
    let start = ClassSet::full(q);
    if q == 1 {
        return assemble(pf, &[], opts, Planner::Bfs)
            .map_or(BfsResult::Exhausted { states: 1 }, BfsResult::Found);
    }
    let mut nodes: Vec<Node> = vec![Node {
        set: start.clone(),
        parent: usize::MAX,
        push: 0.0,
    }];
    let mut seen: HashMap<ClassSet, usize> = HashMap::new();
    seen.insert(start, 0);
    let mut head = 0;
    let mut state: Vec<usize> = Vec::with_capacity(q);
    while head < nodes.len() {
        state.clear();
        state.extend(nodes[head].set.iter());
        for (_, alpha) in actions(pf, &state, opts) {
            let Some(next) = apply(pf, &state, alpha) else {
                continue;
            };
            if seen.contains_key(&next) {
                continue;
            }
            let single = next.len() == 1;
            seen.insert(next.clone(), nodes.len());
            nodes.push(Node {
                set: next,
                parent: head,
                push: alpha,
            });
            if single {
                let mut pushes = Vec::new();
                let mut i = nodes.len() - 1;
                while i != 0 {
                    pushes.push(nodes[i].push);
                    i = nodes[i].parent;
                }
                pushes.reverse();
                return match assemble(pf, &pushes, opts, Planner::Bfs) {
                    Some(p) => BfsResult::Found(p),
                    None => BfsResult::Exhausted {
                        states: nodes.len(),
                    },
                };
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
