//! Task-space adaptive sliding control of Wu & Gu (2007): control law (7),
//! switching gains (8), adaptation (11) with σ-modification, stopped inside the
//! boundary layer; and their "adaptive only" law `F_a` without `F_s`.
//!
//! ```text
//! X̃ = X ⊖ X_d,   Ẋ_r = Ẋ_d − Λ X̃,   s = Ẋ − Ẋ_r                              (§3)
//! F = J⁻ᵀ (Y_a p̂_a + Y_r p_r0 + Z_0 − K_D s − k ⊙ sat(s/Φ))                  (7)
//! k_i = Σ_j |Y_r,ij| p̃_rj + D̃_i + η_i                                         (8)
//! dp̂_a/dt = −Γ (Y_aᵀ s + σ (p̂_a − p̂_a0)),  zero while every |s_i| ≤ Φ         (11)
//! ```
//!
//! `X ⊖ X_d` is `[p − p_d; log(R R_dᵀ)]` in {B}; `Ẍ_r = Ẍ_d − Λ(Ẋ − Ẋ_d)`.
//! The regressor is the engine's `Y(x, ẋ, Ẍ_r)`, i.e. `M(x)·Ẍ_r + h(x, ẋ)` in
//! linear form, as the paper's `F_a = J⁻ᵀ(M Ẍ_r + H − K_D s)` reads. `Y_a` holds
//! the columns of `p_a = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]`
//! (`dynamics::regressor::wu_gu_payload_regressor`), `Y_r` the Coulomb friction
//! columns `Jᵢᵀ sgn(q̇ᵢ)` of `p_r = [f_b1 … f_b6]`, and `Z_0` everything else at
//! the model's values (leg bodies, rotors, viscous friction).
//!
//! How the garbled text was read. (11) is `p̂̇_a = −Γ[Y_aᵀ s + σ(p̂_a − p_a0)]`
//! (the sign follows from their `V̇` with `p̃ = p̂ − p`); the paper gives no σ,
//! so it is a gain here. "Stop when the trajectories reach the boundary layers"
//! is read as: no adaptation while every `|s_i| ≤ Φ`. The lower `K_D` of the
//! initial identification (their §4.1) has no value in the paper; it is a gain
//! with a duration here.

use hexapod_core::dynamics::regressor::{
    self, MAX_PARAMETERS, PLATFORM_FIRST_MOMENT, PLATFORM_INERTIA, PLATFORM_MASS,
};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::model::LEGS;
use hexapod_core::{Data, DynamicsError, Model, TaskVector};
use nalgebra::{SMatrix, SVector, Vector6};

use crate::controller::{pose_error, ControlError, ControlInput, Controller};
use crate::identification::{wu_gu_form, LeastSquaresSettings, MomentumLeastSquares};
use crate::laws::sat;

/// Gains of Wu & Gu's controller; the paper's values are in [`AdaptiveSlidingGains::paper`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSlidingGains {
    /// `Λ = λ·E₆` [1/s].
    pub lambda: f64,
    /// Boundary layer `Φ` [m/s, rad/s].
    pub boundary_layer: f64,
    /// Bound on the friction estimation error `p̃_rj` [N].
    pub friction_bound_n: f64,
    /// Bound on the disturbance `D̃_i` [N, N·m].
    pub disturbance_bound: f64,
    /// Reaching speed `η_i` [N, N·m].
    pub reaching: f64,
    /// `K_D = k_D·E₆` [N·s/m, N·m·s/rad].
    pub damping: f64,
    /// `Γ = γ·E₆`.
    pub adaptation_gain: f64,
    /// σ of the σ-modification [-].
    pub sigma: f64,
    /// Include the sliding term `F_s` (false gives the paper's "adaptive only" `F_a`).
    pub robust: bool,
    /// `K_D` during the initial identification, and how long it lasts [s].
    pub identification: Option<(f64, f64)>,
    /// How the payload estimates are learned.
    pub adaptation: Adaptation,
}

/// How the payload estimates of the adaptive sliding controller are learned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Adaptation {
    /// The paper's (11): gradient on the sliding variable, σ-modification, dead zone.
    Paper,
    /// Ours: the five identifiable combinations by recursive least squares on
    /// the filtered momentum balance (`identification.rs`), no acceleration needed.
    LeastSquares(LeastSquaresSettings),
}

impl AdaptiveSlidingGains {
    /// The values of Wu & Gu's §4: Λ = 10·E₆, Φ = 0.03, p̃_r = 100, D̃ = 1000,
    /// η = 0.1, K_D = 3000·E₆, Γ = 10·E₆; σ = 0.01 (the paper gives none).
    pub fn paper() -> Self {
        Self {
            lambda: 10.0,
            boundary_layer: 0.03,
            friction_bound_n: 100.0,
            disturbance_bound: 1000.0,
            reaching: 0.1,
            damping: 3000.0,
            adaptation_gain: 10.0,
            sigma: 0.01,
            robust: true,
            identification: None,
            adaptation: Adaptation::Paper,
        }
    }
}

