//! Kim, Kim & Ryu's robust adaptive independent-joint control (2001): each
//! slider is its own second-order system `m q̈ + c q̇ + k q + f sgn q̇ = u + d`
//! (their (10)) with unknown mass, damping, stiffness and Coulomb force, and
//! whatever the links and the platform add is the disturbance `d`. Per axis,
//! from the encoder alone:
//!
//! ```text
//! e = q − q_d,   s = ė + a1 e + a0 ∫e                                (11)
//! q̇_r = q̇_d − a1 e − a0 ∫e,   q̈_r = q̈_d − a1 ė − a0 e                (13)
//! u = m̂ q̈_r + ĉ y_c + k̂ y_k + f̂ y_f − b1 s − b2 ∫s − h sat(s/Φ)      (16)
//! θ̂' = −Γ y s   while |s| ≥ Φ, none inside the boundary layer          (24)
//! ```
//!
//! (or, as an option, `θ̂' = −Γ y s_Δ` with `s_Δ = s − Φ sat(s/Φ)`).
//!
//! How the printed text was read: (14) and (24) write `q̇_r` where the
//! derivation ((15), (18), (21)) has `q̈_r`; (23) writes `b_i` for `b1`. The
//! printed signs are those of `e = q − q_d`.
//!
//! The regressor `y = [y_m, y_c, y_k, y_f]` is either the paper's, from the
//! measured signals `[q̈_r, q̇, q, sgn q̇]`, or from the desired ones
//! `[q̈_d, q̇_d, q_d, sgn q̇_d]` (desired compensation, the paper's ref. [7]).
//! The paper's one has a drift built in: `q̈_r` holds `−a1 ė`, so `m̂' =
//! −γ s q̈_r` holds `+γ a1 s ė ≈ γ a1 ė²`, positive on every tick the law
//! runs, and the differenced encoder velocity makes `ė` noisy; the
//! controller accumulates that share of `m̂'` (`mass_drift` in its figures).
//! With the desired regressor, per-parameter gains and bounds (projection)
//! the estimates stay put ("protected"). An optional friction feed-forward
//! adds a Stribeck model driven by `q̇_d`, whose sign at a reversal is
//! exact where the measured one of a differenced 4 µm encoder is not.
//!
//! Two options make the estimates adapt where the tracking error cannot move
//! them (`docs/papers.md`, "Kim from a wrong start"). *Composite adaptation*
//! adds the error of the model's prediction of the force the law applies,
//! `ε = θ̂ᵀ y_d + ĝ g + f_ff − u`, `y_d = [q̈_d, q̇_d, q_d, sgn q̇_d]`, which
//! is what the feedback (`b2 ∫s` above all) supplies beyond the model, by
//! recursive least squares (`θ̂ ← θ̂ − P φ ε/(λ + φᵀPφ)`, `φ = [y_d; g]`) on
//! the ticks where `|q̇_d|` is at least a speed, since near a reversal the
//! slider sticks and the force is Stribeck's, in no term of the model.
//! Least squares, not a gradient: on a circle the columns of `φ` are far
//! from orthogonal, and a gradient wanders along their correlations. *Gravity*: the force along each axis that holds the
//! controller's model still at the desired pose, `g = G(x_d)`, times an
//! adapted scale `ĝ`; without it the pose-dependent share of gravity, in
//! phase with `q̈_d` on a steady motion, is fitted as mass.
//!
//! With `m̂ = m` and no disturbance, inside the layer the loop of each axis
//! is `m ṡ + b1′ s + b2 ∫s = 0`, `b1′ = b1 + h/Φ`, i.e.
//! `(m p² + b1′ p + b2)(p² + a1 p + a0)·∬e = 0`; the gains can be given as
//! the double roots of both factors.

use hexapod_core::dynamics;
use hexapod_core::kinematics::inverse_position;
use hexapod_core::math::sign;
use hexapod_core::model::JointFriction;
use hexapod_core::{Data, Model, Pose, TaskVector, LEGS};
use nalgebra::{Complex, Matrix4x6, Matrix5, Vector4, Vector5, Vector6};
use serde::Deserialize;

use crate::config::{self, ConfigError, ControllerConfig};
use crate::controller::MidReference;
use crate::controller::{ControlError, ControlInput, Controller, Estimate, RunRecord};
use crate::laws::{loop_margins, sat, Margins};

/// Which signals the adaptation and the model terms use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regressor {
    /// The paper's: `[q̈_r, q̇, q, sgn q̇]`, measured.
    Measured,
    /// `[q̈_d, q̇_d, q_d, sgn q̇_d]`, from the reference.
    Desired,
}

/// What the adaptation is driven by outside the boundary layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdaptationSignal {
    /// The paper's: `s` itself while `|s| ≥ Φ`, nothing inside.
    Sliding,
    /// `s_Δ = s − Φ sat(s/Φ)`: nothing inside, and continuous at the edge, so
    /// that a noise excursion just past `Φ` moves the estimates by little.
    Delta,
}

/// The loop's gains as the paper names them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopGains {
    /// `a1` [1/s].
    pub a1_per_s: f64,
    /// `a0` [1/s²].
    pub a0_per_s2: f64,
    /// `b1` [N·s/m].
    pub b1_n_s_m: f64,
    /// `b2` [N/m].
    pub b2_n_m: f64,
    /// `h`, the robust term's amplitude [N].
    pub robust_gain_n: f64,
    /// `Φ`, the boundary layer on `s` [m/s].
    pub boundary_layer_m_s: f64,
}

