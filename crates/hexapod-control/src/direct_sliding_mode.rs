//! Direct sliding-mode control of Iqbal & Bhatti (2007): the regulator
//! (3.1)–(3.9) and the tracker (3.11)–(3.26), with the chattering-free
//! boundary-layer variant of their §III.C.
//!
//! In pose coordinates `q = [x, y, z, roll, pitch, yaw]` (Z-Y-X Euler angles)
//! with `e = q − q_d` and the sliding surface `s = Λ·e + ė` (3.19), the tracker is
//!
//! ```text
//! u = β − J_q⁻ᵀ·M_q·K_d·sign(s),   β = J_q⁻ᵀ·(C ė + G + F − M_q Λ ė),   F = M_q q̈_d + C q̇_d   (3.26)
//! ```
//!
//! i.e. `u = J_q⁻ᵀ·(M_q·(q̈_d − Λ ė − K_d·sign(s)) + C q̇ + G)`. The regulator
//! (3.9) is the same law with a constant `q_d`. Their model
//! `M_q q̈ + C q̇ + G = J_qᵀ u` is not copied from their appendix (which keeps
//! only the platform's rotational inertia); it is the engine's task-space
//! dynamics `M ẍ + h = Jᵀ F` seen through the map `ẋ = H(q)·q̇`,
//! `H = diag(E₃, E(rpy))` (`math::so3::euler_rate_matrix`): `M_q = HᵀMH`,
//! `C q̇ + G = Hᵀ(M Ḣ q̇ + h)`, `J_q = J H`, so that
//! `J_q⁻ᵀ(M_q q̈ + C q̇ + G) = J⁻ᵀ(M ẍ + h)` with `ẍ = H q̈ + Ḣ q̇`. The law is
//! computed that way: the commanded `q̈` is mapped to `ẍ` and the engine's
//! inverse dynamics gives the forces.
//!
//! How the garbled text was read: the sat definition reads `s/δ` inside the
//! layer `|s| ≤ δ` and `sign(s)` outside, with the paper's `δ = 0.01`; in (3.26)
//! the text's `Ce₂ + G + F` with `F = M q̈_d + C q̇_d` sums to `C q̇ + G + M q̈_d`.
//! The paper's appendix (`M₆₆ = I_z`, `M₄₆ = I_z sin β`, …) belongs to
//! `R = Rx(α)·Ry(β)·Rz(γ)`; the law can run in those angles (`euler = "xyz"`)
//! or in hexapod's Z-Y-X roll, pitch, yaw (the default). The closed loop makes
//! the error of whichever angles it uses slide to zero (`ṡ = −K_d·sign(s)` in
//! either), so the two differ only in the path the orientation error takes.
//!
//! The switching gain `K_d` is an acceleration [m/s², rad/s²]: it must exceed
//! the acceleration the model leaves out (friction, which this law does not
//! compensate, and disturbances). Sampled at period `T`, the boundary layer
//! only works while `K_d·T/δ < 2`: inside the layer the law is a discrete
//! proportional loop on `s` with gain `K_d/δ`, stable only below that.

use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::math::so3::Euler;
use hexapod_core::math::{sign, wrap_angle};
use hexapod_core::{Data, Model, TaskVector};
use nalgebra::{Matrix6, Vector3, Vector6};
use serde::Deserialize;

use crate::config::{self, ConfigError, ControllerConfig};
use crate::controller::MidReference;
use crate::controller::{ControlError, ControlInput, Controller, RunRecord};
use crate::laws::sat;

/// How the switching term acts on the sliding variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Switching {
    /// `sign(s)`, (3.9) and (3.26).
    Sign,
    /// `sat(s/δ)`, the chattering-free variant.
    Saturation {
        /// Boundary-layer thickness `δ` [m/s, rad/s].
        boundary_layer: f64,
    },
}

