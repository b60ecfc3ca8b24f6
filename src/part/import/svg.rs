//! SVG drawings through `usvg`: it resolves units, viewBoxes, `use`,
//! shapes (rect with rounded corners, circle, ellipse, line, polyline,
//! polygon), transforms and styles into paths. A first pass over the XML
//! gives every shape element a name and a line, so messages can point into
//! the drawing, and counts what is not geometry (text, images).

use std::collections::HashMap;

use resvg::usvg;
use usvg::roxmltree;
use usvg::tiny_skia_path::PathSegment;

use super::ImportOptions;
use super::assemble::{self, Drawing, Source};
use super::flatten::{self, P};

const SHAPES: [&str; 8] = [
    "path", "rect", "circle", "ellipse", "line", "polyline", "polygon", "use",
];

/// What the first pass knows of a shape element.
struct Element {
    tag: String,
    line: u32,
    /// Its own id, when the file gives one.
    id: Option<String>,
    /// Ids and Inkscape labels of the groups around it, innermost first.
    groups: Vec<String>,
}

const SYNTHETIC: &str = "__onejoc_";

pub fn read(text: &str, o: &ImportOptions) -> Result<Drawing, String> {
    let xml = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| format!("not an SVG (XML) file: {e}"))?;
    let root = xml.root_element();
    if root.tag_name().name() != "svg" {
        return Err("not an SVG file: the root element is not <svg>".into());
    }
    let mut d = Drawing::default();

    // Lines by byte offset (roxmltree's own lookup scans from the start).
    let newlines: Vec<usize> = text
        .bytes()
        .enumerate()
        .filter(|(_, b)| *b == b'\n')
        .map(|(i, _)| i)
        .collect();
    let line_of = |at: usize| newlines.partition_point(|&nl| nl < at) as u32 + 1;
    // First pass: names and lines, and what is not geometry.
    let mut elements: HashMap<String, Element> = HashMap::new();
    let mut inserts: Vec<(usize, String)> = Vec::new();
    for n in root.descendants().filter(|n| n.is_element()) {
        let tag = n.tag_name().name();
        match tag {
            "text" => d.skip("<text> elements (not outlines)"),
            "image" => d.skip("<image> elements (bitmaps)"),
            _ => {}
        }
        if !SHAPES.contains(&tag) {
            continue;
        }
        let groups: Vec<String> = n
            .ancestors()
            .skip(1)
            .filter(|a| a.is_element() && a.tag_name().name() == "g")
            .flat_map(|a| {
                let id = a.attribute("id").map(str::to_string);
                let label = a
                    .attributes()
                    .find(|at| at.name() == "label")
                    .map(|at| at.value().to_string());
                id.into_iter().chain(label)
            })
            .collect();
        let line = line_of(n.range().start);
        // usvg draws a path up to its first error; a CAD import must not
        // take half an outline for the part.
        if tag == "path"
            && let Some(data) = n.attribute("d")
            && let Some(Err(e)) = svgtypes::PathParser::from(data).find(|s| s.is_err())
        {
            return Err(format!(
                "the <path>{} at line {line} has bad path data ({e}); fix or re-export the drawing",
                n.attribute("id")
                    .map(|i| format!(" id=\"{i}\""))
                    .unwrap_or_default()
            ));
        }
        let id = match n.attribute("id") {
            Some(id) if !id.is_empty() => id.to_string(),
            _ => {
                let id = format!("{SYNTHETIC}{}", elements.len());
                // After `<tag`: the name as written (it may carry a prefix).
                let start = n.range().start + 1;
                let len = text[start..]
                    .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
                    .unwrap_or(0);
                inserts.push((start + len, format!(" id=\"{id}\"")));
                id
            }
        };
        let own = (!id.starts_with(SYNTHETIC)).then(|| id.clone());
        elements.insert(
            id,
            Element {
                tag: tag.to_string(),
                line,
                id: own,
                groups,
            },
        );
    }
    let vb = root.attribute("viewBox").and_then(parse_view_box);
    let (width_attr, height_attr) = (
        root.attribute("width").map(str::to_string),
        root.attribute("height").map(str::to_string),
    );
    // With a viewBox, the canvas is made the viewBox itself (usvg would
    // fit the viewBox into width and height, and a missing height is 100%
    // of something else): user units come out as they are, and the scale
    // to mm is worked out here from what the file says.
    let mut edits: Vec<(std::ops::Range<usize>, String)> =
        inserts.into_iter().map(|(at, s)| (at..at, s)).collect();
    if let Some(v) = vb {
        for at in root.attributes() {
            if matches!(at.name(), "width" | "height" | "preserveAspectRatio") {
                edits.push((at.range(), String::new()));
            }
        }
        let start = root.range().start + 1;
        let len = text[start..]
            .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
            .unwrap_or(0);
        edits.push((
            start + len..start + len,
            format!(
                " width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\"",
                v[2], v[3]
            ),
        ));
    }
    drop(xml);
    // Apply the edits in one pass (they do not overlap).
    edits.sort_by_key(|(r, _)| (r.start, r.end));
    let mut named = String::with_capacity(text.len() + 32 * edits.len());
    let mut at = 0;
    for (r, s) in edits {
        if r.start < at {
            continue;
        }
        named.push_str(&text[at..r.start]);
        named.push_str(&s);
        at = r.end;
    }
    named.push_str(&text[at..]);

    let dpi = o.dpi.unwrap_or(96.0);
    let tree = usvg::Tree::from_str(&named, &usvg::Options::default())
        .map_err(|e| format!("cannot read the SVG: {e}"))?;
    let size = tree.size();

    // User units to millimetres.
    let px = 25.4 / dpi;
    let px_said = if o.dpi.is_some() {
        format!("{dpi} px per inch (--dpi)")
    } else {
        "96 px per inch (CSS)".to_string()
    };
    let guess = "if the part's size is wrong, give --units mm (user units are mm), --units in, or --dpi 72 (Illustrator)";
    let length = |a: &Option<String>| a.as_deref().and_then(length_mm);
    let mm_per_user = match (o.units, vb) {
        (Some(u), _) => {
            d.notes.push(format!(
                "one SVG user unit taken as one {} (--units)",
                u.name()
            ));
            u.mm()
        }
        (None, Some(v)) => match (length(&width_attr), length(&height_attr)) {
            (Some((w, true)), _) => {
                d.notes.push(format!(
                    "units from the drawing's width=\"{}\" over its viewBox width {}",
                    width_attr.as_deref().unwrap_or(""),
                    v[2]
                ));
                w / v[2]
            }
            (_, Some((h, true))) => {
                d.notes.push(format!(
                    "units from the drawing's height=\"{}\" over its viewBox height {}",
                    height_attr.as_deref().unwrap_or(""),
                    v[3]
                ));
                h / v[3]
            }
            (Some((w, false)), _) => {
                d.notes.push(format!(
                    "the SVG does not say its size in mm or inches (width=\"{}\"): its pixels read at {px_said}; {guess}",
                    width_attr.as_deref().unwrap_or("")
                ));
                w * px / v[2]
            }
            _ => {
                d.notes.push(format!(
                    "the SVG does not say its size in mm or inches ({}): one user unit read as one pixel at {px_said}; {guess}",
                    match &width_attr {
                        Some(w) => format!("width=\"{w}\""),
                        None => "no width".into(),
                    }
                ));
                px
            }
        },
        (None, None) => {
            d.notes.push(format!(
                "the SVG has no viewBox: its coordinates are pixels, read at {px_said}{}",
                if length(&width_attr).is_some_and(|(_, abs)| abs) {
                    String::new()
                } else {
                    format!("; {guess}")
                }
            ));
            px
        }
    };
    let k = mm_per_user * o.scale;
    let (origin, page) = match vb {
        Some(v) => ([v[0], v[1]], [v[0], v[1], v[0] + v[2], v[1] + v[3]]),
        None => (
            [0.0, 0.0],
            [0.0, 0.0, f64::from(size.width()), f64::from(size.height())],
        ),
    };
    d.page = Some([page[0] * k, -page[3] * k, page[2] * k, -page[1] * k]);
    // The root group carries translate(-x, -y) of the viewBox: undo it.
    let base = usvg::Transform::from_translate(origin[0] as f32, origin[1] as f32);
    let c = Ctx {
        elements: &elements,
        k,
        tol: o.tolerance,
    };
    walk(&c, tree.root(), base, &mut Vec::new(), None, &mut d)?;
    Ok(d)
}

