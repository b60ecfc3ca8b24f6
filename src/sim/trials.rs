//! Trials from random starts, with optional noise, on all cores.
//! Deterministic for a seed: trial `i` draws everything from its own seed,
//! whatever thread runs it.

use std::collections::BTreeMap;

use serde::Serialize;

use super::physics::{self, Physics, Prepared};
use super::{Failure, Machine, Perturbation, Program, Start, gauss, run, start_range};
use crate::angle::rad;
use crate::mechanics::PushFunction;
use crate::part::Part;
use crate::part::samples::Lcg;

/// Noise on a run (standard deviations).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Noise {
    /// On every commanded push, degrees.
    pub push_deg: f64,
    /// On every commanded tilt, degrees.
    pub tilt_deg: f64,
    /// On the true center of friction, per axis, mm.
    pub center_mm: f64,
    /// The true center of friction uniformly anywhere in a disk of this
    /// radius around the nominal one (mm); overrides `center_mm`.
    pub center_disk_mm: f64,
}

/// Which model a batch of trials runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum Model {
    /// The planner's own model, replayed ([`super::run`]).
    Kinematic,
    /// The rigid-body simulation ([`super::physics`]).
    Physics(Physics),
}

impl Model {
    /// Its name.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Kinematic => "kinematic",
            Model::Physics(_) => "physics",
        }
    }
}

/// What a batch of trials of one plan shares: the model and, for the
/// physics, the nominal part's prepared body.
pub struct Bench {
    /// The model.
    pub model: Model,
    prep: Option<Prepared>,
}

impl Bench {
    /// The bench for `model` on `prog`; `Err` when the physics cannot make
    /// a body of the part.
    pub fn new(
        part: &Part,
        pf: &PushFunction,
        prog: &Program,
        m: &Machine,
        model: Model,
    ) -> Result<Bench, String> {
        let prep = match &model {
            Model::Kinematic => None,
            Model::Physics(phys) => {
                Some(Prepared::new(part, pf, prog, m, phys).ok_or_else(|| {
                    format!("the physics cannot make a rigid body of {}", part.name)
                })?)
            }
        };
        Ok(Bench { model, prep })
    }
}

/// One failure mode in a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeCount {
    /// How many trials failed this way.
    pub count: usize,
    /// The seed of the first one, to replay with `--replay`.
    pub example_seed: u64,
    /// Where they failed: counts per plan step, in plan order.
    pub steps: Vec<StepCount>,
}

/// How many trials failed (or began to) in one plan step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepCount {
    /// The step, e.g. `stage 2 tilt`.
    pub step: String,
    /// Trials.
    pub count: usize,
}

/// The result of a batch of trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialReport {
    /// The model and its parameters.
    pub model: Model,
    /// Trials run.
    pub trials: usize,
    /// Trials that ended in the plan's orientation.
    pub successes: usize,
    /// `successes / trials`.
    pub success_rate: f64,
    /// 95% Wilson score interval of the success rate.
    pub ci95: [f64; 2],
    /// Final orientations (degrees, to 1e-3) and their counts.
    pub final_deg: BTreeMap<String, usize>,
    /// Failures by mode.
    pub failures: BTreeMap<String, ModeCount>,
    /// Physics: trials that ended where the plan says although something
    /// went wrong on the way (a slip, a turn) that they recovered from.
    pub recovered: usize,
    /// Kinematic model: trials in which some push was not guaranteed
    /// stable for every pressure distribution (counted, not failed, unless
    /// the check is strict).
    pub unguaranteed: usize,
    /// Mean cycle time of the successful trials, s.
    pub mean_time_s: f64,
    /// The noise used.
    pub noise: Noise,
}

/// The seed of trial `i` of a batch seeded `seed`.
pub fn trial_seed(seed: u64, i: u64) -> u64 {
    let mut g = Lcg::new(seed ^ i.wrapping_mul(0xD1B5_4A32_D192_ED03));
    (g.next_f64() * (1u64 << 53) as f64) as u64
}

/// `part` with its true center of friction at `c` (outline and holes as
/// they are), and its push function; `None` if `c` is not a valid center.
pub fn moved_part(part: &Part, c: [f64; 2]) -> Option<(Part, PushFunction)> {
    let pts = |v: &[nalgebra::Point2<f64>]| v.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>();
    let holes: Vec<Vec<[f64; 2]>> = part.holes.iter().map(|h| pts(h)).collect();
    let mut true_part = Part::with_holes(&part.name, &pts(&part.outline), &holes, Some(c)).ok()?;
    true_part.units.clone_from(&part.units);
    let pf = PushFunction::from_part(&true_part).ok()?;
    Some((true_part, pf))
}

