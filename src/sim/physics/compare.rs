//! Where a physics trial parts from what the planner predicts: the
//! kinematic run from the same start, step by step.

use crate::angle::deg;
use crate::machine::Pivot;
use crate::mechanics::PushFunction;
use crate::plan::program::FenceProgram;
use crate::sim::Run;

/// The first step where a physics trial differs from the prediction.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// The plan step (index into the program's steps).
    pub step: usize,
    /// What happened, e.g. `stage 1: slipped 12.3° (4.1 mm) during the
    /// push`.
    pub what: String,
}

/// The first step where `physical` (recorded) differs from `predicted`
/// (the kinematic run from the same start, recorded): the step where the
/// physics saw something go wrong, or at whose end the part rests on
/// another edge than predicted (or on none), whichever comes first.
pub fn first_difference(
    pf: &PushFunction,
    fence: &FenceProgram,
    pivot: &Pivot,
    physical: &Run,
    predicted: &Run,
) -> Option<Difference> {
    let (pt, kt) = (physical.track.as_ref()?, predicted.track.as_ref()?);
    let deg_of = |j: usize| deg(pf.stable[j].angle);
    for (k, ps) in fence.steps.iter().enumerate() {
        if let Some(a) = physical.anomaly.as_ref().filter(|a| a.step == k) {
            return Some(Difference {
                step: k,
                what: a.what.clone(),
            });
        }
        if let Some((s, _, f)) = kt.failed.filter(|(s, _, _)| *s == k) {
            return Some(Difference {
                step: s,
                what: format!("the plan's own model fails here ({})", f.name()),
            });
        }
        let t = ps.end();
        let a = fence.fence_at(t).0;
        let (Some(p), Some(q)) = (pt.pose_at(pf, pivot, t, a), kt.pose_at(pf, pivot, t, a)) else {
            continue;
        };
        let on = |x: &crate::sim::PartPose| {
            x.resting
                .and_then(|e| pf.stable.iter().position(|s| s.edge == e))
        };
        match (on(&p), on(&q)) {
            (Some(i), Some(j)) if i != j && pf.class_of(i) != pf.class_of(j) => {
                return Some(Difference {
                    step: k,
                    what: format!(
                        "ends on {:.1}° where the plan predicts {:.1}°",
                        deg_of(i),
                        deg_of(j)
                    ),
                });
            }
            (None, Some(j)) => {
                return Some(Difference {
                    step: k,
                    what: format!(
                        "ends on no edge ({:.1}°) where the plan predicts {:.1}°",
                        deg(p.theta),
                        deg_of(j)
                    ),
                });
            }
            _ => {}
        }
    }
    None
}