/// Names of the recorded sliding variable `s` (twist units), in order.
pub const SLIDING_SIGNALS: [&str; 6] = [
    "s_x_m_s",
    "s_y_m_s",
    "s_z_m_s",
    "s_wx_rad_s",
    "s_wy_rad_s",
    "s_wz_rad_s",
];

/// Names of the recorded estimates of `p_a`, with units, in the order of `p_a`.
pub const ESTIMATE_SIGNALS: [&str; 6] = [
    "m_hat_kg",
    "ixx_hat_kg_m2",
    "iyy_hat_kg_m2",
    "izz_hat_kg_m2",
    "m_rz_hat_kg_m",
    "m_rz2_hat_kg_m2",
];

/// Names of Wu & Gu's payload parameters, in the order of `p_a`.
pub const PAYLOAD_NAMES: [&str; 6] = ["m", "Ixx", "Iyy", "Izz", "m_rz", "m_rz2"];

/// The adapted values of Wu & Gu's Table 1, in the order of `p_a` (the paper
/// gives none for `m·r_z²`): m 45.1 kg, Ixx 12.9, Iyy 14.7, Izz 13.4 kg·m²,
/// m·r_z 11.3 kg·m.
pub const PAPER_TABLE_1: [Option<f64>; 6] = [
    Some(45.1),
    Some(12.9),
    Some(14.7),
    Some(13.4),
    Some(11.3),
    None,
];

/// The true `p_a` of a platform whose centre of mass is on the z axis of {P}:
/// `[m, Ixx, Iyy, Izz, m·c_z, m·c_z²]` with the inertia about the centre of mass.
pub fn payload_parameters(platform: &hexapod_core::model::RigidInertia) -> Vector6<f64> {
    let m = platform.mass_kg;
    let c = platform.com_m.z;
    let i = &platform.inertia_com_kg_m2;
    Vector6::new(m, i[(0, 0)], i[(1, 1)], i[(2, 2)], m * c, m * c * c)
}

/// The product `(K_D + k/Φ)·T/μ_min` at `model`'s home pose: inside the
/// boundary layer the law (7) is a velocity loop of gain `K_D + k/Φ` on `s`,
/// and sampled with period `period_s` it is stable only while this product
/// stays below 2 (`μ_min` is the smallest eigenvalue of the task-space mass
/// matrix; `k` the largest switching gain (8) with every leg moving).
pub fn layer_gain_product(model: &Model, gains: &AdaptiveSlidingGains, period_s: f64) -> f64 {
    let mut data = model.make_data();
    // a slow upward motion, so that every leg has a definite sign(q̇)
    let twist = TaskVector::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0);
    inverse_position(model, &mut data, model.home()).expect("a model's home is reachable");
    let y = *regressor::regressor(model, &mut data, &twist, &TaskVector::zeros());
    let layout = model.layout();
    let k_max = (0..6)
        .map(|i| {
            (0..LEGS)
                .map(|j| y[(i, layout.coulomb(j))].abs())
                .sum::<f64>()
                * gains.friction_bound_n
                + gains.disturbance_bound
                + gains.reaching
        })
        .fold(0.0_f64, f64::max);
    hexapod_core::dynamics::mass_matrix(model, &mut data);
    let mu_min = data.mass_matrix.symmetric_eigenvalues().min();
    (gains.damping + k_max / gains.boundary_layer) * period_s / mu_min
}

/// Wu & Gu's adaptive sliding controller.
#[derive(Debug, Clone)]
pub struct AdaptiveSliding {
    gains: AdaptiveSlidingGains,
    model: Model,
    data: Data,
    /// Model parameters with the payload and Coulomb entries zeroed: `Z_0 = Y·p_rest`.
    p_rest: SVector<f64, MAX_PARAMETERS>,
    /// Nominal Coulomb friction per leg `p_r0` [N].
    p_r0: Vector6<f64>,
    p_hat0: Vector6<f64>,
    p_hat: Vector6<f64>,
    s: Vector6<f64>,
    identifier: Option<MomentumLeastSquares>,
}

