//! Importing parts from SVG, and part files with holes.

use assert_cmd::Command;

fn onejoc() -> Command {
    Command::cargo_bin("onejoc").unwrap()
}

#[test]
fn the_shipped_svg_imports_to_its_part_file() {
    let out = onejoc()
        .args(["import", "parts/bracket.svg"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let toml = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        toml,
        std::fs::read_to_string("parts/bracket_svg.toml").unwrap(),
        "regenerate parts/bracket_svg.toml"
    );
    let report = String::from_utf8_lossy(&out.stderr);
    assert!(report.contains("2 holes"), "{report}");
    assert!(report.contains("60.00 x 40.00 mm"), "{report}");
    // What was left out is counted in one line, the open line named.
    assert!(
        report.contains("not imported: 1 × <text> elements (not outlines), 1 × open pieces that close no loop (construction lines, open cuts), e.g. the <line> at line 15"),
        "{report}"
    );
    assert!(
        report.contains("outline: the <path> at line 8 (the only closed outline)"),
        "{report}"
    );
    assert!(
        report
            .contains("assumed: units from the drawing's width=\"80mm\" over its viewBox width 80"),
        "{report}"
    );
    let part = onejoc::part::load_part(std::path::Path::new("parts/bracket_svg.toml")).unwrap();
    assert_eq!(part.holes.len(), 2);
    // The slot (15 x 6) and the round hole move the centroid away from them.
    let solid = onejoc::part::Part::new(
        "solid",
        &part.outline.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        None,
    )
    .unwrap();
    assert!(part.area() < solid.area() - 90.0);
    // Both holes lie below the solid centroid: the center moves up.
    assert!(
        part.center.y > solid.center.y + 0.3,
        "{} vs {}",
        part.center,
        solid.center
    );
}

fn import_text(svg: &str) -> std::process::Output {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.svg");
    std::fs::write(&p, svg).unwrap();
    onejoc().arg("import").arg(&p).output().unwrap()
}

#[test]
fn units_transforms_and_layers() {
    // 10 user units = 1 inch; a 50 x 20 rect scaled by 2 around the origin.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="1in" height="1in" viewBox="0 0 10 10">
        <g transform="scale(2)"><rect x="0" y="0" width="5" height="2"/></g></svg>"#;
    let out = import_text(svg);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = String::from_utf8_lossy(&out.stderr);
    assert!(report.contains("25.40 x 10.16 mm"), "{report}");
    // Layers: only the named group counts.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" viewBox="0 0 100 100">
        <g id="part"><polygon points="0,0 40,0 40,30 0,30"/></g>
        <g id="notes"><polygon points="0,0 90,0 90,90 0,90"/></g></svg>"#;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("l.svg");
    std::fs::write(&p, svg).unwrap();
    let out = onejoc()
        .arg("import")
        .arg(&p)
        .args(["--layer", "part"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("40.00 x 30.00 mm"));
    // Without it the two are separate outlines, neither clearly the part:
    // refused with the list and the fix, nothing on standard output.
    let out = onejoc().arg("import").arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("the drawing holds 2 separate outlines and none is clearly the part"),
        "{err}"
    );
    assert!(
        err.contains("90.00 x 90.00") && err.contains("(in \"notes\")"),
        "{err}"
    );
    assert!(err.contains("pick one with --pick N"), "{err}");
    // --id takes one element, --pick one of the list.
    for args in [&["--id", "part"][..], &["--pick", "2"][..]] {
        let out = onejoc().arg("import").arg(&p).args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("40.00 x 30.00 mm"),
            "{args:?}"
        );
    }
    let out = onejoc()
        .arg("import")
        .arg(&p)
        .args(["--pick", "3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--pick 3: the drawing has 2 outlines"));
    let out = onejoc()
        .arg("import")
        .arg(&p)
        .args(["--layer", "nope"])
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("nothing in the drawing is on layer \"nope\"; it has \"notes\", \"part\""),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn list_shows_the_outlines_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let dest = dir.path().join("x.toml");
    let out = onejoc()
        .args([
            "import",
            "tests/cad/boxes.py/LaserHoldfast.svg",
            "--list",
            "-o",
        ])
        .arg(&dest)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(!dest.exists());
    let table = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<&str> = table.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{table}");
    // The calibration bar (100 x 10) is listed first: it is the largest.
    assert!(rows[0].contains("100.00 x 10.00"), "{table}");
    assert!(rows[1].contains("(in \"p-1\")"), "{table}");
}

