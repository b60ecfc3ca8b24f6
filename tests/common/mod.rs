//! Independent, slow reference implementations for cross-checking: they use
//! the raw vertices only (no hull, no push-function code).
#![allow(dead_code)]

use std::f64::consts::TAU;

pub mod pty;

use proptest::prelude::*;

/// Every part file in `parts/`, sorted.
pub fn part_files() -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir("parts")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// `r(theta)` straight from the definition over raw vertices.
pub fn radius(verts: &[[f64; 2]], c: [f64; 2], theta: f64) -> f64 {
    let (s, co) = theta.sin_cos();
    verts
        .iter()
        .map(|v| (v[0] - c[0]) * co + (v[1] - c[1]) * s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Local minima and maxima of `r` by dense sampling (`n` samples), in
/// radians, refined by golden-section search within one sample step.
pub fn extrema(verts: &[[f64; 2]], c: [f64; 2], n: usize) -> (Vec<f64>, Vec<f64>) {
    let h = TAU / n as f64;
    let r: Vec<f64> = (0..n).map(|i| radius(verts, c, i as f64 * h)).collect();
    let (mut mins, mut maxs) = (Vec::new(), Vec::new());
    for i in 0..n {
        let (a, b, d) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
        if b < a && b <= d {
            mins.push(refine(verts, c, i as f64 * h, h, true));
        } else if b > a && b >= d {
            maxs.push(refine(verts, c, i as f64 * h, h, false));
        }
    }
    (mins, maxs)
}

fn refine(verts: &[[f64; 2]], c: [f64; 2], at: f64, h: f64, min: bool) -> f64 {
    let f = |t: f64| {
        if min {
            radius(verts, c, t)
        } else {
            -radius(verts, c, t)
        }
    };
    let (mut lo, mut hi) = (at - h, at + h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let x1 = hi - g * (hi - lo);
        let x2 = lo + g * (hi - lo);
        if f(x1) < f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    (0.5 * (lo + hi)).rem_euclid(TAU)
}

/// Where a catch from `theta` ends: descend `r` in small steps to a local
/// minimum (the part turns towards the nearer radius minimum).
pub fn catch(verts: &[[f64; 2]], c: [f64; 2], theta: f64) -> f64 {
    let mut t = theta;
    // Start towards the lower side, in steps small enough not to jump over a
    // basin; then refine around the minimum in both directions.
    let dir = if radius(verts, c, t + 1e-7) < radius(verts, c, t - 1e-7) {
        1.0
    } else {
        -1.0
    };
    let mut cur = radius(verts, c, t);
    let coarse = 1e-3;
    loop {
        let next = radius(verts, c, t + dir * coarse);
        if next >= cur {
            break;
        }
        t += dir * coarse;
        cur = next;
    }
    let mut step = coarse;
    while step > 1e-12 {
        let (a, b) = (radius(verts, c, t + step), radius(verts, c, t - step));
        if a < cur && a <= b {
            t += step;
            cur = a;
        } else if b < cur {
            t -= step;
            cur = b;
        } else {
            step /= 2.0;
        }
    }
    t.rem_euclid(TAU)
}

/// Distance on the circle.
pub fn cdist(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// A random star-shaped (hence simple) polygon with `3..max` vertices.
pub fn star_polygon(max: usize) -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec((0.0f64..1.0, 10.0f64..60.0), 3..max).prop_map(|v| {
        let n = v.len();
        // Angles: evenly spread with jitter, so gaps stay below 180°.
        v.iter()
            .enumerate()
            .map(|(i, (j, r))| {
                let a = (i as f64 + 0.8 * j) * TAU / n as f64;
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    })
}

/// A random convex polygon (points on a circle), `3..max` vertices.
pub fn convex_polygon(max: usize) -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec(0.0f64..1.0, 3..max).prop_map(|v| {
        let n = v.len();
        v.iter()
            .enumerate()
            .map(|(i, j)| {
                let a = (i as f64 + 0.7 * j) * TAU / n as f64;
                [40.0 * a.cos(), 25.0 * a.sin()]
            })
            .collect()
    })
}

/// A center strictly inside the hull: the centroid pulled towards a vertex.
pub fn center_towards(verts: &[[f64; 2]], centroid: [f64; 2], pick: usize, t: f64) -> [f64; 2] {
    let v = verts[pick % verts.len()];
    [
        centroid[0] + t * (v[0] - centroid[0]),
        centroid[1] + t * (v[1] - centroid[1]),
    ]
}

/// The standard output of a command that must succeed (else its standard
/// error is the failure message).
pub fn stdout_of(out: std::process::Output) -> Vec<u8> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}
