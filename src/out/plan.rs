//! `onejoc plan`: the JSON object and the numbered steps.

use serde::Serialize;

use super::{fmt_degs, r9, sig9, speed, speed_band};
use crate::angle::{deg, out_deg};
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::plan::report::{Cycle, PlanFigures};
use crate::plan::robust::Robustness;
use crate::stability::PlanStability;

/// One stage in the plan report.
#[derive(Debug, Serialize)]
pub struct StageOut {
    /// Push angle, degrees, CCW positive.
    pub push_deg: f64,
    /// Its equivalence range, degrees.
    pub range_deg: [f64; 2],
    /// Width of the range, degrees.
    pub range_width_deg: f64,
    /// Tilt before the push: `cw` (to the right stop) or `ccw`.
    pub tilt: &'static str,
    /// Tilt angle, degrees.
    pub tilt_deg: f64,
    /// The stop the push uses.
    pub stop: &'static str,
    /// Possible orientations before, degrees.
    pub before_deg: Vec<f64>,
    /// Possible orientations after the catch, degrees.
    pub after_deg: Vec<f64>,
    /// Hull edges of `before_deg`.
    pub before_edges: Vec<usize>,
    /// Hull edges of `after_deg`.
    pub after_edges: Vec<usize>,
    /// Smallest distance from any possible `s - alpha` to a divergent
    /// orientation, degrees.
    pub divergent_clearance_deg: f64,
    /// Smallest stability margin of the possible edges.
    pub stability_margin: f64,
    /// Warnings, as text.
    pub warnings: Vec<String>,
}

/// `onejoc plan --json`.
#[derive(Debug, Serialize)]
pub struct PlanOut {
    /// Whether a plan was found.
    pub orientable: bool,
    /// Why not, when not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Part name.
    pub part: String,
    /// Length units.
    pub units: String,
    /// Planner used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<crate::plan::Planner>,
    /// Allowed push range, degrees.
    pub push_range_deg: [f64; 2],
    /// Minimum range width, degrees.
    pub min_range_deg: f64,
    /// Tilt cap, degrees.
    pub tilt_cap_deg: f64,
    /// Symmetry period, degrees.
    pub period_deg: f64,
    /// Orientations after the initial catch.
    pub initial_deg: Vec<f64>,
    /// The stages.
    pub stages: Vec<StageOut>,
    /// Final orientation, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_deg: Option<f64>,
    /// Final hull edge.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_edge: Option<usize>,
    /// Final tilt, `cw` or `ccw`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_tilt: Option<&'static str>,
    /// Final tilt angle, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_tilt_deg: Option<f64>,
    /// The stop the part ends against.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_stop: Option<&'static str>,
    /// Warnings on the final tilt.
    pub final_warnings: Vec<String>,
    /// Remarks.
    pub notes: Vec<String>,
    /// Cycle time at the machine's speeds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycle: Option<Cycle>,
    /// The plan's figures: narrowest range, smallest clearance, smallest
    /// tilt limit (degrees).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robustness: Option<Robustness>,
    /// How many shortest plans exist (robust planner).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortest_plans: Option<f64>,
    /// Whether `shortest_plans` is exact (else a lower bound).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortest_plans_exact: Option<bool>,
    /// The largest push error that leaves every stage's outcome unchanged, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub push_tolerance_deg: Option<f64>,
    /// The largest radius around the nominal center of friction for which
    /// the plan still works, in the part's units (proven for the disk).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center_tolerance: Option<f64>,
    /// The same for the pushes and catches alone (ignoring the tilts).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center_tolerance_pushes: Option<f64>,
    /// With `--extra-stages`: the best figures for each plan length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tradeoff: Option<Vec<TradeoffRow>>,
    /// Stable-push analysis at the machine's speeds: per stage, the top
    /// belt speed, the shortest fence.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stable_push: Option<crate::stability::PlanStability>,
    /// Where the plan's landings come closest to a fence end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reach: Option<crate::plan::reach::ReachOut>,
}

/// One row of the length / robustness trade-off.
#[derive(Debug, Serialize)]
pub struct TradeoffRow {
    /// Plan length.
    pub stages: usize,
    /// The best figures of a plan of that length.
    pub robustness: Robustness,
}

