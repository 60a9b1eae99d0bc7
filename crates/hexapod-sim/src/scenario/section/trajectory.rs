//! `[trajectory]`: a base pose plus terms (sines, circles, smooth steps,
//! constants), read into the run's [`Trajectory`].

use hexapod_core::Model;
use nalgebra::Vector6;
use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;
use crate::trajectory::{Component, Plane, Trajectory, Window};

/// `[trajectory]`: a base pose plus terms.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryFile {
    /// Base position [m]; none: the model's home.
    pub base_position_m: Option<[f64; 3]>,
    /// Base Euler angles [deg]; none: the model's home.
    pub base_rpy_deg: Option<[f64; 3]>,
    /// Sine terms.
    #[serde(default)]
    pub sine: Vec<SineFile>,
    /// Circle terms.
    #[serde(default)]
    pub circle: Vec<CircleFile>,
    /// Smooth steps.
    #[serde(default)]
    pub step: Vec<StepFile>,
    /// Constant offsets.
    #[serde(default)]
    pub constant: Vec<ConstantFile>,
}

/// `[[trajectory.sine]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineFile {
    /// Amplitudes `[x, y, z, roll, pitch, yaw]` [m, m, m, rad, rad, rad].
    pub amplitude: [f64; 6],
    /// Period [s].
    pub period_s: f64,
    /// Phases [deg]; default zero (every axis a sine from t = 0).
    #[serde(default)]
    pub phase_deg: [f64; 6],
    /// Start of the term's window [s] (the sine's time origin); none: always.
    pub start_s: Option<f64>,
    /// End of the window [s].
    pub end_s: Option<f64>,
    /// Quintic ramps of the amplitude at both ends of the window [s]; only
    /// with a window, none: 0.
    pub ramp_s: Option<f64>,
}

/// `[[trajectory.circle]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleFile {
    /// Radius [m].
    pub radius_m: f64,
    /// Time for one turn [s].
    pub period_s: f64,
    /// `"xy"`, `"xz"` or `"yz"`; default `"xy"`, the plane normal to
    /// {B}'s z axis.
    #[serde(default = "default_plane")]
    pub plane: String,
    /// Angle on the circle at t = 0 [deg]; default 0.
    #[serde(default)]
    pub phase_deg: f64,
    /// Time at rest before the circle starts [s]; default 0.
    #[serde(default)]
    pub start_s: f64,
    /// Time for the rate to rise from 0 to full [s]; default 0 (full rate
    /// from the start).
    #[serde(default)]
    pub ramp_s: f64,
}

fn default_plane() -> String {
    "xy".to_string()
}

/// `[[trajectory.step]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepFile {
    /// Displacement `[x, y, z, roll, pitch, yaw]` [m, rad].
    pub offset: [f64; 6],
    /// Start [s].
    pub start_s: f64,
    /// Duration [s].
    pub duration_s: f64,
}

/// `[[trajectory.constant]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantFile {
    /// Offset `[x, y, z, roll, pitch, yaw]` [m, rad].
    pub offset: [f64; 6],
}

impl TrajectoryFile {
    /// The reference: the base pose (the model's home where not given) and
    /// the sum of the terms, each checked; `tick_s` is the control period,
    /// which a periodic term's period must span twice at least.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        model: &Model,
        tick_s: f64,
    ) -> Result<Trajectory, ScenarioError> {
        let home = model.home();
        let p = match self.base_position_m {
            Some(p) => ck.array("trajectory.base_position_m", p)?,
            None => home.position_m.into(),
        };
        let rpy = match self.base_rpy_deg {
            Some(r) => ck.array("trajectory.base_rpy_deg", r)?.map(f64::to_radians),
            None => home.rpy_rad().into(),
        };
        let mut components = Vec::new();
        for (k, s) in self.sine.iter().enumerate() {
            let key = format!("trajectory.sine[{k}]");
            nyquist(ck, &key, s.period_s, tick_s)?;
            components.push(s.check(ck, &key)?);
        }
        for (k, c) in self.circle.iter().enumerate() {
            let key = format!("trajectory.circle[{k}]");
            nyquist(ck, &key, c.period_s, tick_s)?;
            components.push(c.check(ck, &key)?);
        }
        for (k, s) in self.step.iter().enumerate() {
            let key = format!("trajectory.step[{k}]");
            components.push(Component::Step {
                offset: ck.vector6(&format!("{key}.offset"), s.offset)?,
                start_s: ck.non_negative(&format!("{key}.start_s"), s.start_s)?,
                duration_s: ck.positive(&format!("{key}.duration_s"), s.duration_s)?,
            });
        }
        for (k, c) in self.constant.iter().enumerate() {
            components.push(Component::Constant {
                offset: ck.vector6(&format!("trajectory.constant[{k}].offset"), c.offset)?,
            });
        }
        Ok(Trajectory {
            base: Vector6::new(p[0], p[1], p[2], rpy[0], rpy[1], rpy[2]),
            components,
        })
    }
}

