//! `onejoc simulate` and `onejoc experiment`: a batch of trials, one trial
//! replayed with its events, the paper's experiment table.

use crate::sim::experiment::Experiment;
use crate::sim::trials::{Model, TrialReport};
use crate::sim::{Failure, Run};

/// One trial's events and how it ended.
pub fn replay_text(r: &Run) -> String {
    let mut s = String::new();
    for e in &r.events {
        s.push_str(&format!("{:>9.3} s  {}\n", e.t, e.what));
    }
    s.push_str(&match r.failure {
        None => format!("success in {:.2} s\n", r.time),
        Some(f) => format!("failed: {} ({})\n", f.name(), f.hint()),
    });
    s
}

/// The model in a heading: `kinematic`, or the physics' parameters.
pub fn model_text(m: &Model) -> String {
    match m {
        Model::Kinematic => "kinematic model".into(),
        Model::Physics(p) => format!(
            "physics: fence friction {}, belt friction {}, {} pressure{}",
            p.fence_friction,
            p.belt_friction,
            p.pressure.name(),
            if p.step == 1.0 {
                String::new()
            } else {
                format!(", steps x{}", p.step)
            }
        ),
    }
}

/// The batch's success rate, final orientations and failure modes, with
/// where they happened and what to change; `top` is the plan's top belt
/// speed (mm/s) when its pushes were checked.
pub fn trials_text(name: &str, rep: &TrialReport, top: Option<f64>) -> String {
    let mut s = format!(
        "{name} ({}): {} of {} trials succeeded ({:.2}%, 95% CI {:.2}%..{:.2}%), mean cycle {:.2} s\n",
        model_text(&rep.model),
        rep.successes,
        rep.trials,
        100.0 * rep.success_rate,
        100.0 * rep.ci95[0],
        100.0 * rep.ci95[1],
        rep.mean_time_s
    );
    s.push_str("final orientations:");
    if rep.final_deg.is_empty() {
        s.push_str(" none");
    }
    for (k, c) in &rep.final_deg {
        s.push_str(&format!(" {k}°×{c}"));
    }
    s.push('\n');
    for (mode, c) in &rep.failures {
        let at: Vec<String> = c
            .steps
            .iter()
            .map(|k| format!("{} ×{}", k.step, k.count))
            .collect();
        s.push_str(&format!(
            "failure {mode}: {} (replay: --replay {}){}\n",
            c.count,
            c.example_seed,
            if at.is_empty() {
                String::new()
            } else {
                format!(" at {}", at.join(", "))
            }
        ));
        if let Some(f) = Failure::ALL.iter().find(|f| f.name() == mode) {
            s.push_str(&format!("  {}\n", f.hint()));
        }
    }
    if rep.recovered > 0 {
        s.push_str(&format!(
            "{} of the successes recovered from a slip or turn on the way\n",
            rep.recovered
        ));
    }
    if rep.unguaranteed > 0 {
        let what = match top {
            Some(v) if v > 0.0 => format!(
                "(top belt speed {v:.2} mm/s); run --model physics, or slow the belt to {v:.2} mm/s"
            ),
            Some(_) => "(no belt speed makes them stable on this fence: the resting edges are short); run --model physics, or a longer fence (--fence-length)".to_string(),
            None => "; run --model physics".to_string(),
        };
        s.push_str(&format!(
            "pushes not guaranteed for every pressure distribution in {} of {} trials {what}\n",
            rep.unguaranteed, rep.trials
        ));
    }
    s
}

/// The experiment's table: each part and fence friction, the successes
/// with their 95% interval and the failure modes, beside the paper's.
pub fn experiment_text(e: &Experiment) -> String {
    let p = &e.physics;
    let mut s = format!(
        "The paper's experiments (Section 5) in the physics: fixed pivot, belt 20 mm/s, pushes 30°/s, tilts 6°/s, \
tilts up to 45°; belt friction {}, {} pressure; {} trials per row from random starts along the fence (seed {}).\n",
        p.belt_friction,
        p.pressure.name(),
        e.trials,
        e.seed
    );
    for pl in &e.plans {
        let pushes: Vec<String> = pl.pushes_deg.iter().map(|a| format!("{a:+.1}°")).collect();
        s.push_str(&format!(
            "  {}: {} stages, pushes {}; the paper's prototype: {}/{}\n",
            pl.part,
            pl.stages,
            pushes.join(" "),
            pl.paper[0],
            pl.paper[1]
        ));
    }
    let rows: Vec<[String; 6]> = e
        .cells
        .iter()
        .map(|c| {
            let r = &c.report;
            let paper = e
                .plans
                .iter()
                .find(|p| p.part == c.part)
                .map_or(String::new(), |p| format!("{}/{}", p.paper[0], p.paper[1]));
            let fails: Vec<String> = r
                .failures
                .iter()
                .map(|(m, k)| format!("{m} {}", k.count))
                .collect();
            [
                c.part.clone(),
                format!("{:.2}", c.fence_friction),
                format!(
                    "{}/{} ({:.0}%)",
                    r.successes,
                    r.trials,
                    100.0 * r.success_rate
                ),
                format!("{:.1}%..{:.1}%", 100.0 * r.ci95[0], 100.0 * r.ci95[1]),
                paper,
                if fails.is_empty() {
                    "none".to_string()
                } else {
                    fails.join(", ")
                },
            ]
        })
        .collect();
    let head = [
        "part",
        "fence μ",
        "successes",
        "95% CI",
        "paper",
        "failures",
    ];
    let w: Vec<usize> = (0..5)
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .chain([head[i].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |r: [&str; 6]| {
        format!(
            "{:<w0$}  {:>w1$}  {:>w2$}  {:>w3$}  {:<w4$}  {}\n",
            r[0],
            r[1],
            r[2],
            r[3],
            r[4],
            r[5],
            w0 = w[0],
            w1 = w[1],
            w2 = w[2],
            w3 = w[3],
            w4 = w[4]
        )
    };
    s.push('\n');
    s.push_str(&line(head));
    for r in &rows {
        s.push_str(&line([&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]]));
    }
    s.push_str(&format!(
        "\nthe paper: {}.\n",
        crate::sim::experiment::PAPER_FAILURES
    ));
    s
}
