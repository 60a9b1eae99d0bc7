//! The pose against its reference: tracking, errors, the x–y path, the
//! path by forward kinematics of the readings, the forces and the
//! commanded wrench.

use std::path::Path;

use hexapod_sim::{MemorySink, Summary};
use plotters::prelude::*;

use super::{colour_of, column, err, grid, panel, range, AXES};
use crate::ReportError;

/// Reference against actual pose, one panel per coordinate.
pub fn tracking(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let t = column(sink, "time_s");
    let panels: Vec<_> = AXES
        .iter()
        .map(|(c, label)| {
            (
                label.to_string(),
                label.to_string(),
                vec![
                    ("reference".to_string(), column(sink, &format!("ref_{c}"))),
                    ("actual".to_string(), column(sink, c)),
                ],
            )
        })
        .collect();
    grid(
        path,
        &format!("{scenario}: reference (blue) and actual pose (red)"),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// Tracking error (reference − actual) per coordinate.
pub fn errors(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let t = column(sink, "time_s");
    let panels: Vec<_> = AXES
        .iter()
        .map(|(c, label)| {
            (
                format!("error in {label}"),
                label.to_string(),
                vec![("error".to_string(), column(sink, &format!("err_{c}")))],
            )
        })
        .collect();
    grid(
        path,
        &format!("{scenario}: tracking error (reference − actual)"),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// The path of the {P} origin in the x–y plane, reference against actual
/// (like Wu & Gu's Fig. 3).
pub fn path(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let (rx, ry, x, y) = (
        column(sink, "ref_x_m"),
        column(sink, "ref_y_m"),
        column(sink, "x_m"),
        column(sink, "y_m"),
    );
    let root = SVGBackend::new(path, (620, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — path in the x–y plane, reference (blue) and actual (red)",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 15),
        )
        .map_err(|e| err(path, e))?;
    xy_panel(&root, &[("reference", &rx, &ry), ("actual", &x, &y)]).map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// Paths in the x–y plane with equal scales on both axes.
fn xy_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    paths: &[(&str, &Vec<f64>, &Vec<f64>)],
) -> Result<(), String> {
    let xs: Vec<&[f64]> = paths.iter().map(|p| p.1.as_slice()).collect();
    let ys: Vec<&[f64]> = paths.iter().map(|p| p.2.as_slice()).collect();
    let (xl, xh) = range(&xs);
    let (yl, yh) = range(&ys);
    // equal scales on both axes, so that a circle looks like one
    let half = 0.5 * (xh - xl).max(yh - yl);
    let (cx, cy) = (0.5 * (xl + xh), 0.5 * (yl + yh));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .x_label_formatter(&|v| format!("{v:.3}"))
        .y_label_formatter(&|v| format!("{v:.3}"))
        .max_light_lines(0)
        .x_labels(6)
        .y_labels(6)
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, (name, xs, ys)) in paths.iter().enumerate() {
        let color = colour_of(name, k);
        let step = (xs.len() / 600).max(1);
        let points: Vec<(f64, f64)> = xs
            .iter()
            .zip(ys.iter())
            .step_by(step)
            .map(|(a, b)| (*a, *b))
            .collect();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(1)))
            .map_err(|e| e.to_string())?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    if !paths
        .iter()
        .all(|(n, _, _)| ["reference", "desired", "actual"].contains(n))
    {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The position the controller was given — by forward kinematics of the
/// readings — in the x–y plane against the reference, and its distance to
/// the reference and to the truth over time (like Kim, Kim & Ryu's Fig. 9);
/// nothing for runs whose sensors give the true pose.
pub fn fk_path(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    if summary.fk_path.is_none() {
        return Ok(false);
    }
    let t = column(sink, "time_s");
    let get = |n: &str| column(sink, n);
    let (rx, ry, rz) = (get("ref_x_m"), get("ref_y_m"), get("ref_z_m"));
    let (mx, my, mz) = (get("meas_x_m"), get("meas_y_m"), get("meas_z_m"));
    let (x, y, z) = (get("x_m"), get("y_m"), get("z_m"));
    let dist = |a: [&Vec<f64>; 3], b: [&Vec<f64>; 3]| -> Vec<f64> {
        (0..t.len())
            .map(|k| {
                (0..3)
                    .map(|c| (a[c][k] - b[c][k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    * 1e6
            })
            .collect()
    };
    let to_desired = dist([&mx, &my, &mz], [&rx, &ry, &rz]);
    let to_true = dist([&mx, &my, &mz], [&x, &y, &z]);
    let root = SVGBackend::new(path, (1240, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — position by forward kinematics of the readings",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| err(path, e))?;
    let (left, right) = root.split_horizontally(600);
    xy_panel(
        &left,
        &[("desired", &rx, &ry), ("forward kinematics", &mx, &my)],
    )
    .map_err(|e| err(path, e))?;
    let panels = [(
        "distance from the desired and the true position".to_string(),
        "distance [µm]".to_string(),
        vec![
            ("to the desired".to_string(), to_desired),
            ("to the true".to_string(), to_true),
        ],
    )];
    let refs: Vec<(&str, &[f64])> = panels[0]
        .2
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    panel(&right, &panels[0].0, &panels[0].1, &t, &refs, &[]).map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// Commanded force of every leg.
pub fn forces(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let t = column(sink, "time_s");
    let series = (1..=6)
        .map(|i| {
            (
                format!("leg {i}"),
                column(sink, &format!("force_cmd_leg{i}_n")),
            )
        })
        .collect();
    grid(
        path,
        &format!("{scenario}: commanded leg forces"),
        &[("leg forces".to_string(), "force [N]".to_string(), series)],
        &t,
    )?;
    Ok(true)
}

/// The commanded wrench `Jᵀ·F` per axis of {B} (like Iqbal & Bhatti's Figs. 5 and 8).
pub fn control(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let t = column(sink, "time_s");
    let labels = [
        "force x [N]",
        "force y [N]",
        "force z [N]",
        "moment x [N·m]",
        "moment y [N·m]",
        "moment z [N·m]",
    ];
    let panels: Vec<_> = hexapod_sim::columns::WRENCH
        .iter()
        .zip(labels)
        .map(|(w, label)| {
            (
                label.to_string(),
                label.to_string(),
                vec![(
                    "command".to_string(),
                    column(sink, &format!("wrench_cmd_{w}")),
                )],
            )
        })
        .collect();
    grid(
        path,
        &format!(
            "{}: {} — control action per axis (Jᵀ·F)",
            summary.scenario, summary.controller
        ),
        &panels,
        &t,
    )?;
    Ok(true)
}
