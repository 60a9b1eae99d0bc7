//! `hexapod reproduce [--out DIR]`: every scenario in `scenarios/`, in
//! parallel, every sweep in `sweeps/`, the workspace of every machine in
//! `models/`, and one report of them all.

use std::sync::atomic::Ordering;

use anyhow::Result;
use hexapod_report::reproduce::{reproduce, ReproduceOptions};
use hexapod_report::RunReport;

use crate::args::ReproduceArgs;
use crate::progress::Bar;
use crate::Outcome;

/// Run the command.
pub fn run(args: &ReproduceArgs) -> Result<Outcome> {
    let options = ReproduceOptions {
        out: args.out.clone(),
        scenarios: args.scenarios.clone(),
        claims: args.claims.clone(),
        sweeps: args.sweeps.clone(),
        models: args.models.clone(),
        jobs: args.jobs,
        timeseries: args.timeseries.into(),
    };
    let done = reproduce(&options, &Bar::new(), &crate::INTERRUPT)?;
    let (runs, sweeps, design, claims) = (&done.runs, &done.sweeps, &done.design, &done.claims);
    crate::output::line(format_args!(
        "report: {}",
        args.out.join("index.html").display()
    ))?;
    for run in runs {
        let s = &run.summary;
        crate::output::line(format_args!(
            "  {:<46} {:<40} RMS position error {:.3e} m  {}",
            s.scenario,
            s.controller,
            s.tracking.rms_position_error_m,
            s.stopped.as_deref().unwrap_or("")
        ))?;
    }
    for s in sweeps {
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
    for d in design {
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
        for row in hexapod_report::claims::rows(c, runs) {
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
