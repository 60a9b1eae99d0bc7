//! Per-leg geometry, stroke, actuator and friction, and the kinds of leg.
//!
//! A kind of leg is a chain with one actuated joint whose configuration is
//! fixed by where its platform joint is; `docs/architecture.md` lists what a
//! kind must provide. The physics of each kind is in `crate::leg`.

use nalgebra::Vector3;

/// One leg of the mechanism.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// What kind of chain joins the base to the platform joint.
    pub kind: LegKind,
    /// Platform joint centre in {P} [m] (`pi_p` in the frame grammar).
    pub platform_joint_p_m: Vector3<f64>,
    /// Range of the actuator coordinate.
    pub stroke: Stroke,
    /// Motor and screw.
    pub actuator: Actuator,
    /// Friction along the actuator.
    pub friction: JointFriction,
    /// The six inertial parameters of the regressor, derived once from the
    /// bodies and the actuator (the hot paths read them many times per call).
    parameters: [f64; crate::leg::LEG_PARAMETERS],
}

impl Leg {
    /// A leg, with its inertial parameters derived from the bodies and actuator.
    pub fn new(
        kind: LegKind,
        platform_joint_p_m: Vector3<f64>,
        stroke: Stroke,
        actuator: Actuator,
        friction: JointFriction,
    ) -> Self {
        let parameters = match &kind {
            LegKind::Ups(ups) => crate::leg::ups::parameters(ups, &actuator),
        };
        Self {
            kind,
            platform_joint_p_m,
            stroke,
            actuator,
            friction,
            parameters,
        }
    }

    /// The leg's six inertial parameters (meaning by kind, `crate::leg`).
    #[inline]
    pub fn parameters(&self) -> &[f64; crate::leg::LEG_PARAMETERS] {
        &self.parameters
    }
}

/// The kinds of leg. Each carries what only it has.
#[derive(Debug, Clone, PartialEq)]
pub enum LegKind {
    /// Universal joint at the base, actuated prismatic joint, spherical joint
    /// at the platform (the Stewart-Gough leg of Wu & Gu and Iqbal & Bhatti).
    Ups(UpsLeg),
}

/// A UPS leg: two slender bodies that turn with the leg, sliding in each other.
#[derive(Debug, Clone, PartialEq)]
pub struct UpsLeg {
    /// Base joint centre in {B} [m] (`bi_b`).
    pub base_joint_b_m: Vector3<f64>,
    /// The cylinder that turns about the base joint; its centre of mass is
    /// `com_from_joint_m` from the base joint along the leg.
    pub lower: LegBody,
    /// The rod that ends in the platform joint; its centre of mass is
    /// `com_from_joint_m` from the platform joint back along the leg.
    pub upper: LegBody,
}

/// A slender leg body. It has no inertia about the leg axis, so the leg's spin
/// about its own axis (which the universal joint leaves to the kinematics)
/// carries no energy and drops out of the dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegBody {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Distance of the centre of mass from the body's joint along the leg [m].
    pub com_from_joint_m: f64,
    /// Moment of inertia about a transverse axis through the centre of mass [kg·m²].
    pub transverse_inertia_kg_m2: f64,
}

/// Limits of the actuator coordinate `q` [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Smallest allowed value [m].
    pub min_m: f64,
    /// Largest allowed value [m].
    pub max_m: f64,
}

impl Stroke {
    /// Whether `q_m` [m] lies in the closed range.
    pub fn contains(&self, q_m: f64) -> bool {
        q_m >= self.min_m && q_m <= self.max_m
    }
}

/// A rotary motor driving a ball screw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// Travel per revolution [m/rev].
    pub screw_lead_m: f64,
    /// Peak motor torque [N·m].
    pub peak_motor_torque_n_m: f64,
    /// Rotor plus screw inertia about the screw axis [kg·m²].
    pub rotor_inertia_kg_m2: f64,
}

impl Actuator {
    /// Screw ratio: motor angle per unit of travel [rad/m].
    pub fn ratio_rad_per_m(&self) -> f64 {
        std::f64::consts::TAU / self.screw_lead_m
    }

    /// The rotor inertia seen along the actuator, `J·(2π/lead)²` [kg].
    pub fn reflected_mass_kg(&self) -> f64 {
        self.rotor_inertia_kg_m2 * self.ratio_rad_per_m().powi(2)
    }

    /// Peak force along the actuator, `2π·T/lead` [N].
    pub fn peak_force_n(&self) -> f64 {
        self.peak_motor_torque_n_m * self.ratio_rad_per_m()
    }
}

/// Coulomb plus viscous friction along the actuator: `fc·sgn(q̇) + b·q̇`
/// opposes the motion, with `sgn(0) = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFriction {
    /// Coulomb force [N].
    pub coulomb_n: f64,
    /// Viscous coefficient [N·s/m].
    pub viscous_n_s_m: f64,
}

impl JointFriction {
    /// The friction force [N] at actuator rate `qd_m_s` [m/s], positive when
    /// `qd_m_s` is (it opposes the motion).
    #[inline]
    pub fn force_n(&self, qd_m_s: f64) -> f64 {
        self.coulomb_n * sign(qd_m_s) + self.viscous_n_s_m * qd_m_s
    }
}

/// `sgn` with `sgn(0) = 0`.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
