//! One replay of a plan: the machine's commands executed on a part, from
//! every orientation it may start in, under the paper's model (DOMAIN.md,
//! "The primitives"). A fresh plan and a saved one replay the same way; a
//! saved plan's pushes and tilt angles are what the machine is commanded,
//! never re-derived from the part.
//!
//! The [`Trace`] says, per stage and per possible orientation, where the
//! orientation was, the tilt commanded against that edge's limit, `s − α`
//! against the divergent orientations, and where it lands; and the first
//! stage that breaks and why ([`Verdict`]). `check`, `simulate --plan`,
//! `render --plan`, `export` and the dashboard all read it.
//!
//! Given the machine's fence, the replay also follows each release to its
//! landing ([`super::reach`]): where the part lands along the fence, how
//! close it comes to a fence end, and the first landing the machine cannot
//! make breaks the plan like any other fault.
//!
//! The replay continues past a break, so every view can show the whole
//! plan: a tilt above an edge's limit is replayed as if the edge held (the
//! model cannot say how the part pivots), and an orientation pushed exactly
//! onto a divergent one may land on either side, so both neighbouring
//! stable edges stay possible.
//!
//! ```
//! use onejoc::mechanics::PushFunction;
//! use onejoc::part::Part;
//! use onejoc::plan::{PlanOptions, PlanOutcome, plan_auto};
//! use onejoc::plan::replay::{Commands, Verdict, replay};
//!
//! let part = Part::new("t", &[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None).unwrap();
//! let pf = PushFunction::from_part(&part).unwrap();
//! let opts = PlanOptions::default();
//! let PlanOutcome::Plan(p) = plan_auto(&pf, &opts) else { panic!() };
//! let trace = replay(&pf, &Commands::of_plan(&p), opts.push_range_deg, None, None);
//! assert_eq!(trace.verdict, Verdict::Valid);
//! assert_eq!(trace.final_set.len(), 1);
//! ```

use std::fmt;

use serde::Serialize;

use super::file::PlanFile;
use super::program::{Step, StepKind};
use super::reach::{self, Fence, Miss, ReachLanding, ReachMargin};
use super::{
    NARROW_RANGE_DEG, Plan, PlanOptions, Planner, Stage, Warning, edge_warnings, members,
    range_containing, tilt_for_push,
};
use crate::angle::{self, ANGLE_TOL, deg, out_deg, rad, round_deg};
use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, TiltDir, tilt_limit};

/// Tilts are compared with limits to this many degrees (saved plans keep
/// nine decimals).
const TILT_TOL_DEG: f64 = 1e-6;
/// Saved orientations are compared to this many degrees.
const ORIENTATION_TOL_DEG: f64 = 1e-6;

/// One stage as the machine is commanded (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageCommand {
    /// The tilt before the push.
    pub tilt: TiltDir,
    /// Its angle.
    pub tilt_angle: f64,
    /// The push, CCW positive.
    pub push: f64,
}

/// What the machine is commanded: the stages and the final tilt.
#[derive(Debug, Clone, PartialEq)]
pub struct Commands {
    /// The stages.
    pub stages: Vec<StageCommand>,
    /// The final tilt and its angle.
    pub final_tilt: (TiltDir, f64),
}

impl Commands {
    /// A fresh plan's commands.
    pub fn of_plan(plan: &Plan) -> Commands {
        Commands {
            stages: plan
                .stages
                .iter()
                .map(|s| StageCommand {
                    tilt: s.tilt,
                    tilt_angle: s.tilt_angle,
                    push: s.push,
                })
                .collect(),
            final_tilt: (plan.final_tilt, plan.final_tilt_angle),
        }
    }

    /// A saved plan's commands, exactly as saved.
    pub fn of_file(file: &PlanFile) -> Commands {
        Commands {
            stages: file
                .stages
                .iter()
                .map(|s| StageCommand {
                    tilt: s.tilt,
                    tilt_angle: rad(s.tilt_deg),
                    push: rad(s.push_deg),
                })
                .collect(),
            final_tilt: (file.fin.tilt, rad(file.fin.tilt_deg)),
        }
    }
}

