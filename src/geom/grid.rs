//! Axis-aligned boxes filed in a grid of cells, for finding what lies near
//! a box or a point without looking at everything: part validation checks
//! each hole only against the edges and holes near it, the importer nests
//! each loop only among the loops around it. Both stay near-linear on a
//! perforated plate of 20,000 holes.

use std::collections::HashMap;

/// A box `[x0, y0, x1, y1]`.
pub type Box2 = [f64; 4];

/// The empty box, for folding with [`union`].
pub const EMPTY_BOX: Box2 = [
    f64::INFINITY,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NEG_INFINITY,
];

/// The smallest box holding both.
pub fn union(a: Box2, b: Box2) -> Box2 {
    [
        a[0].min(b[0]),
        a[1].min(b[1]),
        a[2].max(b[2]),
        a[3].max(b[3]),
    ]
}

/// Whether two boxes meet (touching counts).
pub fn overlap(a: &Box2, b: &Box2) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

/// Most cells one box is filed under; a larger box goes in one list that
/// every query sees, and a query box that large sees everything.
const MAX_CELLS: i64 = 64;

/// Boxes with ids `0, 1, 2, ...` filed by the cells they cover.
pub struct BoxGrid {
    origin: [f64; 2],
    cell: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
    big: Vec<usize>,
    /// One past the largest id inserted.
    len: usize,
}

impl BoxGrid {
    /// A grid over `bounds` sized for about `items` boxes (about one a cell).
    pub fn new(bounds: Box2, items: usize) -> BoxGrid {
        let size = (bounds[2] - bounds[0]).max(bounds[3] - bounds[1]);
        let per_side = (items as f64).sqrt().ceil().clamp(1.0, 4096.0);
        BoxGrid {
            origin: if bounds[0].is_finite() && bounds[1].is_finite() {
                [bounds[0], bounds[1]]
            } else {
                [0.0, 0.0]
            },
            cell: if size.is_finite() && size > 0.0 {
                size / per_side
            } else {
                1.0
            },
            cells: HashMap::new(),
            big: Vec::new(),
            len: 0,
        }
    }

    fn at(&self, x: f64, y: f64) -> (i64, i64) {
        // Float to int casts saturate: huge coordinates stay in range.
        (
            ((x - self.origin[0]) / self.cell).floor() as i64,
            ((y - self.origin[1]) / self.cell).floor() as i64,
        )
    }

    /// The cells `b` covers, unless there are more than [`MAX_CELLS`].
    fn span(&self, b: &Box2) -> Option<[i64; 4]> {
        let (x0, y0) = self.at(b[0], b[1]);
        let (x1, y1) = self.at(b[2], b[3]);
        let n = x1
            .saturating_sub(x0)
            .saturating_add(1)
            .saturating_mul(y1.saturating_sub(y0).saturating_add(1));
        (n <= MAX_CELLS).then_some([x0, y0, x1, y1])
    }

    /// File box `b` as `id`.
    pub fn insert(&mut self, id: usize, b: &Box2) {
        self.len = self.len.max(id + 1);
        match self.span(b) {
            Some([x0, y0, x1, y1]) => {
                for x in x0..=x1 {
                    for y in y0..=y1 {
                        self.cells.entry((x, y)).or_default().push(id);
                    }
                }
            }
            None => self.big.push(id),
        }
    }

    /// The ids whose boxes may meet `b` (sorted, each once).
    pub fn near(&self, b: &Box2) -> Vec<usize> {
        let Some([x0, y0, x1, y1]) = self.span(b) else {
            return (0..self.len).collect();
        };
        let mut v: Vec<usize> = (x0..=x1)
            .flat_map(|x| (y0..=y1).map(move |y| (x, y)))
            .filter_map(|k| self.cells.get(&k))
            .flatten()
            .chain(self.big.iter())
            .copied()
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// The ids whose boxes may hold `p`.
    pub fn around(&self, p: [f64; 2]) -> impl Iterator<Item = usize> + '_ {
        self.cells
            .get(&self.at(p[0], p[1]))
            .into_iter()
            .flatten()
            .chain(self.big.iter())
            .copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_query_finds_every_box_that_meets_it() {
        // Against the plain scan, on boxes of all sizes (some filed as big).
        let mut g = crate::part::samples::Lcg::new(3);
        let boxes: Vec<Box2> = (0..400)
            .map(|_| {
                let (x, y) = (g.next_f64() * 100.0, g.next_f64() * 100.0);
                let s = if g.next_f64() < 0.05 { 80.0 } else { 3.0 };
                [x, y, x + s * g.next_f64(), y + s * g.next_f64()]
            })
            .collect();
        let mut grid = BoxGrid::new(boxes.iter().fold(EMPTY_BOX, |a, b| union(a, *b)), 400);
        for (i, b) in boxes.iter().enumerate() {
            grid.insert(i, b);
        }
        for _ in 0..200 {
            let (x, y) = (g.next_f64() * 110.0 - 5.0, g.next_f64() * 110.0 - 5.0);
            let q = [x, y, x + 10.0 * g.next_f64(), y + 10.0 * g.next_f64()];
            let near = grid.near(&q);
            for (i, b) in boxes.iter().enumerate() {
                if overlap(b, &q) {
                    assert!(near.binary_search(&i).is_ok(), "box {i} missed");
                }
            }
            let p = [x, y];
            let around: Vec<usize> = grid.around(p).collect();
            for (i, b) in boxes.iter().enumerate() {
                if overlap(b, &[x, y, x, y]) {
                    assert!(around.contains(&i), "box {i} holds {p:?}");
                }
            }
        }
    }
}
