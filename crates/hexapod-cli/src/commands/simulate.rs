//! `hexapod simulate SCENARIO [--out DIR]`: one run, its time series, summary
//! and plots.

use std::path::Path;

use anyhow::{Context, Result};
use hexapod_report::timeseries::Resolution;
use hexapod_report::RunReport;
use hexapod_sim::{run_entry, Detail, Outcome, Scenario};
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::SimulateArgs;
use crate::Outcome as CommandOutcome;

/// Run every controller of `scenario` into `dir` (created if needed):
/// `timeseries.csv.gz` at `resolution`, `summary.json` and the plots, in `dir` itself for a
/// scenario with one controller and in `dir/<label>` for each of several.
/// `folder` is `dir` as the report links it. `progress(ticks_done_since_last_call)`
/// follows the runs.
///
/// The loop records to memory and the time series is written when the run
/// ends (also when it stops early): formatting a hundred numbers a tick costs
/// more than the simulation itself and would slow the loop through the caches
/// it evicts.
pub fn run_into(
    scenario: &Scenario,
    dir: &Path,
    folder: &str,
    resolution: Resolution,
    progress: &mut dyn FnMut(u64),
) -> Result<Vec<(Outcome, RunReport)>> {
    let mut runs = Vec::new();
    let several = scenario.controllers.len() > 1;
    for entry in &scenario.controllers {
        let (dir, folder) = if several {
            (dir.join(entry.slug()), format!("{folder}/{}", entry.slug()))
        } else {
            (dir.to_path_buf(), folder.to_string())
        };
        if crate::INTERRUPT.load(std::sync::atomic::Ordering::SeqCst) {
            break;
        }
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create '{}'", dir.display()))?;
        // what an earlier run left in this folder goes first, so that nothing
        // of it can pass for this run's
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
            &crate::INTERRUPT,
        )?;
        let report = hexapod_report::write_run(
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

/// Remove the files a run writes from `dir` (not its sub-folders: the
/// runs of a scenario with several controllers live there).
fn clear_outputs(dir: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        let ours = name == "summary.json"
            || name == hexapod_report::timeseries::FILE
            || name == hexapod_report::replay::FILE
            || name.ends_with(".svg")
            || name.ends_with(".part");
        if ours && path.is_file() {
            std::fs::remove_file(&path).with_context(|| {
                format!("cannot remove the earlier output '{}'", path.display())
            })?;
        }
    }
    Ok(())
}

/// A progress bar on a terminal; hidden when stderr is not one.
pub fn bar(len: u64, prefix: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {percent:>3}% {elapsed_precise}")
            .expect("a fixed template parses")
            .progress_chars("=> "),
    );
    bar.set_prefix(prefix.to_string());
    bar
}

/// Run the command.
pub fn run(args: &SimulateArgs) -> Result<CommandOutcome> {
    let scenario = Scenario::load(&args.scenario)?;
    let dir = match &args.out {
        Some(d) => d.clone(),
        None => Path::new("runs").join(&scenario.name),
    };
    let total = (scenario.ticks() * scenario.controllers.len()) as u64;
    let progress = bar(total, &scenario.name);
    let runs = run_into(&scenario, &dir, ".", args.timeseries.into(), &mut |n| {
        progress.inc(n)
    })?;
    progress.finish_and_clear();
    let mut result = if crate::INTERRUPT.load(std::sync::atomic::Ordering::SeqCst) {
        CommandOutcome::Interrupted
    } else {
        CommandOutcome::Success
    };
    for (outcome, report) in &runs {
        let s = &report.summary;
        let folder = dir.join(
            report
                .folder
                .trim_start_matches('.')
                .trim_start_matches('/'),
        );
        crate::output::line(format_args!(
            "{} ({}): {}",
            s.scenario,
            s.controller,
            folder.display()
        ))?;
        crate::output::line(format_args!(
            "  simulated {:.3} s in {:.4} s ({:.0}× real time)",
            s.duration_s, s.wall_time_s, s.timing.real_time_factor
        ))?;
        crate::output::line(format_args!(
            "  position error RMS {:.3e} m, max {:.3e} m; orientation error RMS {:.3e} rad, max {:.3e} rad",
            s.tracking.rms_position_error_m,
            s.tracking.max_position_error_m,
            s.tracking.rms_orientation_error_rad,
            s.tracking.max_orientation_error_rad
        ))?;
        crate::output::line(format_args!(
            "  peak force {:.1} N, saturated {:.3} s",
            s.peak_force_n, s.saturation_time_s
        ))?;
        if let Some(reason) = &outcome.stop {
            crate::output::warn(format_args!(
                "hexapod: the run of {} stopped early: {reason} (outputs so far are in {})",
                s.controller,
                folder.display()
            ));
            if result == CommandOutcome::Success {
                result = CommandOutcome::SomeLinesFailed;
            }
        }
    }
    Ok(result)
}
