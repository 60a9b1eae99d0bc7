//! hexapod-report: what people look at. SVG plots of a run (tracking, errors,
//! forces, controller signals) from its recorded columns, the per-run files
//! (`summary.json`, plots), and the report of many runs (`index.md` and a
//! self-contained `index.html` with every plot and one table of key figures).

pub mod claims;
pub mod design;
pub mod html;
pub mod markdown;
pub use hexapod_core::output;
pub mod plot;
pub mod progress;
pub mod replay;
pub mod reproduce;
mod style;
pub mod sweep;
pub mod table;
pub mod timeseries;
pub mod units;

use std::path::{Path, PathBuf};

use hexapod_sim::{MemorySink, Summary};

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be written.
    #[error("cannot write or read '{path}': {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("cannot draw '{path}': {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// What the plotting library said.
        message: String,
    },
    /// A sweep's folder holds something it should not.
    #[error("sweep file '{path}': {message}")]
    Sweep {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The claims file of the papers' table is not valid.
    #[error("claims file '{path}': {message}")]
    Claims {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the key and line.
        message: String,
    },
}

/// Write `bytes` to `path` whole or not at all, never replacing what is
/// not a regular file (`output`).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    output::write(path, bytes).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })
}

pub use output::part_path;

/// Run `draw`, a writer that takes a path (a plotting backend), for the
/// output `path`: it writes the `.part` (or the pipe), which is renamed
/// when `draw` succeeds and removed when it fails or writes nothing.
pub(crate) fn drawn_to<T>(
    path: &Path,
    draw: impl FnOnce(&Path) -> Result<T, ReportError>,
) -> Result<T, ReportError> {
    let io = |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let target = output::target(path).map_err(io)?;
    match draw(target.write_path()) {
        Ok(value) if target.write_path().exists() => {
            target.commit().map_err(io)?;
            Ok(value)
        }
        Ok(value) => Ok(value),
        Err(e) => {
            target.abandon();
            Err(e)
        }
    }
}

/// One run as the report shows it.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The run's summary.
    pub summary: Summary,
    /// Folder of the run's files, relative to the report folder.
    pub folder: String,
    /// Plot files written, relative to the run's folder.
    pub plots: Vec<PlotFile>,
}

/// One plot of a run.
#[derive(Debug, Clone)]
pub struct PlotFile {
    /// File name in the run's folder.
    pub file: String,
    /// Title.
    pub title: String,
    /// Its time axes, `[x_start_px, x_end_px, t_start_s, t_end_s]` per panel
    /// (none for plots that are not over time).
    pub time_axes: Vec<[f64; 4]>,
}

/// Write `summary.json`, the time series at `resolution`, the replay of the
/// run on `model` (the plant's) and the plots of a run into `dir`, and return
/// what the report needs to show it. `folder` is `dir` relative to the report
/// folder.
pub fn write_run(
    dir: &Path,
    folder: &str,
    summary: &Summary,
    model: &hexapod_core::Model,
    sink: &MemorySink,
    resolution: timeseries::Resolution,
) -> Result<RunReport, ReportError> {
    timeseries::write(sink, &dir.join(timeseries::FILE), resolution)?;
    replay::write(model, sink, folder, &dir.join(replay::FILE))?;
    let text = serde_json::to_string_pretty(summary).expect("a summary always serializes");
    write_file(&dir.join("summary.json"), (text + "\n").as_bytes())?;
    let mut plots = Vec::new();
    for (file, title, drawer) in plot::PLOTS {
        let path = dir.join(file);
        if let Some(time_axes) = plot::draw(drawer, sink, &path, summary)? {
            plots.push(PlotFile {
                file: file.to_string(),
                title: title.to_string(),
                time_axes,
            });
        }
    }
    Ok(RunReport {
        summary: summary.clone(),
        folder: folder.to_string(),
        plots,
    })
}

/// Write `index.md` and `index.html` for `runs` into `dir`, with the papers'
/// table of `claims` on top when there is one, a table of `sweeps` and the
/// machines' design analysis (`design`).
pub fn write_index(
    dir: &Path,
    title: &str,
    runs: &[RunReport],
    notes: &[String],
    claims: Option<&claims::ClaimsFile>,
    sweeps: &[sweep::SweepReport],
    design: &[design::page::DesignReport],
) -> Result<(), ReportError> {
    write_file(
        &dir.join("index.md"),
        markdown::index(title, runs, notes, claims, sweeps, design).as_bytes(),
    )?;
    write_file(
        &dir.join("index.html"),
        html::index(title, runs, notes, claims, sweeps, design).as_bytes(),
    )
}
