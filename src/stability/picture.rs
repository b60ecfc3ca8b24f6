//! Pictures of one push (the paper's Figures 8-10): `V_stable` sampled on a
//! grid around the part at its stop, with the rotation-center curve.

use nalgebra::Point2;

use super::band::stable_band;
use super::rig::{Rig, curve, exit_angle};
use super::{CAP_RADII, PushStage, speeds};
use crate::angle::rad;
use crate::machine::Machine;
use crate::mechanics::PushFunction;
use crate::mechanics::stable_push::PushConfig;
use crate::part::Part;

/// `V_stable` sampled on a grid, for pictures: each cell `0` (not stable),
/// `1` (stable by the strict test only) or `2` (stable by the conservative
/// test too).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionMap {
    /// `[x0, x1]` of the grid, in the configuration's frame.
    pub x: [f64; 2],
    /// `[y0, y1]`.
    pub y: [f64; 2],
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Row-major from `(x0, y0)`, cell centers.
    pub cells: Vec<u8>,
}

impl RegionMap {
    /// The center of cell `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> Point2<f64> {
        Point2::new(
            self.x[0] + (i as f64 + 0.5) * (self.x[1] - self.x[0]) / self.nx as f64,
            self.y[0] + (j as f64 + 0.5) * (self.y[1] - self.y[0]) / self.ny as f64,
        )
    }
}

/// Widen the box `x` by `y` about its middle to the aspect (width /
/// height) `want`, so a picture keeps its proportions. A `want` that is not
/// a positive number leaves it as it is.
pub fn fit_aspect(x: [f64; 2], y: [f64; 2], want: f64) -> ([f64; 2], [f64; 2]) {
    let (w, h) = (x[1] - x[0], y[1] - y[0]);
    if !(want.is_finite() && want > 0.0 && w > 0.0 && h > 0.0) {
        return (x, y);
    }
    if w / h > want {
        let (mid, half) = (0.5 * (y[0] + y[1]), w / want / 2.0);
        (x, [mid - half, mid + half])
    } else {
        let (mid, half) = (0.5 * (x[0] + x[1]), h * want / 2.0);
        ([mid - half, mid + half], y)
    }
}

/// Sample `V_stable` of `cfg` for rotations of sense `sigma` over a grid.
pub fn region_map(
    cfg: &PushConfig,
    sigma: f64,
    x: [f64; 2],
    y: [f64; 2],
    nx: usize,
    ny: usize,
) -> RegionMap {
    let mut m = RegionMap {
        x,
        y,
        nx,
        ny,
        cells: Vec::with_capacity(nx * ny),
    };
    for j in 0..ny {
        // A cancelled picture (the dashboard moved on) is left blank.
        if crate::plan::control::cancelled() {
            break;
        }
        for i in 0..nx {
            let q = m.at(i, j);
            let v = if cfg.conservative(q, sigma) {
                2
            } else if cfg.stable(q, sigma) {
                1
            } else {
                0
            };
            m.cells.push(v);
        }
    }
    m.cells.resize(nx * ny, 0);
    m
}

/// Everything a picture of one push needs (the paper's Figures 8-10): the
/// configuration, `V_stable` around it, the rotation-center curve at the
/// machine's speeds and where the fence's pivot is.
#[derive(Debug, Clone, PartialEq)]
pub struct PushPicture {
    /// The part at its stop.
    pub cfg: PushConfig,
    /// Orientation, radians.
    pub orientation: f64,
    /// The push, radians.
    pub push: f64,
    /// `v / |omega|` of the machine.
    pub k: f64,
    /// Sense of the rotation (+1 CCW in the configuration's frame).
    pub sigma: f64,
    /// The rotation-center curve: `(fence angle, center, stable?)`.
    pub curve: Vec<(f64, Point2<f64>, bool)>,
    /// The same for the fence's return from the stage's tilt (at the tilt
    /// speed, negative angles at the right stop), from the tilt to 0°;
    /// empty for a stage without one.
    pub return_curve: Vec<(f64, Point2<f64>, bool)>,
    /// Where the return leaves `V_stable` (signed fence angle, radians), if
    /// it does.
    pub return_exit: Option<f64>,
    /// Where the pivot touches the fence at 0° (the fence's middle).
    pub pivot: Point2<f64>,
    /// Where the fence's far end is.
    pub fence_end: Point2<f64>,
    /// Where the push leaves `V_stable` (radians), if it does.
    pub exit: Option<f64>,
    /// Top belt speed of this push and orientation, with its tilt's return
    /// (as in [`CaseReport`]).
    pub top_belt_speed: Option<f64>,
    /// The slowest belt speed of its band (as in [`CaseReport`]).
    pub least_belt_speed: f64,
    /// `V_stable` around the part and the curve.
    pub map: RegionMap,
}

