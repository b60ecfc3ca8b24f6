//! Checking a saved plan against the current part (`onejoc check`): the
//! verdict of its [replay](super::replay), and when it still orients the
//! part, its tolerances on the part as it is now.

use serde::Serialize;

use super::file::PlanFile;
use super::replay::{Trace, Verdict, replay_file};
use crate::angle::{deg, round_deg};
use crate::mechanics::PushFunction;

/// How a saved plan fares on the current part.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum CheckStatus {
    /// The plan still brings every start to its saved final orientation.
    Valid,
    /// The plan no longer orients the part.
    NoLongerOrients {
        /// 1-based stage where it breaks (0: the final tilt or the end).
        stage: usize,
        /// What goes wrong there.
        reason: String,
    },
}

impl CheckStatus {
    /// The status of a replay's verdict.
    pub fn of(v: &Verdict) -> CheckStatus {
        match v {
            Verdict::Valid => CheckStatus::Valid,
            Verdict::Breaks(b) => CheckStatus::NoLongerOrients {
                stage: b.at.number(),
                reason: b.reason.to_string(),
            },
        }
    }
}

/// The result of checking a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// Where the plan's landings come closest to a fence end, on the saved
    /// machine.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reach: Option<super::reach::ReachOut>,
    /// Valid or not, and where it breaks.
    #[serde(flatten)]
    pub status: CheckStatus,
    /// The part file's content differs from the one the plan was saved for.
    pub part_changed: bool,
    /// The plan was saved for a part of another name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub saved_for: Option<String>,
    /// Things that still work but differ from the saved plan.
    pub notes: Vec<String>,
    /// Possible orientations after each stage, degrees (as executed now).
    pub states_deg: Vec<Vec<f64>>,
    /// When valid: the largest push error that changes no stage's outcome, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub push_tolerance_deg: Option<f64>,
    /// When valid: the largest center-of-friction error the plan survives
    /// (proven for the disk), and the same for its pushes alone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center_tolerance: Option<[f64; 2]>,
}

/// Check `plan` on the part named `part_name` with push function `pf`,
/// whose file hashes to `part_sha256`. Also returns the replay.
pub fn check_plan(
    pf: &PushFunction,
    plan: &PlanFile,
    part_name: &str,
    part_sha256: &str,
) -> (CheckReport, Trace) {
    // The landings on the saved machine's fence.
    let fence = super::reach::Fence::of(&plan.options.machine, pf);
    let trace = replay_file(pf, plan, part_name, part_sha256, Some(&fence));
    let (mut push_tol, mut center_tol) = (None, None);
    if let Some(p) = trace.plan(&plan.options, plan.planner) {
        let pt = super::tolerance::push_tolerance(&p);
        push_tol = pt.is_finite().then(|| round_deg(deg(pt)));
        let r = |x: f64| (x * 1e9).round() / 1e9;
        center_tol = Some([
            r(super::tolerance::center_tolerance(pf, &p, true)),
            r(super::tolerance::center_tolerance(pf, &p, false)),
        ]);
    }
    let prov = trace.provenance.clone();
    let report = CheckReport {
        status: CheckStatus::of(&trace.verdict),
        part_changed: prov.as_ref().is_some_and(|p| p.part_changed),
        saved_for: prov.and_then(|p| p.saved_for),
        notes: trace.notes(),
        states_deg: trace.states_deg(pf),
        push_tolerance_deg: push_tol,
        center_tolerance: center_tol,
        reach: super::reach::ReachOut::of(&trace, pf),
    };
    (report, trace)
}
