//! Plan files (TOML): the part's path and content hash, the options, the
//! stages and the final orientation.

// A file error carries the file's text for the caret display; it is made
// once per failed load, so its size on the stack does not matter.
#![allow(clippy::result_large_err)]

use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::{Plan, PlanOptions, Planner, degs};
use crate::angle::{deg, out_deg, round_deg, sdeg_of};
use crate::diag::FileError;
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, TiltDir};

/// A saved plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    /// The part file, relative to the plan file's folder.
    pub part: String,
    /// SHA-256 of the part file's bytes when the plan was saved.
    pub part_sha256: String,
    /// The part's name.
    pub part_name: String,
    /// Which planner made the plan.
    pub planner: Planner,
    /// Planner options.
    pub options: PlanOptions,
    /// The stages.
    #[serde(default)]
    pub stages: Vec<StageFile>,
    /// The final tilt and orientation.
    #[serde(rename = "final")]
    pub fin: FinalFile,
    /// The least distance from the part to a fence end at any landing on
    /// the saved machine, mm (`check` recomputes it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach_margin_mm: Option<f64>,
    /// The geometric tolerance the part was planned at, in its units
    /// (dips shallower than it merged; 0: exact). `check`, `simulate`, the
    /// dashboard and `render` load the part at it, unless
    /// `--part-tolerance` says otherwise. (Older plans without it: the
    /// part file's own.)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part_tolerance: Option<f64>,
}

/// One saved stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageFile {
    /// Push angle, degrees, CCW positive.
    pub push_deg: f64,
    /// Its equivalence range, degrees.
    pub range_deg: [f64; 2],
    /// Tilt before the push.
    pub tilt: TiltDir,
    /// Tilt angle, degrees.
    pub tilt_deg: f64,
    /// Possible orientations before, degrees.
    pub before_deg: Vec<f64>,
    /// Possible orientations after the catch, degrees.
    pub after_deg: Vec<f64>,
}

/// The saved end of the plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinalFile {
    /// Final orientation, degrees.
    pub orientation_deg: f64,
    /// Hull edge the part rests on.
    pub edge: usize,
    /// The stop it ends against.
    pub stop: Stop,
    /// The final tilt.
    pub tilt: TiltDir,
    /// Final tilt angle, degrees.
    pub tilt_deg: f64,
}

/// SHA-256 of bytes, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl PlanFile {
    /// The saved form of `plan` for the part file at `part_rel` (relative to
    /// the plan's folder) with content `part_bytes`.
    pub fn from_plan(
        plan: &Plan,
        pf: &PushFunction,
        part_name: &str,
        part_rel: &str,
        part_bytes: &[u8],
    ) -> PlanFile {
        PlanFile {
            part: part_rel.to_string(),
            part_sha256: sha256_hex(part_bytes),
            part_name: part_name.to_string(),
            planner: plan.planner,
            options: plan.options.clone(),
            stages: plan
                .stages
                .iter()
                .map(|s| StageFile {
                    push_deg: sdeg_of(s.push),
                    range_deg: [sdeg_of(s.range.0), sdeg_of(s.range.1)],
                    tilt: s.tilt,
                    tilt_deg: round_deg(deg(s.tilt_angle)),
                    before_deg: degs(pf, &s.before),
                    after_deg: degs(pf, &s.after),
                })
                .collect(),
            fin: FinalFile {
                orientation_deg: out_deg(pf.stable[plan.final_stable].angle),
                edge: pf.stable[plan.final_stable].edge,
                stop: plan.final_tilt.stop(),
                tilt: plan.final_tilt,
                tilt_deg: round_deg(deg(plan.final_tilt_angle)),
            },
            reach_margin_mm: super::replay::replay_plan(pf, plan)
                .reach_margin()
                .map(|m| (m.margin_mm * 1e6).round() / 1e6),
            part_tolerance: Some(pf.tolerance),
        }
    }

    /// As TOML text, with a header comment.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        let body = toml::to_string(self)?;
        Ok(format!(
            "# onejoc plan for {} ({}). Check it with: onejoc check <this file>\n{body}",
            self.part_name,
            super::stages_word(self.stages.len())
        ))
    }

    /// Parse a plan file's text.
    pub fn from_toml(text: &str) -> Result<PlanFile, toml::de::Error> {
        toml::from_str(text)
    }
}