impl LoopGains {
    /// `b1′ = b1 + h/Φ` [N·s/m]: the damping on `s` inside the layer.
    pub fn b1_effective(&self) -> f64 {
        self.b1_n_s_m + self.robust_gain_n / self.boundary_layer_m_s
    }
}

/// How the scenario gives the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopDesign {
    /// The paper's gains as they are.
    Gains {
        /// `a1` [1/s].
        a1_per_s: f64,
        /// `a0` [1/s²].
        a0_per_s2: f64,
        /// `b1` [N·s/m].
        b1_n_s_m: f64,
        /// `b2` [N/m].
        b2_n_m: f64,
    },
    /// Double roots: `p² + a1 p + a0 = (p + ω_e)²` and
    /// `m p² + b1′ p + b2 = m (p + ω_s)²` for the nominal mass `m`.
    Poles {
        /// `ω_e` [rad/s].
        error_rad_s: f64,
        /// `ω_s` [rad/s].
        sliding_rad_s: f64,
    },
}

/// What the scenario asks of a Kim, Kim & Ryu controller; the numbers that
/// depend on the model (nominal mass, feed-forward friction) are settled
/// when it is built.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustAdaptiveJointConfig {
    /// The loop.
    pub design: LoopDesign,
    /// `h` [N].
    pub robust_gain_n: f64,
    /// `Φ` [m/s].
    pub boundary_layer_m_s: f64,
    /// Nominal mass of every axis [kg]; `None`: the model's mean effective
    /// mass at home.
    pub nominal_mass_kg: Option<f64>,
    /// `Γ = diag(γ_m, γ_c, γ_k, γ_f)` [m̂: kg·s/m², …, in the units that make
    /// `θ̂' = −Γ y s` consistent].
    pub adaptation_gains: [f64; 4],
    /// The regressor.
    pub regressor: Regressor,
    /// What drives the adaptation.
    pub adaptation_signal: AdaptationSignal,
    /// Bounds `[lo, hi]` of `m̂, ĉ, k̂, f̂` (projection); `None` for none.
    pub bounds: [Option<[f64; 2]>; 4],
    /// `θ̂(0) = [m̂, ĉ, k̂, f̂]`; `None` for the mass: the nominal mass.
    pub initial: (Option<f64>, [f64; 3]),
    /// Friction feed-forward, driven by `q̇_d`: each coefficient given, or the
    /// model's where `None`; no feed-forward when the whole is `None`.
    pub friction_feedforward: Option<FeedForwardFile>,
    /// Composite adaptation on the force's prediction error; `None`: none.
    pub composite: Option<Composite>,
    /// The model's gravity along each axis, scaled by an adapted `ĝ`;
    /// `None`: gravity is left to the disturbance, as the paper does.
    pub gravity: Option<Gravity>,
}

/// Composite adaptation: recursive least squares on the force's prediction
/// error besides the tracking term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Composite {
    /// How far from the truth `m̂, ĉ, k̂, f̂` may start, one standard
    /// deviation [kg, N·s/m, N/m, N]; 0 keeps that estimate out of it.
    pub prior_std: [f64; 4],
    /// The force the model cannot explain tick by tick, one standard
    /// deviation [N]; with `prior_std` it weighs the start against the data,
    /// `P(0) = diag(prior_std², ĝ's)/noise²`.
    pub noise_n: f64,
    /// The prediction adapts only while `|q̇_d|` is at least this [m/s]…
    pub min_speed_m_s: f64,
    /// …and has been for this long [s]: what a reversal leaves in the loop
    /// (the error of the stuck slider, decaying) is in no term of the model.
    pub settle_s: f64,
    /// The data's memory, `λ = exp(−T/forgetting_s)` [s]; `None`: all of it.
    pub forgetting_s: Option<f64>,
}

/// The gravity term `ĝ g` of every axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gravity {
    /// How far from the truth `ĝ` may start, one standard deviation [1]
    /// (0: a fixed scale; it adapts only in the composite's least squares).
    pub prior_std: f64,
    /// `ĝ(0)` [1].
    pub initial_scale: f64,
    /// Bounds of `ĝ` (projection).
    pub bounds: Option<[f64; 2]>,
}

/// The keys of `composite`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CompositeFile {
    prior_std: Option<[f64; 4]>,
    noise_n: Option<f64>,
    min_speed_m_s: Option<f64>,
    settle_s: Option<f64>,
    forgetting_s: Option<f64>,
}

/// The keys of `gravity`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GravityFile {
    prior_std: Option<f64>,
    initial_scale: Option<f64>,
    bounds: Option<[f64; 2]>,
}

/// The keys of `friction_feedforward`, each defaulting to the model's.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeedForwardFile {
    /// `fc` [N].
    pub coulomb_n: Option<f64>,
    /// `fs` [N].
    pub static_n: Option<f64>,
    /// `vs` [m/s].
    pub stribeck_velocity_m_s: Option<f64>,
    /// `b` [N·s/m].
    pub viscous_n_s_m: Option<f64>,
    /// `ε` [m/s].
    pub smoothing_m_s: Option<f64>,
}

