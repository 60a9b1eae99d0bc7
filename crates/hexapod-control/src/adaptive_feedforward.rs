//! Honegger, Codourey & Burdet's adaptive feed-forward controller (AFFC) for
//! the Hexaglide (1997), on the dynamics in their linear form.
//!
//! The slider forces are `τ = Φ(q, q̇, q̈)·p` (their eqs. (14)–(32)) with the
//! paper's twelve parameters — one slider mass `m_s` for the six motors, six
//! Coulomb forces `b1…b6`, the platform's mass `m7`, first moment `m7·r_z` and
//! principal inertias `I7xx, I7yy, I7zz` about {T}'s origin — and here two
//! more the paper's form leaves out: `m7·r_y`, the first moment the bar halves
//! riding on the platform joints give it when the joints are not symmetric
//! about the x–z plane, and `dI_bar`, a bar's transverse inertia beyond its
//! halves lumped at the ends (zero for the paper's lumped bars, `−m L²/6` for
//! a uniform bar). `Φ` is the engine's actuator regressor `J⁻ᵀ Y` with its
//! columns combined ([`paper_regressor`]), exact for any PUS machine whose
//! platform has no other first moment or product of inertia.
//!
//! The law (33)–(36), with `e = q_d − q`:
//!
//! ```text
//! τ = Φ(q_d, q̇_d, q̈_d)·p̂ + Kp e + Kd ė,    p̂ ← p̂ + Γ Φᵀ τ_FB
//! ```
//!
//! from `p̂ = 0`, `sign(q̇_d)` in the friction columns as in the paper, the
//! parameters learned step by step: each phase of the scenario names the
//! ones it learns. Three things the paper's simulation did not need and 0.5 %
//! does: the feed-forward is evaluated ahead of the tick (`lookahead_s`, the
//! drive's lag plus half a period) and learns with the regressor it used; no
//! learning in a phase's ramps (`warmup_s`, `settle_s`), nor in a slider row
//! while its desired speed is below `min_learning_speed_m_s` (where the
//! Coulomb force is ill-defined); and `Γ` is whitened by the
//! phase's mean information matrix `R̄ = mean(Φᵀ W Φ)` so far, `Γ = (T/τ) R̄⁻¹`
//! (each direction of parameter error decays with the time constant `τ`), or
//! by its diagonal, rather than one scalar.

use hexapod_core::dynamics::regressor::{
    self, PLATFORM_FIRST_MOMENT, PLATFORM_INERTIA, PLATFORM_MASS,
};
use hexapod_core::dynamics::DynamicsError;
use hexapod_core::kinematics::inverse_position;
use hexapod_core::math::sign;
use hexapod_core::{Data, JointColumn, Model, Pose, TaskVector, LEGS};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::Deserialize;

use crate::config::{self, ConfigError, ControllerConfig};
use crate::controller::MidReference;
use crate::controller::{ControlError, ControlInput, Controller, Estimate, Reference, RunRecord};

/// Number of parameters of the extended form.
pub const PARAMETERS: usize = 14;

/// Names of the parameters, in order: the paper's twelve, then `m7_ry`, `dI_bar`.
pub const NAMES: [&str; PARAMETERS] = [
    "m_s", "b1", "b2", "b3", "b4", "b5", "b6", "m7", "m7_rz", "I7xx", "I7yy", "I7zz", "m7_ry",
    "dI_bar",
];

/// Units of the parameters.
pub const UNITS: [&str; PARAMETERS] = [
    "kg", "N", "N", "N", "N", "N", "N", "kg", "kg·m", "kg·m²", "kg·m²", "kg·m²", "kg·m", "kg·m²",
];

/// The values the paper's Table 1 reports as learned (the Coulomb forces
/// only as a range, 117.5–121.8 N, so none per motor).
pub const PAPER_TABLE_1: [Option<f64>; PARAMETERS] = [
    Some(161.1),
    None,
    None,
    None,
    None,
    None,
    None,
    Some(44.26),
    Some(55.81),
    Some(21.535),
    Some(21.553),
    Some(2.343),
    None,
    None,
];

/// The "actual" values of the paper's Table 1, its simulation's truth (the
/// Coulomb forces 120 N each).
pub const PAPER_ACTUAL: [Option<f64>; PARAMETERS] = [
    Some(160.0),
    Some(120.0),
    Some(120.0),
    Some(120.0),
    Some(120.0),
    Some(120.0),
    Some(120.0),
    Some(45.00),
    Some(55.68),
    Some(21.547),
    Some(21.547),
    Some(2.340),
    None,
    None,
];

