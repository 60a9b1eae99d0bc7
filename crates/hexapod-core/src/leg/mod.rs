//! The kinds of leg, behind one interface.
//!
//! Every kind of leg is a chain with one actuated coordinate `q` whose whole
//! configuration follows from where its platform joint `aᵢ` is, and whose last
//! body is a link ending in that joint. So the platform sees a leg only through
//!
//! 1. its inverse kinematics: `q(aᵢ)` — which may fail, with a [`LegError`] —,
//!    the gradient `gᵢ = ∂q/∂aᵢ` (which makes the Jacobian row
//!    `[gᵢᵀ, (R·pᵢ × gᵢ)ᵀ]`), `q̇` and `q̈`;
//! 2. the force `fᵢ(aᵢ, ȧᵢ, äᵢ)` [N] its bodies need at the platform joint to
//!    move as the joint moves (gravity included, actuator and friction not):
//!    the leg's own inverse dynamics as a 3-DOF system in the coordinates `aᵢ`,
//!    derived twice (Newton-Euler and Lagrange) and in linear-in-parameters form
//!    with the kind's own block of named inertial parameters;
//! 3. its effective inertia `∂fᵢ/∂äᵢ` (3×3), for the task-space mass matrix;
//! 4. its kinetic and potential energy, for the power balance;
//! 5. the same dynamics in momentum form, `f = d/dt(∂T/∂ȧ) + (∂V/∂a − ∂T/∂a)`,
//!    which needs no acceleration.
//!
//! The actuator force `Fᵢ` acts on the platform as `Fᵢ·gᵢ`, so that
//! `Σ Jₐᵢᵀ (gᵢ Fᵢ − fᵢ)` is what the legs give the platform. This module
//! dispatches on [`LegKind`]; each kind lives in its own file and knows nothing
//! of the model around it (the drive enters as a reflected mass).

mod mjcf;
pub mod pus;
pub mod ups;

use nalgebra::{Matrix3, SMatrix, Vector3};

pub use pus::{LinkBody, PusLeg, Rail};
pub use ups::{LegBody, UpsLeg};

/// The most inertial parameters any kind of leg has (a UPS leg's six); the
/// fixed size of the per-leg regressor block.
pub const MAX_LEG_PARAMETERS: usize = 6;

/// The kinds of leg. Each carries its geometry, its bodies and its inertial
/// parameters (derived once, when the model is validated).
#[derive(Debug, Clone, PartialEq)]
pub enum LegKind {
    /// Universal joint at the base, actuated prismatic joint, spherical joint
    /// at the platform (the Stewart-Gough leg of Wu & Gu and Iqbal & Bhatti).
    Ups(UpsLeg),
    /// Actuated slider on a fixed rail, universal joint on the slider, link of
    /// constant length, spherical joint at the platform (the HexaSlide of Kim,
    /// Kim & Ryu and the Hexaglide of Honegger, Codourey & Burdet).
    Pus(PusLeg),
}

/// Kinematic quantities of one leg, in {B}. The link is the leg's last body:
/// for a UPS leg the whole leg from its base joint, for a PUS leg the
/// constant-length link from the slider joint.
#[derive(Debug, Clone, Copy, Default)]
pub struct LegData {
    /// Platform joint in {P} rotated into {B}, `R·pᵢ` [m].
    pub arm_b_m: Vector3<f64>,
    /// Platform joint centre `aᵢ = p + R·pᵢ` in {B} [m].
    pub joint_b_m: Vector3<f64>,
    /// Velocity of the platform joint centre [m/s].
    pub joint_velocity_b_m_s: Vector3<f64>,
    /// Acceleration of the platform joint centre [m/s²].
    pub joint_acceleration_b_m_s2: Vector3<f64>,
    /// The link vector from its lower joint to the platform joint [m].
    pub link_b_m: Vector3<f64>,
    /// Length of the link vector [m].
    pub link_length_m: f64,
    /// Its reciprocal [1/m], so that the hot paths multiply instead of divide.
    pub inverse_link_length_1_m: f64,
    /// Unit vector along the link, towards the platform [-].
    pub axis_b: Vector3<f64>,
    /// Time derivative of the unit vector [1/s].
    pub axis_rate_b: Vector3<f64>,
    /// Second time derivative of the unit vector [1/s²].
    pub axis_acceleration_b: Vector3<f64>,
    /// Gradient of the actuated coordinate with respect to the platform joint
    /// position, `∂q/∂aᵢ` [-]: the unit vector for UPS, `u/(u·a)` for PUS.
    pub gradient_b: Vector3<f64>,
    /// Its time derivative [1/s].
    pub gradient_rate_b: Vector3<f64>,
    /// Cosine between the link and the direction the actuator moves its end,
    /// `u·a` for PUS (1 for UPS) [-]: 0 at the serial singularity.
    pub transmission: f64,
}

