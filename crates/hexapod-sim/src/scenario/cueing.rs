//! `[cueing]` of a scenario file: the vehicle's motion and the law, checked
//! when the file is read; the law runs in the loop as the run's reference
//! source (`reference::CueingSource`).

use std::path::Path;

use super::error::Ck;
use super::file::CueingFile;
use super::ScenarioError;
use hexapod_cueing::evaluate::Case;
use hexapod_cueing::mpc::{MpcParams, MAX_BLOCKS};
use hexapod_cueing::optimal::{OptimalParams, OptimalWashout};
use hexapod_cueing::qp::QpSolverKind;
use hexapod_cueing::signal::Signal;
use hexapod_cueing::washout::{SecondOrder, WashoutParams};

/// The laws there are, by the name a scenario gives (`"clairvoyant"` the
/// reference that knows the vehicle's whole motion, planned before the run).
pub const LAWS: [&str; 4] = ["classical washout", "optimal washout", "mpc", "clairvoyant"];

/// The `[cueing]` tables of a scenario, each with the key its errors name
/// (`cueing`, or `cueing[k]` in a list).
pub(crate) fn tables(
    ck: &Ck,
    value: &toml::Value,
) -> Result<Vec<(String, CueingFile)>, ScenarioError> {
    let read = |key: String, v: &toml::Value| -> Result<(String, CueingFile), ScenarioError> {
        let c: CueingFile = v.clone().try_into().map_err(|e: toml::de::Error| {
            ck.invalid(
                &key,
                e.message().trim(),
                "a cueing table (`docs/scenario-format.md`)",
            )
        })?;
        Ok((key, c))
    };
    match value {
        toml::Value::Table(_) => Ok(vec![read("cueing".into(), value)?]),
        toml::Value::Array(list) if !list.is_empty() => list
            .iter()
            .enumerate()
            .map(|(k, v)| read(format!("cueing[{k}]"), v))
            .collect(),
        other => Err(ck.invalid(
            "cueing",
            other.type_str(),
            "one [cueing] table or a non-empty [[cueing]] list",
        )),
    }
}

/// The law `c` describes, checked, not yet run; `key` names its table.
pub(crate) fn plan(
    ck: &Ck,
    key: &str,
    c: &CueingFile,
    scenario_path: &Path,
) -> Result<CueingSpec, ScenarioError> {
    if !LAWS.contains(&c.law.as_str()) {
        return Err(ck.invalid(
            &format!("{key}.law"),
            format!("\"{}\"", c.law),
            &format!("one of {}", LAWS.map(|l| format!("\"{l}\"")).join(", ")),
        ));
    }
    let rate_hz = ck.positive(&format!("{key}.rate_hz"), c.rate_hz.unwrap_or(100.0))?;
    let signal = signal(ck, key, c, scenario_path)?;
    let washout = washout(ck, key, c)?;
    let mpc = if c.law == "mpc" {
        Some(mpc(ck, key, c, rate_hz)?)
    } else {
        None
    };
    let optimal = if c.law == "optimal washout" {
        Some(optimal(ck, key, c, rate_hz)?)
    } else {
        None
    };
    let head_m = match c.head_m {
        Some(h) => {
            let v = ck.vector3(&format!("{key}.head_m"), h)?;
            if v.norm() > 3.0 {
                return Err(ck.invalid(
                    &format!("{key}.head_m"),
                    format!("{h:?}"),
                    "the head within 3 m of the platform's origin",
                ));
            }
            v
        }
        None => nalgebra::Vector3::zeros(),
    };
    Ok(CueingSpec {
        label: c.label.clone().unwrap_or_else(|| c.law.clone()),
        head_m,
        law: c.law.clone(),
        rate_hz,
        signal,
        washout,
        mpc,
        optimal,
    })
}