/// What a saved plan expected of the part (degrees, as saved).
#[derive(Debug, Clone, PartialEq)]
pub struct Expected {
    /// The possible orientations after each stage's catch.
    pub after_deg: Vec<Vec<f64>>,
    /// The final orientation.
    pub final_deg: f64,
}

impl Expected {
    /// What `file` expected.
    pub fn of_file(file: &PlanFile) -> Expected {
        Expected {
            after_deg: file.stages.iter().map(|s| s.after_deg.clone()).collect(),
            final_deg: file.fin.orientation_deg,
        }
    }
}

/// Where a saved plan comes from, against the part it is replayed on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Provenance {
    /// The part file's bytes differ from the ones the plan was saved for.
    pub part_changed: bool,
    /// The plan was saved for a part of another name: that name.
    pub saved_for: Option<String>,
}

impl Provenance {
    /// How `file` relates to a part named `part_name` whose file hashes to
    /// `part_sha256`.
    pub fn of(file: &PlanFile, part_name: &str, part_sha256: &str) -> Provenance {
        Provenance {
            part_changed: file.part_sha256 != part_sha256,
            saved_for: (file.part_name != part_name).then(|| file.part_name.clone()),
        }
    }

    /// The remarks to show, in words.
    pub fn notes(&self) -> Vec<String> {
        let mut v = Vec::new();
        if let Some(other) = &self.saved_for {
            v.push(format!("this plan was saved for {other}"));
        }
        if self.part_changed {
            v.push("the part file changed since the plan was saved".to_string());
        }
        v
    }
}

/// Where an orientation lands after a push and the catch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Landing {
    /// On this possible orientation (symmetry class).
    Stable(usize),
    /// Exactly on a divergent orientation: it may fall to either side.
    OnDivergent([usize; 2]),
}

impl Landing {
    /// The classes it may land in.
    pub fn classes(&self) -> Vec<usize> {
        match *self {
            Landing::Stable(c) => vec![c],
            Landing::OnDivergent([a, b]) if a == b => vec![a],
            Landing::OnDivergent([a, b]) => vec![a, b],
        }
    }
}

/// One possible orientation through one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct OrientationStep {
    /// The possible orientation before the stage (symmetry class; its
    /// stable edge is `pf.stable[class]`).
    pub class: usize,
    /// The tilt limit of its edge at the stage's stop (radians; the least
    /// over the class's members).
    pub tilt_limit: f64,
    /// `s − α`: the orientation relative to the fence when the part is
    /// released (radians in `[0, 2π)`).
    pub relative: f64,
    /// From `s − α` to the nearest divergent orientation (radians; the
    /// least over the class's members).
    pub clearance: f64,
    /// Where the catch leaves it.
    pub lands: Landing,
    /// Whether every landing is one the saved plan expected after the
    /// stage (`true` without an expectation).
    pub as_expected: bool,
}

/// One stage of a replay.
#[derive(Debug, Clone, PartialEq)]
pub struct StageTrace {
    /// What the machine is commanded.
    pub command: StageCommand,
    /// The possible orientations before (classes, sorted).
    pub before: Vec<usize>,
    /// Each of them through the stage.
    pub orientations: Vec<OrientationStep>,
    /// The possible orientations after the catch (classes, sorted).
    pub after: Vec<usize>,
    /// The equivalence range of `before` that holds the push, within the
    /// allowed push range (radians); `(α, α)` when the push is on a cut
    /// point or outside the range.
    pub range: (f64, f64),
    /// The least clearance over the orientations (radians).
    pub clearance: f64,
    /// The least stability margin of the possible edges.
    pub margin: f64,
    /// Warnings (narrow range, small tilt, nearly unstable edges).
    pub warnings: Vec<Warning>,
    /// What the saved plan expected after the stage (degrees).
    pub expected_after: Option<Vec<f64>>,
    /// Per possible stable edge before the stage (every member of
    /// `before`): its release and landing on the fence (empty without a
    /// fence).
    pub landings: Vec<(usize, ReachLanding)>,
}

