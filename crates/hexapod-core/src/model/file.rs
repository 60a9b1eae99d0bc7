//! The raw stage of a model file: serde structs that mirror the TOML exactly.
//! Nothing is checked here beyond types and key names; `validate.rs` turns a
//! [`ModelFile`] into a [`crate::Model`]. Every key is documented in
//! `docs/model-format.md`.

use serde::Deserialize;

/// The whole model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Short name of the mechanism.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Gravity in {B} [m/s²]; default `[0, 0, -9.81]`.
    pub gravity_m_s2: Option<[f64; 3]>,
    /// The home pose.
    pub home: HomeFile,
    /// The moving platform with its payload.
    pub platform: RigidBodyFile,
    /// The six legs.
    pub legs: LegsFile,
}

/// `[home]`: the pose the machine rests in.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HomeFile {
    /// Position of the {P} origin in {B} [m].
    pub position_m: [f64; 3],
    /// Z-Y-X Euler angles `[roll, pitch, yaw]` [deg]; default zero.
    pub rpy_deg: Option<[f64; 3]>,
}

/// `[platform]`: a rigid body given at its centre of mass.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodyFile {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Centre of mass in {P} [m].
    pub com_m: [f64; 3],
    /// Moments of inertia `[Ixx, Iyy, Izz]` about the centre of mass, axes of {P} [kg·m²].
    pub inertia_kg_m2: [f64; 3],
    /// Products of inertia `[Ixy, Ixz, Iyz]` (tensor entries) [kg·m²]; default zero.
    pub products_of_inertia_kg_m2: Option<[f64; 3]>,
}

/// `[legs]`: what the six legs share, and their joint geometry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegsFile {
    /// The kind of leg: `"ups"` (universal–prismatic–spherical).
    pub kind: String,
    /// Base joint centres in {B} [m], one per leg; or give the polar form below.
    pub base_joints_m: Option<Vec<[f64; 3]>>,
    /// Radius of the base joint circle [m].
    pub base_radius_m: Option<f64>,
    /// Angles of the base joints about z of {B} [deg], one per leg.
    pub base_angles_deg: Option<Vec<f64>>,
    /// Height of the base joints in {B} [m]; default 0.
    pub base_z_m: Option<f64>,
    /// Platform joint centres in {P} [m], one per leg; or give the polar form below.
    pub platform_joints_m: Option<Vec<[f64; 3]>>,
    /// Radius of the platform joint circle [m].
    pub platform_radius_m: Option<f64>,
    /// Angles of the platform joints about z of {P} [deg], one per leg.
    pub platform_angles_deg: Option<Vec<f64>>,
    /// Height of the platform joints in {P} [m]; default 0.
    pub platform_z_m: Option<f64>,
    /// Shortest actuator position [m] (for `ups`, the joint-to-joint length).
    pub stroke_min_m: f64,
    /// Longest actuator position [m].
    pub stroke_max_m: f64,
    /// The body that turns with the leg about the base joint (`ups`).
    pub lower: Option<LegBodyFile>,
    /// The body that slides in the lower one and ends in the platform joint (`ups`).
    pub upper: Option<LegBodyFile>,
    /// Motor and screw.
    pub actuator: ActuatorFile,
    /// Friction in the screw and guide.
    pub friction: FrictionFile,
}

/// A slender leg body: mass on the leg axis, no inertia about the axis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegBodyFile {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Distance of the centre of mass from the body's own joint along the leg [m].
    pub com_from_joint_m: f64,
    /// Moment of inertia about any axis through the centre of mass across the leg [kg·m²].
    pub transverse_inertia_kg_m2: f64,
}

/// `[legs.actuator]`: a motor driving a ball screw.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFile {
    /// Screw lead: travel per motor revolution [m/rev].
    pub screw_lead_m: f64,
    /// Peak motor torque [N·m].
    pub peak_motor_torque_n_m: f64,
    /// Rotor plus screw inertia about the screw axis [kg·m²].
    pub rotor_inertia_kg_m2: f64,
}

/// `[legs.friction]`: Coulomb plus viscous friction along the actuator.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionFile {
    /// Coulomb force [N].
    pub coulomb_n: f64,
    /// Viscous coefficient [N·s/m].
    pub viscous_n_s_m: f64,
}
