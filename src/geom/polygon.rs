//! Planar polygons: area, centroid, point-in-polygon, segment tests and the
//! self-intersection sweep. Pure geometry, used by part validation and
//! import.

use nalgebra::{Point2, Vector2};

/// Relative tolerance for collinearity (of the segment lengths).
pub const REL_TOL: f64 = 1e-12;

/// The z component of `a x b`.
pub fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Signed area by the shoelace formula (relative to the first vertex, for
/// precision).
pub fn signed_area(pts: &[Point2<f64>]) -> f64 {
    let Some(o) = pts.first() else { return 0.0 };
    let n = pts.len();
    let mut s = 0.0;
    for i in 0..n {
        let a = pts[i] - o;
        let b = pts[(i + 1) % n] - o;
        s += cross(a, b);
    }
    s / 2.0
}

/// Area centroid of a simple polygon (either winding).
pub fn area_centroid(pts: &[Point2<f64>]) -> Option<Point2<f64>> {
    let o = *pts.first()?;
    let n = pts.len();
    let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = pts[i] - o;
        let q = pts[(i + 1) % n] - o;
        let w = cross(p, q);
        a2 += w;
        cx += (p.x + q.x) * w;
        cy += (p.y + q.y) * w;
    }
    if a2 == 0.0 {
        return None;
    }
    Some(Point2::new(o.x + cx / (3.0 * a2), o.y + cy / (3.0 * a2)))
}

/// Diagonal of the bounding box of `pts`.
pub fn bbox_diag(pts: &[Point2<f64>]) -> f64 {
    let (mut lo, mut hi) = (
        Vector2::repeat(f64::INFINITY),
        Vector2::repeat(f64::NEG_INFINITY),
    );
    for p in pts {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    (hi - lo).norm()
}

/// Whether every point lies on one line.
pub fn all_collinear(pts: &[Point2<f64>]) -> bool {
    let Some(&a) = pts.first() else { return true };
    let Some(&b) = pts.iter().max_by(|p, q| {
        (**p - a)
            .norm_squared()
            .total_cmp(&(**q - a).norm_squared())
    }) else {
        return true;
    };
    let u = b - a;
    pts.iter()
        .all(|p| cross(u, p - a).abs() <= REL_TOL * u.norm_squared().max(f64::MIN_POSITIVE))
}

/// Orientation of `c` relative to the line `a -> b`, with a tolerance
/// relative to the segment lengths: `0` means collinear.
pub fn orient(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> i8 {
    let u = b - a;
    let v = c - a;
    let x = cross(u, v);
    let tol = REL_TOL * u.norm() * v.norm();
    if x > tol {
        1
    } else if x < -tol {
        -1
    } else {
        0
    }
}

/// Whether `p`, known to be on the line of `a b`, lies within its box.
pub fn on_segment(a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether two closed segments share any point.
pub fn segments_meet(p1: Point2<f64>, p2: Point2<f64>, q1: Point2<f64>, q2: Point2<f64>) -> bool {
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if d1 * d2 < 0 && d3 * d4 < 0 {
        return true;
    }
    (d1 == 0 && on_segment(q1, q2, p1))
        || (d2 == 0 && on_segment(q1, q2, p2))
        || (d3 == 0 && on_segment(p1, p2, q1))
        || (d4 == 0 && on_segment(p1, p2, q2))
}

/// Find two non-adjacent edges that cross or touch (edge `i` runs from vertex
/// `i` to `i + 1`). A sweep over x: edges sorted by their left end, each
/// compared only with edges whose x-extent overlaps it. Adjacent edges may
/// share only their common vertex, which the collinear merge already ensures.
pub fn find_self_intersection(pts: &[Point2<f64>]) -> Option<(usize, usize)> {
    let n = pts.len();
    let seg = |i: usize| (pts[i], pts[(i + 1) % n]);
    let mut order: Vec<(f64, f64, usize)> = (0..n)
        .map(|i| {
            let (a, b) = seg(i);
            (a.x.min(b.x), a.x.max(b.x), i)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut found: Option<(usize, usize)> = None;
    for (k, &(_, xmax, i)) in order.iter().enumerate() {
        for &(xmin2, _, j) in &order[k + 1..] {
            if xmin2 > xmax {
                break;
            }
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                continue;
            }
            let (a, b) = seg(i);
            let (c, d) = seg(j);
            let (ylo1, yhi1) = (a.y.min(b.y), a.y.max(b.y));
            let (ylo2, yhi2) = (c.y.min(d.y), c.y.max(d.y));
            if ylo2 > yhi1 || ylo1 > yhi2 {
                continue;
            }
            if segments_meet(a, b, c, d) {
                let pair = (i.min(j), i.max(j));
                // Report the first crossing in outline order, deterministically.
                if found.is_none_or(|f| pair < f) {
                    found = Some(pair);
                }
            }
        }
    }
    found
}

/// Whether `p` is inside the polygon `poly` (even-odd rule).
pub fn inside(poly: &[Point2<f64>], p: Point2<f64>) -> bool {
    let n = poly.len();
    let mut c = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
}