/// A periodic term sampled at the control rate must last two ticks at
/// least (Nyquist): a shorter one aliases into another motion, and one far
/// shorter overflows its phase.
fn nyquist(ck: &Ck, key: &str, period_s: f64, tick_s: f64) -> Result<(), ScenarioError> {
    let period_s = ck.positive(&format!("{key}.period_s"), period_s)?;
    if period_s < 2.0 * tick_s {
        return Err(ck.invalid(
            &format!("{key}.period_s"),
            period_s,
            &format!(
                "a period of at least two control periods (2 × {tick_s} s at rates.control_hz): a shorter one aliases at the control rate"
            ),
        ));
    }
    Ok(())
}

impl SineFile {
    fn check(&self, ck: &Ck, key: &str) -> Result<Component, ScenarioError> {
        let window = match (self.start_s, self.end_s, self.ramp_s) {
            (None, None, None) => None,
            (Some(start), Some(end), ramp) => {
                let start_s = ck.non_negative(&format!("{key}.start_s"), start)?;
                let end_s = ck.positive(&format!("{key}.end_s"), end)?;
                let ramp_s = ck.non_negative(&format!("{key}.ramp_s"), ramp.unwrap_or(0.0))?;
                if end_s <= start_s || 2.0 * ramp_s > end_s - start_s {
                    return Err(ck.invalid(
                        &format!("{key}.end_s"),
                        end_s,
                        &format!(
                            "an end after start_s = {start_s} s by at least twice ramp_s = {ramp_s} s"
                        ),
                    ));
                }
                Some(Window {
                    start_s,
                    end_s,
                    ramp_s,
                })
            }
            _ => {
                return Err(ck.invalid(
                    &format!("{key}.start_s"),
                    "one of start_s, end_s alone or ramp_s without them",
                    "both start_s and end_s (and optionally ramp_s), or none of them",
                ))
            }
        };
        Ok(Component::Sine {
            amplitude: ck.vector6(&format!("{key}.amplitude"), self.amplitude)?,
            period_s: ck.positive(&format!("{key}.period_s"), self.period_s)?,
            phase_rad: ck
                .vector6(&format!("{key}.phase_deg"), self.phase_deg)?
                .map(f64::to_radians),
            window,
        })
    }
}

impl CircleFile {
    fn check(&self, ck: &Ck, key: &str) -> Result<Component, ScenarioError> {
        let plane = match self.plane.as_str() {
            "xy" => Plane::Xy,
            "xz" => Plane::Xz,
            "yz" => Plane::Yz,
            other => {
                return Err(ck.invalid(
                    &format!("{key}.plane"),
                    format!("\"{other}\""),
                    "\"xy\", \"xz\" or \"yz\"",
                ))
            }
        };
        Ok(Component::Circle {
            radius_m: ck.positive(&format!("{key}.radius_m"), self.radius_m)?,
            period_s: ck.positive(&format!("{key}.period_s"), self.period_s)?,
            plane,
            phase_rad: ck
                .finite(&format!("{key}.phase_deg"), self.phase_deg)?
                .to_radians(),
            start_s: ck.non_negative(&format!("{key}.start_s"), self.start_s)?,
            ramp_s: ck.non_negative(&format!("{key}.ramp_s"), self.ramp_s)?,
        })
    }
}
