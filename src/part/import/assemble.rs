//! From the pieces of a drawing to candidate parts, shared by SVG and DXF:
//! duplicates removed, open pieces joined end to end into loops, points
//! closer than the tolerance snapped, micro-loops dropped, loops nested
//! into outlines and holes (the inner circle of a counterbore dropped), and
//! every cleaning step counted so the user is told what was done.

use std::collections::{BTreeMap, HashMap, HashSet};

use super::flatten::P;
use crate::geom::grid::{BoxGrid, EMPTY_BOX, union};

/// Where a piece of geometry came from, for messages and for picking.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Source {
    /// How to find it in the source file: `<path id="rim"> at line 12`,
    /// `LWPOLYLINE handle 2F on layer "CUT"`.
    pub what: String,
    /// The layer (DXF layer, SVG group id or Inkscape label nearest to it).
    pub layer: Option<String>,
    /// Names `--id` and `--layer` match: the element's id, its groups' ids
    /// and labels, the DXF handle and layer.
    pub names: Vec<String>,
    /// Painted with a fill (SVG).
    pub filled: bool,
    /// Painted with a stroke (SVG; DXF geometry counts as stroked).
    pub stroked: bool,
}

/// One polyline of the drawing, in mm (y up).
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub pts: Vec<P>,
    pub closed: bool,
    pub src: usize,
}

/// What a reader found in a file.
#[derive(Debug, Clone, Default)]
pub struct Drawing {
    pub pieces: Vec<Piece>,
    pub sources: Vec<Source>,
    /// What was not imported, by kind ("TEXT", "<image>"), counted.
    pub skipped: BTreeMap<String, usize>,
    /// Assumptions made (units, scale), said in the output.
    pub notes: Vec<String>,
    /// Interior points of flattened curves (exact coordinates): edges that
    /// touch one are chords of a curve, not edges of the real part.
    pub curve_points: HashSet<(u64, u64)>,
    /// The page (SVG viewBox) in mm, `[x0, y0, x1, y1]`.
    pub page: Option<[f64; 4]>,
    /// Points read so far; past [`MAX_DRAWING_POINTS`] the reader stops.
    pub points: usize,
}

/// Most points a drawing may flatten to (about 32 MB): a hostile or
/// mistaken drawing (a curve a kilometre long at a micrometre's tolerance)
/// is refused instead of exhausting memory.
pub const MAX_DRAWING_POINTS: usize = 2_000_000;

/// The error when a drawing is over [`MAX_DRAWING_POINTS`].
pub fn too_many_points(tol: f64) -> String {
    format!(
        "the drawing's lines and curves come to more than {MAX_DRAWING_POINTS} points at a tolerance of {tol} mm: a larger --tolerance flattens curves into fewer, and --layer or --id reads part of the drawing"
    )
}

pub(crate) fn key(p: P) -> (u64, u64) {
    (p[0].to_bits(), p[1].to_bits())
}

impl Drawing {
    pub fn source(&mut self, s: Source) -> usize {
        self.sources.push(s);
        self.sources.len() - 1
    }

    pub fn skip(&mut self, what: impl Into<String>) {
        *self.skipped.entry(what.into()).or_insert(0) += 1;
    }

    /// Add a piece; the points strictly between `from` and `to` (indices
    /// into `pts`) are marked as interior points of curves by the caller
    /// through `curve`.
    /// Whether `more` points still fit in the budget.
    pub fn room(&self, more: usize) -> bool {
        self.points.saturating_add(more) <= MAX_DRAWING_POINTS
    }

    pub fn add(&mut self, pts: Vec<P>, closed: bool, src: usize) {
        if pts.len() >= 2 && pts.iter().all(|p| p[0].is_finite() && p[1].is_finite()) {
            self.points += pts.len();
            self.pieces.push(Piece { pts, closed, src });
        } else {
            self.skip("degenerate or non-finite geometry");
        }
    }

