//! The debugger tells `check`'s truth: on every saved plan replayed on
//! mutated copies of its part, the dashboard's verdict (stage and reason)
//! is `check`'s; and on the three cases of issue 13, through the binaries,
//! `check`, `render --plan` and the dashboard say the same.

mod common;

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use onejoc::mechanics::PushFunction;
use onejoc::part::{Part, load_part, parse_part};
use onejoc::plan::check::{CheckStatus, check_plan};
use onejoc::plan::file::{PlanFile, load_plan, part_path_of, sha256_hex};
use onejoc::tui::app::{App, Effect, Init};
use onejoc::tui::jobs::{Cancel, Job};
use proptest::prelude::*;

/// Every saved plan with its part file.
fn saved_plans() -> Vec<(PathBuf, PlanFile, PathBuf)> {
    let mut v: Vec<_> = std::fs::read_dir("plans")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let f = load_plan(&p).unwrap();
            let part = part_path_of(&p, &f.part);
            (p, f, part)
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

/// A part file's text for `part` (name, units, vertices, holes, center).
fn part_text(part: &Part, vertices: &[[f64; 2]], center: Option<[f64; 2]>) -> String {
    let pts = |v: &[[f64; 2]]| {
        v.iter()
            .map(|p| format!("[{}, {}]", p[0], p[1]))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = format!(
        "name = {:?}\nunits = {:?}\nvertices = [{}]\n",
        part.name,
        part.units,
        pts(vertices)
    );
    if !part.holes.is_empty() {
        let holes: Vec<String> = part
            .holes
            .iter()
            .map(|h| {
                let v: Vec<[f64; 2]> = h.iter().map(|p| [p.x, p.y]).collect();
                format!("[{}]", pts(&v))
            })
            .collect();
        s.push_str(&format!("holes = [{}]\n", holes.join(", ")));
    }
    if let Some(c) = center {
        s.push_str(&format!("center = [{}, {}]\n", c[0], c[1]));
    }
    s
}

/// The dashboard on `text` debugging `plan`, once its plan is replayed
/// (the stable-push analysis, which does not bear on the verdict, is not
/// waited for).
fn dashboard(plan: &Path, file: &PlanFile, part_path: &Path, part: Part, text: &str) -> App {
    let mut init = Init::new(part, Some(part_path.to_path_buf()), file.options.clone());
    init.part_text = Some(text.to_string());
    init.saved = Some((plan.to_path_buf(), file.clone()));
    let (mut app, fx) = App::new(init).unwrap();
    for e in fx {
        if let Effect::Spawn(job @ Job::Plan(_)) = e {
            let back = job.run(&Cancel::default());
            app.update(back);
        }
    }
    app
}

/// `check`'s status, in process.
fn check_status(file: &PlanFile, part: &Part, text: &str) -> CheckStatus {
    let pf = PushFunction::from_part(part).unwrap();
    check_plan(&pf, file, &part.name, &sha256_hex(text.as_bytes()))
        .0
        .status
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(240))]

    /// 240 mutations spread over the 13 saved plans: a vertex moved by up
    /// to 15% of the part's radius, or the center of friction moved, or
    /// both.
    #[test]
    fn the_dashboard_gives_checks_verdict_on_mutated_parts(
        pick in 0usize..1000,
        vertex in 0usize..1000,
        dx in -0.15f64..0.15,
        dy in -0.15f64..0.15,
        towards in 0usize..1000,
        t in 0.0f64..0.35,
        kind in 0u8..3,
    ) {
        let plans = saved_plans();
        let (plan_path, file, part_path) = &plans[pick % plans.len()];
        let part = load_part(part_path).unwrap();
        let r = part.max_radius();
        let mut verts: Vec<[f64; 2]> = part.outline.iter().map(|p| [p.x, p.y]).collect();
        let n = verts.len();
        if kind != 1 {
            verts[vertex % n][0] += dx * r;
            verts[vertex % n][1] += dy * r;
        }
        let center = (kind != 0).then(|| {
            let v = part.outline[towards % n];
            [
                part.center.x + t * (v.x - part.center.x),
                part.center.y + t * (v.y - part.center.y),
            ]
        });
        let text = part_text(&part, &verts, center);
        // Mutations that make an invalid part are not what this is about.
        let Ok(mutated) = parse_part(&part_path.display().to_string(), &text, "p") else {
            return Ok(());
        };
        if PushFunction::from_part(&mutated).is_err() {
            return Ok(());
        }
        let want = check_status(file, &mutated, &text);
        let app = dashboard(plan_path, file, part_path, mutated, &text);
        let shown = app.shown.as_ref().unwrap();
        prop_assert_eq!(CheckStatus::of(&shown.trace.verdict), want.clone());
        // The timeline marks the break at its step, the status bar names
        // its stage.
        match &want {
            CheckStatus::Valid => prop_assert!(shown.break_step().is_none()),
            CheckStatus::NoLongerOrients { stage, .. } => {
                let i = shown.break_step().unwrap();
                let step = shown.steps[i];
                prop_assert_eq!(step.stage.map_or(0, |k| k + 1), *stage);
            }
        }
    }
}

