//! SVG drawings through `usvg`: it resolves units, viewBoxes, `use`,
//! shapes (rect with rounded corners, circle, ellipse, line, polyline,
//! polygon), transforms and styles into paths. A first pass over the XML
//! gives every shape element a name and a line, so messages can point into
//! the drawing, and counts what is not geometry (text, images).

use std::collections::HashMap;

use resvg::usvg;
use usvg::roxmltree;
use usvg::tiny_skia_path::PathSegment;

use super::assemble::{Drawing, Source};
use super::flatten::{self, P};
use super::ImportOptions;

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
        let line = xml.text_pos_at(n.range().start).row;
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
    let (vb, width_attr) = (
        root.attribute("viewBox").and_then(parse_view_box),
        root.attribute("width").map(str::to_string),
    );
    drop(xml);
    let mut named = text.to_string();
    inserts.sort_by_key(|(at, _)| std::cmp::Reverse(*at));
    for (at, s) in inserts {
        named.insert_str(at, &s);
    }

    let dpi = o.dpi.unwrap_or(96.0);
    let opt = usvg::Options {
        dpi: dpi as f32,
        ..Default::default()
    };
    let tree = usvg::Tree::from_str(&named, &opt).map_err(|e| format!("cannot read the SVG: {e}"))?;
    let size = tree.size();

    // Canvas pixels to millimetres.
    let absolute = width_attr.as_deref().and_then(absolute_unit);
    let mm_per_px = match (o.units, absolute) {
        (Some(u), _) => {
            let px_per_user = vb.map_or(1.0, |v| f64::from(size.width()) / v[2]);
            d.notes.push(format!(
                "one SVG user unit taken as one {} (--units)",
                u.name()
            ));
            u.mm() / px_per_user
        }
        (None, Some(unit)) => {
            d.notes.push(format!(
                "units from the drawing's width=\"{}\" ({unit})",
                width_attr.as_deref().unwrap_or("")
            ));
            25.4 / dpi
        }
        (None, None) => {
            let said = match &width_attr {
                Some(w) => format!("its width=\"{w}\" has no absolute unit"),
                None => "it has no width".into(),
            };
            d.notes.push(format!(
                "the SVG does not say its size in mm or inches ({said}): read at {dpi} px per inch{}; if the part's size is wrong, give --units mm (user units are mm), --units in, or --dpi 72 (Illustrator)",
                if o.dpi.is_some() { " (--dpi)" } else { " (CSS pixels)" }
            ));
            25.4 / dpi
        }
    };
    let k = mm_per_px * o.scale;
    let w = f64::from(size.width()) * k;
    let h = f64::from(size.height()) * k;
    d.page = Some([0.0, -h, w, 0.0]);
    let root = tree.root();
    walk(root, root.transform(), &mut Vec::new(), None, &elements, k, o.tolerance, &mut d);
    Ok(d)
}

fn parse_view_box(v: &str) -> Option<[f64; 4]> {
    let n: Vec<f64> = v
        .split([' ', ',', '\t', '\n'])
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().ok())
        .collect::<Option<_>>()?;
    (n.len() == 4 && n[2] > 0.0 && n[3] > 0.0).then(|| [n[0], n[1], n[2], n[3]])
}

/// The absolute unit a length is written in, if any.
fn absolute_unit(w: &str) -> Option<&'static str> {
    let w = w.trim();
    ["mm", "cm", "in", "pt", "pc", "Q"]
        .into_iter()
        .find(|u| w.ends_with(u) && w[..w.len() - u.len()].trim().parse::<f64>().is_ok())
}

/// Walk the tree composing each group's transform, as a renderer does.
fn walk(
    g: &usvg::Group,
    t: usvg::Transform,
    groups: &mut Vec<String>,
    used: Option<&str>,
    elements: &HashMap<String, Element>,
    k: f64,
    tol: f64,
    d: &mut Drawing,
) {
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
                walk(child, t.pre_concat(child.transform()), groups, used, elements, k, tol, d);
                if pushed {
                    groups.pop();
                }
            }
            usvg::Node::Path(p) => path(p, t, groups, used, elements, k, tol, d),
            usvg::Node::Image(_) => {}
            usvg::Node::Text(_) => {}
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn path(
    p: &usvg::Path,
    t: usvg::Transform,
    groups: &[String],
    used: Option<&str>,
    elements: &HashMap<String, Element>,
    k: f64,
    tol: f64,
    d: &mut Drawing,
) {
    let e = elements
        .get(p.id())
        .or_else(|| used.and_then(|u| elements.get(u)));
    let Some(e) = e else {
        d.skip("marker shapes (arrowheads, dots)");
        return;
    };
    if !p.is_visible() {
        d.skip("invisible shapes (no fill and no stroke, or hidden)");
        return;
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
}
