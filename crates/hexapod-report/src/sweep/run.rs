//! A sweep run into its folder: the pending draws of a shard on a pool of
//! threads, each draw's file written as it finishes, then the table and the
//! page of every draw the folder holds.

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use hexapod_sim::sweep::{Draw, Sweep};

use super::{clear_draws, finish, read_draws, read_info, start, write_draw, SweepInfo};
use crate::progress::Progress;
use crate::{write_file, ReportError};

/// What a sweep run did.
#[derive(Debug)]
pub struct Ran {
    /// Every finished draw of the folder (this run's and earlier ones).
    pub draws: Vec<Draw>,
    /// How many this run ran.
    pub ran: usize,
    /// Its wall time [s].
    pub wall_s: f64,
    /// The draws this run was to finish.
    pub wanted: usize,
}

/// Why a sweep could not be run.
#[derive(Debug, thiserror::Error)]
pub enum SweepRunError {
    /// The folder holds another sweep's draws.
    #[error("'{dir}' holds a sweep of another scenario or model (fingerprint {theirs}, this one {ours}): remove it or choose another folder")]
    OtherSweep {
        /// The folder.
        dir: std::path::PathBuf,
        /// The folder's sweep's fingerprint.
        theirs: String,
        /// This sweep's.
        ours: String,
    },
    /// The worker threads could not start.
    #[error("{0}")]
    Workers(String),
    /// A finished draw could not be kept (the sweep stops there).
    #[error("the sweep could not keep a finished draw: {0}")]
    Keep(ReportError),
    /// The folder's files could not be written or read.
    #[error(transparent)]
    Report(#[from] ReportError),
}

/// Run the pending draws of shard `(index, count)` of `sweep` into `dir`
/// on `jobs` threads; with `resume`, the draws whose files are there
/// already are kept and not run again. Stops taking draws once `interrupt`
/// is set; what finished is kept.
#[allow(clippy::too_many_arguments)] // the shard, the resume and the pool are the caller's choices
pub fn run_sweep(
    sweep: &Sweep,
    info: &SweepInfo,
    dir: &Path,
    (index, count): (usize, usize),
    resume: bool,
    jobs: usize,
    progress: &dyn Progress,
    interrupt: &AtomicBool,
) -> Result<Ran, SweepRunError> {
    if resume {
        if let Ok(old) = read_info(dir) {
            if old.fingerprint != info.fingerprint {
                return Err(SweepRunError::OtherSweep {
                    dir: dir.to_path_buf(),
                    theirs: old.fingerprint,
                    ours: info.fingerprint.clone(),
                });
            }
        }
    } else {
        clear_draws(dir)?;
    }
    start(dir, info)?;
    let mine: Vec<usize> = sweep.shard(index, count);
    let done: BTreeSet<usize> = read_draws(&[dir], &info.fingerprint)?
        .iter()
        .map(|d| d.draw)
        .collect();
    let pending: Vec<usize> = mine.iter().copied().filter(|k| !done.contains(k)).collect();
    if !done.is_empty() {
        progress.note(&format!(
            "{} of the {} draws are done already; running the other {}",
            mine.len() - pending.len(),
            mine.len(),
            pending.len()
        ));
    }
    progress.stage(
        &format!("{} sweep", sweep.nominal.name),
        pending.len() as u64,
    );
    let failure: Mutex<Option<ReportError>> = Mutex::new(None);
    let ran = AtomicUsize::new(0);
    let clock = Instant::now();
    sweep
        .run_draws(&pending, jobs, interrupt, &|draw| {
            match write_draw(dir, &draw) {
                Ok(()) => {
                    ran.fetch_add(1, Ordering::SeqCst);
                }
                Err(e) => {
                    // a draw that cannot be kept stops the sweep
                    failure
                        .lock()
                        .expect("no panics under the lock")
                        .get_or_insert(e);
                    interrupt.store(true, Ordering::SeqCst);
                }
            }
            progress.advance(1);
        })
        .map_err(SweepRunError::Workers)?;
    progress.finish();
    let wall_s = clock.elapsed().as_secs_f64();
    if let Some(e) = failure.into_inner().expect("the workers are done") {
        return Err(SweepRunError::Keep(e));
    }
    let mine: BTreeSet<usize> = mine.into_iter().collect();
    let draws: Vec<Draw> = read_draws(&[dir], &info.fingerprint)?
        .into_iter()
        .filter(|d| mine.contains(&d.draw))
        .collect();
    finish(dir, info, &draws)?;
    let ran = ran.into_inner();
    let timing = serde_json::json!({
        "draws_run": ran,
        "wall_time_s": wall_s,
        "draws_per_s": if wall_s > 0.0 { ran as f64 / wall_s } else { 0.0 },
        "jobs": jobs,
        "runs_per_draw": info.controllers.len(),
    });
    write_file(
        &dir.join("timing.json"),
        serde_json::to_string_pretty(&timing)
            .expect("json")
            .as_bytes(),
    )?;
    Ok(Ran {
        draws,
        ran,
        wall_s,
        wanted: mine.len(),
    })
}
