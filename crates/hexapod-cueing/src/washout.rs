//! Classical washout (the structure of Reid & Nahon, 1985): the vehicle's
//! specific force and angular velocity at the pilot's head, scaled, become
//! the platform's motion by three channels —
//!
//! - translation: the scaled specific force taken to {B} through the
//!   platform's attitude, gravity added back, is the acceleration wanted;
//!   a third-order high-pass (a second-order one, then a first-order one)
//!   keeps its onsets and washes the displacement out. The displacement
//!   filter is `s / ((s² + 2ζωₙs + ωₙ²)(s + ω_b))` on the acceleration;
//! - tilt coordination: the sustained part of the surge and sway force
//!   (a second-order low-pass) is given by tilting the platform so that
//!   gravity supplies it, `pitch = −asin(f_x/g)`, `roll = asin(f_y/g)`,
//!   rate-limited so that the pilot's canals do not notice the tilt;
//! - rotation: the scaled angular velocity through a second-order
//!   high-pass, integrated, `s / (s² + 2ζωₙs + ωₙ²)` on the rate.
//!
//! The filters make the motion of the pilot's head (at the {P} origin
//! unless [`ClassicalWashout::with_head`] puts it elsewhere); the
//! pilot-eye-point transform gives the origin's. Every filter is
//! discretized exactly for inputs held over a step (`lti`). Allocates
//! nothing per step.

use hexapod_core::input::{read_table, table_checker, TableError};
use nalgebra::{Rotation3, Vector3};
use serde::Deserialize;

use crate::cue::Cue;
use crate::law::{CueingLaw, LawConfig, LawSetup};
use crate::LawError;

use super::lti::{Lti, TransferFunction};
use super::perception::G_M_S2;

/// A second-order section's natural frequency and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// Natural frequency ωₙ [rad/s].
    pub omega_rad_s: f64,
    /// Damping ratio ζ [-].
    pub zeta: f64,
}

/// The washout's tuning, as `[cueing.washout]` gives it (each key defaults
/// to [`WashoutParams::default`]); one section for all three axes of each
/// channel.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WashoutParams {
    /// Factor on the vehicle's specific force [-].
    pub force_scale: f64,
    /// Factor on the vehicle's angular velocity [-].
    pub rate_scale: f64,
    /// The translational high-pass's second-order natural frequency ωₙ
    /// [rad/s], every axis.
    pub translation_omega_rad_s: f64,
    /// Its damping ζ [-].
    pub translation_zeta: f64,
    /// The translational high-pass's first-order break ω_b [rad/s].
    pub translation_break_rad_s: f64,
    /// The tilt coordination's low-pass natural frequency [rad/s].
    pub tilt_omega_rad_s: f64,
    /// Its damping [-].
    pub tilt_zeta: f64,
    /// The largest tilt rate [rad/s] (the file gives °/s).
    #[serde(
        rename = "tilt_rate_limit_deg_s",
        deserialize_with = "crate::config::degrees"
    )]
    pub tilt_rate_limit_rad_s: f64,
    /// The rotational high-pass's natural frequency [rad/s], every axis.
    pub rotation_omega_rad_s: f64,
    /// Its damping [-].
    pub rotation_zeta: f64,
}

impl WashoutParams {
    /// The translational high-pass's second-order part.
    pub fn translation(&self) -> SecondOrder {
        SecondOrder {
            omega_rad_s: self.translation_omega_rad_s,
            zeta: self.translation_zeta,
        }
    }

    /// The tilt coordination's low-pass.
    pub fn tilt(&self) -> SecondOrder {
        SecondOrder {
            omega_rad_s: self.tilt_omega_rad_s,
            zeta: self.tilt_zeta,
        }
    }

    /// The rotational high-pass.
    pub fn rotation(&self) -> SecondOrder {
        SecondOrder {
            omega_rad_s: self.rotation_omega_rad_s,
            zeta: self.rotation_zeta,
        }
    }

