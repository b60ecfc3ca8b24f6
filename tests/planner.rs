//! Planner tests: known plans, an independent executor, optimality against a
//! brute-force grid search, and the paper's facts as properties.

mod common;

use std::collections::HashSet;
use std::f64::consts::TAU;

use common::*;
use onejoc::angle::{circ_dist, deg, rad};
use onejoc::mechanics::PushFunction;
use onejoc::part::{Part, load_part};
use onejoc::plan::backchain::{backchain_length, plan_backchain};
use onejoc::plan::bfs::{BfsResult, plan_bfs, plan_bfs_plain};
use onejoc::plan::{Plan, PlanOptions, PlanOutcome, Preset, equivalence_ranges, plan};
use proptest::prelude::*;

/// The paper's rule on orientations alone (DOMAIN.md, "The planner's
/// rule"): these tests hold the planners to it. The fence's reach filters
/// the rule's actions further; `reach_*` tests cover it.
fn rule() -> PlanOptions {
    PlanOptions {
        fence_reach: false,
        ..PlanOptions::default()
    }
}

fn rule_preset(p: Preset) -> PlanOptions {
    PlanOptions {
        fence_reach: false,
        ..PlanOptions::with_preset(p)
    }
}

fn load(name: &str) -> (Part, PushFunction) {
    let part = load_part(std::path::Path::new(&format!("parts/{name}.toml"))).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    (part, pf)
}

fn the_plan(pf: &PushFunction, opts: &PlanOptions) -> Plan {
    match plan(pf, opts) {
        PlanOutcome::Plan(p) => p,
        other => panic!("no plan: {other:?}"),
    }
}

/// Independent executor: start from every stable orientation found by
/// sampling the raw vertices, push by each stage's angle, catch by descending
/// the brute-force radius function, and return the final orientations.
fn execute_independently(part: &Part, pushes: &[f64]) -> Vec<f64> {
    let v: Vec<[f64; 2]> = part.outline.iter().map(|p| [p.x, p.y]).collect();
    let c = [part.center.x, part.center.y];
    let (mins, _) = extrema(&v, c, 36_000);
    let mut cur = mins;
    for &a in pushes {
        cur = cur.iter().map(|&s| catch(&v, c, s - a)).collect();
    }
    cur
}

/// All final orientations are the same modulo the period.
fn collapsed(finals: &[f64], period: f64) -> bool {
    finals.iter().all(|&f| {
        let d = (f - finals[0]).rem_euclid(period);
        d.min(period - d) < 1e-6
    })
}

#[test]
fn known_plan_lengths() {
    let opts = rule();
    assert_eq!(the_plan(&load("square").1, &opts).stages.len(), 0);
    assert_eq!(the_plan(&load("hexagon").1, &opts).stages.len(), 0);
    assert_eq!(the_plan(&load("rectangle").1, &opts).stages.len(), 1);
    assert_eq!(the_plan(&load("right_triangle").1, &opts).stages.len(), 2);
    // The paper's Figure 14: two stages with the right half of the fence only.
    let right = rule_preset(Preset::Right);
    let p = the_plan(&load("right_triangle").1, &right);
    assert_eq!(p.stages.len(), 2);
    assert!(
        p.stages
            .iter()
            .all(|s| s.push > 0.0 && s.push < std::f64::consts::PI)
    );
}

#[test]
fn square_says_it_is_already_oriented() {
    let p = the_plan(&load("square").1, &rule());
    assert!(
        p.notes
            .iter()
            .any(|n| n.contains("period 90°") && n.contains("already oriented"))
    );
}

#[test]
fn triangle_first_stage_is_a_true_shortest_first_stage() {
    let (_, pf) = load("right_triangle");
    let p = the_plan(&pf, &rule());
    let s = &p.stages[0];
    assert_eq!(s.before.len(), 3);
    // Each stage's range is an exact equivalence range holding its push.
    for st in &p.stages {
        let ranges = equivalence_ranges(
            &pf,
            &st.before,
            (-std::f64::consts::PI, std::f64::consts::PI),
        );
        assert!(
            ranges
                .iter()
                .any(|r| (r.0 - st.range.0).abs() < 1e-12 && (r.1 - st.range.1).abs() < 1e-12)
        );
        assert!((st.push - 0.5 * (st.range.0 + st.range.1)).abs() < 1e-12);
    }
}

