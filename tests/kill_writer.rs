//! Files are never lost (issue 16): a writer killed at any moment leaves
//! every file it was replacing whole (the old one or the new one, never a
//! part of either), because each write goes to a temporary file beside the
//! target and is renamed over it.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

fn files_in(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// Run `args(out)` once whole into `reference`, once into `target`, then
/// `kills` times killed at moments spread over a whole run: every file in
/// `target` must stay byte for byte the reference's.
fn survives_kills(args: impl Fn(&Path) -> Vec<String>, kills: u32) {
    let bin = env!("CARGO_BIN_EXE_onejoc");
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference");
    let target = dir.path().join("target");
    std::fs::create_dir_all(&reference).unwrap();
    std::fs::create_dir_all(&target).unwrap();
    let t0 = Instant::now();
    let st = Command::new(bin).args(args(&reference)).output().unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let first = t0.elapsed();
    let want = files_in(&reference);
    assert!(!want.is_empty());
    let t1 = Instant::now();
    assert!(
        Command::new(bin)
            .args(args(&target))
            .status()
            .unwrap()
            .success()
    );
    // The quicker of the two whole runs (the first one pays for cold
    // caches, which would put most kills after the end).
    let whole = first.min(t1.elapsed());
    let mut killed = 0;
    for k in 0..kills {
        let at = whole.mul_f64(1.2 * f64::from(k) / f64::from(kills));
        let mut child = Command::new(bin)
            .args(args(&target))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(at);
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap();
            killed += 1;
        }
        child.wait().unwrap();
        // A killed write may leave its temporary file (a dot file), never
        // a torn target.
        let now: Vec<(String, Vec<u8>)> = files_in(&target)
            .into_iter()
            .filter(|(n, _)| !n.starts_with('.'))
            .collect();
        assert_eq!(now.len(), want.len(), "after a kill at {at:?}");
        for ((n, b), (wn, wb)) in now.iter().zip(&want) {
            assert_eq!(n, wn);
            assert!(b == wb, "{n} is torn after a kill at {at:?}");
        }
    }
    assert!(
        killed >= kills / 2,
        "only {killed} of {kills} runs were killed before they ended"
    );
}

#[test]
fn an_export_killed_at_any_moment_leaves_every_picture_whole() {
    survives_kills(
        |out| {
            vec![
                "export".to_string(),
                "parts/right_triangle.toml".into(),
                "--out".into(),
                out.display().to_string(),
                "--force".into(),
            ]
        },
        16,
    );
}

#[test]
fn a_trajectory_killed_while_written_leaves_the_old_file_whole() {
    // 15 MB of fence profile: long enough to be killed in the middle of
    // the write.
    survives_kills(
        |out| {
            vec![
                "plan".to_string(),
                "parts/right_triangle.toml".into(),
                "--trajectory".into(),
                out.join("fence.csv").display().to_string(),
                "--sample-rate".into(),
                "2000".into(),
                "--force".into(),
            ]
        },
        16,
    );
}
