//! `plan --trajectory`: the fence's command profile as CSV or JSON.

/// The samples `(t s, fence °, fence °/s, row)` as CSV.
pub fn csv(rows: &[(f64, f64, f64, String)]) -> String {
    let mut s = String::from("t_s,fence_deg,fence_deg_per_s,step\n");
    for (t, a, w, step) in rows {
        s.push_str(&format!("{t:.4},{a:.6},{w:.6},{step}\n"));
    }
    s
}

/// The samples as JSON, with the sample rate.
pub fn json(rows: &[(f64, f64, f64, String)], rate: f64) -> String {
    let samples: Vec<serde_json::Value> = rows
        .iter()
        .map(|(t, a, w, step)| {
            serde_json::json!({"t_s": t, "fence_deg": a, "fence_deg_per_s": w, "step": step})
        })
        .collect();
    super::json(&serde_json::json!({"sample_rate_hz": rate, "samples": samples}))
}
