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
//! `X ⊖ X_d` is `[p − p_d; θ]`, `θ = log(R R_dᵀ)`, in {B}; its rate is
//! `[v − v_d; J_l⁻¹(θ)(ω − R R_dᵀ ω_d)]` (`math::so3::left_jacobian_inverse`),
//! not `Ẋ − Ẋ_d`, so `Ẍ_r = Ẍ_d − Λ·d/dt(X ⊖ X_d)` is the exact derivative of
//! `Ẋ_r` — what `ṡ = Ẍ − Ẍ_r` in the proof takes it to be.
//!
//! The regressor. The paper's proof (its §3.2) differentiates
//! `V = ½ sᵀ M s + ½ p̃ᵀ Γ⁻¹ p̃` and cancels `½ sᵀ Ṁ s` with `sᵀ C s` through the
//! skew symmetry of `Ṁ − 2C`: that needs the law in Slotine–Li form,
//! `Y_a p_a + Z = M(x) Ẍ_r + C(x, ẋ) Ẋ_r + G(x)`, so that the closed loop is
//! `M ṡ + C s = −K_D s − k ⊙ sat(s/Φ) + Y_a p̃_a + …`. That is the law here
//! ([`Coriolis::SlotineLi`], from `dynamics::coriolis` and
//! `regressor::platform_slotine_li_regressor`). Read literally, `F_a =
//! J⁻ᵀ(M Ẍ_r + H − K_D s)` with the paper's `H(X, Ẋ)` is `M Ẍ_r + C ẋ + G`, which
//! leaves `½ sᵀ Ṁ s` in `V̇` uncancelled ([`Coriolis::Bias`], kept to show what
//! it changes). `Y_a` holds the columns of `p_a = [m, Ixx, Iyy, Izz, m·r_z,
//! m·r_z²]` (`regressor::wu_gu_payload_columns`), `Y_r` the Coulomb friction
//! columns `Jᵢᵀ σ(q̇ᵢ)` of `p_r = [f_b1 … f_b6]`, and `Z_0` everything else at
//! the model's values (leg bodies, rotors, the rest of the friction).
//!
//! How the garbled text was read. (11) is `p̂̇_a = −Γ[Y_aᵀ s + σ(p̂_a − p_a0)]`
//! (the sign follows from their `V̇` with `p̃ = p̂ − p`); the paper gives no σ,
//! so it is a gain here. "Stop when the trajectories reach the boundary layers"
//! is read as: no adaptation while every `|s_i| ≤ Φ` ([`DeadZone`] offers the
//! alternatives). The lower `K_D` of the initial identification (their §4.1)
//! has no value in the paper; it is a gain with a duration here.
//!
//! The payload vector is not identifiable: the `m·r_z²` column of `Y_a` is the
//! sum of the `Ixx` and `Iyy` columns, so `Y_a n = 0` for
//! `n = (0, 1, 1, 0, 0, −1)` and the gradient law (11) with σ = 0 keeps
//! `nᵀΓ⁻¹p̂_a` constant: where it converges, it converges to the truth plus a
//! multiple of `Γn` fixed by the start ([`gradient_limit`]).

use hexapod_core::dynamics::{self, regressor};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::model::inertia::RIGID_BODY_PARAMETERS;
use hexapod_core::model::LEGS;
use hexapod_core::{Data, DynamicsError, Model, TaskVector};
use nalgebra::{Matrix6, SMatrix, SVector, Vector6};
use serde::Deserialize;

use crate::config::{self, ConfigError, ControllerConfig};
use crate::controller::MidReference;
use crate::controller::{
    pose_error, ControlError, ControlInput, Controller, Estimate, Reference, RunRecord,
};
use crate::identification::{
    wu_gu_form, ChangeDetection, LeastSquaresSettings, MomentumLeastSquares,
};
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
    /// How the regressor of (7) is read.
    pub coriolis: Coriolis,
    /// Where the gradient law (11) stops.
    pub dead_zone: DeadZone,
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

/// How the regressor behind (7) is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coriolis {
    /// `M Ẍ_r + C(x, ẋ) Ẋ_r + G` with `Ṁ − 2C` skew: what the paper's proof needs.
    SlotineLi,
    /// `M Ẍ_r + H(x, ẋ) = M Ẍ_r + C ẋ + G`: the printed `F_a` read literally.
    Bias,
}

