//! DXF drawings through the `dxf` crate: LINE, ARC, CIRCLE, ELLIPSE,
//! LWPOLYLINE and POLYLINE (with bulges), SPLINE (NURBS, or through its fit
//! points) and INSERT (blocks with their position, scale, rotation and
//! arrays, nested). Model space only; entities in paper space (title
//! blocks, frames) are counted, not imported.

use std::collections::HashMap;

use dxf::entities::{Entity, EntityType};

use super::ImportOptions;
use super::assemble::{Drawing, Source};
use super::flatten::{self, P};

/// Deepest nesting of block references followed (a block that inserts
/// itself would never end).
const MAX_NESTING: usize = 16;

/// Most entities one drawing may expand to through arrays and nesting.
const MAX_EXPANDED: usize = 250_000;

/// An affine map of the plane: `[a, b, c, d, e, f]`, `x' = a x + c y + e`,
/// `y' = b x + d y + f`.
type Affine = [f64; 6];

const IDENTITY: Affine = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0];

fn apply(t: &Affine, p: P) -> P {
    [
        t[0] * p[0] + t[2] * p[1] + t[4],
        t[1] * p[0] + t[3] * p[1] + t[5],
    ]
}

/// `a` after `b`: p -> a(b(p)).
fn compose(a: &Affine, b: &Affine) -> Affine {
    [
        a[0] * b[0] + a[2] * b[1],
        a[1] * b[0] + a[3] * b[1],
        a[0] * b[2] + a[2] * b[3],
        a[1] * b[2] + a[3] * b[3],
        a[0] * b[4] + a[2] * b[5] + a[4],
        a[1] * b[4] + a[3] * b[5] + a[5],
    ]
}

/// Old dxflib (LibreCAD and QCAD 2.0) headers close the HEADER section
/// after `$HANDSEED` and then go on with more variables; the reader stops
/// at the stray `ENDSEC`. Drop an `ENDSEC` that is followed by another
/// header variable. Binary files are passed through.
pub fn repair_dxflib_header(bytes: &[u8]) -> Option<Vec<u8>> {
    let text = std::str::from_utf8(bytes).ok()?;
    if !text.contains("dxflib") {
        return None;
    }
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<&str> = Vec::with_capacity(lines.len());
    let mut in_header = false;
    let mut i = 0;
    let mut changed = false;
    while i + 1 < lines.len() {
        let (code, value) = (lines[i].trim(), lines[i + 1].trim());
        if code == "2" && value == "HEADER" {
            in_header = true;
        }
        if in_header && code == "0" && value == "ENDSEC" {
            let next = lines.get(i + 2).map(|s| s.trim());
            if next == Some("9") {
                changed = true;
                i += 2;
                continue;
            }
            in_header = false;
        }
        out.push(lines[i]);
        out.push(lines[i + 1]);
        i += 2;
    }
    out.extend(lines[i..].iter());
    changed.then(|| {
        let mut s = out.join("\n");
        s.push('\n');
        s.into_bytes()
    })
}

