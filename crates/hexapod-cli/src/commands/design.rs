//! `hexapod workspace` and `hexapod sizing`: design analysis from the
//! command line (`docs/design-analysis.md`).

use anyhow::{bail, Context, Result};
use hexapod_core::analysis::sizing::{envelope, force_bounds, peak_forces};
use hexapod_core::analysis::travel::Axis;
use hexapod_core::analysis::{home_sign, limit_at};
use hexapod_core::{Model, Pose, TaskVector};
use hexapod_report::design::workspace_figures;
use nalgebra::Vector3;

use crate::args::{SizingArgs, WorkspaceArgs};
use crate::Outcome;

/// `N` comma-separated finite numbers given to `flag`, each within the
/// plausible bound of the quantity `suffix` names (the suffix of a file
/// key in that unit, `hexapod_core::input::plausible_bound`: `"_m"`,
/// `"_deg"`, `"_m_s"`, `"_m_s2"`; `""` for none), as the same values in a
/// file would be.
fn numbers<const N: usize>(flag: &str, text: &str, suffix: &str) -> Result<[f64; N]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        bail!(
            "{flag} {text}: expected {N} numbers separated by commas, got {}",
            parts.len()
        );
    }
    let mut out = [0.0; N];
    for (k, p) in parts.iter().enumerate() {
        out[k] = p
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .with_context(|| format!("{flag} {text}: `{p}` is not a finite number"))?;
        if let Some(expected) = hexapod_core::input::implausible(suffix, out[k]) {
            bail!("{flag} {text}: `{p}`: expected {expected}");
        }
    }
    Ok(out)
}

/// Each of `values` finite, or an error naming what overflowed: a result
/// is never printed as `null` or NaN with success.
fn ensure_finite<'a>(values: impl IntoIterator<Item = (&'a str, f64)>) -> Result<()> {
    for (name, x) in values {
        if !x.is_finite() {
            bail!("the result `{name}` is {x}: the inputs overflow floating point");
        }
    }
    Ok(())
}

/// The pose of `--at` and `--rpy-deg`, home's where not given.
fn pose_of(model: &Model, at: &Option<String>, rpy_deg: &Option<String>) -> Result<Pose> {
    let home = model.home();
    let position = match at {
        Some(t) => Vector3::from(numbers::<3>("--at", t, "_m")?),
        None => home.position_m,
    };
    let rpy = match rpy_deg {
        Some(t) => Vector3::from(numbers::<3>("--rpy-deg", t, "_deg")?.map(f64::to_radians)),
        None => home.rpy_rad(),
    };
    Ok(Pose::from_rpy(position, rpy))
}

/// The finest relative accuracy of the workspace's volume accepted: the
/// adaptive quadrature's cost grows about fourfold a decade below 1e-6
/// (at 1e-8 on two cores: 5.9 s for the flight simulator, 16.5 s for the
/// HexaSlide, 30.9 s for the Hexaglide), so a finer one would run for
/// minutes to hours.
const MIN_VOLUME_TOLERANCE: f64 = 1e-8;

