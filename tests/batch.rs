//! `onejoc batch` (issue 18): every row is what `plan` says of that part,
//! a part that fails to load is a row, and the outputs parse.

use assert_cmd::Command;

fn onejoc() -> Command {
    Command::cargo_bin("onejoc").unwrap()
}

const PARTS: [&str; 4] = [
    "parts/right_triangle.toml",
    "parts/goldberg_quad.toml",
    "parts/l_bracket.toml",
    "parts/rectangle.toml",
];

#[test]
fn each_row_is_what_plan_says_of_the_part() {
    let out = onejoc()
        .arg("batch")
        .args(PARTS)
        .args(["--json", "--jobs", "2"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), PARTS.len());
    for (row, part) in rows.iter().zip(PARTS) {
        assert_eq!(row["file"], part, "rows keep the order of the arguments");
        let plan = onejoc().args(["plan", part, "--json"]).output().unwrap();
        let p: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
        assert_eq!(row["orientable"], p["orientable"], "{part}");
        assert_eq!(
            row["stages"].as_u64().unwrap() as usize,
            p["stages"].as_array().unwrap().len(),
            "{part}"
        );
        assert_eq!(
            row["top_belt_speed"], p["stable_push"]["top_belt_speed"],
            "{part}"
        );
        assert_eq!(row["cycle_s"], p["cycle"]["total_s"], "{part}");
        assert_eq!(row["push_tolerance_deg"], p["push_tolerance_deg"], "{part}");
        let narrowest = p["stages"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["range_width_deg"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(
            row["narrowest_range_deg"].as_f64().unwrap(),
            narrowest,
            "{part}"
        );
    }
    let s = &v["summary"];
    assert_eq!(s["parts"], 4);
    assert_eq!(s["orientable"], 4);
    assert_eq!(s["failed"], 0);
}

#[test]
fn a_part_that_does_not_load_is_a_row_and_the_run_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("half_written.toml");
    std::fs::write(&bad, "vertices = [[0, 0], [10, 0]").unwrap();
    let csv = dir.path().join("rows.csv");
    let out = onejoc()
        .args(["batch", PARTS[0]])
        .arg(&bad)
        .args([PARTS[2], "--analysis", "plan", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "a failed part makes the run's status 1"
    );
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.contains("orientable: 2 of 3 parts (0 not orientable, 1 failed to load or plan)"),
        "{summary}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[0].starts_with("name,file,vertices,orientable,stages"));
    assert!(lines[2].starts_with("half_written,"), "{}", lines[2]);
    assert!(lines[2].contains("half_written.toml"), "{}", lines[2]);
    // Without the stable-push report, no belt speed is claimed.
    let belt_col = lines[0]
        .split(',')
        .position(|c| c == "top_belt_speed")
        .unwrap();
    assert_eq!(lines[1].split(',').nth(belt_col), Some(""), "{}", lines[1]);
    // The CSV is not replaced without --force.
    let again = onejoc()
        .args(["batch", PARTS[0], "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), text);
}

#[test]
fn the_table_has_a_row_a_part_and_a_summary() {
    let out = onejoc()
        .args(["batch", PARTS[0], PARTS[3], "--analysis", "plan"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let t = String::from_utf8_lossy(&out.stdout);
    assert!(
        t.lines().nth(1).unwrap().starts_with("right triangle"),
        "{t}"
    );
    assert!(t.lines().nth(2).unwrap().starts_with("rectangle"), "{t}");
    assert!(t.contains("stages: 1 stage: 1, 2 stages: 1"), "{t}");
    let out = onejoc()
        .args(["batch", PARTS[0], "--jobs", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}
