//! `hexapod reproduce [--out DIR]`: every scenario in `scenarios/`, in
//! parallel, every sweep in `sweeps/`, the workspace of every machine in
//! `models/`, and one report of them all.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::{bail, Context, Result};
use hexapod_report::RunReport;
use hexapod_sim::Scenario;

use super::simulate::{bar, run_into};
use crate::args::ReproduceArgs;
use crate::Outcome;

/// The `.toml` files of `dir`, in name order; `what` names the folder in
/// the error.
fn toml_files(dir: &std::path::Path, what: &str) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the {what} folder '{}'", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Run the command.
pub fn run(args: &ReproduceArgs) -> Result<Outcome> {
    // the scenarios, in name order; a file that does not load is an error
    let files = toml_files(&args.scenarios, "scenario")?;
    if files.is_empty() {
        bail!(
            "no scenario files (*.toml) in '{}'",
            args.scenarios.display()
        );
    }
    let scenarios = files
        .iter()
        .map(|f| Scenario::load(f).map_err(anyhow::Error::from))
        .collect::<Result<Vec<_>>>()?;
    // each scenario writes into the folder of its name: two may not share one
    for (i, a) in scenarios.iter().enumerate() {
        if let Some(b) = scenarios[..i].iter().find(|b| b.name == a.name) {
            bail!(
                "scenarios '{}' and '{}' are both named '{}' and would write into one folder: give one another `name`",
                b.path.display(),
                a.path.display(),
                a.name
            );
        }
    }
    // the papers' table, when the scenario folder says which runs make it
    let claims_path = args
        .claims
        .clone()
        .unwrap_or_else(|| args.scenarios.join("papers").join("claims.toml"));
    let claims = if claims_path.exists() {
        Some(hexapod_report::claims::load(&claims_path)?)
    } else if args.claims.is_some() {
        bail!("no claims file '{}'", claims_path.display());
    } else {
        None
    };
    if let Some(c) = &claims {
        let ids: Vec<String> = scenarios
            .iter()
            .flat_map(|s| {
                let one = s.controllers.len() == 1;
                s.controllers.iter().flat_map(move |e| {
                    let mut v = vec![format!("{}/{}", s.name, e.label)];
                    if one {
                        v.push(s.name.clone());
                    }
                    v
                })
            })
            .collect();
        let missing = hexapod_report::claims::unresolved(c, &ids);
        if !missing.is_empty() {
            bail!(
                "claims file '{}' names runs no scenario has: {}",
                claims_path.display(),
                missing.join("; ")
            );
        }
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create '{}'", args.out.display()))?;

    // run them on a pool of workers taking the next scenario in turn
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, scenarios.len());
    let total: u64 = scenarios
        .iter()
        .map(|s| (s.ticks() * s.controllers.len()) as u64)
        .sum();
    let progress = bar(total, "reproduce");
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Vec<RunReport>>>>> =
        Mutex::new((0..scenarios.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                if crate::INTERRUPT.load(Ordering::SeqCst) {
                    break;
                }
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(s) = scenarios.get(k) else { break };
                let dir = args.out.join(&s.name);
                let bar = progress.clone();
                let r = run_into(s, &dir, &s.name, args.timeseries.into(), &mut |n| {
                    bar.inc(n)
                })
                .map(|runs| runs.into_iter().map(|(_, report)| report).collect());
                results
                    .lock()
                    .expect("no worker panics while holding the lock")[k] = Some(r);
            });
        }
    });
    progress.finish_and_clear();

    let mut runs = Vec::new();
    for (s, r) in scenarios
        .iter()
        .zip(results.into_inner().expect("workers are done"))
    {
        // a scenario no worker took (the run was interrupted) has no runs
        let Some(r) = r else { continue };
        runs.extend(r.with_context(|| format!("scenario '{}'", s.name))?);
    }
    // the sweeps, each on all cores, after the scenarios
    let mut sweeps = Vec::new();
    if args.sweeps.is_dir() && !crate::INTERRUPT.load(Ordering::SeqCst) {
        let files = toml_files(&args.sweeps, "sweep")?;
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        for f in files {
            let sweep = hexapod_sim::sweep::Sweep::load(&f)?;
            if scenarios.iter().any(|s| s.name == sweep.nominal.name) {
                bail!(
                    "sweep '{}' is named '{}' like a scenario: give it another `name`",
                    f.display(),
                    sweep.nominal.name
                );
            }
            let folder = format!("sweeps/{}", sweep.nominal.name);
            let info = hexapod_report::sweep::SweepInfo::of(&sweep, &f.display().to_string());
            let ran = super::sweep::run_sweep(
                &sweep,
                &info,
                &args.out.join(&folder),
                (0, 1),
                false,
                args.jobs.unwrap_or(cores),
            )?;
            if ran.draws.len() < info.draws && !crate::INTERRUPT.load(Ordering::SeqCst) {
                bail!(
                    "sweep '{}' finished {} of {} draws",
                    f.display(),
                    ran.draws.len(),
                    info.draws
                );
            }
            sweeps.push(hexapod_report::sweep::SweepReport::new(
                &info, &folder, &ran.draws,
            ));
        }
    }
    // the shipped machines' workspaces, at home
    let mut design = Vec::new();
    if args.models.is_dir() && !crate::INTERRUPT.load(Ordering::SeqCst) {
        let files = toml_files(&args.models, "model")?;
        for f in files {
            let model = super::load(&f)?;
            let folder = format!("design/{}", model.name());
            design.push(hexapod_report::design::page::write(
                &model,
                &args.out.join(&folder),
                &folder,
            )?);
        }
    }
    let notes = vec![format!(
        "{} runs of {} scenarios from '{}', run by hexapod {} with {} workers. Errors are reference \
         minus actual, from the true plant state at every control tick; forces are the commanded ones; \
         wall and controller times were measured with the scenarios running side by side.",
        runs.len(),
        scenarios.len(),
        args.scenarios.display(),
        env!("CARGO_PKG_VERSION"),
        jobs
    )];
    hexapod_report::write_index(
        &args.out,
        "hexapod: reproduced experiments",
        &runs,
        &notes,
        claims.as_ref(),
        &sweeps,
        &design,
    )?;
    crate::output::line(format_args!(
        "report: {}",
        args.out.join("index.html").display()
    ))?;
    for run in &runs {
        let s = &run.summary;
        crate::output::line(format_args!(
            "  {:<46} {:<40} RMS position error {:.3e} m  {}",
            s.scenario,
            s.controller,
            s.tracking.rms_position_error_m,
            s.stopped.as_deref().unwrap_or("")
        ))?;
    }
    for s in &sweeps {
        let target = s
            .info
            .target
            .as_ref()
            .map_or_else(String::new, |(f, m)| format!("{f} ≤ {m:e}"));
        crate::output::line(format_args!(
            "sweep {} ({} draws): {}/{}",
            s.info.name,
            s.done,
            args.out.join(&s.folder).display(),
            hexapod_report::sweep::PAGE
        ))?;
        for (c, held, stopped, of) in &s.controllers {
            crate::output::line(format_args!(
                "  {c:<40} {target} on {held} of {of}, {stopped} stopped early"
            ))?;
        }
    }
    for d in &design {
        let f = &d.figures;
        crate::output::line(format_args!(
            "workspace {}: {:.4} m³ at home's orientation, cube ±{:.3} m, tilt cone {:.1}°: {}/{}",
            f.model,
            f.volume_m3,
            f.largest_cube_half_side_m,
            f.largest_tilt_cone_rad.to_degrees(),
            args.out.join(&d.folder).display(),
            "workspace.json"
        ))?;
    }
    if let Some(c) = &claims {
        crate::output::line(format_args!("the papers:"))?;
        for row in hexapod_report::claims::rows(c, &runs) {
            let show = |f: &Option<(&RunReport, Option<f64>)>| match f {
                Some((_, Some(v))) => {
                    format!("{} {}", hexapod_report::claims::number(*v), row.claim.unit)
                }
                Some((_, None)) => "none".to_string(),
                None => "–".to_string(),
            };
            let met = match row.met {
                Some(true) => "met",
                Some(false) => "MISSED",
                None => "",
            };
            crate::output::line(format_args!(
                "  {:<36} {:<58} paper's law {:>12}   hexapod {:>12}   target {:<10} {met}",
                row.claim.paper,
                row.claim.claim,
                show(&row.theirs),
                show(&row.ours),
                hexapod_report::claims::target_text(row.claim),
            ))?;
        }
    }
    let stopped: Vec<String> = runs
        .iter()
        .filter_map(|r| {
            let s = &r.summary;
            s.stopped
                .as_ref()
                .map(|why| format!("{} ({}): {why}", s.scenario, s.controller))
        })
        .collect();
    if crate::INTERRUPT.load(Ordering::SeqCst) {
        crate::output::warn(format_args!(
            "hexapod: interrupted: the report holds the {} runs done or stopped so far",
            runs.len()
        ));
        return Ok(Outcome::Interrupted);
    }
    if !stopped.is_empty() {
        crate::output::warn(format_args!(
            "hexapod: {} runs stopped early (the report says so beside each): {}",
            stopped.len(),
            stopped.join("; ")
        ));
        return Ok(Outcome::SomeLinesFailed);
    }
    Ok(Outcome::Success)
}
