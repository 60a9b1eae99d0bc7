//! The Jacobian from the platform twist to actuator rates, and its scaled
//! condition number as a measure of nearness to singularity.

use nalgebra::{Matrix6, Vector3};

use crate::data::Data;
use crate::model::Model;

/// Fill `data.jacobian` from the leg gradients and arms of the last position
/// kinematics (which calls this itself). Row `i` is `[gᵢᵀ, (rᵢ × gᵢ)ᵀ]` with `rᵢ = R·pᵢ`, because
/// `q̇ᵢ = gᵢ·(v + ω × rᵢ) = gᵢ·v + (rᵢ × gᵢ)·ω`.
pub fn jacobian(model: &Model, data: &mut Data) {
    debug_assert!(data.belongs_to(model));
    for (i, ld) in data.legs.iter().enumerate() {
        let g = ld.gradient_b;
        let m: Vector3<f64> = ld.arm_b_m.cross(&g);
        data.jacobian
            .fixed_view_mut::<1, 6>(i, 0)
            .copy_from_slice(&[g.x, g.y, g.z, m.x, m.y, m.z]);
    }
}

/// Condition number (ratio of largest to smallest singular value) of the
/// Jacobian with its rotational columns divided by the model's characteristic
/// length, so that a rotation of `1/L` rad and a translation of 1 m weigh the
/// same. It is 1 for a perfectly isotropic pose and infinite at a singularity.
pub fn condition_number(model: &Model, data: &Data) -> f64 {
    debug_assert!(data.belongs_to(model));
    let mut scaled: Matrix6<f64> = data.jacobian;
    let inv_len = 1.0 / model.characteristic_length_m();
    for c in 3..6 {
        scaled.column_mut(c).scale_mut(inv_len);
    }
    let sv = scaled.singular_values();
    let (max, min) = sv.iter().fold((0.0_f64, f64::INFINITY), |(hi, lo), &s| {
        (hi.max(s), lo.min(s))
    });
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}