fn mpc(ck: &Ck, key: &str, c: &CueingFile, rate_hz: f64) -> Result<MpcParams, ScenarioError> {
    let f = &c.mpc;
    let mut p = MpcParams::default();
    let k = |name: &str| format!("{key}.mpc.{name}");
    let pos = |name: &str, v: Option<f64>, default: f64| match v {
        Some(v) => ck.positive(&k(name), v),
        None => Ok(default),
    };
    let non_neg = |name: &str, v: Option<f64>, default: f64| match v {
        Some(v) => ck.non_negative(&k(name), v),
        None => Ok(default),
    };
    p.horizon_s = pos("horizon_s", f.horizon_s, p.horizon_s)?;
    if let Some(b) = f.blocks {
        if !(2..=MAX_BLOCKS as i64).contains(&b) {
            return Err(ck.invalid(
                &k("blocks"),
                b,
                &format!("a whole number from 2 to {MAX_BLOCKS}"),
            ));
        }
        p.blocks = b as usize;
    }
    if p.horizon_s < 2.0 || p.horizon_s <= p.blocks as f64 / rate_hz {
        return Err(ck.invalid(
            &k("horizon_s"),
            p.horizon_s,
            "at least 2 s, and longer than one step per block",
        ));
    }
    p.force_scale = pos("force_scale", f.force_scale, p.force_scale)?;
    p.force_weight = non_neg("force_weight", f.force_weight, p.force_weight)?;
    p.rate_weight = non_neg("rate_weight", f.rate_weight, p.rate_weight)?;
    p.yaw_rate_weight = non_neg("yaw_rate_weight", f.yaw_rate_weight, p.yaw_rate_weight)?;
    p.position_weight = non_neg("position_weight", f.position_weight, p.position_weight)?;
    p.angle_weight = non_neg("angle_weight", f.angle_weight, p.angle_weight)?;
    p.velocity_weight = non_neg("velocity_weight", f.velocity_weight, p.velocity_weight)?;
    p.acceleration_weight = pos(
        "acceleration_weight",
        f.acceleration_weight,
        p.acceleration_weight,
    )?;
    p.jerk_weight = non_neg("jerk_weight", f.jerk_weight, p.jerk_weight)?;
    p.false_cue_weight = non_neg("false_cue_weight", f.false_cue_weight, p.false_cue_weight)?;
    p.horizon_decay_s = pos("horizon_decay_s", f.horizon_decay_s, p.horizon_decay_s)?;
    let q = &mut p.prediction;
    q.decay_s = pos("prediction_decay_s", f.prediction_decay_s, q.decay_s)?;
    q.trend_horizon_s = non_neg("trend_horizon_s", f.trend_horizon_s, q.trend_horizon_s)?;
    q.trend_filter_s = non_neg("trend_filter_s", f.trend_filter_s, q.trend_filter_s)?;
    q.jump_jerk_m_s3 = pos("jump_jerk_m_s3", f.jump_jerk_m_s3, q.jump_jerk_m_s3)?;
    q.steady_jerk_m_s3 = non_neg("steady_jerk_m_s3", f.steady_jerk_m_s3, q.steady_jerk_m_s3)?;
    q.steady_hold_s = pos("steady_hold_s", f.steady_hold_s, q.steady_hold_s)?;
    q.oscillation_memory_s = non_neg(
        "oscillation_memory_s",
        f.oscillation_memory_s,
        q.oscillation_memory_s,
    )?;
    q.oscillation_fit = pos("oscillation_fit", f.oscillation_fit, q.oscillation_fit)?;
    p.tilt_rate_limit_rad_s = pos(
        "tilt_rate_limit_deg_s",
        f.tilt_rate_limit_deg_s,
        p.tilt_rate_limit_rad_s.to_degrees(),
    )?
    .to_radians();
    p.leg_margin_m = non_neg("leg_margin_m", f.leg_margin_m, p.leg_margin_m)?;
    p.leg_speed_max_m_s = pos(
        "leg_speed_max_m_s",
        f.leg_speed_max_m_s,
        p.leg_speed_max_m_s,
    )?;
    p.leg_brake_m_s2 = pos("leg_brake_m_s2", f.leg_brake_m_s2, p.leg_brake_m_s2)?;
    p.slack_weight = pos("slack_weight", f.slack_weight, p.slack_weight)?;
    if let Some(n) = f.max_iterations {
        if !(1..=100_000).contains(&n) {
            return Err(ck.invalid(&k("max_iterations"), n, "a whole number from 1 to 100000"));
        }
        p.max_iterations = n as u32;
    }
    p.time_budget_s = non_neg("time_budget_s", f.time_budget_s, p.time_budget_s)?;
    p.stale_plan_s = non_neg("stale_plan_s", f.stale_plan_s, p.stale_plan_s)?;
    if let Some(name) = &f.solver {
        p.solver = match name.as_str() {
            "clarabel" => QpSolverKind::Clarabel,
            "osqp" => QpSolverKind::Osqp,
            other => {
                return Err(ck.invalid(
                    &k("solver"),
                    format!("\"{other}\""),
                    "\"clarabel\" or \"osqp\"",
                ))
            }
        };
        if !p.solver.available() {
            return Err(ck.invalid(
                &k("solver"),
                format!("\"{name}\""),
                "a solver in this build (\"osqp\" needs hexapod built with the `osqp` feature)",
            ));
        }
    }
    // named here, by its key, before the MPC would refuse it
    // (`MpcError::FalseCuesWithOsqp`)
    if p.solver == QpSolverKind::Osqp && p.false_cue_weight > 0.0 {
        return Err(ck.invalid(
            &k("false_cue_weight"),
            p.false_cue_weight,
            "0 with \"osqp\" (OSQP does not hold the false-cue price; use \"clarabel\" to price false cues)",
        ));
    }
    Ok(p)
}

