//! Limits of the passive joints and the links, where a model file gives
//! them (`[passive_limits]`): a cone per base and platform joint about the
//! leg's direction at home, and a radius per leg so that two legs do not
//! pass through each other. Checked by `analysis::limit_at`.

use nalgebra::Vector3;

use super::LEGS;

/// What the passive joints and the links allow.
#[derive(Debug, Clone, PartialEq)]
pub struct PassiveLimits {
    /// Half-angle of each base joint's cone [rad] (PUS: the joint on the slider).
    pub base_cone_rad: Option<f64>,
    /// Half-angle of each platform joint's cone [rad].
    pub platform_cone_rad: Option<f64>,
    /// Radius of each leg as a cylinder about its joint centres [m].
    pub link_radius_m: Option<f64>,
    /// Each base cone's axis in {B} [-]: the leg's unit direction at home,
    /// from the base joint towards the platform.
    pub base_axes_b: [Vector3<f64>; LEGS],
    /// Each platform cone's axis in {P} [-]: the same direction at home, in {P}.
    pub platform_axes_p: [Vector3<f64>; LEGS],
    /// The pairs of legs `(i, j)`, `i < j`, that may interfere: those that
    /// share no joint (legs meeting at a joint touch there by design).
    pub pairs: Vec<(usize, usize)>,
}

impl PassiveLimits {
    /// `cos` of the base cone's half-angle (−1 for none: every direction allowed).
    pub fn base_cos(&self) -> f64 {
        self.base_cone_rad.map_or(-1.0, f64::cos)
    }

    /// `cos` of the platform cone's half-angle (−1 for none).
    pub fn platform_cos(&self) -> f64 {
        self.platform_cone_rad.map_or(-1.0, f64::cos)
    }
}