/// Parse the text of a plan file read from `path` (used in messages), with
/// the line, column and a fix for every error.
pub fn parse_plan(path: &str, text: &str) -> Result<PlanFile, FileError> {
    let file = parse_toml(path, text)?;
    // Every number in range (the same checks as the command line's flags).
    if let Err(bad) = file.validate() {
        return Err(FileError::new(
            path,
            text,
            locate(text, &bad.key),
            bad.message,
            bad.help,
        ));
    }
    Ok(file)
}

/// A saved plan's number out of its range: where (a dotted key, array
/// items by index) and what to fix.
#[derive(Debug, Clone, PartialEq)]
pub struct BadValue {
    /// `options.machine.belt_speed`, `stages.0.push_deg`.
    pub key: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: &'static str,
}

impl PlanFile {
    /// Check every number of the plan: its options (with the machine's
    /// ranges, [`crate::limits`]), each stage's push, range, tilt and
    /// orientations, the end.
    pub fn validate(&self) -> Result<(), BadValue> {
        use super::options::OptionsError as E;
        let bad = |key: &str, message: String, help: &'static str| BadValue {
            key: key.to_string(),
            message,
            help,
        };
        const FIX: &str = "write the plan again with onejoc plan PART --out, or fix the value";
        if let Err(e) = self.options.validate() {
            let key = match &e {
                E::BadRange { .. } => "options.push_range_deg",
                E::BadMinRange(_) => "options.min_range_deg",
                E::BadTiltCap(_) => "options.tilt_cap_deg",
                E::BadCenterRadius(_) => "options.center_radius",
                E::OutOfRange(o) => o.limit.key,
            };
            let message = match &e {
                E::OutOfRange(o) => o.key_text(),
                other => other.to_string(),
            };
            return Err(bad(key, message, FIX));
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        for (k, s) in self.stages.iter().enumerate() {
            let key = |f: &str| format!("stages.{k}.{f}");
            if !(s.push_deg.is_finite() && s.push_deg.abs() <= 180.0) {
                return Err(bad(
                    &key("push_deg"),
                    format!(
                        "stage {}: push_deg = {}: a push is a number of degrees from -180 to 180",
                        k + 1,
                        s.push_deg
                    ),
                    FIX,
                ));
            }
            if !(finite(&s.range_deg) && s.range_deg[0] <= s.range_deg[1]) {
                return Err(bad(
                    &key("range_deg"),
                    format!(
                        "stage {}: range_deg = {:?}: a range is two finite angles, the smaller first",
                        k + 1,
                        s.range_deg
                    ),
                    FIX,
                ));
            }
            if !(s.tilt_deg.is_finite() && (0.0..90.0).contains(&s.tilt_deg)) {
                return Err(bad(
                    &key("tilt_deg"),
                    format!(
                        "stage {}: tilt_deg = {}: a tilt is from 0 to below 90 degrees",
                        k + 1,
                        s.tilt_deg
                    ),
                    FIX,
                ));
            }
            for (f, v) in [("before_deg", &s.before_deg), ("after_deg", &s.after_deg)] {
                if !finite(v) {
                    return Err(bad(
                        &key(f),
                        format!("stage {}: {f} holds a number that is not finite", k + 1),
                        FIX,
                    ));
                }
            }
        }
        let f = &self.fin;
        if !f.orientation_deg.is_finite() {
            return Err(bad(
                "final.orientation_deg",
                format!(
                    "final orientation_deg = {}: an orientation is a finite angle",
                    f.orientation_deg
                ),
                FIX,
            ));
        }
        if !(f.tilt_deg.is_finite() && (0.0..90.0).contains(&f.tilt_deg)) {
            return Err(bad(
                "final.tilt_deg",
                format!(
                    "final tilt_deg = {}: a tilt is from 0 to below 90 degrees",
                    f.tilt_deg
                ),
                FIX,
            ));
        }
        if let Some(r) = self.reach_margin_mm
            && !r.is_finite()
        {
            return Err(bad(
                "reach_margin_mm",
                format!("reach_margin_mm = {r}: a margin is a finite length"),
                FIX,
            ));
        }
        if let Some(t) = self.part_tolerance
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(bad(
                "part_tolerance",
                format!("part_tolerance = {t}: a tolerance is a length >= 0 (0: exact)"),
                FIX,
            ));
        }
        Ok(())
    }
}