fn onejoc() -> Command {
    Command::cargo_bin("onejoc").unwrap()
}

/// The three cases of issue 13 through the binaries: `check`'s verdict
/// (exit 3), the frame `render --plan` prints, and the dashboard's state.
#[test]
fn check_render_and_the_dashboard_agree_on_issue_13s_cases() {
    let triangle = Path::new("plans/right_triangle.toml");
    let octagon = Path::new("plans/octagon.toml");
    for (plan, part, stage, reason) in [
        (
            triangle,
            "tests/parts/triangle_moved_vertex.toml",
            "stage 1: ",
            "the tilt of 45° exceeds the tilt limit 41.634° of the edge at 161.565° at the right stop: the part would pivot",
        ),
        (
            triangle,
            "tests/parts/triangle_tall.toml",
            "",
            "the plan now ends at 56.310° (hull edge 1), not at the saved 63.435°",
        ),
        (
            octagon,
            "parts/right_triangle.toml",
            "stage 6: ",
            "after the last stage 3 orientations remain: {63.435°, 180.000°, 270.000°}",
        ),
    ] {
        let line = format!("no longer orients: {stage}{reason}");
        let out = onejoc()
            .arg("check")
            .arg(plan)
            .args(["--part", part])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(3), "{part}");
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(text.lines().next(), Some(line.as_str()), "{text}");
        // Wide enough that the state panel holds the verdict on one line.
        let frame = onejoc()
            .args(["render", part, "--plan"])
            .arg(plan)
            .args(["--size", "400x60"])
            .output()
            .unwrap();
        let frame = String::from_utf8_lossy(&common::stdout_of(frame)).into_owned();
        assert!(frame.contains(&format!("✗ {line}")), "{frame}");
        let bar = if stage.is_empty() {
            "✗ breaks at the end".to_string()
        } else {
            format!("✗ breaks at {}", stage.trim_end_matches(": "))
        };
        assert!(frame.contains(&bar), "{frame}");
        // The dashboard, in process.
        let file = load_plan(plan).unwrap();
        let p = load_part(Path::new(part)).unwrap();
        let text = std::fs::read_to_string(part).unwrap();
        let app = dashboard(plan, &file, Path::new(part), p, &text);
        let status = CheckStatus::of(&app.shown.as_ref().unwrap().trace.verdict);
        assert_eq!(onejoc::out::check::verdict_line(&status), line);
    }
    // The octagon's plan on the triangle says where it was saved for.
    let frame = onejoc()
        .args([
            "render",
            "parts/right_triangle.toml",
            "--plan",
            "plans/octagon.toml",
        ])
        .args(["--size", "400x60"])
        .output()
        .unwrap();
    let frame = String::from_utf8_lossy(&common::stdout_of(frame)).into_owned();
    assert!(
        frame.contains("note: this plan was saved for 8-gon"),
        "{frame}"
    );
}

/// The saved tilt is what the dashboard commands, not a tilt re-derived
/// from the changed part (which would have been 41.6°).
#[test]
fn the_debugger_replays_the_saved_tilt() {
    let frame = onejoc()
        .args([
            "render",
            "tests/parts/triangle_moved_vertex.toml",
            "--plan",
            "plans/right_triangle.toml",
            "--step",
            "2",
        ])
        .output()
        .unwrap();
    let frame = String::from_utf8_lossy(&common::stdout_of(frame)).into_owned();
    assert!(
        frame.contains("2 stage 1: tilt cw 45.0° to the right stop"),
        "{frame}"
    );
    assert!(
        frame.contains("✗ B 161.6° tilt 45.0° > limit 41.6°"),
        "{frame}"
    );
    assert!(!frame.contains("41.6° to the right stop"), "{frame}");
}