/// Run `workspace`.
pub fn workspace(args: &WorkspaceArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let pose = pose_of(&model, &args.at, &args.rpy_deg)?;
    let tol = args.volume_tolerance;
    if !(tol.is_finite() && (MIN_VOLUME_TOLERANCE..1.0).contains(&tol)) {
        bail!(
            "--volume-tolerance {tol:e}: expected a relative accuracy from {MIN_VOLUME_TOLERANCE:e} to below 1, such as 1e-4: {}",
            if tol > 0.0 && tol < MIN_VOLUME_TOLERANCE {
                // each decade costs about four times the one before
                let seconds = 31.0 * 4f64.powf((MIN_VOLUME_TOLERANCE / tol).log10());
                format!(
                    "{tol:e} would take up to about {} on the shipped models (1e-8 takes 6 to 31 s on two cores, each decade below about four times as long)",
                    if seconds < 3600.0 { format!("{:.0} s", seconds) } else { format!("{:.1} h", seconds / 3600.0) }
                )
            } else {
                "a share of the volume".to_string()
            }
        );
    }
    let direction = match &args.direction {
        Some(t) => {
            let d = Vector3::from(numbers::<3>("--direction", t, "")?);
            if d.amax() == 0.0 {
                bail!("--direction {t}: expected a direction, not zero");
            }
            // scaled to its largest component first, so that the norm of
            // large components does not overflow
            Some((d / d.amax()).normalize())
        }
        None => None,
    };
    // the first Ctrl-C gives the volume up
    let f = match workspace_figures(&model, &pose, tol, direction, &crate::INTERRUPT) {
        Err(hexapod_report::design::FiguresError::Interrupted) => {
            crate::output::warn("hexapod: interrupted while integrating the workspace's volume");
            return Ok(Outcome::Interrupted);
        }
        other => other?,
    };
    ensure_finite(
        Axis::ALL
            .iter()
            .flat_map(|a| f.travel[a.key()].map(|x| ("travel", x)))
            .chain([
                ("largest_cube_half_side_m", f.largest_cube_half_side_m),
                ("largest_tilt_cone_rad", f.largest_tilt_cone_rad),
                ("volume_m3", f.volume_m3),
                ("inverse_condition", f.inverse_condition),
            ]),
    )?;
    let mut plots = Vec::new();
    if let Some(dir) = &args.out {
        plots = hexapod_report::design::plots::write_workspace(&model, &pose, &f, dir)?;
        let text = serde_json::to_string_pretty(&f).expect("figures serialize");
        hexapod_report::write_file(&dir.join("workspace.json"), (text + "\n").as_bytes())?;
    }
    if args.json {
        crate::output::line(serde_json::to_string(&f).expect("figures serialize"))?;
        return Ok(Outcome::Success);
    }
    let r = pose.rpy_rad();
    crate::output::line(format_args!(
        "{}: travel from [{:.4}, {:.4}, {:.4}] m, rpy [{:.2}, {:.2}, {:.2}]° to the first limit, each axis alone",
        model.name(),
        pose.position_m.x,
        pose.position_m.y,
        pose.position_m.z,
        r.x.to_degrees() + 0.0,
        r.y.to_degrees() + 0.0,
        r.z.to_degrees() + 0.0
    ))?;
    for (k, axis) in Axis::ALL.iter().enumerate() {
        let [lo, hi] = f.travel[axis.key()];
        let [llo, lhi] = &f.travel_limits[axis.key()];
        let [minus, plus] = f.parallel_singularity_distance[axis.key()];
        let unit = if k >= 3 { "rad" } else { "m" };
        let show =
            |d: Option<f64>| d.map_or_else(|| "none".to_string(), |d| format!("{:.6}", d.abs()));
        crate::output::line(format_args!(
            "  {:<9} {:>11.6} … {:<11.6} {unit:<3}  ({llo} / {lhi});  singular at −{} / +{} {unit}",
            axis.key(),
            lo,
            hi,
            show(minus),
            show(plus)
        ))?;
    }
    if let Some(along) = &f.parallel_singularity_along {
        crate::output::line(format_args!(
            "  along {}: nearest parallel singularity {}",
            along["direction"],
            along["distance_m"]
                .as_f64()
                .map_or_else(|| "none within 3 m".to_string(), |d| format!("at {d:.6} m"))
        ))?;
    }
    crate::output::line(format_args!(
        "  largest cube about the pose: ±{:.6} m ({}); largest tilt cone: {:.4}° (narrowest towards azimuth {:.1}°, {})",
        f.largest_cube_half_side_m,
        f.largest_cube_limit,
        f.largest_tilt_cone_rad.to_degrees(),
        f.largest_tilt_cone_azimuth_rad.to_degrees(),
        f.largest_tilt_cone_limit
    ))?;
    let pieces = if f.volume_pieces > 1 {
        format!(
            "; the piece that holds the pose, of {} with {:.6} m³ in all",
            f.volume_pieces, f.volume_all_pieces_m3
        )
    } else {
        String::new()
    };
    crate::output::line(format_args!(
        "  constant-orientation workspace at this orientation: {:.6} m³ (to {tol:e}, in {:.3} s{pieces})",
        f.volume_m3, f.volume_seconds
    ))?;
    crate::output::line(format_args!(
        "  Jacobian: smallest over largest singular value {:.4} (rotations scaled by {:.4} m)",
        f.inverse_condition,
        model.characteristic_length_m()
    ))?;
    if let Some(dir) = &args.out {
        crate::output::line(format_args!(
            "  {} pictures and workspace.json in {}",
            plots.len(),
            dir.display()
        ))?;
    }
    Ok(Outcome::Success)
}