/// The keys of `kind = "robust-adaptive-joint"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobustAdaptiveJointFile {
    error_poles_rad_s: Option<f64>,
    sliding_poles_rad_s: Option<f64>,
    a1_per_s: Option<f64>,
    a0_per_s2: Option<f64>,
    b1_n_s_m: Option<f64>,
    b2_n_m: Option<f64>,
    nominal_mass_kg: Option<f64>,
    robust_gain_n: Option<f64>,
    boundary_layer_m_s: Option<f64>,
    adaptation_gain: Option<f64>,
    adaptation_gains: Option<[f64; 4]>,
    regressor: Option<String>,
    adaptation_signal: Option<String>,
    mass_bounds_kg: Option<[f64; 2]>,
    damping_bounds_n_s_m: Option<[f64; 2]>,
    stiffness_bounds_n_m: Option<[f64; 2]>,
    coulomb_bounds_n: Option<[f64; 2]>,
    initial_estimates: Option<[f64; 4]>,
    friction_feedforward: Option<FeedForwardFile>,
    composite: Option<CompositeFile>,
    gravity: Option<GravityFile>,
}

const KIND: &str = "robust-adaptive-joint";
const BOUND_KEYS: [&str; 4] = [
    "mass_bounds_kg",
    "damping_bounds_n_s_m",
    "stiffness_bounds_n_m",
    "coulomb_bounds_n",
];

/// A bound `[lo, hi]` of `key`: finite, `lo < hi`.
fn interval(ck: &config::Checker, key: &str, b: [f64; 2]) -> Result<[f64; 2], ConfigError> {
    let b = ck.array(key, b)?;
    if b[0] >= b[1] {
        return Err(ck.invalid(
            key,
            format!("[{}, {}]", b[0], b[1]),
            "[lo, hi] with lo < hi",
        ));
    }
    Ok(b)
}