/// Why a leg cannot reach a platform joint position.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum LegError {
    /// No slider position puts the link's end there (PUS: the quadratic for
    /// `q` has no real root; the joint is further from the rail than the link
    /// is long).
    #[error("no position reaches the platform joint (discriminant {discriminant_m2:.3e} m² < 0)")]
    Unreachable {
        /// `(a·d)² − d·d + l²` [m²].
        discriminant_m2: f64,
    },
    /// The link is (within the model's margin) perpendicular to the direction
    /// its actuator moves it, where `∂q/∂a` is unbounded.
    #[error(
        "at the serial singularity: the link is {angle_deg:.3}° from perpendicular to its rail \
         (the model's margin is {margin_deg:.3}°)"
    )]
    SerialSingularity {
        /// Angle between the link and the plane perpendicular to the rail [deg].
        angle_deg: f64,
        /// The smallest angle the model allows [deg].
        margin_deg: f64,
    },
    /// The leg has no direction: its two joints coincide (UPS).
    #[error("the leg's joints coincide (length {length_m:.3e} m)")]
    Degenerate {
        /// Distance between the joints [m].
        length_m: f64,
    },
    /// The platform joint position is not finite.
    #[error("the platform joint position is not finite")]
    NonFinite,
}

/// Position kinematics from `ld.joint_b_m`: sets the link, gradient and
/// transmission; returns `q` [m], or why the leg cannot get there.
#[inline]
pub fn position(kind: &LegKind, ld: &mut LegData) -> Result<f64, LegError> {
    if !ld.joint_b_m.iter().all(|x| x.is_finite()) {
        return Err(LegError::NonFinite);
    }
    match kind {
        LegKind::Ups(ups) => ups::position(ups, ld),
        LegKind::Pus(pus) => pus::position(pus, ld),
    }
}

/// Velocity kinematics from `ld.joint_velocity_b_m_s`; returns `q̇` [m/s].
#[inline]
pub fn velocity(kind: &LegKind, ld: &mut LegData) -> f64 {
    match kind {
        LegKind::Ups(_) => ups::velocity(ld),
        LegKind::Pus(pus) => pus::velocity(pus, ld),
    }
}

/// Acceleration kinematics from `ld.joint_acceleration_b_m_s2` and the rate
/// `qd` [m/s]; returns `q̈` [m/s²].
#[inline]
pub fn acceleration(kind: &LegKind, ld: &mut LegData, qd: f64) -> f64 {
    match kind {
        LegKind::Ups(_) => ups::acceleration(ld, qd),
        LegKind::Pus(pus) => pus::acceleration(pus, ld),
    }
}

/// The force [N] the leg needs at its platform joint, by Newton-Euler on each body.
#[inline]
pub fn joint_force_newton_euler(
    kind: &LegKind,
    ld: &LegData,
    qd: f64,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    match kind {
        LegKind::Ups(ups) => ups::joint_force_newton_euler(ups, ld, qd, qdd, gravity),
        LegKind::Pus(pus) => pus::joint_force_newton_euler(pus, ld, qdd, gravity),
    }
}

/// The same force [N] from the leg's Lagrangian in the coordinates `aᵢ`.
#[inline]
pub fn joint_force_lagrange(
    kind: &LegKind,
    ld: &LegData,
    qd: f64,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    match kind {
        LegKind::Ups(ups) => ups::joint_force_lagrange(ups, ld, qd, qdd, gravity),
        LegKind::Pus(pus) => pus::joint_force_lagrange(pus, ld, qdd, gravity),
    }
}