#[test]
fn every_shipped_plan_obeys_the_rule_and_executes_independently() {
    for path in part_files() {
        // Exact: the independent execution sees every dip of the polygon,
        // also those the file's tolerance merges.
        let part = Part {
            tolerance: 0.0,
            ..load_part(&path).unwrap()
        };
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = rule();
        let p = the_plan(&pf, &opts);
        let w = rad(opts.min_range_deg);
        for st in &p.stages {
            // Valid range, at least min width; the push at least half of it
            // from every cut point and from the ends of the allowed range.
            assert!(st.width() >= w - 1e-12, "{}", part.name);
            assert!(
                st.clearance >= w / 2.0 - 1e-9,
                "{}: clearance {}",
                part.name,
                st.clearance
            );
            assert!(st.push - (-std::f64::consts::PI) >= w / 2.0 - 1e-12);
            assert!(std::f64::consts::PI - st.push >= w / 2.0 - 1e-12);
        }
        let pushes: Vec<f64> = p.stages.iter().map(|s| s.push).collect();
        let finals = execute_independently(&part, &pushes);
        assert!(collapsed(&finals, pf.period()), "{}: {finals:?}", part.name);
        assert!(
            circ_dist(
                finals[0].rem_euclid(pf.period()),
                pf.stable[p.final_stable].angle.rem_euclid(pf.period())
            ) < 1e-6
                || circ_dist(finals[0], pf.stable[p.final_stable].angle) < 1e-6,
            "{}",
            part.name
        );
    }
}

#[test]
fn half_turn_part_needs_a_push_near_180() {
    let (_, pf) = load("half_turn");
    assert_eq!(pf.stable.len(), 2);
    let half = rule_preset(Preset::Half);
    assert!(matches!(
        plan(&pf, &half),
        PlanOutcome::NotOrientable { .. }
    ));
    // With minimum range 0 the only thing left in (-90°, 90°) is a sliver
    // that the file's 6-decimal coordinates open between the two basins'
    // CCW ends (exactly equal in the construction): far below any real
    // fence's precision.
    let zero_half = PlanOptions {
        min_range_deg: 0.0,
        ..half
    };
    if let PlanOutcome::Plan(p) = plan(&pf, &zero_half) {
        assert!(p.stages.iter().any(|s| deg(s.width()) < 1e-4), "{p:?}");
    }
    let p = the_plan(&pf, &rule());
    assert_eq!(p.stages.len(), 1);
    assert!(
        deg(p.stages[0].push.abs()) > 135.0,
        "push {}",
        deg(p.stages[0].push)
    );
}

#[test]
fn not_orientable_explains_what_would_work() {
    let (_, pf) = load("half_turn");
    let PlanOutcome::NotOrientable { reason } = plan(&pf, &rule_preset(Preset::Half)) else {
        panic!()
    };
    assert!(
        reason.contains("no plan with pushes in (-90°, 90°) and 5° minimum range"),
        "{reason}"
    );
    assert!(
        reason.contains("1-stage plan exists with the full range"),
        "{reason}"
    );
}

#[test]
fn search_limit_is_reported() {
    let (_, pf) = load("octagon");
    let opts = PlanOptions {
        max_states: 5,
        ..rule()
    };
    assert!(matches!(plan(&pf, &opts), PlanOutcome::SearchLimit { .. }));
}

