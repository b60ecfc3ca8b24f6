//! Convex hull (Andrew's monotone chain), CCW, collinear points dropped.
//!
//! DOMAIN.md ("Radius function"): only the hull matters for contact with a
//! straight fence.

use nalgebra::Point2;

/// The convex hull of `pts`, CCW, starting at the lexicographically smallest
/// point `(x, then y)`, with no three consecutive vertices collinear.
/// Returns fewer than 3 points only for degenerate input.
pub fn convex_hull(pts: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut p: Vec<Point2<f64>> = pts.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let turn = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| {
        let u = a - o;
        let v = b - o;
        let x = u.x * v.y - u.y * v.x;
        // Relative tolerance: near-collinear hull points are dropped.
        x > 1e-12 * u.norm() * v.norm()
    };
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * p.len());
    for q in p.iter() {
        while hull.len() >= 2 && !turn(&hull[hull.len() - 2], &hull[hull.len() - 1], q) {
            hull.pop();
        }
        hull.push(*q);
    }
    let lower = hull.len() + 1;
    for q in p.iter().rev().skip(1) {
        while hull.len() >= lower && !turn(&hull[hull.len() - 2], &hull[hull.len() - 1], q) {
            hull.pop();
        }
        hull.push(*q);
    }
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_l_shape() {
        let pts: Vec<Point2<f64>> = [
            [0.0, 0.0],
            [40.0, 0.0],
            [40.0, 10.0],
            [10.0, 10.0],
            [10.0, 40.0],
            [0.0, 40.0],
        ]
        .iter()
        .map(|[x, y]| Point2::new(*x, *y))
        .collect();
        let h = convex_hull(&pts);
        let expect = [
            [0.0, 0.0],
            [40.0, 0.0],
            [40.0, 10.0],
            [10.0, 40.0],
            [0.0, 40.0],
        ];
        assert_eq!(h.len(), expect.len());
        for (a, b) in h.iter().zip(expect.iter()) {
            assert_eq!([a.x, a.y], *b);
        }
    }

    #[test]
    fn drops_collinear_and_interior_points() {
        let pts: Vec<Point2<f64>> = [
            [0.0, 0.0],
            [5.0, 0.0],
            [10.0, 0.0],
            [10.0, 10.0],
            [5.0, 5.0],
            [0.0, 10.0],
        ]
        .iter()
        .map(|[x, y]| Point2::new(*x, *y))
        .collect();
        assert_eq!(convex_hull(&pts).len(), 4);
    }
}