/// Read and check the keys of `kind = "robust-adaptive-joint"`
/// (`docs/scenario-format.md`).
pub fn config(table: &toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    let c: RobustAdaptiveJointFile = config::read(table)?;
    let ck = config::checker();
    let design = match (
        c.error_poles_rad_s,
        c.sliding_poles_rad_s,
        c.a1_per_s,
        c.a0_per_s2,
        c.b1_n_s_m,
        c.b2_n_m,
    ) {
        (Some(e), Some(s), None, None, None, None) => LoopDesign::Poles {
            error_rad_s: ck.positive("error_poles_rad_s", e)?,
            sliding_rad_s: ck.positive("sliding_poles_rad_s", s)?,
        },
        (None, None, Some(a1), Some(a0), Some(b1), Some(b2)) => LoopDesign::Gains {
            a1_per_s: ck.positive("a1_per_s", a1)?,
            a0_per_s2: ck.non_negative("a0_per_s2", a0)?,
            b1_n_s_m: ck.non_negative("b1_n_s_m", b1)?,
            b2_n_m: ck.non_negative("b2_n_m", b2)?,
        },
        _ => {
            return Err(ConfigError::Invalid {
                key: "error_poles_rad_s".into(),
                value: "an incomplete or mixed set of loop keys".into(),
                expected: "error_poles_rad_s and sliding_poles_rad_s, or all of a1_per_s, \
                           a0_per_s2, b1_n_s_m and b2_n_m"
                    .into(),
            })
        }
    };
    let adaptation_gains = match (c.adaptation_gain, c.adaptation_gains) {
        (Some(g), None) => [ck.non_negative("adaptation_gain", g)?; 4],
        (None, Some(g)) => ck.array("adaptation_gains", g).and_then(|g| {
            for x in g {
                ck.non_negative("adaptation_gains", x)?;
            }
            Ok(g)
        })?,
        _ => {
            return Err(ConfigError::Invalid {
                key: "adaptation_gain".into(),
                value: "both or neither of adaptation_gain and adaptation_gains".into(),
                expected: "one γ for every parameter (adaptation_gain, the paper's) or four \
                           (adaptation_gains = [γ_m, γ_c, γ_k, γ_f])"
                    .into(),
            })
        }
    };
    let raw_bounds = [
        c.mass_bounds_kg,
        c.damping_bounds_n_s_m,
        c.stiffness_bounds_n_m,
        c.coulomb_bounds_n,
    ];
    let mut bounds = [None; 4];
    for k in 0..4 {
        bounds[k] = raw_bounds[k]
            .map(|b| interval(&ck, BOUND_KEYS[k], b))
            .transpose()?;
    }
    let initial = match c.initial_estimates {
        Some(v) => {
            let v = ck.array("initial_estimates", v)?;
            (Some(v[0]), [v[1], v[2], v[3]])
        }
        None => (None, [0.0; 3]),
    };
    for k in 0..4 {
        if let Some([lo, hi]) = bounds[k] {
            let x = match k {
                0 => match initial.0 {
                    Some(m) => m,
                    None => continue,
                },
                _ => initial.1[k - 1],
            };
            if x < lo || x > hi {
                return Err(ck.invalid(
                    "initial_estimates",
                    x,
                    &format!("an estimate inside {} = [{lo}, {hi}]", BOUND_KEYS[k]),
                ));
            }
        }
    }
    if let Some(ff) = &c.friction_feedforward {
        for (key, v) in [
            ("friction_feedforward.coulomb_n", ff.coulomb_n),
            ("friction_feedforward.static_n", ff.static_n),
            ("friction_feedforward.viscous_n_s_m", ff.viscous_n_s_m),
            ("friction_feedforward.smoothing_m_s", ff.smoothing_m_s),
        ] {
            if let Some(x) = v {
                ck.non_negative(key, x)?;
            }
        }
        if let Some(x) = ff.stribeck_velocity_m_s {
            ck.positive("friction_feedforward.stribeck_velocity_m_s", x)?;
        }
    }
    let composite = match c.composite {
        Some(f) => {
            let prior_std = ck.array(
                "composite.prior_std",
                config::required("composite.prior_std", f.prior_std, KIND)?,
            )?;
            for x in prior_std {
                ck.non_negative("composite.prior_std", x)?;
            }
            let noise_n = ck.positive(
                "composite.noise_n",
                config::required("composite.noise_n", f.noise_n, KIND)?,
            )?;
            let min_speed_m_s =
                ck.non_negative("composite.min_speed_m_s", f.min_speed_m_s.unwrap_or(0.01))?;
            let settle_s = ck.non_negative("composite.settle_s", f.settle_s.unwrap_or(0.0))?;
            let forgetting_s = f
                .forgetting_s
                .map(|x| ck.positive("composite.forgetting_s", x))
                .transpose()?;
            Some(Composite {
                prior_std,
                noise_n,
                min_speed_m_s,
                settle_s,
                forgetting_s,
            })
        }
        None => None,
    };
    let gravity = match c.gravity {
        Some(f) => {
            let prior_std = ck.non_negative("gravity.prior_std", f.prior_std.unwrap_or(0.0))?;
            let initial_scale =
                ck.array("gravity.initial_scale", [f.initial_scale.unwrap_or(1.0)])?[0];
            let bounds = f
                .bounds
                .map(|b| interval(&ck, "gravity.bounds", b))
                .transpose()?;
            if let Some([lo, hi]) = bounds {
                if initial_scale < lo || initial_scale > hi {
                    return Err(ck.invalid(
                        "gravity.initial_scale",
                        initial_scale,
                        &format!("a scale inside gravity.bounds = [{lo}, {hi}]"),
                    ));
                }
            }
            if prior_std > 0.0 && composite.is_none() {
                return Err(ck.invalid(
                    "gravity.prior_std",
                    prior_std,
                    "0 without a [composite] table: the gravity scale adapts on the \
                     prediction error only",
                ));
            }
            Some(Gravity {
                prior_std,
                initial_scale,
                bounds,
            })
        }
        None => None,
    };
    let boundary_layer_m_s = ck.positive(
        "boundary_layer_m_s",
        config::required("boundary_layer_m_s", c.boundary_layer_m_s, KIND)?,
    )?;
    let robust_gain_n = ck.non_negative(
        "robust_gain_n",
        config::required("robust_gain_n", c.robust_gain_n, KIND)?,
    )?;
    let nominal_mass_kg = c
        .nominal_mass_kg
        .map(|m| ck.positive("nominal_mass_kg", m))
        .transpose()?;
    Ok(Box::new(RobustAdaptiveJointConfig {
        design,
        robust_gain_n,
        boundary_layer_m_s,
        nominal_mass_kg,
        adaptation_gains,
        regressor: config::choice(
            "regressor",
            c.regressor.as_deref(),
            "measured",
            &[
                ("measured", Regressor::Measured),
                ("desired", Regressor::Desired),
            ],
        )?,
        adaptation_signal: config::choice(
            "adaptation_signal",
            c.adaptation_signal.as_deref(),
            "s",
            &[
                ("s", AdaptationSignal::Sliding),
                ("s-delta", AdaptationSignal::Delta),
            ],
        )?,
        bounds,
        initial,
        friction_feedforward: c.friction_feedforward,
        composite,
        gravity,
    }))
}

impl ControllerConfig for RobustAdaptiveJointConfig {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn name(&self) -> String {
        let mut name = match (self.regressor, self.bounds.iter().any(Option::is_some)) {
            (Regressor::Measured, false) => "Kim, Kim & Ryu".to_string(),
            _ => "Kim, Kim & Ryu, protected".to_string(),
        };
        if self.gravity.is_some() {
            name.push_str(" + gravity");
        }
        if self.friction_feedforward.is_some() {
            name.push_str(" + friction feed-forward");
        }
        if self.composite.is_some() {
            name.push_str(", composite");
        }
        name
    }

    fn build(&self, model: &Model) -> Box<dyn Controller> {
        Box::new(RobustAdaptiveJoint::new(model, self))
    }
}

/// The effective mass of every axis at the model's home [kg]: the diagonal
/// of the joint-space inertia `J⁻ᵀ M J⁻¹`, what one slider feels with the
/// others held.
pub fn effective_masses_kg(model: &Model) -> Vector6<f64> {
    effective_masses_at_kg(model, model.home())
}

/// The effective mass of every axis at `pose` [kg] (as
/// [`effective_masses_kg`]); NaN where the legs cannot reach it or the
/// Jacobian is singular.
pub fn effective_masses_at_kg(model: &Model, pose: &Pose) -> Vector6<f64> {
    let mut data = model.make_data();
    if inverse_position(model, &mut data, pose).is_err() {
        return Vector6::repeat(f64::NAN);
    }
    let j_inv = match data.jacobian.try_inverse() {
        Some(j) => j,
        None => return Vector6::repeat(f64::NAN),
    };
    let m = *dynamics::mass_matrix(model, &mut data);
    let mq = j_inv.transpose() * m * j_inv;
    Vector6::from_fn(|i, _| mq[(i, i)])
}