/// Brute force: breadth-first over states with a fine grid of push angles,
/// keeping only grid pushes that the rule allows (at least half the minimum
/// width from every cut point and from the range ends). Returns the
/// shortest length found up to `max_depth`.
fn brute_force_length(
    pf: &PushFunction,
    opts: &PlanOptions,
    step_deg: f64,
    max_depth: usize,
) -> Option<usize> {
    let q = pf.classes();
    let half_w = rad(opts.min_range_deg) / 2.0;
    let (lo, hi) = (rad(opts.push_range_deg[0]), rad(opts.push_range_deg[1]));
    let grid: Vec<f64> = (0..)
        .map(|k| lo + rad(step_deg) * (k as f64 + 0.5))
        .take_while(|a| *a < hi)
        .filter(|a| a - lo >= half_w && hi - a >= half_w)
        .collect();
    let start: Vec<usize> = (0..q).collect();
    if q == 1 {
        return Some(0);
    }
    let mut layer: HashSet<Vec<usize>> = HashSet::from([start]);
    let mut seen = layer.clone();
    for depth in 1..=max_depth {
        let mut next = HashSet::new();
        for st in &layer {
            for &a in &grid {
                let ok = st
                    .iter()
                    .all(|&s| pf.divergent_clearance(pf.stable[s].angle - a) >= half_w.max(1e-9));
                if !ok {
                    continue;
                }
                let mut n: Vec<usize> = st
                    .iter()
                    .map(|&s| pf.class_of(pf.push_index(pf.stable[s].angle - a).unwrap()))
                    .collect();
                n.sort_unstable();
                n.dedup();
                if n.len() == 1 {
                    return Some(depth);
                }
                if seen.insert(n.clone()) {
                    next.insert(n);
                }
            }
        }
        layer = next;
    }
    None
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn bfs_is_optimal_against_a_grid(verts in convex_polygon(7), pick in 0usize..7, t in 0.0f64..0.5) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        prop_assume!(pf.classes() <= 6);
        let opts = rule();
        if let BfsResult::Found(p) = plan_bfs(&pf, &opts) {
            let n = p.stages.len();
            if n > 0 {
                prop_assert_eq!(brute_force_length(&pf, &opts, 0.25, n - 1), None, "grid found a shorter plan than {}", n);
            }
        } else {
            // No plan under the rule: the grid must not find one either.
            prop_assert_eq!(brute_force_length(&pf, &opts, 0.25, 6), None);
        }
    }

    #[test]
    fn pruned_search_matches_plain_bfs(verts in star_polygon(12), pick in 0usize..12, t in 0.0f64..0.8, which in 0usize..4, min in prop::sample::select(vec![0.0, 2.0, 5.0])) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        prop_assume!(pf.classes() <= 8);
        let opts = PlanOptions { min_range_deg: min, max_states: 200_000, ..rule_preset(Preset::ALL[which]) };
        let len = |r: BfsResult| match r { BfsResult::Found(p) => Some(Some(p.stages.len())), BfsResult::Exhausted { .. } => Some(None), BfsResult::Limit { .. } | BfsResult::Cancelled => None };
        if let (Some(a), Some(b)) = (len(plan_bfs(&pf, &opts)), len(plan_bfs_plain(&pf, &opts))) {
            prop_assert_eq!(a, b);
        }
    }

    #[test]
    fn reach_pruned_search_matches_plain_bfs_and_its_plans_land(verts in star_polygon(12), pick in 0usize..12, t in 0.0f64..0.8, which in 0usize..4, min in prop::sample::select(vec![0.0, 5.0]), rolling in prop::option::of(5.0f64..80.0)) {
        // With the fence's reach the search gives up dominance (it is not
        // exact there) after a first try on orientations alone: its length
        // must be the plain search's with the same filter, never shorter
        // than on orientations alone, and its plan must land on the fence.
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        prop_assume!(pf.classes() <= 8);
        let mut opts = PlanOptions { min_range_deg: min, max_states: 200_000, fence_reach: true, ..rule_preset(Preset::ALL[which]) };
        if let Some(radius) = rolling {
            opts.machine.pivot = onejoc::machine::Pivot::Rolling { radius };
        }
        let free = PlanOptions { fence_reach: false, ..opts.clone() };
        let len = |r: &BfsResult| match r { BfsResult::Found(p) => Some(Some(p.stages.len())), BfsResult::Exhausted { .. } => Some(None), BfsResult::Limit { .. } | BfsResult::Cancelled => None };
        let fast = plan_bfs(&pf, &opts);
        if let (Some(a), Some(b)) = (len(&fast), len(&plan_bfs_plain(&pf, &opts))) {
            prop_assert_eq!(a, b);
        }
        if let (Some(Some(a)), Some(Some(f))) = (len(&fast), len(&plan_bfs(&pf, &free))) {
            prop_assert!(a >= f);
        }
        if let BfsResult::Found(p) = &fast {
            prop_assert!(onejoc::plan::reach::plan_ok(&pf, p, &opts));
            let trace = onejoc::plan::replay::replay_plan(&pf, p);
            prop_assert_eq!(&trace.verdict, &onejoc::plan::replay::Verdict::Valid);
            prop_assert!(trace.reach_margin().is_none_or(|m| m.margin_mm >= 0.0));
        }
    }

    #[test]
    fn triangles_orient_with_half_range(a in prop::array::uniform2(-50.0f64..50.0), b in prop::array::uniform2(-50.0f64..50.0), cc in prop::array::uniform2(-50.0f64..50.0)) {
        let verts = [a, b, cc];
        let Ok(part) = Part::new("tri", &verts, None) else { return Ok(()) };
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions { min_range_deg: 0.0, ..rule_preset(Preset::Half) };
        let bc = backchain_length(&pf, &opts);
        prop_assert!(bc.is_some(), "triangle {:?} not orientable in (-90, 90)", verts);
        match plan_bfs(&pf, &opts) {
            BfsResult::Found(p) => prop_assert_eq!(Some(p.stages.len()), bc),
            other => prop_assert!(false, "bfs: {:?}", other),
        }
    }

    #[test]
    fn full_range_orients_everything_and_planners_agree(verts in star_polygon(16), pick in 0usize..16, t in 0.0f64..0.9) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions { min_range_deg: 0.0, ..rule() };
        let bc = plan_backchain(&pf, &opts);
        prop_assert!(bc.is_ok(), "not orientable with the full range");
        let bc = bc.unwrap();
        match plan_bfs(&pf, &opts) {
            BfsResult::Found(p) => prop_assert_eq!(p.stages.len(), bc.stages.len()),
            BfsResult::Limit { .. } | BfsResult::Cancelled => {}
            other => prop_assert!(false, "bfs: {:?}", other),
        }
        // The backchained plan executes, independently, to one orientation.
        let pushes: Vec<f64> = bc.stages.iter().map(|s| s.push).collect();
        let finals = execute_independently(&part, &pushes);
        prop_assert!(collapsed(&finals, pf.period()), "{:?}", finals);
    }

    #[test]
    fn planners_agree_on_restricted_ranges(verts in convex_polygon(9), pick in 0usize..9, t in 0.0f64..0.6, which in 0usize..4) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        let opts = PlanOptions { min_range_deg: 0.0, ..rule_preset(Preset::ALL[which]) };
        let bc = backchain_length(&pf, &opts);
        match plan_bfs(&pf, &opts) {
            BfsResult::Found(p) => prop_assert_eq!(Some(p.stages.len()), bc),
            BfsResult::Exhausted { .. } => prop_assert_eq!(bc, None),
            BfsResult::Limit { .. } | BfsResult::Cancelled => {}
        }
    }
}