fn optimal(
    ck: &Ck,
    key: &str,
    c: &CueingFile,
    rate_hz: f64,
) -> Result<OptimalParams, ScenarioError> {
    let f = &c.optimal;
    let mut p = OptimalParams::default();
    let pos = |name: &str, v: Option<f64>, default: f64| match v {
        Some(v) => ck.positive(&format!("{key}.optimal.{name}"), v),
        None => Ok(default),
    };
    p.force_scale = pos("force_scale", f.force_scale, p.force_scale)?;
    p.rate_scale = pos("rate_scale", f.rate_scale, p.rate_scale)?;
    p.force_weight = pos("force_weight", f.force_weight, p.force_weight)?;
    p.rate_weight = pos("rate_weight", f.rate_weight, p.rate_weight)?;
    p.position_weight = pos("position_weight", f.position_weight, p.position_weight)?;
    p.velocity_weight = pos("velocity_weight", f.velocity_weight, p.velocity_weight)?;
    p.angle_weight = pos("angle_weight", f.angle_weight, p.angle_weight)?;
    p.acceleration_weight = pos(
        "acceleration_weight",
        f.acceleration_weight,
        p.acceleration_weight,
    )?;
    p.angular_rate_weight = pos(
        "angular_rate_weight",
        f.angular_rate_weight,
        p.angular_rate_weight,
    )?;
    p.input_bandwidth_rad_s = pos(
        "input_bandwidth_rad_s",
        f.input_bandwidth_rad_s,
        p.input_bandwidth_rad_s,
    )?;
    p.tilt_rate_limit_rad_s = pos(
        "tilt_rate_limit_deg_s",
        f.tilt_rate_limit_deg_s,
        p.tilt_rate_limit_rad_s.to_degrees(),
    )?
    .to_radians();
    // the filters are computed now, so that a tuning without them is an
    // error of the file rather than of the run
    OptimalWashout::new(p, 1.0 / rate_hz).map_err(|e| {
        ck.invalid(
            &format!("{key}.optimal"),
            e.to_string(),
            "weights whose regulator exists and is stable",
        )
    })?;
    Ok(p)
}

fn signal(
    ck: &Ck,
    key: &str,
    c: &CueingFile,
    scenario_path: &Path,
) -> Result<Signal, ScenarioError> {
    let s = &c.signal;
    let need = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        let v = v.ok_or_else(|| {
            ck.invalid(
                &format!("{key}.signal.{name}"),
                "missing",
                &format!("a number for a signal of kind \"{}\"", s.kind),
            )
        })?;
        ck.finite(&format!("{key}.signal.{name}"), v)
    };
    Ok(match s.kind.as_str() {
        "step" => Signal::Step {
            axis: match s.axis.as_deref().unwrap_or("x") {
                "x" => 0,
                "y" => 1,
                other => {
                    return Err(ck.invalid(
                        &format!("{key}.signal.axis"),
                        format!("\"{other}\""),
                        "\"x\" (surge) or \"y\" (sway)",
                    ))
                }
            },
            amplitude_m_s2: need("amplitude_m_s2", s.amplitude_m_s2)?,
            at_s: need("start_s", s.start_s)?,
        },
        "trapezoid" => Signal::Trapezoid {
            amplitude_m_s2: need("amplitude_m_s2", s.amplitude_m_s2)?,
            at_s: need("start_s", s.start_s)?,
            ramp_s: ck.positive(&format!("{key}.signal.ramp_s"), need("ramp_s", s.ramp_s)?)?,
            hold_s: ck.non_negative(&format!("{key}.signal.hold_s"), need("hold_s", s.hold_s)?)?,
        },
        "sines" => {
            let terms = s.terms.as_ref().filter(|t| !t.is_empty()).ok_or_else(|| {
                ck.invalid(
                    &format!("{key}.signal.terms"),
                    "missing",
                    "a list of [amplitude m/s², frequency Hz, phase rad]",
                )
            })?;
            let mut out = Vec::with_capacity(terms.len());
            for (k, t) in terms.iter().enumerate() {
                let t = ck.array(&format!("{key}.signal.terms[{k}]"), *t)?;
                ck.positive(&format!("{key}.signal.terms[{k}][1]"), t[1])?;
                out.push((t[0], t[1], t[2]));
            }
            Signal::Sines { terms: out }
        }
        "takeoff" => Signal::Takeoff {
            at_s: need("start_s", s.start_s)?,
        },
        "coordinated-turn" => Signal::CoordinatedTurn {
            at_s: need("start_s", s.start_s)?,
        },
        "lane-change" => Signal::LaneChange {
            at_s: need("start_s", s.start_s)?,
        },
        "braking" => Signal::Braking {
            at_s: need("start_s", s.start_s)?,
        },
        "csv" => {
            let file = s.file.as_ref().ok_or_else(|| {
                ck.invalid(
                    &format!("{key}.signal.file"),
                    "missing",
                    "a CSV file of the vehicle's motion",
                )
            })?;
            let path = scenario_path
                .parent()
                .unwrap_or_else(|| Path::new("."))
                .join(file);
            Signal::read_csv(&path).map_err(|e| {
                ck.invalid(
                    &format!("{key}.signal.file"),
                    format!("\"{file}\": {e}"),
                    "a readable CSV of the vehicle's motion",
                )
            })?
        }
        other => {
            return Err(ck.invalid(
                &format!("{key}.signal.kind"),
                format!("\"{other}\""),
                "\"step\", \"trapezoid\", \"sines\", \"takeoff\", \"coordinated-turn\", \"lane-change\", \"braking\" or \"csv\"",
            ))
        }
    })
}

