//! Parts from CAD outlines (issue 9, the import half): SVG `polygon`,
//! `polyline`, `rect` and `path` (lines and curves, flattened to a
//! tolerance), with transforms and units. The largest closed outline is the
//! part; closed outlines inside it are holes; everything else is reported
//! as ignored.

use std::str::FromStr;

use svgtypes::{SimplePathSegment, SimplifyingPathParser, Transform};

/// What an import produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The outline, in mm (y up).
    pub outline: Vec<[f64; 2]>,
    /// Holes, in mm.
    pub holes: Vec<Vec<[f64; 2]>>,
    /// What was ignored, and why.
    pub ignored: Vec<String>,
}

fn compose(a: &Transform, b: &Transform) -> Transform {
    // a then b applied to points: p -> a(b(p)).
    Transform::new(
        a.a * b.a + a.c * b.b,
        a.b * b.a + a.d * b.b,
        a.a * b.c + a.c * b.d,
        a.b * b.c + a.d * b.d,
        a.a * b.e + a.c * b.f + a.e,
        a.b * b.e + a.d * b.f + a.f,
    )
}

fn apply(t: &Transform, x: f64, y: f64) -> [f64; 2] {
    [t.a * x + t.c * y + t.e, t.b * x + t.d * y + t.f]
}

/// Millimetres per unit of an SVG length unit.
fn mm_per(unit: svgtypes::LengthUnit) -> Option<f64> {
    use svgtypes::LengthUnit::*;
    Some(match unit {
        None | Px => 25.4 / 96.0,
        Mm => 1.0,
        Cm => 10.0,
        In => 25.4,
        Pt => 25.4 / 72.0,
        Pc => 25.4 / 6.0,
        _ => return Option::None,
    })
}

fn num(n: &roxmltree::Node, name: &str) -> f64 {
    n.attribute(name)
        .and_then(|v| svgtypes::Length::from_str(v).ok())
        .map_or(0.0, |l| l.number)
}

fn flatten_cubic(
    out: &mut Vec<[f64; 2]>,
    p0: [f64; 2],
    p1: [f64; 2],
    p2: [f64; 2],
    p3: [f64; 2],
    tol: f64,
) {
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let len = d(p0, p1) + d(p1, p2) + d(p2, p3);
    let n = ((len / tol.max(1e-9)).sqrt().ceil() as usize).clamp(1, 2000);
    for k in 1..=n {
        let t = k as f64 / n as f64;
        let u = 1.0 - t;
        let b = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
        out.push([
            b[0] * p0[0] + b[1] * p1[0] + b[2] * p2[0] + b[3] * p3[0],
            b[0] * p0[1] + b[1] * p1[1] + b[2] * p2[1] + b[3] * p3[1],
        ]);
    }
}

/// Rings (closed or open) of a path's data, in user units.
/// A ring of points and whether it was closed.
type Ring = (Vec<[f64; 2]>, bool);

fn path_rings(data: &str, tol: f64) -> Result<Vec<Ring>, String> {
    let mut rings: Vec<Ring> = Vec::new();
    let mut cur: Vec<[f64; 2]> = Vec::new();
    for seg in SimplifyingPathParser::from(data) {
        let seg = seg.map_err(|e| format!("bad path data: {e}"))?;
        let last = cur.last().copied().unwrap_or([0.0, 0.0]);
        match seg {
            SimplePathSegment::MoveTo { x, y } => {
                if cur.len() > 1 {
                    rings.push((std::mem::take(&mut cur), false));
                }
                cur = vec![[x, y]];
            }
            SimplePathSegment::LineTo { x, y } => cur.push([x, y]),
            SimplePathSegment::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
            } => flatten_cubic(&mut cur, last, [x1, y1], [x2, y2], [x, y], tol),
            SimplePathSegment::Quadratic { x1, y1, x, y } => {
                let c1 = [
                    last[0] + 2.0 / 3.0 * (x1 - last[0]),
                    last[1] + 2.0 / 3.0 * (y1 - last[1]),
                ];
                let c2 = [x + 2.0 / 3.0 * (x1 - x), y + 2.0 / 3.0 * (y1 - y)];
                flatten_cubic(&mut cur, last, c1, c2, [x, y], tol);
            }
            SimplePathSegment::ClosePath => {
                if cur.len() > 2 {
                    let start = cur[0];
                    rings.push((std::mem::take(&mut cur), true));
                    cur = vec![start];
                } else {
                    cur.clear();
                }
            }
        }
    }
    if cur.len() > 1 {
        rings.push((cur, false));
    }
    Ok(rings)
}

fn area(r: &[[f64; 2]]) -> f64 {
    let n = r.len();
    (0..n)
        .map(|i| r[i][0] * r[(i + 1) % n][1] - r[(i + 1) % n][0] * r[i][1])
        .sum::<f64>()
        / 2.0
}

fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = poly.len();
    let mut c = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        {
            c = !c;
        }
    }
    c
}

/// Drop the closing repeat and consecutive duplicates.
fn clean(mut r: Vec<[f64; 2]>, tol: f64) -> Vec<[f64; 2]> {
    r.dedup_by(|a, b| (a[0] - b[0]).abs() <= tol * 1e-3 && (a[1] - b[1]).abs() <= tol * 1e-3);
    while r.len() > 1 {
        let (f, l) = (r[0], r[r.len() - 1]);
        if (f[0] - l[0]).abs() <= tol * 1e-3 && (f[1] - l[1]).abs() <= tol * 1e-3 {
            r.pop();
        } else {
            break;
        }
    }
    r
}

/// Import an SVG document. `scale` multiplies the result (after units),
/// `tolerance` (mm) bounds the curve flattening, `layer` keeps only the
/// group with that `id` or `inkscape:label`.
pub fn import_svg(
    text: &str,
    scale: f64,
    tolerance: f64,
    layer: Option<&str>,
) -> Result<Imported, String> {
    let doc =
        roxmltree::Document::parse(text).map_err(|e| format!("not an SVG (XML) file: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "svg" {
        return Err("not an SVG file: the root element is not <svg>".into());
    }
    // User units to millimetres: width with a unit over the viewBox width.
    let width = root
        .attribute("width")
        .and_then(|w| svgtypes::Length::from_str(w).ok());
    let vb_w = root
        .attribute("viewBox")
        .map(|v| {
            v.split([' ', ','])
                .filter(|s| !s.is_empty())
                .collect::<Vec<_>>()
        })
        .and_then(|v| v.get(2).and_then(|s| s.parse::<f64>().ok()));
    let unit_mm = match (width, vb_w) {
        (Some(w), Some(vw)) if vw > 0.0 => {
            mm_per(w.unit).ok_or("the width's unit is not absolute")? * w.number / vw
        }
        _ => 25.4 / 96.0,
    };
    let k = unit_mm * scale;
    let tol_user = tolerance / k.max(1e-12);
    let mut rings: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut ignored: Vec<String> = Vec::new();
    let in_layer = |n: &roxmltree::Node| -> bool {
        let Some(l) = layer else { return true };
        n.ancestors().any(|a| {
            a.has_tag_name("g")
                && (a.attribute("id") == Some(l)
                    || a.attributes()
                        .any(|at| at.name() == "label" && at.value() == l))
        })
    };
    for n in root.descendants().filter(|n| n.is_element()) {
        let name = n.tag_name().name();
        if n.ancestors()
            .any(|a| a.has_tag_name("defs") || a.has_tag_name("clipPath") || a.has_tag_name("mask"))
        {
            continue;
        }
        let shape = matches!(name, "rect" | "polygon" | "polyline" | "path");
        if !shape {
            if matches!(
                name,
                "text" | "circle" | "ellipse" | "line" | "image" | "use"
            ) {
                ignored.push(format!("<{name}> (not an outline)"));
            }
            continue;
        }
        if !in_layer(&n) {
            ignored.push(format!("<{name}> on another layer"));
            continue;
        }
        // The element's transform, composed with its ancestors'.
        let mut t = Transform::default();
        let chain: Vec<roxmltree::Node> = n.ancestors().collect();
        for a in chain.iter().rev() {
            if let Some(tr) = a.attribute("transform") {
                let tt =
                    Transform::from_str(tr).map_err(|e| format!("bad transform {tr:?}: {e}"))?;
                t = compose(&t, &tt);
            }
        }
        let local: Vec<Ring> = match name {
            "rect" => {
                let (x, y, w, h) = (
                    num(&n, "x"),
                    num(&n, "y"),
                    num(&n, "width"),
                    num(&n, "height"),
                );
                if w <= 0.0 || h <= 0.0 {
                    ignored.push("<rect> of zero size".into());
                    continue;
                }
                vec![(vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]], true)]
            }
            "polygon" | "polyline" => {
                let pts: Vec<f64> = n
                    .attribute("points")
                    .unwrap_or("")
                    .split([' ', ',', '\n', '\t'])
                    .filter(|s| !s.is_empty())
                    .map(|s| {
                        s.parse::<f64>()
                            .map_err(|_| format!("bad number {s:?} in <{name}> points"))
                    })
                    .collect::<Result<_, _>>()?;
                let v: Vec<[f64; 2]> = pts.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
                let closed = name == "polygon" || v.first() == v.last();
                vec![(v, closed)]
            }
            _ => path_rings(n.attribute("d").unwrap_or(""), tol_user)?,
        };
        for (ring, closed) in local {
            let first_last = ring.first() == ring.last();
            if !(closed || first_last) {
                ignored.push(format!("an open <{name}>"));
                continue;
            }
            let mm: Vec<[f64; 2]> = ring
                .iter()
                .map(|p| {
                    let [x, y] = apply(&t, p[0], p[1]);
                    [x * k, -y * k] // SVG's y points down
                })
                .collect();
            let mm = clean(mm, tolerance);
            if mm.len() >= 3 {
                rings.push(mm);
            }
        }
    }
    if rings.is_empty() {
        return Err("no closed outline found (rect, polygon, closed polyline or path)".into());
    }
    select(rings, ignored)
}