#[test]
fn backchaining_plans_a_near_circle() {
    let n = 1000;
    let verts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = i as f64 * TAU / n as f64;
            let r = 50.0 + 1.5 * (7.0 * a).sin() + 0.7 * (3.0 * a).cos();
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let part = Part::new("near circle", &verts, None).unwrap();
    let pf = PushFunction::from_part(&part).unwrap();
    assert!(pf.stable.len() >= 8, "{}", pf.stable.len());
    let opts = PlanOptions {
        min_range_deg: 0.0,
        ..rule()
    };
    let p = plan_backchain(&pf, &opts).unwrap();
    let pushes: Vec<f64> = p.stages.iter().map(|s| s.push).collect();
    assert!(collapsed(
        &execute_independently(&part, &pushes),
        pf.period()
    ));
}

/// Every shortest plan under the rule, by depth-first enumeration of the
/// representative actions (small cases only).
fn all_shortest(pf: &PushFunction, opts: &PlanOptions, len: usize) -> Vec<Vec<f64>> {
    fn go(
        pf: &PushFunction,
        opts: &PlanOptions,
        state: Vec<usize>,
        left: usize,
        path: &mut Vec<f64>,
        out: &mut Vec<Vec<f64>>,
    ) {
        if left == 0 {
            if state.len() == 1 {
                out.push(path.clone());
            }
            return;
        }
        for (_, a) in onejoc::plan::actions(pf, &state, opts) {
            let next = onejoc::plan::apply(pf, &state, a).unwrap().to_vec();
            path.push(a);
            go(pf, opts, next, left - 1, path, out);
            path.pop();
        }
    }
    let mut out = Vec::new();
    go(
        pf,
        opts,
        (0..pf.classes()).collect(),
        len,
        &mut Vec::new(),
        &mut out,
    );
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(30))]

    #[test]
    fn robust_plan_is_the_best_shortest_plan(verts in convex_polygon(6), pick in 0usize..6, t in 0.0f64..0.5) {
        use onejoc::plan::robust::{plan_robust, robustness};
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        prop_assume!(pf.classes() <= 5);
        let opts = rule();
        let BfsResult::Found(plain) = plan_bfs(&pf, &opts) else {
            prop_assert!(plan_robust(&pf, &opts).is_err());
            return Ok(());
        };
        let n = plain.stages.len();
        prop_assume!(n <= 3);
        let r = plan_robust(&pf, &opts).unwrap();
        prop_assert_eq!(r.plan.stages.len(), n);
        let all = all_shortest(&pf, &opts, n);
        prop_assert!(!all.is_empty());
        if r.count_exact {
            prop_assert!((r.shortest_plans - all.len() as f64).abs() < 0.5, "{} counted, {} enumerated", r.shortest_plans, all.len());
        } else {
            prop_assert!(r.shortest_plans <= all.len() as f64 + 0.5, "a lower bound: {} vs {}", r.shortest_plans, all.len());
        }
        // Figures rounded to 1e-9° (ties in the last bits go to the next figure).
        let key = |x: &onejoc::plan::robust::Robustness| {
            let r = |v: f64| (v * 1e9).round() / 1e9;
            (r(x.range_deg), r(x.clearance_deg), r(x.tilt_deg))
        };
        let best = all
            .iter()
            .map(|pushes| {
                let p = onejoc::plan::assemble(&pf, pushes, &opts, onejoc::plan::Planner::Bfs).unwrap();
                key(&robustness(&pf, &p))
            })
            .max_by(|a, b| a.partial_cmp(b).unwrap())
            .unwrap();
        let got = key(&r.robustness);
        // The brute force's lexicographic best, compared with a tolerance
        // (its figures and the planner's differ in the last bits).
        prop_assert!((got.0 - best.0).abs() < 1e-9 && (got.1 - best.1).abs() < 1e-9 && (got.2 - best.2).abs() < 1e-9, "robust {:?} vs brute {:?}", got, best);
        // And never worse than the plain plan.
        let plain_r = key(&robustness(&pf, &plain));
        let no_worse = got.0 > plain_r.0 + 1e-9
            || ((got.0 - plain_r.0).abs() <= 1e-9
                && (got.1 > plain_r.1 + 1e-9 || ((got.1 - plain_r.1).abs() <= 1e-9 && got.2 >= plain_r.2 - 1e-9)));
        prop_assert!(no_worse, "robust {:?} vs plain {:?}", got, plain_r);
    }
}

