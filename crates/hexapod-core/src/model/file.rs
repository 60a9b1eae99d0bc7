//! The raw stage of a model file: serde structs that mirror the TOML exactly.
//! Nothing is checked here beyond types and key names; `validate.rs` turns a
//! [`ModelFile`] into a [`crate::Model`]. Every key is documented in
//! `docs/model-format.md`.
//!
//! `[legs]` and `[legs.drive]` are tagged by their `kind` key and each kind has
//! its own table with its own keys. So that an error inside them still names
//! its full key path and line, the file is read twice: first only the two
//! `kind` keys ([`Kinds`]), then in full as the struct of those kinds
//! ([`ModelFileOf`] with the matching type parameters), which
//! `validate::parse` turns into the one [`ModelFile`].

use serde::Deserialize;

/// The whole model file.
pub type ModelFile = ModelFileOf<LegsFile>;

/// The whole model file, with the legs table of type `L`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFileOf<L> {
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
    pub legs: L,
    /// Optional limits of the passive joints and the links.
    pub passive_limits: Option<PassiveLimitsFile>,
}

impl<L> ModelFileOf<L> {
    /// The same file with its legs table mapped by `f`.
    pub fn map_legs<M>(self, f: impl FnOnce(L) -> M) -> ModelFileOf<M> {
        ModelFileOf {
            name: self.name,
            description: self.description,
            gravity_m_s2: self.gravity_m_s2,
            home: self.home,
            platform: self.platform,
            legs: f(self.legs),
            passive_limits: self.passive_limits,
        }
    }
}

/// The `kind` keys of `[legs]` and `[legs.drive]`, read first.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Kinds {
    /// The legs table, if any.
    pub legs: Option<LegsKinds>,
}

/// The `kind` keys of `[legs]` and `[legs.drive]`.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct LegsKinds {
    /// `legs.kind`.
    pub kind: Option<String>,
    /// `legs.drive`, if any.
    pub drive: Option<DriveKind>,
}

/// The `kind` key of `[legs.drive]`.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct DriveKind {
    /// `legs.drive.kind`.
    pub kind: Option<String>,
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

/// `[passive_limits]`: what the passive joints and the links allow, each
/// key optional.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveLimitsFile {
    /// Half-angle of each base joint's cone [deg] (PUS: the joint on the
    /// slider), about the leg's direction at home.
    pub base_cone_deg: Option<f64>,
    /// Half-angle of each platform joint's cone [deg], about the leg's
    /// direction at home, fixed to the platform.
    pub platform_cone_deg: Option<f64>,
    /// Radius of every leg (PUS: link) as a cylinder [m]: two legs that do
    /// not share a joint stay at least twice it apart.
    pub link_radius_m: Option<f64>,
}

/// `[legs]`, one variant per kind.
#[derive(Debug, Clone)]
pub enum LegsFile {
    /// `kind = "ups"`.
    Ups(UpsLegsFile),
    /// `kind = "pus"`.
    Pus(PusLegsFile),
}

/// `[legs]` with `kind = "ups"`: universal–prismatic–spherical legs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UpsLegsFile<D = DriveFile> {
    /// `"ups"`.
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
    /// Shortest joint-to-joint length [m].
    pub stroke_min_m: f64,
    /// Longest joint-to-joint length [m].
    pub stroke_max_m: f64,
    /// The body that turns with the leg about the base joint.
    pub lower: LegBodyFile,
    /// The body that slides in the lower one and ends in the platform joint.
    pub upper: LegBodyFile,
    /// What drives the leg.
    pub drive: D,
    /// Friction along the leg.
    pub friction: FrictionFile,
}

/// `[legs]` with `kind = "pus"`: sliders on rails with constant-length links.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PusLegsFile<D = DriveFile> {
    /// `"pus"`.
    pub kind: String,
    /// Rail starts `A₀` in {B} [m], one per leg; or give the polar form below.
    pub rail_starts_m: Option<Vec<[f64; 3]>>,
    /// Rail directions in {B}, one per leg (normalised when read).
    pub rail_directions: Option<Vec<[f64; 3]>>,
    /// Radius of the circle the rails start on [m].
    pub rail_radius_m: Option<f64>,
    /// Angles of the rail starts about z of {B} [deg], one per leg.
    pub rail_angles_deg: Option<Vec<f64>>,
    /// Height of the rail starts in {B} [m]; default 0.
    pub rail_z_m: Option<f64>,
    /// Polar form: rails run inward towards the z axis, rising at this angle [deg]; default 0.
    pub rail_elevation_deg: Option<f64>,
    /// Length of every rail [m]: `q` ranges over `[0, rail_length_m]`.
    pub rail_length_m: f64,
    /// Length of every link, slider joint to platform joint [m].
    pub link_length_m: f64,
    /// Branch of each leg's inverse kinematics, `+1` or `-1`, leg 1 first.
    pub branches: Vec<i64>,
    /// Smallest angle between a link and the plane perpendicular to its rail [deg]; default 5.
    pub singularity_margin_deg: Option<f64>,
    /// Platform joint centres in {P} [m], one per leg; or give the polar form below.
    pub platform_joints_m: Option<Vec<[f64; 3]>>,
    /// Radius of the platform joint circle [m].
    pub platform_radius_m: Option<f64>,
    /// Angles of the platform joints about z of {P} [deg], one per leg.
    pub platform_angles_deg: Option<Vec<f64>>,
    /// Height of the platform joints in {P} [m]; default 0.
    pub platform_z_m: Option<f64>,
    /// The slider carriage.
    pub slider: SliderFile,
    /// The link.
    pub link: LinkFile,
    /// What drives the slider.
    pub drive: D,
    /// Friction along the rail.
    pub friction: FrictionFile,
}

