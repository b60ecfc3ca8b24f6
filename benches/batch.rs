//! `onejoc batch` over a generated library of 1,000 random parts (issue 18):
//! star-shaped polygons of 3 to 10 vertices, 30 to 80 mm across, from a fixed
//! seed. Runs the whole process with `--analysis plan` and `--analysis full`,
//! three times each, and prints the medians (`cargo bench --bench batch`;
//! `ONEJOC_BATCH_PARTS=N` for another size).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// The library: `n` part files in `dir`.
fn library(dir: &Path, n: usize) -> Vec<String> {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let verts = 3 + (next() * 8.0) as usize;
            let mut angles: Vec<f64> = (0..verts)
                .map(|i| (i as f64 + 0.15 + 0.7 * next()) / verts as f64 * std::f64::consts::TAU)
                .collect();
            angles.sort_by(f64::total_cmp);
            let pts: Vec<String> = angles
                .iter()
                .map(|a| {
                    let r = 15.0 + 25.0 * next();
                    format!("[{:.4}, {:.4}]", r * a.cos(), r * a.sin())
                })
                .collect();
            let path = dir.join(format!("part{k:04}.toml"));
            std::fs::write(&path, format!("vertices = [{}]\n", pts.join(", "))).unwrap();
            path.display().to_string()
        })
        .collect()
}

fn main() {
    // `cargo test --benches` runs this with `--bench`-less arguments: only
    // measure when asked.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let n: usize = std::env::var("ONEJOC_BATCH_PARTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    let dir = tempfile::tempdir().unwrap();
    let files = library(dir.path(), n);
    let exe = env!("CARGO_BIN_EXE_onejoc");
    for analysis in ["plan", "full"] {
        let mut times = Vec::new();
        let mut last = String::new();
        for _ in 0..3 {
            let t = Instant::now();
            let out = Command::new(exe)
                .args(["batch", "--analysis", analysis])
                .args(&files)
                .output()
                .unwrap();
            times.push(t.elapsed().as_secs_f64());
            last = String::from_utf8_lossy(&out.stdout).to_string();
        }
        times.sort_by(f64::total_cmp);
        let summary: Vec<&str> = last
            .lines()
            .filter(|l| {
                l.starts_with("orientable") || l.starts_with("stages") || l.contains(" s on ")
            })
            .collect();
        println!(
            "batch {n} random parts --analysis {analysis}: median {:.2} s (runs {:?})\n  {}",
            times[1],
            times.iter().map(|t| format!("{t:.2}")).collect::<Vec<_>>(),
            summary.join("\n  ")
        );
    }
}