fn washout(ck: &Ck, key: &str, c: &CueingFile) -> Result<WashoutParams, ScenarioError> {
    let w = &c.washout;
    let mut p = WashoutParams::default();
    let pos = |name: &str, v: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
        match v {
            Some(v) => ck.positive(&format!("{key}.washout.{name}"), v),
            None => Ok(default),
        }
    };
    p.force_scale = pos("force_scale", w.force_scale, p.force_scale)?;
    p.rate_scale = pos("rate_scale", w.rate_scale, p.rate_scale)?;
    // a second-order section: `<name>_omega_rad_s` and `<name>_zeta`
    let section = |name: &str, omega: Option<f64>, zeta: Option<f64>, d: SecondOrder| {
        Ok::<_, ScenarioError>(SecondOrder {
            omega_rad_s: pos(&format!("{name}_omega_rad_s"), omega, d.omega_rad_s)?,
            zeta: pos(&format!("{name}_zeta"), zeta, d.zeta)?,
        })
    };
    p.translation = [section(
        "translation",
        w.translation_omega_rad_s,
        w.translation_zeta,
        p.translation[0],
    )?; 3];
    p.translation_break_rad_s = [pos(
        "translation_break_rad_s",
        w.translation_break_rad_s,
        p.translation_break_rad_s[0],
    )?; 3];
    p.tilt = section("tilt", w.tilt_omega_rad_s, w.tilt_zeta, p.tilt)?;
    p.tilt_rate_limit_rad_s = pos(
        "tilt_rate_limit_deg_s",
        w.tilt_rate_limit_deg_s,
        p.tilt_rate_limit_rad_s.to_degrees(),
    )?
    .to_radians();
    p.rotation = [section(
        "rotation",
        w.rotation_omega_rad_s,
        w.rotation_zeta,
        p.rotation[0],
    )?; 3];
    Ok(p)
}

/// A scenario's cueing: the vehicle's motion and the law, checked; the
/// law runs in the loop (`reference::CueingSource`), what it did is the
/// run's (`Outcome::cueing`).
#[derive(Debug, Clone, PartialEq)]
pub struct CueingSpec {
    /// The run's name (the `label` key, else the law's).
    pub label: String,
    /// The law's name, as the scenario gives it (`"classical washout"`,
    /// `"optimal washout"`, `"mpc"`, `"clairvoyant"`).
    pub law: String,
    /// Its rate [Hz].
    pub rate_hz: f64,
    /// The vehicle's motion at the head.
    pub signal: Signal,
    /// The pilot's head in {P} [m] (where the motion is felt).
    pub head_m: nalgebra::Vector3<f64>,
    /// The washout's tuning (the MPC's fall-back too).
    pub washout: WashoutParams,
    /// The MPC's tuning, for the law `"mpc"`.
    pub mpc: Option<MpcParams>,
    /// The optimal washout's tuning, for the law `"optimal washout"`.
    pub optimal: Option<OptimalParams>,
}

/// Every `cueing-*.toml` of folder `dir`, read, in the order of their names.
pub fn cueing_scenarios(
    dir: &std::path::Path,
) -> Result<Vec<super::Scenario>, super::ScenarioError> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|source| super::ScenarioError::Io {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("cueing-") && n.ends_with(".toml"))
        })
        .collect();
    files.sort();
    files.iter().map(super::Scenario::load).collect()
}

/// The eleven signals of the shipped cueing scenarios, as the scenarios
/// give them (for the search; the scenarios are the reference).
pub fn shipped_cases(scenarios: &[super::Scenario]) -> Vec<Case> {
    scenarios
        .iter()
        .filter_map(|s| {
            s.cueing.as_ref().map(|c| Case {
                name: s.name.clone(),
                signal: c.signal.clone(),
                duration_s: s.duration_s,
            })
        })
        .collect()
}
