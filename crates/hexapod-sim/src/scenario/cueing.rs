//! `[cueing]` of a scenario file: the vehicle's motion and the law, run at
//! the law's rate over the whole scenario when the file is read (the law
//! is open loop), its cues the knots of the reference the controller
//! follows at its own rate (`trajectory::Component::Sampled`).

use std::path::Path;

use hexapod_core::Model;
use nalgebra::Vector6;

use super::file::CueingFile;
use super::validate::Ck;
use super::ScenarioError;
use crate::cueing::signal::Signal;
use crate::cueing::washout::{ClassicalWashout, SecondOrder, WashoutParams};
use crate::cueing::CueingSpec;
use crate::trajectory::{Component, Trajectory};

/// The laws there are, by the name a scenario gives.
pub const LAWS: [&str; 1] = ["classical washout"];

/// The reference and the spec of `c`.
pub(crate) fn cueing(
    ck: &Ck,
    c: &CueingFile,
    model: &Model,
    duration_s: f64,
    scenario_path: &Path,
) -> Result<(Trajectory, CueingSpec), ScenarioError> {
    if !LAWS.contains(&c.law.as_str()) {
        return Err(ck.invalid(
            "cueing.law",
            format!("\"{}\"", c.law),
            &format!("one of {}", LAWS.map(|l| format!("\"{l}\"")).join(", ")),
        ));
    }
    let rate_hz = ck.positive("cueing.rate_hz", c.rate_hz.unwrap_or(100.0))?;
    let signal = signal(ck, c, scenario_path)?;
    let washout = washout(ck, c)?;
    let h = 1.0 / rate_hz;
    let mut law = ClassicalWashout::new(washout, h);
    let steps = (duration_s * rate_hz).ceil() as usize;
    let mut knots = Vec::with_capacity(steps + 1);
    let mut step_times_s = Vec::with_capacity(steps + 1);
    let mut tilt_rate_max: f64 = 0.0;
    for k in 0..=steps {
        let m = signal.at(k as f64 * h);
        let clock = std::time::Instant::now();
        let cue = law.step(&m.force_m_s2, &m.rate_rad_s);
        step_times_s.push(clock.elapsed().as_secs_f64());
        tilt_rate_max = tilt_rate_max
            .max(cue.tilt_rate_rad_s[0].abs())
            .max(cue.tilt_rate_rad_s[1].abs());
        let join = |a: &nalgebra::Vector3<f64>, b: &nalgebra::Vector3<f64>| {
            Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
        };
        knots.push([
            join(&cue.position_m, &cue.rpy_rad),
            join(&cue.velocity_m_s, &cue.rpy_rate_rad_s),
            join(&cue.acceleration_m_s2, &cue.rpy_accel_rad_s2),
        ]);
    }
    let home = model.home();
    let rpy = home.rpy_rad();
    let p = home.position_m;
    let trajectory = Trajectory {
        base: Vector6::new(p.x, p.y, p.z, rpy.x, rpy.y, rpy.z),
        components: vec![Component::Sampled {
            start_s: 0.0,
            step_s: h,
            knots,
        }],
    };
    Ok((
        trajectory,
        CueingSpec {
            law: c.law.clone(),
            rate_hz,
            signal,
            washout,
            tilt_rate_max_rad_s: tilt_rate_max,
            step_times_s,
        },
    ))
}

fn signal(ck: &Ck, c: &CueingFile, scenario_path: &Path) -> Result<Signal, ScenarioError> {
    let s = &c.signal;
    let need = |key: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        let v = v.ok_or_else(|| {
            ck.invalid(
                &format!("cueing.signal.{key}"),
                "missing",
                &format!("a number for a signal of kind \"{}\"", s.kind),
            )
        })?;
        ck.finite(&format!("cueing.signal.{key}"), v)
    };
    Ok(match s.kind.as_str() {
        "step" => Signal::Step {
            axis: match s.axis.as_deref().unwrap_or("x") {
                "x" => 0,
                "y" => 1,
                other => {
                    return Err(ck.invalid(
                        "cueing.signal.axis",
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
            ramp_s: ck.positive("cueing.signal.ramp_s", need("ramp_s", s.ramp_s)?)?,
            hold_s: ck.non_negative("cueing.signal.hold_s", need("hold_s", s.hold_s)?)?,
        },
        "sines" => {
            let terms = s.terms.as_ref().filter(|t| !t.is_empty()).ok_or_else(|| {
                ck.invalid(
                    "cueing.signal.terms",
                    "missing",
                    "a list of [amplitude m/s², frequency Hz, phase rad]",
                )
            })?;
            let mut out = Vec::with_capacity(terms.len());
            for (k, t) in terms.iter().enumerate() {
                let t = ck.array(&format!("cueing.signal.terms[{k}]"), *t)?;
                ck.positive(&format!("cueing.signal.terms[{k}][1]"), t[1])?;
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
                    "cueing.signal.file",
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
                    "cueing.signal.file",
                    format!("\"{file}\": {e}"),
                    "a readable CSV of the vehicle's motion",
                )
            })?
        }
        other => {
            return Err(ck.invalid(
                "cueing.signal.kind",
                format!("\"{other}\""),
                "\"step\", \"trapezoid\", \"sines\", \"takeoff\", \"coordinated-turn\", \"lane-change\", \"braking\" or \"csv\"",
            ))
        }
    })
}

fn washout(ck: &Ck, c: &CueingFile) -> Result<WashoutParams, ScenarioError> {
    let w = &c.washout;
    let mut p = WashoutParams::default();
    let pos = |key: &str, v: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
        match v {
            Some(v) => ck.positive(&format!("cueing.washout.{key}"), v),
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
