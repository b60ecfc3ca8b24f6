//! Pictures: every shipped part exports well-formed SVG, the drawings carry
//! what they claim, and the README's pictures are what the command writes.

mod common;

use assert_cmd::Command;
use common::stdout_of;

fn parse(svg: &str) -> resvg::usvg::roxmltree::Document<'_> {
    let doc = resvg::usvg::roxmltree::Document::parse(svg).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc
}

#[test]
fn every_part_exports_well_formed_pictures() {
    for path in common::part_files() {
        let part = onejoc::part::load_part(&path).unwrap();
        let pf = onejoc::mechanics::PushFunction::from_part(&part).unwrap();
        let plan = match onejoc::plan::plan_auto(&pf, &onejoc::plan::PlanOptions::default()) {
            onejoc::plan::PlanOutcome::Plan(p) => Some(p),
            _ => None,
        };
        let trace = plan
            .as_ref()
            .map(|p| onejoc::plan::replay::replay_plan(&pf, p));
        let m = onejoc::machine::Machine::default();
        let limiting = trace.as_ref().and_then(|t| {
            let stages = onejoc::stability::PushStage::of_trace(&pf, t);
            onejoc::stability::limiting_push(&part, &pf, &stages, &m, None, (20, 10), None)
        });
        let pics = onejoc::out::export::pictures(
            &part,
            &pf,
            trace.as_ref().map(|t| onejoc::out::export::PlanPictures {
                trace: t,
                limiting: limiting.as_ref(),
                machine: &m,
            }),
        );
        let pushes = plan.as_ref().is_some_and(|p| !p.stages.is_empty());
        assert_eq!(pics.len(), 4 + plan.is_some() as usize + pushes as usize);
        for (name, svg) in &pics {
            let doc = parse(svg);
            let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
            assert!(title.text().unwrap().contains(&part.name), "{name}");
        }
        // The part picture marks every stable edge (one thick line each).
        let doc = parse(&pics[0].1);
        let thick = doc
            .descendants()
            .filter(|n| n.has_tag_name("line") && n.attribute("stroke-width") == Some("4"))
            .count();
        assert_eq!(thick, pf.stable.len(), "{}", path.display());
        // The storyboard has one row per stage plus the initial catch.
        if let Some(p) = &plan {
            let doc = parse(&pics[4].1);
            let rows = doc
                .descendants()
                .filter(|n| n.has_tag_name("line") && n.attribute("stroke-width") == Some("2"))
                .count();
            assert_eq!(rows, p.stages.len() + 1);
        }
    }
}