/// Read a DXF drawing. The `dxf` crate panics on some malformed header
/// values (a date out of chrono's range, found by the fuzzer): that is a
/// file it cannot read, not a crash, so the panic is caught (its default
/// message silenced) and reported like any other unreadable file.
fn load(bytes: &[u8]) -> Result<dxf::Drawing, String> {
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

pub fn read(bytes: &[u8], o: &ImportOptions) -> Result<Drawing, String> {
    let mut d = Drawing::default();
    let repaired = repair_dxflib_header(bytes);
    if repaired.is_some() {
        d.notes
            .push("repaired an old dxflib (LibreCAD/QCAD 2.0) header".into());
    }
    let drawing = load(repaired.as_deref().unwrap_or(bytes))?;
    let declared = match drawing.header.default_drawing_units {
        dxf::enums::Units::Inches => Some(("inches", 25.4)),
        dxf::enums::Units::Feet => Some(("feet", 304.8)),
        dxf::enums::Units::Millimeters => Some(("millimetres", 1.0)),
        dxf::enums::Units::Centimeters => Some(("centimetres", 10.0)),
        dxf::enums::Units::Meters => Some(("metres", 1000.0)),
        dxf::enums::Units::Decimeters => Some(("decimetres", 100.0)),
        dxf::enums::Units::Microns => Some(("microns", 1e-3)),
        dxf::enums::Units::Mils => Some(("mils", 0.0254)),
        dxf::enums::Units::Yards => Some(("yards", 914.4)),
        _ => None,
    };
    let unit = match (o.units, declared) {
        (Some(u), _) => {
            d.notes
                .push(format!("drawing units taken as {} (--units)", u.name()));
            u.mm()
        }
        (None, Some((name, mm))) => {
            d.notes.push(format!("units from $INSUNITS ({name})"));
            mm
        }
        (None, None) => {
            let has = String::from_utf8_lossy(bytes).contains("$INSUNITS");
            let imperial = drawing.header.drawing_units == dxf::enums::DrawingUnits::English
                && String::from_utf8_lossy(bytes).contains("$MEASUREMENT");
            d.notes.push(format!(
                "the drawing does not say its units ({}): read as millimetres{}; give --units in if it was drawn in inches",
                if has { "$INSUNITS is 0, unitless" } else { "no $INSUNITS" },
                if imperial { ", although $MEASUREMENT says imperial" } else { "" }
            ));
            1.0
        }
    };
    let k = unit * o.scale;
    let blocks: HashMap<&str, &dxf::Block> =
        drawing.blocks().map(|b| (b.name.as_str(), b)).collect();
    let scale = [k, 0.0, 0.0, k, 0.0, 0.0];
    let mut budget = MAX_EXPANDED;
    for e in drawing.entities() {
        if e.common.is_in_paper_space {
            d.skip("entities in paper space (frames, title blocks)");
            continue;
        }
        entity(
            e,
            &scale,
            &blocks,
            0,
            None,
            o.tolerance,
            &mut budget,
            &mut d,
        );
    }
    Ok(d)
}

/// The entity's DXF type name. The kinds read are named directly; only a
/// kind that is skipped pays for formatting (the crate has no name method).
fn name(e: &EntityType) -> std::borrow::Cow<'static, str> {
    match e {
        EntityType::Line(_) => "LINE".into(),
        EntityType::Arc(_) => "ARC".into(),
        EntityType::Circle(_) => "CIRCLE".into(),
        EntityType::Ellipse(_) => "ELLIPSE".into(),
        EntityType::LwPolyline(_) => "LWPOLYLINE".into(),
        EntityType::Polyline(_) => "POLYLINE".into(),
        EntityType::Spline(_) => "SPLINE".into(),
        EntityType::Insert(_) => "INSERT".into(),
        other => {
            let kind = format!("{other:?}");
            kind.split(['(', ' ', '{'])
                .next()
                .unwrap_or("?")
                .to_uppercase()
                .into()
        }
    }
}

/// The arbitrary-axis rule for a 2D entity's coordinates: with the normal
/// (0, 0, -1) its x axis is mirrored; other tilted normals put it out of
/// the XY plane.
fn ocs(normal: &dxf::Vector) -> Option<Affine> {
    let (x, y, z) = (normal.x, normal.y, normal.z);
    if x.abs() < 1e-9 && y.abs() < 1e-9 {
        if z > 0.0 {
            Some(IDENTITY)
        } else {
            Some([-1.0, 0.0, 0.0, 1.0, 0.0, 0.0])
        }
    } else {
        None
    }
}

