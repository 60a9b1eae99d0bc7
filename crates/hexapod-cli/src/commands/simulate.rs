//! `hexapod simulate SCENARIO [--out DIR]`: one run, its time series, summary
//! and plots.

use std::path::Path;

use anyhow::Result;
use hexapod_report::reproduce::write_runs;
use hexapod_sim::Scenario;

use crate::progress::bar;

use crate::args::SimulateArgs;
use crate::Outcome as CommandOutcome;

/// Run the command.
pub fn run(args: &SimulateArgs) -> Result<CommandOutcome> {
    let scenario = Scenario::load(&args.scenario)?;
    let dir = match &args.out {
        Some(d) => d.clone(),
        None => Path::new("runs").join(&scenario.name),
    };
    let total = (scenario.ticks() * scenario.controllers.len()) as u64;
    let progress = bar(total, &scenario.name);
    let runs = write_runs(
        &scenario,
        &dir,
        ".",
        args.timeseries.into(),
        &mut |n| progress.inc(n),
        &crate::INTERRUPT,
    )?;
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