/// A length in mm (`true`) or in pixels (`false`, unitless or `px`);
/// `None` for percentages and the unreadable.
fn length_mm(w: &str) -> Option<(f64, bool)> {
    let w = w.trim();
    for (u, mm) in [
        ("mm", 1.0),
        ("cm", 10.0),
        ("in", 25.4),
        ("pt", 25.4 / 72.0),
        ("pc", 25.4 / 6.0),
        ("Q", 0.25),
    ] {
        if let Some(n) = w.strip_suffix(u).and_then(|n| n.trim().parse::<f64>().ok()) {
            return (n.is_finite() && n > 0.0).then_some((n * mm, true));
        }
    }
    let n: f64 = w.strip_suffix("px").unwrap_or(w).trim().parse().ok()?;
    (n.is_finite() && n > 0.0).then_some((n, false))
}

fn parse_view_box(v: &str) -> Option<[f64; 4]> {
    let n: Vec<f64> = v
        .split([' ', ',', '\t', '\n'])
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().ok())
        .collect::<Option<_>>()?;
    (n.len() == 4 && n[2] > 0.0 && n[3] > 0.0).then(|| [n[0], n[1], n[2], n[3]])
}

/// What the walk through the tree carries: the first pass's elements,
/// user units to mm, the flattening tolerance (mm).
struct Ctx<'a> {
    elements: &'a HashMap<String, Element>,
    k: f64,
    tol: f64,
}