/// Names of the four estimates, their units and signal suffixes.
const PARAMETERS: [(&str, &str, &str); 4] = [
    ("m", "kg", "kg"),
    ("c", "N·s/m", "n_s_m"),
    ("k", "N/m", "n_m"),
    ("f", "N", "n"),
];

/// Kim, Kim & Ryu's controller on six independent axes.
#[derive(Debug, Clone)]
pub struct RobustAdaptiveJoint {
    name: String,
    gains: LoopGains,
    nominal_mass_kg: f64,
    adaptation_gains: Vector4<f64>,
    regressor: Regressor,
    adaptation_signal: AdaptationSignal,
    bounds: [Option<[f64; 2]>; 4],
    initial: Vector4<f64>,
    feedforward: Option<[JointFriction; LEGS]>,
    /// `θ̂ = [m̂, ĉ, k̂, f̂]` per axis (columns).
    theta: Matrix4x6<f64>,
    integral_e_m_s: Vector6<f64>,
    integral_s_m: Vector6<f64>,
    s_m_s: Vector6<f64>,
    adapting: [bool; LEGS],
    /// Sum over the adapting ticks of `T γ_m a1 s ė` per axis [kg]: the share
    /// of `m̂`'s change that the `−a1 ė` inside `q̈_r` contributes.
    drift_kg: Vector6<f64>,
    composite: Option<Composite>,
    gravity: Option<Gravity>,
    /// The controller's own model and scratch, for `G(x_d)` (with gravity).
    gravity_model: Option<(Box<Model>, Box<Data>)>,
    /// `ĝ` per axis.
    gravity_scale: Vector6<f64>,
    /// The composite's least-squares covariance `P` per axis, over
    /// `[m̂, ĉ, k̂, f̂, ĝ]`.
    covariance: [Matrix5<f64>; LEGS],
    /// The composite's estimates before projection, per axis: the law uses
    /// them clamped into the bounds, and least squares goes on from them
    /// unclamped, or a bound would bend every later step.
    unprojected: [Vector5<f64>; LEGS],
    /// Since when `|q̇_d|` has been at least the composite's speed, per axis
    /// [s] (`None`: it is not).
    fast_since_s: [Option<f64>; LEGS],
}

impl RobustAdaptiveJoint {
    /// The controller of `config` on `model` (for the nominal mass and the
    /// feed-forward friction the configuration leaves to the model).
    pub fn new(model: &Model, config: &RobustAdaptiveJointConfig) -> Self {
        let nominal = config
            .nominal_mass_kg
            .unwrap_or_else(|| effective_masses_kg(model).mean());
        let (h, phi) = (config.robust_gain_n, config.boundary_layer_m_s);
        let gains = match config.design {
            LoopDesign::Gains {
                a1_per_s,
                a0_per_s2,
                b1_n_s_m,
                b2_n_m,
            } => LoopGains {
                a1_per_s,
                a0_per_s2,
                b1_n_s_m,
                b2_n_m,
                robust_gain_n: h,
                boundary_layer_m_s: phi,
            },
            LoopDesign::Poles {
                error_rad_s,
                sliding_rad_s,
            } => LoopGains {
                a1_per_s: 2.0 * error_rad_s,
                a0_per_s2: error_rad_s * error_rad_s,
                // the robust term's slope inside the layer is part of b1′
                b1_n_s_m: (2.0 * nominal * sliding_rad_s - h / phi).max(0.0),
                b2_n_m: nominal * sliding_rad_s * sliding_rad_s,
                robust_gain_n: h,
                boundary_layer_m_s: phi,
            },
        };
        let feedforward = config.friction_feedforward.map(|ff| {
            std::array::from_fn(|i| {
                let m = model.legs()[i].friction;
                JointFriction {
                    coulomb_n: ff.coulomb_n.unwrap_or(m.coulomb_n),
                    static_n: ff.static_n.unwrap_or(m.static_n),
                    stribeck_velocity_m_s: ff
                        .stribeck_velocity_m_s
                        .unwrap_or(m.stribeck_velocity_m_s),
                    viscous_n_s_m: ff.viscous_n_s_m.unwrap_or(m.viscous_n_s_m),
                    smoothing_m_s: ff.smoothing_m_s.unwrap_or(m.smoothing_m_s),
                }
            })
        });
        let (m0, rest) = config.initial;
        let initial = Vector4::new(m0.unwrap_or(nominal), rest[0], rest[1], rest[2]);
        let mut c = Self {
            name: config.name(),
            gains,
            nominal_mass_kg: nominal,
            adaptation_gains: Vector4::from(config.adaptation_gains),
            regressor: config.regressor,
            adaptation_signal: config.adaptation_signal,
            bounds: config.bounds,
            initial,
            feedforward,
            theta: Matrix4x6::zeros(),
            integral_e_m_s: Vector6::zeros(),
            integral_s_m: Vector6::zeros(),
            s_m_s: Vector6::zeros(),
            adapting: [false; LEGS],
            drift_kg: Vector6::zeros(),
            composite: config.composite,
            gravity: config.gravity,
            gravity_model: config
                .gravity
                .map(|_| (Box::new(model.clone()), Box::new(model.make_data()))),
            gravity_scale: Vector6::zeros(),
            covariance: [Matrix5::zeros(); LEGS],
            unprojected: [Vector5::zeros(); LEGS],
            fast_since_s: [None; LEGS],
        };
        c.reset();
        c
    }

