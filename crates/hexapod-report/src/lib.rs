//! hexapod-report: what people look at. SVG plots of a run (tracking, errors,
//! forces, controller signals) from its recorded columns, the per-run files
//! (`summary.json`, plots), and the report of many runs (`index.md` and a
//! self-contained `index.html` with every plot and one table of key figures).

pub mod html;
pub mod markdown;
pub mod plot;
pub mod table;
pub mod timeseries;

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
}

/// One run as the report shows it.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The run's summary.
    pub summary: Summary,
    /// Folder of the run's files, relative to the report folder.
    pub folder: String,
    /// Plot files written, relative to the run's folder, with their titles.
    pub plots: Vec<(String, String)>,
}

/// Write `summary.json`, the time series at `resolution` and the plots of a
/// run into `dir`, and return what the report needs to show it. `folder` is
/// `dir` relative to the report folder.
pub fn write_run(
    dir: &Path,
    folder: &str,
    summary: &Summary,
    sink: &MemorySink,
    resolution: timeseries::Resolution,
) -> Result<RunReport, ReportError> {
    timeseries::write(sink, &dir.join(timeseries::FILE), resolution)?;
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(summary).expect("a summary always serializes");
    std::fs::write(&path, text + "\n").map_err(|source| ReportError::Io { path, source })?;
    let mut plots = Vec::new();
    for (file, title, draw) in plot::PLOTS {
        let path = dir.join(file);
        if draw(sink, &path, summary)? {
            plots.push((file.to_string(), title.to_string()));
        }
    }
    Ok(RunReport {
        summary: summary.clone(),
        folder: folder.to_string(),
        plots,
    })
}

/// Write `index.md` and `index.html` for `runs` into `dir`.
pub fn write_index(
    dir: &Path,
    title: &str,
    runs: &[RunReport],
    notes: &[String],
) -> Result<(), ReportError> {
    let md = markdown::index(title, runs, notes);
    let path = dir.join("index.md");
    std::fs::write(&path, md).map_err(|source| ReportError::Io { path, source })?;
    let page = html::index(dir, title, runs, notes)?;
    let path = dir.join("index.html");
    std::fs::write(&path, page).map_err(|source| ReportError::Io { path, source })
}
