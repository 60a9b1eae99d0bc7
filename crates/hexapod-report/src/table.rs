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