    /// The loop's gains.
    pub fn gains(&self) -> &LoopGains {
        &self.gains
    }

    /// The nominal mass the loop was designed for [kg].
    pub fn nominal_mass_kg(&self) -> f64 {
        self.nominal_mass_kg
    }

    /// `θ̂ = [m̂, ĉ, k̂, f̂]` of axis `i`.
    pub fn estimates_of(&self, i: usize) -> Vector4<f64> {
        self.theta.column(i).into()
    }

    /// `ĝ` of every axis (0 without the gravity term) [1].
    pub fn gravity_scales(&self) -> &Vector6<f64> {
        &self.gravity_scale
    }

    /// The combined errors `s` [m/s].
    pub fn sliding(&self) -> &Vector6<f64> {
        &self.s_m_s
    }

    /// The share of `m̂`'s change from `+γ a1 s ė` so far, per axis [kg].
    pub fn mass_drift_kg(&self) -> &Vector6<f64> {
        &self.drift_kg
    }

    /// The open loop of one axis broken at the force, inside the layer, with
    /// `m̂` the nominal mass: the plant `1/(m p²)` behind a zero-order hold,
    /// `T²(z + 1)/(2m(z − 1)²)`, and the law as it runs — `ė` by the
    /// backward difference `D = (1 − z⁻¹)/T` of the encoder, the integrals
    /// by `I = T/(1 − z⁻¹)`:
    /// `C = m(a1 D + a0) + b1′(D + a1 + a0 I) + b2 I (D + a1 + a0 I)`.
    pub fn loop_margins(&self, period_s: f64) -> Option<Margins> {
        let g = self.gains;
        let (m, t) = (self.nominal_mass_kg, period_s);
        let (a1, a0, b1, b2) = (g.a1_per_s, g.a0_per_s2, g.b1_effective(), g.b2_n_m);
        loop_margins(
            |z| {
                let one = Complex::new(1.0, 0.0);
                let d = (one - one / z) / t;
                let i = one * t / (one - one / z);
                let s = d + a1 + i * a0;
                let c = (d * a1 + a0) * m + s * b1 + i * s * b2;
                let p = (z + 1.0) * (t * t) / ((z - 1.0) * (z - 1.0) * (2.0 * m));
                c * p
            },
            t,
            4,
        )
    }
}

