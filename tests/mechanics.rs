//! Push-function properties over the shipped parts and random polygons,
//! cross-checked against dense sampling of the radius function.

mod common;

use std::f64::consts::TAU;

use common::*;
use onejoc::angle::{circ_dist, wrap_2pi};
use onejoc::mechanics::PushFunction;
use onejoc::part::{Part, load_part};
use proptest::prelude::*;

fn raw(part: &Part) -> (Vec<[f64; 2]>, [f64; 2]) {
    (
        part.outline.iter().map(|p| [p.x, p.y]).collect(),
        [part.center.x, part.center.y],
    )
}

/// The stable and divergent lists and basins agree with dense sampling of
/// `r` from the raw vertices (no hull code).
fn agrees_with_sampling(part: &Part, pf: &PushFunction, tol: f64) -> Result<(), String> {
    let (v, c) = raw(part);
    let (mins, maxs) = extrema(&v, c, 36_000);
    if mins.len() != pf.stable.len() || maxs.len() != pf.divergent.len() {
        return Err(format!(
            "{}: sampling finds {} minima / {} maxima, push function {} stable / {} divergent",
            part.name,
            mins.len(),
            maxs.len(),
            pf.stable.len(),
            pf.divergent.len()
        ));
    }
    for s in &pf.stable {
        let best = mins
            .iter()
            .map(|m| circ_dist(*m, s.angle))
            .fold(f64::INFINITY, f64::min);
        if best > tol {
            return Err(format!(
                "{}: stable {} not found by sampling ({best})",
                part.name, s.angle
            ));
        }
        // The basin ends are the sampled maxima on either side.
        for end in [s.basin.0, s.basin.1] {
            let b = maxs
                .iter()
                .map(|m| circ_dist(*m, end))
                .fold(f64::INFINITY, f64::min);
            if b > tol {
                return Err(format!(
                    "{}: basin end {end} is not a sampled maximum",
                    part.name
                ));
            }
        }
    }
    Ok(())
}

#[test]
fn shipped_parts_agree_with_sampling() {
    for p in part_files() {
        let part = load_part(&p).unwrap();
        // Exact: the file's tolerance may merge shallow dips (tested below).
        let exact = Part {
            tolerance: 0.0,
            ..part.clone()
        };
        let pf = PushFunction::from_part(&exact).unwrap();
        if part.name == "metastable quad" {
            // Sampling sees the metastable edge as a flat inflection: no
            // extremum, just as the push function treats it.
            assert_eq!(pf.metastable.len(), 1);
        }
        agrees_with_sampling(&part, &pf, 1e-6).unwrap();
    }
}

#[test]
fn symmetry_of_shipped_parts() {
    let period = |f: &str| {
        let part = load_part(std::path::Path::new(f)).unwrap();
        onejoc::angle::deg(PushFunction::from_part(&part).unwrap().period()).round() as i64
    };
    assert_eq!(period("parts/square.toml"), 90);
    assert_eq!(period("parts/hexagon.toml"), 60);
    assert_eq!(period("parts/rectangle.toml"), 180);
    assert_eq!(period("parts/right_triangle.toml"), 360);
    assert_eq!(period("parts/off_center.toml"), 360);
}

fn sorted_angles(mut v: Vec<f64>) -> Vec<f64> {
    v.iter_mut().for_each(|a| *a = wrap_2pi(*a));
    v.sort_by(f64::total_cmp);
    v
}

/// Two lists of angles are the same set on the circle.
fn same_circle_set(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().all(|x| b.iter().any(|y| circ_dist(*x, *y) < tol))
}

fn check_invariants(pf: &PushFunction) -> Result<(), TestCaseError> {
    let m = pf.stable.len();
    prop_assert!(m >= 1);
    prop_assert_eq!(m, pf.divergent.len());
    // Alternation: merging the sorted lists gives s, d, s, d ... around the circle.
    let mut all: Vec<(f64, bool)> = pf.stable.iter().map(|s| (s.angle, true)).collect();
    all.extend(pf.divergent.iter().map(|d| (d.angle, false)));
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in 0..all.len() {
        prop_assert_ne!(all[w].1, all[(w + 1) % all.len()].1, "no alternation");
    }
    // Each basin holds exactly its own stable orientation.
    for (i, s) in pf.stable.iter().enumerate() {
        for (j, t) in pf.stable.iter().enumerate() {
            let inside = onejoc::angle::in_open_arc(t.angle, s.basin.0, s.basin.1);
            prop_assert_eq!(inside, i == j);
        }
    }
    // Monotone: sweeping theta once around, p steps through the stable
    // orientations in order, wrapping once.
    let n = 3600;
    let mut seq = Vec::new();
    for k in 0..n {
        if let Some(j) = pf.push_index(k as f64 * TAU / n as f64 + 1e-7)
            && seq.last() != Some(&j)
        {
            seq.push(j);
        }
    }
    if seq.len() > 1 && seq.first() == seq.last() {
        seq.pop();
    }
    let descents = (0..seq.len())
        .filter(|&i| seq[(i + 1) % seq.len()] != (seq[i] + 1) % m)
        .count();
    prop_assert_eq!(descents, 0, "push function not monotone: {:?}", seq);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_polygons(verts in star_polygon(64), pick in 0usize..64, t in 0.0f64..0.9, phi in 0.0f64..TAU) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        check_invariants(&pf)?;

        // Rotating the part rotates every output angle.
        let rot = part.rotated(phi);
        let pr = PushFunction::from_part(&rot).unwrap();
        let shift = |v: Vec<f64>| sorted_angles(v.into_iter().map(|a| a + phi).collect());
        prop_assert!(same_circle_set(
            &shift(pf.stable.iter().map(|s| s.angle).collect()),
            &sorted_angles(pr.stable.iter().map(|s| s.angle).collect()), 1e-7));
        prop_assert!(same_circle_set(
            &shift(pf.divergent.iter().map(|s| s.angle).collect()),
            &sorted_angles(pr.divergent.iter().map(|s| s.angle).collect()), 1e-7));
        prop_assert_eq!(pf.period_k, pr.period_k);

        // Reversing the winding changes nothing.
        let rev: Vec<[f64; 2]> = verts.iter().rev().copied().collect();
        let pv = PushFunction::from_part(&Part::new("r", &rev, Some(c)).unwrap()).unwrap();
        prop_assert_eq!(&pv.stable, &pf.stable);
        prop_assert_eq!(&pv.divergent, &pf.divergent);
        prop_assert_eq!(pv.period_k, pf.period_k);
    }

    #[test]
    fn random_polygons_agree_with_sampling(verts in star_polygon(24), pick in 0usize..24, t in 0.0f64..0.8) {
        let base = Part::new("r", &verts, None).unwrap();
        let c = center_towards(&verts, [base.center.x, base.center.y], pick, t);
        let part = Part::new("r", &verts, Some(c)).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        // Sampling cannot resolve extrema closer than a few samples apart or
        // edges whose foot is within a hair of an end; skip those.
        let mut all: Vec<f64> = pf.stable.iter().map(|s| s.angle).chain(pf.divergent.iter().map(|d| d.angle)).collect();
        all.sort_by(f64::total_cmp);
        let closest = (0..all.len()).map(|i| circ_dist(all[i], all[(i + 1) % all.len()])).fold(f64::INFINITY, f64::min);
        prop_assume!(closest > 1e-3);
        prop_assume!(pf.stable.iter().all(|s| s.margin() > 1e-3));
        agrees_with_sampling(&part, &pf, 1e-6).map_err(TestCaseError::fail)?;
    }
}