impl<D> UpsLegsFile<D> {
    /// The same table with its drive mapped by `f`.
    pub fn map_drive<E>(self, f: impl FnOnce(D) -> E) -> UpsLegsFile<E> {
        UpsLegsFile {
            kind: self.kind,
            base_joints_m: self.base_joints_m,
            base_radius_m: self.base_radius_m,
            base_angles_deg: self.base_angles_deg,
            base_z_m: self.base_z_m,
            platform_joints_m: self.platform_joints_m,
            platform_radius_m: self.platform_radius_m,
            platform_angles_deg: self.platform_angles_deg,
            platform_z_m: self.platform_z_m,
            stroke_min_m: self.stroke_min_m,
            stroke_max_m: self.stroke_max_m,
            lower: self.lower,
            upper: self.upper,
            drive: f(self.drive),
            friction: self.friction,
        }
    }
}

impl<D> PusLegsFile<D> {
    /// The same table with its drive mapped by `f`.
    pub fn map_drive<E>(self, f: impl FnOnce(D) -> E) -> PusLegsFile<E> {
        PusLegsFile {
            kind: self.kind,
            rail_starts_m: self.rail_starts_m,
            rail_directions: self.rail_directions,
            rail_radius_m: self.rail_radius_m,
            rail_angles_deg: self.rail_angles_deg,
            rail_z_m: self.rail_z_m,
            rail_elevation_deg: self.rail_elevation_deg,
            rail_length_m: self.rail_length_m,
            link_length_m: self.link_length_m,
            branches: self.branches,
            singularity_margin_deg: self.singularity_margin_deg,
            platform_joints_m: self.platform_joints_m,
            platform_radius_m: self.platform_radius_m,
            platform_angles_deg: self.platform_angles_deg,
            platform_z_m: self.platform_z_m,
            slider: self.slider,
            link: self.link,
            drive: f(self.drive),
            friction: self.friction,
        }
    }
}

/// A slender leg body of a UPS leg: mass on the leg axis, no inertia about the axis.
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

/// `[legs.slider]` (kind `pus`): the carriage on the rail.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SliderFile {
    /// Mass [kg].
    pub mass_kg: f64,
}

/// `[legs.link]` (kind `pus`): the constant-length link, a slender body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkFile {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Distance of the centre of mass from the slider joint along the link [m].
    pub com_from_slider_joint_m: f64,
    /// Moment of inertia about any axis through the centre of mass across the link [kg·m²].
    pub transverse_inertia_kg_m2: f64,
}

/// `[legs.drive]`, one variant per kind.
#[derive(Debug, Clone)]
pub enum DriveFile {
    /// `kind = "ball-screw"`.
    BallScrew(BallScrewFile),
    /// `kind = "linear-motor"`.
    LinearMotor(LinearMotorFile),
}

/// `[legs.drive]` with `kind = "ball-screw"`: a motor driving a ball screw.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallScrewFile {
    /// `"ball-screw"`.
    pub kind: String,
    /// Screw lead: travel per motor revolution [m/rev].
    pub screw_lead_m: f64,
    /// Peak motor torque [N·m].
    pub peak_motor_torque_n_m: f64,
    /// Rotor plus screw inertia about the screw axis [kg·m²].
    pub rotor_inertia_kg_m2: f64,
}

/// `[legs.drive]` with `kind = "linear-motor"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearMotorFile {
    /// `"linear-motor"`.
    pub kind: String,
    /// Peak force [N].
    pub peak_force_n: f64,
}

/// `[legs.friction]`: Coulomb with a Stribeck rise, plus viscous.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionFile {
    /// Coulomb force [N].
    pub coulomb_n: f64,
    /// Viscous coefficient [N·s/m].
    pub viscous_n_s_m: f64,
    /// Force at rest [N]; default `coulomb_n` (no Stribeck rise).
    pub static_n: Option<f64>,
    /// Stribeck velocity [m/s]; required when `static_n` differs from `coulomb_n`.
    pub stribeck_velocity_m_s: Option<f64>,
    /// Regularization of the sign [m/s]; default 0 (a sharp sign).
    pub smoothing_m_s: Option<f64>,
}