/// Where the gradient law (11) stops learning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeadZone {
    /// No adaptation while every `|s_i| ≤ Φ` (the paper's "stop in the boundary layer").
    BoundaryLayer,
    /// Always adapt on `s`.
    None,
    /// Adapt on `s_Δ = s − Φ sat(s/Φ)`, which vanishes continuously inside the layer.
    SmoothDelta,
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
            coriolis: Coriolis::SlotineLi,
            dead_zone: DeadZone::BoundaryLayer,
        }
    }
}

/// The settings of one adaptive sliding controller: gains and the start of
/// its estimates `p̂_a0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSlidingConfig {
    /// The gains.
    pub gains: AdaptiveSlidingGains,
    /// `p̂_a0 = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]`.
    pub initial_estimates: Vector6<f64>,
}

/// The keys of `kind = "adaptive-sliding"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AdaptiveSlidingFile {
    lambda_per_s: Option<f64>,
    boundary_layer: Option<f64>,
    friction_bound_n: Option<f64>,
    disturbance_bound: Option<f64>,
    reaching: Option<f64>,
    damping: Option<f64>,
    adaptation_gain: Option<f64>,
    sigma: Option<f64>,
    robust: Option<bool>,
    identification_damping: Option<f64>,
    identification_duration_s: Option<f64>,
    initial_estimates: Option<[f64; 6]>,
    coriolis: Option<String>,
    dead_zone: Option<String>,
    adaptation: Option<String>,
    identification_filter_hz: Option<f64>,
    initial_covariance: Option<f64>,
    forgetting: Option<String>,
    change_threshold: Option<f64>,
    change_holdoff_s: Option<f64>,
}

/// Read and check the keys of `kind = "adaptive-sliding"` (defaults: the
/// paper's gains, `docs/scenario-format.md`).
pub fn config(table: &toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    let c: AdaptiveSlidingFile = config::read(table)?;
    let ck = config::checker();
    let paper = AdaptiveSlidingGains::paper();
    let opt = |name: &str, v: Option<f64>, default: f64| ck.positive(name, v.unwrap_or(default));
    let identification = match (c.identification_damping, c.identification_duration_s) {
        (Some(d), Some(t)) => Some((
            ck.positive("identification_damping", d)?,
            ck.positive("identification_duration_s", t)?,
        )),
        (None, None) => None,
        _ => {
            return Err(ConfigError::Invalid {
                key: "identification_damping".into(),
                value: "one of the pair".into(),
                expected: "both identification_damping and identification_duration_s, or neither"
                    .into(),
            })
        }
    };
    let initial_estimates =
        ck.vector6("initial_estimates", c.initial_estimates.unwrap_or([0.0; 6]))?;
    let least_squares = config::choice(
        "adaptation",
        c.adaptation.as_deref(),
        "paper",
        &[("paper", false), ("least-squares", true)],
    )?;
    let adaptation = if least_squares {
        let reset = config::choice(
            "forgetting",
            c.forgetting.as_deref(),
            "reset-on-change",
            &[("reset-on-change", true), ("none", false)],
        )?;
        if !reset && (c.change_threshold.is_some() || c.change_holdoff_s.is_some()) {
            return Err(config::only_with(
                if c.change_threshold.is_some() {
                    "change_threshold"
                } else {
                    "change_holdoff_s"
                },
                "forgetting = \"reset-on-change\"",
            ));
        }
        if c.dead_zone.is_some() {
            return Err(config::only_with("dead_zone", "adaptation = \"paper\""));
        }
        Adaptation::LeastSquares(LeastSquaresSettings {
            filter_hz: opt("identification_filter_hz", c.identification_filter_hz, 2.0)?,
            initial_covariance: opt("initial_covariance", c.initial_covariance, 1e4)?,
            change_detection: if reset {
                Some(ChangeDetection {
                    threshold: opt("change_threshold", c.change_threshold, 8.0)?,
                    holdoff_s: opt("change_holdoff_s", c.change_holdoff_s, 1.0)?,
                })
            } else {
                None
            },
        })
    } else {
        for (key, given) in [
            (
                "identification_filter_hz",
                c.identification_filter_hz.is_some(),
            ),
            ("initial_covariance", c.initial_covariance.is_some()),
            ("forgetting", c.forgetting.is_some()),
            ("change_threshold", c.change_threshold.is_some()),
            ("change_holdoff_s", c.change_holdoff_s.is_some()),
        ] {
            if given {
                return Err(config::only_with(key, "adaptation = \"least-squares\""));
            }
        }
        Adaptation::Paper
    };
    let gains = AdaptiveSlidingGains {
        lambda: opt("lambda_per_s", c.lambda_per_s, paper.lambda)?,
        boundary_layer: opt("boundary_layer", c.boundary_layer, paper.boundary_layer)?,
        friction_bound_n: ck.non_negative(
            "friction_bound_n",
            c.friction_bound_n.unwrap_or(paper.friction_bound_n),
        )?,
        disturbance_bound: ck.non_negative(
            "disturbance_bound",
            c.disturbance_bound.unwrap_or(paper.disturbance_bound),
        )?,
        reaching: ck.non_negative("reaching", c.reaching.unwrap_or(paper.reaching))?,
        damping: opt("damping", c.damping, paper.damping)?,
        adaptation_gain: ck.non_negative(
            "adaptation_gain",
            c.adaptation_gain.unwrap_or(paper.adaptation_gain),
        )?,
        sigma: ck.non_negative("sigma", c.sigma.unwrap_or(paper.sigma))?,
        robust: c.robust.unwrap_or(true),
        identification,
        adaptation,
        coriolis: config::choice(
            "coriolis",
            c.coriolis.as_deref(),
            "slotine-li",
            &[
                ("slotine-li", Coriolis::SlotineLi),
                ("bias", Coriolis::Bias),
            ],
        )?,
        dead_zone: config::choice(
            "dead_zone",
            c.dead_zone.as_deref(),
            "boundary-layer",
            &[
                ("boundary-layer", DeadZone::BoundaryLayer),
                ("none", DeadZone::None),
                ("s-delta", DeadZone::SmoothDelta),
            ],
        )?,
    };
    Ok(Box::new(AdaptiveSlidingConfig {
        gains,
        initial_estimates,
    }))
}