/// Index of `m7_ry` and `dI_bar`.
const M7_RY: usize = 12;
const DI_BAR: usize = 13;

/// A fixed-size vector over the extended parameters.
pub type Params = SVector<f64, PARAMETERS>;
/// The paper's regressor, slider forces per unit parameter.
pub type PaperRegressor = SMatrix<f64, 6, PARAMETERS>;

/// What the friction columns hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionColumns {
    /// `sign(q̇ᵢ)`, as the paper's (27).
    Sign,
    /// The model's regularized sign `σ(q̇ᵢ)`, under which `Φ·p` is exactly the
    /// model's inverse dynamics.
    Model,
}

/// `Φ` at `pose`, `twist`, `accel` (the rates `q̇` the sign is taken of are
/// those of this motion), every column of [`NAMES`]. Fails where a leg cannot
/// reach the pose or at a parallel singularity. The model's legs must be PUS
/// (the slider-mass and link columns are theirs). Allocates nothing.
pub fn paper_regressor(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    twist: &TaskVector,
    accel: &TaskVector,
    friction: FrictionColumns,
) -> Result<PaperRegressor, DynamicsError> {
    inverse_position(model, data, pose)?;
    let a = regressor::actuator_regressor(model, data, twist, accel)?;
    let layout = model.layout();
    let mut phi = PaperRegressor::zeros();
    for i in 0..LEGS {
        // one slider mass for six motors; the link's inertia about its
        // slider joint for dI_bar
        let mass = a.column(layout.leg(i, 0)).into_owned();
        let inertia = a.column(layout.leg(i, 4)).into_owned();
        phi.set_column(0, &(phi.column(0) + mass));
        phi.set_column(DI_BAR, &(phi.column(DI_BAR) + inertia));
        match friction {
            FrictionColumns::Sign => phi[(i, 1 + i)] = sign(data.qd_m_s[i]),
            FrictionColumns::Model => {
                phi.set_column(1 + i, &a.column(layout.coulomb(i)).into_owned())
            }
        }
    }
    phi.set_column(7, &a.column(PLATFORM_MASS).into_owned());
    phi.set_column(8, &a.column(PLATFORM_FIRST_MOMENT + 2).into_owned());
    for k in 0..3 {
        phi.set_column(9 + k, &a.column(PLATFORM_INERTIA + k).into_owned());
    }
    phi.set_column(M7_RY, &a.column(PLATFORM_FIRST_MOMENT + 1).into_owned());
    Ok(phi)
}

/// The parameters of the extended form that make `Φ·p` a PUS model's
/// dynamics: a link (mass `m_l`, first moment `β` and inertia `j` about its
/// slider joint) is a point mass `β/l` at the platform joint, the rest
/// `m_l − β/l` on the slider, and the inertia `j − β l` that two point masses
/// do not have (`dI_bar`); the platform gathers its own parameters and the
/// point masses at its joints. `m_s` and `dI_bar` are the means over the six
/// legs (equal on the shipped machines); the reflected drive mass counts in
/// `m_s` (exact on horizontal rails). `None` for a model whose legs are not
/// PUS.
pub fn effective_parameters(model: &Model) -> Option<Params> {
    let mut p = Params::zeros();
    let plat = model.platform().parameters();
    let mut mass = plat[0];
    let mut first = Vector3::new(plat[1], plat[2], plat[3]);
    let mut inertia = Matrix3::new(
        plat[4], plat[7], plat[8], plat[7], plat[5], plat[9], plat[8], plat[9], plat[6],
    );
    for (i, leg) in model.legs().iter().enumerate() {
        let sl = leg.kind.slider_link()?;
        let (ms, mr, ml, beta, j) = (
            sl.slider_mass_kg,
            sl.reflected_mass_kg,
            sl.link_mass_kg,
            sl.link_first_moment_kg_m,
            sl.link_inertia_kg_m2,
        );
        let l = sl.link_length_m;
        let end = beta / l;
        p[0] += (ms + mr + ml - end) / LEGS as f64;
        p[DI_BAR] += (j - beta * l) / LEGS as f64;
        p[1 + i] = leg.friction.coulomb_n;
        let b = leg.platform_joint_p_m;
        mass += end;
        first += b * end;
        inertia += (Matrix3::identity() * b.norm_squared() - b * b.transpose()) * end;
    }
    p[7] = mass;
    p[8] = first.z;
    p[M7_RY] = first.y;
    for k in 0..3 {
        p[9 + k] = inertia[(k, k)];
    }
    Some(p)
}