#[test]
fn units_are_said_and_can_be_given() {
    // Old OpenSCAD exports: unitless width, coordinates in mm.
    let svg = r#"<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">
<svg xmlns="http://www.w3.org/2000/svg" width="50" height="40" viewBox="0 0 50 40"><rect width="50" height="40"/></svg>"#;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("old.svg");
    std::fs::write(&p, svg).unwrap();
    let run = |args: &[&str]| {
        let out = onejoc().arg("import").arg(&p).args(args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let (toml, err) = run(&[]);
    // 50 px at 96 px/in is 13.23 mm, said on the terminal and in the file.
    assert!(err.contains("13.23 x 10.58 mm"), "{err}");
    assert!(
        err.contains("assumed: the SVG does not say its size in mm or inches"),
        "{err}"
    );
    assert!(
        toml.contains("# the SVG does not say its size in mm or inches"),
        "{toml}"
    );
    let (_, err) = run(&["--units", "mm"]);
    assert!(
        err.contains("50.00 x 40.00 mm") && err.contains("(--units)"),
        "{err}"
    );
    let (_, err) = run(&["--dpi", "72"]);
    assert!(err.contains("17.64 x 14.11 mm"), "{err}");
    // A part of 13 mm is plausible; one of 0.5 mm is not.
    let (_, err) = run(&["--scale", "0.03"]);
    assert!(
        err.contains("warning: the part is 0.397 mm across, very small"),
        "{err}"
    );
    let out = onejoc()
        .arg("import")
        .arg(&p)
        .args(["--units", "furlong"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("use mm, cm, m, in, ft, pt or px"));
    // A DXF without $INSUNITS is read as mm, and says so; --units in scales it.
    let out = onejoc()
        .args([
            "import",
            "tests/cad/prusa/MK3-rear-plate.dxf",
            "--units",
            "in",
        ])
        .output()
        .unwrap();
    let (toml, err) = (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    );
    assert!(err.contains("7061.20 x 1270.00 mm"), "{err}");
    assert!(
        toml.contains("# drawing units taken as inch (--units)"),
        "{toml}"
    );
    let out = onejoc()
        .args(["import", "tests/cad/prusa/MK3-rear-plate.dxf"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains(
        "assumed: the drawing does not say its units (no $INSUNITS): read as millimetres"
    ));
}

#[test]
fn errors_name_the_element_of_the_drawing() {
    // A self-crossing outline in a DXF: the entity and where it crosses.
    let dxf = "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n5\n2A\n8\nCUT\n90\n5\n70\n1\n10\n0\n20\n0\n10\n40\n20\n0\n10\n40\n20\n30\n10\n20\n20\n-10\n10\n0\n20\n30\n0\nENDSEC\n0\nEOF\n";
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("cross.dxf");
    std::fs::write(&p, dxf).unwrap();
    let out = onejoc().arg("import").arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "LWPOLYLINE handle 2A on layer \"CUT\": the outline crosses or touches itself near"
        ),
        "{err}"
    );
    assert!(!err.contains(".toml"), "{err}");
    // Bad path data: the element and its line, not half an outline.
    let out = import_text(
        "<svg xmlns=\"http://www.w3.org/2000/svg\">\n<path id=\"rim\" d=\"M 0 0 L 10 0 L 10 10 Z\"/>\n<path d=\"M 0 0 L 10 q\"/></svg>",
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("the <path> at line 3 has bad path data"),
        "{err}"
    );
}

#[test]
fn a_kicad_style_background_is_not_the_part() {
    // A filled page background behind a stroked board edge with holes
    // drawn as separate elements: the board is the part.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="80mm" viewBox="0 0 100 80">
<rect x="0" y="0" width="100" height="80" fill="white" stroke="none"/>
<g id="Edge.Cuts" fill="none" stroke="black" stroke-width="0.1">
<path d="M 10 10 L 60 10 L 60 40 L 10 40 Z"/>
<circle cx="20" cy="20" r="3"/><circle cx="50" cy="30" r="3"/>
<circle cx="20" cy="20" r="1.5"/>
</g></svg>"#;
    let out = import_text(svg);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("50.00 x 30.00 mm"), "{err}");
    assert!(err.contains("2 holes"), "{err}");
    assert!(
        err.contains("1 page frames or backgrounds ignored"),
        "{err}"
    );
    assert!(
        err.contains("1 inner circles of counterbores dropped"),
        "{err}"
    );
}

#[test]
fn outlines_in_pieces_are_joined() {
    // One <line> a side (a plotter's export), and an Inkscape loop split
    // into two subpaths, ends 0.01 mm apart.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100">
<line x1="0" y1="0" x2="40" y2="0" stroke="black"/><line x1="40" y1="0" x2="40" y2="30" stroke="black"/>
<line x1="0" y1="30" x2="40" y2="30" stroke="black"/><line x1="0" y1="30" x2="0" y2="0" stroke="black"/>
<path d="M 10 10 L 20 10 L 20 20 M 20.01 20 L 10 20 L 10 10" fill="none" stroke="black"/>
</svg>"#;
    let out = import_text(svg);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("40.00 x 30.00 mm") && err.contains("1 hole,"),
        "{err}"
    );
    assert!(err.contains("6 open pieces joined into loops"), "{err}");
}

