//! The dynamics in Slotine–Li form on every shipped model: `M Ẍ_r + C Ẋ_r + G`
//! at the motion itself is the Newton-Euler force, `C ẋ + G` is the bias,
//! `Ṁ − 2C` is skew-symmetric, and the platform's Slotine–Li regressor
//! reproduces the platform's part.

mod common;

use common::{config, machine_pose, machines, rel_err, scaled, task_vector};
use hexapod_core::dynamics::{self, coriolis, newton_euler, regressor};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Belief, TaskVector};
use nalgebra::{Matrix6, SMatrix};
use proptest::prelude::*;

proptest! {
    #![proptest_config(config(256))]

    /// At the motion itself (`Ẋ_r = ẋ`, `Ẍ_r = ẍ`) the Slotine–Li form is
    /// `M ẍ + h`: equal to Newton-Euler up to round-off.
    #[test]
    fn slotine_li_at_the_motion_is_newton_euler((k, x) in machine_pose(), u in task_vector(1.0, 1.0), w in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let (xd, xdd) = (scaled(k, &u, 1.0), scaled(k, &w, 10.0));
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        let sl = dynamics::slotine_li(model, &mut data, &xd, &xd, &xdd);
        let ne = *newton_euler::generalized_force(model, &mut data, &xd, &xdd);
        prop_assert!(rel_err(&sl, &ne) < 1e-9, "{}: SL {sl} NE {ne}", model.name());
    }

    /// `C(x, ẋ)·ẋ + G(x)` is the bias `h(x, ẋ)` (Newton-Euler at ẍ = 0), and
    /// `G` alone the force at rest.
    #[test]
    fn coriolis_times_velocity_plus_gravity_is_the_bias((k, x) in machine_pose(), u in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let xd = scaled(k, &u, 1.0);
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        let g = dynamics::gravity(model, &data);
        let c = dynamics::coriolis_matrix(model, &mut data, &xd);
        let cx = dynamics::coriolis(model, &mut data, &xd, &xd);
        prop_assert!(rel_err(&(c * xd), &cx) < 1e-12);
        let h = *newton_euler::generalized_force(model, &mut data, &xd, &TaskVector::zeros());
        prop_assert!(rel_err(&(cx + g), &h) < 1e-9, "{}: Cẋ + G {} vs h {h}", model.name(), cx + g);
        let rest = *newton_euler::generalized_force(model, &mut data, &TaskVector::zeros(), &TaskVector::zeros());
        prop_assert!(rel_err(&g, &rest) < 1e-12);
    }

    /// `Ṁ − 2C` is skew-symmetric, with `Ṁ` by central differences of the
    /// mass matrix along the motion `x ⊕ tẋ` (h = 1e-6: truncation ~h²|M'''|
    /// and round-off ~1e-16|M|/h, both far below the 1e-7 relative bound).
    /// Any `C` with `Cẋ = h − G` differs from this one by some `S` with
    /// `Sẋ = 0`; the property holds only where `S` is skew (dropping a leg's
    /// `M_l J̇ₐ` term, say, breaks it). `Ṁ − 2C` itself is not zero.
    #[test]
    fn mass_matrix_rate_minus_twice_coriolis_is_skew((k, x) in machine_pose(), u in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let xd = scaled(k, &u, 1.0);
        let mut data = model.make_data();
        let h = 1e-6;
        let mut mass_at = |t: f64| -> Matrix6<f64> {
            inverse_position(model, &mut data, &x.perturbed(&(xd * t))).unwrap();
            *dynamics::mass_matrix(model, &mut data)
        };
        let m_dot = (mass_at(h) - mass_at(-h)) / (2.0 * h);
        inverse_position(model, &mut data, &x).unwrap();
        let c = dynamics::coriolis_matrix(model, &mut data, &xd);
        let n = m_dot - c * 2.0;
        let scale = c.amax().max(m_dot.amax()).max(1e-9);
        prop_assert!((n + n.transpose()).amax() < 1e-7 * scale, "{}: Ṁ − 2C = {n}", model.name());
        prop_assert!(n.amax() > 1e-6 * scale, "{}: Ṁ − 2C vanishes", model.name());
    }

    /// The platform's ten Slotine–Li columns times its parameters equal the
    /// Slotine–Li form of a model whose legs are massless (only the platform
    /// left), at any reference velocity and acceleration.
    #[test]
    fn platform_slotine_li_regressor_times_params((k, x) in machine_pose(), u in task_vector(1.0, 1.0), v in task_vector(1.0, 1.0), w in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model.believed(&Belief { legs_scale: 0.0, ..Belief::default() });
        let (xd, xd_r, xdd_r) = (scaled(k, &u, 1.0), scaled(k, &v, 1.0), scaled(k, &w, 10.0));
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        let y = regressor::platform_slotine_li_regressor(model, &data, &xd, &xd_r, &xdd_r);
        let theta = SMatrix::<f64, 10, 1>::from(model.platform().parameters());
        let sl = dynamics::slotine_li(model, &mut data, &xd, &xd_r, &xdd_r);
        prop_assert!(rel_err(&(y * theta), &sl) < 1e-9, "{}: {} vs {sl}", model.name(), y * theta);
    }

    /// `C(x, ẋ)·y` is linear in `y`, and for one leg alone the Christoffel form
    /// is symmetric in its two velocities (what the skew property rests on).
    #[test]
    fn christoffel_forms_are_symmetric((k, x) in machine_pose(), u in task_vector(1.0, 1.0), v in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let (xd, y) = (scaled(k, &u, 1.0), scaled(k, &v, 1.0));
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        hexapod_core::kinematics::inverse_velocity(model, &mut data, &xd);
        for (i, spec) in model.legs().iter().enumerate() {
            let ld = data.legs[i];
            let w = y.fixed_rows::<3>(0) + y.fixed_rows::<3>(3).cross(&ld.arm_b_m);
            let gamma_aw = hexapod_core::leg::christoffel(&spec.kind, &ld, data.qd_m_s[i], &w);
            // the same leg moving with w instead, applied to its ȧ
            let mut other = ld;
            other.joint_velocity_b_m_s = w;
            let qd_w = hexapod_core::leg::velocity(&spec.kind, &mut other);
            let gamma_wa = hexapod_core::leg::christoffel(&spec.kind, &other, qd_w, &ld.joint_velocity_b_m_s);
            let scale = gamma_aw.amax().max(gamma_wa.amax()).max(1e-9);
            prop_assert!((gamma_aw - gamma_wa).amax() < 1e-9 * scale, "{}: {gamma_aw} vs {gamma_wa}", model.name());
        }
        let c = coriolis::coriolis_matrix(model, &mut data, &xd);
        let cy = coriolis::coriolis(model, &mut data, &xd, &y);
        prop_assert!(rel_err(&(c * y), &cy) < 1e-12);
    }
}