impl Controller for RobustAdaptiveJoint {
    fn mid_reference(&self) -> MidReference {
        MidReference::None
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        for i in 0..LEGS {
            self.theta.set_column(i, &self.initial);
        }
        self.integral_e_m_s = Vector6::zeros();
        self.integral_s_m = Vector6::zeros();
        self.s_m_s = Vector6::zeros();
        self.adapting = [false; LEGS];
        self.drift_kg = Vector6::zeros();
        self.gravity_scale = Vector6::repeat(self.gravity.map_or(0.0, |g| g.initial_scale));
        if let Some(c) = self.composite {
            let g = self.gravity.map_or(0.0, |g| g.prior_std);
            let [m, d, k, f] = c.prior_std;
            let p0 = Vector5::new(m, d, k, f, g).map(|x| (x / c.noise_n).powi(2));
            self.covariance = [Matrix5::from_diagonal(&p0); LEGS];
        }
        let i = &self.initial;
        let g0 = self.gravity_scale[0];
        self.unprojected = [Vector5::new(i[0], i[1], i[2], i[3], g0); LEGS];
        self.fast_since_s = [None; LEGS];
    }

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let (m, r, t) = (input.measured, input.reference, input.period_s);
        let g = self.gains;
        // the force along each axis that holds the controller's model still
        // at the desired pose
        let gravity = match &mut self.gravity_model {
            Some((model, data)) => *dynamics::static_forces(model, data, &r.pose)?,
            None => TaskVector::zeros(),
        };
        let mut u = TaskVector::zeros();
        for i in 0..LEGS {
            let (q, qd) = (m.q_m[i], m.qd_m_s[i]);
            let (q_d, qd_d, qdd_d) = (r.q_m[i], r.qd_m_s[i], r.qdd_m_s2[i]);
            let e = q - q_d;
            let ed = qd - qd_d;
            self.integral_e_m_s[i] += t * e;
            let s = ed + g.a1_per_s * e + g.a0_per_s2 * self.integral_e_m_s[i];
            self.integral_s_m[i] += t * s;
            let qdd_r = qdd_d - g.a1_per_s * ed - g.a0_per_s2 * e;
            let y = match self.regressor {
                Regressor::Measured => Vector4::new(qdd_r, qd, q, sign(qd)),
                Regressor::Desired => Vector4::new(qdd_d, qd_d, q_d, sign(qd_d)),
            };
            let th = self.theta.column(i).into_owned();
            // m̂ multiplies q̈_r in the law whichever regressor adapts it
            let model = th[0] * qdd_r
                + th[1] * y[1]
                + th[2] * y[2]
                + th[3] * y[3]
                + self.gravity_scale[i] * gravity[i];
            let feedforward = self
                .feedforward
                .as_ref()
                .map_or(0.0, |f| f[i].force_n(qd_d));
            u[i] = model + feedforward
                - g.b1_n_s_m * s
                - g.b2_n_m * self.integral_s_m[i]
                - g.robust_gain_n * sat(s / g.boundary_layer_m_s);

            self.s_m_s[i] = s;
            let tracking = s.abs() >= g.boundary_layer_m_s;
            let predicting = match self.composite {
                Some(c) if qd_d.abs() >= c.min_speed_m_s => {
                    let since = *self.fast_since_s[i].get_or_insert(input.time_s);
                    input.time_s - since >= c.settle_s
                }
                _ => {
                    self.fast_since_s[i] = None;
                    false
                }
            };
            self.adapting[i] = tracking || predicting;
            if !self.adapting[i] {
                continue;
            }
            // with the composite the steps go to its unprojected estimates
            let mut next = match self.composite {
                Some(_) => self.unprojected[i],
                None => Vector5::new(th[0], th[1], th[2], th[3], self.gravity_scale[i]),
            };
            if tracking {
                let drive = match self.adaptation_signal {
                    AdaptationSignal::Sliding => s,
                    AdaptationSignal::Delta => {
                        s - g.boundary_layer_m_s * sat(s / g.boundary_layer_m_s)
                    }
                };
                let step = self.adaptation_gains.component_mul(&y) * (t * drive);
                for k in 0..4 {
                    next[k] -= step[k];
                }
                if self.regressor == Regressor::Measured {
                    self.drift_kg[i] += t * self.adaptation_gains[0] * g.a1_per_s * drive * ed;
                }
            }
            // the model's prediction of the force just applied, from the
            // reference, against that force: what the feedback adds
            if let (true, Some(c)) = (predicting, self.composite) {
                let phi = Vector5::new(qdd_d, qd_d, q_d, sign(qd_d), gravity[i]);
                let epsilon = self.unprojected[i].dot(&phi) + feedforward - u[i];
                let lambda = c.forgetting_s.map_or(1.0, |f| (-t / f).exp());
                let p = &mut self.covariance[i];
                let p_phi = *p * phi;
                let gain = p_phi / (lambda + phi.dot(&p_phi));
                next -= gain * epsilon;
                *p = (*p - gain * p_phi.transpose()) / lambda;
                *p = (*p + p.transpose()) * 0.5;
                self.unprojected[i] = next;
            }
            for (k, b) in self.bounds.iter().enumerate() {
                if let Some([lo, hi]) = b {
                    next[k] = next[k].clamp(*lo, *hi);
                }
            }
            if let Some([lo, hi]) = self.gravity.and_then(|gr| gr.bounds) {
                next[4] = next[4].clamp(lo, hi);
            }
            self.theta
                .set_column(i, &Vector4::new(next[0], next[1], next[2], next[3]));
            if self.gravity.is_some() {
                self.gravity_scale[i] = next[4];
            }
        }
        Ok(u)
    }

    fn signal_names(&self) -> Vec<String> {
        let mut names: Vec<String> = (1..=LEGS).map(|i| format!("s_leg{i}_m_s")).collect();
        for (p, _, unit) in PARAMETERS {
            names.extend((1..=LEGS).map(|i| format!("{p}_hat_leg{i}_{unit}")));
        }
        names.extend((1..=LEGS).map(|i| format!("adapting_leg{i}")));
        if self.gravity.is_some() {
            names.extend((1..=LEGS).map(|i| format!("g_hat_leg{i}")));
        }
        names
    }

    fn signals(&self, out: &mut [f64]) {
        out[..LEGS].copy_from_slice(self.s_m_s.as_slice());
        for k in 0..4 {
            for i in 0..LEGS {
                out[LEGS * (1 + k) + i] = self.theta[(k, i)];
            }
        }
        for i in 0..LEGS {
            out[5 * LEGS + i] = f64::from(u8::from(self.adapting[i]));
        }
        if self.gravity.is_some() {
            out[6 * LEGS..7 * LEGS].copy_from_slice(self.gravity_scale.as_slice());
        }
    }

    /// `m̂, ĉ, k̂, f̂` per axis beside the axis's effective values on the plant
    /// where there are some: the joint-space inertia at home, the viscous and
    /// the Coulomb coefficient of its friction; no stiffness exists. None is
    /// scored: they are the parameters of a simplified model that also
    /// absorbs gravity and the couplings.
    fn estimates(&self, plant: &Model) -> Vec<Estimate> {
        let mass = effective_masses_kg(plant);
        let mut out = Vec::with_capacity(4 * LEGS);
        for (k, (p, unit, suffix)) in PARAMETERS.iter().enumerate() {
            for i in 0..LEGS {
                let f = plant.legs()[i].friction;
                out.push(Estimate {
                    name: format!("{p} (leg {})", i + 1),
                    unit: unit.to_string(),
                    column: format!("{p}_hat_leg{}_{suffix}", i + 1),
                    truth: match k {
                        0 => Some(mass[i]),
                        1 => Some(f.viscous_n_s_m),
                        3 => Some(f.coulomb_n),
                        _ => None,
                    },
                    paper: None,
                    paper_true: None,
                    identifiable: false,
                    group: Some(format!("{p} [{unit}]")),
                    adapting_column: Some(format!("adapting_leg{}", i + 1)),
                });
            }
        }
        out
    }

    fn figures(&self, run: &dyn RunRecord) -> Vec<(String, serde_json::Value)> {
        let g = self.gains;
        let period = run.period_s();
        let margins = self.loop_margins(period);
        let design = serde_json::json!({
            "a1_per_s": g.a1_per_s,
            "a0_per_s2": g.a0_per_s2,
            "b1_n_s_m": g.b1_n_s_m,
            "b2_n_m": g.b2_n_m,
            "robust_gain_n": g.robust_gain_n,
            "boundary_layer_m_s": g.boundary_layer_m_s,
            "b1_effective_n_s_m": g.b1_effective(),
            "nominal_mass_kg": self.nominal_mass_kg,
            "error_poles_rad_s": quadratic_roots(1.0, g.a1_per_s, g.a0_per_s2),
            "sliding_poles_rad_s":
                quadratic_roots(self.nominal_mass_kg, g.b1_effective(), g.b2_n_m),
            "discrete": margins,
        });
        // the share of the window's ticks on which each axis adapted
        let t = run.column("time_s").unwrap_or_default();
        let (from, to) = run.window_s();
        let rows: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= from && t[k] < to)
            .collect();
        let fractions: Vec<f64> = (1..=LEGS)
            .map(|i| {
                let a = run.column(&format!("adapting_leg{i}")).unwrap_or_default();
                let on = rows
                    .iter()
                    .filter(|&&k| a.get(k).copied() == Some(1.0))
                    .count();
                on as f64 / rows.len().max(1) as f64
            })
            .collect();
        let adaptation = serde_json::json!({
            "fraction_of_ticks_per_axis": fractions,
            "fraction_of_ticks": fractions.iter().sum::<f64>() / LEGS as f64,
            "window_s": [from, to],
        });
        let mut out = vec![
            ("loop_design".to_string(), design),
            ("adaptation".to_string(), adaptation),
        ];
        if let Some(masses) = mass_adaptation(run, &t, &rows) {
            out.push(("mass_adaptation".to_string(), masses));
        }
        if self.regressor == Regressor::Measured {
            let change: Vec<f64> = (0..LEGS)
                .map(|i| self.theta[(0, i)] - self.initial[0])
                .collect();
            out.push((
                "mass_drift".to_string(),
                serde_json::json!({
                    "mass_estimate_change_kg": change,
                    "from_a1_s_edot_kg": self.drift_kg.as_slice(),
                    "note": "the share of m̂'s change from the +γ·a1·s·ė inside −γ·s·q̈_r, over the run",
                }),
            ));
        }
        out
    }
}

