//! Joint space: the actuated coordinates, their errors with the reversals
//! marked, and the errors in each phase of a learning controller.

use std::path::Path;

use hexapod_core::JointColumn;
use hexapod_sim::{MemorySink, Summary};
use plotters::prelude::*;

use super::{column, err, grid, panel, Panel};
use crate::ReportError;

/// Desired and actual actuated coordinates, one panel per joint (like Kim,
/// Kim & Ryu's Fig. 7).
pub fn joints(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let t = column(sink, "time_s");
    let panels: Vec<Panel> = (1..=6)
        .map(|i| {
            (
                format!("joint {i}"),
                "q [m]".to_string(),
                vec![
                    (
                        "desired".to_string(),
                        sink.joint(JointColumn::Reference, i).unwrap_or_default(),
                    ),
                    (
                        "actual".to_string(),
                        sink.joint(JointColumn::Position, i).unwrap_or_default(),
                    ),
                ],
            )
        })
        .collect();
    grid(
        path,
        &format!(
            "{}: {} — actuated coordinates, desired (blue) and actual (red)",
            summary.scenario, summary.controller
        ),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// The true joint errors `q − q_d`, one panel per joint, with each sign
/// change of `q̇_d` marked (like Kim, Kim & Ryu's Fig. 8) where there are at
/// most forty.
pub fn joint_errors(
    sink: &MemorySink,
    path: &Path,
    summary: &Summary,
) -> Result<bool, ReportError> {
    let t = column(sink, "time_s");
    let cols = 3;
    let size = (420 * cols as u32, 300 * 2 + 30);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — joint errors q − q_d (reversals of q̇_d marked)",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| err(path, e))?;
    for (i, area) in root.split_evenly((2, cols)).iter().enumerate() {
        let q = sink.joint(JointColumn::Position, i + 1).unwrap_or_default();
        let qr = sink
            .joint(JointColumn::Reference, i + 1)
            .unwrap_or_default();
        let e: Vec<f64> = q.iter().zip(&qr).map(|(a, b)| a - b).collect();
        let qdr = sink
            .joint(JointColumn::ReferenceRate, i + 1)
            .unwrap_or_default();
        let reversals: Vec<f64> = hexapod_sim::joint_figures::sign_changes(&qdr)
            .into_iter()
            .filter_map(|k| t.get(k).copied())
            .collect();
        let um: Vec<f64> = e.iter().map(|x| x * 1e6).collect();
        panel(
            area,
            &format!("joint {}", i + 1),
            "q − q_d [µm]",
            &t,
            &[("error", &um)],
            &reversals,
        )
        .map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// The joint errors `q − q_d` within each phase of a controller that learns
/// in phases (the summary's `"learning"`), one panel per phase, in µm;
/// nothing for other runs.
pub fn phases(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let Some(list) = summary
        .controller_figures
        .get("learning")
        .and_then(|l| l["phases"].as_array())
    else {
        return Ok(false);
    };
    let t = column(sink, "time_s");
    let errors: Vec<Vec<f64>> = (1..=6)
        .map(|i| {
            let q = sink.joint(JointColumn::Position, i).unwrap_or_default();
            let r = sink.joint(JointColumn::Reference, i).unwrap_or_default();
            q.iter().zip(&r).map(|(a, b)| (a - b) * 1e6).collect()
        })
        .collect();
    // caption, the phase's times, its named series
    type PhasePanel = (String, Vec<f64>, Vec<(String, Vec<f64>)>);
    let mut panels: Vec<PhasePanel> = Vec::new();
    for p in list {
        let (from, to) = (
            p["start_s"].as_f64().unwrap_or(0.0),
            p["end_s"].as_f64().unwrap_or(0.0),
        );
        let rows: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= from && t[k] < to)
            .collect();
        if rows.is_empty() {
            continue;
        }
        let tt: Vec<f64> = rows.iter().map(|&k| t[k]).collect();
        let series = (0..6)
            .map(|i| {
                (
                    format!("joint {}", i + 1),
                    rows.iter().map(|&k| errors[i][k]).collect(),
                )
            })
            .collect();
        let rms = p["tracking_rms_m"].as_f64().unwrap_or(f64::NAN) * 1e6;
        panels.push((
            format!("{} (RMS {rms:.1} µm)", p["name"].as_str().unwrap_or("?")),
            tt,
            series,
        ));
    }
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols);
    let root =
        SVGBackend::new(path, (420 * cols as u32, 300 * rows as u32 + 30)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — joint errors q − q_d in each phase",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| err(path, e))?;
    for (area, (caption, tt, series)) in root.split_evenly((rows, cols)).iter().zip(&panels) {
        let refs: Vec<(&str, &[f64])> = series
            .iter()
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        panel(area, caption, "q − q_d [µm]", tt, &refs, &[]).map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}