/// Where a plan breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BreakAt {
    /// At this stage (0-based).
    Stage(usize),
    /// At the end: the final orientation or the final tilt.
    End,
}

impl BreakAt {
    /// The 1-based stage number (0 for the end), as `check --json` gives it.
    pub fn number(self) -> usize {
        match self {
            BreakAt::Stage(k) => k + 1,
            BreakAt::End => 0,
        }
    }
}

/// Why a plan breaks.
#[derive(Debug, Clone, PartialEq)]
pub enum BreakReason {
    /// The push is outside the plan's push range.
    PushOutOfRange {
        /// Degrees.
        push_deg: f64,
    },
    /// The tilt sends the part to the wrong stop for the push.
    WrongTilt {
        /// The tilt commanded.
        tilt: TiltDir,
        /// Degrees.
        push_deg: f64,
    },
    /// The tilt is steeper than an edge the part may rest on can hold.
    TiltAboveLimit {
        /// Degrees.
        tilt_deg: f64,
        /// Degrees.
        limit_deg: f64,
        /// The edge's orientation, degrees.
        orientation_deg: f64,
        /// The stop.
        stop: Stop,
    },
    /// The push puts an orientation exactly on a divergent one.
    OnDivergent {
        /// Degrees.
        push_deg: f64,
        /// The orientation, degrees.
        orientation_deg: f64,
    },
    /// More than one orientation remains after the last stage.
    OrientationsLeft {
        /// Their orientations, degrees.
        orientations_deg: Vec<f64>,
    },
    /// The plan ends in another orientation than the saved one.
    WrongFinal {
        /// Where it ends now, degrees.
        now_deg: f64,
        /// Its hull edge.
        edge: usize,
        /// Where the saved plan ended, degrees.
        saved_deg: f64,
    },
    /// The final tilt is steeper than the final edge can hold.
    FinalTiltAboveLimit {
        /// Degrees.
        tilt_deg: f64,
        /// Degrees.
        limit_deg: f64,
    },
    /// A release the machine cannot make: the part lands off the fence, is
    /// met by the returning fence, or ends under it.
    Reach {
        /// The orientation it is released from, degrees.
        orientation_deg: f64,
        /// Degrees.
        push_deg: f64,
        /// What goes wrong.
        miss: Miss,
    },
}

fn fmt_set(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|d| format!("{d:.3}°")).collect();
    format!("{{{}}}", s.join(", "))
}

impl fmt::Display for BreakReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BreakReason::PushOutOfRange { push_deg } => {
                write!(f, "push {push_deg}° is outside the plan's push range")
            }
            BreakReason::WrongTilt { tilt, push_deg } => write!(
                f,
                "a {} tilt cannot precede a push of {push_deg}°",
                tilt.as_str()
            ),
            BreakReason::TiltAboveLimit {
                tilt_deg,
                limit_deg,
                orientation_deg,
                stop,
            } => write!(
                f,
                "the tilt of {tilt_deg}° exceeds the tilt limit {limit_deg:.3}° of the edge at {orientation_deg:.3}° at the {} stop: the part would pivot",
                stop.as_str()
            ),
            BreakReason::OnDivergent {
                push_deg,
                orientation_deg,
            } => write!(
                f,
                "the push of {push_deg}° puts the orientation {orientation_deg:.3}° exactly on a divergent orientation"
            ),
            BreakReason::OrientationsLeft { orientations_deg } => write!(
                f,
                "after the last stage {} orientations remain: {}",
                orientations_deg.len(),
                fmt_set(orientations_deg)
            ),
            BreakReason::WrongFinal {
                now_deg,
                edge,
                saved_deg,
            } => write!(
                f,
                "the plan now ends at {now_deg:.3}° (hull edge {edge}), not at the saved {saved_deg:.3}°"
            ),
            BreakReason::FinalTiltAboveLimit {
                tilt_deg,
                limit_deg,
            } => write!(
                f,
                "the final tilt of {tilt_deg}° exceeds the tilt limit {limit_deg:.3}°"
            ),
            BreakReason::Reach {
                orientation_deg,
                push_deg,
                miss,
            } => write!(
                f,
                "released after the push of {push_deg}° from {orientation_deg:.3}°, the part {miss} (a longer fence, a rolling pivot or a smaller push would help)"
            ),
        }
    }
}

