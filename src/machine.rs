//! The machine: belt, push and tilt speeds, the fence and its pivot
//! (defaults from the paper's prototype, Section 5). Used alike by the
//! planner (timing), the stable-push analysis and the simulator.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::part::Part;

/// How the fence turns.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Pivot {
    /// A fixed joint at the fence's middle (the paper's prototype).
    Fixed,
    /// The fence rolls without slipping on a circle of this radius (the
    /// paper's design: turned 180° it has risen `2r` and moved `pi r`).
    Rolling {
        /// Pivot circle radius, mm.
        radius: f64,
    },
}

impl Pivot {
    /// Where a point of the fence's frame is in the world when the fence
    /// is turned to `angle` (radians, CCW): `u` along the fence from its
    /// middle (the point that touches the pivot at 0°), `w` up from it. The
    /// world's origin is the fence's middle at 0°, its `-y` the belt's
    /// direction.
    ///
    /// A fixed joint turns the fence about its middle. A rolling pivot
    /// (DOMAIN.md, "Pivot"; the paper's Section 3) rolls it without
    /// slipping on a circle of radius `r` centred at `(0, r)`: at `angle`
    /// the fence touches the circle at `(r sin a, r (1 - cos a))`, its own
    /// point `u = r a`; turned 180° CCW it has risen `2r` and its middle
    /// moved `pi r` to the right.
    pub fn fence_point(&self, angle: f64, u: f64, w: f64) -> Point2<f64> {
        self.fence_point_sc(angle, angle.sin_cos(), u, w)
    }

    /// [`Pivot::fence_point`] with `angle`'s sine and cosine already
    /// known (the same value, bit for bit).
    pub fn fence_point_sc(&self, angle: f64, (s, c): (f64, f64), u: f64, w: f64) -> Point2<f64> {
        let along = Vector2::new(c, s);
        let up = Vector2::new(-s, c);
        match *self {
            Pivot::Fixed => Point2::from(along * u + up * w),
            Pivot::Rolling { radius } => {
                let contact = Vector2::new(radius * s, radius * (1.0 - c));
                Point2::from(contact + along * (u - radius * angle) + up * w)
            }
        }
    }
}

/// The machine: speeds, fence, pivot (defaults from the paper's prototype).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Machine {
    /// Belt speed, mm/s (paper: 20).
    pub belt_speed: f64,
    /// Push (and release) speed of the fence, °/s (paper: 30).
    pub push_speed_deg: f64,
    /// Tilt speed of the fence, °/s (paper: 6).
    pub tilt_speed_deg: f64,
    /// Fence length, mm; 0: eight times the part's largest radius.
    pub fence_length: f64,
    /// The pivot.
    pub pivot: Pivot,
    /// Starts closer than this to a divergent orientation count as "on" it:
    /// the catch has no useful time bound (degrees).
    pub start_margin_deg: f64,
    /// Height of the part's lowest point above the fence at the start, mm.
    pub start_height: f64,
}

impl Default for Machine {
    fn default() -> Self {
        Machine {
            belt_speed: 20.0,
            push_speed_deg: 30.0,
            tilt_speed_deg: 6.0,
            fence_length: 0.0,
            pivot: Pivot::Fixed,
            start_margin_deg: 1e-4,
            start_height: 10.0,
        }
    }
}

impl Machine {
    /// Check every number against the range a real machine can have
    /// ([`crate::limits`]): the first one outside it.
    pub fn validate(&self) -> Result<(), crate::limits::OutOfRange> {
        use crate::limits as l;
        l::BELT_SPEED.check(self.belt_speed)?;
        l::PUSH_SPEED.check(self.push_speed_deg)?;
        l::TILT_SPEED.check(self.tilt_speed_deg)?;
        l::FENCE_LENGTH.check(self.fence_length)?;
        if let Pivot::Rolling { radius } = self.pivot {
            l::PIVOT_RADIUS.check(radius)?;
        }
        l::START_MARGIN.check(self.start_margin_deg)?;
        l::START_HEIGHT.check(self.start_height)
    }

    /// The fence length for `part`.
    pub fn fence_len(&self, part: &Part) -> f64 {
        if self.fence_length > 0.0 {
            self.fence_length
        } else {
            8.0 * part.max_radius()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rolling_fence_turned_half_way_has_risen_two_radii() {
        let p = Pivot::Rolling { radius: 10.0 };
        let pi = std::f64::consts::PI;
        // The paper: turned 180° CCW it has moved up 2r and right pi r.
        let mid = p.fence_point(pi, 0.0, 0.0);
        assert!((mid - Point2::new(10.0 * pi, 20.0)).norm() < 1e-12);
        // The point touching the circle is the one at u = r a.
        let a = 0.7;
        let touch = p.fence_point(a, 10.0 * a, 0.0);
        assert!((touch - Point2::new(10.0 * a.sin(), 10.0 * (1.0 - a.cos()))).norm() < 1e-12);
        // At 0° both pivots are the identity.
        for q in [p, Pivot::Fixed] {
            assert!((q.fence_point(0.0, 3.0, 4.0) - Point2::new(3.0, 4.0)).norm() < 1e-12);
        }
        // A fixed joint turns the fence about its middle.
        let f = Pivot::Fixed.fence_point(pi / 2.0, 5.0, 1.0);
        assert!((f - Point2::new(-1.0, 5.0)).norm() < 1e-12);
    }
}