impl ControllerConfig for AdaptiveSlidingConfig {
    fn kind(&self) -> &'static str {
        "adaptive-sliding"
    }

    fn name(&self) -> String {
        AdaptiveSliding::name_of(&self.gains)
    }

    fn build(&self, model: &Model) -> Box<dyn Controller> {
        Box::new(AdaptiveSliding::new(
            model,
            self.gains,
            self.initial_estimates,
        ))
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

/// The recorded signal that says whether the gradient law ran at a tick (1) or not (0).
pub const ADAPTING_SIGNAL: &str = "adapting";

/// The recorded count of the least-squares identifier's covariance resets.
pub const RESETS_SIGNAL: &str = "identifier_resets";

/// Names of Wu & Gu's payload parameters, in the order of `p_a`.
pub const PAYLOAD_NAMES: [&str; 6] = ["m", "Ixx", "Iyy", "Izz", "m_rz", "m_rz2"];

/// Units of Wu & Gu's payload parameters, in the order of `p_a`.
pub const PAYLOAD_UNITS: [&str; 6] = ["kg", "kg·m²", "kg·m²", "kg·m²", "kg·m", "kg·m²"];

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

/// The direction `n = (0, 1, 1, 0, 0, −1)` of `p_a` that `Y_a` never sees.
pub fn null_direction() -> Vector6<f64> {
    Vector6::new(0.0, 1.0, 1.0, 0.0, 0.0, -1.0)
}

/// The true `p_a` of a platform whose centre of mass is on the z axis of {P}:
/// `[m, Ixx, Iyy, Izz, m·c_z, m·c_z²]` with the inertia about the centre of mass.
pub fn payload_parameters(platform: &hexapod_core::model::RigidInertia) -> Vector6<f64> {
    let m = platform.mass_kg;
    let c = platform.com_m.z;
    let i = &platform.inertia_com_kg_m2;
    Vector6::new(m, i[(0, 0)], i[(1, 1)], i[(2, 2)], m * c, m * c * c)
}

/// Where the gradient law (11) with σ = 0 and an isotropic `Γ = γE₆` goes if
/// it converges, from the start `start`: `Y_a n = 0` keeps `nᵀΓ⁻¹p̂ = nᵀp̂/γ`
/// constant, so the limit is `truth + c·n` with `c = nᵀ(start − truth)/(nᵀn)`
/// (for any `γ`). From zero on the paper's payload: `[45.2, 4.675, 5.375,
/// 11.3, 11.3, 10.05]`.
pub fn gradient_limit(truth: &Vector6<f64>, start: &Vector6<f64>) -> Vector6<f64> {
    let n = null_direction();
    truth + n * (n.dot(&(start - truth)) / n.dot(&n))
}

/// The information matrix `∫ Y_aᵀ Y_a dt` of Wu & Gu's payload columns along
/// the reference `reference(t) = (x, ẋ, ẍ)` in pose coordinates, over
/// `[0, duration_s)` at steps of `dt_s` [s], on `model`. At the reference
/// motion both readings of the regressor coincide (`Ẋ_r = ẋ_d`).
pub fn information_matrix(
    model: &Model,
    reference: &dyn Fn(f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>),
    duration_s: f64,
    dt_s: f64,
) -> Matrix6<f64> {
    let mut data = model.make_data();
    let mut info = Matrix6::zeros();
    let steps = (duration_s / dt_s).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt_s;
        let (x, xd, xdd) = reference(t);
        let Ok(r) = Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd) else {
            continue;
        };
        let yp =
            regressor::platform_slotine_li_regressor(model, &data, &r.twist, &r.twist, &r.accel);
        let ya = regressor::wu_gu_payload_columns(&yp);
        info += ya.transpose() * ya * dt_s;
    }
    info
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
    dynamics::mass_matrix(model, &mut data);
    let mu_min = data.mass_matrix.symmetric_eigenvalues().min();
    (gains.damping + k_max / gains.boundary_layer) * period_s / mu_min
}