/// The plan report: the outcome, and for a plan its figures and its
/// stable-push analysis (both computed by the core), rounded for output.
/// Whether the stable-push report runs (`--analysis full`, the default for
/// `plan`) or only the plan and its figures (`plan`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    Plan,
    Full,
}

/// The report of a planner's outcome: the replay of its plan, the cycle's
/// figures, the stable-push report (with `Analysis::Full`) and the fence's
/// reach. `plan` and `batch` both render this value.
pub fn planned(
    part: &Part,
    pf: &PushFunction,
    opts: &crate::plan::PlanOptions,
    outcome: &crate::plan::PlanOutcome,
    analysis: Analysis,
) -> (PlanOut, Option<crate::plan::replay::Trace>) {
    use crate::plan::PlanOutcome;
    use crate::plan::program::FenceProgram;
    use crate::stability::PushStage;
    let m = &opts.machine;
    let (figures, stability, trace) = match outcome {
        PlanOutcome::Plan(p) => {
            let trace = crate::plan::replay::replay_plan(pf, p);
            let program = FenceProgram::new(&trace, part, pf, m);
            let st = (analysis == Analysis::Full && !p.stages.is_empty())
                .then(|| crate::stability::analyze(part, pf, &PushStage::of_trace(pf, &trace), m));
            (Some(PlanFigures::of(pf, p, &program, m)), st, Some(trace))
        }
        _ => (None, None, None),
    };
    let mut rep = plan_report(
        part,
        pf,
        opts,
        outcome,
        figures.as_ref(),
        stability.as_ref(),
    );
    rep.reach = trace
        .as_ref()
        .and_then(|t| crate::plan::reach::ReachOut::of(t, pf));
    (rep, trace)
}

pub fn plan_report(
    part: &Part,
    pf: &PushFunction,
    opts: &crate::plan::PlanOptions,
    outcome: &crate::plan::PlanOutcome,
    figures: Option<&PlanFigures>,
    stability: Option<&PlanStability>,
) -> PlanOut {
    use crate::plan::{PlanOutcome, degs, sdeg};
    let mut out = PlanOut {
        orientable: false,
        reason: None,
        part: part.name.clone(),
        units: part.units.clone(),
        planner: None,
        push_range_deg: opts.push_range_deg,
        min_range_deg: opts.min_range_deg,
        tilt_cap_deg: opts.tilt_cap_deg,
        period_deg: r9(deg(pf.period())),
        initial_deg: degs(pf, &(0..pf.classes()).collect::<Vec<_>>()),
        stages: vec![],
        final_deg: None,
        final_edge: None,
        final_tilt: None,
        final_tilt_deg: None,
        final_stop: None,
        final_warnings: vec![],
        notes: vec![],
        cycle: None,
        robustness: None,
        shortest_plans: None,
        shortest_plans_exact: None,
        push_tolerance_deg: None,
        center_tolerance: None,
        center_tolerance_pushes: None,
        tradeoff: None,
        stable_push: None,
        reach: None,
    };
    match outcome {
        PlanOutcome::NotOrientable { reason } | PlanOutcome::SearchLimit { reason, .. } => {
            out.reason = Some(reason.clone());
        }
        PlanOutcome::Plan(p) => {
            out.orientable = true;
            out.planner = Some(p.planner);
            out.stages = p
                .stages
                .iter()
                .map(|s| StageOut {
                    push_deg: sdeg(s.push),
                    range_deg: [
                        crate::angle::sdeg_of(s.range.0),
                        crate::angle::sdeg_of(s.range.1),
                    ],
                    range_width_deg: r9(deg(s.width())),
                    tilt: s.tilt.as_str(),
                    tilt_deg: r9(deg(s.tilt_angle)),
                    stop: s.tilt.stop().as_str(),
                    before_deg: degs(pf, &s.before),
                    after_deg: degs(pf, &s.after),
                    before_edges: s.before.iter().map(|&j| pf.stable[j].edge).collect(),
                    after_edges: s.after.iter().map(|&j| pf.stable[j].edge).collect(),
                    divergent_clearance_deg: r9(deg(s.clearance)),
                    stability_margin: r9(s.margin),
                    warnings: s.warnings.iter().map(|w| w.to_string()).collect(),
                })
                .collect();
            out.final_deg = Some(out_deg(pf.stable[p.final_stable].angle));
            out.final_edge = Some(pf.stable[p.final_stable].edge);
            out.final_tilt = Some(p.final_tilt.as_str());
            out.final_tilt_deg = Some(r9(deg(p.final_tilt_angle)));
            out.final_stop = Some(p.final_tilt.stop().as_str());
            out.final_warnings = p.final_warnings.iter().map(|w| w.to_string()).collect();
            out.notes = p.notes.clone();
            if let Some((n, exact)) = p.shortest_plans {
                out.shortest_plans = Some(n);
                out.shortest_plans_exact = Some(exact);
            }
            if let Some(f) = figures {
                let mut c = f.cycle.clone();
                for st in &mut c.steps {
                    st.seconds = r9(st.seconds);
                }
                c.total_s = r9(c.total_s);
                c.parts_per_minute = r9(c.parts_per_minute);
                out.cycle = Some(c);
                out.robustness = f.robustness.map(|r| Robustness {
                    range_deg: r9(r.range_deg),
                    clearance_deg: r9(r.clearance_deg),
                    tilt_deg: r9(r.tilt_deg),
                });
                out.push_tolerance_deg = f.push_tolerance.map(|t| r9(deg(t)));
                out.center_tolerance = Some(r9(f.center_tolerance));
                out.center_tolerance_pushes = Some(r9(f.center_tolerance_pushes));
            }
            if let Some(st) = stability {
                let st = rounded(st.clone());
                for (so, sr) in out.stages.iter_mut().zip(&st.stages) {
                    so.warnings.extend(stability_warnings(sr, &st, &part.units));
                }
                for sr in st.stages.iter().filter(|s| s.final_tilt) {
                    out.final_warnings
                        .extend(stability_warnings(sr, &st, &part.units));
                }
                out.stable_push = Some(st);
            }
        }
    }
    out
}