/// Execute `pushes` with the push function of a part whose center moved to
/// `c`, from every stable edge; the hull edges it can end on.
fn final_edges_with_center(
    part: &Part,
    c: [f64; 2],
    pushes: &[f64],
) -> Option<(Vec<f64>, PushFunction)> {
    let raw: Vec<[f64; 2]> = part.outline.iter().map(|p| [p.x, p.y]).collect();
    let moved = Part::new("moved", &raw, Some(c)).ok()?;
    let pf = PushFunction::from_part(&moved).ok()?;
    let mut cur: Vec<f64> = pf.stable.iter().map(|s| s.angle).collect();
    for &a in pushes {
        cur = cur
            .iter()
            .map(|&s| pf.push_index(s - a).map(|j| pf.stable[j].angle))
            .collect::<Option<Vec<_>>>()?;
    }
    Some((cur, pf))
}

#[test]
fn center_tolerance_is_confirmed_by_the_executor() {
    use onejoc::plan::tolerance::{center_tolerance, stability_radius};
    let mut tight_checked = 0;
    for name in ["right_triangle", "rectangle", "l_bracket", "goldberg_quad"] {
        let (part, pf) = load(name);
        let p = the_plan(&pf, &rule());
        let r = center_tolerance(&pf, &p, false);
        assert!(r > 0.0, "{name}");
        let pushes: Vec<f64> = p.stages.iter().map(|s| s.push).collect();
        let target = pf.stable[p.final_stable].angle;
        let period = pf.period();
        let same = |a: f64| {
            let d = (a - target).rem_euclid(period);
            d.min(period - d) < 1e-6
        };
        // Inside the tolerance: every sampled center ends on the plan's edge.
        for k in 0..72 {
            let phi = k as f64 * TAU / 72.0;
            for f in [0.5, 0.999] {
                let c = [
                    part.center.x + f * r * phi.cos(),
                    part.center.y + f * r * phi.sin(),
                ];
                let (fin, _) = final_edges_with_center(&part, c, &pushes).unwrap();
                assert!(
                    fin.iter().all(|&a| same(a)),
                    "{name}: center {c:?} within the tolerance {r} fails"
                );
            }
        }
        // Just outside, unless stability bounds it, some center fails: the
        // bound is tight.
        if r < 0.99 * stability_radius(&pf) {
            let fails = (0..720).any(|k| {
                let phi = k as f64 * TAU / 720.0;
                let c = [
                    part.center.x + 1.05 * r * phi.cos(),
                    part.center.y + 1.05 * r * phi.sin(),
                ];
                final_edges_with_center(&part, c, &pushes)
                    .is_none_or(|(fin, _)| !fin.iter().all(|&a| same(a)))
            });
            assert!(fails, "{name}: the tolerance {r} is not tight");
            tight_checked += 1;
        }
    }
    assert!(tight_checked >= 2);
}