/// Gains of the direct sliding-mode controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectSlidingModeGains {
    /// `Λ = λ·E₆` [1/s].
    pub lambda: f64,
    /// `K_d = k·E₆` [m/s², rad/s²].
    pub switching_gain: f64,
    /// Sign or boundary layer.
    pub switching: Switching,
    /// The Euler angles the law is written in.
    pub euler: Euler,
}

/// The keys of `kind = "direct-sliding-mode"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectSlidingModeFile {
    lambda_per_s: Option<f64>,
    switching_gain: Option<f64>,
    switching: Option<String>,
    boundary_layer: Option<f64>,
    euler: Option<String>,
}

/// Read and check the keys of `kind = "direct-sliding-mode"`: `lambda_per_s`
/// and `switching_gain` (> 0, required), `switching` (`"sign"` or `"sat"`,
/// default sat), `boundary_layer` (sat only, > 0, default the paper's 0.01),
/// `euler` (`"zyx"`, the default, or the appendix's `"xyz"`).
pub fn config(table: &toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    let raw: DirectSlidingModeFile = config::read(table)?;
    let ck = config::checker();
    let kind = "direct-sliding-mode";
    let switching = match raw.switching.as_deref().unwrap_or("sat") {
        "sign" => {
            if raw.boundary_layer.is_some() {
                return Err(ConfigError::Invalid {
                    key: "boundary_layer".into(),
                    value: "given".into(),
                    expected: "no boundary layer with switching = \"sign\"".into(),
                });
            }
            Switching::Sign
        }
        "sat" => Switching::Saturation {
            boundary_layer: ck.positive("boundary_layer", raw.boundary_layer.unwrap_or(0.01))?,
        },
        other => {
            return Err(ConfigError::Invalid {
                key: "switching".into(),
                value: format!("\"{other}\""),
                expected: "\"sign\" or \"sat\"".into(),
            })
        }
    };
    let euler = match raw.euler.as_deref().unwrap_or("zyx") {
        "zyx" => Euler::Zyx,
        "xyz" => Euler::Xyz,
        other => {
            return Err(ConfigError::Invalid {
                key: "euler".into(),
                value: format!("\"{other}\""),
                expected: "\"zyx\" (roll, pitch, yaw) or \"xyz\" (the paper's appendix)".into(),
            })
        }
    };
    Ok(Box::new(DirectSlidingModeGains {
        lambda: ck.positive(
            "lambda_per_s",
            config::required("lambda_per_s", raw.lambda_per_s, kind)?,
        )?,
        switching_gain: ck.positive(
            "switching_gain",
            config::required("switching_gain", raw.switching_gain, kind)?,
        )?,
        switching,
        euler,
    }))
}

impl ControllerConfig for DirectSlidingModeGains {
    fn kind(&self) -> &'static str {
        "direct-sliding-mode"
    }

    fn name(&self) -> String {
        DirectSlidingMode::name_of(self)
    }

    fn build(&self, model: &Model) -> Box<dyn Controller> {
        Box::new(DirectSlidingMode::new(model, *self))
    }
}

/// The controller.
#[derive(Debug, Clone)]
pub struct DirectSlidingMode {
    gains: DirectSlidingModeGains,
    model: Model,
    data: Data,
    s: Vector6<f64>,
    name: String,
}

impl DirectSlidingMode {
    /// A direct sliding-mode controller with `model` for `M`, `C`, `G`.
    pub fn new(model: &Model, gains: DirectSlidingModeGains) -> Self {
        Self {
            gains,
            model: model.clone(),
            data: model.make_data(),
            s: Vector6::zeros(),
            name: Self::name_of(&gains),
        }
    }

    fn name_of(gains: &DirectSlidingModeGains) -> String {
        let switching = match gains.switching {
            Switching::Sign => "sign",
            Switching::Saturation { .. } => "sat",
        };
        match gains.euler {
            Euler::Zyx => format!("direct sliding mode ({switching})"),
            Euler::Xyz => format!("direct sliding mode ({switching}, X-Y-Z angles)"),
        }
    }