    /// Every value in its range; `key` names the table (`washout`).
    pub fn check(&self, key: &str) -> Result<(), TableError> {
        let ck = table_checker();
        let k = |name: &str| format!("{key}.{name}");
        for (name, x) in [
            ("force_scale", self.force_scale),
            ("rate_scale", self.rate_scale),
            ("translation_omega_rad_s", self.translation_omega_rad_s),
            ("translation_zeta", self.translation_zeta),
            ("translation_break_rad_s", self.translation_break_rad_s),
            ("tilt_omega_rad_s", self.tilt_omega_rad_s),
            ("tilt_zeta", self.tilt_zeta),
            (
                "tilt_rate_limit_deg_s",
                self.tilt_rate_limit_rad_s.to_degrees(),
            ),
            ("rotation_omega_rad_s", self.rotation_omega_rad_s),
            ("rotation_zeta", self.rotation_zeta),
        ] {
            ck.positive(&k(name), x)?;
        }
        Ok(())
    }
}

/// A classical washout's textbook starting point (scales 0.5, translational
/// high-pass 2.5 rad/s with a 0.2 rad/s break, tilt low-pass 2 rad/s,
/// rotational high-pass 1 rad/s, all critically damped, tilt at 3 °/s): where
/// the search for the one tuning starts (`cueing::tune`).
pub const TEXTBOOK: WashoutParams = WashoutParams {
    force_scale: 0.5,
    rate_scale: 0.5,
    translation_omega_rad_s: 2.5,
    translation_zeta: 1.0,
    translation_break_rad_s: 0.2,
    tilt_omega_rad_s: 2.0,
    tilt_zeta: 1.0,
    tilt_rate_limit_rad_s: 3.0 * std::f64::consts::PI / 180.0,
    rotation_omega_rad_s: 1.0,
    rotation_zeta: 1.0,
};

impl Default for WashoutParams {
    /// The one tuning the shipped cueing scenarios run, found by
    /// `cargo run --release -p hexapod-sim --example tune_washout` from
    /// [`TEXTBOOK`] (`docs/motion-cueing.md`).
    fn default() -> Self {
        Self {
            force_scale: 0.913,
            rate_scale: 0.05,
            translation_omega_rad_s: 20.0,
            translation_zeta: 1.0,
            translation_break_rad_s: 0.01,
            tilt_omega_rad_s: 20.0,
            tilt_zeta: 1.0,
            tilt_rate_limit_rad_s: 3f64.to_radians(),
            rotation_omega_rad_s: 20.0,
            rotation_zeta: 1.0,
        }
    }
}

/// The classical washout, stepped at a fixed rate.
#[derive(Debug, Clone)]
pub struct ClassicalWashout {
    params: WashoutParams,
    h_s: f64,
    translation: [Lti<3>; 3],
    tilt_filters: [Lti<2>; 2],
    rotation: [Lti<2>; 3],
    /// The tilt's roll and pitch [rad].
    tilt_rad: [f64; 2],
    last: Cue,
    /// The pilot's head in {P} [m].
    head_m: Vector3<f64>,
}

fn high_pass_position(s: SecondOrder, break_rad_s: f64) -> TransferFunction {
    // s / ((s² + 2ζω s + ω²)(s + ω_b))
    let (w, z, b) = (s.omega_rad_s, s.zeta, break_rad_s);
    TransferFunction {
        numerator: vec![1.0, 0.0],
        denominator: vec![1.0, 2.0 * z * w + b, w * w + 2.0 * z * w * b, w * w * b],
    }
}

fn low_pass(s: SecondOrder) -> TransferFunction {
    let (w, z) = (s.omega_rad_s, s.zeta);
    TransferFunction {
        numerator: vec![w * w],
        denominator: vec![1.0, 2.0 * z * w, w * w],
    }
}

fn high_pass_angle(s: SecondOrder) -> TransferFunction {
    // s / (s² + 2ζω s + ω²): the high-passed rate, integrated
    let (w, z) = (s.omega_rad_s, s.zeta);
    TransferFunction {
        numerator: vec![1.0, 0.0],
        denominator: vec![1.0, 2.0 * z * w, w * w],
    }
}

impl ClassicalWashout {
    /// The washout with `params`, stepped every `h_s` seconds, at rest.
    pub fn new(params: WashoutParams, h_s: f64) -> Self {
        Self {
            translation: std::array::from_fn(|_| {
                Lti::new(
                    &high_pass_position(params.translation(), params.translation_break_rad_s),
                    h_s,
                )
            }),
            tilt_filters: std::array::from_fn(|_| Lti::new(&low_pass(params.tilt()), h_s)),
            rotation: std::array::from_fn(|_| Lti::new(&high_pass_angle(params.rotation()), h_s)),
            params,
            h_s,
            tilt_rad: [0.0; 2],
            last: Cue::default(),
            head_m: Vector3::zeros(),
        }
    }