#[test]
fn tradeoff_starts_at_the_robust_plan_and_buys_margin_with_stages() {
    use onejoc::plan::robust::{plan_robust, tradeoff};
    let (_, pf) = load("right_triangle");
    let opts = rule();
    let rows = tradeoff(&pf, &opts, 2).unwrap();
    let r = plan_robust(&pf, &opts).unwrap();
    assert_eq!(rows[0].0, r.plan.stages.len());
    assert!((rows[0].1.range_deg - r.robustness.range_deg).abs() < 1e-9);
    assert_eq!(rows.iter().map(|x| x.0).collect::<Vec<_>>(), vec![2, 3, 4]);
    // One more stage buys a much wider narrowest range for the triangle.
    assert!(rows[1].1.range_deg > 2.0 * rows[0].1.range_deg, "{rows:?}");
    // And a 3-stage plan with that figure exists: the brute force agrees.
    let best3 = all_shortest(&pf, &opts, 3)
        .iter()
        .filter_map(|p| onejoc::plan::assemble(&pf, p, &opts, onejoc::plan::Planner::Bfs))
        .map(|p| onejoc::plan::robust::robustness(&pf, &p).range_deg)
        .fold(0.0, f64::max);
    assert!(
        (best3 - rows[1].1.range_deg).abs() < 1e-9,
        "{best3} vs {}",
        rows[1].1.range_deg
    );
}

#[test]
fn the_default_planner_returns_the_most_robust_shortest_plan() {
    for name in ["right_triangle", "octagon", "goldberg_quad", "l_bracket"] {
        let (_, pf) = load(name);
        let opts = rule();
        let PlanOutcome::Plan(auto) = onejoc::plan::plan_auto(&pf, &opts) else {
            panic!()
        };
        let plain = the_plan(&pf, &opts);
        assert_eq!(auto.stages.len(), plain.stages.len(), "{name}");
        let (a, b) = (
            onejoc::plan::robust::robustness(&pf, &auto),
            onejoc::plan::robust::robustness(&pf, &plain),
        );
        assert!(a.range_deg >= b.range_deg - 1e-9, "{name}: {a:?} vs {b:?}");
        assert!(auto.shortest_plans.is_some());
    }
}