#[test]
fn the_help_says_what_import_reads() {
    let out = onejoc().args(["import", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("The drawing: .svg or .dxf"), "{help}");
    for flag in [
        "--list",
        "--pick",
        "--layer",
        "--id",
        "--units",
        "--dpi",
        "--tolerance",
    ] {
        assert!(help.contains(flag), "{flag}");
    }
}

#[test]
fn bad_or_unsupported_files_are_errors_not_panics() {
    for (svg, expect) in [
        ("not xml at all <", "not an SVG"),
        ("<html></html>", "root element is not <svg>"),
        (
            r#"<svg xmlns="http://www.w3.org/2000/svg"><polyline points="0,0 10,0 10,10"/></svg>"#,
            "no closed outline",
        ),
        (
            r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 10 q"/></svg>"#,
            "bad path data",
        ),
        (
            r#"<svg xmlns="http://www.w3.org/2000/svg"><polygon points="0,0 10,10 10,0 0,10"/></svg>"#,
            "1 loops enclosing no area (crossing themselves) dropped",
        ),
        (
            r#"<svg xmlns="http://www.w3.org/2000/svg"><polygon points="0,0 20,10 20,0 0,20"/></svg>"#,
            "the <polygon> at line 1: the outline crosses or touches itself near",
        ),
    ] {
        let out = import_text(svg);
        assert_eq!(out.status.code(), Some(1), "{svg}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expect), "{svg}: {err}");
    }
}

#[test]
fn holes_in_part_files_are_validated() {
    let dir = tempfile::tempdir().unwrap();
    let check = |name: &str, text: &str, expect: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let out = onejoc()
            .args(["analyze"])
            .arg(&p)
            .env("NO_COLOR", "1")
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expect), "{name}: {err}");
    };
    let outline = "vertices = [[0, 0], [40, 0], [40, 40], [0, 40]]\n";
    check(
        "outside.toml",
        &format!("{outline}holes = [[[50, 5], [60, 5], [60, 10]]]\n"),
        "hole 0 is not strictly inside",
    );
    check(
        "crossing.toml",
        &format!("{outline}holes = [[[30, 5], [50, 5], [30, 10]]]\n"),
        "hole 0 is not strictly inside",
    );
    check(
        "overlap.toml",
        &format!(
            "{outline}holes = [[[5, 5], [15, 5], [15, 15], [5, 15]], [[10, 10], [20, 10], [20, 20]]]\n"
        ),
        "hole 1",
    );
    check(
        "bad.toml",
        &format!("{outline}holes = [[[5, 5], [15, 5]]]\n"),
        "hole 0 is not a valid outline",
    );
    // A valid hole moves the centroid away from it.
    let p = dir.path().join("ok.toml");
    std::fs::write(
        &p,
        format!("{outline}holes = [[[25, 25], [35, 25], [35, 35], [25, 35]]]\n"),
    )
    .unwrap();
    let part = onejoc::part::load_part(&p).unwrap();
    // 1600 - 100 = 1500; moment (20,20)*1600 - (30,30)*100.
    assert!((part.area() - 1500.0).abs() < 1e-9);
    assert!((part.center.x - (20.0 * 1600.0 - 3000.0) / 1500.0).abs() < 1e-9);
}

