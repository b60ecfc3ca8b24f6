//! The command line, run as a user would: every shipped part, every kind of
//! bad input (exit status, message, never a panic), plans and checks.

mod common;

use std::path::Path;

use common::{part_files, stdout_of};

use assert_cmd::Command;
use serde_json::Value;

fn onejoc() -> Command {
    Command::cargo_bin("onejoc").unwrap()
}

#[test]
fn analyze_every_shipped_part() {
    for p in part_files() {
        let out = onejoc()
            .args(["analyze", "--json"])
            .arg(&p)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}: {}",
            p.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let stable = v["stable"].as_array().unwrap();
        assert_eq!(stable.len(), v["divergent_deg"].as_array().unwrap().len());
        assert!(!stable.is_empty());
        let text = onejoc().arg("analyze").arg(&p).output().unwrap();
        assert!(text.status.success());
        assert!(String::from_utf8_lossy(&text.stdout).contains("push function"));
    }
}

#[test]
fn analyze_json_matches_the_issue_example() {
    let out = onejoc()
        .args(["analyze", "--json", "parts/right_triangle.toml"])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["name"], "right triangle");
    assert_eq!(v["center"], serde_json::json!([20.0, 10.0]));
    assert_eq!(
        v["hull"],
        serde_json::json!([[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]])
    );
    let close = |x: &Value, y: f64| (x.as_f64().unwrap() - y).abs() < 1e-4;
    let s = &v["stable"];
    assert_eq!(s[0]["edge"], 1);
    assert!(close(&s[0]["angle_deg"], 63.4349));
    assert!(close(&s[0]["basin_deg"][0], 345.9638) && close(&s[0]["basin_deg"][1], 135.0));
    assert_eq!(s[1]["edge"], 2);
    assert!(close(&s[1]["angle_deg"], 180.0));
    assert_eq!(s[2]["edge"], 0);
    assert!(close(&s[2]["basin_deg"][0], 206.5651) && close(&s[2]["basin_deg"][1], 345.9638));
    assert!(close(&v["divergent_deg"][2], 345.9638));
    assert_eq!(v["period_deg"], 360.0);
    assert_eq!(v["metastable_deg"], serde_json::json!([]));
    assert!(v["diagram"].as_str().unwrap().starts_with('o'));
}

/// Run `analyze` on a bad file: exit 1 (never 101), the message and the line.
fn bad(name: &str, text: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    let out = onejoc()
        .arg("analyze")
        .arg(&path)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{name}: {:?}", out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains(name), "{name}: no file name in {err}");
    for e in expect {
        assert!(err.contains(e), "{name}: expected {e:?} in:\n{err}");
    }
}

#[test]
fn bad_part_files_get_clear_errors() {
    bad(
        "not_toml.toml",
        "vertices = [[0, 0], [1, 0]\n",
        &["not_toml.toml:", "fix the TOML syntax"],
    );
    bad(
        "wrong_type.toml",
        "vertices = [[0, 0], [60, \"a\"], [0, 30]]\n",
        &["wrong_type.toml:1:"],
    );
    bad(
        "missing.toml",
        "name = \"x\"\n",
        &["missing field `vertices`"],
    );
    bad(
        "unknown.toml",
        "vertices = [[0, 0], [60, 0], [0, 30]]\ncentre = [1, 1]\n",
        &["unknown.toml:2:1", "unknown field `centre`"],
    );
    bad(
        "two.toml",
        "vertices = [[0, 0], [60, 0]]\n",
        &["at least 3 vertices"],
    );
    // A saved plan where the part goes: say so.
    bad(
        "a_plan.toml",
        &std::fs::read_to_string("plans/right_triangle.toml").unwrap(),
        &["a_plan.toml:", "this is a plan file", "--plan FILE"],
    );
    bad(
        "three_numbers.toml",
        "vertices = [[0, 0], [60, 0, 5], [0, 30]]\n",
        &["vertex 1 has 3 numbers", "[x, y]"],
    );
    bad(
        "nan.toml",
        "vertices = [\n  [0, 0],\n  [60, nan],\n  [0, 30],\n]\n",
        &["nan.toml:3:3", "not a finite number"],
    );
    bad(
        "huge.toml",
        "vertices = [[0, 0], [6e10, 0], [0, 30]]\n",
        &["beyond the limit of 1e9"],
    );
    bad(
        "repeat.toml",
        "vertices = [\n  [0, 0],\n  [60, 0],\n  [60, 0],\n  [0, 30],\n]\n",
        &["repeat.toml:4:3", "vertex 2 repeats vertex 1"],
    );
    bad(
        "closed.toml",
        "vertices = [[0, 0], [60, 0], [0, 30], [0, 0]]\n",
        &["do not repeat the first vertex"],
    );
    bad(
        "collinear.toml",
        "vertices = [[0, 0], [1, 1], [2, 2], [5, 5]]\n",
        &["collinear"],
    );
    bad(
        "thin.toml",
        "vertices = [[0, 0], [100, 0], [50, 1e-8]]\n",
        &["no area"],
    );
    bad(
        "bowtie.toml",
        "vertices = [\n  [0, 0],\n  [10, 10],\n  [10, 0],\n  [0, 10],\n]\n",
        &["intersects itself", "bowtie.toml:2:"],
    );
    bad(
        "outside.toml",
        "vertices = [[0, 0], [60, 0], [0, 30]]\ncenter = [50, 20]\n",
        &["outside.toml:2:10", "not strictly inside", "move `center`"],
    );
    bad(
        "on_edge.toml",
        "vertices = [[0, 0], [60, 0], [0, 30]]\ncenter = [30, 0]\n",
        &["not strictly inside"],
    );
    bad("empty.toml", "", &["missing field `vertices`"]);
    bad("binary.toml", "\u{0}\u{1}\u{2}garbage", &["binary.toml"]);
}

#[test]
fn missing_file_is_an_error_not_a_panic() {
    let out = onejoc()
        .args(["analyze", "does/not/exist.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the part file"));
}

