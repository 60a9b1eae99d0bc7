//! The table of key figures, one row per run, shared by the Markdown and HTML pages.

use crate::RunReport;

/// Column headers.
pub const HEADERS: [&str; 13] = [
    "scenario",
    "controller",
    "simulated [s]",
    "stopped",
    "RMS position error [m]",
    "max position error [m]",
    "RMS orientation error [rad]",
    "max orientation error [rad]",
    "peak force [N]",
    "saturation [s]",
    "chattering [N/s]",
    "controller [µs/step]",
    "wall time [s]",
];

/// The cells of one run's row, formatted.
pub fn row(run: &RunReport) -> [String; 13] {
    let s = &run.summary;
    let t = &s.tracking;
    [
        s.scenario.clone(),
        s.controller.clone(),
        format!("{:.3}", s.duration_s),
        s.stopped.clone().unwrap_or_else(|| "no".to_string()),
        format!("{:.3e}", t.rms_position_error_m),
        format!("{:.3e}", t.max_position_error_m),
        format!("{:.3e}", t.rms_orientation_error_rad),
        format!("{:.3e}", t.max_orientation_error_rad),
        format!("{:.1}", s.peak_force_n),
        format!("{:.3}", s.saturation_time_s),
        format!("{:.3e}", s.chattering_per_s),
        format!(
            "{:.2}",
            1e6 * s.timing.controller_s / (s.duration_s * s.control_hz).max(1.0)
        ),
        format!("{:.4}", s.wall_time_s),
    ]
}

/// The figures particular to a run (identified parameters, settling,
/// disturbance rejection, identification obstacles) as Markdown lines.
pub fn extras(run: &RunReport) -> Vec<String> {
    let x = &run.summary.extra;
    let mut out = Vec::new();
    if let Some(list) = x.get("parameters").and_then(|v| v.as_array()) {
        out.push(
            "| parameter | true | estimate | error | paper (Table 1) | paper's error |".to_string(),
        );
        out.push("| --- | --- | --- | --- | --- | --- |".to_string());
        for p in list {
            let t = p["true"].as_f64().unwrap_or(f64::NAN);
            let e = p["estimate"].as_f64().unwrap_or(f64::NAN);
            let (paper, paper_err) = match p["paper"].as_f64() {
                Some(v) => (format!("{v}"), format!("{:+.1} %", 100.0 * (v - t) / t)),
                None => ("–".to_string(), "–".to_string()),
            };
            out.push(format!(
                "| {} | {t:.4} | {e:.4} | {:+.3} % | {paper} | {paper_err} |",
                p["name"].as_str().unwrap_or("?"),
                100.0 * (e - t) / t
            ));
        }
        out.push(String::new());
    }
    for key in [
        "parameters_within_1_percent",
        "identification_obstacles",
        "regulation",
        "after_disturbance",
    ] {
        if let Some(obj) = x.get(key).and_then(|v| v.as_object()) {
            let items: Vec<String> = obj
                .iter()
                .map(|(k, v)| match v.as_f64() {
                    Some(f) => format!("{k} = {f:.4e}"),
                    None => format!("{k} = {v}"),
                })
                .collect();
            out.push(format!("- **{key}**: {}", items.join(", ")));
        }
    }
    out
}
