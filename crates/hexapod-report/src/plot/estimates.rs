//! What a controller shows of itself: its signals and its parameter
//! estimates against the truth and the paper.

use std::path::Path;

use hexapod_sim::{MemorySink, Summary};

use super::{column, grid, Panel};
use crate::ReportError;

/// The controller's own signals, one panel each (the first six); nothing when it has none.
pub fn signals(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let names: Vec<String> = sink
        .columns()
        .iter()
        .skip(hexapod_sim::columns::Columns::STANDARD)
        .cloned()
        .collect();
    if names.is_empty() {
        return Ok(false);
    }
    let t = column(sink, "time_s");
    let panels: Vec<_> = names
        .iter()
        .take(6)
        .map(|n| (n.clone(), n.clone(), vec![(n.clone(), column(sink, n))]))
        .collect();
    grid(
        path,
        &format!("{scenario}: controller signals"),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// Estimates of any controller that exposes them, against the true values
/// and the paper's, one panel per parameter (like Wu & Gu's Fig. 2), from the
/// summary's `"parameters"` (each names its recorded column and unit);
/// nothing for controllers that estimate nothing.
pub fn parameters(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let Some(list) = &summary.parameters else {
        return Ok(false);
    };
    let t = column(sink, "time_s");
    let mut panels: Vec<Panel> = Vec::new();
    // the true values of each group's members, drawn as flat lines when few
    let mut truths: std::collections::BTreeMap<usize, Vec<f64>> = Default::default();
    for p in list {
        let name = p.name.clone();
        let unit = p.unit.as_str();
        let c = p.column.as_str();
        if let Some(group) = p.group.as_deref() {
            // one panel per group, one series per estimate, its truth dashed
            // as a flat line when every member shares it
            let at = match panels.iter().position(|(caption, _, _)| caption == group) {
                Some(at) => at,
                None => {
                    panels.push((group.to_string(), group.to_string(), Vec::new()));
                    panels.len() - 1
                }
            };
            panels[at].2.push((name, column(sink, c)));
            if let Some(truth) = p.truth {
                truths.entry(at).or_default().push(truth);
            }
            continue;
        }
        let mut series = vec![("estimate".to_string(), column(sink, c))];
        if let Some(truth) = p.truth {
            series.push(("true".to_string(), vec![truth; t.len()]));
        }
        if let Some(paper) = p.paper {
            series.push(("paper's Table 1".to_string(), vec![paper; t.len()]));
        }
        panels.push((name.clone(), format!("{name} [{unit}]"), series));
    }
    for (at, mut values) in truths {
        values.sort_by(f64::total_cmp);
        values.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
        if values.len() <= 4 {
            for v in values {
                panels[at]
                    .2
                    .push((format!("true {v:.4}"), vec![v; t.len()]));
            }
        }
    }
    panels.truncate(18);
    grid(
        path,
        &format!(
            "{}: {} — parameter estimates",
            summary.scenario, summary.controller
        ),
        &panels,
        &t,
    )?;
    Ok(true)
}