/// The first place a plan breaks, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Break {
    /// Where.
    pub at: BreakAt,
    /// Why.
    pub reason: BreakReason,
}

impl Break {
    /// The timeline step where it happens: the tilt for a tilt's fault,
    /// the push for a push's, the catch where orientations stay apart, the
    /// final tilt for the end.
    pub fn step(&self) -> Step {
        let at = |kind: StepKind, k: usize| Step {
            kind,
            stage: Some(k),
        };
        match (self.at, &self.reason) {
            (BreakAt::End, _) => Step {
                kind: StepKind::FinalTilt,
                stage: None,
            },
            (
                BreakAt::Stage(k),
                BreakReason::WrongTilt { .. } | BreakReason::TiltAboveLimit { .. },
            ) => at(StepKind::Tilt, k),
            (
                BreakAt::Stage(k),
                BreakReason::PushOutOfRange { .. } | BreakReason::OnDivergent { .. },
            ) => at(StepKind::Push, k),
            (BreakAt::Stage(k), _) => at(StepKind::Catch, k),
        }
    }
}

impl fmt::Display for Break {
    /// `stage 2: …`, or the reason alone at the end.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            BreakAt::Stage(k) => write!(f, "stage {}: {}", k + 1, self.reason),
            BreakAt::End => write!(f, "{}", self.reason),
        }
    }
}

/// Whether the plan orients the part.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Every start ends in the one final orientation.
    Valid,
    /// It does not: the first break.
    Breaks(Break),
}

impl Verdict {
    /// The break, if any.
    pub fn broken(&self) -> Option<&Break> {
        match self {
            Verdict::Valid => None,
            Verdict::Breaks(b) => Some(b),
        }
    }
}

/// A plan replayed on a part.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The possible orientations after the initial catch: every class.
    pub initial: Vec<usize>,
    /// The stages.
    pub stages: Vec<StageTrace>,
    /// The possible orientations at the end (classes, sorted).
    pub final_set: Vec<usize>,
    /// The final tilt as commanded.
    pub final_tilt: (TiltDir, f64),
    /// The least tilt limit of the final edges at the final stop (radians).
    pub final_tilt_limit: f64,
    /// Warnings on the final tilt.
    pub final_warnings: Vec<Warning>,
    /// Orients or breaks.
    pub verdict: Verdict,
    /// Where the replay differs from what the saved plan expected, though
    /// the plan may still work.
    pub deviations: Vec<String>,
    /// For a saved plan: how it relates to this part.
    pub provenance: Option<Provenance>,
    /// The fence the landings were followed on (`None`: orientations only).
    pub fence: Option<Fence>,
}