/// The span of the value at dotted `key` in TOML `text` (array items by
/// index), if it is there.
fn locate(text: &str, key: &str) -> Option<std::ops::Range<usize>> {
    use toml::de::{DeTable, DeValue};
    fn walk<'a>(
        v: &'a toml::Spanned<DeValue<'a>>,
        mut parts: std::str::Split<'_, char>,
    ) -> Option<std::ops::Range<usize>> {
        let Some(p) = parts.next() else {
            return Some(v.span());
        };
        match v.get_ref() {
            DeValue::Table(t) => walk(t.iter().find(|(n, _)| n.get_ref().as_ref() == p)?.1, parts),
            DeValue::Array(a) => walk(a.get(p.parse::<usize>().ok()?)?, parts),
            _ => None,
        }
    }
    let doc = DeTable::parse(text).ok()?;
    let mut parts = key.split('.');
    let first = parts.next()?;
    let v = doc
        .get_ref()
        .iter()
        .find(|(n, _)| n.get_ref().as_ref() == first)?
        .1;
    walk(v, parts)
}

fn parse_toml(path: &str, text: &str) -> Result<PlanFile, FileError> {
    PlanFile::from_toml(text).map_err(|e| {
        let msg = e.message().trim().to_string();
        let help = if looks_like_a_part(text) {
            "this is a part file; give a plan file (onejoc plan PART --out plans/NAME.toml writes one)"
        } else if msg.contains("unknown field") || msg.contains("missing field") {
            "a plan file has part, part_sha256, part_name, planner, [options], [[stages]] and [final] (onejoc plan PART --out writes one)"
        } else {
            "fix the TOML here, or write the plan again with onejoc plan PART --out"
        };
        FileError::new(path, text, e.span(), msg, help)
    })
}

/// Read and parse a plan file.
pub fn load_plan(path: &Path) -> Result<PlanFile, FileError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| FileError::io(&shown, "plan", &e))?;
    parse_plan(&shown, &text)
}

/// The part a plan file's text names, even when the rest of it does not
/// parse (a half-written plan): its `part = "..."` line.
pub fn part_named_in(text: &str) -> Option<String> {
    if let Ok(t) = text.parse::<toml::Table>() {
        return t.get("part")?.as_str().map(str::to_string);
    }
    text.lines().find_map(|l| {
        let rest = l
            .trim()
            .strip_prefix("part")?
            .trim_start()
            .strip_prefix('=')?;
        let v = rest.trim();
        let v = v.strip_prefix('"')?;
        Some(v[..v.find('"')?].to_string())
    })
}

/// A part file given where a plan file was expected: it has vertices and
/// no stages.
fn looks_like_a_part(text: &str) -> bool {
    text.parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("vertices") && !t.contains_key("part_sha256"))
}

/// `.` and `..` resolved lexically (`plans/../parts/x.toml` is
/// `parts/x.toml`); a leading `..` of a relative path stays.
pub fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// The part file a plan file names: its `part`, relative to the plan's folder.
pub fn part_path_of(plan_path: &Path, part: &str) -> PathBuf {
    normalize(&plan_path.parent().unwrap_or(Path::new(".")).join(part))
}

/// `to` relative to the folder `from_dir` (both made absolute against the
/// current directory first), e.g. `../parts/x.toml`.
pub fn relative_path(from_dir: &Path, to: &Path) -> PathBuf {
    let abs = |p: &Path| -> PathBuf {
        if p.is_absolute() {
            normalize(p)
        } else {
            normalize(&std::env::current_dir().unwrap_or_default().join(p))
        }
    };
    let (f, t) = (abs(from_dir), abs(to));
    let fc: Vec<_> = f.components().collect();
    let tc: Vec<_> = t.components().collect();
    let common = fc.iter().zip(tc.iter()).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..fc.len() {
        out.push("..");
    }
    for c in &tc[common..] {
        out.push(c.as_os_str());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths() {
        assert_eq!(
            relative_path(Path::new("/a/plans"), Path::new("/a/parts/x.toml")),
            PathBuf::from("../parts/x.toml")
        );
        assert_eq!(
            relative_path(Path::new("/a"), Path::new("/a/x.toml")),
            PathBuf::from("x.toml")
        );
    }

    #[test]
    fn hash_is_sha256() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