#[allow(clippy::too_many_arguments)]
fn entity(
    e: &Entity,
    t: &Affine,
    blocks: &HashMap<&str, &dxf::Block>,
    depth: usize,
    via: Option<&str>,
    tol_mm: f64,
    budget: &mut usize,
    d: &mut Drawing,
) {
    if *budget == 0 {
        d.skip("entities beyond the expansion limit of 250,000");
        return;
    }
    if !d.room(0) {
        return;
    }
    *budget -= 1;
    let kind = name(&e.specific);
    let handle = format!("{:X}", e.common.handle.0);
    let layer = e.common.layer.clone();
    let source = |d: &mut Drawing| {
        d.source(Source {
            what: format!(
                "{kind} handle {handle} on layer {layer:?}{}",
                via.map(|b| format!(" in block {b:?}")).unwrap_or_default()
            ),
            layer: Some(layer.clone()),
            names: vec![layer.clone(), handle.clone()],
            filled: false,
            stroked: true,
        })
    };
    // Map OCS points to mm and say which are interior curve points.
    let emit = |pts: Vec<P>, interior: &[bool], closed: bool, m: &Affine, d: &mut Drawing| {
        let pts: Vec<P> = pts.iter().map(|p| apply(m, *p)).collect();
        let curve: Vec<P> = pts
            .iter()
            .zip(interior)
            .filter(|(_, i)| **i)
            .map(|(p, _)| *p)
            .collect();
        d.curve(&curve);
        let s = source(d);
        d.add(pts, closed, s);
    };
    // The tolerance in the entity's own units.
    let det = (t[0] * t[3] - t[1] * t[2]).abs().sqrt();
    let tol = tol_mm / det.max(1e-12);
    match &e.specific {
        EntityType::Line(l) => emit(
            vec![[l.p1.x, l.p1.y], [l.p2.x, l.p2.y]],
            &[false, false],
            false,
            t,
            d,
        ),
        EntityType::Circle(c) => {
            let Some(m) = ocs(&c.normal) else {
                return d.skip("entities not in the XY plane");
            };
            if c.radius.is_nan() || c.radius <= 0.0 {
                return d.skip("circles of zero radius");
            }
            let mut v = vec![[c.center.x + c.radius, c.center.y]];
            flatten::arc(
                &mut v,
                [c.center.x, c.center.y],
                c.radius,
                0.0,
                std::f64::consts::TAU,
                tol,
            );
            v.pop();
            let interior = vec![true; v.len()];
            emit(v, &interior, true, &compose(t, &m), d);
        }
        EntityType::Arc(a) => {
            let Some(m) = ocs(&a.normal) else {
                return d.skip("entities not in the XY plane");
            };
            let (s0, s1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
            let mut sweep = (s1 - s0).rem_euclid(std::f64::consts::TAU);
            if sweep == 0.0 {
                sweep = std::f64::consts::TAU;
            }
            let c = [a.center.x, a.center.y];
            let mut v = vec![[c[0] + a.radius * s0.cos(), c[1] + a.radius * s0.sin()]];
            flatten::arc(&mut v, c, a.radius, s0, sweep, tol);
            let mut interior = vec![true; v.len()];
            interior[0] = false;
            let n = interior.len();
            interior[n - 1] = false;
            emit(v, &interior, false, &compose(t, &m), d);
        }
        EntityType::Ellipse(el) => {
            if el.normal.x.abs() > 1e-9 || el.normal.y.abs() > 1e-9 {
                return d.skip("entities not in the XY plane");
            }
            let c = [el.center.x, el.center.y];
            let major = [el.major_axis.x, el.major_axis.y];
            let ratio = el.minor_axis_ratio;
            if !(major[0].hypot(major[1]) > 0.0 && ratio > 0.0 && ratio.is_finite()) {
                return d.skip("degenerate ellipses");
            }
            // The minor axis is the normal cross the major axis: seen from
            // below (normal -z) the parameter runs clockwise.
            let sign = if el.normal.z < 0.0 { -1.0 } else { 1.0 };
            let minor = [-major[1] * ratio * sign, major[0] * ratio * sign];
            let (t0, mut t1) = (el.start_parameter, el.end_parameter);
            if !(t0.is_finite() && t1.is_finite()) {
                return d.skip("degenerate ellipses");
            }
            // The sweep in (0, 2π] (adding 2π until t1 passes t0 never ends
            // for a start of 1e300: found by the fuzzer). A full ellipse is
            // written 0 to 2π.
            let tau = std::f64::consts::TAU;
            let raw = t1 - t0;
            let mut sweep = raw.rem_euclid(tau);
            if sweep <= 1e-12 || (raw - tau).abs() < 1e-9 {
                sweep = tau;
            }
            let t0 = t0.rem_euclid(tau);
            t1 = t0 + sweep;
            let full = (sweep - tau).abs() < 1e-9;
            let at = |t: f64| {
                [
                    c[0] + major[0] * t.cos() + minor[0] * t.sin(),
                    c[1] + major[1] * t.cos() + minor[1] * t.sin(),
                ]
            };
            let mut v = vec![at(t0)];
            flatten::ellipse(&mut v, c, major, minor, t0, t1, tol);
            if full {
                v.pop();
            }
            let mut interior = vec![true; v.len()];
            if !full {
                interior[0] = false;
                let n = interior.len();
                interior[n - 1] = false;
            }
            emit(v, &interior, full, t, d);
        }
        EntityType::LwPolyline(p) => {
            let Some(m) = ocs(&p.extrusion_direction) else {
                return d.skip("entities not in the XY plane");
            };
            let v: Vec<(P, f64)> = p.vertices.iter().map(|v| ([v.x, v.y], v.bulge)).collect();
            poly(&v, p.is_closed(), tol, &compose(t, &m), &emit, d);
        }
        EntityType::Polyline(p) => {
            if p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                return d.skip("polygon and polyface meshes");
            }
            let Some(m) = ocs(&p.normal) else {
                return d.skip("entities not in the XY plane");
            };
            let v: Vec<(P, f64)> = p
                .vertices()
                .map(|v| ([v.location.x, v.location.y], v.bulge))
                .collect();
            poly(&v, p.is_closed(), tol, &compose(t, &m), &emit, d);
        }
        EntityType::Spline(s) => {
            let closed = s.is_closed();
            let cp: Vec<P> = s.control_points.iter().map(|p| [p.x, p.y]).collect();
            let p = usize::try_from(s.degree_of_curve).unwrap_or(0);
            let mut v = Vec::new();
            let start = if cp.len() > p && p > 0 {
                flatten::nurbs(&mut v, &cp, &s.weight_values, &s.knot_values, p, tol)
            } else {
                None
            };
            let (mut v, fit) = match start {
                Some(st) => {
                    v.insert(0, st);
                    (v, false)
                }
                None if s.fit_points.len() >= 2 => {
                    (s.fit_points.iter().map(|p| [p.x, p.y]).collect(), true)
                }
                None => return d.skip("splines without usable control or fit points"),
            };
            if fit {
                d.notes.push(format!(
                    "SPLINE handle {handle}: no control points, drawn through its {} fit points as straight segments",
                    v.len()
                ));
            }
            let ends_meet = v.len() > 2 && v[0] == v[v.len() - 1];
            if closed && ends_meet {
                v.pop();
            }
            let mut interior = vec![!fit; v.len()];
            if !(closed || ends_meet || interior.is_empty()) {
                interior[0] = false;
                let n = interior.len();
                interior[n - 1] = false;
            }
            emit(v, &interior, closed || ends_meet, t, d);
        }
        EntityType::Insert(ins) => {
            if depth >= MAX_NESTING {
                return d.skip("block references nested deeper than 16");
            }
            let Some(b) = blocks.get(ins.name.as_str()) else {
                return d.skip(format!("references to missing blocks ({})", ins.name));
            };
            let Some(m) = ocs(&ins.extrusion_direction) else {
                return d.skip("entities not in the XY plane");
            };
            let (sx, sy) = (
                if ins.x_scale_factor == 0.0 {
                    1.0
                } else {
                    ins.x_scale_factor
                },
                if ins.y_scale_factor == 0.0 {
                    1.0
                } else {
                    ins.y_scale_factor
                },
            );
            let (s, c) = ins.rotation.to_radians().sin_cos();
            let cols = ins.column_count.max(1) as usize;
            let rows = ins.row_count.max(1) as usize;
            let base = [b.base_point.x, b.base_point.y];
            for r in 0..rows {
                for col in 0..cols {
                    // Array offsets are along the rotated axes.
                    let (ox, oy) = (col as f64 * ins.column_spacing, r as f64 * ins.row_spacing);
                    let at = [
                        ins.location.x + c * ox - s * oy,
                        ins.location.y + s * ox + c * oy,
                    ];
                    let local: Affine = [
                        c * sx,
                        s * sx,
                        -s * sy,
                        c * sy,
                        at[0] - (c * sx * base[0] - s * sy * base[1]),
                        at[1] - (s * sx * base[0] + c * sy * base[1]),
                    ];
                    let m2 = compose(t, &compose(&m, &local));
                    for be in &b.entities {
                        entity(
                            be,
                            &m2,
                            blocks,
                            depth + 1,
                            Some(&ins.name),
                            tol_mm,
                            budget,
                            d,
                        );
                    }
                }
            }
        }
        other => d.skip(name(other).into_owned()),
    }
}

type Emit<'a> = dyn Fn(Vec<P>, &[bool], bool, &Affine, &mut Drawing) + 'a;

fn poly(v: &[(P, f64)], closed: bool, tol: f64, m: &Affine, emit: &Emit, d: &mut Drawing) {
    if v.len() < 2 {
        return d.skip("polylines of fewer than two vertices");
    }
    let mut out = vec![v[0].0];
    let mut interior = vec![false];
    let n = v.len();
    let segs = if closed { n } else { n - 1 };
    for i in 0..segs {
        if !d.room(out.len()) {
            return;
        }
        let (p, b) = v[i];
        let q = v[(i + 1) % n].0;
        let before = out.len();
        flatten::bulge(&mut out, p, q, b, tol);
        let added = out.len() - before;
        interior.extend((0..added).map(|k| k + 1 < added));
    }
    if closed {
        out.pop();
        interior.pop();
    }
    emit(out, &interior, closed, m, d);
}