/// The outcome of one trial from its seed, in the kinematic model.
pub fn one_trial(
    part: &Part,
    nominal: &PushFunction,
    prog: &Program,
    m: &Machine,
    noise: Noise,
    seed: u64,
    record: bool,
) -> super::Run {
    let bench = Bench {
        model: Model::Kinematic,
        prep: None,
    };
    one_trial_on(part, nominal, prog, m, noise, &bench, seed, record)
}

/// The outcome of one trial from its seed on `bench`'s model: the start,
/// the command noise, the true center and (physics) the pressure all come
/// from the seed.
#[allow(clippy::too_many_arguments)]
pub fn one_trial_on(
    part: &Part,
    nominal: &PushFunction,
    prog: &Program,
    m: &Machine,
    noise: Noise,
    bench: &Bench,
    seed: u64,
    record: bool,
) -> super::Run {
    let mut g = Lcg::new(seed);
    let (lo, hi) = start_range(part, m);
    let x0 = lo + (hi - lo) * g.next_f64();
    let theta0 = std::f64::consts::TAU * g.next_f64();
    let pert = Perturbation {
        push_sd: rad(noise.push_deg),
        tilt_sd: rad(noise.tilt_deg),
        seed: (g.next_f64() * (1u64 << 53) as f64) as u64,
    };
    let start = Start {
        x: x0,
        theta: theta0,
    };
    // The machine's fence does not change with the true center (a default
    // length is the nominal part's 8 radii).
    let m_true = Machine {
        fence_length: m.fence_len(part),
        ..m.clone()
    };
    let mut moved = None;
    if noise.center_disk_mm > 0.0 {
        let rr = noise.center_disk_mm * g.next_f64().sqrt();
        let ph = std::f64::consts::TAU * g.next_f64();
        moved = moved_part(
            part,
            [part.center.x + rr * ph.cos(), part.center.y + rr * ph.sin()],
        );
    }
    if moved.is_none() && noise.center_mm > 0.0 {
        // Redraw until the true center is strictly inside the hull.
        for _ in 0..100 {
            let c = [
                part.center.x + noise.center_mm * gauss(&mut g),
                part.center.y + noise.center_mm * gauss(&mut g),
            ];
            if let Some(x) = moved_part(part, c) {
                moved = Some(x);
                break;
            }
        }
    }
    let (tp, tpf, mm) = match &moved {
        Some((tp, tpf)) => (tp, tpf, &m_true),
        None => (part, nominal, m),
    };
    match (&bench.model, &bench.prep) {
        (Model::Physics(phys), Some(prep)) => {
            let pressure_seed = (g.next_f64() * (1u64 << 53) as f64) as u64;
            let own;
            let prep = if moved.is_some() {
                match Prepared::new(tp, tpf, prog, mm, phys) {
                    Some(p) => {
                        own = p;
                        &own
                    }
                    None => prep,
                }
            } else {
                prep
            };
            physics::run(
                tp,
                tpf,
                prog,
                mm,
                prep,
                phys,
                start,
                &pert,
                pressure_seed,
                record,
            )
            .run
        }
        _ => run(tp, tpf, prog, mm, start, &pert, record),
    }
}

/// Run `n` trials seeded `seed` in the kinematic model on all cores.
pub fn trials(
    part: &Part,
    pf: &PushFunction,
    prog: &Program,
    m: &Machine,
    noise: Noise,
    n: usize,
    seed: u64,
) -> TrialReport {
    let bench = Bench {
        model: Model::Kinematic,
        prep: None,
    };
    trials_on(part, pf, prog, m, noise, &bench, n, seed, &|| {})
}