/// How `Γ` is shaped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Learning {
    /// `Γ = (T/τ)·R̄⁻¹` over the parameters the phase learns.
    Whitened,
    /// `Γ = (T/τ)·diag(R̄)⁻¹`.
    PerParameter,
    /// `Γ = γ·E`, one scalar for all (the paper's "learning factors" at their
    /// simplest).
    Scalar(f64),
}

/// One learning phase: from when to when, which parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Its name, for summaries and plots.
    pub name: String,
    /// Start [s].
    pub from_s: f64,
    /// End [s].
    pub to_s: f64,
    /// Indices (in [`NAMES`]) of the parameters it learns; none: the phase
    /// only measures.
    pub learn: Vec<usize>,
    /// Its own `τ` [s], where it differs from the controller's.
    pub learning_time_s: Option<f64>,
}

/// Settings of an AFFC.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveFeedforwardConfig {
    /// `Kp` on every slider [N/m].
    pub stiffness_n_m: f64,
    /// `Kd` on every slider [N·s/m].
    pub damping_n_s_m: f64,
    /// How many of [`NAMES`] the model has: 12 (the paper's), 13 or 14.
    pub parameters: usize,
    /// The shape of `Γ`.
    pub learning: Learning,
    /// `τ` of the whitened and per-parameter gains [s].
    pub learning_time_s: f64,
    /// The phases, in time order, not overlapping.
    pub phases: Vec<Phase>,
    /// Rows of sliders slower than this in the reference do not learn [m/s].
    pub min_learning_speed_m_s: f64,
    /// Time at the start of a phase (its ramp in) in which it does not
    /// learn while `R̄` gathers [s].
    pub warmup_s: f64,
    /// Time at the end of a phase (its ramp out) in which it does not learn [s].
    pub settle_s: f64,
    /// How far ahead of the tick the feed-forward is evaluated [s].
    pub lookahead_s: f64,
    /// Whether the feed-forward's timing is learned too: a correction `δ`
    /// to `lookahead_s`, learned with the phase's parameters (see
    /// [`AdaptiveFeedforward`]), so that a drive lag nobody told the
    /// controller is found from the data.
    pub learn_lag: bool,
}

/// The keys of one `phases` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhaseFile {
    name: String,
    from_s: f64,
    to_s: f64,
    #[serde(default)]
    learn: Vec<String>,
    learning_time_s: Option<f64>,
}

/// The keys of `kind = "adaptive-feedforward"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AdaptiveFeedforwardFile {
    stiffness_n_m: Option<f64>,
    damping_n_s_m: Option<f64>,
    parameters: Option<i64>,
    learning: Option<String>,
    learning_gain: Option<f64>,
    learning_time_s: Option<f64>,
    phases: Option<Vec<PhaseFile>>,
    min_learning_speed_m_s: Option<f64>,
    warmup_s: Option<f64>,
    settle_s: Option<f64>,
    lookahead_s: Option<f64>,
    learn_lag: Option<bool>,
}

const KIND: &str = "adaptive-feedforward";