#[test]
fn plan_json_for_the_triangle() {
    let out = onejoc()
        .args(["plan", "--json", "parts/right_triangle.toml"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["orientable"], true);
    assert_eq!(v["push_range_deg"], serde_json::json!([-180.0, 180.0]));
    assert_eq!(v["min_range_deg"], 5.0);
    let st = v["stages"].as_array().unwrap();
    assert_eq!(st.len(), 2);
    assert_eq!(st[0]["before_deg"].as_array().unwrap().len(), 3);
    assert!(st[0]["tilt"] == "cw" || st[0]["tilt"] == "ccw");
    assert!(v["final_deg"].is_number());
    assert!(v["final_tilt"] == "cw" || v["final_tilt"] == "ccw");
}

#[test]
fn not_orientable_is_an_answer() {
    let out = onejoc()
        .args(["plan", "--json", "--preset", "half", "parts/half_turn.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["orientable"], false);
    // The full range's plan pushes near 180°, which the default machine's
    // fence cannot release (issue 21); the sliver left at minimum range 0
    // in (-90°, 90°) is what remains.
    let reason = v["reason"].as_str().unwrap();
    assert!(
        reason.contains("no plan with pushes in (-90°, 90°) and 5° minimum range")
            && reason.contains("1-stage plan exists in (-90°, 90°) with minimum range 0°"),
        "{reason}"
    );
    let free = onejoc()
        .args([
            "plan",
            "--preset",
            "half",
            "--ignore-reach",
            "parts/half_turn.toml",
        ])
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&free.stdout).contains("1-stage plan exists with the full range")
    );
    let out = onejoc()
        .args(["plan", "--push-range=-90,90", "parts/half_turn.toml"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("not orientable"));
}

#[test]
fn bad_plan_options_are_errors() {
    for args in [
        vec!["--push-range=90,-90"],
        vec!["--min-range", "-1"],
        vec!["--tilt-cap", "95"],
        vec!["--planner", "backchain"],
    ] {
        let out = onejoc()
            .arg("plan")
            .args(&args)
            .arg("parts/right_triangle.toml")
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).starts_with("error:"));
    }
    let out = onejoc()
        .args(["plan", "--push-range=1", "parts/right_triangle.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn backchain_planner_from_the_cli() {
    let out = onejoc()
        .args([
            "plan",
            "--json",
            "--planner",
            "backchain",
            "--min-range",
            "0",
            "--ignore-reach",
            "parts/octagon.toml",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["planner"], "backchain");
    let bfs = onejoc()
        .args([
            "plan",
            "--json",
            "--min-range",
            "0",
            "--planner",
            "bfs",
            "--ignore-reach",
            "parts/octagon.toml",
        ])
        .output()
        .unwrap();
    let w: Value = serde_json::from_slice(&bfs.stdout).unwrap();
    assert_eq!(
        v["stages"].as_array().unwrap().len(),
        w["stages"].as_array().unwrap().len()
    );
}

#[test]
fn every_part_has_a_valid_saved_plan() {
    for p in part_files() {
        let plan = Path::new("plans").join(p.file_name().unwrap());
        assert!(plan.exists(), "no plan for {}", p.display());
        let out = onejoc().arg("check").arg(&plan).output().unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            plan.display(),
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(String::from_utf8_lossy(&out.stdout).starts_with("valid"));
    }
}

#[test]
fn save_then_check_then_change_the_part() {
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("tri.toml");
    std::fs::write(&part, "vertices = [[0, 0], [60, 0], [0, 30]]\n").unwrap();
    let plan = dir.path().join("plans").join("tri.toml");
    std::fs::create_dir_all(plan.parent().unwrap()).unwrap();
    let out = onejoc()
        .arg("plan")
        .arg(&part)
        .arg("--out")
        .arg(&plan)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = std::fs::read_to_string(&plan).unwrap();
    assert!(text.contains("part = \"../tri.toml\""), "{text}");
    // Still valid.
    let out = onejoc().arg("check").arg(&plan).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    // A comment changes the bytes, not the geometry: valid, but changed.
    std::fs::write(&part, "# edited\nvertices = [[0, 0], [60, 0], [0, 30]]\n").unwrap();
    let out = onejoc()
        .args(["check", "--json"])
        .arg(&plan)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "valid");
    assert_eq!(v["part_changed"], true);
    // A different shape: the plan no longer orients it.
    std::fs::write(&part, "vertices = [[0, 0], [60, 0], [10, 40]]\n").unwrap();
    let out = onejoc().args(["check"]).arg(&plan).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.starts_with("no longer orients"), "{s}");
    assert!(s.contains("part file changed"), "{s}");
    // A broken plan file is an error with its line.
    std::fs::write(&plan, "part = \"../tri.toml\"\nstages = 3\n").unwrap();
    let out = onejoc().arg("check").arg(&plan).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn the_bundled_part_is_the_papers_right_triangle() {
    // Parsed from the bundled text, not the fallback built in code.
    let p = onejoc::part::parse_part("x", onejoc::DEFAULT_PART_TOML, "x").unwrap();
    assert_eq!(p, onejoc::default_part());
    assert_eq!(p.name, "right triangle");
    // Legs 60 and 30, the center of friction at the centroid (20, 10).
    let v: Vec<[f64; 2]> = p.outline.iter().map(|q| [q.x, q.y]).collect();
    assert_eq!(v, vec![[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]]);
    assert_eq!([p.center.x, p.center.y], [20.0, 10.0]);
}

#[test]
fn render_prints_plain_frames() {
    let stdout = stdout_of(
        onejoc()
            .args([
                "render",
                "parts/right_triangle.toml",
                "--step",
                "3",
                "--size",
                "100x30",
            ])
            .output()
            .unwrap(),
    );
    let s = String::from_utf8(stdout).unwrap();
    assert_eq!(s.lines().count(), 30);
    assert!(s.lines().all(|l| l.chars().count() <= 100));
    assert!(!s.contains('\u{1b}'), "no escape codes");
    // The current step, marked as a push the stop cannot hold at 20 mm/s.
    assert!(s.contains("▶! 3 stage 1: push"), "{s}");
    assert!(s.contains("fence +70.5°"));
    // Too small is a message, not a panic.
    let out = onejoc()
        .args(["render", "parts/right_triangle.toml", "--size", "20x5"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("terminal too small"));
    // A saved plan in debugger mode, its part taken from the plan.
    let stdout = stdout_of(
        onejoc()
            .args(["render", "--plan", "plans/octagon.toml", "--step", "2"])
            .output()
            .unwrap(),
    );
    assert!(String::from_utf8_lossy(&stdout).contains("saved plan"));
}

#[test]
fn render_rejects_bad_arguments() {
    for args in [
        vec!["render", "parts/right_triangle.toml", "--step", "0"],
        vec!["render", "parts/right_triangle.toml", "--step", "99"],
        vec!["render", "parts/right_triangle.toml", "--phase", "2"],
        vec!["render", "parts/right_triangle.toml", "--push-view", "4"],
        vec!["render", "parts/square.toml", "--push-view"],
    ] {
        let out = onejoc().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).starts_with("error:"));
    }
    for size in ["0x10", "abc", "80x", "5000x10"] {
        let out = onejoc()
            .args(["render", "parts/right_triangle.toml", "--size", size])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{size}");
    }
    // Without a PART it renders the bundled part, as the dashboard opens it.
    let bundled = stdout_of(onejoc().args(["render"]).output().unwrap());
    let named = stdout_of(
        onejoc()
            .args(["render", "parts/right_triangle.toml"])
            .output()
            .unwrap(),
    );
    let text = String::from_utf8_lossy(&bundled);
    assert!(text.contains("│ (bundled)"), "{text}");
    // The same frame but for the file name in the status bar.
    let strip = |b: &[u8]| {
        String::from_utf8_lossy(b)
            .lines()
            .take(38)
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&bundled), strip(&named));
}