    /// The sliding variable `s = Λe + ė` of the last step [m/s, rad/s].
    pub fn sliding_variable(&self) -> &Vector6<f64> {
        &self.s
    }

    /// The smallest and largest factors `λ` by which this controller's mass
    /// matrix in pose coordinates exceeds `truth`'s at `truth`'s home:
    /// `M̂ v = λ M v`. Inside the boundary layer the closed loop's gain on `s`
    /// is between `λ_min·K_d/δ` and `λ_max·K_d/δ`, so the sampled layer holds
    /// while `λ_max·K_d·T/δ` stays below its limit (`laws::sampled_layer_limit`),
    /// and the switching term rejects what the model leaves out only while
    /// `λ_min·K_d` exceeds it. Both mass matrices are taken in the law's own
    /// coordinates (`M_q = HᵀMH`).
    pub fn belief_factors(&self, truth: &Model) -> (f64, f64) {
        let m_q = |model: &Model| -> Option<Matrix6<f64>> {
            let mut data = model.make_data();
            let home = *truth.home();
            inverse_position(model, &mut data, &home).ok()?;
            let m = *dynamics::mass_matrix(model, &mut data);
            let e = self
                .gains
                .euler
                .rate_matrix(&self.gains.euler.angles(&home.rotation));
            let mut h = Matrix6::identity();
            h.fixed_view_mut::<3, 3>(3, 3).copy_from(&e);
            Some(h.transpose() * m * h)
        };
        let (Some(real), Some(believed)) = (m_q(truth), m_q(&self.model)) else {
            return (f64::NAN, f64::NAN);
        };
        let Some(chol) = real.cholesky() else {
            return (f64::NAN, f64::NAN);
        };
        let l_inv = chol.l().try_inverse().unwrap_or(Matrix6::repeat(f64::NAN));
        let eig = (l_inv * believed * l_inv.transpose()).symmetric_eigenvalues();
        (eig.min(), eig.max())
    }
}

impl Controller for DirectSlidingMode {
    fn mid_reference(&self) -> MidReference {
        MidReference::None
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        self.s = Vector6::zeros();
    }

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let m = input.measured;
        let r = input.reference;
        let g = &self.gains;
        let euler = g.euler;

        // pose coordinates and their rates (undefined where cos η₂ = 0)
        let eta = euler.angles(&m.pose.rotation);
        let omega = Vector3::new(m.twist[3], m.twist[4], m.twist[5]);
        let eta_rate = euler.rates_from_angular_velocity(&eta, &omega)?;
        let p = m.pose.position_m;
        let q = Vector6::new(p.x, p.y, p.z, eta.x, eta.y, eta.z);
        let qd = Vector6::new(
            m.twist[0], m.twist[1], m.twist[2], eta_rate.x, eta_rate.y, eta_rate.z,
        );

        // the reference in the same coordinates: as given for Z-Y-X, else
        // η_d, η̇_d = E⁻¹ω_d, η̈_d = E⁻¹(α_d − Ė η̇_d)
        let (q_d, qd_d, qdd_d) = match euler {
            Euler::Zyx => (
                r.coordinates,
                r.coordinate_rates,
                r.coordinate_accelerations,
            ),
            Euler::Xyz => {
                let eta_d = euler.angles(&r.pose.rotation);
                let omega_d = Vector3::new(r.twist[3], r.twist[4], r.twist[5]);
                let alpha_d = Vector3::new(r.accel[3], r.accel[4], r.accel[5]);
                let rate_d = euler.rates_from_angular_velocity(&eta_d, &omega_d)?;
                let ed = euler.rate_matrix_derivative(&eta_d, &rate_d);
                let acc_d = euler.rates_from_angular_velocity(&eta_d, &(alpha_d - ed * rate_d))?;
                let (pd, vd, ad) = (r.pose.position_m, r.twist, r.accel);
                (
                    Vector6::new(pd.x, pd.y, pd.z, eta_d.x, eta_d.y, eta_d.z),
                    Vector6::new(vd[0], vd[1], vd[2], rate_d.x, rate_d.y, rate_d.z),
                    Vector6::new(ad[0], ad[1], ad[2], acc_d.x, acc_d.y, acc_d.z),
                )
            }
        };

