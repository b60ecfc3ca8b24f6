//! `onejoc batch`: one row a part (from the same report `plan` renders),
//! as a table, CSV or JSON, and a summary of the library.

use std::collections::BTreeMap;

use serde::Serialize;

use super::plan::PlanOut;

/// One part's row.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Row {
    /// The part's name (its file's stem when it did not load).
    pub name: String,
    pub file: String,
    /// Vertices of the outline and holes.
    pub vertices: Option<usize>,
    /// `None` when the part did not load or could not be planned.
    pub orientable: Option<bool>,
    pub stages: Option<usize>,
    /// The narrowest equivalence range of the plan, degrees.
    pub narrowest_range_deg: Option<f64>,
    /// Largest push error every stage tolerates, degrees.
    pub push_tolerance_deg: Option<f64>,
    /// Largest center-of-friction error the plan tolerates (part units).
    pub center_tolerance: Option<f64>,
    /// Highest belt speed at which every push is stable (part units/s): 0
    /// when none is; `None` when every speed is (unlimited) or without the
    /// stable-push report (see `stable_push_analysed`).
    pub top_belt_speed: Option<f64>,
    /// Whether the stable-push report ran for this row.
    pub stable_push_analysed: bool,
    /// One cycle of the fence program, seconds.
    pub cycle_s: Option<f64>,
    /// Why the part is not orientable, or why it failed to load or plan.
    pub reason: Option<String>,
    /// Whether the row is a failure to load or plan (not "not orientable").
    pub failed: bool,
    /// Time this part took, milliseconds.
    pub ms: f64,
}

impl Row {
    /// The row of a planned part.
    pub fn of(file: &str, vertices: usize, rep: &PlanOut, ms: f64) -> Row {
        Row {
            name: rep.part.clone(),
            file: file.to_string(),
            vertices: Some(vertices),
            orientable: Some(rep.orientable),
            stages: rep.orientable.then_some(rep.stages.len()),
            narrowest_range_deg: rep
                .stages
                .iter()
                .map(|s| s.range_width_deg)
                .min_by(f64::total_cmp),
            push_tolerance_deg: rep.push_tolerance_deg,
            center_tolerance: rep.center_tolerance,
            top_belt_speed: rep.stable_push.as_ref().and_then(|s| s.top_belt_speed),
            stable_push_analysed: rep.stable_push.is_some(),
            cycle_s: rep.cycle.as_ref().map(|c| c.total_s),
            reason: rep.reason.clone(),
            failed: false,
            ms,
        }
    }

    /// The row of a part that did not load or could not be planned: the
    /// run goes on.
    pub fn failed(file: &str, error: &str, ms: f64) -> Row {
        let name = std::path::Path::new(file)
            .file_stem()
            .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned());
        Row {
            name,
            file: file.to_string(),
            vertices: None,
            orientable: None,
            stages: None,
            narrowest_range_deg: None,
            push_tolerance_deg: None,
            center_tolerance: None,
            top_belt_speed: None,
            stable_push_analysed: false,
            cycle_s: None,
            // One line: a diagnostic's caret display does not fit a row.
            reason: Some(error.lines().next().unwrap_or("").trim().to_string()),
            failed: true,
            ms,
        }
    }
}

/// The library in numbers.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    pub parts: usize,
    pub orientable: usize,
    pub not_orientable: usize,
    pub failed: usize,
    /// Parts by number of stages.
    pub stages: BTreeMap<usize, usize>,
    /// The slowest parts: file and milliseconds, slowest first.
    pub slowest: Vec<(String, f64)>,
    /// Wall-clock time of the run, seconds.
    pub wall_s: f64,
    pub jobs: usize,
}

impl Summary {
    pub fn of(rows: &[Row], wall_s: f64, jobs: usize) -> Summary {
        let mut stages = BTreeMap::new();
        for r in rows {
            if let Some(n) = r.stages {
                *stages.entry(n).or_insert(0) += 1;
            }
        }
        let mut slow: Vec<(String, f64)> = rows.iter().map(|r| (r.file.clone(), r.ms)).collect();
        slow.sort_by(|a, b| b.1.total_cmp(&a.1));
        slow.truncate(5);
        Summary {
            parts: rows.len(),
            orientable: rows.iter().filter(|r| r.orientable == Some(true)).count(),
            not_orientable: rows.iter().filter(|r| r.orientable == Some(false)).count(),
            failed: rows.iter().filter(|r| r.failed).count(),
            stages,
            slowest: slow,
            wall_s,
            jobs,
        }
    }
}