/// The reference velocity `Ẋ_r = Ẋ_d − Λ X̃` and its exact derivative
/// `Ẍ_r = Ẍ_d − Λ·d/dt X̃` for the pose `pose` moving with `twist` and the
/// reference `(ref_pose, ref_twist, ref_accel)`, with `X̃ = [p − p_d; θ]`,
/// `θ = log(R R_dᵀ)`, `d/dt X̃ = [v − v_d; J_l⁻¹(θ)(ω − R R_dᵀ ω_d)]`.
pub fn reference_motion(
    ref_pose: &hexapod_core::Pose,
    ref_twist: &TaskVector,
    ref_accel: &TaskVector,
    pose: &hexapod_core::Pose,
    twist: &TaskVector,
    lambda: f64,
) -> (TaskVector, TaskVector) {
    let x_tilde = -pose_error(ref_pose, pose);
    let theta = x_tilde.fixed_rows::<3>(3).into_owned();
    let e = (pose.rotation * ref_pose.rotation.inverse()).to_rotation_matrix();
    let omega = twist.fixed_rows::<3>(3).into_owned();
    let omega_d = ref_twist.fixed_rows::<3>(3).into_owned();
    let theta_rate = hexapod_core::math::so3::left_jacobian_inverse(&theta) * (omega - e * omega_d);
    let lin = twist.fixed_rows::<3>(0) - ref_twist.fixed_rows::<3>(0);
    let x_tilde_rate = TaskVector::new(
        lin.x,
        lin.y,
        lin.z,
        theta_rate.x,
        theta_rate.y,
        theta_rate.z,
    );
    (
        ref_twist - x_tilde * lambda,
        ref_accel - x_tilde_rate * lambda,
    )
}

/// The parts of law (7) at one state.
struct LawTerms {
    y_a: SMatrix<f64, 6, 6>,
    y_r: SMatrix<f64, 6, 6>,
    z_0: TaskVector,
}

/// Wu & Gu's adaptive sliding controller.
#[derive(Debug, Clone)]
pub struct AdaptiveSliding {
    gains: AdaptiveSlidingGains,
    model: Model,
    data: Data,
    /// Model parameters with the payload and Coulomb entries zeroed: `Z_0 = Y·p_rest`.
    p_rest: SVector<f64, { regressor::MAX_PARAMETERS }>,
    /// The payload part of the model's platform parameters (zero elsewhere).
    platform_payload: SVector<f64, RIGID_BODY_PARAMETERS>,
    /// Nominal Coulomb friction per leg `p_r0` [N].
    p_r0: Vector6<f64>,
    p_hat0: Vector6<f64>,
    p_hat: Vector6<f64>,
    s: Vector6<f64>,
    adapting: bool,
    identifier: Option<MomentumLeastSquares>,
    name: String,
}