/// Replay `commands` on `pf` from every stable orientation. `push_range`
/// (degrees) is the plan's allowed push range; `expected` what a saved
/// plan said would happen; `fence` the machine's fence, on which every
/// release is followed to its landing.
pub fn replay(
    pf: &PushFunction,
    commands: &Commands,
    push_range_deg: [f64; 2],
    expected: Option<&Expected>,
    fence: Option<&Fence>,
) -> Trace {
    let initial: Vec<usize> = (0..pf.classes()).collect();
    let allowed = (rad(push_range_deg[0]), rad(push_range_deg[1]));
    let lander = fence.map(|_| reach::Lander::new(pf));
    let mut first: Option<Break> = None;
    let note = |b: Break, first: &mut Option<Break>| {
        if first.is_none() {
            *first = Some(b);
        }
    };
    let mut state = initial.clone();
    let mut stages = Vec::with_capacity(commands.stages.len());
    let mut deviations = Vec::new();
    // The first stage whose set is larger than the saved plan expected.
    let mut first_larger: Option<usize> = None;
    for (k, cmd) in commands.stages.iter().enumerate() {
        let push_deg = round_deg(deg(cmd.push));
        let in_range = cmd.push > allowed.0 - rad(1e-9)
            && cmd.push < allowed.1 + rad(1e-9)
            && cmd.push.abs() <= std::f64::consts::PI;
        if !in_range {
            note(
                Break {
                    at: BreakAt::Stage(k),
                    reason: BreakReason::PushOutOfRange { push_deg },
                },
                &mut first,
            );
        }
        if cmd.tilt != tilt_for_push(cmd.push) {
            note(
                Break {
                    at: BreakAt::Stage(k),
                    reason: BreakReason::WrongTilt {
                        tilt: cmd.tilt,
                        push_deg,
                    },
                },
                &mut first,
            );
        }
        let stop = cmd.tilt.stop();
        let all = members(pf, &state);
        // The tilt against every edge the part may rest on.
        if let Some(&j) = all.iter().find(|&&j| {
            cmd.tilt_angle > tilt_limit(pf, pf.stable[j].edge, stop) + rad(TILT_TOL_DEG)
        }) {
            note(
                Break {
                    at: BreakAt::Stage(k),
                    reason: BreakReason::TiltAboveLimit {
                        tilt_deg: round_deg(deg(cmd.tilt_angle)),
                        limit_deg: deg(tilt_limit(pf, pf.stable[j].edge, stop)),
                        orientation_deg: out_deg(pf.stable[j].angle),
                        stop,
                    },
                },
                &mut first,
            );
        }
        // The push and the catch, member by member.
        let expected_after = expected.and_then(|e| e.after_deg.get(k)).cloned();
        let mut after = Vec::new();
        let mut orientations = Vec::with_capacity(state.len());
        for &c in &state {
            let ms: Vec<usize> = all
                .iter()
                .copied()
                .filter(|&j| pf.class_of(j) == c)
                .collect();
            let mut step = OrientationStep {
                class: c,
                tilt_limit: f64::INFINITY,
                relative: angle::wrap_2pi(pf.stable[c].angle - cmd.push),
                clearance: f64::INFINITY,
                lands: Landing::Stable(c),
                as_expected: true,
            };
            for &j in &ms {
                step.tilt_limit = step.tilt_limit.min(tilt_limit(pf, pf.stable[j].edge, stop));
                let theta = pf.stable[j].angle - cmd.push;
                step.clearance = step.clearance.min(pf.divergent_clearance(theta));
                let lands = landing(pf, theta);
                if let Landing::OnDivergent(_) = lands {
                    note(
                        Break {
                            at: BreakAt::Stage(k),
                            reason: BreakReason::OnDivergent {
                                push_deg,
                                orientation_deg: out_deg(pf.stable[j].angle),
                            },
                        },
                        &mut first,
                    );
                }
                if j == ms[0] {
                    step.lands = lands;
                }
                after.extend(lands.classes());
            }
            if let Some(e) = &expected_after {
                step.as_expected = step
                    .lands
                    .classes()
                    .iter()
                    .all(|&l| contains(e, out_deg(pf.stable[l].angle)));
            }
            orientations.push(step);
        }
        after.sort_unstable();
        after.dedup();
        // Each release to its landing, on the machine's fence.
        let landings: Vec<(usize, ReachLanding)> = match (fence, &lander) {
            (Some(f), Some(l)) => all
                .iter()
                .map(|&j| (j, l.landing(f, j, f.at_stop(pf, j, stop), cmd.push)))
                .collect(),
            _ => Vec::new(),
        };
        if let Some(&(j, l)) = landings.iter().find(|(_, l)| l.miss.is_some()) {
            note(
                Break {
                    at: BreakAt::Stage(k),
                    reason: BreakReason::Reach {
                        orientation_deg: out_deg(pf.stable[j].angle),
                        push_deg,
                        miss: l.miss.unwrap_or(Miss::Under),
                    },
                },
                &mut first,
            );
        }
        let range = range_containing(pf, &state, cmd.push, allowed);
        let (margin, mut warnings) = edge_warnings(pf, &all, cmd.tilt_angle);
        let width = range.1 - range.0;
        if deg(width) < NARROW_RANGE_DEG {
            warnings.insert(
                0,
                Warning::NarrowRange {
                    width_deg: round_deg(deg(width)),
                },
            );
        }
        let clearance = orientations
            .iter()
            .map(|o| o.clearance)
            .fold(f64::INFINITY, f64::min);
        let now = degs_of(pf, &after);
        if let Some(e) = &expected_after {
            if !same_set(&now, e) {
                deviations.push(format!(
                    "stage {}: the saved plan expected {} after the catch, now {}",
                    k + 1,
                    fmt_set(e),
                    fmt_set(&now)
                ));
            }
            if now.len() > e.len() && first_larger.is_none() {
                first_larger = Some(k);
            }
        }
        stages.push(StageTrace {
            command: *cmd,
            before: state.clone(),
            orientations,
            after: after.clone(),
            range,
            clearance,
            margin,
            warnings,
            expected_after,
            landings,
        });
        state = after;
    }
    // The end: one orientation, the saved one, and a final tilt it holds.
    let (ft, fphi) = commands.final_tilt;
    let fin_members = members(pf, &state);
    let final_tilt_limit = fin_members
        .iter()
        .map(|&j| tilt_limit(pf, pf.stable[j].edge, ft.stop()))
        .fold(std::f64::consts::FRAC_PI_2, f64::min);
    let (_, final_warnings) = edge_warnings(pf, &fin_members, fphi);
    if state.len() != 1 {
        let at = match (first_larger, commands.stages.len()) {
            (Some(k), _) => BreakAt::Stage(k),
            (None, 0) => BreakAt::End,
            (None, n) => BreakAt::Stage(n - 1),
        };
        note(
            Break {
                at,
                reason: BreakReason::OrientationsLeft {
                    orientations_deg: degs_of(pf, &state),
                },
            },
            &mut first,
        );
    } else {
        let now = out_deg(pf.stable[state[0]].angle);
        if let Some(e) = expected
            && !angle::circ_eq(rad(now), rad(e.final_deg), rad(ORIENTATION_TOL_DEG))
        {
            note(
                Break {
                    at: BreakAt::End,
                    reason: BreakReason::WrongFinal {
                        now_deg: now,
                        edge: pf.stable[state[0]].edge,
                        saved_deg: e.final_deg,
                    },
                },
                &mut first,
            );
        }
        if fphi > final_tilt_limit + rad(TILT_TOL_DEG) {
            note(
                Break {
                    at: BreakAt::End,
                    reason: BreakReason::FinalTiltAboveLimit {
                        tilt_deg: round_deg(deg(fphi)),
                        limit_deg: deg(final_tilt_limit),
                    },
                },
                &mut first,
            );
        }
    }
    Trace {
        initial,
        stages,
        final_set: state,
        final_tilt: commands.final_tilt,
        final_tilt_limit,
        final_warnings,
        verdict: first.map_or(Verdict::Valid, Verdict::Breaks),
        deviations,
        provenance: None,
        fence: fence.copied(),
    }
}