/// Each axis's mass estimate at the first and the last tick of the window
/// beside the effective mass on the plant at the pose it had there, and the
/// worst relative errors (`None` without the columns).
fn mass_adaptation(run: &dyn RunRecord, t: &[f64], rows: &[usize]) -> Option<serde_json::Value> {
    let (&first, &last) = (rows.first()?, rows.last()?);
    let pose_columns: Vec<Vec<f64>> = ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"]
        .iter()
        .map(|c| run.column(c))
        .collect::<Option<_>>()?;
    let truth_at = |k: usize| {
        let p = |j: usize| pose_columns[j][k];
        let pose = Pose::from_rpy(
            nalgebra::Vector3::new(p(0), p(1), p(2)),
            nalgebra::Vector3::new(p(3), p(4), p(5)),
        );
        effective_masses_at_kg(run.plant_at(t[k]), &pose)
    };
    let (truth_first, truth_last) = (truth_at(first), truth_at(last));
    let (mut worst_start, mut worst_end) = (0.0_f64, 0.0_f64);
    let mut axes = Vec::with_capacity(LEGS);
    for i in 0..LEGS {
        let m = run.column(&format!("m_hat_leg{}_kg", i + 1))?;
        let (a, b) = (m[first], m[last]);
        let (ta, tb) = (truth_first[i], truth_last[i]);
        let (ea, eb) = ((a - ta) / ta, (b - tb) / tb);
        worst_start = worst_start.max(ea.abs());
        worst_end = worst_end.max(eb.abs());
        axes.push(serde_json::json!({
            "axis": i + 1,
            "estimate_at_start_kg": a,
            "true_at_start_kg": ta,
            "error_at_start_percent": 100.0 * ea,
            "estimate_at_end_kg": b,
            "true_at_end_kg": tb,
            "error_at_end_percent": 100.0 * eb,
        }));
    }
    Some(serde_json::json!({
        "at_s": [t[first], t[last]],
        "worst_error": worst_start.max(worst_end),
        "worst_error_at_start": worst_start,
        "worst_error_at_end": worst_end,
        "axes": axes,
        "note": "m̂ at the window's first and last tick against the diagonal of the plant's \
                 joint-space inertia at the pose it had there",
    }))
}

/// The roots of `a p² + b p + c` as `[re, im]` pairs [rad/s].
fn quadratic_roots(a: f64, b: f64, c: f64) -> [[f64; 2]; 2] {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let r = disc.sqrt();
        [[(-b - r) / (2.0 * a), 0.0], [(-b + r) / (2.0 * a), 0.0]]
    } else {
        let r = (-disc).sqrt() / (2.0 * a);
        [[-b / (2.0 * a), -r], [-b / (2.0 * a), r]]
    }
}