/// Read and check the keys of `kind = "adaptive-feedforward"`
/// (`docs/scenario-format.md`).
pub fn config(table: &toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    let c: AdaptiveFeedforwardFile = config::read(table)?;
    let ck = config::checker();
    let n = match c.parameters.unwrap_or(12) {
        n @ 12..=14 => n as usize,
        other => {
            return Err(ck.invalid(
                "parameters",
                other,
                "12 (the paper's), 13 (with m7_ry) or 14 (with dI_bar)",
            ))
        }
    };
    let learning = config::choice(
        "learning",
        c.learning.as_deref(),
        "whitened",
        &[("whitened", 0), ("per-parameter", 1), ("scalar", 2)],
    )?;
    let learning = match (learning, c.learning_gain) {
        (2, Some(g)) => Learning::Scalar(ck.positive("learning_gain", g)?),
        (2, None) => return Err(config::required("learning_gain", None::<f64>, KIND).unwrap_err()),
        (_, Some(_)) => return Err(config::only_with("learning_gain", "learning = \"scalar\"")),
        (0, None) => Learning::Whitened,
        _ => Learning::PerParameter,
    };
    let mut phases = Vec::new();
    for (k, ph) in c.phases.unwrap_or_default().into_iter().enumerate() {
        let key = format!("phases[{k}]");
        let from_s = ck.non_negative(&format!("{key}.from_s"), ph.from_s)?;
        let to_s = ck.positive(&format!("{key}.to_s"), ph.to_s)?;
        let after = phases.last().map_or(0.0, |p: &Phase| p.to_s);
        if to_s <= from_s || from_s < after {
            return Err(ck.invalid(
                &format!("{key}.to_s"),
                to_s,
                &format!("an end after from_s = {from_s} s, the phases in order and apart"),
            ));
        }
        let mut learn = Vec::new();
        for name in &ph.learn {
            let found: Vec<usize> = if name == "b" {
                (1..=6).collect()
            } else {
                NAMES.iter().position(|x| x == name).into_iter().collect()
            };
            if found.is_empty() || found.iter().any(|&i| i >= n) {
                return Err(ck.invalid(
                    &format!("{key}.learn"),
                    format!("\"{name}\""),
                    &format!(
                        "one of the {n} parameters: {} (\"b\" for b1…b6)",
                        NAMES[..n].join(", ")
                    ),
                ));
            }
            learn.extend(found);
        }
        learn.sort_unstable();
        learn.dedup();
        let learning_time_s = ph
            .learning_time_s
            .map(|t| ck.positive(&format!("{key}.learning_time_s"), t))
            .transpose()?;
        phases.push(Phase {
            name: ph.name,
            from_s,
            to_s,
            learn,
            learning_time_s,
        });
    }
    Ok(Box::new(AdaptiveFeedforwardConfig {
        stiffness_n_m: ck.positive(
            "stiffness_n_m",
            config::required("stiffness_n_m", c.stiffness_n_m, KIND)?,
        )?,
        damping_n_s_m: ck.non_negative(
            "damping_n_s_m",
            config::required("damping_n_s_m", c.damping_n_s_m, KIND)?,
        )?,
        parameters: n,
        learning,
        learning_time_s: ck.positive("learning_time_s", c.learning_time_s.unwrap_or(1.0))?,
        phases,
        min_learning_speed_m_s: ck.non_negative(
            "min_learning_speed_m_s",
            c.min_learning_speed_m_s.unwrap_or(0.005),
        )?,
        warmup_s: ck.non_negative("warmup_s", c.warmup_s.unwrap_or(1.0))?,
        settle_s: ck.non_negative("settle_s", c.settle_s.unwrap_or(1.0))?,
        lookahead_s: ck.non_negative("lookahead_s", c.lookahead_s.unwrap_or(0.0))?,
        learn_lag: c.learn_lag.unwrap_or(false),
    }))
}

impl ControllerConfig for AdaptiveFeedforwardConfig {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn name(&self) -> String {
        format!("AFFC, {} parameters", self.parameters)
    }

    fn build(&self, model: &Model) -> Box<dyn Controller> {
        Box::new(AdaptiveFeedforward::new(model, self.clone()))
    }

    fn check(&self, model: &Model) -> Result<(), ConfigError> {
        match effective_parameters(model) {
            Some(_) => Ok(()),
            None => Err(ConfigError::Invalid {
                key: "kind".into(),
                value: format!("\"{KIND}\" on the model '{}'", model.name()),
                expected: "a machine of PUS legs (sliders on rails), whose form this is".into(),
            }),
        }
    }
}

/// The parameters and the feed-forward's timing correction, learned
/// together.
const EXTENDED: usize = PARAMETERS + 1;
/// Index of the timing correction in the extended vectors.
const LAG: usize = PARAMETERS;
/// The longest lookahead the timing correction may reach, in control
/// periods: a drive slower than that is not a lag to time but a machine to
/// model.
const LAG_PERIODS: f64 = 20.0;