/// A stable-push analysis with its figures rounded for output (9 decimals).
pub fn rounded(mut st: crate::stability::PlanStability) -> crate::stability::PlanStability {
    let r = |x: Option<f64>| x.map(r9);
    let v = |x: Option<f64>| x.map(sig9);
    for s in &mut st.stages {
        s.top_belt_speed = v(s.top_belt_speed);
        s.least_belt_speed = sig9(s.least_belt_speed);
        s.tilt_deg = r9(s.tilt_deg);
        for c in &mut s.cases {
            c.leaves_at_deg = r(c.leaves_at_deg);
            c.return_leaves_at_deg = r(c.return_leaves_at_deg);
            c.top_belt_speed = v(c.top_belt_speed);
            c.least_belt_speed = sig9(c.least_belt_speed);
        }
    }
    st.top_belt_speed = v(st.top_belt_speed);
    st.least_belt_speed = sig9(st.least_belt_speed);
    st.shortest_fence = r(st.shortest_fence);
    st.fence_length = r9(st.fence_length);
    st
}

/// One warning per orientation whose push is not stable at the machine's
/// speeds.
pub fn stability_warnings(
    s: &crate::stability::StageReport,
    st: &crate::stability::PlanStability,
    units: &str,
) -> Vec<String> {
    s.cases
        .iter()
        .filter_map(|c| {
            let at = c.leaves_at_deg?;
            let sp = |v: f64| speed(Some(v), units);
            let least = c.least_belt_speed;
            let top = match c.top_belt_speed {
                Some(v) if v > 0.0 && least > 0.0 => {
                    format!("stable from {} to {}", sp(least), sp(v))
                }
                Some(v) if v > 0.0 => format!("stable below {}", sp(v)),
                None if least > 0.0 => format!("stable at any speed from {}", sp(least)),
                None => "stable at other speeds".to_string(),
                _ => c
                    .why_unstable
                    .clone()
                    .unwrap_or_else(|| "not stable at any belt speed on this fence".to_string()),
            };
            Some(if at <= 0.0 {
                format!(
                    "from {:.3}° the push is not stable at {} {units}/s from its start ({top})",
                    c.orientation_deg, super::num(st.belt_speed)
                )
            } else {
                format!(
                    "from {:.3}° the push leaves V_stable {at:.1}° in at {} {units}/s ({top})",
                    c.orientation_deg, super::num(st.belt_speed)
                )
            })
        })
        .chain(s.cases.iter().filter_map(|c| {
            let at = c.return_leaves_at_deg?;
            Some(format!(
                "from {:.3}° the fence's return from the {:.1}° tilt leaves V_stable at {at:.1}° at {} {units}/s{}",
                c.orientation_deg,
                s.tilt_deg,
                super::num(st.belt_speed),
                c.why_unstable
                    .as_ref()
                    .map_or(String::new(), |w| format!(" ({w})"))
            ))
        }))
        .collect()
}