/// The leg's Lagrangian in momentum form: `(∂T/∂ȧ, ∂V/∂a − ∂T/∂a)` [N·s, N],
/// so that the joint force is `f = d/dt(∂T/∂ȧ) + (∂V/∂a − ∂T/∂a)` with no
/// acceleration in either term (for identification from measured motion).
#[inline]
pub fn momentum_terms(
    kind: &LegKind,
    ld: &LegData,
    qd: f64,
    gravity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    match kind {
        LegKind::Ups(ups) => ups::momentum_terms(ups, ld, qd, gravity),
        LegKind::Pus(pus) => pus::momentum_terms(pus, ld, qd, gravity),
    }
}

/// The joint force in linear form: `fᵢ = Yᵢ · θᵢ` with `θᵢ` from
/// [`parameters`]; columns beyond the kind's count are zero.
#[inline]
pub fn joint_regressor(
    kind: &LegKind,
    ld: &LegData,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> SMatrix<f64, 3, MAX_LEG_PARAMETERS> {
    match kind {
        LegKind::Ups(_) => ups::joint_regressor(ld, qdd, gravity),
        LegKind::Pus(pus) => pus::joint_regressor(pus, ld, qdd, gravity),
    }
}

/// The leg's inertial parameters, in the order of [`joint_regressor`].
#[inline]
pub fn parameters(kind: &LegKind) -> &[f64] {
    match kind {
        LegKind::Ups(ups) => ups.parameters(),
        LegKind::Pus(pus) => pus.parameters(),
    }
}

/// Names of the inertial parameters, with units, for reports.
pub fn parameter_names(kind: &LegKind) -> &'static [&'static str] {
    match kind {
        LegKind::Ups(_) => &ups::PARAMETER_NAMES,
        LegKind::Pus(_) => &pus::PARAMETER_NAMES,
    }
}

/// The force of gravity on the leg's bodies at its platform joint, `∂V/∂aᵢ` [N]
/// (the joint force at rest); needs position kinematics only.
#[inline]
pub fn gravity_force(kind: &LegKind, ld: &LegData, gravity: &Vector3<f64>) -> Vector3<f64> {
    match kind {
        LegKind::Ups(ups) => ups::gravity_force(ups, ld, gravity),
        LegKind::Pus(pus) => pus::gravity_force(pus, ld, gravity),
    }
}

/// The Christoffel form `Γ(ȧᵢ, v)` [N] of the leg's inertia in the
/// coordinates `aᵢ`: `C_l(aᵢ, ȧᵢ)·v` for a Christoffel matrix (so that
/// `Ṁ_l − 2C_l` is skew-symmetric), with `Γ(ȧᵢ, ȧᵢ)` the leg's velocity terms;
/// `qd` is `q̇` [m/s]. Needs position and velocity kinematics.
#[inline]
pub fn christoffel(kind: &LegKind, ld: &LegData, qd: f64, v: &Vector3<f64>) -> Vector3<f64> {
    match kind {
        LegKind::Ups(ups) => ups::christoffel(ups, ld, qd, v),
        LegKind::Pus(pus) => pus::christoffel(pus, ld, v),
    }
}

/// Effective inertia `∂fᵢ/∂äᵢ` [kg], 3×3 in {B}.
#[inline]
pub fn effective_inertia(kind: &LegKind, ld: &LegData) -> Matrix3<f64> {
    match kind {
        LegKind::Ups(ups) => ups::effective_inertia(ups, ld),
        LegKind::Pus(pus) => pus::effective_inertia(pus, ld),
    }
}

/// Kinetic energy [J] of the leg's bodies and the drive's moving parts.
#[inline]
pub fn kinetic_energy(kind: &LegKind, ld: &LegData, qd: f64) -> f64 {
    match kind {
        LegKind::Ups(ups) => ups::kinetic_energy(ups, ld, qd),
        LegKind::Pus(pus) => pus::kinetic_energy(pus, ld, qd),
    }
}

/// Potential energy [J] of the leg's bodies in gravity, zero at the {B} origin.
#[inline]
pub fn potential_energy(kind: &LegKind, ld: &LegData, gravity: &Vector3<f64>) -> f64 {
    match kind {
        LegKind::Ups(ups) => ups::potential_energy(ups, ld, gravity),
        LegKind::Pus(pus) => pus::potential_energy(pus, ld, gravity),
    }
}