    /// The same law for a pilot whose head is `head_m` from the {P}
    /// origin (in {P}): the filters then make the head's motion, and the
    /// pilot-eye-point transform turns it into the origin's.
    pub fn with_head(mut self, head_m: Vector3<f64>) -> Self {
        self.head_m = head_m;
        self
    }

    /// Its tuning.
    pub fn params(&self) -> &WashoutParams {
        &self.params
    }

    /// The cue for the vehicle's specific force `force_m_s2` and angular
    /// velocity `rate_rad_s` at the head (head frame) over the next step.
    pub fn step(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        let p = &self.params;
        let f = force_m_s2 * p.force_scale;
        let w = rate_rad_s * p.rate_scale;
        // translation: the acceleration in {B} the scaled force asks for
        let r = Rotation3::from_euler_angles(
            self.last.rpy_rad.x,
            self.last.rpy_rad.y,
            self.last.rpy_rad.z,
        );
        let gravity = Vector3::new(0.0, 0.0, -G_M_S2);
        // the scaled force is felt on top of the 1 g a pilot at rest feels
        let rest = Vector3::new(0.0, 0.0, G_M_S2);
        let wanted = r * (f + rest * (1.0 - p.force_scale)) + gravity;
        let mut cue = Cue::default();
        for k in 0..3 {
            let [x, v, a] = self.translation[k].output_rates(wanted[k]);
            cue.position_m[k] = x;
            cue.velocity_m_s[k] = v;
            cue.acceleration_m_s2[k] = a;
            self.translation[k].step(wanted[k]);
        }
        // tilt coordination: gravity supplies the sustained surge and sway
        let lp = [
            self.tilt_filters[0].step(f.y),
            self.tilt_filters[1].step(f.x),
        ];
        let target = [
            (lp[0] / G_M_S2).clamp(-1.0, 1.0).asin(),
            -(lp[1] / G_M_S2).clamp(-1.0, 1.0).asin(),
        ];
        let limit = p.tilt_rate_limit_rad_s * self.h_s;
        for (k, goal) in target.iter().enumerate() {
            let step = (goal - self.tilt_rad[k]).clamp(-limit, limit);
            self.tilt_rad[k] += step;
            cue.tilt_rate_rad_s[k] = step / self.h_s;
        }
        // rotation: onsets of the angular velocity
        for k in 0..3 {
            let [angle, rate, accel] = self.rotation[k].output_rates(w[k]);
            self.rotation[k].step(w[k]);
            let tilt = if k < 2 { self.tilt_rad[k] } else { 0.0 };
            let tilt_rate = if k < 2 { cue.tilt_rate_rad_s[k] } else { 0.0 };
            cue.rpy_rad[k] = angle + tilt;
            cue.rpy_rate_rad_s[k] = rate + tilt_rate;
            cue.rpy_accel_rad_s2[k] = accel;
        }
        crate::cue::to_origin(&mut cue, &self.head_m);
        self.last = cue;
        cue
    }
}

/// The law's name in a scenario (`law = "classical washout"`).
pub const LAW: &str = "classical washout";

/// The classical washout's settings: `[cueing.washout]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassicalConfig {
    /// The tuning; each key defaults to the shipped one.
    #[serde(default)]
    pub washout: WashoutParams,
}

/// The classical washout's settings from its keys of a `[cueing]` table.
pub fn config(table: &toml::Table, _step_s: f64) -> Result<Box<dyn LawConfig>, TableError> {
    let c: ClassicalConfig = read_table(table)?;
    c.washout.check("washout")?;
    Ok(Box::new(c))
}

impl LawConfig for ClassicalConfig {
    fn law(&self) -> &'static str {
        LAW
    }
    fn build(&self, setup: &LawSetup) -> Result<Box<dyn CueingLaw>, LawError> {
        Ok(Box::new(
            ClassicalWashout::new(self.washout, setup.step_s).with_head(setup.head_m),
        ))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