/// The stages (1-based, or "the final tilt") whose push or tilt return is
/// not stable at the machine's speeds.
pub fn unstable_stages(st: &crate::stability::PlanStability) -> Vec<String> {
    st.stages
        .iter()
        .filter(|x| !x.stable)
        .map(|x| {
            if x.final_tilt {
                "the final tilt".to_string()
            } else {
                x.stage.to_string()
            }
        })
        .collect()
}

/// The human-readable plan: a numbered list of steps.
pub fn plan_text(p: &PlanOut) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: pushes in ({}°, {}°), minimum range {}°, tilt cap {}°",
        p.part, p.push_range_deg[0], p.push_range_deg[1], p.min_range_deg, p.tilt_cap_deg
    );
    if !p.orientable {
        let _ = writeln!(
            s,
            "not orientable: {}",
            p.reason.as_deref().unwrap_or("no plan found")
        );
        return s;
    }
    let _ = writeln!(
        s,
        "{} (period {}°)",
        crate::plan::stages_word(p.stages.len()),
        p.period_deg
    );
    let _ = writeln!(s);
    let mut n = 1;
    let _ = writeln!(
        s,
        "{n:>3}. catch at 0°                  -> {}",
        fmt_degs(&p.initial_deg)
    );
    for (k, st) in p.stages.iter().enumerate() {
        n += 1;
        let _ = writeln!(
            s,
            "{n:>3}. tilt {:<3} {:>6.2}° to the {} stop",
            st.tilt, st.tilt_deg, st.stop
        );
        n += 1;
        let _ = writeln!(
            s,
            "{n:>3}. push {:>8.3}°  (range {:.3}° .. {:.3}°, width {:.3}°, clearance {:.3}°)",
            st.push_deg,
            st.range_deg[0],
            st.range_deg[1],
            st.range_width_deg,
            st.divergent_clearance_deg
        );
        n += 1;
        let _ = writeln!(
            s,
            "{n:>3}. catch at 0°                  -> {}",
            fmt_degs(&st.after_deg)
        );
        for w in &st.warnings {
            let _ = writeln!(s, "     ! stage {}: {w}", k + 1);
        }
    }
    n += 1;
    let _ = writeln!(
        s,
        "{n:>3}. tilt {:<3} {:>6.2}° to the {} stop",
        p.final_tilt.unwrap_or("cw"),
        p.final_tilt_deg.unwrap_or(0.0),
        p.final_stop.unwrap_or("right")
    );
    for w in &p.final_warnings {
        let _ = writeln!(s, "     ! final tilt: {w}");
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "final: resting on hull edge {} at {:.3}° against the {} stop",
        p.final_edge.unwrap_or(0),
        p.final_deg.unwrap_or(0.0),
        p.final_stop.unwrap_or("right")
    );
    for note in &p.notes {
        let _ = writeln!(s, "note: {note}");
    }
    if let (Some(r), Some(n)) = (&p.robustness, p.shortest_plans)
        && n == 1.0
        && p.shortest_plans_exact != Some(false)
    {
        let _ = writeln!(
            s,
            "the only shortest plan: narrowest range {:.3}°, clearance {:.3}°, tilt limit {:.2}°",
            r.range_deg, r.clearance_deg, r.tilt_deg
        );
    } else if let (Some(r), Some(n)) = (&p.robustness, p.shortest_plans) {
        let _ = writeln!(
            s,
            "the most robust of {}{} shortest plans: narrowest range {:.3}°, clearance {:.3}°, tilt limit {:.2}°",
            if p.shortest_plans_exact == Some(false) {
                "at least "
            } else {
                ""
            },
            if n >= 9.0e15 {
                "9e15+".to_string()
            } else {
                format!("{n:.0}")
            },
            r.range_deg,
            r.clearance_deg,
            r.tilt_deg
        );
    }
    let push_tol = p
        .push_tolerance_deg
        .map_or("any".to_string(), |t| format!("±{t:.3}°"));
    if let (Some(ct), Some(cp)) = (p.center_tolerance, p.center_tolerance_pushes) {
        let _ = writeln!(
            s,
            "tolerances: push {push_tol}; center of friction within {ct:.3} {} of nominal (pushes alone: {cp:.3}; proven for the whole disk)",
            p.units
        );
        if let Some(r) = &p.reach {
            let _ = writeln!(s, "{}", r.line(&p.units));
        }
        if ct < cp {
            let _ = writeln!(
                s,
                "note: a tilt at exactly an edge's limit limits the center tolerance; tilt less to gain margin"
            );
        }
    }
    if let Some(rows) = &p.tradeoff {
        let _ = writeln!(s);
        let _ = writeln!(s, "  stages   narrowest range   clearance   tilt limit");
        for r in rows {
            let _ = writeln!(
                s,
                "  {:>6}   {:>14.3}°   {:>8.3}°   {:>9.2}°",
                r.stages, r.robustness.range_deg, r.robustness.clearance_deg, r.robustness.tilt_deg
            );
        }
    }
    if let Some(st) = &p.stable_push {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "stable pushes at belt {} {u}/s, pushes {}°/s, tilt returns {}°/s, fence {:.1} {u}: {}",
            super::num(st.belt_speed),
            st.push_speed_deg,
            st.tilt_speed_deg,
            st.fence_length,
            if st.stable {
                "every push and tilt return is stable".to_string()
            } else {
                format!("not stable in stage {}", unstable_stages(st).join(", "))
            },
            u = p.units
        );
        for x in &st.stages {
            if x.final_tilt {
                let _ = writeln!(
                    s,
                    "  final tilt {:>10.3}°  {:<10}  top belt speed {} (its return)",
                    x.tilt_deg,
                    if x.stable { "stable" } else { "NOT stable" },
                    speed_band(x.least_belt_speed, x.top_belt_speed, &p.units),
                );
                continue;
            }
            let _ = writeln!(
                s,
                "  stage {:<3} push {:>8.3}°  {:<10}  top belt speed {}{}",
                x.stage,
                x.push_deg,
                if x.stable { "stable" } else { "NOT stable" },
                speed_band(x.least_belt_speed, x.top_belt_speed, &p.units),
                match x.limited_by {
                    Some(crate::stability::Motion::TiltReturn) => " (the tilt's return)",
                    _ => "",
                }
            );
        }
        let _ = writeln!(
            s,
            "  plan top belt speed: {}{}; shortest fence at {} {u}/s: {}",
            speed_band(st.least_belt_speed, st.top_belt_speed, &p.units),
            st.limited_by.map_or(String::new(), |b| if b.final_tilt {
                format!(
                    ", set by the final tilt's return from {:.3}°",
                    b.orientation_deg
                )
            } else {
                format!(
                    ", set by stage {}'s {} from {:.3}°",
                    b.stage,
                    b.motion.as_str(),
                    b.orientation_deg
                )
            }),
            super::num(st.belt_speed),
            st.shortest_fence
                .map_or("none (slow the belt)".to_string(), |f| format!(
                    "{f:.1} {}",
                    p.units
                )),
            u = p.units
        );
    }
    if let Some(c) = &p.cycle {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "cycle time at belt {} mm/s, pushes {}°/s, tilts {}°/s: at most {:.1} s ({:.2} parts/min)",
            super::num(c.machine.belt_speed),
            c.machine.push_speed_deg,
            c.machine.tilt_speed_deg,
            c.total_s,
            c.parts_per_minute
        );
        for st in &c.steps {
            let _ = writeln!(
                s,
                "  {:<22} {}{:>7.2} s",
                st.step,
                if st.bound { "<=" } else { "  " },
                st.seconds
            );
        }
    }
    s
}