/// The AFFC.
///
/// With `learn_lag`, the feed-forward is `Φ(t + L)·p̂ + δ̂·Ψ`, `Ψ` the rate
/// of its inertial part (`Φ` without the Coulomb columns, by backward
/// difference over a tick at the present `p̂`): to first order the force
/// evaluated `δ` later. A drive lag longer than `L` assumes leaves the
/// feedback `τ_FB ≈ δ·Ψ`, so `δ` is one more linear parameter whose column
/// is `Ψ`, learned in the same whitened step as the phase's parameters (it
/// is correlated with the Coulomb columns: both follow the rate). The lag
/// found is `L + δ̂` less the half period the zero-order hold adds.
#[derive(Debug, Clone)]
pub struct AdaptiveFeedforward {
    config: AdaptiveFeedforwardConfig,
    name: String,
    model: Model,
    data: Data,
    estimate: Params,
    /// `δ̂` [s].
    lag_s: f64,
    /// The last tick's inertial columns, for `Ψ`.
    last_inertial: Option<PaperRegressor>,
    /// Each slider's Coulomb switch in the feed-forward and when it last
    /// changed [s] (with the lag learned).
    switch: [f64; LEGS],
    switched_s: [f64; LEGS],
    /// `Σ Φᵀ W Φ` over the current phase (with `Ψ` as the last column), and
    /// the ticks summed.
    information: SMatrix<f64, EXTENDED, EXTENDED>,
    information_ticks: usize,
    phase: Option<usize>,
    learning: bool,
}

impl AdaptiveFeedforward {
    /// An AFFC on `model` (its kinematics for the regressor), from `p̂ = 0`.
    pub fn new(model: &Model, config: AdaptiveFeedforwardConfig) -> Self {
        Self {
            name: config.name_of(),
            config,
            model: model.clone(),
            data: model.make_data(),
            estimate: Params::zeros(),
            lag_s: 0.0,
            last_inertial: None,
            switch: [0.0; LEGS],
            switched_s: [f64::NEG_INFINITY; LEGS],
            information: SMatrix::zeros(),
            information_ticks: 0,
            phase: None,
            learning: false,
        }
    }

    /// The drive lag the controller has found [s]: `lookahead_s + δ̂` less
    /// half a control period (`None` unless it learns the lag).
    pub fn lag_found_s(&self, period_s: f64) -> Option<f64> {
        self.config
            .learn_lag
            .then_some(self.config.lookahead_s + self.lag_s - 0.5 * period_s)
    }

    /// The estimates `p̂` in the order of [`NAMES`] (zero past the model's count).
    pub fn estimate(&self) -> &Params {
        &self.estimate
    }

    /// The phase (index into the configuration's) at `t_s` [s].
    fn phase_at(&self, t_s: f64) -> Option<usize> {
        self.config
            .phases
            .iter()
            .position(|p| t_s >= p.from_s && t_s < p.to_s)
    }

    /// One learning step from the regressor `phi` the feed-forward used
    /// (with `psi`, the column of the timing correction), the feedback `fb`
    /// and the row mask `rows`.
    #[allow(clippy::too_many_arguments)] // one tick's signals, named
    fn learn(
        &mut self,
        phase: usize,
        phi: &PaperRegressor,
        psi: &TaskVector,
        fb: &TaskVector,
        rows: &[bool; LEGS],
        t_s: f64,
        period_s: f64,
    ) {
        let mut w = SMatrix::<f64, LEGS, EXTENDED>::zeros();
        w.fixed_columns_mut::<PARAMETERS>(0).copy_from(phi);
        if self.config.learn_lag {
            w.set_column(LAG, psi);
        }
        for (i, on) in rows.iter().enumerate() {
            if !on {
                w.row_mut(i).fill(0.0);
            }
        }
        self.information += w.transpose() * w;
        self.information_ticks += 1;
        let p = &self.config.phases[phase];
        // the ramps at both ends of a phase: R̄ gathers over the first, and
        // neither learns
        let inside = t_s - p.from_s >= self.config.warmup_s && p.to_s - t_s > self.config.settle_s;
        self.learning = inside && !p.learn.is_empty();
        if !self.learning {
            return;
        }
        let g = w.transpose() * fb;
        let mean = self.information / self.information_ticks as f64;
        let rate = period_s / p.learning_time_s.unwrap_or(self.config.learning_time_s);
        let mut learn: Vec<usize> = p.learn.clone();
        // the timing with the Coulomb forces, the parameters it is
        // correlated with (both follow the rate), and only once the
        // feed-forward has a rate to time (from p̂ = 0 its column is zero)
        if self.config.learn_lag
            && !matches!(self.config.learning, Learning::Scalar(_))
            && learn.iter().any(|k| (1..=LEGS).contains(k))
            && mean[(LAG, LAG)] > 0.0
        {
            learn.push(LAG);
        }
        let delta = match self.config.learning {
            Learning::Scalar(gamma) => g * gamma,
            Learning::PerParameter => SVector::<f64, EXTENDED>::from_fn(|k, _| {
                if mean[(k, k)] > 0.0 {
                    rate * g[k] / mean[(k, k)]
                } else {
                    0.0
                }
            }),
            Learning::Whitened => {
                // R̄ over the learned parameters, the identity elsewhere
                let mut r = SMatrix::<f64, EXTENDED, EXTENDED>::identity();
                for &a in &learn {
                    for &b in &learn {
                        r[(a, b)] = mean[(a, b)];
                    }
                }
                match r.cholesky() {
                    Some(ch) => ch.solve(&g) * rate,
                    None => SVector::zeros(),
                }
            }
        };
        for &k in &learn {
            if k == LAG {
                // a lookahead between none and twenty periods: while p̂ is
                // still small its rate is too, and a step of δ̂ can be wild
                let (lo, hi) = (
                    -self.config.lookahead_s,
                    LAG_PERIODS * period_s - self.config.lookahead_s,
                );
                self.lag_s = (self.lag_s + delta[k]).clamp(lo, hi);
            } else {
                self.estimate[k] += delta[k];
            }
        }
    }
}

