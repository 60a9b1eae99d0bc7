//! What a model knows of each leg beyond its kind: the platform joint, the
//! range of the actuated coordinate, the drive and the friction along it.
//! The kinds themselves, and their physics, are in `crate::leg`.

use nalgebra::Vector3;

use crate::leg::LegKind;
use crate::math::sign;

/// One leg of the mechanism.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// What kind of chain joins the base to the platform joint.
    pub kind: LegKind,
    /// Platform joint centre in {P} [m] (`pi_p` in the frame grammar).
    pub platform_joint_p_m: Vector3<f64>,
    /// Range of the actuated coordinate `q` (leg length, slider position).
    pub range: JointRange,
    /// What drives the actuated joint.
    pub drive: Drive,
    /// Friction along the actuated joint.
    pub friction: JointFriction,
}

/// Limits of the actuated coordinate `q` [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRange {
    /// Smallest allowed value [m].
    pub min_m: f64,
    /// Largest allowed value [m].
    pub max_m: f64,
}

impl JointRange {
    /// Whether `q_m` [m] lies in the closed range (false for NaN).
    #[inline]
    pub fn contains(&self, q_m: f64) -> bool {
        q_m >= self.min_m && q_m <= self.max_m
    }

    /// Distance to the nearer end [m], negative outside the range.
    pub fn margin_m(&self, q_m: f64) -> f64 {
        (q_m - self.min_m).min(self.max_m - q_m)
    }

    /// The stroke, end to end [m].
    pub fn stroke_m(&self) -> f64 {
        self.max_m - self.min_m
    }
}

/// What moves the actuated joint and how hard it can push.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// A rotary motor turning a ball screw.
    BallScrew(BallScrew),
    /// A linear motor acting directly along the joint (no rotor).
    LinearMotor(LinearMotor),
}

/// A rotary motor driving a ball screw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallScrew {
    /// Travel per revolution [m/rev].
    pub screw_lead_m: f64,
    /// Peak motor torque [N·m].
    pub peak_motor_torque_n_m: f64,
    /// Rotor plus screw inertia about the screw axis [kg·m²].
    pub rotor_inertia_kg_m2: f64,
}

/// A linear motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMotor {
    /// Peak force [N].
    pub peak_force_n: f64,
}

impl BallScrew {
    /// Screw ratio: motor angle per unit of travel [rad/m].
    pub fn ratio_rad_per_m(&self) -> f64 {
        std::f64::consts::TAU / self.screw_lead_m
    }
}

impl Drive {
    /// The drive's moving inertia seen along the joint [kg]: `J·(2π/lead)²`
    /// for a ball screw, none for a linear motor (its forcer is the slider).
    pub fn reflected_mass_kg(&self) -> f64 {
        match self {
            Drive::BallScrew(b) => b.rotor_inertia_kg_m2 * b.ratio_rad_per_m().powi(2),
            Drive::LinearMotor(_) => 0.0,
        }
    }

    /// Peak force along the joint [N]: `2π·T/lead` for a ball screw.
    pub fn peak_force_n(&self) -> f64 {
        match self {
            Drive::BallScrew(b) => b.peak_motor_torque_n_m * b.ratio_rad_per_m(),
            Drive::LinearMotor(m) => m.peak_force_n,
        }
    }

    /// The drive's key in model files.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Drive::BallScrew(_) => "ball-screw",
            Drive::LinearMotor(_) => "linear-motor",
        }
    }
}

/// Friction along the actuated joint, Coulomb with a Stribeck rise at low
/// speed plus viscous, opposing the motion:
///
/// ```text
/// f(q̇) = (fc + (fs − fc)·exp(−(q̇/vs)²))·σ(q̇) + b·q̇,   σ(q̇) = tanh(q̇/ε)  (sgn(q̇) when ε = 0)
/// ```
///
/// `ε` regularizes the sign so that fixed-step integration stays accurate
/// through reversals (the tanh form of Simscape's Translational Friction);
/// with `ε = 0`, `sgn(0) = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFriction {
    /// Coulomb force `fc` [N].
    pub coulomb_n: f64,
    /// Force at rest `fs` [N] (the Stribeck peak; equal to `fc` for none).
    pub static_n: f64,
    /// Stribeck velocity `vs` [m/s].
    pub stribeck_velocity_m_s: f64,
    /// Viscous coefficient `b` [N·s/m].
    pub viscous_n_s_m: f64,
    /// Regularization `ε` of the sign [m/s]; 0 for a sharp sign.
    pub smoothing_m_s: f64,
}

impl JointFriction {
    /// The regularized sign `σ(q̇)` [-].
    #[inline]
    pub fn sigma(&self, qd_m_s: f64) -> f64 {
        if self.smoothing_m_s > 0.0 {
            (qd_m_s / self.smoothing_m_s).tanh()
        } else {
            sign(qd_m_s)
        }
    }

    /// The Stribeck shape `exp(−(q̇/vs)²)` [-].
    #[inline]
    pub fn stribeck_shape(&self, qd_m_s: f64) -> f64 {
        let r = qd_m_s / self.stribeck_velocity_m_s;
        (-r * r).exp()
    }

    /// The friction force [N] at rate `qd_m_s` [m/s], positive when `qd_m_s`
    /// is (it opposes the motion).
    #[inline]
    pub fn force_n(&self, qd_m_s: f64) -> f64 {
        let stribeck = if self.static_n == self.coulomb_n {
            0.0
        } else {
            (self.static_n - self.coulomb_n) * self.stribeck_shape(qd_m_s)
        };
        (self.coulomb_n + stribeck) * self.sigma(qd_m_s) + self.viscous_n_s_m * qd_m_s
    }

    /// The same friction with every force coefficient scaled by `s` [-].
    pub fn scaled(&self, s: f64) -> Self {
        Self {
            coulomb_n: self.coulomb_n * s,
            static_n: self.static_n * s,
            viscous_n_s_m: self.viscous_n_s_m * s,
            ..*self
        }
    }
}
