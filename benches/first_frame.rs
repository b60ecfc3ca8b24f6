//! The dashboard on a 10,000-vertex near-circle (written with 6 decimals:
//! the part that takes the planner half a minute), through a
//! pseudo-terminal: how long until the first frame is on the terminal, and
//! how long `q` takes to quit while it plans.
//! `cargo bench --bench first_frame`.

#[path = "../tests/common/pty.rs"]
mod pty;

use std::path::Path;
use std::time::Duration;

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("washer.toml");
    std::fs::write(&part, pty::rounded_circle(10_000)).unwrap();
    let bin = Path::new(env!("CARGO_BIN_EXE_onejoc"));
    let (mut first, mut quit) = (Vec::new(), Vec::new());
    for _ in 0..15 {
        let mut s = pty::Session::spawn(bin, &[part.to_str().unwrap()], dir.path(), 120, 40);
        let Some(t) = s.wait_for("planning", Duration::from_secs(10)) else {
            panic!("no first frame: {}", s.text());
        };
        first.push(t);
        // While it plans (the plan takes tens of seconds).
        std::thread::sleep(Duration::from_millis(300));
        s.send("q");
        let Some((code, t)) = s.wait_exit(Duration::from_secs(10)) else {
            panic!("q did not quit");
        };
        assert_eq!(code, 0);
        quit.push(t);
    }
    println!(
        "10,000-vertex part, 120x40: first frame median {:.1} ms (max {:.1}); q to exit median {:.1} ms (max {:.1}), {} runs",
        median(&mut first).as_secs_f64() * 1e3,
        first.iter().max().unwrap().as_secs_f64() * 1e3,
        median(&mut quit).as_secs_f64() * 1e3,
        quit.iter().max().unwrap().as_secs_f64() * 1e3,
        first.len()
    );
}