        // errors and the sliding surface (3.19)
        let mut e = q - q_d;
        for a in e.iter_mut().skip(3) {
            *a = wrap_angle(*a);
        }
        let e_dot = qd - qd_d;
        self.s = e * g.lambda + e_dot;

        // commanded pose-coordinate acceleration q̈_d − Λė − K_d·sw(s)
        let switch = self.s.map(|si| match g.switching {
            Switching::Sign => sign(si),
            Switching::Saturation { boundary_layer } => sat(si / boundary_layer),
        });
        let qdd = qdd_d - e_dot * g.lambda - switch * g.switching_gain;

        // to task space: ẍ = H q̈ + Ḣ q̇, then the engine's inverse dynamics
        let e_mat = euler.rate_matrix(&eta);
        let e_dot_mat = euler.rate_matrix_derivative(&eta, &eta_rate);
        let alpha = e_mat * Vector3::new(qdd[3], qdd[4], qdd[5]) + e_dot_mat * eta_rate;
        let accel = TaskVector::new(qdd[0], qdd[1], qdd[2], alpha.x, alpha.y, alpha.z);
        let zero = TaskVector::zeros();
        Ok(*dynamics::inverse(
            &self.model,
            &mut self.data,
            &m.pose,
            &m.twist,
            &accel,
            &zero,
            FrictionMode::Excluded,
        )?)
    }

    fn signal_names(&self) -> Vec<String> {
        let names = match self.gains.euler {
            Euler::Zyx => SLIDING_SIGNALS,
            Euler::Xyz => SLIDING_SIGNALS_XYZ,
        };
        names.iter().map(|s| s.to_string()).collect()
    }

    fn signals(&self, out: &mut [f64]) {
        out.copy_from_slice(self.s.as_slice());
    }

    fn figures(&self, run: &dyn RunRecord) -> Vec<(String, serde_json::Value)> {
        // the sampled boundary layer's loop gain, with the model's error in it
        let (least, most) = self.belief_factors(run.plant_at(0.0));
        let layer = match self.gains.switching {
            Switching::Saturation { boundary_layer } => {
                let product = self.gains.switching_gain * run.period_s() / boundary_layer;
                serde_json::json!({
                    "gain_times_period_over_layer": product,
                    "belief_factor_min": least,
                    "belief_factor_max": most,
                    "effective_product": product * most,
                    "limit": crate::laws::sampled_layer_limit(run.period_s(), run.drive_lag_s()),
                    "effective_switching_gain_min": self.gains.switching_gain * least,
                })
            }
            Switching::Sign => serde_json::json!({
                "belief_factor_min": least,
                "belief_factor_max": most,
                "effective_switching_gain_min": self.gains.switching_gain * least,
            }),
        };
        vec![("sampled_layer".to_string(), layer)]
    }
}

/// Names of the recorded sliding variable `s`, in pose coordinates, in order.
pub const SLIDING_SIGNALS: [&str; 6] = [
    "s_x_m_s",
    "s_y_m_s",
    "s_z_m_s",
    "s_roll_rad_s",
    "s_pitch_rad_s",
    "s_yaw_rad_s",
];

/// The same with the appendix's X-Y-Z angles `α, β, γ`.
pub const SLIDING_SIGNALS_XYZ: [&str; 6] = [
    "s_x_m_s",
    "s_y_m_s",
    "s_z_m_s",
    "s_alpha_rad_s",
    "s_beta_rad_s",
    "s_gamma_rad_s",
];