#[test]
fn plans_for_a_center_radius_hold_for_sampled_centers_and_say_the_largest_radius() {
    for name in ["right_triangle", "l_bracket", "goldberg_quad", "octagon"] {
        let (part, pf) = load(name);
        let largest = onejoc::plan::uncertain::largest_radius(&pf, &rule());
        assert!(largest > 0.0, "{name}");
        let r = 0.8 * largest;
        let opts = PlanOptions {
            center_radius: r,
            ..rule()
        };
        let PlanOutcome::Plan(p) = onejoc::plan::plan_auto(&pf, &opts) else {
            panic!("{name}")
        };
        let pushes: Vec<f64> = p.stages.iter().map(|s| s.push).collect();
        let target = pf.stable[p.final_stable].angle;
        for k in 0..48 {
            let phi = k as f64 * TAU / 48.0;
            for f in [0.3, 0.7, 0.999] {
                let c = [
                    part.center.x + f * r * phi.cos(),
                    part.center.y + f * r * phi.sin(),
                ];
                let (fin, moved) = final_edges_with_center(&part, c, &pushes).unwrap();
                assert!(
                    fin.iter().all(|&a| circ_dist(a, target) < 1e-6),
                    "{name}: center {c:?}"
                );
                // The tilts hold for that center too, on every edge the part
                // may rest on at each stage.
                let mut cur: Vec<f64> = moved.stable.iter().map(|s| s.angle).collect();
                for st in &p.stages {
                    for &a in &cur {
                        let e = moved.stable[moved.push_index(a + 1e-9).unwrap()].edge;
                        let lim = onejoc::mechanics::tilt_limit(&moved, e, st.tilt.stop());
                        assert!(
                            lim >= st.tilt_angle - 1e-9,
                            "{name}: tilt {} over limit {}",
                            deg(st.tilt_angle),
                            deg(lim)
                        );
                    }
                    cur = cur
                        .iter()
                        .map(|&s| moved.stable[moved.push_index(s - st.push).unwrap()].angle)
                        .collect();
                }
            }
        }
    }
    // Beyond the part's stability radius: no plan, and the largest radius that has one.
    let (_, pf) = load("right_triangle");
    let opts = PlanOptions {
        center_radius: 50.0,
        ..rule()
    };
    let PlanOutcome::NotOrientable { reason } = onejoc::plan::plan_auto(&pf, &opts) else {
        panic!()
    };
    assert!(reason.contains("a plan exists up to"), "{reason}");
}

/// The triangle's plan by hand (the paper's Figures 11-14). Its stable
/// orientations are the edge normals: the hypotenuse from (60, 0) to
/// (0, 30) faces atan2(60, 30) = 63.435°, the legs 180° and 270°; its
/// divergent orientations point from the centroid (20, 10) to the
/// vertices: (-20, 20) at 135°, (-20, -10) at 206.565°, (40, -10) at
/// 345.964°. From all three, the cut points `s - d` in (-180°, 180°) are
/// -165.964, -143.130, -75.964, -71.565, -26.565, 45, 63.435, 77.471 and
/// 135; a push in (63.435°, 77.471°) sends 63.435° to 353° and 180° to
/// 109.5° (both in the basin (345.964°, 135°)) and 270° to 199.5° (in
/// (135°, 206.565°)): {63.435°, 180°} after the first catch.
#[test]
fn the_triangles_plan_by_hand() {
    let (_, pf) = load("right_triangle");
    let all: Vec<usize> = (0..3).collect();
    let cuts: Vec<f64> =
        equivalence_ranges(&pf, &all, (-std::f64::consts::PI, std::f64::consts::PI))
            .iter()
            .skip(1)
            .map(|r| deg(r.0))
            .collect();
    let by_hand = [
        -165.964, -143.130, -75.964, -71.565, -26.565, 45.0, 63.435, 77.471, 135.0,
    ];
    assert_eq!(cuts.len(), by_hand.len());
    for (c, h) in cuts.iter().zip(by_hand) {
        assert!((c - h).abs() < 1e-3, "{cuts:?}");
    }
    let p = the_plan(&pf, &rule());
    let s = &p.stages[0];
    assert!((deg(s.range.0) - 63.435).abs() < 1e-3 && (deg(s.range.1) - 77.471).abs() < 1e-3);
    let after: Vec<f64> = s.after.iter().map(|&j| deg(pf.stable[j].angle)).collect();
    assert!(
        after.len() == 2 && (after[0] - 63.435).abs() < 1e-3 && (after[1] - 180.0).abs() < 1e-9
    );
    // The paper's Figure 14 plan uses the right half of the fence only and
    // also takes two stages; the first stage needs no other range.
    let right = the_plan(&pf, &rule_preset(Preset::Right));
    assert_eq!(right.stages.len(), 2);
    assert!((deg(right.stages[0].range.0) - 63.435).abs() < 1e-3);
}