#[test]
fn dashboard_without_a_terminal_points_to_render() {
    let out = onejoc().arg("parts/right_triangle.toml").output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("needs a terminal") && err.contains("onejoc render"),
        "{err}"
    );
    let out = onejoc().output().unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn simulate_reports_and_replays() {
    let stdout = stdout_of(
        onejoc()
            .args([
                "simulate",
                "parts/right_triangle.toml",
                "--trials",
                "500",
                "--seed",
                "3",
                "--belt-speed",
                "4",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    let v: Value = serde_json::from_slice(&stdout).unwrap();
    assert_eq!(v["trials"], 500);
    assert_eq!(v["successes"], 500);
    assert_eq!(v["success_rate"], 1.0);
    assert!(v["failures"].as_object().unwrap().is_empty());
    // At the paper's 20 mm/s the triangle's pushes are not stable for every
    // pressure distribution (top belt speed 4.13 mm/s): every trial counts
    // it; with --strict-push every trial fails there; unchecked, nothing is
    // counted.
    let fast = |extra: &[&str]| -> Value {
        let mut a = vec![
            "simulate",
            "parts/right_triangle.toml",
            "--trials",
            "200",
            "--json",
        ];
        a.extend_from_slice(extra);
        serde_json::from_slice(&onejoc().args(&a).output().unwrap().stdout).unwrap()
    };
    let f = fast(&[]);
    assert_eq!(f["successes"], 200);
    assert_eq!(f["unguaranteed"], 200, "{f}");
    let strict = fast(&["--strict-push"]);
    assert_eq!(strict["successes"], 0);
    assert_eq!(
        strict["failures"]["unstable_push"]["count"], 200,
        "{strict}"
    );
    assert_eq!(
        strict["failures"]["unstable_push"]["steps"],
        serde_json::json!([{"step": "stage 1 push", "count": 200}])
    );
    let unchecked = fast(&["--no-push-check"]);
    assert_eq!(unchecked["successes"], 200);
    assert_eq!(unchecked["unguaranteed"], 0);
    // The text says why, and what to change.
    let text = String::from_utf8_lossy(&stdout_of(
        onejoc()
            .args(["simulate", "parts/right_triangle.toml", "--trials", "50"])
            .output()
            .unwrap(),
    ))
    .into_owned();
    assert!(
        text.contains("not guaranteed for every pressure distribution in 50 of 50 trials (top belt speed 4.13 mm/s); run --model physics, or slow the belt to 4.13 mm/s"),
        "{text}"
    );
    let text = String::from_utf8_lossy(&stdout_of(
        onejoc()
            .args([
                "simulate",
                "parts/right_triangle.toml",
                "--trials",
                "50",
                "--strict-push",
            ])
            .output()
            .unwrap(),
    ))
    .into_owned();
    assert!(text.contains("0 of 50 trials succeeded"), "{text}");
    assert!(text.contains("failure unstable_push: 50"), "{text}");
    assert!(
        text.contains("slow the belt below the top belt speed"),
        "{text}"
    );
    let noisy = onejoc()
        .args([
            "simulate",
            "--plan",
            "plans/octagon.toml",
            "--trials",
            "500",
            "--push-noise-deg",
            "5",
            "--no-push-check",
            "--json",
        ])
        .output()
        .unwrap();
    let w: Value = serde_json::from_slice(&noisy.stdout).unwrap();
    assert!(w["successes"].as_u64().unwrap() < 500);
    let (mode, c) = w["failures"].as_object().unwrap().iter().next().unwrap();
    let seed = c["example_seed"].as_u64().unwrap().to_string();
    let replay = onejoc()
        .args([
            "simulate",
            "--plan",
            "plans/octagon.toml",
            "--push-noise-deg",
            "5",
            "--no-push-check",
            "--replay",
            &seed,
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&replay.stdout);
    assert!(text.contains(&format!("failed: {mode}")), "{text}");
    let bad = onejoc()
        .args([
            "simulate",
            "parts/right_triangle.toml",
            "--push-noise-deg=-1",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    let none = onejoc()
        .args(["simulate", "--preset", "half", "parts/half_turn.toml"])
        .output()
        .unwrap();
    assert_eq!(none.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&none.stderr).contains("nothing to simulate"));
}

#[test]
fn a_saved_plan_runs_on_its_machine_but_for_the_machine_flags_given() {
    // The saved triangle plan's machine runs the belt at 20 mm/s, where
    // its pushes are not stable; --belt-speed 4 runs the same plan slower.
    // Run `args` then `extra`; it must succeed.
    let ok = |args: &[&str], extra: &[&str]| -> Vec<u8> {
        stdout_of(onejoc().args(args).args(extra).output().unwrap())
    };
    let sim = |extra: &[&str]| -> Value {
        let a = [
            "simulate",
            "--plan",
            "plans/right_triangle.toml",
            "--trials",
            "100",
            "--json",
        ];
        serde_json::from_slice(&ok(&a, extra)).unwrap()
    };
    assert_eq!(sim(&[])["unguaranteed"], 100);
    assert_eq!(
        sim(&["--strict-push"])["failures"]["unstable_push"]["count"],
        100
    );
    let slow = sim(&["--belt-speed", "4", "--strict-push"]);
    assert_eq!(
        (&slow["successes"], &slow["unguaranteed"]),
        (&100.into(), &0.into())
    );
    // Faster pushes hold the part at 20 mm/s too (k = v / omega).
    assert_eq!(
        sim(&["--push-speed", "200", "--strict-push"])["successes"],
        100
    );
    // A bad value is refused like a bad saved one.
    let out = onejoc()
        .args([
            "simulate",
            "--plan",
            "plans/right_triangle.toml",
            "--belt-speed=-1",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    // render (and the dashboard) show the saved plan on that machine.
    let state = |extra: &[&str]| -> String {
        let a = [
            "render",
            "--plan",
            "plans/right_triangle.toml",
            "--step",
            "3",
            "--size",
            "120x40",
        ];
        String::from_utf8_lossy(&ok(&a, extra)).into_owned()
    };
    assert!(state(&[]).contains("unstable push at 20 mm/s"));
    assert!(state(&["--belt-speed", "4"]).contains("push stable at 4 mm/s"));
}

#[test]
fn plan_writes_a_fence_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let json = dir.path().join("t.json");
    for f in [&csv, &json] {
        stdout_of(
            onejoc()
                .args([
                    "plan",
                    "parts/right_triangle.toml",
                    "--sample-rate",
                    "100",
                    "--trajectory",
                ])
                .arg(f)
                .output()
                .unwrap(),
        );
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,fence_deg,fence_deg_per_s,step"));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let max = rows
        .iter()
        .map(|r| r[1].parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    let min = rows
        .iter()
        .map(|r| r[1].parse::<f64>().unwrap())
        .fold(f64::MAX, f64::min);
    // 100 Hz at 30°/s: within 0.3° of the commanded peak.
    assert!((max - 70.453).abs() < 0.31, "reaches the first push: {max}");
    assert!((min + 45.0).abs() < 1e-6, "tilts to -45° (CW): {min}");
    assert!(rows.iter().any(|r| r[3] == "stage 2: push"));
    assert!(rows.first().unwrap()[1].parse::<f64>().unwrap() == 0.0);
    assert!(
        rows.last().unwrap()[1].parse::<f64>().unwrap().abs() < 1e-9,
        "ends at 0°"
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["sample_rate_hz"], 100.0);
    assert_eq!(v["samples"].as_array().unwrap().len(), rows.len());
    // The plan output carries the cycle time.
    let out = onejoc()
        .args(["plan", "--json", "parts/right_triangle.toml"])
        .output()
        .unwrap();
    let p: Value = serde_json::from_slice(&out.stdout).unwrap();
    let total = p["cycle"]["total_s"].as_f64().unwrap();
    let sum: f64 = p["cycle"]["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["seconds"].as_f64().unwrap())
        .sum();
    assert!((total - sum).abs() < 1e-6);
    assert!((p["cycle"]["parts_per_minute"].as_f64().unwrap() - 60.0 / total).abs() < 1e-6);
    // The trajectory is the same program: it ends at the cycle time.
    let last: f64 = rows.last().unwrap()[0].parse().unwrap();
    assert!((last - total).abs() < 1e-3, "{last} vs {total}");
}

#[test]
fn center_uncertainty_in_part_files() {
    let out = onejoc()
        .args(["plan", "--json", "parts/triangle_uncertain.toml"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["center_tolerance"].as_f64().unwrap() >= 2.0,
        "{}",
        v["center_tolerance"]
    );
    assert!(
        v["notes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n.as_str().unwrap().contains("within 2"))
    );
    // The flag overrides the file.
    let out = onejoc()
        .args([
            "plan",
            "--json",
            "--center-radius",
            "0",
            "parts/triangle_uncertain.toml",
        ])
        .output()
        .unwrap();
    let w: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        w["notes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|n| !n.as_str().unwrap().contains("planned for every center"))
    );
    bad(
        "neg.toml",
        "vertices = [[0, 0], [60, 0], [0, 30]]\ncenter_uncertainty = -1\n",
        &["neg.toml:2:22", "center_uncertainty"],
    );
    let out = onejoc()
        .args(["plan", "--center-radius=-1", "parts/right_triangle.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn plan_reports_stable_pushes_and_the_top_belt_speed() {
    let json = |extra: &[&str]| -> Value {
        let mut a = vec!["plan", "parts/right_triangle.toml", "--json"];
        a.extend_from_slice(extra);
        let out = onejoc().args(&a).output().unwrap();
        assert!(out.status.success());
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = json(&[]);
    let st = &v["stable_push"];
    assert_eq!(st["belt_speed"], 20.0);
    assert_eq!(st["stable"], false);
    let top = st["top_belt_speed"].as_f64().unwrap();
    assert!(top > 1.0 && top < 20.0, "{top}");
    // The two stages, then the final tilt (its return).
    let stages = st["stages"].as_array().unwrap();
    assert_eq!(stages.len(), 3);
    assert_eq!(stages[2]["final_tilt"], true);
    assert!(stages[..2].iter().all(|s| s.get("final_tilt").is_none()));
    // Each unstable orientation is a warning on its stage.
    let w = v["stages"][0]["warnings"].as_array().unwrap();
    assert!(
        w.iter()
            .any(|w| w.as_str().unwrap().contains("leaves V_stable")),
        "{w:?}"
    );
    // Below the top speed every push is stable and there is no such warning.
    let slow = json(&["--belt-speed", &format!("{}", 0.99 * top)]);
    assert_eq!(slow["stable_push"]["stable"], true);
    for s in slow["stages"].as_array().unwrap() {
        assert!(!s["warnings"].to_string().contains("V_stable"));
    }
    assert!(slow["stable_push"]["shortest_fence"].as_f64().unwrap() > 0.0);
    // The text report says it too.
    let text = onejoc()
        .args(["plan", "parts/right_triangle.toml"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("plan top belt speed: "), "{text}");
    // check does the same for a saved plan, on the machine saved with it,
    // as a warning: the plan is still valid.
    let out = onejoc()
        .args(["check", "plans/right_triangle.toml", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let c: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(c["stable_push"]["stable"], false);
    assert_eq!(c["stable_push"]["top_belt_speed"].as_f64().unwrap(), top);
}

#[test]
fn on_a_short_fence_plan_reports_the_slowest_stable_belt_speed_too() {
    // The L bracket on a 172 mm fence rolling on a 17 mm pivot: with the
    // belt stopped the fence turns the part about a point under it, so
    // its pushes are stable only between two belt speeds.
    let plan = |belt: f64| -> Value {
        let out = onejoc()
            .args([
                "plan",
                "parts/l_bracket.toml",
                "--json",
                "--fence-length",
                "172",
            ])
            .args(["--rolling-pivot", "17", "--belt-speed", &belt.to_string()])
            .output()
            .unwrap();
        assert!(out.status.success());
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = plan(2.0);
    let st = &v["stable_push"];
    assert_eq!(st["stable"], true);
    let least = st["least_belt_speed"].as_f64().unwrap();
    let top = st["top_belt_speed"].as_f64().unwrap();
    assert!(0.0 < least && least < 2.0 && 2.0 < top, "{least} {top}");
    for s in st["stages"].as_array().unwrap() {
        assert!(s["least_belt_speed"].as_f64().unwrap() <= least + 1e-9);
        // (`null`: unlimited, as the final tilt's return is.)
        assert!(s["top_belt_speed"].as_f64().unwrap_or(f64::INFINITY) >= top - 1e-9);
    }
    // Inside the band every push is stable, on either side of it not.
    assert_eq!(plan(least * 1.01)["stable_push"]["stable"], true);
    assert_eq!(plan(top * 0.99)["stable_push"]["stable"], true);
    let slow = plan(least * 0.9);
    assert_eq!(slow["stable_push"]["stable"], false);
    // The same band at any speed inside it; below it the warnings say
    // where the stable speeds are.
    assert!(
        (plan(top * 0.9)["stable_push"]["least_belt_speed"]
            .as_f64()
            .unwrap()
            - least)
            .abs()
            < 1e-4
    );
    let w = slow["stages"][0]["warnings"].to_string();
    assert!(w.contains("stable from "), "{w}");
    let text = onejoc()
        .args(["plan", "parts/l_bracket.toml", "--fence-length", "172"])
        .args(["--rolling-pivot", "17", "--belt-speed", "2"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    let line = format!("plan top belt speed: {top:.2} mm/s (slowest {least:.2})");
    assert!(text.contains(&line), "{text}");
}

#[test]
fn the_top_belt_speed_scales_with_the_push_speed_down_to_the_slowest_fence() {
    // The stable-push analysis works in k = v / omega: the top belt speed
    // is proportional to the push speed, and the slowest fence a machine
    // may have (0.01 °/s) keeps a small top speed rather than rounding to
    // none. Slower ones are refused (issue 16: 1e-9 °/s once made an
    // export allocate petabytes).
    let top = |push: &str| -> (f64, String) {
        // On orientations alone: at 0.01 °/s the returning fence cannot
        // leave the part on a 20 mm/s belt.
        let a = [
            "plan",
            "parts/right_triangle.toml",
            "--ignore-reach",
            "--push-speed",
            push,
        ];
        let out = onejoc().args(a).arg("--json").output().unwrap();
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let text = onejoc().args(a).output().unwrap().stdout;
        let line = String::from_utf8_lossy(&text)
            .lines()
            .find(|l| l.contains("plan top belt speed"))
            .unwrap()
            .to_string();
        (v["stable_push"]["top_belt_speed"].as_f64().unwrap(), line)
    };
    let (t30, _) = top("30");
    let (slow, line) = top("0.01");
    assert!(
        slow > 0.0 && (slow / t30 - 0.01 / 30.0).abs() < 1e-5 * 0.01 / 30.0,
        "{slow} {t30}"
    );
    assert!(line.contains("1.38e-3 mm/s"), "{line}");
    for bad in ["1e-9", "0", "-1", "nan", "1e9"] {
        let out = onejoc()
            .args([
                "plan",
                "parts/right_triangle.toml",
                &format!("--push-speed={bad}"),
            ])
            .args(["--trajectory", "/tmp/onejoc-never.csv", "--force"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{bad}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(
            e.contains("the push speed must be from 0.01 to 3600 °/s"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn render_shows_the_stable_push_view() {
    let out = onejoc()
        .args([
            "render",
            "parts/right_triangle.toml",
            "--step",
            "3",
            "--push-view",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("stable push 1: +70.5° from 63.4° [1/3 o]"),
        "{text}"
    );
    let two = onejoc()
        .args([
            "render",
            "parts/right_triangle.toml",
            "--step",
            "3",
            "--push-view",
            "2",
        ])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&two.stdout).contains("from 180.0° [2/3 o]"));
    let bad = onejoc()
        .args(["render", "parts/right_triangle.toml", "--push-view", "0"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("from 1"));
}

/// Issue 14's smaller defects: an error report into a closed pipe is not a
/// panic (exit 101); a file that cannot be read has no `:0:0:`; a part
/// file given to `check` says what it is; writes do not replace files
/// without --force.
#[test]
fn error_reports_and_writes_behave() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "vertices = [[0, 0], [60, 0]]\n").unwrap();
    // stderr closed before the report is written: 5 runs, never 101.
    for _ in 0..5 {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_onejoc"))
            .arg("analyze")
            .arg(&bad)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .and_then(|mut c| {
                drop(c.stderr.take());
                c.wait()
            })
            .unwrap();
        assert_eq!(out.code(), Some(1));
    }
    // A missing file: its name and why, no position.
    let out = onejoc().args(["analyze", "nope.toml"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(!err.contains(":0:0"), "{err}");
    assert!(
        err.contains("nope.toml") && err.contains("cannot read the part file"),
        "{err}"
    );
    // check on a part file.
    let out = onejoc()
        .args(["check", "parts/octagon.toml"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(err.contains("this is a part file"), "{err}");
    // Writes: refused over an existing file without --force, which stays.
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "keep me").unwrap();
    let out = onejoc()
        .args(["plan", "parts/right_triangle.toml", "--out"])
        .arg(&plan)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&plan).unwrap(), "keep me");
    stdout_of(
        onejoc()
            .args(["plan", "parts/right_triangle.toml", "--force", "--out"])
            .arg(&plan)
            .output()
            .unwrap(),
    );
    assert!(
        std::fs::read_to_string(&plan)
            .unwrap()
            .contains("[[stages]]")
    );
    let imp = dir.path().join("i.toml");
    std::fs::write(&imp, "keep me").unwrap();
    let out = onejoc()
        .args(["import", "parts/bracket.svg", "-o"])
        .arg(&imp)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&imp).unwrap(), "keep me");
    let pics = dir.path().join("pics");
    for (force, code) in [(false, 0), (false, 1), (true, 0)] {
        let mut c = onejoc();
        c.args(["export", "parts/square.toml", "--out"]).arg(&pics);
        if force {
            c.arg("--force");
        }
        assert_eq!(
            c.output().unwrap().status.code(),
            Some(code),
            "force {force}"
        );
    }
}

#[test]
fn simulate_runs_the_physics_and_refuses_what_it_cannot_mean() {
    let json = |extra: &[&str]| -> Value {
        let mut a = vec![
            "simulate",
            "--plan",
            "plans/octagon.toml",
            "--model",
            "physics",
            "--trials",
            "12",
            "--json",
        ];
        a.extend_from_slice(extra);
        serde_json::from_slice(&stdout_of(onejoc().args(&a).output().unwrap())).unwrap()
    };
    let v = json(&["--fence-friction", "0.3"]);
    assert_eq!(v["model"]["model"], "physics");
    assert_eq!(v["model"]["fence_friction"], 0.3);
    assert_eq!(v["model"]["pressure"], "uniform");
    assert_eq!(v["trials"], 12);
    // The 8-gon fails some tilts on a fence with this much friction; each
    // mode has a seed that replays it with its events.
    let fails = v["failures"].as_object().unwrap();
    assert!(!fails.is_empty(), "{v}");
    let (mode, c) = fails.iter().next().unwrap();
    let seed = c["example_seed"].as_u64().unwrap().to_string();
    let replay = stdout_of(
        onejoc()
            .args([
                "simulate",
                "--plan",
                "plans/octagon.toml",
                "--model",
                "physics",
                "--fence-friction",
                "0.3",
                "--replay",
                &seed,
            ])
            .output()
            .unwrap(),
    );
    let text = String::from_utf8_lossy(&replay);
    assert!(text.contains(&format!("failed: {mode}")), "{text}");
    assert!(text.contains("edge flush at"), "{text}");
    // Frictionless, it orients every start.
    assert_eq!(json(&["--fence-friction", "0"])["successes"], 12);
    // Settings that mean nothing here are refused, with the flag named.
    for (args, says) in [
        (
            vec![
                "simulate",
                "--plan",
                "plans/octagon.toml",
                "--fence-friction",
                "0.2",
            ],
            "--fence-friction is a physics setting: add --model physics",
        ),
        (
            vec![
                "simulate",
                "--plan",
                "plans/octagon.toml",
                "--model",
                "physics",
                "--strict-push",
            ],
            "--strict-push is for the kinematic model",
        ),
        (
            vec![
                "simulate",
                "--plan",
                "plans/octagon.toml",
                "--model",
                "physics",
                "--fence-friction=-0.1",
            ],
            "--fence-friction must be a friction coefficient from 0 to 2",
        ),
        (
            vec![
                "simulate",
                "--plan",
                "plans/octagon.toml",
                "--model",
                "physics",
                "--belt-friction",
                "0",
            ],
            "--belt-friction must be above 0",
        ),
        (
            vec![
                "simulate",
                "--plan",
                "plans/octagon.toml",
                "--model",
                "physics",
                "--time-step",
                "nan",
            ],
            "--time-step must be from 0.01 to 10",
        ),
        (
            vec!["experiment", "--fence-friction", "3"],
            "--fence-friction must be a friction coefficient from 0 to 2",
        ),
    ] {
        let out = onejoc().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn the_experiment_prints_the_papers_table() {
    let out = stdout_of(
        onejoc()
            .args(["experiment", "--trials", "3", "--fence-friction", "0,0.3"])
            .output()
            .unwrap(),
    );
    let text = String::from_utf8_lossy(&out);
    // Both parts, both coefficients, beside the paper's numbers.
    for row in [
        "right triangle     0.00",
        "right triangle     0.30",
        "8-gon              0.00",
        "8-gon              0.30",
    ] {
        assert!(text.contains(row), "{row}:\n{text}");
    }
    assert!(text.contains("20/20") && text.contains("16/20"), "{text}");
    assert!(text.contains("the paper's prototype"), "{text}");
    let v: Value = serde_json::from_slice(&stdout_of(
        onejoc()
            .args([
                "experiment",
                "--trials",
                "2",
                "--fence-friction",
                "0.1",
                "--json",
            ])
            .output()
            .unwrap(),
    ))
    .unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2);
    assert_eq!(cells[0]["report"]["trials"], 2);
    assert_eq!(v["plans"][0]["paper"], serde_json::json!([20, 20]));
}

/// Issue 16's cases: each one failed before (an abort, a NaN accepted, a
/// negative fence taken).
#[test]
fn hostile_flags_and_plan_values_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    // Two flags once aborted with a petabyte allocation.
    for flags in [
        vec!["--push-speed", "1e-9"],
        vec!["--belt-speed", "1e-300"],
        vec!["--belt-speed", "1e300"],
        vec!["--fence-length=-50"],
    ] {
        let out = onejoc()
            .args(["plan", "parts/right_triangle.toml"])
            .args(&flags)
            .arg("--trajectory")
            .arg(dir.path().join("t.csv"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{flags:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains("must be from"), "{flags:?}: {e}");
        assert!(!dir.path().join("t.csv").exists());
    }
    // A fence shorter than the part: no part can arrive on it.
    let out = onejoc()
        .args([
            "simulate",
            "parts/right_triangle.toml",
            "--fence-length",
            "50",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("the fence must be longer than the part is wide (82.5 mm")
    );
    // A saved plan with push_deg = nan, or a negative fence: every
    // command that reads it says where and what (it was simulated, drawn
    // and exported as "push NaN°").
    let text = std::fs::read_to_string("plans/right_triangle.toml").unwrap();
    let abs = std::fs::canonicalize("parts/right_triangle.toml").unwrap();
    let text = text.replace(
        "part = \"../parts/right_triangle.toml\"",
        &format!("part = {:?}", abs.display().to_string()),
    );
    let nan = text.replacen("push_deg = 70.453070557", "push_deg = nan", 1);
    let neg = text.replace("fence_length = 0.0", "fence_length = -50.0");
    for (bad, line, says) in [
        (&nan, "push_deg = nan", "push_deg = NaN: a push is"),
        (
            &neg,
            "fence_length = -50.0",
            "fence_length = -50: the fence length",
        ),
    ] {
        assert_ne!(bad, &text);
        let p = dir.path().join("p.toml");
        std::fs::write(&p, bad).unwrap();
        let line_no = bad.lines().position(|l| l == line).unwrap() + 1;
        let out_dir = dir.path().join("export");
        for cmd in [
            vec!["check"],
            vec!["simulate", "--trials", "10", "--plan"],
            vec!["render", "--plan"],
        ] {
            let out = onejoc().args(&cmd).arg(&p).output().unwrap();
            assert_eq!(out.status.code(), Some(1), "{cmd:?}");
            let e = String::from_utf8_lossy(&out.stderr);
            assert!(e.contains(says), "{cmd:?}: {e}");
            assert!(e.contains(&format!("p.toml:{line_no}:")), "{cmd:?}: {e}");
        }
        let out = onejoc()
            .args(["export", "--plan"])
            .arg(&p)
            .arg("--out")
            .arg(&out_dir)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        assert!(!out_dir.exists());
    }
}

#[test]
fn a_part_round_within_its_tolerance_has_nothing_to_orient() {
    // A washer exported with 6 decimals: 10,000 facets whose dips are
    // rounding noise, a micrometre deep.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("washer.toml");
    let v: Vec<String> = (0..10_000)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 10_000.0;
            format!("[{:.6}, {:.6}]", 25.0 * a.cos(), 25.0 * a.sin())
        })
        .collect();
    let text = format!("vertices = [{}]\n", v.join(", "));
    std::fs::write(&p, &text).unwrap();
    let out = text_of(onejoc().arg("analyze").arg(&p));
    assert!(
        out.contains("round within 0.01 mm: nothing to orient"),
        "{out}"
    );
    let json: Value =
        serde_json::from_str(&text_of(onejoc().args(["analyze", "--json"]).arg(&p))).unwrap();
    assert_eq!(json["round"], true);
    assert_eq!(json["classes"], 1);
    let plan: Value =
        serde_json::from_str(&text_of(onejoc().args(["plan", "--json"]).arg(&p))).unwrap();
    assert_eq!(plan["orientable"], true);
    assert_eq!(plan["stages"].as_array().unwrap().len(), 0);
    assert!(
        plan["notes"][0]
            .as_str()
            .unwrap()
            .contains("round within its tolerance")
    );
    // Exact, its 2,500 orientations are more than the planners take: a
    // search limit with the fix, not half a minute and a gigabyte.
    let out = onejoc()
        .args(["plan", "--part-tolerance", "0"])
        .arg(&p)
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.contains("search limit reached: 2500 stable orientations to tell apart"),
        "{s}"
    );
    // A tolerance in the file is used, and a bad one is an error at its line.
    std::fs::write(&p, format!("tolerance = 0.000001\n{text}")).unwrap();
    let out = text_of(onejoc().arg("analyze").arg(&p));
    assert!(out.contains("tolerance 0.000001 mm:"), "{out}");
    std::fs::write(&p, format!("tolerance = -1\n{text}")).unwrap();
    let out = onejoc().arg("analyze").arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`tolerance` must be a length from 0 to") && err.contains(":1:"),
        "{err}"
    );
}

fn text_of(c: &mut Command) -> String {
    String::from_utf8(stdout_of(c.output().unwrap())).unwrap()
}

#[test]
fn design_reports_the_front_and_refuses_bad_values() {
    // The front, as text and JSON: every design on it feeds the part at a
    // belt its plan is stable at.
    let out = onejoc()
        .args([
            "design",
            "parts/right_triangle.toml",
            "--fences",
            "3",
            "--pivot",
            "fixed",
            "--tilt-caps",
            "60",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("on the front") && text.contains("parts/min"),
        "{text}"
    );
    let out = onejoc()
        .args([
            "design",
            "parts/right_triangle.toml",
            "--fences",
            "3",
            "--pivot",
            "fixed",
            "--tilt-caps",
            "30,60",
            "--margin",
            "10",
            "--json",
        ])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    // 3 fences, 2 push speeds, 2 tilt caps.
    assert_eq!(v["evaluated"], 12);
    let front = v["front"].as_array().unwrap();
    assert!(!front.is_empty());
    for d in front {
        let cap = d["params"]["tilt_cap_deg"].as_f64().unwrap();
        assert!(cap == 30.0 || cap == 60.0, "{cap}");
        // 10% below the top speed.
        let (belt, top) = (
            d["machine"]["belt_speed"].as_f64().unwrap(),
            d["top_belt_speed"].as_f64().unwrap(),
        );
        assert!((belt - 0.9 * top).abs() < 1e-9 * top, "{belt} {top}");
        assert!(d["machine"]["belt_speed"].as_f64().unwrap() > 0.0);
        assert!(d["parts_per_minute"].as_f64().unwrap() > 0.0);
        // Verified in 1000 kinematic trials with the strict push check.
        assert_eq!(d["parts"][0]["trials"], serde_json::json!([1000, 1000]));
    }
    // Bad values: a clear message and a plain failure, never a panic.
    for bad in [
        &["--fence-max", "-1"][..],
        &["--fence-max", "10"][..],
        &["--fences", "0"][..],
        &["--push-speed-max", "nan"][..],
        &["--belt-max", "1e400"][..],
        &["--margin", "100"][..],
        &["--margin", "nan"][..],
        &["--tilt-caps", "0"][..],
        &["--tilt-caps", "45,90"][..],
    ] {
        let out = onejoc()
            .args(["design", "parts/right_triangle.toml"])
            .args(bad)
            .output()
            .unwrap();
        assert_ne!(out.status.code(), Some(101), "{bad:?}");
        assert!(!out.status.success(), "{bad:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--"), "{bad:?}: {err}");
    }
    // The chosen design saved as a plan file runs in check, on its own
    // machine: valid, and every push and return stable at its belt.
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("designed.toml");
    let out = onejoc()
        .args([
            "design",
            "parts/right_triangle.toml",
            "--fences",
            "3",
            "--pivot",
            "fixed",
            "--tilt-caps",
            "30,60",
            "--margin",
            "10",
        ])
        .arg("--out")
        .arg(&plan)
        .output()
        .unwrap();
    assert!(out.status.success());
    let out = onejoc()
        .arg("check")
        .arg(&plan)
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let c: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(c["stable_push"]["stable"], true);
    let belt = c["stable_push"]["belt_speed"].as_f64().unwrap();
    assert!(
        front
            .iter()
            .any(|d| d["machine"]["belt_speed"].as_f64() == Some(belt))
    );
    let out = onejoc()
        .args([
            "design",
            "parts/right_triangle.toml",
            "--fences",
            "3",
            "--pivot",
            "fixed",
            "--tilt-caps",
            "60",
            "--pick",
            "9",
        ])
        .arg("--out")
        .arg(&plan)
        .output()
        .unwrap();
    assert!(!out.status.success() && out.status.code() != Some(101));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--pick 9"));
    let out = onejoc()
        .args(["design", "parts/right_triangle.toml", "no/such/part.toml"])
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(101));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/part.toml"));
}

#[test]
fn a_saved_plan_keeps_the_tolerance_it_was_planned_at() {
    // A rectangle whose long side bends 0.004 mm at the center's foot:
    // within the default 0.01 mm one flat side (period 180°), exact two
    // stable edges 0.016° apart (a 4-stage plan at minimum range 0).
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("bump.toml");
    std::fs::write(
        &part,
        "name = \"bump\"\nvertices = [[0, 0], [30, -0.004], [60, 0], [60, 30], [0, 30]]\n",
    )
    .unwrap();
    let plan = dir.path().join("bump_plan.toml");
    let out = onejoc()
        .args(["plan", "--part-tolerance", "0", "--min-range", "0"])
        .arg(&part)
        .arg("--out")
        .arg(&plan)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let saved = onejoc::plan::file::load_plan(&plan).unwrap();
    assert_eq!(saved.part_tolerance, Some(0.0));
    assert_eq!(saved.stages.len(), 4);
    // `check` loads the part at the plan's tolerance: valid.
    let out = onejoc().arg("check").arg(&plan).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    // The command line's tolerance still wins: at 0.01 mm the two edges
    // are one, and the plan no longer fits the part.
    let out = onejoc()
        .arg("check")
        .arg(&plan)
        .args(["--part-tolerance", "0.01"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    // A plan file with a hostile tolerance is refused at its line.
    let text = std::fs::read_to_string(&plan)
        .unwrap()
        .replace("part_tolerance = 0.0", "part_tolerance = -1.0");
    std::fs::write(&plan, text).unwrap();
    let out = onejoc().arg("check").arg(&plan).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("part_tolerance = -1"), "{err}");
}

#[test]
fn plan_analysis_plan_leaves_out_only_the_stable_push_report() {
    let json = |extra: &[&str]| -> Value {
        serde_json::from_str(&text_of(
            onejoc()
                .args(["plan", "parts/octagon.toml", "--json"])
                .args(extra),
        ))
        .unwrap()
    };
    let full = json(&[]);
    let mut light = json(&["--analysis", "plan"]);
    assert!(full.get("stable_push").is_some());
    assert!(light.get("stable_push").is_none());
    // Everything else is the same plan and figures, but for the stages'
    // warnings the report adds (the pushes not stable at the belt).
    let mut full = full;
    full.as_object_mut().unwrap().remove("stable_push");
    let stages = |v: &mut Value| -> Vec<Vec<Value>> {
        v["stages"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .map(|st| {
                st.as_object_mut()
                    .unwrap()
                    .remove("warnings")
                    .and_then(|w| w.as_array().cloned())
                    .unwrap_or_default()
            })
            .collect()
    };
    let (wf, wl) = (stages(&mut full), stages(&mut light));
    assert_eq!(full, light);
    for (f, l) in wf.iter().zip(&wl) {
        assert!(l.iter().all(|w| f.contains(w)), "{l:?} not in {f:?}");
    }
    assert!(
        wf.iter()
            .flatten()
            .any(|w| w.as_str().unwrap().contains("not stable at 20 mm/s"))
    );
}

#[test]
fn design_plans_with_the_planner_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    for planner in ["bfs", "robust"] {
        let plan = dir.path().join(format!("{planner}.toml"));
        let out = onejoc()
            .args([
                "design",
                "parts/right_triangle.toml",
                "--fences",
                "2",
                "--pivot",
                "fixed",
                "--tilt-caps",
                "45",
                "--planner",
                planner,
            ])
            .arg("--out")
            .arg(&plan)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let saved = onejoc::plan::file::load_plan(&plan).unwrap();
        assert_eq!(
            serde_json::to_value(saved.planner).unwrap(),
            Value::from(planner)
        );
    }
}
