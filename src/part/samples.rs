//! Generated parts for benchmarks and tests: deterministic, no RNG crate.

use std::f64::consts::TAU;

/// A small deterministic pseudo-random sequence (SplitMix64) in `[0, 1)`.
pub struct Lcg(u64);

impl Lcg {
    /// Seeded sequence.
    pub fn new(seed: u64) -> Lcg {
        Lcg(seed)
    }

    /// Next value in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// An `n`-gon inscribed in a circle of radius `r`, each vertex's angle
/// jittered by up to `jitter` of its share of the circle: nearly every edge
/// is stable about the centroid, and the symmetry is broken.
pub fn jittered_ngon(n: usize, r: f64, jitter: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut g = Lcg::new(seed);
    (0..n)
        .map(|i| {
            let a = (i as f64 + jitter * (g.next_f64() - 0.5)) * TAU / n as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// A near-circle of `n` vertices whose radius wobbles with `lobes` bumps:
/// `lobes` stable edges (about), however many vertices.
pub fn wobbly_circle(n: usize, lobes: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut g = Lcg::new(seed);
    let phase: Vec<f64> = (0..3).map(|_| g.next_f64() * TAU).collect();
    (0..n)
        .map(|i| {
            let a = i as f64 * TAU / n as f64;
            let r = 50.0
                + 1.2 * (lobes as f64 * a + phase[0]).sin()
                + 0.5 * (a + phase[1]).cos()
                + 0.3 * (2.0 * a + phase[2]).sin();
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// A D-shaped part: a ridged arc of `vertices` points (`lobes` ridges of
/// random height) cut flat on one side, centered on its centroid. Random
/// parts of this family have about `lobes + 1` stable edges and, thanks to
/// the flat cut's wide basin, plans under the paper's 5° rule.
pub fn ridged_d_part(vertices: usize, lobes: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut g = Lcg::new(seed);
    let amp = 0.5 + 2.0 * g.next_f64();
    let cut = -30.0 - 15.0 * g.next_f64();
    let ph = g.next_f64() * TAU;
    (0..vertices)
        .map(|i| {
            let a = i as f64 * TAU / vertices as f64;
            let r = 50.0 + amp * (lobes as f64 * a + ph).sin() + 3.0 * (a + ph).cos();
            [r * a.cos(), (r * a.sin()).max(cut)]
        })
        .collect()
}
