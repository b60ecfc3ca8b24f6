//! Angles: the one place that wraps and compares them.
//!
//! Radians inside the library, degrees at every boundary (files, CLI, JSON,
//! screen), as `../shared/DOMAIN.md` ("Frames and angles") fixes. Nothing else
//! in the crate does ad-hoc `% 360`.

use std::f64::consts::{PI, TAU};

/// Default tolerance for comparing two angles, in radians.
pub const ANGLE_TOL: f64 = 1e-9;

/// Degrees to radians.
pub fn rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// Radians to degrees.
pub fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// Wrap an angle into `[0, 2π)`.
pub fn wrap_2pi(a: f64) -> f64 {
    // Fast path for the common case of a few turns (no fmod).
    if (0.0..TAU).contains(&a) {
        return a;
    }
    if a.abs() < 4.0 * TAU {
        let mut r = a;
        while r < 0.0 {
            r += TAU;
        }
        while r >= TAU {
            r -= TAU;
        }
        return if r >= TAU { 0.0 } else { r };
    }
    wrap_period(a, TAU)
}

/// Wrap an angle into `[0, period)`.
pub fn wrap_period(a: f64, period: f64) -> f64 {
    let r = a.rem_euclid(period);
    // `rem_euclid` can return `period` itself for tiny negative inputs.
    if r >= period { 0.0 } else { r }
}

/// Wrap an angle into `(-π, π]`.
pub fn wrap_pi(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let r = wrap_2pi(a);
    if r > PI { r - TAU } else { r }
}

/// Counter-clockwise distance from `from` to `to`, in `[0, 2π)`.
pub fn ccw_dist(from: f64, to: f64) -> f64 {
    wrap_2pi(to - from)
}

/// Shortest distance between two angles on the circle, in `[0, π]`.
pub fn circ_dist(a: f64, b: f64) -> f64 {
    wrap_pi(a - b).abs()
}

/// Whether two angles are equal on the circle within `tol` radians.
pub fn circ_eq(a: f64, b: f64, tol: f64) -> bool {
    circ_dist(a, b) <= tol
}

/// Whether `a` lies strictly inside the CCW open arc from `lo` to `hi`.
/// An arc with `lo == hi` is the whole circle minus that point.
pub fn in_open_arc(a: f64, lo: f64, hi: f64) -> bool {
    let span = ccw_dist(lo, hi);
    let span = if span == 0.0 { TAU } else { span };
    let d = ccw_dist(lo, a);
    d > 0.0 && d < span
}

/// An angle in radians as degrees in `[0, 360)`, with values that round to
/// 360 at 1e-9° shown as 0 (so `-1e-15` prints as `0`, not `360`).
pub fn deg360(a: f64) -> f64 {
    // `+ 0.0` turns -0 into 0.
    let d = deg(wrap_2pi(a)) + 0.0;
    if d > 360.0 - 1e-9 { 0.0 } else { d }
}

/// Round a degree value for output (to 1e-9°, which is below every
/// tolerance the crate uses), so that JSON shows `180.0`, not `179.99999999999997`.
pub fn round_deg(d: f64) -> f64 {
    let r = (d * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

/// Degrees in `[0, 360)`, rounded for output.
pub fn out_deg(a: f64) -> f64 {
    let d = round_deg(deg360(a));
    if d >= 360.0 { 0.0 } else { d }
}

/// Degrees in `(-180, 180]`, rounded for output.
pub fn out_deg_signed(a: f64) -> f64 {
    round_deg(deg(wrap_pi(a)))
}

/// Signed degrees in `(-180, 180]`, rounded, of an angle that is already in
/// `(-π, π]` or at its closed ends (push ranges): `-π` stays `-180`.
pub fn sdeg_of(a: f64) -> f64 {
    round_deg(deg(a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps() {
        assert!((wrap_2pi(-0.5) - (TAU - 0.5)).abs() < 1e-12);
        assert_eq!(wrap_2pi(TAU), 0.0);
        assert_eq!(wrap_2pi(-1e-300), 0.0);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-12);
        assert!((wrap_period(370.0, 360.0) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn fast_paths_agree_with_fmod() {
        let mut x = -40.0;
        while x < 40.0 {
            let slow = wrap_period(x, TAU);
            assert!(
                (wrap_2pi(x) - slow).abs() < 1e-12 || (wrap_2pi(x) - slow).abs() > TAU - 1e-12,
                "{x}"
            );
            let w = wrap_pi(x);
            assert!(w > -PI && w <= PI);
            assert!(((w - x) / TAU - ((w - x) / TAU).round()).abs() < 1e-12);
            x += 0.0137;
        }
        assert!(wrap_2pi(f64::NAN).is_nan());
        assert!(wrap_pi(f64::INFINITY).is_nan());
        assert!(wrap_2pi(1e300).is_finite());
    }

    #[test]
    fn distances() {
        assert!((ccw_dist(rad(350.0), rad(10.0)) - rad(20.0)).abs() < 1e-12);
        assert!((ccw_dist(rad(10.0), rad(350.0)) - rad(340.0)).abs() < 1e-12);
        assert!((circ_dist(rad(350.0), rad(10.0)) - rad(20.0)).abs() < 1e-12);
        assert!(circ_eq(rad(359.9999999), rad(0.0), 1e-8));
    }

    #[test]
    fn arcs() {
        assert!(in_open_arc(rad(5.0), rad(350.0), rad(10.0)));
        assert!(!in_open_arc(rad(20.0), rad(350.0), rad(10.0)));
        assert!(!in_open_arc(rad(10.0), rad(350.0), rad(10.0)));
        assert!(in_open_arc(rad(100.0), rad(10.0), rad(10.0)));
    }

    #[test]
    fn output() {
        assert_eq!(out_deg(-1e-15), 0.0);
        assert_eq!(out_deg(PI), 180.0);
        assert_eq!(out_deg_signed(-PI / 2.0), -90.0);
        assert_eq!(round_deg(-0.0), 0.0);
    }
}