impl AdaptiveSliding {
    /// The controller with `model` for everything but the payload, and the
    /// payload estimates starting at `initial_estimates` (`p̂_a0`).
    pub fn new(
        model: &Model,
        gains: AdaptiveSlidingGains,
        initial_estimates: Vector6<f64>,
    ) -> Self {
        let p = regressor::parameters(model);
        let mut p_rest = p;
        for k in [
            PLATFORM_MASS,
            PLATFORM_FIRST_MOMENT + 2,
            PLATFORM_INERTIA,
            PLATFORM_INERTIA + 1,
            PLATFORM_INERTIA + 2,
        ] {
            p_rest[k] = 0.0;
        }
        let layout = *model.layout();
        let p_r0 = Vector6::from_fn(|i, _| p[layout.coulomb(i)]);
        for i in 0..LEGS {
            p_rest[layout.coulomb(i)] = 0.0;
        }
        Self {
            gains,
            model: model.clone(),
            data: model.make_data(),
            p_rest,
            p_r0,
            p_hat0: initial_estimates,
            p_hat: initial_estimates,
            s: Vector6::zeros(),
            identifier: match gains.adaptation {
                Adaptation::Paper => None,
                Adaptation::LeastSquares(settings) => {
                    // θ = [m, m·c_z, Ixx_o, Iyy_o, Izz_o] from the initial p̂_a
                    let p = initial_estimates;
                    Some(MomentumLeastSquares::new(
                        model,
                        settings,
                        [p[0], p[4], p[1] + p[5], p[2] + p[5], p[3]],
                    ))
                }
            },
        }
    }

    /// The payload estimates `p̂_a = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]`.
    pub fn estimates(&self) -> &Vector6<f64> {
        &self.p_hat
    }
}

impl Controller for AdaptiveSliding {
    fn name(&self) -> &str {
        match (self.gains.robust, self.identifier.is_some()) {
            (true, false) => "Wu & Gu F_a + F_s",
            (false, false) => "Wu & Gu F_a",
            (true, true) => "Wu & Gu F_a + F_s, least-squares payload",
            (false, true) => "Wu & Gu F_a, least-squares payload",
        }
    }

    fn reset(&mut self) {
        self.p_hat = self.p_hat0;
        self.s = Vector6::zeros();
        if let Some(id) = &mut self.identifier {
            id.reset();
        }
    }

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let m = input.measured;
        let r = input.reference;
        let g = &self.gains;

        // reference velocity and acceleration, sliding variable
        let x_tilde = -pose_error(&r.pose, &m.pose);
        let xd_r = r.twist - x_tilde * g.lambda;
        let xdd_r = r.accel - (m.twist - r.twist) * g.lambda;
        self.s = m.twist - xd_r;

        // regressor Y(x, ẋ, Ẍ_r) and its parts
        inverse_position(&self.model, &mut self.data, &m.pose)?;
        let y = *regressor::regressor(&self.model, &mut self.data, &m.twist, &xdd_r);
        let y_a = regressor::wu_gu_payload_regressor(&self.data);
        let layout = self.model.layout();
        let y_r = SMatrix::<f64, 6, 6>::from_fn(|row, leg| y[(row, layout.coulomb(leg))]);
        let z_0 = y * self.p_rest;

        // (7) with the gains of (8); K_D lower during the initial identification
        let k_d = match g.identification {
            Some((k, until)) if input.time_s < until => k,
            _ => g.damping,
        };
        let mut wrench = y_a * self.p_hat + y_r * self.p_r0 + z_0 - self.s * k_d;
        if g.robust {
            for i in 0..6 {
                let k =
                    y_r.row(i).abs().sum() * g.friction_bound_n + g.disturbance_bound + g.reaching;
                wrench[i] -= k * sat(self.s[i] / g.boundary_layer);
            }
        }
        let forces = self
            .data
            .jacobian
            .transpose()
            .lu()
            .solve(&wrench)
            .ok_or(DynamicsError::SingularJacobian)?;

        match &mut self.identifier {
            // (11), stopped inside the boundary layer
            None => {
                if self.s.amax() > g.boundary_layer {
                    let rate = -(y_a.transpose() * self.s + (self.p_hat - self.p_hat0) * g.sigma)
                        * g.adaptation_gain;
                    self.p_hat += rate * input.period_s;
                }
            }
            // ours: least squares on the measured motion and the forces sent
            Some(id) => {
                id.update(&m.pose, &forces, input.period_s);
                self.p_hat = wu_gu_form(&id.payload());
            }
        }
        Ok(forces)
    }

    fn signal_names(&self) -> Vec<String> {
        SLIDING_SIGNALS
            .iter()
            .chain(ESTIMATE_SIGNALS.iter())
            .map(|s| s.to_string())
            .collect()
    }

    fn signals(&self, out: &mut [f64]) {
        out[..6].copy_from_slice(self.s.as_slice());
        out[6..12].copy_from_slice(self.p_hat.as_slice());
    }
}
