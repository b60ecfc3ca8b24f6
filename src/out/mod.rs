//! Writers: the text and JSON of each command, one module per command,
//! and the pictures ([`export`]). They format values the core computed;
//! they never compute them.

pub mod analyze;
pub mod batch;
pub mod check;
pub mod design;
pub mod export;
pub mod import;
pub mod plan;
pub mod simulate;
pub mod trajectory;

/// `x` rounded to 9 decimals, for output.
pub fn r9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// `x` to 9 significant digits: a speed of a very slow machine stays
/// nonzero (9 decimals would round it to "none").
pub fn sig9(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = 8 - x.abs().log10().floor() as i32;
    let p = 10f64.powi(e);
    if p.is_finite() {
        (x * p).round() / p
    } else {
        x
    }
}

/// A top belt speed for text: none, unlimited, or the speed.
pub fn speed(v: Option<f64>, units: &str) -> String {
    match v {
        None => "unlimited".to_string(),
        Some(v) if v <= 0.0 => "none on this fence".to_string(),
        Some(v) if v < 0.01 => format!("{v:.2e} {units}/s"),
        Some(v) => format!("{v:.2} {units}/s"),
    }
}

/// A machine's speed for text, to 0.01 without trailing zeros: `20
/// mm/s`, `8.15 mm/s` (what the user gave stays as given; a found speed is
/// not printed to 16 digits).
pub fn machine_speed(v: f64, units: &str) -> String {
    format!("{} {units}/s", num(v))
}

/// A speed the user gave or the program found, for text: to 0.01 without
/// trailing zeros (`20`, `8.15`), to 0.001 below 1, in scientific
/// notation below 0.01 (a very slow machine stays nonzero).
pub fn num(v: f64) -> String {
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if v == 0.0 || !v.is_finite() || v.abs() >= 1.0 {
        trim(format!("{v:.2}"))
    } else if v.abs() >= 0.01 {
        trim(format!("{v:.3}"))
    } else {
        format!("{v:.2e}")
    }
}

/// A top belt speed with the slowest one of its band when a slower belt
/// fails too (a short fence): `7.30 mm/s (slowest 1.20)`.
pub fn speed_band(least: f64, top: Option<f64>, units: &str) -> String {
    let t = speed(top, units);
    if least > 0.0 && least < 0.01 {
        format!("{t} (slowest {least:.2e})")
    } else if least > 0.0 {
        format!("{t} (slowest {least:.2})")
    } else {
        t
    }
}

/// A set of orientations as text: `{63.435°, 180.000°}`.
pub fn fmt_degs(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|d| format!("{d:.3}°")).collect();
    format!("{{{}}}", s.join(", "))
}

/// A value as pretty JSON with a final newline.
pub fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string_pretty(v)
        .map_or_else(|e| format!("{{\"error\": \"{e}\"}}\n"), |s| s + "\n")
}

/// The label of a possible orientation (symmetry class): `A`..`Z`, then
/// `#26`... Every view names orientations this way.
pub fn label(c: usize) -> String {
    if c < 26 {
        ((b'A' + c as u8) as char).to_string()
    } else {
        format!("#{c}")
    }
}

#[cfg(test)]
mod num_tests {
    use super::num;

    #[test]
    fn speeds_print_as_given_or_to_the_hundredth() {
        assert_eq!(num(20.0), "20");
        assert_eq!(num(8.151496755042896), "8.15");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(0.125), "0.125");
        assert_eq!(num(0.004), "4.00e-3");
        assert_eq!(num(0.0), "0");
    }
}