/// The largest ring is the outline; rings inside it are holes; others are
/// reported as ignored.
fn select(rings: Vec<Vec<[f64; 2]>>, mut ignored: Vec<String>) -> Result<Imported, String> {
    let best = (0..rings.len())
        .max_by(|&a, &b| area(&rings[a]).abs().total_cmp(&area(&rings[b]).abs()))
        .ok_or("no closed outline found")?;
    let outline = rings[best].clone();
    let mut holes = Vec::new();
    for (i, r) in rings.into_iter().enumerate() {
        if i == best {
            continue;
        }
        if r.iter().all(|p| inside(&outline, *p)) {
            holes.push(r);
        } else {
            ignored.push("a closed outline outside the part".into());
        }
    }
    Ok(Imported {
        outline,
        holes,
        ignored,
    })
}

/// The imported part as a part file.
pub fn to_part_toml(name: &str, imp: &Imported, source: &str) -> String {
    let pts = |v: &[[f64; 2]]| {
        v.iter()
            .map(|[x, y]| format!("[{x:.6}, {y:.6}]"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = format!(
        "# Imported from {source} by onejoc import.\nname = {:?}\nunits = \"mm\"\nvertices = [{}]\n",
        name,
        pts(&imp.outline)
    );
    if !imp.holes.is_empty() {
        let hs: Vec<String> = imp.holes.iter().map(|h| format!("[{}]", pts(h))).collect();
        s.push_str(&format!("holes = [{}]\n", hs.join(", ")));
    }
    s
}

/// Points of an arc from `p` to `q` with DXF bulge `b` (tan of a quarter
/// of the included angle, positive CCW), excluding `p`, flattened to `tol`.
fn bulge_arc(out: &mut Vec<[f64; 2]>, p: [f64; 2], q: [f64; 2], b: f64, tol: f64) {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let l = (dx * dx + dy * dy).sqrt();
    if b.abs() < 1e-12 || l == 0.0 {
        out.push(q);
        return;
    }
    let theta = 4.0 * b.atan();
    let h = (l / 2.0) / (theta / 2.0).tan();
    let c = [
        (p[0] + q[0]) / 2.0 - dy / l * h,
        (p[1] + q[1]) / 2.0 + dx / l * h,
    ];
    let r = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
    arc_points(out, c, r, (p[1] - c[1]).atan2(p[0] - c[0]), theta, tol);
    if let Some(last) = out.last_mut() {
        *last = q;
    }
}

/// Points of an arc of center `c`, radius `r`, from angle `a0` sweeping
/// `sweep` radians (excluding the start), flattened to `tol`.
fn arc_points(out: &mut Vec<[f64; 2]>, c: [f64; 2], r: f64, a0: f64, sweep: f64, tol: f64) {
    let step = 2.0 * (1.0 - (tol / r.max(1e-12)).min(1.0)).acos().max(1e-3);
    let n = ((sweep.abs() / step).ceil() as usize).clamp(1, 4000);
    for k in 1..=n {
        let a = a0 + sweep * k as f64 / n as f64;
        out.push([c[0] + r * a.cos(), c[1] + r * a.sin()]);
    }
}

fn push_poly(
    v: &[([f64; 2], f64)],
    closed: bool,
    tol: f64,
    rings: &mut Vec<Vec<[f64; 2]>>,
    pieces: &mut Vec<Vec<[f64; 2]>>,
) {
    if v.len() < 2 {
        return;
    }
    let mut out = vec![v[0].0];
    let n = v.len();
    let segs = if closed { n } else { n - 1 };
    for i in 0..segs {
        let (p, b) = v[i];
        let q = v[(i + 1) % n].0;
        bulge_arc(&mut out, p, q, b, tol);
    }
    if closed || v[0].0 == v[n - 1].0 {
        rings.push(out);
    } else {
        pieces.push(out);
    }
}

/// Read a DXF drawing. The `dxf` crate panics on some malformed header
/// values (a date out of chrono's range, found by the fuzzer): that is a
/// file it cannot read, not a crash, so the panic is caught (its default
/// message silenced) and reported like any other unreadable file.
fn load_dxf(bytes: &[u8]) -> Result<dxf::Drawing, String> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let r = std::panic::catch_unwind(|| dxf::Drawing::load(&mut std::io::Cursor::new(bytes)));
    std::panic::set_hook(hook);
    match r {
        Ok(Ok(d)) => Ok(d),
        Ok(Err(e)) => Err(format!("not a readable DXF file: {e}")),
        Err(p) => {
            let why = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a value it cannot represent".into());
            Err(format!(
                "not a readable DXF file: the DXF reader failed on it ({why}); re-export it from the CAD program"
            ))
        }
    }
}

/// Import a DXF drawing: `LWPOLYLINE`, `POLYLINE` (with bulges), `CIRCLE`,
/// and chains of `LINE` and `ARC` joined end to end. Units from `$INSUNITS`
/// (unitless is taken as mm).
pub fn import_dxf(
    bytes: &[u8],
    scale: f64,
    tolerance: f64,
    layer: Option<&str>,
) -> Result<Imported, String> {
    use dxf::entities::EntityType;
    let drawing = load_dxf(bytes)?;
    let unit = match drawing.header.default_drawing_units {
        dxf::enums::Units::Inches => 25.4,
        dxf::enums::Units::Feet => 304.8,
        dxf::enums::Units::Centimeters => 10.0,
        dxf::enums::Units::Meters => 1000.0,
        _ => 1.0,
    };
    let k = unit * scale;
    let tol = tolerance / k.max(1e-12);
    let mut rings: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut pieces: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut ignored: Vec<String> = Vec::new();
    for e in drawing.entities() {
        if layer.is_some_and(|l| e.common.layer != l) {
            ignored.push(format!("an entity on layer {:?}", e.common.layer));
            continue;
        }
        match &e.specific {
            EntityType::LwPolyline(p) => {
                let v: Vec<([f64; 2], f64)> =
                    p.vertices.iter().map(|v| ([v.x, v.y], v.bulge)).collect();
                push_poly(&v, p.is_closed(), tol, &mut rings, &mut pieces);
            }
            EntityType::Polyline(p) => {
                let v: Vec<([f64; 2], f64)> = p
                    .vertices()
                    .map(|v| ([v.location.x, v.location.y], v.bulge))
                    .collect();
                push_poly(&v, p.is_closed(), tol, &mut rings, &mut pieces);
            }
            EntityType::Circle(c) => {
                let mut r = vec![[c.center.x + c.radius, c.center.y]];
                arc_points(
                    &mut r,
                    [c.center.x, c.center.y],
                    c.radius,
                    0.0,
                    std::f64::consts::TAU,
                    tol,
                );
                r.pop();
                rings.push(r);
            }
            EntityType::Line(l) => pieces.push(vec![[l.p1.x, l.p1.y], [l.p2.x, l.p2.y]]),
            EntityType::Arc(a) => {
                let (s0, s1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
                let sweep = (s1 - s0).rem_euclid(std::f64::consts::TAU);
                let sweep = if sweep == 0.0 {
                    std::f64::consts::TAU
                } else {
                    sweep
                };
                let c = [a.center.x, a.center.y];
                let mut v = vec![[c[0] + a.radius * s0.cos(), c[1] + a.radius * s0.sin()]];
                arc_points(&mut v, c, a.radius, s0, sweep, tol);
                pieces.push(v);
            }
            other => {
                let kind = format!("{other:?}");
                ignored.push(format!(
                    "a {} entity",
                    kind.split(['(', ' ', '{']).next().unwrap_or("?")
                ));
            }
        }
    }
    // Chain open pieces end to end into closed rings.
    let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol;
    while let Some(mut chain) = pieces.pop() {
        while let Some(&end) = chain.last() {
            let Some(i) = pieces.iter().position(|p| {
                p.first().is_some_and(|&f| near(f, end)) || p.last().is_some_and(|&l| near(l, end))
            }) else {
                break;
            };
            let mut p = pieces.swap_remove(i);
            if !p.first().is_some_and(|&f| near(f, end)) {
                p.reverse();
            }
            chain.extend(p.into_iter().skip(1));
        }
        let closed = chain.len() > 3
            && chain
                .first()
                .zip(chain.last())
                .is_some_and(|(&f, &l)| near(f, l));
        if closed {
            rings.push(chain);
        } else {
            ignored.push("an open chain of lines and arcs".into());
        }
    }
    let rings: Vec<Vec<[f64; 2]>> = rings
        .into_iter()
        .map(|r| {
            clean(
                r.into_iter().map(|[x, y]| [x * k, y * k]).collect(),
                tolerance,
            )
        })
        .filter(|r| r.len() >= 3)
        .collect();
    if rings.is_empty() {
        return Err("no closed outline found (LWPOLYLINE, POLYLINE, CIRCLE, or a closed chain of LINE and ARC)".into());
    }
    select(rings, ignored)
}