    pub fn curve(&mut self, pts: &[P]) {
        for p in pts {
            self.curve_points.insert(key(*p));
        }
    }

    /// Keep only pieces whose source carries `name` (the `--layer`/`--id`
    /// filter); the rest are counted as on other layers.
    pub fn keep_named(&mut self, name: &str, what: &str) -> usize {
        let before = self.pieces.len();
        let sources = &self.sources;
        self.pieces
            .retain(|p| sources[p.src].names.iter().any(|n| n == name));
        let dropped = before - self.pieces.len();
        if dropped > 0 {
            *self
                .skipped
                .entry(format!("pieces not in {what} {name:?}"))
                .or_insert(0) += dropped;
        }
        self.pieces.len()
    }
}

/// A closed loop after assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct Ring {
    pub pts: Vec<P>,
    /// The sources it was built from (first is the main one).
    pub srcs: Vec<usize>,
    pub area: f64,
    pub bbox: [f64; 4],
}

impl Ring {
    fn new(pts: Vec<P>, srcs: Vec<usize>) -> Ring {
        let area = signed_area(&pts);
        let bbox = bbox(&pts);
        Ring {
            pts,
            srcs,
            area,
            bbox,
        }
    }

    pub fn width(&self) -> f64 {
        self.bbox[2] - self.bbox[0]
    }

    pub fn height(&self) -> f64 {
        self.bbox[3] - self.bbox[1]
    }

    fn extent(&self) -> f64 {
        self.width().max(self.height())
    }

    /// Center and radius when the ring is a circle within `tol`.
    fn circle(&self, tol: f64) -> Option<(P, f64)> {
        if self.pts.len() < 8 {
            return None;
        }
        let c = centroid(&self.pts, self.area)?;
        let r: Vec<f64> = self
            .pts
            .iter()
            .map(|p| (p[0] - c[0]).hypot(p[1] - c[1]))
            .collect();
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        let dev = r.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
        (dev <= (2.0 * tol).max(0.003 * mean)).then_some((c, mean))
    }
}

/// A part candidate: one outline and the loops directly inside it.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub outline: Ring,
    pub holes: Vec<Ring>,
}

impl Candidate {
    /// The area of material: the outline's less its holes'.
    pub fn area(&self) -> f64 {
        self.outline.area.abs() - self.holes.iter().map(|h| h.area.abs()).sum::<f64>()
    }
}

/// The assembled drawing: candidates (largest first) and what was cleaned.
#[derive(Debug, Clone, Default)]
pub struct Assembled {
    pub candidates: Vec<Candidate>,
    /// What cleaning did, one line a kind ("removed 12 duplicated entities").
    pub cleaned: Vec<String>,
    /// Sources of open pieces that closed no loop (construction lines,
    /// open cuts).
    pub open: Vec<usize>,
    /// Their total length (mm) and bounding box.
    pub open_length: f64,
    pub open_bbox: Option<[f64; 4]>,
}