impl AdaptiveFeedforward {
    /// With the lag learned: the Coulomb switch timed by δ̂ (the sign of
    /// the desired rate δ̂ later, and when each last changed), the regressor
    /// the drives will meet δ̂ later (its inertial columns moved along their
    /// rate, by backward difference over the tick), the one to learn with;
    /// and `Ψ`, that rate at the present `p̂`.
    fn timed(
        &mut self,
        mut phi: PaperRegressor,
        ahead: &Reference,
        t_s: f64,
        period_s: f64,
    ) -> (PaperRegressor, TaskVector) {
        for i in 0..LEGS {
            let switch = sign(ahead.qd_m_s[i] + self.lag_s * ahead.qdd_m_s2[i]);
            if switch != self.switch[i] {
                self.switch[i] = switch;
                self.switched_s[i] = t_s;
            }
            phi[(i, 1 + i)] = switch;
        }
        let mut inertial = phi;
        inertial.fixed_columns_mut::<LEGS>(1).fill(0.0);
        let rate = self
            .last_inertial
            .map_or(PaperRegressor::zeros(), |last| (inertial - last) / period_s);
        self.last_inertial = Some(inertial);
        (phi + rate * self.lag_s, rate * self.estimate)
    }
}

impl AdaptiveFeedforwardConfig {
    fn name_of(&self) -> String {
        ControllerConfig::name(self)
    }
}

impl Controller for AdaptiveFeedforward {
    fn mid_reference(&self) -> MidReference {
        MidReference::None
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        self.estimate = Params::zeros();
        self.lag_s = 0.0;
        self.last_inertial = None;
        self.switch = [0.0; LEGS];
        self.switched_s = [f64::NEG_INFINITY; LEGS];
        self.information = SMatrix::zeros();
        self.information_ticks = 0;
        self.phase = None;
        self.learning = false;
    }

    fn lookahead_s(&self) -> f64 {
        self.config.lookahead_s
    }

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let (m, r, ahead) = (input.measured, input.reference, input.reference_ahead);
        let n = self.config.parameters;
        let mut phi = paper_regressor(
            &self.model,
            &mut self.data,
            &ahead.pose,
            &ahead.twist,
            &ahead.accel,
            FrictionColumns::Sign,
        )?;
        for k in n..PARAMETERS {
            phi.column_mut(k).fill(0.0);
        }
        let (phi, psi) = if self.config.learn_lag {
            self.timed(phi, ahead, input.time_s, input.period_s)
        } else {
            (phi, TaskVector::zeros())
        };
        let feedforward = phi * self.estimate;
        let feedback = (r.q_m - m.q_m) * self.config.stiffness_n_m
            + (r.qd_m_s - m.qd_m_s) * self.config.damping_n_s_m;

