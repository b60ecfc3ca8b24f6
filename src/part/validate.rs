//! Polygon validation: finiteness, repeated and collinear vertices, area,
//! self-intersection, and the center-inside-hull test.

use nalgebra::Point2;

use crate::geom::grid::{Box2, BoxGrid, EMPTY_BOX, overlap, union};
use crate::geom::polygon::{
    REL_TOL, all_collinear, area_centroid, bbox_diag, cross, find_self_intersection, inside,
    segments_meet, signed_area,
};
use thiserror::Error;

/// Coordinates beyond this magnitude are rejected: the geometry would lose
/// precision (f64 has ~16 significant digits; tolerances here are relative
/// to 1e-12).
pub const MAX_COORD: f64 = 1e9;

/// What is wrong with a part's geometry. Vertex indices are in the order the
/// vertices were given.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// Fewer than three vertices.
    #[error("a part needs at least 3 vertices, found {count}")]
    TooFewVertices { count: usize },
    /// A coordinate is NaN or infinite.
    #[error("vertex {index} has a coordinate that is not a finite number")]
    NotFinite { index: usize },
    /// A coordinate is too large for the geometry to stay precise.
    #[error("vertex {index} has a coordinate of magnitude {value:e}, beyond the limit of 1e9")]
    TooLarge { index: usize, value: f64 },
    /// Two consecutive vertices coincide.
    #[error("vertex {index} repeats vertex {previous}")]
    RepeatedVertex { index: usize, previous: usize },
    /// All vertices lie on one line.
    #[error("all vertices are collinear: the part has no area")]
    Collinear,
    /// The outline doubles back on itself along a line at this vertex.
    #[error("the outline doubles back on itself at vertex {index}")]
    Spike { index: usize },
    /// The area is zero or negligible.
    #[error("the outline encloses (almost) no area: {area:e}")]
    ZeroArea { area: f64 },
    /// Two edges cross or touch.
    #[error(
        "the outline intersects itself: edge {a} (vertex {a} to the next) meets edge {b} (vertex {b} to the next)"
    )]
    SelfIntersecting { a: usize, b: usize },
    /// The center is not strictly inside the convex hull.
    #[error(
        "the center of friction ({x}, {y}) is not strictly inside the part's convex hull: no stable rest exists"
    )]
    CenterOutside { x: f64, y: f64 },
    /// A hole is not a valid polygon.
    #[error("hole {hole} is not a valid outline: {why}")]
    BadHole { hole: usize, why: String },
    /// A hole is not strictly inside the outline, or crosses it or another hole.
    #[error("hole {hole} is not strictly inside the outline, or crosses it or another hole")]
    HoleOutside { hole: usize },
    /// The center is not finite or too large.
    #[error("the center of friction is not a finite number within 1e9")]
    CenterNotFinite,
}

pub(crate) fn check_coord(x: f64, y: f64) -> Result<(), f64> {
    if !x.is_finite() || !y.is_finite() {
        return Err(f64::NAN);
    }
    let m = x.abs().max(y.abs());
    if m > MAX_COORD { Err(m) } else { Ok(()) }
}

