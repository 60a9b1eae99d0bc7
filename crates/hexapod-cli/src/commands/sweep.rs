//! `hexapod sweep SCENARIO [--out DIR] [--shard K/M] [--resume] [--draw K]`
//! and `hexapod sweep merge DIR… --out DIR`: a scenario's Monte Carlo sweep
//! on all cores, split over machines when asked, joined again exactly.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use anyhow::{bail, Context, Result};
use hexapod_report::reproduce::write_runs;
use hexapod_report::sweep::{self as files, run_sweep, Ran, SweepInfo};
use hexapod_sim::sweep::Sweep;

use crate::args::{MergeArgs, SweepArgs, SweepCommand};
use crate::progress::{bar, Bar};
use crate::Outcome;

/// Run the command.
pub fn run(args: &SweepArgs) -> Result<Outcome> {
    if let Some(SweepCommand::Merge(m)) = &args.command {
        return merge(m);
    }
    let path = args
        .scenario
        .as_ref()
        .expect("clap requires the scenario without a subcommand");
    let sweep = Sweep::load(path)?;
    if let Some(k) = args.draw {
        return one_draw(&sweep, k, args.out.as_deref());
    }
    let (index, count) = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (0, 1),
    };
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("runs").join(format!("{}-sweep", sweep.nominal.name)));
    let info = SweepInfo::of(&sweep, &path.display().to_string());
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let ran = run_sweep(
        &sweep,
        &info,
        &dir,
        (index, count),
        args.resume,
        jobs,
        &Bar::new(),
        &crate::INTERRUPT,
    )?;
    report(&dir, &info, &ran)
}

/// `K/M` with 0 ≤ K < M.
fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let bad =
        || anyhow::anyhow!("--shard {s}: expected K/M with whole numbers 0 ≤ K < M (e.g. 0/4)");
    let (k, m) = s.split_once('/').ok_or_else(bad)?;
    let (k, m): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        m.trim().parse().map_err(|_| bad())?,
    );
    if m == 0 || k >= m {
        return Err(bad());
    }
    Ok((k, m))
}

/// Print where the outputs are and how each controller did; the outcome.
fn report(dir: &Path, info: &SweepInfo, ran: &Ran) -> Result<Outcome> {
    crate::output::line(format_args!(
        "{}: {} of {} draws in {} ({} run now in {:.1} s)",
        info.name,
        ran.draws.len(),
        info.draws,
        dir.display(),
        ran.ran,
        ran.wall_s
    ))?;
    crate::output::line(format_args!(
        "  table: {}\n  page: {}",
        dir.join(files::TABLE).display(),
        dir.join(files::PAGE).display()
    ))?;
    if let Some((figure, max)) = &info.target {
        for (label, holds, of) in files::holding(info, &ran.draws) {
            crate::output::line(format_args!(
                "  {label:<28} {figure} ≤ {max:e} on {holds} of {of}"
            ))?;
        }
    }
    if crate::INTERRUPT.load(Ordering::SeqCst) {
        crate::output::warn(format_args!(
            "hexapod: interrupted: {} of {} draws are kept; --resume runs the rest",
            ran.draws.len(),
            ran.wanted
        ));
        return Ok(Outcome::Interrupted);
    }
    Ok(Outcome::Success)
}

/// `--draw K`: the draw as a scenario of its own, with every output.
fn one_draw(sweep: &Sweep, k: usize, out: Option<&Path>) -> Result<Outcome> {
    if k >= sweep.draws {
        bail!("--draw {k}: the sweep has draws 0 to {}", sweep.draws - 1);
    }
    let scenario = sweep
        .scenario(k)
        .with_context(|| format!("draw {k} is not a valid scenario"))?;
    let dir: PathBuf = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("runs").join(format!("{}-draw-{k}", sweep.nominal.name)));
    let progress = bar(
        (scenario.ticks() * scenario.controllers.len()) as u64,
        &format!("draw {k}"),
    );
    let runs = write_runs(
        &scenario,
        &dir,
        ".",
        hexapod_report::timeseries::Resolution::Full,
        &mut |n| progress.inc(n),
        &crate::INTERRUPT,
    )?;
    progress.finish_and_clear();
    let values: Vec<String> = sweep
        .parameters
        .iter()
        .zip(sweep.values(k))
        .map(|(p, v)| format!("{} = {v}", p.path))
        .collect();
    crate::output::line(format_args!(
        "{} draw {k} (seed {}): {}\n  outputs in {}",
        sweep.nominal.name,
        sweep.draw_seed(k),
        values.join(", "),
        dir.display()
    ))?;
    for (outcome, report) in &runs {
        let s = &report.summary;
        crate::output::line(format_args!(
            "  {:<28} RMS position error {:.3e} m{}",
            s.controller,
            s.tracking.rms_position_error_m,
            outcome
                .stop
                .as_ref()
                .map(|r| format!(", stopped: {r}"))
                .unwrap_or_default()
        ))?;
    }
    if crate::INTERRUPT.load(Ordering::SeqCst) {
        return Ok(Outcome::Interrupted);
    }
    Ok(Outcome::Success)
}

/// `merge`: the union of the shards' draws, checked to be of one sweep.
fn merge(args: &MergeArgs) -> Result<Outcome> {
    let info = files::read_info(&args.dirs[0])
        .with_context(|| format!("'{}' is not a sweep's folder", args.dirs[0].display()))?;
    for d in &args.dirs[1..] {
        let other = files::read_info(d)
            .with_context(|| format!("'{}' is not a sweep's folder", d.display()))?;
        if other.fingerprint != info.fingerprint {
            bail!(
                "'{}' and '{}' hold different sweeps (fingerprints {} and {})",
                args.dirs[0].display(),
                d.display(),
                info.fingerprint,
                other.fingerprint
            );
        }
    }
    let dirs: Vec<&Path> = args.dirs.iter().map(PathBuf::as_path).collect();
    let draws = files::read_draws(&dirs, &info.fingerprint)?;
    files::clear_draws(&args.out)?;
    files::start(&args.out, &info)?;
    for d in &draws {
        files::write_draw(&args.out, d)?;
    }
    files::finish(&args.out, &info, &draws)?;
    let ran = Ran {
        wanted: info.draws,
        ran: 0,
        wall_s: 0.0,
        draws,
    };
    let outcome = report(&args.out, &info, &ran)?;
    if ran.draws.len() < info.draws {
        crate::output::warn(format_args!(
            "hexapod: the shards hold {} of the {} draws: the merged sweep is incomplete",
            ran.draws.len(),
            info.draws
        ));
        return Ok(Outcome::SomeLinesFailed);
    }
    Ok(outcome)
}