/// Walk the tree composing each group's transform, as a renderer does.
fn walk(
    c: &Ctx,
    g: &usvg::Group,
    t: usvg::Transform,
    groups: &mut Vec<String>,
    used: Option<&str>,
    d: &mut Drawing,
) -> Result<(), String> {
    let elements = c.elements;
    for node in g.children() {
        match node {
            usvg::Node::Group(child) => {
                let pushed = !child.id().is_empty();
                if pushed {
                    groups.push(child.id().to_string());
                }
                // Shapes a <use> clones carry no id of their own: they are
                // the <use> element's.
                let is_use = elements.get(child.id()).is_some_and(|e| e.tag == "use");
                let used = if is_use { Some(child.id()) } else { used };
                walk(c, child, t.pre_concat(child.transform()), groups, used, d)?;
                if pushed {
                    groups.pop();
                }
            }
            usvg::Node::Path(p) => path(c, p, t, groups, used, d)?,
            usvg::Node::Image(_) => {}
            usvg::Node::Text(_) => {}
        }
    }
    Ok(())
}

fn path(
    c: &Ctx,
    p: &usvg::Path,
    t: usvg::Transform,
    groups: &[String],
    used: Option<&str>,
    d: &mut Drawing,
) -> Result<(), String> {
    let (elements, k, tol) = (c.elements, c.k, c.tol);
    let e = elements
        .get(p.id())
        .or_else(|| used.and_then(|u| elements.get(u)));
    let Some(e) = e else {
        d.skip("marker shapes (arrowheads, dots)");
        return Ok(());
    };
    if !p.is_visible() {
        d.skip("invisible shapes (no fill and no stroke, or hidden)");
        return Ok(());
    }
    let what = match &e.id {
        Some(id) => format!("<{} id=\"{id}\"> at line {}", e.tag, e.line),
        None => format!("the <{}> at line {}", e.tag, e.line),
    };
    let mut names: Vec<String> = e.id.iter().cloned().collect();
    names.extend(e.groups.iter().cloned());
    names.extend(groups.iter().rev().cloned());
    names.dedup();
    let src = d.source(Source {
        what,
        layer: e.groups.first().cloned(),
        names,
        filled: p.fill().is_some(),
        stroked: p.stroke().is_some(),
    });
    let map = |x: f32, y: f32| -> P {
        let mut q = [usvg::tiny_skia_path::Point::from_xy(x, y)];
        t.map_points(&mut q);
        [f64::from(q[0].x) * k, -f64::from(q[0].y) * k]
    };
    let mut cur: Vec<P> = Vec::new();
    let mut curves: Vec<P> = Vec::new();
    let flush = |cur: &mut Vec<P>, closed: bool, d: &mut Drawing| {
        if cur.len() >= 2 {
            d.add(std::mem::take(cur), closed, src);
        }
        cur.clear();
    };
    for seg in p.data().segments() {
        if !d.room(cur.len() + curves.len()) {
            return Err(assemble::too_many_points(tol));
        }
        let last = cur.last().copied();
        match seg {
            PathSegment::MoveTo(a) => {
                flush(&mut cur, false, d);
                cur.push(map(a.x, a.y));
            }
            PathSegment::LineTo(a) => cur.push(map(a.x, a.y)),
            PathSegment::QuadTo(a, b) => {
                let p0 = last.unwrap_or(map(a.x, a.y));
                let before = cur.len();
                flatten::quad(&mut cur, p0, map(a.x, a.y), map(b.x, b.y), tol);
                curves.extend_from_slice(&cur[before..cur.len() - 1]);
            }
            PathSegment::CubicTo(a, b, c) => {
                let p0 = last.unwrap_or(map(a.x, a.y));
                let before = cur.len();
                flatten::cubic(
                    &mut cur,
                    p0,
                    map(a.x, a.y),
                    map(b.x, b.y),
                    map(c.x, c.y),
                    tol,
                );
                curves.extend_from_slice(&cur[before..cur.len() - 1]);
            }
            PathSegment::Close => {
                let start = cur.first().copied();
                flush(&mut cur, true, d);
                if let Some(s) = start {
                    cur.push(s);
                }
            }
        }
    }
    flush(&mut cur, false, d);
    d.curve(&curves);
    Ok(())
}