/// The entries of the platform's ten parameters that Wu & Gu's payload covers.
const PAYLOAD_ENTRIES: [usize; 5] = [
    regressor::PLATFORM_MASS,
    regressor::PLATFORM_FIRST_MOMENT + 2,
    regressor::PLATFORM_INERTIA,
    regressor::PLATFORM_INERTIA + 1,
    regressor::PLATFORM_INERTIA + 2,
];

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
        let mut platform_payload = SVector::<f64, RIGID_BODY_PARAMETERS>::zeros();
        for k in PAYLOAD_ENTRIES {
            platform_payload[k] = p[k];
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
            platform_payload,
            p_r0,
            p_hat0: initial_estimates,
            p_hat: initial_estimates,
            s: Vector6::zeros(),
            adapting: false,
            name: Self::name_of(&gains),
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

    fn name_of(gains: &AdaptiveSlidingGains) -> String {
        let law = if gains.robust { "F_a + F_s" } else { "F_a" };
        let learning = match gains.adaptation {
            Adaptation::Paper => "",
            Adaptation::LeastSquares(_) => ", least-squares payload",
        };
        let reading = match gains.coriolis {
            Coriolis::SlotineLi => "",
            Coriolis::Bias => ", M Ẍ_r + H",
        };
        format!("Wu & Gu {law}{learning}{reading}")
    }

    /// The payload estimates `p̂_a = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]`.
    pub fn estimates(&self) -> &Vector6<f64> {
        &self.p_hat
    }

    /// The sliding variable `s` of the last step [m/s, rad/s].
    pub fn sliding_variable(&self) -> &Vector6<f64> {
        &self.s
    }

    /// `Y_a`, `Y_r` and `Z_0` of (7) at the measured state moving with
    /// `twist`, for `Ẋ_r`, `Ẍ_r`, as the gains' reading of the regressor says.
    /// Position kinematics of the measured pose must be in `self.data`.
    fn law_terms(&mut self, twist: &TaskVector, xd_r: &TaskVector, xdd_r: &TaskVector) -> LawTerms {
        let (model, data) = (&self.model, &mut self.data);
        let layout = *model.layout();
        match self.gains.coriolis {
            Coriolis::SlotineLi => {
                // M Ẍ_r + C Ẋ_r + G of the whole model, less its payload part
                let yp = regressor::platform_slotine_li_regressor(model, data, twist, xd_r, xdd_r);
                let y_a = regressor::wu_gu_payload_columns(&yp);
                let whole = dynamics::slotine_li(model, data, twist, xd_r, xdd_r);
                // friction at the measured rates: Coulomb by Y_r, the rest in Z_0
                let mut y_r = SMatrix::<f64, 6, 6>::zeros();
                let mut rest = TaskVector::zeros();
                for (i, leg) in model.legs().iter().enumerate() {
                    let qd = data.qd_m_s[i];
                    let row = data.jacobian.row(i).transpose();
                    let f = &leg.friction;
                    y_r.set_column(i, &(row * f.sigma(qd)));
                    rest += row * (f.force_n(qd) - f.coulomb_n * f.sigma(qd));
                }
                let z_0 = whole - yp * self.platform_payload + rest;
                LawTerms { y_a, y_r, z_0 }
            }
            Coriolis::Bias => {
                let y = *regressor::regressor(model, data, twist, xdd_r);
                LawTerms {
                    y_a: regressor::wu_gu_payload_regressor(data),
                    y_r: SMatrix::<f64, 6, 6>::from_fn(|row, leg| y[(row, layout.coulomb(leg))]),
                    z_0: y * self.p_rest,
                }
            }
        }
    }

    /// The switching gains (8) from the Coulomb columns `y_r`.
    fn switching_gains(&self, y_r: &SMatrix<f64, 6, 6>) -> Vector6<f64> {
        let g = &self.gains;
        Vector6::from_fn(|i, _| {
            y_r.row(i).abs().sum() * g.friction_bound_n + g.disturbance_bound + g.reaching
        })
    }
}