        let phase = self.phase_at(input.time_s);
        if phase != self.phase {
            self.information = SMatrix::zeros();
            self.information_ticks = 0;
            self.phase = phase;
        }
        self.learning = false;
        if let Some(k) = phase {
            let min = self.config.min_learning_speed_m_s;
            // with the lag learned, neither while the drive is still
            // delivering a Coulomb switch: three of its time constants
            let settling = 3.0 * self.lag_found_s(input.period_s).unwrap_or(0.0).max(0.0);
            let rows: [bool; LEGS] = std::array::from_fn(|i| {
                ahead.qd_m_s[i].abs() >= min && input.time_s - self.switched_s[i] >= settling
            });
            self.learn(
                k,
                &phi,
                &psi,
                &feedback,
                &rows,
                input.time_s,
                input.period_s,
            );
        }
        Ok(feedforward + feedback)
    }

    fn signal_names(&self) -> Vec<String> {
        let mut names: Vec<String> = NAMES[..self.config.parameters]
            .iter()
            .map(|n| format!("{n}_hat"))
            .collect();
        names.push("learning".to_string());
        names
    }

    fn signals(&self, out: &mut [f64]) {
        let n = self.config.parameters;
        out[..n].copy_from_slice(&self.estimate.as_slice()[..n]);
        out[n] = f64::from(u8::from(self.learning));
    }

    fn estimates(&self, plant: &Model) -> Vec<Estimate> {
        let truth = effective_parameters(plant);
        (0..self.config.parameters)
            .map(|k| Estimate {
                name: NAMES[k].to_string(),
                unit: UNITS[k].to_string(),
                column: format!("{}_hat", NAMES[k]),
                truth: truth.map(|t| t[k]),
                paper: PAPER_TABLE_1[k],
                paper_true: PAPER_ACTUAL[k],
                identifiable: true,
                group: Some(
                    match k {
                        0 | 7 => "masses [kg]",
                        1..=6 => "Coulomb forces [N]",
                        8 | M7_RY => "first moments [kg·m]",
                        _ => "inertias [kg·m²]",
                    }
                    .to_string(),
                ),
                adapting_column: None,
            })
            .collect()
    }

    fn figures(&self, run: &dyn RunRecord) -> Vec<(String, serde_json::Value)> {
        let t = run.column("time_s").unwrap_or_default();
        let q: Vec<Vec<f64>> = (1..=LEGS)
            .map(|i| run.joint(JointColumn::Position, i).unwrap_or_default())
            .collect();
        let qr: Vec<Vec<f64>> = (1..=LEGS)
            .map(|i| run.joint(JointColumn::Reference, i).unwrap_or_default())
            .collect();
        // RMS over the six sliders of the true q − q_d on [from, to)
        let rms = |from: f64, to: f64| -> Option<f64> {
            let rows: Vec<usize> = (0..t.len())
                .filter(|&k| t[k] >= from && t[k] < to)
                .collect();
            if rows.is_empty() {
                return None;
            }
            let sum: f64 = rows
                .iter()
                .map(|&k| (0..LEGS).map(|i| (q[i][k] - qr[i][k]).powi(2)).sum::<f64>())
                .sum();
            Some((sum / (rows.len() * LEGS) as f64).sqrt())
        };
        let phases: Vec<serde_json::Value> = self
            .config
            .phases
            .iter()
            .map(|p| {
                serde_json::json!({
                    "name": p.name,
                    "start_s": p.from_s,
                    "end_s": p.to_s,
                    "learns": p.learn.iter().map(|&k| NAMES[k]).collect::<Vec<_>>(),
                    "tracking_rms_m": rms(p.from_s, p.to_s),
                })
            })
            .collect();
        let first = self.config.phases.first();
        let last = self.config.phases.last();
        let mut learning = serde_json::json!({
            "tracking_rms_before_m": first.and_then(|p| rms(p.from_s, p.to_s)),
            "tracking_rms_after_m": last.and_then(|p| rms(p.from_s, p.to_s)),
            "phases": phases,
        });
        let found = t
            .get(1)
            .zip(t.first())
            .and_then(|(b, a)| self.lag_found_s(b - a));
        if let Some(found) = found {
            learning["lag_found_s"] = serde_json::json!(found);
            learning["lookahead_learned_s"] =
                serde_json::json!(self.config.lookahead_s + self.lag_s);
        }
        vec![("learning".to_string(), learning)]
    }
}
