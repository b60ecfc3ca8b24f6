//! The ranges a real machine and a real part can have (issue 16): one table
//! for every number that arrives from a flag, a plan file's machine or a
//! reload, checked by the same functions whatever the source, so the same
//! value gets the same error everywhere (with the flag's name on the
//! command line, the key's line and column in a file).

use std::fmt;

/// A number's allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// What it is, for messages ("the belt speed").
    pub what: &'static str,
    /// Its command-line flag.
    pub flag: &'static str,
    /// Its key in a plan file (dotted, from the top).
    pub key: &'static str,
    /// The smallest value allowed.
    pub lo: f64,
    /// Whether `lo` itself is excluded.
    pub lo_open: bool,
    /// The largest value allowed.
    pub hi: f64,
    /// Its unit in messages.
    pub unit: &'static str,
    /// What else it may be: `Some(0.0)` when 0 means "the default".
    pub or: Option<f64>,
}

impl Limit {
    /// Whether `v` is allowed.
    pub fn allows(&self, v: f64) -> bool {
        if self.or == Some(v) {
            return true;
        }
        v.is_finite() && (v > self.lo || (!self.lo_open && v == self.lo)) && v <= self.hi
    }

    /// `Ok` when `v` is allowed, else the error.
    pub fn check(&'static self, v: f64) -> Result<(), OutOfRange> {
        if self.allows(v) {
            Ok(())
        } else {
            Err(OutOfRange {
                limit: self,
                value: v,
            })
        }
    }

    /// The range in words: `from 0.01 to 10000 mm/s`.
    pub fn range_text(&self) -> String {
        let lo = if self.lo_open {
            format!("above {}", num(self.lo))
        } else {
            format!("from {}", num(self.lo))
        };
        let or = self.or.map_or(String::new(), |o| {
            format!(", or {} for the default", num(o))
        });
        format!("{lo} to {} {}", num(self.hi), self.unit)
            .trim_end()
            .to_string()
            + &or
    }
}

fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e6 || x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A number outside its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfRange {
    /// Which number.
    pub limit: &'static Limit,
    /// Its value.
    pub value: f64,
}

impl OutOfRange {
    /// As the command line says it: `--belt-speed 1e-300: the belt speed
    /// must be from 0.01 to 10000 mm/s`.
    pub fn flag_text(&self) -> String {
        format!(
            "{} {}: {} must be {}",
            self.limit.flag,
            num(self.value),
            self.limit.what,
            self.limit.range_text()
        )
    }

    /// As a file says it: `belt_speed = 1e-300: ...`.
    pub fn key_text(&self) -> String {
        let key = self.limit.key.rsplit('.').next().unwrap_or(self.limit.key);
        format!(
            "{key} = {}: {} must be {}",
            num(self.value),
            self.limit.what,
            self.limit.range_text()
        )
    }
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.flag_text())
    }
}

impl std::error::Error for OutOfRange {}

const fn limit(
    what: &'static str,
    flag: &'static str,
    key: &'static str,
    lo: f64,
    hi: f64,
    unit: &'static str,
) -> Limit {
    Limit {
        what,
        flag,
        key,
        lo,
        lo_open: false,
        hi,
        unit,
        or: None,
    }
}

/// Belt speed: a conveyor creeps at 0.01 mm/s and runs at 10 m/s at most.
pub static BELT_SPEED: Limit = limit(
    "the belt speed",
    "--belt-speed",
    "options.machine.belt_speed",
    0.01,
    10_000.0,
    "mm/s",
);
/// Push (and release) speed of the fence.
pub static PUSH_SPEED: Limit = limit(
    "the push speed",
    "--push-speed",
    "options.machine.push_speed_deg",
    0.01,
    3600.0,
    "°/s",
);
/// Tilt speed of the fence.
pub static TILT_SPEED: Limit = limit(
    "the tilt speed",
    "--tilt-speed",
    "options.machine.tilt_speed_deg",
    0.01,
    3600.0,
    "°/s",
);
/// Fence length (0: eight of the part's largest radii).
pub static FENCE_LENGTH: Limit = Limit {
    or: Some(0.0),
    ..limit(
        "the fence length",
        "--fence-length",
        "options.machine.fence_length",
        1.0,
        100_000.0,
        "mm",
    )
};
/// Radius of a rolling pivot's circle.
pub static PIVOT_RADIUS: Limit = limit(
    "the rolling pivot's radius",
    "--rolling-pivot",
    "options.machine.pivot.radius",
    0.01,
    100_000.0,
    "mm",
);
/// Starts closer than this to a divergent orientation count as on it.
pub static START_MARGIN: Limit = limit(
    "the start margin",
    "--start-margin",
    "options.machine.start_margin_deg",
    0.0,
    10.0,
    "°",
);
/// Height of the part above the fence at the start.
pub static START_HEIGHT: Limit = limit(
    "the start height",
    "--start-height",
    "options.machine.start_height",
    0.0,
    100_000.0,
    "mm",
);
/// A plan's center radius.
pub static CENTER_RADIUS: Limit = limit(
    "the center radius",
    "--center-radius",
    "options.center_radius",
    0.0,
    100_000.0,
    "(part units)",
);
/// States the breadth-first search may visit.
pub static MAX_STATES: Limit = limit(
    "the state bound",
    "--max-states",
    "options.max_states",
    1.0,
    100_000_000.0,
    "states",
);
/// Sample rate of an exported fence trajectory.
pub static SAMPLE_RATE: Limit = Limit {
    lo_open: true,
    ..limit("the sample rate", "--sample-rate", "", 0.0, 100_000.0, "Hz")
};
/// Number of simulated trials.
pub static TRIALS: Limit = limit(
    "the number of trials",
    "--trials",
    "",
    1.0,
    100_000_000.0,
    "trials",
);
/// Noise on every commanded push (standard deviation).
pub static PUSH_NOISE: Limit = limit("the push noise", "--push-noise-deg", "", 0.0, 90.0, "°");
/// Noise on every commanded tilt (standard deviation).
pub static TILT_NOISE: Limit = limit("the tilt noise", "--tilt-noise-deg", "", 0.0, 45.0, "°");
/// Noise on the true center of friction, per axis.
pub static CENTER_NOISE: Limit = limit(
    "the center noise",
    "--center-noise",
    "",
    0.0,
    100_000.0,
    "mm",
);
/// Radius of the disk the true center is drawn from.
pub static CENTER_DISK: Limit = limit(
    "the center disk's radius",
    "--center-disk",
    "",
    0.0,
    100_000.0,
    "mm",
);