/// A fresh plan replayed on `pf` with its own options and its machine's
/// fence (the trace every view of a new plan reads).
pub fn replay_plan(pf: &PushFunction, p: &Plan) -> Trace {
    let fence = Fence::of(&p.options.machine, pf);
    replay(
        pf,
        &Commands::of_plan(p),
        p.options.push_range_deg,
        None,
        Some(&fence),
    )
}

/// Replay a saved plan on a part named `part_name` whose file hashes to
/// `part_sha256`: its commands, its push range and its expectations.
pub fn replay_file(
    pf: &PushFunction,
    file: &PlanFile,
    part_name: &str,
    part_sha256: &str,
    fence: Option<&Fence>,
) -> Trace {
    let mut t = replay(
        pf,
        &Commands::of_file(file),
        file.options.push_range_deg,
        Some(&Expected::of_file(file)),
        fence,
    );
    t.provenance = Some(Provenance::of(file, part_name, part_sha256));
    if let (Some(saved), Some(now)) = (file.reach_margin_mm, t.reach_margin())
        && (saved - now.margin_mm).abs() > 1e-3
    {
        t.deviations.push(format!(
            "the saved plan's closest landing was {saved:.3} mm from a fence end, now {:.3} mm (stage {})",
            now.margin_mm,
            now.stage + 1
        ));
    }
    t
}