/// The run as one JSON object.
#[derive(Debug, Serialize)]
pub struct BatchOut<'a> {
    pub rows: &'a [Row],
    pub summary: &'a Summary,
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(String::new, |v| format!("{v:.digits$}"))
}

/// The top belt speed as `plan` says it: a number, `none` (no speed is
/// stable), `unlimited`, or empty without the report.
fn belt(r: &Row, digits: usize) -> String {
    match (r.stable_push_analysed, r.top_belt_speed) {
        (false, _) => String::new(),
        (true, None) => "unlimited".into(),
        (true, Some(v)) if v <= 0.0 => "none".into(),
        (true, Some(v)) => format!("{v:.digits$}"),
    }
}

/// RFC 4180 quoting.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One header line and one line a part.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "name,file,vertices,orientable,stages,narrowest_range_deg,push_tolerance_deg,center_tolerance,top_belt_speed,cycle_s,reason,ms\n",
    );
    for r in rows {
        let cells = [
            csv_field(&r.name),
            csv_field(&r.file),
            r.vertices.map_or_else(String::new, |v| v.to_string()),
            r.orientable.map_or_else(String::new, |o| o.to_string()),
            r.stages.map_or_else(String::new, |v| v.to_string()),
            opt(r.narrowest_range_deg, 3),
            opt(r.push_tolerance_deg, 3),
            opt(r.center_tolerance, 4),
            belt(r, 3),
            opt(r.cycle_s, 3),
            csv_field(r.reason.as_deref().unwrap_or("")),
            format!("{:.1}", r.ms),
        ];
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// The table for a terminal, and the summary.
pub fn text(rows: &[Row], sum: &Summary) -> String {
    let mut s = format!(
        "{:<24} {:>6} {:>6} {:>8} {:>8} {:>9} {:>10} {:>8}  {}\n",
        "part", "verts", "stages", "range°", "push±°", "center±", "belt mm/s", "cycle s", "note"
    );
    for r in rows {
        let name: String = r.name.chars().take(24).collect();
        let belt = belt(r, 2);
        let note = match (&r.reason, r.failed, r.orientable) {
            (Some(why), true, _) => format!("error: {why}"),
            (Some(why), false, Some(false)) => format!("not orientable: {why}"),
            _ => String::new(),
        };
        s.push_str(&format!(
            "{name:<24} {:>6} {:>6} {:>8} {:>8} {:>9} {:>10} {:>8}  {}\n",
            r.vertices.map_or_else(String::new, |v| v.to_string()),
            r.stages.map_or_else(String::new, |v| v.to_string()),
            opt(r.narrowest_range_deg, 2),
            opt(r.push_tolerance_deg, 2),
            opt(r.center_tolerance, 3),
            belt,
            opt(r.cycle_s, 2),
            note.chars().take(200).collect::<String>()
        ));
    }
    s.push_str(&summary_text(sum));
    s
}

/// The summary lines.
pub fn summary_text(sum: &Summary) -> String {
    let hist: Vec<String> = sum
        .stages
        .iter()
        .map(|(k, n)| format!("{k} stage{}: {n}", if *k == 1 { "" } else { "s" }))
        .collect();
    let mut s = format!(
        "\norientable: {} of {} parts ({} not orientable, {} failed to load or plan)\n",
        sum.orientable, sum.parts, sum.not_orientable, sum.failed
    );
    if !hist.is_empty() {
        s.push_str(&format!("stages: {}\n", hist.join(", ")));
    }
    if !sum.slowest.is_empty() {
        let slow: Vec<String> = sum
            .slowest
            .iter()
            .map(|(f, ms)| format!("{f} {:.0} ms", ms))
            .collect();
        s.push_str(&format!("slowest: {}\n", slow.join(", ")));
    }
    s.push_str(&format!(
        "{:.2} s on {} job{}\n",
        sum.wall_s,
        sum.jobs,
        if sum.jobs == 1 { "" } else { "s" }
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_what_needs_it() {
        let r = Row::failed("a,b.toml", "x \"y\", z\n  at line 3", 1.0);
        let c = csv(&[r]);
        let line = c.lines().nth(1).unwrap();
        assert!(line.starts_with("\"a,b\",\"a,b.toml\","), "{line}");
        assert!(line.contains("\"x \"\"y\"\", z\""), "{line}");
        assert_eq!(c.lines().count(), 2);
    }
}
