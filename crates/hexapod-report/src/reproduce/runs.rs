//! A scenario's runs written to a folder: each run through the library's
//! pipeline, then its time series, summary, replay and plots.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use hexapod_sim::{run_entry, Detail, Outcome, Scenario, ScenarioError};

use crate::timeseries::Resolution;
use crate::{write_run, ReportError, RunReport};

/// Why a scenario's runs could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RunsError {
    /// The run's own scenario could not be made.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Its files could not be written.
    #[error(transparent)]
    Report(#[from] ReportError),
}

/// Run every controller of `scenario` into `dir` (created if needed):
/// `timeseries.csv.gz` at `resolution`, `summary.json`, the replay and the
/// plots, in `dir` itself for a scenario with one controller and in
/// `dir/<label>` for each of several. `folder` is `dir` as the report links
/// it; `progress(ticks)` counts the ticks done; no run starts once
/// `interrupt` is set, and the one running stops at its next tick.
///
/// The loop records to memory and the time series is written when the run
/// ends (also when it stops early): formatting a hundred numbers a tick
/// costs more than the simulation itself.
pub fn write_runs(
    scenario: &Scenario,
    dir: &Path,
    folder: &str,
    resolution: Resolution,
    progress: &mut dyn FnMut(u64),
    interrupt: &AtomicBool,
) -> Result<Vec<(Outcome, RunReport)>, RunsError> {
    let mut runs = Vec::new();
    let several = scenario.controllers.len() > 1;
    for entry in &scenario.controllers {
        let (dir, folder) = if several {
            (dir.join(entry.slug()), format!("{folder}/{}", entry.slug()))
        } else {
            (dir.to_path_buf(), folder.to_string())
        };
        if interrupt.load(Ordering::SeqCst) {
            break;
        }
        std::fs::create_dir_all(&dir).map_err(|source| ReportError::Io {
            path: dir.clone(),
            source,
        })?;
        // what an earlier run left in this folder goes first, so that
        // nothing of it can pass for this run's
        clear_outputs(&dir)?;
        let mut last = 0;
        let run = run_entry(
            scenario,
            entry,
            Detail::Full,
            &mut |done, _| {
                progress((done - last) as u64);
                last = done;
            },
            interrupt,
        );
        let report = write_run(
            &dir,
            &folder,
            &run.summary,
            &scenario.model,
            &run.records,
            resolution,
        )?;
        runs.push((run.outcome, report));
    }
    Ok(runs)
}

/// Remove the files a run writes from `dir` (not its sub-folders: the runs
/// of a scenario with several controllers live there).
fn clear_outputs(dir: &Path) -> Result<(), ReportError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        let ours = name == "summary.json"
            || name == crate::timeseries::FILE
            || name == crate::replay::FILE
            || name.ends_with(".svg")
            || name.ends_with(".part");
        if ours && path.is_file() {
            std::fs::remove_file(&path).map_err(|source| ReportError::Io { path, source })?;
        }
    }
    Ok(())
}