/// Mass of the leg's bodies [kg] (the drive's reflected mass excluded).
pub fn moving_mass_kg(kind: &LegKind) -> f64 {
    match kind {
        LegKind::Ups(ups) => ups.lower.mass_kg + ups.upper.mass_kg,
        LegKind::Pus(pus) => pus.slider_mass_kg + pus.link.mass_kg,
    }
}

/// The same leg with every mass and inertia (the drive's included) scaled by `s` [-].
pub fn with_inertia_scaled(kind: &LegKind, s: f64) -> LegKind {
    match kind {
        LegKind::Ups(ups) => LegKind::Ups(ups.with_inertia_scaled(s)),
        LegKind::Pus(pus) => LegKind::Pus(pus.with_inertia_scaled(s)),
    }
}

/// The kind's key in model files: `"ups"` or `"pus"`.
pub fn kind_name(kind: &LegKind) -> &'static str {
    kind.name()
}

/// Where a leg's lower joint — the one its link pivots about, opposite the
/// platform joint — is for the actuated coordinate `q`: `origin + direction·q`,
/// moving along a guide (a rail) of `guide_m` from `origin`, or fixed where
/// the direction is zero (the base joint of a leg that changes length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowerJoint {
    /// Where it is at `q = 0` in {B} [m] (the fixed joint itself if fixed).
    pub origin_b_m: Vector3<f64>,
    /// The unit direction it moves along, or zero [-].
    pub direction_b: Vector3<f64>,
    /// The length of its guide [m] (0 if fixed).
    pub guide_m: f64,
}

impl LowerJoint {
    /// Whether it stays where it is.
    pub fn is_fixed(&self) -> bool {
        self.direction_b == Vector3::zeros()
    }

    /// Where it is at `q` [m] in {B} [m].
    pub fn at(&self, q: f64) -> Vector3<f64> {
        self.origin_b_m + self.direction_b * q
    }
}

/// A run's recorded joint-space columns, one per leg, each named with the
/// unit of the leg's coordinate ([`LegKind::coordinate_unit`]): `q_leg3_m`,
/// and a rotary leg's would be `q_leg3_rad`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointColumn {
    /// The true coordinate `q`.
    Position,
    /// The reference `q_d`.
    Reference,
    /// The reference's rate `q̇_d`.
    ReferenceRate,
}

impl JointColumn {
    /// What the names of this column start with, for leg `leg` (1-based):
    /// the name without its unit.
    pub fn stem(self, leg: usize) -> String {
        match self {
            JointColumn::Position => format!("q_leg{leg}_"),
            JointColumn::Reference => format!("q_ref_leg{leg}_"),
            JointColumn::ReferenceRate => format!("qd_ref_leg{leg}_"),
        }
    }

    /// The column's name for leg `leg` (1-based) of coordinate unit `unit`.
    pub fn name(self, leg: usize, unit: &str) -> String {
        match self {
            JointColumn::ReferenceRate => format!("{}{unit}_s", self.stem(leg)),
            _ => format!("{}{unit}", self.stem(leg)),
        }
    }
}

/// The inertia of a leg whose drive moves a slider that carries a link of
/// constant length to the platform, as a law written for such legs reads it
/// (Honegger, Codourey & Burdet's linear form of the Hexaglide).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderLink {
    /// The slider's mass [kg].
    pub slider_mass_kg: f64,
    /// The drive's mass reflected onto the slider [kg].
    pub reflected_mass_kg: f64,
    /// The link's mass [kg].
    pub link_mass_kg: f64,
    /// The link's first moment about the slider joint along the link [kg·m].
    pub link_first_moment_kg_m: f64,
    /// The link's transverse inertia about the slider joint [kg·m²].
    pub link_inertia_kg_m2: f64,
    /// The link's length [m].
    pub link_length_m: f64,
}

