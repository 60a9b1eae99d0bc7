//! A sweep's files: one small JSON file per finished draw (so that an
//! interrupted sweep keeps what it finished and shards merge by taking the
//! union), `sweep.json` describing the sweep, and from the draws the table
//! (`sweep.parquet`) and the page (`sweep.html` with its SVG plots). The
//! table and the page depend on the draws alone, so a sweep run in shards
//! and merged gives exactly the files of one unsplit run.

mod page;
mod run;
mod table;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hexapod_sim::sweep::{Draw, Sweep};
use serde::{Deserialize, Serialize};

use crate::{write_file, ReportError};

pub use page::holding;
pub use run::{run_sweep, Ran, SweepRunError};
pub use table::write_table;

/// The folder of the draw files inside a sweep's folder.
pub const DRAWS: &str = "draws";
/// The description of the sweep.
pub const INFO: &str = "sweep.json";
/// The table.
pub const TABLE: &str = "sweep.parquet";
/// The page.
pub const PAGE: &str = "sweep.html";

/// What the page and a merge need to know of a sweep, without the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepInfo {
    /// The scenario's name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// The scenario file, as it was given.
    pub scenario: String,
    /// How many draws the sweep has in all.
    pub draws: usize,
    /// The drawn parameters: key path and distribution in words.
    pub parameters: Vec<(String, String)>,
    /// The controllers' labels, in order.
    pub controllers: Vec<String>,
    /// `[figure, max]` the page counts, if any.
    pub target: Option<(String, f64)>,
    /// [`Sweep::fingerprint`].
    pub fingerprint: String,
}