pub fn signed_area(r: &[P]) -> f64 {
    let n = r.len();
    (0..n)
        .map(|i| {
            let (a, b) = (r[i], r[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

fn centroid(r: &[P], area: f64) -> Option<P> {
    if area.abs() < 1e-300 {
        return None;
    }
    let n = r.len();
    let (mut cx, mut cy) = (0.0, 0.0);
    for i in 0..n {
        let (a, b) = (r[i], r[(i + 1) % n]);
        let c = a[0] * b[1] - b[0] * a[1];
        cx += (a[0] + b[0]) * c;
        cy += (a[1] + b[1]) * c;
    }
    Some([cx / (6.0 * area), cy / (6.0 * area)])
}

fn bbox(r: &[P]) -> [f64; 4] {
    r.iter()
        .fold(EMPTY_BOX, |b, p| union(b, [p[0], p[1], p[0], p[1]]))
}

pub fn inside(poly: &[P], p: P) -> bool {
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

fn near(a: P, b: P, tol: f64) -> bool {
    (a[0] - b[0]).hypot(a[1] - b[1]) <= tol
}

/// Drop points closer than `tol` to the point kept before them (the first
/// of a cluster is kept, so kept points keep their exact coordinates), and
/// the closing repeat of a ring.
fn snap(pts: &[P], closed: bool, tol: f64) -> (Vec<P>, usize) {
    let mut out: Vec<P> = Vec::with_capacity(pts.len());
    let mut snapped = 0;
    for &p in pts {
        match out.last() {
            Some(&q) if near(p, q, tol) => {
                if p != q {
                    snapped += 1;
                }
            }
            _ => out.push(p),
        }
    }
    if closed {
        while out.len() > 1 && near(out[0], out[out.len() - 1], tol) {
            if out[0] != out[out.len() - 1] {
                snapped += 1;
            }
            out.pop();
        }
    }
    (out, snapped)
}

/// A direction- and start-free key of a piece, quantized to `tol`, so the
/// same geometry drawn twice is found.
fn shape_key(pts: &[P], closed: bool, tol: f64) -> Vec<(i64, i64)> {
    let q = |p: &P| ((p[0] / tol).round() as i64, (p[1] / tol).round() as i64);
    let mut v: Vec<(i64, i64)> = pts.iter().map(q).collect();
    if closed {
        // Start at the smallest point (each of them, when it repeats), in
        // both directions: the smallest sequence is the key.
        let best = |v: &[(i64, i64)]| {
            let m = v.iter().min().copied();
            // (At most eight starts: a ring whose points all quantize alike
            // would otherwise cost n rotations of n points.)
            (0..v.len())
                .filter(|&i| Some(v[i]) == m)
                .take(8)
                .map(|s| {
                    let mut r = v[s..].to_vec();
                    r.extend_from_slice(&v[..s]);
                    r
                })
                .min()
                .unwrap_or_default()
        };
        let a = best(&v);
        v.reverse();
        a.min(best(&v))
    } else {
        let mut w = v.clone();
        w.reverse();
        v.min(w)
    }
}

/// Assemble the drawing's pieces. `tol` is the join and snap tolerance
/// (mm); loops smaller than `micro` across are dropped.
pub fn assemble(d: &Drawing, tol: f64) -> Assembled {
    let micro = MICRO_LOOP_MM.max(3.0 * tol);
    let mut a = Assembled::default();
    let mut counts: BTreeMap<&'static str, usize> = BTreeMap::new();

    // 1. Duplicates (the same piece twice) are dropped; closed pieces are
    // loops, open ones are joined end to end.
    let mut seen: HashSet<Vec<(i64, i64)>> = HashSet::new();
    let mut rings: Vec<Ring> = Vec::new();
    let mut open: Vec<(Vec<P>, usize)> = Vec::new();
    for p in &d.pieces {
        let closed = p.closed || (p.pts.len() > 2 && near(p.pts[0], p.pts[p.pts.len() - 1], tol));
        let (pts, snapped) = snap(&p.pts, closed, tol);
        if pts.len() < 2 {
            *counts.entry("zero-length pieces removed").or_default() += 1;
            continue;
        }
        if !seen.insert(shape_key(&pts, closed, tol)) {
            *counts.entry("duplicated entities removed").or_default() += 1;
        } else if !closed {
            open.push((p.pts.clone(), p.src));
        } else if pts.len() >= 3 {
            *counts.entry("points snapped together").or_default() += snapped;
            rings.push(Ring::new(pts, vec![p.src]));
        } else {
            *counts.entry("zero-length pieces removed").or_default() += 1;
        }
    }
    let joined = join(open, tol);
    if joined.joined > 0 {
        *counts.entry("open pieces joined into loops").or_default() += joined.joined;
    }
    if joined.branches > 0 {
        *counts
            .entry("lines inside an outline left out (construction lines meeting it)")
            .or_default() += joined.branches;
    }
    a.open = joined.open;
    a.open_length = joined.open_length;
    a.open_bbox = joined.open_bbox;
    for (pts, srcs) in joined.rings {
        let (pts, s) = snap(&pts, true, tol);
        *counts.entry("points snapped together").or_default() += s;
        if pts.len() >= 3 {
            rings.push(Ring::new(pts, srcs));
        }
    }

    // 3. Micro-loops and loops drawn twice (within the tolerance).
    rings.retain(|r| {
        if r.extent() < micro {
            *counts.entry("micro-loops dropped").or_default() += 1;
            false
        } else if r.area.abs() <= 1e-9 * r.extent() * r.extent() {
            *counts
                .entry("loops enclosing no area (crossing themselves) dropped")
                .or_default() += 1;
            false
        } else {
            true
        }
    });
    rings.sort_by(|a, b| b.area.abs().total_cmp(&a.area.abs()));
    // Loops drawn twice have the same box within the tolerance: look for
    // them among the loops whose box corners fall in neighbouring cells.
    let mut unique: Vec<Ring> = Vec::with_capacity(rings.len());
    let mut seen_boxes: HashMap<[i64; 4], Vec<usize>> = HashMap::new();
    let q = |v: f64| (v / (2.0 * tol)).floor() as i64;
    'next: for r in rings {
        let k = r.bbox.map(q);
        for dx in 0..81 {
            let d = [dx % 3, dx / 3 % 3, dx / 9 % 3, dx / 27 % 3].map(|v| v as i64 - 1);
            let key: [i64; 4] = std::array::from_fn(|i| k[i].saturating_add(d[i]));
            for &u in seen_boxes.get(&key).into_iter().flatten() {
                let u: &Ring = &unique[u];
                if (u.area.abs() - r.area.abs()).abs() <= 1e-3 * u.area.abs() + tol * tol
                    && (0..4).all(|k| (u.bbox[k] - r.bbox[k]).abs() <= tol)
                {
                    *counts.entry("duplicated loops removed").or_default() += 1;
                    continue 'next;
                }
            }
        }
        seen_boxes.entry(k).or_default().push(unique.len());
        unique.push(r);
    }
    let rings = unique;

    // 4. Nesting: each loop's parent is the smallest loop around it (the
    // loops are sorted largest first: the last one that contains it).
    let n = rings.len();
    let mut grid = BoxGrid::new(rings.iter().fold(EMPTY_BOX, |b, r| union(b, r.bbox)), n);
    for (i, r) in rings.iter().enumerate() {
        grid.insert(i, &r.bbox);
    }
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        parent[i] = grid
            .around(rings[i].pts[0])
            .filter(|&j| j < i && contains(&rings[j], &rings[i]))
            .max();
    }
    let mut depth = vec![0usize; n];
    for i in 0..n {
        depth[i] = parent[i].map_or(0, |p| depth[p] + 1);
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, p) in parent.iter().enumerate() {
        if let Some(p) = p {
            children[*p].push(i);
        }
    }

    // 5. A page-sized frame or background with the drawing on it is not a
    // part: a rectangle the size of the page, with loops inside that come
    // from other elements, all painted differently from it (a filled
    // background behind stroked cuts, a stroked frame around filled
    // shapes). A plate as big as the page, with holes drawn like it, stays.
    let mut dropped = vec![false; n];
    if let Some(page) = d.page {
        let slack = 0.02 * (page[2] - page[0]).max(page[3] - page[1]);
        for i in 0..n {
            let r = &rings[i];
            let rect = (r.area.abs() - r.width() * r.height()).abs() <= 1e-6 * r.area.abs();
            let is_page = rect && (0..4).all(|k| (r.bbox[k] - page[k]).abs() <= slack);
            let paint = |s: usize| (d.sources[s].filled, d.sources[s].stroked);
            let apart = !children[i].is_empty()
                && children[i].iter().all(|&j| {
                    let (a, b) = (r.srcs[0], rings[j].srcs[0]);
                    a != b && paint(a) != paint(b)
                });
            if is_page && apart {
                dropped[i] = true;
                *counts
                    .entry("page frames or backgrounds ignored")
                    .or_default() += 1;
            }
        }
    }
    // Depth without dropped loops.
    for i in 0..n {
        let mut p = parent[i];
        while let Some(q) = p {
            if !dropped[q] {
                break;
            }
            p = parent[q];
        }
        parent[i] = p;
        depth[i] = parent[i].map_or(0, |p| depth[p] + 1);
    }

    // 6. Counterbores: a circle concentric inside a circular hole is the
    // same hole drawn at two diameters; the outer one is the hole.
    for i in 0..n {
        let Some(h) = parent[i] else { continue };
        if dropped[i] || depth[h].is_multiple_of(2) {
            continue;
        }
        // Only a circle with nothing inside: a disc with holes of its own is
        // an island (a part lying in the hole), not a counterbore.
        let leaf = children[i].is_empty();
        if let (true, Some((ci, _)), Some((ch, rh))) =
            (leaf, rings[i].circle(tol), rings[h].circle(tol))
            && near(ci, ch, tol.max(0.002 * rh))
        {
            dropped[i] = true;
            *counts
                .entry("inner circles of counterbores dropped")
                .or_default() += 1;
        }
    }

    // 7. Candidates: loops at even depth, each with the loops right inside.
    let mut index: HashMap<usize, usize> = HashMap::new();
    for i in 0..n {
        if dropped[i] || depth[i] % 2 == 1 {
            continue;
        }
        index.insert(i, a.candidates.len());
        a.candidates.push(Candidate {
            outline: rings[i].clone(),
            holes: Vec::new(),
        });
    }
    for i in 0..n {
        if dropped[i] || depth[i].is_multiple_of(2) {
            continue;
        }
        if let Some(c) = parent[i].and_then(|p| index.get(&p)) {
            a.candidates[*c].holes.push(rings[i].clone());
        }
    }
    a.candidates
        .sort_by(|x, y| y.outline.area.abs().total_cmp(&x.outline.area.abs()));
    a.cleaned = counts
        .into_iter()
        .filter(|(_, n)| *n > 0)
        .map(|(what, n)| format!("{n} {what}"))
        .collect();
    a
}

/// Smallest loop across which a loop is kept, mm (plotter artefacts of
/// 1 µm to 0.1 mm are dropped).
pub const MICRO_LOOP_MM: f64 = 0.15;

/// Whether `outer` contains `inner`: bounding boxes nested, and most of a
/// spread of `inner`'s vertices inside `outer` (a few may touch its edge).
fn contains(outer: &Ring, inner: &Ring) -> bool {
    let (o, i) = (outer.bbox, inner.bbox);
    if i[0] < o[0] || i[1] < o[1] || i[2] > o[2] || i[3] > o[3] {
        return false;
    }
    if inner.area.abs() >= outer.area.abs() {
        return false;
    }
    let n = inner.pts.len();
    let k = n.min(7);
    let hits = (0..k)
        .filter(|s| inside(&outer.pts, inner.pts[s * n / k]))
        .count();
    2 * hits > k
}

struct Joined {
    rings: Vec<(Vec<P>, Vec<usize>)>,
    open: Vec<usize>,
    open_length: f64,
    open_bbox: Option<[f64; 4]>,
    joined: usize,
    branches: usize,
}

/// Join open pieces whose ends meet within `tol` into loops: ends are
/// clustered into nodes; pieces hanging from a node no other piece reaches
/// are pruned (construction lines); the rest are walked into loops, going
/// straight on at a node where more than two pieces meet.
fn join(open: Vec<(Vec<P>, usize)>, tol: f64) -> Joined {
    let mut nodes: Vec<P> = Vec::new();
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let cell = |p: P| ((p[0] / tol).floor() as i64, (p[1] / tol).floor() as i64);
    let mut node_of = |p: P, nodes: &mut Vec<P>| -> usize {
        let (cx, cy) = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(v) = grid.get(&(cx.saturating_add(dx), cy.saturating_add(dy))) {
                    for &k in v {
                        if near(nodes[k], p, tol) {
                            return k;
                        }
                    }
                }
            }
        }
        nodes.push(p);
        grid.entry((cx, cy)).or_default().push(nodes.len() - 1);
        nodes.len() - 1
    };
    let edges: Vec<(usize, usize)> = open
        .iter()
        .map(|(pts, _)| {
            let a = node_of(pts[0], &mut nodes);
            let b = node_of(pts[pts.len() - 1], &mut nodes);
            (a, b)
        })
        .collect();
    let mut at: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (e, &(a, b)) in edges.iter().enumerate() {
        at[a].push(e);
        at[b].push(e);
    }
    let mut alive = vec![true; edges.len()];
    let mut degree: Vec<usize> = at.iter().map(|v| v.len()).collect();
    // Prune dangling pieces, repeatedly.
    let mut stack: Vec<usize> = (0..nodes.len()).filter(|&k| degree[k] == 1).collect();
    while let Some(k) = stack.pop() {
        if degree[k] != 1 {
            continue;
        }
        let Some(&e) = at[k].iter().find(|&&e| alive[e]) else {
            continue;
        };
        alive[e] = false;
        let (a, b) = edges[e];
        for m in [a, b] {
            degree[m] -= 1;
            if degree[m] == 1 {
                stack.push(m);
            }
        }
    }
    let mut out = Joined {
        rings: Vec::new(),
        open: Vec::new(),
        open_length: 0.0,
        open_bbox: None,
        joined: 0,
        branches: 0,
    };
    let note_open = |e: usize, out: &mut Joined| {
        out.open.push(open[e].1);
        let pts = &open[e].0;
        out.open_length += pts
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum::<f64>();
        let b = bbox(pts);
        out.open_bbox = Some(match out.open_bbox {
            None => b,
            Some(o) => [
                o[0].min(b[0]),
                o[1].min(b[1]),
                o[2].max(b[2]),
                o[3].max(b[3]),
            ],
        });
    };
    for (e, alive) in alive.iter().enumerate() {
        if !alive {
            note_open(e, &mut out);
        }
    }
    // Walk each connected group of pieces around its outside: from its
    // lowest-leftmost end, always taking the leftmost turn, which keeps the
    // outside on the left (a square with a construction line across it is
    // still the square, whichever piece the file gives first). Pieces of
    // the group off that walk are construction lines inside the outline.
    let dir = |pts: &[P], from_end: bool| -> P {
        let (a, b) = if from_end {
            (pts[pts.len() - 2], pts[pts.len() - 1])
        } else {
            (pts[1], pts[0])
        };
        let l = (b[0] - a[0]).hypot(b[1] - a[1]).max(1e-300);
        [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
    };
    // Connected groups of live pieces (union-find over nodes).
    let mut root: Vec<usize> = (0..nodes.len()).collect();
    fn find(root: &mut [usize], mut k: usize) -> usize {
        while root[k] != k {
            root[k] = root[root[k]];
            k = root[k];
        }
        k
    }
    for (e, &(a, b)) in edges.iter().enumerate() {
        if alive[e] {
            let (ra, rb) = (find(&mut root, a), find(&mut root, b));
            root[ra] = rb;
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for (e, &(a, _)) in edges.iter().enumerate() {
        if alive[e] {
            let r = find(&mut root, a);
            groups.entry(r).or_default().push(e);
        }
    }
    let mut order: Vec<Vec<usize>> = groups.into_values().collect();
    order.sort_by_key(|g| g[0]);
    let mut used = vec![false; edges.len()];
    for group in order {
        let ends = group.iter().flat_map(|&e| [edges[e].0, edges[e].1]);
        let start = ends
            .min_by(|&x, &y| {
                nodes[x][0]
                    .total_cmp(&nodes[y][0])
                    .then(nodes[x][1].total_cmp(&nodes[y][1]))
            })
            .unwrap_or(edges[group[0]].0);
        let branchy = group
            .iter()
            .any(|&e| degree[edges[e].0] > 2 || degree[edges[e].1] > 2);
        let mut cur = start;
        // Arriving from below: the back direction points down.
        let mut back: P = [0.0, -1.0];
        let mut chain: Vec<P> = Vec::new();
        let mut srcs = Vec::new();
        let mut members = Vec::new();
        let mut closed = false;
        while members.len() < group.len() {
            let best = at[cur]
                .iter()
                .copied()
                .filter(|&e| alive[e] && !used[e])
                .map(|e| {
                    let d = outgoing(&open[e].0, edges[e], cur, &dir);
                    // Counter-clockwise angle from the back direction, in
                    // (0, 2π]: the largest is the leftmost turn.
                    let mut t =
                        (back[0] * d[1] - back[1] * d[0]).atan2(back[0] * d[0] + back[1] * d[1]);
                    if t <= 1e-12 {
                        t += std::f64::consts::TAU;
                    }
                    (e, t)
                })
                .max_by(|x, y| x.1.total_cmp(&y.1));
            let Some((e, _)) = best else { break };
            used[e] = true;
            members.push(e);
            let mut pts = open[e].0.clone();
            let (a, b) = edges[e];
            let forward = a == cur;
            if !forward {
                pts.reverse();
            }
            cur = if forward { b } else { a };
            if chain.is_empty() {
                chain = pts;
            } else {
                chain.extend(pts.into_iter().skip(1));
            }
            srcs.push(open[e].1);
            let arrive = dir(&chain, true);
            back = [-arrive[0], -arrive[1]];
            if cur == start {
                closed = true;
                break;
            }
        }
        if closed && chain.len() > 3 {
            chain.pop();
            if members.len() > 1 {
                out.joined += members.len();
            }
            srcs.dedup();
            out.rings.push((chain, srcs));
        } else {
            members.iter().for_each(|&e| note_open(e, &mut out));
        }
        // The rest of a branching group: lines inside the outline.
        let rest: Vec<usize> = group.iter().copied().filter(|&e| !used[e]).collect();
        if branchy && closed {
            out.branches += rest.len();
        }
        for e in rest {
            used[e] = true;
            note_open(e, &mut out);
        }
    }
    out
}

/// The direction leaving node `from` along a piece that starts or ends there.
fn outgoing(pts: &[P], (a, _b): (usize, usize), from: usize, dir: &dyn Fn(&[P], bool) -> P) -> P {
    let d = dir(pts, a != from);
    [-d[0], -d[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drawing(pieces: &[(&[P], bool)]) -> Drawing {
        let mut d = Drawing::default();
        for (pts, closed) in pieces {
            let s = d.source(Source {
                what: format!("piece {}", d.sources.len()),
                ..Source::default()
            });
            d.add(pts.to_vec(), *closed, s);
        }
        d
    }

    #[test]
    fn segments_drawn_one_by_one_join_into_a_square() {
        // Four LINEs, out of order and one reversed, ends off by 1 µm, and
        // a construction line hanging from one corner.
        let d = drawing(&[
            (&[[0.0, 0.0], [10.0, 0.0]], false),
            (&[[10.0, 10.0], [0.0, 10.0]], false),
            (&[[10.000001, 0.0], [10.0, 10.0]], false),
            (&[[0.0, 0.0], [0.0, 10.0000005]], false),
            (&[[10.0, 10.0], [30.0, 30.0]], false),
        ]);
        let a = assemble(&d, 0.01);
        assert_eq!(a.candidates.len(), 1);
        let c = &a.candidates[0];
        assert!((c.outline.area.abs() - 100.0).abs() < 1e-3);
        assert_eq!(c.outline.pts.len(), 4);
        assert_eq!(a.open, vec![4]);
    }

    #[test]
    fn a_construction_line_across_the_outline_leaves_the_outline_whole() {
        // A square with a diagonal from corner to corner, the diagonal first
        // and last in the file: either way the outline is the square.
        let sides: [&[P]; 4] = [
            &[[0.0, 0.0], [10.0, 0.0]],
            &[[10.0, 0.0], [10.0, 10.0]],
            &[[10.0, 10.0], [0.0, 10.0]],
            &[[0.0, 10.0], [0.0, 0.0]],
        ];
        let diagonal: &[P] = &[[0.0, 0.0], [10.0, 10.0]];
        for first in [true, false] {
            let mut pieces: Vec<(&[P], bool)> = sides.iter().map(|s| (*s, false)).collect();
            if first {
                pieces.insert(0, (diagonal, false));
            } else {
                pieces.push((diagonal, false));
            }
            let a = assemble(&drawing(&pieces), 0.01);
            assert_eq!(a.candidates.len(), 1);
            assert!(
                (a.candidates[0].outline.area.abs() - 100.0).abs() < 1e-9,
                "{first}"
            );
            assert_eq!(a.open.len(), 1);
        }
    }

    #[test]
    fn duplicates_micro_loops_and_counterbores_are_cleaned() {
        let circle = |c: P, r: f64| -> Vec<P> {
            (0..64)
                .map(|k| {
                    let t = k as f64 / 64.0 * std::f64::consts::TAU;
                    [c[0] + r * t.cos(), c[1] + r * t.sin()]
                })
                .collect()
        };
        let sq: &[P] = &[[0.0, 0.0], [50.0, 0.0], [50.0, 40.0], [0.0, 40.0]];
        let bore_out = circle([20.0, 20.0], 6.0);
        let bore_in = circle([20.0, 20.0], 3.0);
        let speck = circle([45.0, 35.0], 0.02);
        let sq_rev: Vec<P> = sq.iter().rev().copied().collect();
        let d = drawing(&[
            (sq, true),
            (&sq_rev, true),
            (&bore_out, true),
            (&bore_in, true),
            (&speck, true),
        ]);
        let a = assemble(&d, 0.01);
        assert_eq!(a.candidates.len(), 1, "{:?}", a.cleaned);
        assert_eq!(a.candidates[0].holes.len(), 1);
        let h = &a.candidates[0].holes[0];
        assert!(
            (h.width() - 12.0).abs() < 0.01,
            "the outer circle is the hole"
        );
        let said = a.cleaned.join("; ");
        assert!(said.contains("1 duplicated entities removed"), "{said}");
        assert!(said.contains("1 micro-loops dropped"), "{said}");
        assert!(said.contains("1 inner circles of counterbores"), "{said}");
    }

    #[test]
    fn separate_outlines_are_separate_candidates_and_islands_are_parts() {
        let r =
            |x: f64, y: f64, w: f64, h: f64| vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]];
        let d = drawing(&[
            (&r(0.0, 0.0, 100.0, 100.0), true),
            (&r(10.0, 10.0, 80.0, 80.0), true),
            (&r(20.0, 20.0, 10.0, 10.0), true),
            (&r(200.0, 0.0, 100.0, 10.0), true),
        ]);
        let a = assemble(&d, 0.01);
        let sizes: Vec<(f64, usize)> = a
            .candidates
            .iter()
            .map(|c| (c.outline.area.abs(), c.holes.len()))
            .collect();
        assert_eq!(sizes, vec![(10000.0, 1), (1000.0, 0), (100.0, 0)]);
    }
}
