//! `onejoc check`: the verdict, the tolerances and the stable pushes of a
//! saved plan on the current part.

use serde::Serialize;

use super::plan::{rounded, unstable_stages};
use super::speed_band;
use crate::plan::check::{CheckReport, CheckStatus};
use crate::plan::file::PlanFile;
use crate::stability::PlanStability;

/// `onejoc check --json`: the check and, when the plan is valid, the
/// stable-push analysis on the plan's machine.
#[derive(Debug, Serialize)]
pub struct CheckOut<'a> {
    /// The check.
    #[serde(flatten)]
    pub check: &'a CheckReport,
    /// The stable-push analysis, rounded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stable_push: Option<PlanStability>,
}

/// The JSON object.
pub fn check_json(rep: &CheckReport, stability: Option<&PlanStability>) -> String {
    super::json(&CheckOut {
        check: rep,
        stable_push: stability.map(|s| rounded(s.clone())),
    })
}

/// The verdict on one line, as `check` prints it and the dashboard shows it.
pub fn verdict_line(status: &CheckStatus) -> String {
    match status {
        CheckStatus::Valid => "valid".to_string(),
        CheckStatus::NoLongerOrients { stage, reason } if *stage > 0 => {
            format!("no longer orients: stage {stage}: {reason}")
        }
        CheckStatus::NoLongerOrients { reason, .. } => format!("no longer orients: {reason}"),
    }
}

/// The text.
pub fn check_text(
    rep: &CheckReport,
    plan: &PlanFile,
    part_name: &str,
    units: &str,
    stability: Option<&PlanStability>,
) -> String {
    let mut s = String::new();
    match &rep.status {
        CheckStatus::Valid => s.push_str(&format!(
            "valid: {} bring{} {} to {:.3}° against the {} stop\n",
            crate::plan::stages_word(plan.stages.len()),
            if plan.stages.len() == 1 { "s" } else { "" },
            part_name,
            plan.fin.orientation_deg,
            plan.fin.stop.as_str()
        )),
        st => {
            s.push_str(&verdict_line(st));
            s.push('\n');
        }
    }
    if let Some([c, cp]) = rep.center_tolerance {
        let push = rep
            .push_tolerance_deg
            .map_or("any".into(), |t| format!("±{t:.3}°"));
        s.push_str(&format!(
            "tolerances: push {push}; center of friction within {c:.3} {units} (pushes alone: {cp:.3})\n"
        ));
    }
    if let Some(r) = &rep.reach {
        s.push_str(&r.line(units));
        s.push('\n');
    }
    if let Some(st) = stability {
        let bad = unstable_stages(st);
        let top = speed_band(st.least_belt_speed, st.top_belt_speed, units);
        s.push_str(&if bad.is_empty() {
            format!(
                "stable pushes: every push and tilt return is stable at {} {units}/s (top belt speed {top})\n",
                super::num(st.belt_speed)
            )
        } else {
            format!(
                "warning: pushes not stable at {} {units}/s in stage {} (top belt speed {top}; details with --json)\n",
                super::num(st.belt_speed),
                bad.join(", ")
            )
        });
    }
    for n in &rep.notes {
        s.push_str(&format!("note: {n}\n"));
    }
    s
}
