//! The rig's kinematics during a push (the paper's Figure 9): where the
//! part's rotation center relative to the belt is at each fence angle, and
//! where a push first leaves `V_stable`.

use nalgebra::Point2;

use crate::machine::{Machine, Pivot};
use crate::mechanics::stable_push::PushConfig;
use crate::mechanics::tilt::Stop;
use crate::part::Part;

/// Fence-angle samples per degree of push (at least [`MIN_SAMPLES`]).
pub const SAMPLES_PER_DEG: f64 = 1.0;
/// Fewest fence-angle samples of a push.
pub const MIN_SAMPLES: usize = 16;

/// The machine's geometry as the stable-push analysis needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rig {
    /// Fence length.
    pub fence: f64,
    /// The pivot.
    pub pivot: Pivot,
}

impl Rig {
    /// The rig of machine `m` for `part`.
    pub fn of(m: &Machine, part: &Part) -> Rig {
        Rig {
            fence: m.fence_len(part),
            pivot: m.pivot,
        }
    }

    /// The part's rotation center relative to the belt, in `cfg`'s frame,
    /// with its sense (+1 CCW), at fence angle `theta` (signed like the
    /// push `push`) for `k = v / |omega|`.
    pub fn center(&self, cfg: &PushConfig, push: f64, theta: f64, k: f64) -> (Point2<f64>, f64) {
        let s = if push >= 0.0 { 1.0 } else { -1.0 };
        let c = match self.pivot {
            Pivot::Fixed => 0.0,
            Pivot::Rolling { radius } => radius * theta,
        };
        // World-fence frame: origin at the fence's middle.
        let vw = s * k; // v / omega
        let qx = c - vw * theta.cos();
        let qy = vw * theta.sin();
        // The configuration's frame mirrors the world for the left stop.
        let m = match cfg.stop {
            Stop::Right => 1.0,
            Stop::Left => -1.0,
        };
        let shift = self.fence / 2.0 - cfg.stop_x;
        (Point2::new(m * qx - shift, qy), s * m)
    }
}

/// The fence angles a push of `push` radians is checked at: from 0 to the
/// push, inclusive.
pub fn push_angles(push: f64) -> Vec<f64> {
    // (Bounded: a noisy push is a few turns at most.)
    let n = ((crate::angle::deg(push.abs()) * SAMPLES_PER_DEG).ceil())
        .clamp(0.0, 720.0 * SAMPLES_PER_DEG) as usize;
    let n = n.max(MIN_SAMPLES);
    (0..=n).map(|i| push * i as f64 / n as f64).collect()
}

/// The rotation-center curve of a push in `cfg`'s frame for `k = v /
/// |omega|`: `(fence angle, center, stable?)` at each sampled angle.
pub fn curve(cfg: &PushConfig, rig: &Rig, push: f64, k: f64) -> Vec<(f64, Point2<f64>, bool)> {
    push_angles(push)
        .into_iter()
        .map(|th| {
            let (q, sigma) = rig.center(cfg, push, th, k);
            (th, q, cfg.stable(q, sigma))
        })
        .collect()
}

/// The first fence angle (magnitude, radians) at which the push leaves
/// `V_stable` at `k`, refined between samples; `None` if it never does.
pub fn exit_angle(cfg: &PushConfig, rig: &Rig, push: f64, k: f64) -> Option<f64> {
    let ok = |th: f64| {
        let (q, sigma) = rig.center(cfg, push, th, k);
        cfg.stable(q, sigma)
    };
    first_exit(&push_angles(push), rig.fence < cfg.min_fence(), ok).map(f64::abs)
}

/// The first of `angles` (in the order the fence passes them) where `ok`
/// fails, refined toward the one before; the first angle when `short` (a
/// fence shorter than the resting edge does not hold it at all).
pub(crate) fn first_exit(angles: &[f64], short: bool, ok: impl Fn(f64) -> bool) -> Option<f64> {
    let first = *angles.first()?;
    if short {
        return Some(first);
    }
    let first_bad = angles.iter().position(|&th| !ok(th))?;
    if first_bad == 0 {
        return Some(first);
    }
    let (mut lo, mut hi) = (angles[first_bad - 1], angles[first_bad]);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}