impl SweepInfo {
    /// The description of `sweep`, read from `scenario`.
    pub fn of(sweep: &Sweep, scenario: &str) -> Self {
        let s = &sweep.nominal;
        SweepInfo {
            name: s.name.clone(),
            description: s.description.clone(),
            scenario: scenario.to_string(),
            draws: sweep.draws,
            parameters: sweep
                .parameters
                .iter()
                .map(|p| (p.path.clone(), p.distribution.describe()))
                .collect(),
            controllers: s.controllers.iter().map(|e| e.label.clone()).collect(),
            target: sweep.target.as_ref().map(|t| (t.figure.clone(), t.max)),
            fingerprint: sweep.fingerprint.clone(),
        }
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A sweep's folder's problem, in words.
fn bad(path: &Path, message: String) -> ReportError {
    ReportError::Sweep {
        path: path.to_path_buf(),
        message,
    }
}

/// The file of draw `k` in the sweep folder `dir`.
pub fn draw_path(dir: &Path, k: usize) -> PathBuf {
    dir.join(DRAWS).join(format!("draw-{k:06}.json"))
}

/// Write `sweep.json` and make the draws' folder.
pub fn start(dir: &Path, info: &SweepInfo) -> Result<(), ReportError> {
    let draws = dir.join(DRAWS);
    std::fs::create_dir_all(&draws).map_err(io(&draws))?;
    let text = serde_json::to_string_pretty(info).expect("the info serialises");
    write_file(&dir.join(INFO), text.as_bytes())
}

/// Read `sweep.json` of `dir`.
pub fn read_info(dir: &Path) -> Result<SweepInfo, ReportError> {
    let path = dir.join(INFO);
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    serde_json::from_str(&text).map_err(|e| bad(&path, format!("not a sweep's description: {e}")))
}

/// Write one finished draw (whole or not at all).
pub fn write_draw(dir: &Path, draw: &Draw) -> Result<(), ReportError> {
    let text = serde_json::to_string(draw).expect("a draw serialises");
    write_file(&draw_path(dir, draw.draw), text.as_bytes())
}

/// Remove the draw files of `dir` (a sweep started afresh).
pub fn clear_draws(dir: &Path) -> Result<(), ReportError> {
    let draws = dir.join(DRAWS);
    if draws.is_dir() {
        std::fs::remove_dir_all(&draws).map_err(io(&draws))?;
    }
    Ok(())
}

/// Every finished draw in the folders `dirs`, in draw order, checked to
/// belong to the sweep of fingerprint `fingerprint`; a draw found twice
/// must be the same twice.
pub fn read_draws(dirs: &[&Path], fingerprint: &str) -> Result<Vec<Draw>, ReportError> {
    let mut draws: BTreeMap<usize, (Draw, PathBuf)> = BTreeMap::new();
    for dir in dirs {
        let folder = dir.join(DRAWS);
        let Ok(entries) = std::fs::read_dir(&folder) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        files.sort();
        for path in files {
            let text = std::fs::read_to_string(&path).map_err(io(&path))?;
            let draw: Draw = serde_json::from_str(&text)
                .map_err(|e| bad(&path, format!("not a draw of a sweep: {e}")))?;
            if draw.fingerprint != fingerprint {
                return Err(bad(
                    &path,
                    format!(
                        "a draw of another sweep (fingerprint {}, this one {fingerprint}): the scenario or its model changed",
                        draw.fingerprint
                    ),
                ));
            }
            if let Some((other, at)) = draws.get(&draw.draw) {
                if other.rows != draw.rows {
                    return Err(bad(
                        &path,
                        format!(
                            "draw {} differs from the one in '{}'",
                            draw.draw,
                            at.display()
                        ),
                    ));
                }
                continue;
            }
            draws.insert(draw.draw, (draw, path));
        }
    }
    Ok(draws.into_values().map(|(d, _)| d).collect())
}

/// Write the table and the page of `draws` into `dir`.
pub fn finish(dir: &Path, info: &SweepInfo, draws: &[Draw]) -> Result<(), ReportError> {
    write_table(&dir.join(TABLE), info, draws)?;
    page::write(dir, info, draws)
}

/// A sweep as the report's index shows it.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The sweep.
    pub info: SweepInfo,
    /// Its folder, relative to the report's.
    pub folder: String,
    /// Draws finished.
    pub done: usize,
    /// Per controller: runs that hold the target, runs that stopped early,
    /// runs in all.
    pub controllers: Vec<(String, usize, usize, usize)>,
}

impl SweepReport {
    /// The index's view of `draws` of the sweep `info` in `folder`.
    pub fn new(info: &SweepInfo, folder: &str, draws: &[Draw]) -> Self {
        let holds = holding(info, draws);
        let controllers = info
            .controllers
            .iter()
            .map(|c| {
                let rows: Vec<_> = draws
                    .iter()
                    .flat_map(|d| &d.rows)
                    .filter(|r| &r.controller == c)
                    .collect();
                let stopped = rows.iter().filter(|r| r.stopped.is_some()).count();
                let held = holds.iter().find(|(l, _, _)| l == c).map_or(0, |h| h.1);
                (c.clone(), held, stopped, rows.len())
            })
            .collect();
        SweepReport {
            info: info.clone(),
            folder: folder.to_string(),
            done: draws.len(),
            controllers,
        }
    }
}

/// The index's table of sweeps (Markdown lines): per sweep and controller,
/// how many plants hold the target and how many runs stopped early.
pub fn index_table(sweeps: &[SweepReport]) -> Vec<String> {
    let mut out = Vec::new();
    for s in sweeps {
        if out.is_empty() {
            out.push(
                "| sweep | draws | controller | holds the target | stopped early |".to_string(),
            );
            out.push("| --- | --- | --- | --- | --- |".to_string());
        }
        let target = s
            .info
            .target
            .as_ref()
            .map_or_else(|| "–".to_string(), |(f, m)| format!("{f} ≤ {m:e}"));
        for (c, held, stopped, of) in &s.controllers {
            out.push(format!(
                "| [{}]({}/{PAGE}) | {} of {} | {c} | {} on {held} of {of} | {stopped} |",
                s.info.name, s.folder, s.done, s.info.draws, target
            ));
        }
    }
    out
}