impl Controller for AdaptiveSliding {
    fn mid_reference(&self) -> MidReference {
        MidReference::None
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        self.p_hat = self.p_hat0;
        self.s = Vector6::zeros();
        self.adapting = false;
        if let Some(id) = &mut self.identifier {
            id.reset();
        }
    }

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let m = input.measured;
        let r = input.reference;
        let g = self.gains;

        // reference velocity and acceleration, sliding variable
        let (xd_r, xdd_r) =
            reference_motion(&r.pose, &r.twist, &r.accel, &m.pose, &m.twist, g.lambda);
        self.s = m.twist - xd_r;

        // the regressor's parts at the measured state
        inverse_position(&self.model, &mut self.data, &m.pose)?;
        let LawTerms { y_a, y_r, z_0 } = self.law_terms(&m.twist, &xd_r, &xdd_r);

        // (7) with the gains of (8); K_D lower during the initial identification
        let k_d = match g.identification {
            Some((k, until)) if input.time_s < until => k,
            _ => g.damping,
        };
        let mut wrench = y_a * self.p_hat + y_r * self.p_r0 + z_0 - self.s * k_d;
        if g.robust {
            let k = self.switching_gains(&y_r);
            for i in 0..6 {
                wrench[i] -= k[i] * sat(self.s[i] / g.boundary_layer);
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
            // (11), with its dead zone
            None => {
                let phi = g.boundary_layer;
                let drive = match g.dead_zone {
                    DeadZone::BoundaryLayer if self.s.amax() <= phi => None,
                    DeadZone::BoundaryLayer | DeadZone::None => Some(self.s),
                    DeadZone::SmoothDelta => Some(self.s.map(|si| si - phi * sat(si / phi))),
                };
                self.adapting = drive.is_some();
                if let Some(s) = drive {
                    let rate = -(y_a.transpose() * s + (self.p_hat - self.p_hat0) * g.sigma)
                        * g.adaptation_gain;
                    self.p_hat += rate * input.period_s;
                }
            }
            // ours: least squares on the measured motion and the forces sent
            Some(id) => {
                id.update(&m.pose, &forces, input.period_s);
                self.p_hat = wu_gu_form(&id.payload());
                self.adapting = true;
            }
        }
        Ok(forces)
    }

    fn signal_names(&self) -> Vec<String> {
        let mut names: Vec<String> = SLIDING_SIGNALS
            .iter()
            .chain(ESTIMATE_SIGNALS.iter())
            .chain(std::iter::once(&ADAPTING_SIGNAL))
            .map(|s| s.to_string())
            .collect();
        if self.identifier.is_some() {
            names.push(RESETS_SIGNAL.to_string());
        }
        names
    }

    fn signals(&self, out: &mut [f64]) {
        out[..6].copy_from_slice(self.s.as_slice());
        out[6..12].copy_from_slice(self.p_hat.as_slice());
        out[12] = if self.adapting { 1.0 } else { 0.0 };
        if let Some(id) = &self.identifier {
            out[13] = id.resets() as f64;
        }
    }

    fn estimates(&self, plant: &Model) -> Vec<Estimate> {
        let truth = payload_parameters(plant.platform());
        // the gradient law sees only m, Izz, m·r_z apart; least squares with
        // m·r_z² = (m·r_z)²/m determines the five of Table 1
        let identifiable = match self.gains.adaptation {
            Adaptation::Paper => [true, false, false, true, true, false],
            Adaptation::LeastSquares(_) => [true, true, true, true, true, false],
        };
        (0..6)
            .map(|k| Estimate {
                name: PAYLOAD_NAMES[k].to_string(),
                unit: PAYLOAD_UNITS[k].to_string(),
                column: ESTIMATE_SIGNALS[k].to_string(),
                truth: Some(truth[k]),
                paper: PAPER_TABLE_1[k],
                paper_true: None,
                identifiable: identifiable[k],
                group: None,
                adapting_column: match self.gains.adaptation {
                    Adaptation::Paper => Some(ADAPTING_SIGNAL.to_string()),
                    Adaptation::LeastSquares(_) => None,
                },
            })
            .collect()
    }