/// What the rest of hexapod asks of a kind of leg beyond its kinematics and
/// dynamics — names, the lower joint, the workspace's pieces — answered here
/// so that nothing outside `leg/` and `model/` matches on the kind.
impl LegKind {
    /// The slider and link of a leg made of them (a PUS leg), `None` for a
    /// leg of another make.
    pub fn slider_link(&self) -> Option<SliderLink> {
        match self {
            LegKind::Pus(pus) => {
                let [ms, mr, ml, beta, j] = *<&[f64; 5]>::try_from(pus.parameters()).ok()?;
                Some(SliderLink {
                    slider_mass_kg: ms,
                    reflected_mass_kg: mr,
                    link_mass_kg: ml,
                    link_first_moment_kg_m: beta,
                    link_inertia_kg_m2: j,
                    link_length_m: pus.link_length_m,
                })
            }
            LegKind::Ups(_) => None,
        }
    }

    /// The kind's key in model files: `"ups"` or `"pus"`.
    pub fn name(&self) -> &'static str {
        match self {
            LegKind::Ups(_) => "ups",
            LegKind::Pus(_) => "pus",
        }
    }

    /// The unit of its actuated coordinate `q` (a rotary leg's would be `"rad"`).
    pub fn coordinate_unit(&self) -> &'static str {
        match self {
            LegKind::Ups(_) | LegKind::Pus(_) => "m",
        }
    }

    /// What people call its coordinates and their range, in text: `("leg
    /// lengths", "stroke")` or `("slider positions", "rail")`.
    pub fn coordinate_words(&self) -> (&'static str, &'static str) {
        match self {
            LegKind::Ups(_) => ("leg lengths", "stroke"),
            LegKind::Pus(_) => ("slider positions", "rail"),
        }
    }

    /// Its lower joint's place as its coordinate changes.
    pub fn lower_joint(&self) -> LowerJoint {
        match self {
            LegKind::Ups(u) => LowerJoint {
                origin_b_m: u.base_joint_b_m,
                direction_b: Vector3::zeros(),
                guide_m: 0.0,
            },
            LegKind::Pus(p) => LowerJoint {
                origin_b_m: p.rail.start_b_m,
                direction_b: p.rail.direction_b,
                guide_m: p.rail.length_m,
            },
        }
    }

    /// The margin kept from its serial singularity [rad], for a kind that
    /// has one inside its workspace.
    pub fn serial_singularity_margin_rad(&self) -> Option<f64> {
        match self {
            LegKind::Ups(_) => None,
            LegKind::Pus(p) => Some(p.singularity_margin_rad),
        }
    }

    /// The box of platform-origin positions the leg could reach with its
    /// coordinate in `range_m`, for the platform joint at `arm_b` [m] from
    /// the origin in {B}.
    pub fn reach_box(
        &self,
        range_m: [f64; 2],
        arm_b: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            LegKind::Ups(u) => u.reach_box(range_m[1], arm_b),
            LegKind::Pus(p) => p.reach_box(range_m, arm_b),
        }
    }

    /// The coordinate that puts the platform joint at `joint_b_m` [m], or
    /// `None` where the leg cannot put it there.
    pub fn coordinate_at(&self, joint_b_m: &Vector3<f64>) -> Option<f64> {
        match self {
            LegKind::Ups(u) => u.coordinate_at(joint_b_m),
            LegKind::Pus(p) => p.coordinate_at(joint_b_m),
        }
    }

    /// The values of `t` where the platform joint on the line
    /// `origin + arm_b + t·e_axis` crosses a limit of the leg that has a
    /// closed form there (the coordinate's range, the serial margin, the
    /// passive `cones` where the kind has them in closed form), pushed to
    /// `out`.
    pub fn line_crossings(
        &self,
        range_m: [f64; 2],
        origin: &Vector3<f64>,
        arm_b: &Vector3<f64>,
        axis: usize,
        cones: &[(Option<f64>, Vector3<f64>); 2],
        out: &mut Vec<f64>,
    ) {
        match self {
            LegKind::Ups(u) => u.line_crossings(range_m, origin, arm_b, axis, cones, out),
            LegKind::Pus(p) => p.line_crossings(range_m, origin, arm_b, axis, out),
        }
    }
}

/// `P⊥ x`: the part of `x` across the unit vector `u`.
#[inline]
pub(crate) fn across(u: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    x - u * u.dot(x)
}