#[test]
fn the_shipped_dxf_imports_with_its_layer() {
    let out = onejoc()
        .args(["import", "parts/plate.dxf", "--layer", "PART"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let toml = String::from_utf8(out.stdout).unwrap();
    // The shipped part file is this import (its first comment line aside).
    let shipped = std::fs::read_to_string("parts/plate_dxf.toml").unwrap();
    assert_eq!(
        toml.lines().skip(1).collect::<Vec<_>>(),
        shipped.lines().skip(1).collect::<Vec<_>>()
    );
    let report = String::from_utf8_lossy(&out.stderr);
    assert!(
        report.contains("2 holes") && report.contains("53.70 x 30.00 mm"),
        "{report}"
    );
    assert!(
        report.contains("not imported: 1 × pieces not in layer \"PART\""),
        "{report}"
    );
    let part = onejoc::part::load_part(std::path::Path::new("parts/plate_dxf.toml")).unwrap();
    // 50 x 30, plus the bulge's circular segment, less the hole and the slot.
    let theta = 4.0 * 0.25f64.atan();
    let r = 15.0 / (theta / 2.0).sin();
    let expect = 1500.0 + r * r / 2.0 * (theta - theta.sin())
        - std::f64::consts::PI * 16.0
        - (60.0 + std::f64::consts::PI * 9.0);
    assert!(
        (part.area() - expect).abs() / expect < 0.01,
        "{} vs {expect}",
        part.area()
    );
    // Without the layer the notes' open line is reported, the part unchanged.
    let out = onejoc()
        .args(["import", "parts/plate.dxf"])
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("1 × open pieces that close no loop (construction lines, open cuts), e.g. LINE handle 17 on layer \"NOTES\"")
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.dxf");
    std::fs::write(&bad, "this is not a dxf").unwrap();
    let out = onejoc().arg("import").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn narrow_basins_from_flattened_curves_are_a_warning() {
    // The bracket's rounded corner, flattened to 0.05 mm, leaves a 2.1 mm
    // facet that faces the center: a stable edge with a basin under 4°,
    // whose dip is under the default 0.01 mm tolerance: merged, and said.
    let out = onejoc()
        .args(["import", "parts/bracket.svg"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("warning"), "{err}");
    assert!(
        err.contains("tolerance 0.01 mm: 1 stable orientation shallower than it merged into deeper neighbours"),
        "{err}"
    );
    // Exact, it is a stable facet, and a warning.
    let out = onejoc()
        .args(["import", "parts/bracket.svg", "--part-tolerance", "0"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let warning: Vec<&str> = err.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warning.len(), 1, "{err}");
    assert!(
        warning[0].starts_with(
            "warning: 1 stable facet of flattened curves has a basin under 10° (narrowest 3.91°"
        ),
        "{err}"
    );
    // A plain rectangle, and a thin one whose short sides have narrow
    // basins (2 atan(10/100) = 11.4°... and 2 atan(5/100) = 5.7°): real
    // edges, no warning.
    for (w, h) in [(60, 30), (100, 5)] {
        let out = import_text(&format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}"><rect x="0" y="0" width="{w}" height="{h}"/></svg>"#,
        ));
        assert!(out.status.success());
        assert!(
            !String::from_utf8_lossy(&out.stderr).contains("warning"),
            "{w} x {h}"
        );
    }
    // A flattened circle's facets make one line, not one a facet.
    let out = import_text(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" viewBox="0 0 100 100"><circle cx="50" cy="50" r="40"/><circle cx="70" cy="50" r="5"/></svg>"#,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    let warning: Vec<&str> = err.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warning.len(), 1, "{err}");
    assert!(warning[0].len() < 400, "{}", warning[0]);
}
