//! Planner options: allowed push range, minimum range width, tilt cap.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The paper's minimum action range (Section 5): 5°.
pub const DEFAULT_MIN_RANGE_DEG: f64 = 5.0;
/// The paper's tilt angle (Section 5): 45°.
pub const DEFAULT_TILT_CAP_DEG: f64 = 45.0;
/// Default bound on the number of states the breadth-first search may visit.
pub const DEFAULT_MAX_STATES: usize = 1_000_000;

/// Named push ranges (DOMAIN.md, "The planner's rule").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// `(-180°, 180°)`: every polygon can be oriented up to symmetry.
    Full,
    /// `(-90°, 90°)`: enough for every triangle.
    Half,
    /// `[0°, 180°)`: CCW pushes only, the right half of the fence (Figure 14).
    Right,
    /// `(-180°, 0°]`: CW pushes only, the left half of the fence.
    Left,
}

impl Preset {
    /// All presets in the order the dashboard cycles through them.
    pub const ALL: [Preset; 4] = [Preset::Full, Preset::Half, Preset::Right, Preset::Left];

    /// The push range in degrees.
    pub fn range_deg(self) -> (f64, f64) {
        match self {
            Preset::Full => (-180.0, 180.0),
            Preset::Half => (-90.0, 90.0),
            Preset::Right => (0.0, 180.0),
            Preset::Left => (-180.0, 0.0),
        }
    }

    /// The preset with this range, if any.
    pub fn of_range(lo: f64, hi: f64) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.range_deg() == (lo, hi))
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Full => "full",
            Preset::Half => "half",
            Preset::Right => "right",
            Preset::Left => "left",
        }
    }
}

/// Options of a plan, in degrees (as files and the CLI give them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanOptions {
    /// Allowed push angles `(lo, hi)`, degrees, `-180 <= lo < hi <= 180`.
    pub push_range_deg: [f64; 2],
    /// Minimum width of a valid equivalence range, degrees.
    pub min_range_deg: f64,
    /// Largest tilt the plan may use, degrees.
    pub tilt_cap_deg: f64,
    /// Bound on the states the breadth-first search may visit.
    #[serde(default = "default_max_states")]
    pub max_states: usize,
    /// The machine the plan runs on (speeds, fence, pivot), for timing and
    /// simulation.
    #[serde(default)]
    pub machine: crate::machine::Machine,
    /// The plan must work for every center of friction within this radius
    /// of the nominal one (part units; 0: the nominal center only).
    #[serde(default)]
    pub center_radius: f64,
    /// Only pushes the machine can release and catch again on its fence
    /// (DOMAIN.md's rule plus the fence's reach, `plan::reach`); `false`
    /// plans on orientations alone.
    #[serde(default = "yes")]
    pub fence_reach: bool,
}

fn yes() -> bool {
    true
}

fn default_max_states() -> usize {
    DEFAULT_MAX_STATES
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            push_range_deg: [-180.0, 180.0],
            min_range_deg: DEFAULT_MIN_RANGE_DEG,
            tilt_cap_deg: DEFAULT_TILT_CAP_DEG,
            max_states: DEFAULT_MAX_STATES,
            machine: crate::machine::Machine::default(),
            center_radius: 0.0,
            fence_reach: true,
        }
    }
}

/// Invalid planner options.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptionsError {
    /// The push range is not within `[-180, 180]` or empty.
    #[error("push range ({lo}°, {hi}°) must satisfy -180 <= lo < hi <= 180")]
    BadRange { lo: f64, hi: f64 },
    /// The minimum range width is negative, not finite or too wide.
    #[error("minimum range width {0}° must be a number from 0 to 360")]
    BadMinRange(f64),
    /// The tilt cap is out of `(0, 90)`.
    #[error("tilt cap {0}° must be above 0 and below 90")]
    BadTiltCap(f64),
    /// The center radius is negative or not a number.
    #[error("center radius {0} must be a length >= 0")]
    BadCenterRadius(f64),
    /// A machine's number (or the state bound, or the center radius) is
    /// outside the range a real machine has.
    #[error("{}", .0.flag_text())]
    OutOfRange(crate::limits::OutOfRange),
}

impl PlanOptions {
    /// Options with a preset range and the defaults otherwise.
    pub fn with_preset(p: Preset) -> PlanOptions {
        let (lo, hi) = p.range_deg();
        PlanOptions {
            push_range_deg: [lo, hi],
            ..PlanOptions::default()
        }
    }

    /// Check the options.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let [lo, hi] = self.push_range_deg;
        if !(lo.is_finite() && hi.is_finite() && lo >= -180.0 && hi <= 180.0 && lo < hi) {
            return Err(OptionsError::BadRange { lo, hi });
        }
        let m = self.min_range_deg;
        if !(m.is_finite() && (0.0..=360.0).contains(&m)) {
            return Err(OptionsError::BadMinRange(m));
        }
        let t = self.tilt_cap_deg;
        if !(t.is_finite() && t > 0.0 && t < 90.0) {
            return Err(OptionsError::BadTiltCap(t));
        }
        if !(self.center_radius.is_finite() && self.center_radius >= 0.0) {
            return Err(OptionsError::BadCenterRadius(self.center_radius));
        }
        crate::limits::CENTER_RADIUS
            .check(self.center_radius)
            .map_err(OptionsError::OutOfRange)?;
        crate::limits::MAX_STATES
            .check(self.max_states as f64)
            .map_err(OptionsError::OutOfRange)?;
        self.machine.validate().map_err(OptionsError::OutOfRange)?;
        Ok(())
    }

    /// The push range as text, e.g. `(-90°, 90°)` or `[0°, 180°)`.
    pub fn range_text(&self) -> String {
        let [lo, hi] = self.push_range_deg;
        let open = if Preset::of_range(lo, hi) == Some(Preset::Right) {
            '['
        } else {
            '('
        };
        let close = if Preset::of_range(lo, hi) == Some(Preset::Left) {
            ']'
        } else {
            ')'
        };
        format!("{open}{lo}°, {hi}°{close}")
    }

    /// The matching preset, if the range is one.
    pub fn preset(&self) -> Option<Preset> {
        Preset::of_range(self.push_range_deg[0], self.push_range_deg[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        assert!(PlanOptions::default().validate().is_ok());
        let with = |f: fn(&mut PlanOptions)| {
            let mut o = PlanOptions::default();
            f(&mut o);
            o.validate()
        };
        assert!(with(|o| o.push_range_deg = [10.0, -10.0]).is_err());
        assert!(with(|o| o.push_range_deg = [-200.0, 10.0]).is_err());
        assert!(with(|o| o.min_range_deg = f64::NAN).is_err());
        assert!(with(|o| o.tilt_cap_deg = 90.0).is_err());
        assert_eq!(
            PlanOptions::with_preset(Preset::Right).range_text(),
            "[0°, 180°)"
        );
    }
}