/// `import --tolerance`: the chordal tolerance of flattened curves and the
/// distance within which ends join and points snap.
pub static IMPORT_TOLERANCE: Limit =
    limit("the import tolerance", "--tolerance", "", 1e-4, 10.0, "mm");
/// `import --scale`.
pub static IMPORT_SCALE: Limit = Limit {
    what: "the import scale",
    flag: "--scale",
    key: "",
    lo: 0.0,
    lo_open: true,
    hi: 1e6,
    unit: "",
    or: None,
};
/// `import --dpi`: pixels per inch of a drawing without absolute units.
pub static IMPORT_DPI: Limit = limit(
    "the drawing's resolution",
    "--dpi",
    "",
    1.0,
    10_000.0,
    "px/in",
);

/// A fence the part fits on: longer than the part is wide (its largest
/// radius `r` both ways from its center), so that a part can arrive on it
/// at all (the starts are `[-l/2 + r, l/2 - r]`).
pub fn fence_fits(m: &crate::machine::Machine, r: f64) -> Result<(), String> {
    if m.fence_length > 0.0 && m.fence_length <= 2.0 * r {
        return Err(format!(
            "--fence-length {}: the fence must be longer than the part is wide ({:.1} mm, twice its largest radius)",
            num(m.fence_length),
            2.0 * r
        ));
    }
    Ok(())
}

/// Most vertices a part (outline and holes together) may have.
pub const MAX_VERTICES: usize = 1_000_000;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_limit_says_its_range_and_takes_its_default() {
        assert!(BELT_SPEED.allows(20.0) && BELT_SPEED.allows(0.01) && BELT_SPEED.allows(10_000.0));
        for bad in [0.0, -1.0, 1e-300, 1e300, f64::NAN, f64::INFINITY, 10_000.5] {
            assert!(!BELT_SPEED.allows(bad), "{bad}");
        }
        assert!(FENCE_LENGTH.allows(0.0) && FENCE_LENGTH.allows(300.0));
        assert!(!FENCE_LENGTH.allows(-50.0) && !FENCE_LENGTH.allows(0.5));
        assert!(!SAMPLE_RATE.allows(0.0) && SAMPLE_RATE.allows(1e-3));
        let e = BELT_SPEED.check(1e-300).unwrap_err();
        assert_eq!(
            e.flag_text(),
            "--belt-speed 1e-300: the belt speed must be from 0.01 to 10000 mm/s"
        );
        assert_eq!(
            e.key_text(),
            "belt_speed = 1e-300: the belt speed must be from 0.01 to 10000 mm/s"
        );
        assert_eq!(
            FENCE_LENGTH.check(-50.0).unwrap_err().flag_text(),
            "--fence-length -50: the fence length must be from 1 to 100000 mm, or 0 for the default"
        );
    }
}

#[cfg(test)]
mod readme {
    use super::*;

    #[test]
    fn the_readme_gives_every_range() {
        let readme =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
        for l in [
            &BELT_SPEED,
            &PUSH_SPEED,
            &TILT_SPEED,
            &FENCE_LENGTH,
            &PIVOT_RADIUS,
            &START_MARGIN,
            &START_HEIGHT,
            &CENTER_RADIUS,
            &MAX_STATES,
            &TRIALS,
            &PUSH_NOISE,
            &TILT_NOISE,
            &CENTER_NOISE,
            &IMPORT_TOLERANCE,
            &IMPORT_DPI,
        ] {
            let r = l.range_text();
            assert!(readme.contains(&r), "README lacks {} {r}", l.what);
        }
        assert!(readme.contains(&SAMPLE_RATE.range_text()));
    }
}
