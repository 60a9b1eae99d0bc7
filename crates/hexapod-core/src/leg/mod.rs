//! The kinds of leg, behind one interface.
//!
//! Every kind of leg is a chain with one actuated coordinate `q` whose whole
//! configuration follows from where its platform joint `aᵢ` is. So the
//! platform sees a leg only through
//!
//! 1. its inverse kinematics: `q(aᵢ)`, the gradient `gᵢ = ∂q/∂aᵢ` (which makes
//!    the Jacobian row `[gᵢᵀ, (R·pᵢ × gᵢ)ᵀ]`), `q̇` and `q̈`;
//! 2. the force `fᵢ(aᵢ, ȧᵢ, äᵢ)` [N] its bodies need at the platform joint to
//!    move as the joint moves (gravity included, actuator and friction not):
//!    the leg's own inverse dynamics as a 3-DOF system in the coordinates `aᵢ`,
//!    derived twice (Newton-Euler and Lagrange) and in linear-in-parameters form;
//! 3. its effective inertia `∂fᵢ/∂äᵢ` (3×3), for the task-space mass matrix;
//! 4. its kinetic and potential energy, for the power balance;
//! 5. the same dynamics in momentum form, `f = d/dt(∂T/∂ȧ) + (∂V/∂a − ∂T/∂a)`,
//!    which needs no acceleration.
//!
//! The actuator force `Fᵢ` acts on the platform as `Fᵢ·gᵢ`, so that
//! `Σ Jₐᵢᵀ (gᵢ Fᵢ − fᵢ)` is what the legs give the platform. This module
//! dispatches on [`LegKind`]; each kind lives in its own file.

pub mod ups;

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::data::LegData;
use crate::model::{Leg, LegKind};

/// Inertial parameters per leg in the regressor; each kind documents its six.
pub const LEG_PARAMETERS: usize = 6;

/// Position kinematics from `ld.joint_b_m`: sets the link and gradient; returns `q` [m].
#[inline]
pub fn position(leg: &Leg, ld: &mut LegData) -> f64 {
    match &leg.kind {
        LegKind::Ups(ups) => ups::position(ups, ld),
    }
}

/// Velocity kinematics from `ld.joint_velocity_b_m_s`; returns `q̇` [m/s].
#[inline]
pub fn velocity(leg: &Leg, ld: &mut LegData) -> f64 {
    match &leg.kind {
        LegKind::Ups(_) => ups::velocity(ld),
    }
}

/// Acceleration kinematics from `ld.joint_acceleration_b_m_s2` and the rate
/// `qd` [m/s]; returns `q̈` [m/s²].
#[inline]
pub fn acceleration(leg: &Leg, ld: &mut LegData, qd: f64) -> f64 {
    match &leg.kind {
        LegKind::Ups(_) => ups::acceleration(ld, qd),
    }
}

/// The force [N] the leg needs at its platform joint, by Newton-Euler on each body.
#[inline]
pub fn joint_force_newton_euler(
    leg: &Leg,
    ld: &LegData,
    qd: f64,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    match &leg.kind {
        LegKind::Ups(ups) => ups::joint_force_newton_euler(leg, ups, ld, qd, qdd, gravity),
    }
}

/// The same force [N] from the leg's Lagrangian in the coordinates `aᵢ`.
#[inline]
pub fn joint_force_lagrange(
    leg: &Leg,
    ld: &LegData,
    qd: f64,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    match &leg.kind {
        LegKind::Ups(_) => ups::joint_force_lagrange(leg, ld, qd, qdd, gravity),
    }
}

/// The leg's Lagrangian in momentum form: `(∂T/∂ȧ, ∂V/∂a − ∂T/∂a)` [N·s, N],
/// so that the joint force is `f = d/dt(∂T/∂ȧ) + (∂V/∂a − ∂T/∂a)` with no
/// acceleration in either term (for identification from measured motion).
#[inline]
pub fn momentum_terms(
    leg: &Leg,
    ld: &LegData,
    qd: f64,
    gravity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    match &leg.kind {
        LegKind::Ups(_) => ups::momentum_terms(leg, ld, qd, gravity),
    }
}

/// The joint force in linear form: `fᵢ = Yᵢ · θᵢ` with `θᵢ` from [`parameters`].
#[inline]
pub fn joint_regressor(
    leg: &Leg,
    ld: &LegData,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> SMatrix<f64, 3, LEG_PARAMETERS> {
    match &leg.kind {
        LegKind::Ups(_) => ups::joint_regressor(ld, qdd, gravity),
    }
}

/// The leg's six inertial parameters, in the order of [`joint_regressor`].
pub fn parameters(leg: &Leg) -> [f64; LEG_PARAMETERS] {
    match &leg.kind {
        LegKind::Ups(_) => *leg.parameters(),
    }
}

/// Names of the six inertial parameters, for reports.
pub fn parameter_names(leg: &Leg) -> [&'static str; LEG_PARAMETERS] {
    match &leg.kind {
        LegKind::Ups(_) => ups::PARAMETER_NAMES,
    }
}

/// Effective inertia `∂fᵢ/∂äᵢ` [kg], 3×3 in {B}.
#[inline]
pub fn effective_inertia(leg: &Leg, ld: &LegData) -> Matrix3<f64> {
    match &leg.kind {
        LegKind::Ups(_) => ups::effective_inertia(leg, ld),
    }
}

/// Kinetic energy [J] of the leg's bodies and rotor.
#[inline]
pub fn kinetic_energy(leg: &Leg, ld: &LegData, qd: f64) -> f64 {
    match &leg.kind {
        LegKind::Ups(_) => ups::kinetic_energy(leg, ld, qd),
    }
}

/// Potential energy [J] of the leg's bodies in gravity, zero at the {B} origin.
#[inline]
pub fn potential_energy(leg: &Leg, ld: &LegData, gravity: &Vector3<f64>) -> f64 {
    match &leg.kind {
        LegKind::Ups(ups) => ups::potential_energy(ups, ld, gravity),
    }
}
