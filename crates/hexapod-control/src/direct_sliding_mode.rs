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
//!
//! The switching gain `K_d` is an acceleration [m/s², rad/s²]: it must exceed
//! the acceleration the model leaves out (friction, which this law does not
//! compensate, and disturbances). Sampled at period `T`, the boundary layer
//! only works while `K_d·T/δ < 2`: inside the layer the law is a discrete
//! proportional loop on `s` with gain `K_d/δ`, stable only below that.

use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::math::{sign, so3, wrap_angle};
use hexapod_core::{Data, Model, TaskVector};
use nalgebra::{Vector3, Vector6};

use crate::controller::{ControlError, ControlInput, Controller};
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
}

/// The controller.
#[derive(Debug, Clone)]
pub struct DirectSlidingMode {
    gains: DirectSlidingModeGains,
    model: Model,
    data: Data,
    s: Vector6<f64>,
    name: &'static str,
}

impl DirectSlidingMode {
    /// A direct sliding-mode controller with `model` for `M`, `C`, `G`.
    pub fn new(model: &Model, gains: DirectSlidingModeGains) -> Self {
        let name = match gains.switching {
            Switching::Sign => "direct sliding mode (sign)",
            Switching::Saturation { .. } => "direct sliding mode (sat)",
        };
        Self {
            gains,
            model: model.clone(),
            data: model.make_data(),
            s: Vector6::zeros(),
            name,
        }
    }
}

impl Controller for DirectSlidingMode {
    fn name(&self) -> &str {
        self.name
    }

    fn reset(&mut self) {
        self.s = Vector6::zeros();
    }

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let m = input.measured;
        let r = input.reference;
        let g = &self.gains;

        // pose coordinates and their rates (undefined at pitch ±90°)
        let rpy = m.pose.rpy_rad();
        let omega = Vector3::new(m.twist[3], m.twist[4], m.twist[5]);
        let rpy_rate = so3::euler_rates_from_angular_velocity(&rpy, &omega)?;
        let p = m.pose.position_m;
        let q = Vector6::new(p.x, p.y, p.z, rpy.x, rpy.y, rpy.z);
        let qd = Vector6::new(
            m.twist[0], m.twist[1], m.twist[2], rpy_rate.x, rpy_rate.y, rpy_rate.z,
        );

        // errors and the sliding surface (3.19)
        let mut e = q - r.coordinates;
        for a in e.iter_mut().skip(3) {
            *a = wrap_angle(*a);
        }
        let e_dot = qd - r.coordinate_rates;
        self.s = e * g.lambda + e_dot;

        // commanded pose-coordinate acceleration q̈_d − Λė − K_d·sw(s)
        let switch = self.s.map(|si| match g.switching {
            Switching::Sign => sign(si),
            Switching::Saturation { boundary_layer } => sat(si / boundary_layer),
        });
        let qdd = r.coordinate_accelerations - e_dot * g.lambda - switch * g.switching_gain;

        // to task space: ẍ = H q̈ + Ḣ q̇, then the engine's inverse dynamics
        let e_mat = so3::euler_rate_matrix(&rpy);
        let e_dot_mat = so3::euler_rate_matrix_derivative(&rpy, &rpy_rate);
        let alpha = e_mat * Vector3::new(qdd[3], qdd[4], qdd[5]) + e_dot_mat * rpy_rate;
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
        [
            "s_x_m_s",
            "s_y_m_s",
            "s_z_m_s",
            "s_roll_rad_s",
            "s_pitch_rad_s",
            "s_yaw_rad_s",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn signals(&self, out: &mut [f64]) {
        out.copy_from_slice(self.s.as_slice());
    }
}