/// Run `n` trials seeded `seed` on `bench`'s model on all cores, calling
/// `done` after each. Memory does not grow with `n`; the report does not
/// depend on the number of threads.
#[allow(clippy::too_many_arguments)]
pub fn trials_on(
    part: &Part,
    pf: &PushFunction,
    prog: &Program,
    m: &Machine,
    noise: Noise,
    bench: &Bench,
    n: usize,
    seed: u64,
    done: &(dyn Fn() + Sync),
) -> TrialReport {
    /// Per failure mode: count, the earliest trial and its seed, counts per
    /// plan step.
    type ModeAcc = (usize, (usize, u64), BTreeMap<usize, usize>);
    #[derive(Default)]
    struct Acc {
        ok: usize,
        /// Cycle times in nanoseconds: an integer sum does not depend on
        /// which thread ran which trial.
        time_ns: u128,
        unguaranteed: usize,
        recovered: usize,
        finals: BTreeMap<i64, usize>,
        fails: BTreeMap<Failure, ModeAcc>,
    }
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(n.max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let steps = crate::plan::program::Step::all(prog.stages.len());
    let accs: Vec<Acc> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut a = Acc::default();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= n {
                            break;
                        }
                        let ts = trial_seed(seed, i as u64);
                        let r = one_trial_on(part, pf, prog, m, noise, bench, ts, false);
                        if let Some(f) = r.final_deg {
                            *a.finals.entry((f * 1000.0).round() as i64).or_default() += 1;
                        }
                        a.unguaranteed += usize::from(r.unguaranteed);
                        match r.failure {
                            None => {
                                a.ok += 1;
                                a.time_ns += (r.time.max(0.0) * 1e9).round() as u128;
                                a.recovered += usize::from(r.anomaly.is_some());
                            }
                            Some(f) => {
                                let e = a.fails.entry(f).or_insert((0, (i, ts), BTreeMap::new()));
                                e.0 += 1;
                                if i < e.1.0 {
                                    e.1 = (i, ts);
                                }
                                if let Some(k) = r.failed_step {
                                    *e.2.entry(k).or_default() += 1;
                                }
                            }
                        }
                        done();
                    }
                    a
                })
            })
            .collect();
        handles.into_iter().filter_map(|h| h.join().ok()).collect()
    });
    let mut total = Acc::default();
    for a in accs {
        total.ok += a.ok;
        total.time_ns += a.time_ns;
        total.unguaranteed += a.unguaranteed;
        total.recovered += a.recovered;
        for (k, c) in a.finals {
            *total.finals.entry(k).or_default() += c;
        }
        for (f, (c, first, at)) in a.fails {
            let e = total.fails.entry(f).or_insert((0, first, BTreeMap::new()));
            e.0 += c;
            if first.0 < e.1.0 {
                e.1 = first;
            }
            for (k, c) in at {
                *e.2.entry(k).or_default() += c;
            }
        }
    }
    let p = if n == 0 {
        0.0
    } else {
        total.ok as f64 / n as f64
    };
    let step_name = |k: usize| {
        steps
            .get(k)
            .map_or_else(|| format!("step {}", k + 1), |s| s.name())
    };
    TrialReport {
        model: bench.model,
        trials: n,
        successes: total.ok,
        success_rate: p,
        ci95: wilson(total.ok, n),
        final_deg: total
            .finals
            .into_iter()
            .map(|(k, c)| (format!("{:.3}", k as f64 / 1000.0), c))
            .collect(),
        failures: total
            .fails
            .into_iter()
            .map(|(f, (count, (_, example_seed), at))| {
                (
                    f.name().to_string(),
                    ModeCount {
                        count,
                        example_seed,
                        steps: at
                            .into_iter()
                            .map(|(k, count)| StepCount {
                                step: step_name(k),
                                count,
                            })
                            .collect(),
                    },
                )
            })
            .collect(),
        unguaranteed: total.unguaranteed,
        recovered: total.recovered,
        mean_time_s: if total.ok > 0 {
            total.time_ns as f64 / 1e9 / total.ok as f64
        } else {
            0.0
        },
        noise,
    }
}
/// 95% Wilson score interval for `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let z = 1.959_963_985;
    let (nf, p) = (n as f64, k as f64 / n as f64);
    let denom = 1.0 + z * z / nf;
    let centre = (p + z * z / (2.0 * nf)) / denom;
    let half = z * ((p * (1.0 - p) / nf + z * z / (4.0 * nf * nf)).sqrt()) / denom;
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval() {
        let [lo, hi] = wilson(20, 20);
        assert!(hi == 1.0 && lo > 0.83 && lo < 0.84);
        let [lo, hi] = wilson(16, 20);
        assert!(lo < 0.8 && hi > 0.8);
        assert_eq!(wilson(0, 0), [0.0, 1.0]);
    }
}