/// Validate raw vertices; return the CCW outline with collinear runs merged,
/// and its area centroid.
pub(crate) fn validate_outline(
    raw: &[[f64; 2]],
) -> Result<(Vec<Point2<f64>>, Point2<f64>), GeometryError> {
    for (i, [x, y]) in raw.iter().enumerate() {
        match check_coord(*x, *y) {
            Ok(()) => {}
            Err(m) if m.is_nan() => return Err(GeometryError::NotFinite { index: i }),
            Err(m) => return Err(GeometryError::TooLarge { index: i, value: m }),
        }
    }
    let n = raw.len();
    if n < 3 {
        return Err(GeometryError::TooFewVertices { count: n });
    }
    let pts: Vec<Point2<f64>> = raw.iter().map(|[x, y]| Point2::new(*x, *y)).collect();
    let scale = bbox_diag(&pts);
    for i in 0..n {
        let j = (i + 1) % n;
        if (pts[j] - pts[i]).norm() <= REL_TOL * scale {
            let (index, previous) = if j == 0 { (i, 0) } else { (j, i) };
            return Err(GeometryError::RepeatedVertex { index, previous });
        }
    }
    // Merge collinear consecutive vertices; a vertex where the outline turns
    // back along the same line is a degenerate self-overlap.
    // In passes, each linear in the vertices (removing one at a time and
    // starting over is quadratic: a flattened curve of 500,000 nearly
    // collinear points never finished).
    let mut keep: Vec<usize> = (0..n).collect();
    loop {
        let m = keep.len();
        if m < 3 {
            return Err(GeometryError::Collinear);
        }
        let mut out: Vec<usize> = Vec::with_capacity(m);
        for k in 0..m {
            let a = pts[out.last().copied().unwrap_or(keep[(k + m - 1) % m])];
            let b = pts[keep[k]];
            let c = pts[keep[(k + 1) % m]];
            let (u, v) = (b - a, c - b);
            if cross(u, v).abs() <= REL_TOL * u.norm() * v.norm() {
                if u.dot(&v) < 0.0 {
                    if keep.len() == 3 || all_collinear(&pts) {
                        return Err(GeometryError::Collinear);
                    }
                    return Err(GeometryError::Spike { index: keep[k] });
                }
                continue;
            }
            out.push(keep[k]);
        }
        let done = out.len() == m;
        keep = out;
        if done {
            break;
        }
    }
    let mut outline: Vec<Point2<f64>> = keep.iter().map(|&i| pts[i]).collect();
    if let Some((a, b)) = find_self_intersection(&outline) {
        return Err(GeometryError::SelfIntersecting {
            a: keep[a],
            b: keep[b],
        });
    }
    let area = signed_area(&outline);
    if area.abs() <= 1e-9 * scale * scale {
        return Err(GeometryError::ZeroArea { area: area.abs() });
    }
    let centroid = area_centroid(&outline).ok_or(GeometryError::ZeroArea { area: 0.0 })?;
    if area < 0.0 {
        outline.reverse();
    }
    Ok((outline, centroid))
}

/// Check a hole against the outline and the holes before it: strictly
/// inside the outline, outside the other holes, no edges crossing or
/// touching.
fn box_of(pts: &[Point2<f64>]) -> Box2 {
    pts.iter()
        .fold(EMPTY_BOX, |b, p| union(b, [p.x, p.y, p.x, p.y]))
}

/// Checks holes one by one against the outline and the holes before them,
/// in about linear time: edges and holes are filed in grids of cells
/// ([`BoxGrid`]), so a hole is tested only against what lies near it (a
/// perforated plate of 20,000 holes is checked in a fraction of a second,
/// not hours).
pub(crate) struct HoleChecker<'a> {
    outline: &'a [Point2<f64>],
    edges: BoxGrid,
    holes: Vec<(Vec<Point2<f64>>, Box2)>,
    hole_grid: BoxGrid,
}

impl<'a> HoleChecker<'a> {
    pub(crate) fn new(outline: &'a [Point2<f64>], holes: usize) -> Self {
        let bounds = box_of(outline);
        let items = holes + outline.len() / 4;
        let mut edges = BoxGrid::new(bounds, items);
        for i in 0..outline.len() {
            edges.insert(i, &box_of(&[outline[i], outline[(i + 1) % outline.len()]]));
        }
        HoleChecker {
            outline,
            edges,
            holes: Vec::new(),
            hole_grid: BoxGrid::new(bounds, items),
        }
    }

    /// Add hole `k`: strictly inside the outline, crossing neither it nor
    /// an earlier hole, not inside or around one.
    pub(crate) fn add(&mut self, hole: Vec<Point2<f64>>, k: usize) -> Result<(), GeometryError> {
        let bad = Err(GeometryError::HoleOutside { hole: k });
        let b = box_of(&hole);
        fn edges(p: &[Point2<f64>]) -> impl Iterator<Item = (Point2<f64>, Point2<f64>)> + '_ {
            (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()]))
        }
        let meets = |p: &[Point2<f64>], a: Point2<f64>, c: Point2<f64>| {
            edges(p).any(|(x, y)| segments_meet(x, y, a, c))
        };
        // With no edges meeting, one vertex decides inside or outside.
        if !inside(self.outline, hole[0]) {
            return bad;
        }
        let n = self.outline.len();
        for i in self.edges.near(&b) {
            let (a, c) = (self.outline[i], self.outline[(i + 1) % n]);
            if overlap(&b, &box_of(&[a, c])) && meets(&hole, a, c) {
                return bad;
            }
        }
        for j in self.hole_grid.near(&b) {
            let (o, ob) = &self.holes[j];
            if !overlap(&b, ob) {
                continue;
            }
            if edges(o).any(|(x, y)| meets(&hole, x, y))
                || inside(&hole, o[0])
                || inside(o, hole[0])
            {
                return bad;
            }
        }
        self.hole_grid.insert(self.holes.len(), &b);
        self.holes.push((hole, b));
        Ok(())
    }
}

