//! `hexapod workspace` and `hexapod sizing`: design analysis from the
//! command line (`docs/design-analysis.md`).

use anyhow::{bail, Context, Result};
use hexapod_core::analysis::singularity::{distance_along, inverse_condition};
use hexapod_core::analysis::sizing::peak_forces;
use hexapod_core::analysis::travel::{travel, Axis};
use hexapod_core::analysis::{home_sign, limit_at};
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::Vector3;

use crate::args::{SizingArgs, WorkspaceArgs};
use crate::Outcome;

/// `N` comma-separated finite numbers given to `flag`.
fn numbers<const N: usize>(flag: &str, text: &str) -> Result<[f64; N]> {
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
    }
    Ok(out)
}

/// The pose of `--at` and `--rpy-deg`, home's where not given.
fn pose_of(model: &Model, at: &Option<String>, rpy_deg: &Option<String>) -> Result<Pose> {
    let home = model.home();
    let position = match at {
        Some(t) => Vector3::from(numbers::<3>("--at", t)?),
        None => home.position_m,
    };
    let rpy = match rpy_deg {
        Some(t) => Vector3::from(numbers::<3>("--rpy-deg", t)?.map(f64::to_radians)),
        None => home.rpy_rad(),
    };
    Ok(Pose::from_rpy(position, rpy))
}

/// Run `workspace`.
pub fn workspace(args: &WorkspaceArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let pose = pose_of(&model, &args.at, &args.rpy_deg)?;
    let mut data = model.make_data();
    let sign = home_sign(&model, &mut data);
    if let Some(limit) = limit_at(&model, &mut data, &pose, sign) {
        bail!("the pose is not feasible: {limit}");
    }
    let condition = inverse_condition(&data, model.characteristic_length_m());
    let tol = args.volume_tolerance;
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        bail!(
            "--volume-tolerance {tol}: expected a relative accuracy between 0 and 1, such as 1e-4"
        );
    }
    let clock = std::time::Instant::now();
    let volume = hexapod_core::analysis::volume::volume(&model, &mut data, &pose.rotation, tol);
    let volume_s = clock.elapsed().as_secs_f64();
    let mut travel_json = serde_json::Map::new();
    let mut limits_json = serde_json::Map::new();
    let mut singular_json = serde_json::Map::new();
    let mut lines = Vec::new();
    for (k, axis) in Axis::ALL.iter().enumerate() {
        let [lo, hi] = travel(&model, &mut data, &pose, *axis);
        let name = |l: &Option<hexapod_core::analysis::Limit>| {
            l.map_or_else(|| "none within reach".to_string(), |l| l.to_string())
        };
        travel_json.insert(axis.key().into(), serde_json::json!([lo.at, hi.at]));
        limits_json.insert(
            axis.key().into(),
            serde_json::json!([name(&lo.limit), name(&hi.limit)]),
        );
        let mut dir = Vector3::zeros();
        dir[k % 3] = 1.0;
        let rotation = k >= 3;
        let reach = if rotation { std::f64::consts::PI } else { 3.0 };
        let minus = distance_along(&model, &mut data, &pose, &-dir, rotation, reach);
        let plus = distance_along(&model, &mut data, &pose, &dir, rotation, reach);
        singular_json.insert(
            axis.key().into(),
            serde_json::json!([minus.map(|d| -d), plus]),
        );
        let unit = if rotation { "rad" } else { "m" };
        let show = |d: Option<f64>| d.map_or_else(|| "none".to_string(), |d| format!("{d:.6}"));
        lines.push(format!(
            "  {:<9} {:>11.6} … {:<11.6} {unit:<3}  ({} / {});  singular at −{} / +{} {unit}",
            axis.key(),
            lo.at,
            hi.at,
            name(&lo.limit),
            name(&hi.limit),
            show(minus),
            show(plus)
        ));
    }
    if args.json {
        let p = pose.position_m;
        let r = pose.rpy_rad();
        let out = serde_json::json!({
            "model": model.name(),
            "pose": {"position_m": [p.x, p.y, p.z], "rpy_rad": [r.x, r.y, r.z]},
            "travel": travel_json,
            "travel_limits": limits_json,
            "parallel_singularity_distance": singular_json,
            "inverse_condition": condition,
            "volume_m3": volume,
            "volume_relative_tolerance": tol,
            "characteristic_length_m": model.characteristic_length_m(),
        });
        crate::output::line(out)?;
        return Ok(Outcome::Success);
    }
    crate::output::line(format_args!(
        "{}: travel from [{:.4}, {:.4}, {:.4}] m, rpy [{:.2}, {:.2}, {:.2}]° to the first limit, each axis alone",
        model.name(),
        pose.position_m.x,
        pose.position_m.y,
        pose.position_m.z,
        pose.rpy_rad().x.to_degrees(),
        pose.rpy_rad().y.to_degrees(),
        pose.rpy_rad().z.to_degrees()
    ))?;
    for l in lines {
        crate::output::line(l)?;
    }
    crate::output::line(format_args!(
        "  constant-orientation workspace at this orientation: {volume:.6} m³ (to {tol:e}, in {:.3} s)",
        volume_s
    ))?;
    crate::output::line(format_args!(
        "  Jacobian: smallest over largest singular value {condition:.4} (rotations scaled by {:.4} m)",
        model.characteristic_length_m()
    ))?;
    Ok(Outcome::Success)
}

/// Whether `path` is a scenario file (it names a model).
fn is_scenario(path: &std::path::Path) -> Result<bool> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read '{}'", path.display()))?;
    let table: toml::Table = match toml::from_str(&text) {
        Ok(t) => t,
        // not TOML at all: let the model reader say what is wrong
        Err(_) => return Ok(false),
    };
    Ok(table.contains_key("model"))
}

/// Run `sizing`.
pub fn sizing(args: &SizingArgs) -> Result<Outcome> {
    if is_scenario(&args.file)? {
        return scenario_sizing(args);
    }
    let model = super::load(&args.file)?;
    let pose = pose_of(&model, &args.at, &args.rpy_deg)?;
    let half = TaskVector::from(numbers::<6>("--acceleration", &args.acceleration)?);
    if half.iter().any(|x| *x < 0.0) {
        bail!("--acceleration {}: half-widths are ≥ 0", args.acceleration);
    }
    let twist = TaskVector::from(numbers::<6>("--velocity", &args.velocity)?);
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
    if args.json {
        let out = serde_json::json!({
            "model": model.name(),
            "peak_force_n": peaks.iter().map(|p| p.force_n).collect::<Vec<_>>(),
            "corner": peaks.iter().map(|p| p.corner.as_slice().to_vec()).collect::<Vec<_>>(),
            "drive_peak_force_n": model.legs().iter().map(|l| l.drive.peak_force_n()).collect::<Vec<_>>(),
        });
        crate::output::line(out)?;
        return Ok(Outcome::Success);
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
    Ok(Outcome::Success)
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