/// Run `sizing`.
pub fn sizing(args: &SizingArgs) -> Result<Outcome> {
    if super::is_scenario(&args.file)? {
        return scenario_sizing(args);
    }
    let model = super::load(&args.file)?;
    let pose = pose_of(&model, &args.at, &args.rpy_deg)?;
    let half = TaskVector::from(numbers::<6>("--acceleration", &args.acceleration, "_m_s2")?);
    if half.iter().any(|x| *x < 0.0) {
        bail!("--acceleration {}: half-widths are ≥ 0", args.acceleration);
    }
    let twist = TaskVector::from(numbers::<6>("--velocity", &args.velocity, "_m_s")?);
    let mut data = model.make_data();
    let sign = home_sign(&model, &mut data);
    if let Some(limit) = limit_at(&model, &mut data, &pose, sign) {
        bail!("the pose is not feasible: {limit}");
    }
    let peaks = peak_forces(
        &model,
        &mut data,
        &pose,
        &twist,
        &TaskVector::zeros(),
        &half,
    )?;
    ensure_finite(peaks.iter().map(|p| ("peak_force_n", p.force_n)))?;
    let velocity_box = match &args.velocity_box {
        Some(t) => {
            let s = TaskVector::from(numbers::<6>("--velocity-box", t, "_m_s")?);
            if s.iter().any(|x| *x < 0.0) {
                bail!("--velocity-box {t}: half-widths are ≥ 0");
            }
            let zero = TaskVector::zeros();
            Some(force_bounds(
                &model,
                &mut data,
                &pose,
                (&twist, &s),
                (&zero, &half),
            )?)
        }
        None => None,
    };
    if let Some(b) = &velocity_box {
        ensure_finite(b.iter().flat_map(|b| {
            [
                ("velocity_box.force_bound_n", b.force_n),
                ("velocity_box.reached_at_corners_n", b.reached_n),
            ]
        }))?;
    }
    let env = match args.envelope {
        Some(n) if !(2..=400).contains(&n) => {
            bail!("--envelope {n}: expected between 2 and 400 positions per axis")
        }
        Some(n) => Some(force_envelope(
            &model,
            &pose,
            &half,
            n,
            args.out.as_deref(),
        )?),
        None => None,
    };
    if args.json {
        let mut out = serde_json::json!({
            "model": model.name(),
            "peak_force_n": peaks.iter().map(|p| p.force_n).collect::<Vec<_>>(),
            "corner": peaks.iter().map(|p| p.corner.as_slice().to_vec()).collect::<Vec<_>>(),
            "drive_peak_force_n": model.legs().iter().map(|l| l.drive.peak_force_n()).collect::<Vec<_>>(),
        });
        if let Some(b) = &velocity_box {
            out["velocity_box"] = serde_json::json!({
                "half_widths": numbers::<6>("--velocity-box", args.velocity_box.as_deref().unwrap_or(""), "_m_s")?,
                "force_bound_n": b.iter().map(|b| b.force_n).collect::<Vec<_>>(),
                "reached_at_corners_n": b.iter().map(|b| b.reached_n).collect::<Vec<_>>(),
            });
        }
        if let Some(e) = &env {
            out["envelope"] = e.clone();
        }
        crate::output::line(out)?;
        return Ok(interrupted(&env));
    }
    crate::output::line(format_args!(
        "{}: worst-case actuator force over accelerations ±[{}] (m/s², rad/s²) at twist [{}]",
        model.name(),
        args.acceleration,
        args.velocity
    ))?;
    for (i, p) in peaks.iter().enumerate() {
        let f = model.legs()[i].drive.peak_force_n();
        crate::output::line(format_args!(
            "  leg {}: {:>10.1} N ({:>5.1} % of the drive's {:.0} N) at [{}]",
            i + 1,
            p.force_n,
            100.0 * p.force_n / f,
            f,
            p.corner
                .iter()
                .map(|x| format!("{x:+.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        ))?;
    }
    if let Some(b) = &velocity_box {
        crate::output::line(format_args!(
            "  with twists ±[{}] about it too (bound / largest at a corner of the velocity box):",
            args.velocity_box.as_deref().unwrap_or("")
        ))?;
        for (i, b) in b.iter().enumerate() {
            crate::output::line(format_args!(
                "  leg {}: ≤ {:>10.1} N, {:>10.1} N reached",
                i + 1,
                b.force_n,
                b.reached_n
            ))?;
        }
    }
    if let Some(e) = &env {
        let n = |k: &str| {
            e[k].as_f64()
                .map_or_else(|| "–".to_string(), |x| format!("{x:.0}"))
        };
        crate::output::line(format_args!(
            "  envelope over {} feasible of {} positions in {:.3} s: the largest of the six forces is {} N at the median position, {} N at the 90th percentile, {} N at the 99th",
            e["feasible"],
            e["positions"],
            e["seconds"].as_f64().unwrap_or(0.0),
            n("largest_of_six_median_n"),
            n("largest_of_six_p90_n"),
            n("largest_of_six_p99_n"),
        ))?;
        crate::output::line(format_args!(
            "  and at worst, per leg [{}] N",
            e["peak_force_n"]
                .as_array()
                .map(|a| a
                    .iter()
                    .map(|x| format!("{:.0}", x.as_f64().unwrap_or(f64::NAN)))
                    .collect::<Vec<_>>()
                    .join(", "))
                .unwrap_or_default()
        ))?;
    }
    Ok(interrupted(&env))
}

/// Interrupted when the envelope stopped at a Ctrl-C (its figures are of
/// the positions it reached, and say so).
fn interrupted(env: &Option<serde_json::Value>) -> Outcome {
    match env {
        Some(e) if e["interrupted"].as_bool() == Some(true) => {
            crate::output::warn(format_args!(
                "hexapod: interrupted: the envelope is of {} of {} positions",
                e["evaluated"], e["positions"]
            ));
            Outcome::Interrupted
        }
        _ => Outcome::Success,
    }
}

/// The envelope of the worst-case forces at rest over an `n³` grid of
/// positions in the box of the feasible positions at `pose`'s orientation
/// (every piece), with its map drawn into `out` when given.
fn force_envelope(
    model: &Model,
    pose: &Pose,
    half: &TaskVector,
    n: usize,
    out: Option<&std::path::Path>,
) -> Result<serde_json::Value> {
    let mut data = model.make_data();
    let Some(b) =
        hexapod_core::analysis::volume::feasible_bounds(model, &mut data, &pose.rotation, 48)
    else {
        bail!("no position is feasible at this orientation");
    };
    let at = |k: usize, i: usize| b.min[k] + (b.max[k] - b.min[k]) * (i as f64 + 0.5) / n as f64;
    let mut poses = Vec::with_capacity(n * n * n);
    for iz in 0..n {
        for iy in 0..n {
            for ix in 0..n {
                poses.push(Pose {
                    position_m: Vector3::new(at(0, ix), at(1, iy), at(2, iz)),
                    rotation: pose.rotation,
                });
            }
        }
    }
    let sign = home_sign(model, &mut data);
    let feasible = |d: &mut hexapod_core::Data, p: &Pose| limit_at(model, d, p, sign).is_none();
    let threads = std::thread::available_parallelism().map_or(1, |c| c.get());
    let clock = std::time::Instant::now();
    // the first Ctrl-C stops it: the envelope of the positions reached
    let e = envelope(model, &poses, half, threads, &feasible, &crate::INTERRUPT);
    let seconds = clock.elapsed().as_secs_f64();
    let mut sorted: Vec<f64> = e
        .per_pose_n
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let feasible_count = sorted.len();
    sorted.sort_by(f64::total_cmp);
    // near a singularity the worst case grows without bound: the spread
    // over the positions says how much of the workspace a drive covers
    let quantile = |q: f64| -> Option<f64> {
        (!sorted.is_empty()).then(|| sorted[((sorted.len() - 1) as f64 * q).round() as usize])
    };
    // the map: per x–y column, the largest over z
    let mut map = vec![f64::NAN; n * n];
    for (k, v) in e.per_pose_n.iter().enumerate() {
        let cell = k % (n * n);
        if v.is_finite() {
            map[cell] = if map[cell].is_finite() {
                map[cell].max(*v)
            } else {
                *v
            };
        }
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create '{}'", dir.display()))?;
        hexapod_report::design::plots::envelope_svg(
            &format!("{}: largest worst-case force over z", model.name()),
            ((b.min.x, b.max.x), (b.min.y, b.max.y)),
            n,
            &map,
            &dir.join("envelope.svg"),
        )?;
    }
    Ok(serde_json::json!({
        "positions": poses.len(),
        "evaluated": e.evaluated,
        "interrupted": e.evaluated < poses.len(),
        "feasible": feasible_count,
        "seconds": seconds,
        "peak_force_n": e.peak_force_n,
        "largest_of_six_median_n": quantile(0.5),
        "largest_of_six_p90_n": quantile(0.9),
        "largest_of_six_p99_n": quantile(0.99),
        "position_m": e.at.iter().map(|&k| {
            let p = poses[k].position_m;
            [p.x, p.y, p.z]
        }).collect::<Vec<_>>(),
    }))
}

fn scenario_sizing(args: &SizingArgs) -> Result<Outcome> {
    let scenario = hexapod_sim::Scenario::load(&args.file)?;
    let needs = hexapod_sim::sizing::reference_needs(&scenario)?;
    if args.json {
        crate::output::line(serde_json::json!({"scenario": scenario.name, "actuators": needs}))?;
        return Ok(Outcome::Success);
    }
    crate::output::line(format_args!(
        "{}: what the reference asks of each actuator ({} s at {} Hz, inverse dynamics of the plant with friction)",
        scenario.name, scenario.duration_s, scenario.control_hz
    ))?;
    crate::output::line("  leg   peak force [N]   RMS force [N]   peak speed [m/s]   peak power [W]   F·v corner [W]   stroke [m]")?;
    for (i, n) in needs.iter().enumerate() {
        crate::output::line(format_args!(
            "  {:<4}  {:>14.1}   {:>13.1}   {:>16.4}   {:>14.1}   {:>14.1}   {:.4} … {:.4}",
            i + 1,
            n.peak_force_n,
            n.rms_force_n,
            n.peak_speed_m_s,
            n.peak_power_w,
            n.peak_force_times_peak_speed_w,
            n.stroke_m[0],
            n.stroke_m[1]
        ))?;
    }
    Ok(Outcome::Success)
}