/// Check that `c` lies strictly inside the convex hull of the outline.
pub(crate) fn check_center_inside(
    outline: &[Point2<f64>],
    c: Point2<f64>,
) -> Result<(), GeometryError> {
    let hull = crate::geom::hull::convex_hull(outline);
    let n = hull.len();
    let scale = bbox_diag(outline);
    for i in 0..n {
        let a = hull[i];
        let b = hull[(i + 1) % n];
        let e = b - a;
        // Distance of c to the left of edge a->b (inside for a CCW hull).
        let dist = cross(e, c - a) / e.norm();
        if dist <= 1e-9 * scale {
            return Err(GeometryError::CenterOutside { x: c.x, y: c.y });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(pts: &[[f64; 2]]) -> Result<(Vec<Point2<f64>>, Point2<f64>), GeometryError> {
        validate_outline(pts)
    }

    #[test]
    fn accepts_a_triangle_in_either_winding() {
        let (o, c) = v(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]]).unwrap();
        assert!(signed_area(&o) > 0.0);
        assert!((c - Point2::new(20.0, 10.0)).norm() < 1e-12);
        let (o2, c2) = v(&[[0.0, 30.0], [60.0, 0.0], [0.0, 0.0]]).unwrap();
        assert!(signed_area(&o2) > 0.0);
        assert!((c2 - c).norm() < 1e-12);
    }

    #[test]
    fn merges_collinear_vertices() {
        let (o, _) = v(&[[0.0, 0.0], [30.0, 0.0], [60.0, 0.0], [0.0, 30.0]]).unwrap();
        assert_eq!(o.len(), 3);
    }

    #[test]
    fn rejects_bad_outlines() {
        assert_eq!(
            v(&[[0.0, 0.0], [1.0, 0.0]]),
            Err(GeometryError::TooFewVertices { count: 2 })
        );
        assert_eq!(
            v(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]]),
            Err(GeometryError::NotFinite { index: 1 })
        );
        assert!(matches!(
            v(&[[0.0, 0.0], [2e9, 0.0], [0.0, 1.0]]),
            Err(GeometryError::TooLarge { index: 1, .. })
        ));
        assert_eq!(
            v(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(GeometryError::RepeatedVertex {
                index: 2,
                previous: 1
            })
        );
        assert_eq!(
            v(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]),
            Err(GeometryError::RepeatedVertex {
                index: 3,
                previous: 0
            })
        );
        assert_eq!(
            v(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]),
            Err(GeometryError::Collinear)
        );
        // A bow tie: edges 0 and 2 cross.
        assert_eq!(
            v(&[[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]]),
            Err(GeometryError::SelfIntersecting { a: 0, b: 2 })
        );
        // Touching: vertex 4 lies on edge 1.
        assert!(matches!(
            v(&[
                [0.0, 0.0],
                [10.0, 0.0],
                [10.0, 10.0],
                [0.0, 10.0],
                [10.0, 5.0],
                [0.0, 5.0]
            ]),
            Err(GeometryError::SelfIntersecting { .. })
        ));
        assert!(matches!(
            v(&[[0.0, 0.0], [1.0, 0.0], [0.5, 1e-11]]),
            Err(GeometryError::ZeroArea { .. })
        ));
    }

    #[test]
    fn spike_is_rejected() {
        assert!(matches!(
            v(&[[0.0, 0.0], [10.0, 0.0], [5.0, 0.0], [0.0, 10.0]]),
            Err(GeometryError::Spike { index: 1 })
        ));
    }

    #[test]
    fn center_must_be_inside_hull() {
        let (o, _) = v(&[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]]).unwrap();
        assert!(check_center_inside(&o, Point2::new(20.0, 10.0)).is_ok());
        assert!(check_center_inside(&o, Point2::new(30.0, 0.0)).is_err());
        assert!(check_center_inside(&o, Point2::new(-1.0, 5.0)).is_err());
    }

    #[test]
    fn centroid_of_l_shape_is_not_the_hulls() {
        let l = [
            [0.0, 0.0],
            [40.0, 0.0],
            [40.0, 10.0],
            [10.0, 10.0],
            [10.0, 40.0],
            [0.0, 40.0],
        ];
        let (_, c) = v(&l).unwrap();
        // Two rectangles: 40x10 at (20,5) area 400, 10x30 at (5,25) area 300.
        let expect = Point2::new(
            (20.0 * 400.0 + 5.0 * 300.0) / 700.0,
            (5.0 * 400.0 + 25.0 * 300.0) / 700.0,
        );
        assert!((c - expect).norm() < 1e-9);
    }
}