/// The minima that survive merging dips shallower than `tol`, by a slow
/// independent route: dense samples of `r` from the raw vertices, their
/// extrema, and the adjacent (minimum, maximum) pair of smallest height
/// difference removed while it is under `tol` (a linear scan each time),
/// down to one pair. Also whether the last pair differs by less than `tol`.
fn merged_by_sampling(part: &Part, tol: f64) -> (Vec<f64>, bool) {
    let (v, c) = raw(part);
    let (mins, maxs) = extrema(&v, c, 36_000);
    let mut ext: Vec<(f64, f64, bool)> = mins
        .iter()
        .map(|&a| (a, common::radius(&v, c, a), true))
        .chain(maxs.iter().map(|&a| (a, common::radius(&v, c, a), false)))
        .collect();
    ext.sort_by(|a, b| a.0.total_cmp(&b.0));
    while ext.len() > 2 {
        let n = ext.len();
        let (i, g) = (0..n)
            .map(|i| (i, (ext[i].1 - ext[(i + 1) % n].1).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        if g >= tol {
            break;
        }
        let j = (i + 1) % n;
        let (hi, lo) = (i.max(j), i.min(j));
        ext.remove(hi);
        ext.remove(lo);
    }
    let round = ext.len() == 2 && (ext[0].1 - ext[1].1).abs() < tol;
    (ext.iter().filter(|e| e.2).map(|e| e.0).collect(), round)
}

#[test]
fn merging_shallow_dips_agrees_with_sampling() {
    // Many-sided jittered polygons (dips of every depth) at tolerances
    // from none merged to round; and a rounded circle.
    let mut merged_some = 0;
    let mut rounds = 0;
    for seed in 0..30u64 {
        let n = 12 + (seed as usize * 7) % 40;
        let v = onejoc::part::samples::jittered_ngon(n, 40.0, 0.3, seed);
        let Ok(base) = Part::new("j", &v, None) else {
            continue;
        };
        for tol in [0.01, 0.1, 0.5, 2.0, 5.0] {
            let part = Part {
                tolerance: tol,
                ..base.clone()
            };
            let pf = PushFunction::from_part(&part).unwrap();
            let (mins, round) = merged_by_sampling(&part, tol);
            assert_eq!(pf.round, round, "seed {seed} tol {tol}");
            assert_eq!(pf.stable.len(), mins.len(), "seed {seed} tol {tol}");
            assert_eq!(pf.stable.len(), pf.divergent.len());
            for s in &pf.stable {
                let d = mins
                    .iter()
                    .map(|m| circ_dist(*m, s.angle))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d < 1e-6,
                    "seed {seed} tol {tol}: {} not kept by sampling",
                    s.angle
                );
            }
            // Every orientation still lands in a kept basin.
            let full: f64 = (0..pf.stable.len()).map(|j| pf.basin_width(j)).sum();
            assert!((full - TAU).abs() < 1e-9, "basins cover {full}");
            merged_some += usize::from(pf.merged > 0 && !pf.round);
            rounds += usize::from(pf.round);
        }
    }
    assert!(merged_some > 10 && rounds > 5, "{merged_some} {rounds}");
    let circle: Vec<[f64; 2]> = (0..2000)
        .map(|i| {
            let a = i as f64 * TAU / 2000.0;
            [
                (50.0 * a.cos() * 1e6).round() / 1e6,
                (50.0 * a.sin() * 1e6).round() / 1e6,
            ]
        })
        .collect();
    let part = Part {
        tolerance: 0.01,
        ..Part::new("washer", &circle, None).unwrap()
    };
    let pf = PushFunction::from_part(&part).unwrap();
    assert!(pf.round && pf.classes() == 1);
}