/// The picture of push `stage` for possible orientation `j` on machine
/// `m`, with a `nx x ny` region map whose frame is widened to the aspect
/// (width / height) `aspect` when given.
pub fn push_picture(
    part: &Part,
    pf: &PushFunction,
    stage: &PushStage,
    j: usize,
    m: &Machine,
    (nx, ny): (usize, usize),
    aspect: Option<f64>,
) -> PushPicture {
    let rig = Rig::of(m, part);
    let omega = rad(m.push_speed_deg);
    let k = m.belt_speed / omega;
    let cfg = PushConfig::new(part, pf, pf.stable[j].edge, stage.stop);
    let curve = curve(&cfg, &rig, stage.push, k);
    let (_, sigma) = rig.center(&cfg, stage.push, 0.0, 0.0);
    let pivot = Point2::new(cfg.stop_x - rig.fence / 2.0, 0.0);
    let fence_end = Point2::new(cfg.stop_x - rig.fence, 0.0);
    let exit = exit_angle(&cfg, &rig, stage.push, k);
    let cap = CAP_RADII * part.max_radius();
    // The band over the push and the return, as the analysis has it.
    let cases = super::motions(cfg.clone(), stage, super::return_ratio(m));
    let (least, top) = speeds(stable_band(&cases, &rig, k, None, cap), omega, cap);
    let ret = cases.iter().find(|c| c.motion == super::Motion::TiltReturn);
    let return_curve = ret.map_or(Vec::new(), |c| c.curve(&rig, k));
    let return_exit = ret.and_then(|c| c.exit(&rig, k));
    // Frame: the part, the curve, the pivot.
    let pts = cfg
        .hull
        .iter()
        .copied()
        .chain(curve.iter().map(|c| c.1))
        .chain(std::iter::once(pivot));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in pts {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    let pad = 0.15 * (x1 - x0).max(y1 - y0).max(1e-9);
    let (mut xs, mut ys) = ([x0 - pad, x1 + pad], [y0 - pad, y1 + pad]);
    if let Some(want) = aspect {
        (xs, ys) = fit_aspect(xs, ys, want);
    }
    let map = region_map(&cfg, sigma, xs, ys, nx, ny);
    PushPicture {
        orientation: pf.stable[j].angle,
        push: stage.push,
        k,
        sigma,
        curve,
        pivot,
        fence_end,
        exit,
        top_belt_speed: top,
        least_belt_speed: least,
        map,
        cfg,
        return_curve,
        return_exit,
    }
}

/// A rotation-center curve of a push at one belt speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCurve {
    /// `v / |omega|`.
    pub k: f64,
    /// `(fence angle, center, stable?)` at each sampled angle.
    pub points: Vec<(f64, Point2<f64>, bool)>,
}

/// The push that limits a plan's belt speed, after the paper's Figures
/// 8-10: its picture, and its rotation centers with the belt stopped, at
/// the plan's top belt speed and at the machine's.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitingPush {
    /// The stage (0-based).
    pub stage: usize,
    /// The picture (its orientation is the limiting one).
    pub picture: PushPicture,
    /// The plan's top belt speed (`None`: unlimited).
    pub top_belt_speed: Option<f64>,
    /// The curves: belt stopped, at the top speed, at the machine's.
    pub curves: [SpeedCurve; 3],
    /// The fence length.
    pub fence: f64,
}

/// The limiting push of a plan whose stable-push analysis is `top` (the
/// plan's top belt speed): the first (stage, orientation) whose push or
/// tilt return is not stable just above it (the first push when nothing limits it); `None`
/// for a plan without pushes. The picture is sampled on a `grid` and
/// framed to `aspect`.
pub fn limiting_push(
    part: &Part,
    pf: &PushFunction,
    stages: &[PushStage],
    m: &Machine,
    top: Option<f64>,
    grid: (usize, usize),
    aspect: Option<f64>,
) -> Option<LimitingPush> {
    let rig = Rig::of(m, part);
    let omega = rad(m.push_speed_deg);
    // (The final tilt has no push to picture.)
    let mut cases = stages
        .iter()
        .enumerate()
        .filter(|(_, st)| !st.final_tilt)
        .flat_map(|(i, st)| st.possible.iter().map(move |&j| (i, j)));
    let first = cases.clone().next()?;
    let (i, j) = top
        .and_then(|v| {
            let k = v * (1.0 + 1e-3) / omega + 1e-9 * part.max_radius();
            // Its push or its tilt's return, as the analysis has them.
            let ratio = super::return_ratio(m);
            cases.find(|&(i, j)| {
                let cfg = PushConfig::new(part, pf, pf.stable[j].edge, stages[i].stop);
                super::motions(cfg, &stages[i], ratio)
                    .iter()
                    .any(|c| c.exit(&rig, k).is_some())
            })
        })
        .unwrap_or(first);
    let k_top = top.map_or(CAP_RADII * part.max_radius(), |v| v / omega);
    let picture = push_picture(part, pf, &stages[i], j, m, grid, aspect);
    let at = |k: f64| SpeedCurve {
        k,
        points: curve(&picture.cfg, &rig, picture.push, k),
    };
    let curves = [at(0.0), at(k_top), at(picture.k)];
    Some(LimitingPush {
        stage: i,
        top_belt_speed: top,
        curves,
        fence: rig.fence,
        picture,
    })
}