    fn figures(&self, run: &dyn RunRecord) -> Vec<(String, serde_json::Value)> {
        let g = &self.gains;
        let mut out = Vec::new();

        // the two obstacles of the paper's identification, measured on this run
        let reference = |t: f64| run.reference(t);
        let info = information_matrix(&self.model, &reference, run.duration_s(), 1e-3);
        let mut eig: Vec<f64> = info.symmetric_eigenvalues().iter().copied().collect();
        eig.sort_by(f64::total_cmp);
        let s_cols: Vec<Vec<f64>> = SLIDING_SIGNALS
            .iter()
            .map(|c| run.column(c).unwrap_or_default())
            .collect();
        let n = s_cols[0].len();
        let inside = (0..n)
            .filter(|&k| s_cols.iter().all(|c| c[k].abs() <= g.boundary_layer))
            .count();
        let (k_min, payload_max) = self.dead_zone_margin(run);
        out.push((
            "identification_obstacles".to_string(),
            serde_json::json!({
                "information_eigenvalues": eig,
                "information_eigenvalue_ratio": eig[0] / eig[5],
                "ticks_inside_boundary_layer": inside as f64 / n.max(1) as f64,
                "layer_gain_times_period_over_mass": layer_gain_product(&self.model, g, run.period_s()),
                "sampled_layer_limit": crate::laws::sampled_layer_limit(run.period_s(), run.drive_lag_s()),
                "switching_gain_min_per_axis": k_min.as_slice(),
                "payload_force_max_per_axis": payload_max.as_slice(),
            }),
        ));

        // where the gradient law can go: its invariant and its predicted limit
        if g.adaptation == Adaptation::Paper {
            let end = run.duration_s() - run.period_s();
            let truth = payload_parameters(run.plant_at(end).platform());
            let limit = gradient_limit(&truth, &self.p_hat0);
            let nd = null_direction();
            let columns: Vec<Vec<f64>> = ESTIMATE_SIGNALS
                .iter()
                .map(|c| run.column(c).unwrap_or_default())
                .collect();
            let at =
                |k: usize| Vector6::from_fn(|p, _| columns[p].get(k).copied().unwrap_or(f64::NAN));
            let last = columns[0].len().saturating_sub(1);
            let p_end = at(last);
            out.push((
                "gradient_limit".to_string(),
                serde_json::json!({
                    "predicted": limit.as_slice(),
                    "applies": g.sigma == 0.0,
                    "invariant_start": nd.dot(&self.p_hat0),
                    "invariant_end": nd.dot(&p_end),
                    "distance_end_to_predicted": (p_end - limit).norm(),
                    "distance_end_to_truth": (p_end - truth).norm(),
                    "adapting_fraction": run
                        .column(ADAPTING_SIGNAL)
                        .map(|a| a.iter().sum::<f64>() / a.len().max(1) as f64),
                }),
            ));
        }
        out
    }
}

impl AdaptiveSliding {
    /// Along the reference: the smallest switching gain (8) per axis, and the
    /// largest force of the whole payload `|Y_a p_a|` per axis — what the
    /// estimates from zero leave out. Where every `k_i` exceeds it, `|s|` stays
    /// inside the layer whatever the sampling, and the dead zone stops (11).
    fn dead_zone_margin(&self, run: &dyn RunRecord) -> (Vector6<f64>, Vector6<f64>) {
        let model = &self.model;
        let mut data = model.make_data();
        let truth = payload_parameters(model.platform());
        let mut k_min = Vector6::<f64>::repeat(f64::INFINITY);
        let mut payload_max = Vector6::<f64>::zeros();
        let steps = (run.duration_s() / 1e-2).round() as usize;
        for k in 0..steps {
            let t = k as f64 * 1e-2;
            let (x, xd, xdd) = run.reference(t);
            let Ok(r) = Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd) else {
                continue;
            };
            let yp = regressor::platform_slotine_li_regressor(
                model, &data, &r.twist, &r.twist, &r.accel,
            );
            let force = regressor::wu_gu_payload_columns(&yp) * truth;
            let y_r = SMatrix::<f64, 6, 6>::from_fn(|row, leg| {
                data.jacobian[(leg, row)] * model.legs()[leg].friction.sigma(data.qd_m_s[leg])
            });
            let gains = self.switching_gains(&y_r);
            for i in 0..6 {
                k_min[i] = k_min[i].min(gains[i]);
                payload_max[i] = payload_max[i].max(force[i].abs());
            }
        }
        (k_min, payload_max)
    }
}
