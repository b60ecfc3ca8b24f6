//! `onejoc simulate`: a batch of trials, or one trial replayed with its
//! events.

use crate::sim::Run;
use crate::sim::trials::TrialReport;

/// One trial's events and how it ended.
pub fn replay_text(r: &Run) -> String {
    let mut s = String::new();
    for e in &r.events {
        s.push_str(&format!("{:>9.3} s  {}\n", e.t, e.what));
    }
    s.push_str(&match r.failure {
        None => format!("success in {:.2} s\n", r.time),
        Some(f) => format!("failed: {}\n", f.name()),
    });
    s
}

/// The batch's success rate, final orientations and failure modes.
pub fn trials_text(name: &str, rep: &TrialReport) -> String {
    let mut s = format!(
        "{name}: {} of {} trials succeeded ({:.2}%, 95% CI {:.2}%..{:.2}%), mean cycle {:.2} s\n",
        rep.successes,
        rep.trials,
        100.0 * rep.success_rate,
        100.0 * rep.ci95[0],
        100.0 * rep.ci95[1],
        rep.mean_time_s
    );
    s.push_str("final orientations:");
    for (k, c) in &rep.final_deg {
        s.push_str(&format!(" {k}°×{c}"));
    }
    s.push('\n');
    for (mode, c) in &rep.failures {
        s.push_str(&format!(
            "failure {mode}: {} (replay: --replay {})\n",
            c.count, c.example_seed
        ));
    }
    s
}