#[test]
fn readme_pictures_are_current() {
    let dir = tempfile::tempdir().unwrap();
    stdout_of(
        Command::cargo_bin("onejoc")
            .unwrap()
            .args(["export", "parts/right_triangle.toml", "--out"])
            .arg(dir.path())
            .output()
            .unwrap(),
    );
    let readme = std::fs::read_to_string("README.md").unwrap();
    for name in [
        "part.svg",
        "radius.svg",
        "push.svg",
        "diagram.svg",
        "storyboard.svg",
        "stable_push.svg",
    ] {
        let fresh = std::fs::read_to_string(dir.path().join(name)).unwrap();
        let saved = std::fs::read_to_string(format!("assets/triangle/{name}")).unwrap();
        assert_eq!(
            fresh, saved,
            "assets/triangle/{name} is stale: rerun tools/update_frames.sh"
        );
        assert!(
            readme.contains(&format!("assets/triangle/{name}")),
            "README does not show {name}"
        );
    }
    let bad = Command::cargo_bin("onejoc")
        .unwrap()
        .args([
            "export",
            "parts/right_triangle.toml",
            "--format",
            "gif",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    // PNG: rendered from the same SVG, at twice its size.
    let png_dir = dir.path().join("png");
    stdout_of(
        Command::cargo_bin("onejoc")
            .unwrap()
            .args([
                "export",
                "parts/right_triangle.toml",
                "--format",
                "png",
                "--out",
            ])
            .arg(&png_dir)
            .output()
            .unwrap(),
    );
    for name in [
        "part.png",
        "radius.png",
        "push.png",
        "diagram.png",
        "storyboard.png",
    ] {
        let bytes = std::fs::read(png_dir.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        // Width from the IHDR chunk: twice the SVG's 640.
        let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
        assert!(w >= 1280, "{name}: {w}");
    }
}

#[test]
fn the_stable_push_picture_shows_the_limiting_push() {
    let part = onejoc::part::load_part(std::path::Path::new("parts/right_triangle.toml")).unwrap();
    let pf = onejoc::mechanics::PushFunction::from_part(&part).unwrap();
    let onejoc::plan::PlanOutcome::Plan(p) = onejoc::plan::plan_auto(&pf, &Default::default())
    else {
        panic!()
    };
    let m = &p.options.machine;
    let trace = onejoc::plan::replay::replay_plan(&pf, &p);
    let stages = onejoc::stability::PushStage::of_trace(&pf, &trace);
    // The plan's top belt speed from the full analysis.
    let st = onejoc::stability::analyze(&part, &pf, &stages, m);
    let lim = onejoc::stability::limiting_push(
        &part,
        &pf,
        &stages,
        m,
        st.top_belt_speed,
        (136, 68),
        Some(2.0),
    )
    .unwrap();
    // The limiting push is one the machine's speed does not hold.
    assert!(lim.picture.exit.is_some());
    let svg = onejoc::out::export::stable_push_svg(&part, &lim, m);
    let doc = parse(&svg);
    // Its title names the plan's top belt speed.
    let top = format!("top belt speed {:.2} mm/s", st.top_belt_speed.unwrap());
    assert!(svg.contains(&top), "{top}");
    // V_stable cells of both kinds, and dashed segments where the machine's
    // curve leaves it (the triangle's pushes are not stable at 20 mm/s).
    let fills = |c: &str| {
        doc.descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some(c))
            .count()
    };
    assert!(fills("#7cb87f") > 20 && fills("#cfe8cf") > 20);
    assert!(
        doc.descendants()
            .any(|n| n.attribute("stroke-dasharray").is_some())
    );
    // A plan without pushes has no such picture.
    let sq = onejoc::part::load_part(std::path::Path::new("parts/square.toml")).unwrap();
    let spf = onejoc::mechanics::PushFunction::from_part(&sq).unwrap();
    let onejoc::plan::PlanOutcome::Plan(sp) = onejoc::plan::plan_auto(&spf, &Default::default())
    else {
        panic!()
    };
    let strace = onejoc::plan::replay::replay_plan(&spf, &sp);
    let stages = onejoc::stability::PushStage::of_trace(&spf, &strace);
    // No push: only the final tilt, which has no push to picture.
    assert!(stages.len() == 1 && stages[0].final_tilt);
    assert!(
        onejoc::stability::limiting_push(&sq, &spf, &stages, m, None, (20, 10), None).is_none()
    );
}

#[test]
fn export_design_draws_every_feeding_design_the_front_and_the_binding_push() {
    let flags = [
        "parts/right_triangle.toml",
        "--fences",
        "3",
        "--pivot",
        "fixed",
        "--tilt-caps",
        "60",
    ];
    let dir = tempfile::tempdir().unwrap();
    stdout_of(
        Command::cargo_bin("onejoc")
            .unwrap()
            .arg("export")
            .args(flags)
            .args(["--design", "--out"])
            .arg(dir.path())
            .output()
            .unwrap(),
    );
    // The same search as `design` reports it.
    let v: serde_json::Value = serde_json::from_slice(&stdout_of(
        Command::cargo_bin("onejoc")
            .unwrap()
            .arg("design")
            .args(flags)
            .arg("--json")
            .output()
            .unwrap(),
    ))
    .unwrap();
    let feeding = v["feeding"].as_array().unwrap();
    let front = v["front"].as_array().unwrap();
    assert!(!front.is_empty());
    let svg = std::fs::read_to_string(dir.path().join("design_front.svg")).unwrap();
    let doc = parse(&svg);
    let marks = |fill: &str| {
        doc.descendants()
            .filter(|n| {
                (n.has_tag_name("circle") || n.has_tag_name("path"))
                    && n.attribute("fill") == Some(fill)
            })
            .count()
    };
    // One grey mark per feeding design (and two in the legend), one
    // colored per design on the front.
    assert_eq!(marks("#b0b0b0"), feeding.len() + 2);
    assert_eq!(marks(onejoc::out::export::front_color()), front.len());
    // The chosen design, the fastest, in words with its belt.
    let best = front
        .iter()
        .max_by(|a, b| {
            a["parts_per_minute"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["parts_per_minute"].as_f64().unwrap())
        })
        .unwrap();
    let belt = format!(
        "belt {:.2} mm/s",
        best["machine"]["belt_speed"].as_f64().unwrap()
    );
    assert!(svg.contains(&belt), "{belt}");
    // Its binding push pictured: the stage and orientation that limit it.
    let b = &best["limited_by"][1];
    let push = std::fs::read_to_string(dir.path().join("design_push.svg")).unwrap();
    parse(&push);
    let what = format!("stage {}, ", b["stage"].as_u64().unwrap());
    let from = format!("from {:.1}°", b["orientation_deg"].as_f64().unwrap());
    assert!(
        push.contains(&what) && push.contains(&from),
        "{what} {from}"
    );
}

#[test]
fn readme_design_pictures_are_current() {
    let dir = tempfile::tempdir().unwrap();
    stdout_of(
        Command::cargo_bin("onejoc")
            .unwrap()
            .args(["export", "parts/right_triangle.toml", "--design", "--out"])
            .arg(dir.path())
            .output()
            .unwrap(),
    );
    let readme = std::fs::read_to_string("README.md").unwrap();
    for name in ["design_front.svg", "design_push.svg"] {
        let fresh = std::fs::read_to_string(dir.path().join(name)).unwrap();
        let saved = std::fs::read_to_string(format!("assets/design/{name}")).unwrap();
        assert_eq!(
            fresh, saved,
            "assets/design/{name} is stale: rerun tools/update_frames.sh"
        );
        assert!(
            readme.contains(&format!("assets/design/{name}")),
            "README does not show {name}"
        );
    }
}
