//! The data of a run's 3D replay: the machine's geometry from its model and
//! the motion at a few frames a second, as a small script (`replay.js`) that
//! the page loads with a `<script>` tag — which works from a file on a
//! machine without network, where fetching JSON would not.

use std::fmt::Write as _;
use std::path::Path;

use hexapod_core::Model;
use hexapod_sim::MemorySink;

use crate::ReportError;

/// The file name of a run's replay data.
pub const FILE: &str = "replay.js";

/// Frames per second of simulated time, at most.
pub const FPS: f64 = 10.0;

/// Frames of a run, at most (longer runs get fewer per second).
pub const MAX_FRAMES: usize = 600;

fn list(values: impl IntoIterator<Item = f64>, digits: usize) -> String {
    let items: Vec<String> = values
        .into_iter()
        .map(|x| {
            if x.is_finite() {
                // trim the zeros a fixed precision leaves
                let s = format!("{x:.digits$}");
                let s = if s.contains('.') {
                    s.trim_end_matches('0').trim_end_matches('.').to_string()
                } else {
                    s
                };
                if s == "-0" {
                    "0".to_string()
                } else {
                    s
                }
            } else {
                "null".to_string()
            }
        })
        .collect();
    format!("[{}]", items.join(","))
}

fn point(v: &nalgebra::Vector3<f64>) -> String {
    list(v.iter().copied(), 4)
}

/// The machine as the replay draws it: for each leg its lower joint's place
/// at `q = 0`, the direction it moves along (zero for a fixed base joint)
/// and its guide's length (a slider's rail, 0 when fixed), its platform
/// joint in {P}; the joints' ranges; the drives' peak forces.
fn machine(model: &Model) -> String {
    let mut legs = Vec::new();
    for leg in model.legs() {
        let p = point(&leg.platform_joint_p_m);
        // the lower joint: fixed (a base joint) or moving along a guide
        // (a slider's rail), where the viewer puts it at q
        let lower = leg.kind.lower_joint();
        let entry = format!(
            "{{\"base\":{},\"direction\":{},\"guide\":{:.4},\"platform\":{p}}}",
            point(&lower.origin_b_m),
            point(&lower.direction_b),
            lower.guide_m,
        );
        legs.push(entry);
    }
    let peak = model
        .legs()
        .iter()
        .map(|l| l.drive.peak_force_n())
        .fold(0.0_f64, f64::max);
    format!(
        "{{\"name\":{:?},\"legs\":[{}],\"peak_force_n\":{:.1}}}",
        model.name(),
        legs.join(","),
        peak
    )
}

/// Write the replay of the run recorded in `sink` on `model` to `path`,
/// registering it under `id` (the run's folder in the report).
pub fn write(model: &Model, sink: &MemorySink, id: &str, path: &Path) -> Result<(), ReportError> {
    let col = |name: &str| sink.column(name).unwrap_or_default();
    let t = col("time_s");
    let n = t.len();
    let duration = t.last().copied().unwrap_or(0.0);
    let frames = ((duration * FPS).ceil() as usize + 1)
        .clamp(2, MAX_FRAMES)
        .min(n.max(1));
    let pick: Vec<usize> = (0..frames)
        .map(|k| ((k as f64 / (frames - 1).max(1) as f64) * (n.max(1) - 1) as f64).round() as usize)
        .collect();
    let axes = ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"];
    let pose: Vec<Vec<f64>> = axes.iter().map(|a| col(a)).collect();
    let q: Vec<Vec<f64>> = (1..=6)
        .map(|i| {
            sink.joint(hexapod_core::JointColumn::Position, i)
                .unwrap_or_default()
        })
        .collect();
    let f: Vec<Vec<f64>> = (1..=6).map(|i| col(&format!("force_leg{i}_n"))).collect();
    let mut s = String::new();
    let rows = |data: &[Vec<f64>], digits: usize| -> String {
        let frames: Vec<String> = pick
            .iter()
            .map(|&k| {
                list(
                    data.iter().map(|c| c.get(k).copied().unwrap_or(f64::NAN)),
                    digits,
                )
            })
            .collect();
        format!("[{}]", frames.join(","))
    };
    writeln!(
        s,
        "hexapodReplay({id:?},{{\"machine\":{},\"t\":{},\"pose\":{},\"q\":{},\"force\":{}}});",
        machine(model),
        list(pick.iter().map(|&k| t.get(k).copied().unwrap_or(0.0)), 3),
        rows(&pose, 5),
        rows(&q, 5),
        rows(&f, 0),
    )
    .expect("writing to a String cannot fail");
    crate::write_file(path, s.as_bytes())
}