/// Where a catch from relative orientation `theta` lands.
fn landing(pf: &PushFunction, theta: f64) -> Landing {
    match pf.push(theta) {
        crate::mechanics::PushOutcome::Stable(j) => Landing::Stable(pf.class_of(j)),
        crate::mechanics::PushOutcome::Divergent(d) => {
            // The stable edges on either side of divergent orientation `d`.
            let a = pf.divergent[d].angle;
            let below = pf.push_index(a - 10.0 * ANGLE_TOL).map(|j| pf.class_of(j));
            let above = pf.push_index(a + 10.0 * ANGLE_TOL).map(|j| pf.class_of(j));
            match (below, above) {
                (Some(x), Some(y)) => Landing::OnDivergent([x, y]),
                (Some(x), None) | (None, Some(x)) => Landing::OnDivergent([x, x]),
                (None, None) => Landing::OnDivergent([0, 0]),
            }
        }
    }
}

fn degs_of(pf: &PushFunction, classes: &[usize]) -> Vec<f64> {
    classes
        .iter()
        .map(|&c| out_deg(pf.stable[c].angle))
        .collect()
}

fn contains(set: &[f64], d: f64) -> bool {
    set.iter()
        .any(|y| angle::circ_eq(rad(d), rad(*y), rad(ORIENTATION_TOL_DEG)))
}

fn same_set(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().all(|x| contains(b, *x))
}

impl StageTrace {
    /// The stage's worst landing: the first that misses, else the one
    /// closest to a fence end (stable edge, landing); `None` without a
    /// fence.
    pub fn worst_landing(&self) -> Option<(usize, ReachLanding)> {
        self.landings
            .iter()
            .find(|(_, l)| l.miss.is_some())
            .or_else(|| {
                self.landings
                    .iter()
                    .min_by(|a, b| a.1.margin.total_cmp(&b.1.margin))
            })
            .copied()
    }
}

impl Trace {
    /// The stage's 1-based number where the plan breaks, if it does.
    pub fn broken_stage(&self) -> Option<BreakAt> {
        self.verdict.broken().map(|b| b.at)
    }

    /// The replay as a [`Plan`] (for its tolerances and figures), when it
    /// orients the part: its stages as commanded, with the ranges and
    /// figures of this part.
    pub fn plan(&self, options: &PlanOptions, planner: Planner) -> Option<Plan> {
        if self.verdict != Verdict::Valid {
            return None;
        }
        let final_stable = *self.final_set.first()?;
        Some(Plan {
            options: options.clone(),
            planner,
            initial: self.initial.clone(),
            stages: self
                .stages
                .iter()
                .map(|s| Stage {
                    push: s.command.push,
                    range: s.range,
                    tilt: s.command.tilt,
                    tilt_angle: s.command.tilt_angle,
                    before: s.before.clone(),
                    after: s.after.clone(),
                    clearance: s.clearance,
                    margin: s.margin,
                    warnings: s.warnings.clone(),
                })
                .collect(),
            final_stable,
            final_tilt: self.final_tilt.0,
            final_tilt_angle: self.final_tilt.1,
            final_warnings: self.final_warnings.clone(),
            notes: Vec::new(),
            shortest_plans: None,
        })
    }

    /// Everything to remark on: where the plan comes from, then how the
    /// replay differs from what was saved.
    pub fn notes(&self) -> Vec<String> {
        let mut v = self
            .provenance
            .as_ref()
            .map_or_else(Vec::new, Provenance::notes);
        v.extend(self.deviations.iter().cloned());
        v
    }

    /// Where the plan's landings come closest to a fence end.
    pub fn reach_margin(&self) -> Option<ReachMargin> {
        let v: Vec<Vec<(usize, ReachLanding)>> =
            self.stages.iter().map(|s| s.landings.clone()).collect();
        reach::least_margin(&v)
    }

    /// The possible orientations after each stage, degrees.
    pub fn states_deg(&self, pf: &PushFunction) -> Vec<Vec<f64>> {
        self.stages.iter().map(|s| degs_of(pf, &s.after)).collect()
    }
}
