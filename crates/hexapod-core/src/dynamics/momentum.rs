//! The dynamics in momentum form, which needs no acceleration:
//!
//! ```text
//! M(x)·ẍ + h(x, ẋ) = d/dt Π(x, ẋ) + Ñ(x, ẋ),   Π = M(x)·ẋ,   Ñ = h − Ṁ·ẋ
//! ```
//!
//! so that a filter `a/(s + a)` turns the equations of motion into
//! `a·(Π − Π_f) + Ñ_f = (Jᵀ(F − f) + W)_f`, with nothing differentiated: what
//! identification from measured motion needs. The platform about the {P}
//! origin, with `h = R·(m c)` and `I_o` in {B}:
//!
//! ```text
//! (1) Π_p = [m v + ω × h;  h × v + I_o ω]
//! (2) Ñ_p = [−m g;  −(ω × h) × v − h × g]
//! ```
//!
//! (`d/dt Π_p + Ñ_p` is the Newton-Euler wrench of `newton_euler.rs`, since
//! `ḣ = ω × h` and `İ_o ω = ω × I_o ω`). Each leg adds `[μᵢ; rᵢ × μᵢ]` to `Π` and
//! `[ρᵢ; rᵢ × ρᵢ − (ω × rᵢ) × μᵢ]` to `Ñ`, with `(μᵢ, ρᵢ)` from
//! `leg::momentum_terms`.

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::data::Data;
use crate::kinematics::inverse_velocity;
use crate::leg;
use crate::math::inertia_map;
use crate::math::so3::skew;
use crate::model::inertia::RIGID_BODY_PARAMETERS;
use crate::model::Model;
use crate::pose::{split, stack, TaskVector};

/// The momentum `Π` and the remainder `Ñ` of the whole mechanism, or of a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Momentum {
    /// Generalized momentum `Π = M·ẋ` [N·s, N·m·s].
    pub momentum: TaskVector,
    /// `Ñ = h − Ṁ·ẋ` [N, N·m].
    pub rest: TaskVector,
}

/// The legs' part of `Π` and `Ñ` at the pose of the last position kinematics
/// with `twist`; runs the velocity kinematics.
pub fn legs(model: &Model, data: &mut Data, twist: &TaskVector) -> Momentum {
    inverse_velocity(model, data, twist);
    let (_, omega) = split(twist);
    let g = model.gravity_b_m_s2();
    let (mut p_f, mut p_m, mut n_f, mut n_m) = (
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let (mu, rho) = leg::momentum_terms(&spec.kind, ld, data.qd_m_s[i], g);
        let r = ld.arm_b_m;
        p_f += mu;
        p_m += r.cross(&mu);
        n_f += rho;
        n_m += r.cross(&rho) - omega.cross(&r).cross(&mu);
    }
    Momentum {
        momentum: stack(&p_f, &p_m),
        rest: stack(&n_f, &n_m),
    }
}

/// The platform's part in linear form: `Π_p = A·θ_p`, `Ñ_p = B·θ_p` with `θ_p`
/// its ten inertial parameters in the regressor's order (`dynamics::regressor`),
/// eqs. (1)–(2). Reads the rotation of the last position kinematics.
pub fn platform_regressor(
    model: &Model,
    data: &Data,
    twist: &TaskVector,
) -> (
    SMatrix<f64, 6, RIGID_BODY_PARAMETERS>,
    SMatrix<f64, 6, RIGID_BODY_PARAMETERS>,
) {
    let g = model.gravity_b_m_s2();
    let r = data.rotation_bp;
    let (v, omega) = split(twist);
    let wb = r.transpose() * omega;
    let mut a = SMatrix::<f64, 6, RIGID_BODY_PARAMETERS>::zeros();
    let mut b = SMatrix::<f64, 6, RIGID_BODY_PARAMETERS>::zeros();

    // mass: m v and −m g
    a.fixed_view_mut::<3, 1>(0, 0).copy_from(&v);
    b.fixed_view_mut::<3, 1>(0, 0).copy_from(&(-g));

    // first moment h = R (m c): ω × h, h × v; and ([v]×[ω]× + [g]×) h
    let (sv, sw) = (skew(&v), skew(&omega));
    a.fixed_view_mut::<3, 3>(0, 1).copy_from(&(sw * r));
    a.fixed_view_mut::<3, 3>(3, 1).copy_from(&(-sv * r));
    let moment_h: Matrix3<f64> = (sv * sw + skew(g)) * r;
    b.fixed_view_mut::<3, 3>(3, 1).copy_from(&moment_h);

    // inertia about the origin: I_o ω = R I_P Rᵀ ω
    a.fixed_view_mut::<3, 6>(3, 4)
        .copy_from(&(r * inertia_map(&wb)));
    (a, b)
}

/// `Π` and `Ñ` of the whole mechanism at the pose of the last position
/// kinematics with `twist`; runs the velocity kinematics.
pub fn momentum(model: &Model, data: &mut Data, twist: &TaskVector) -> Momentum {
    let legs = legs(model, data, twist);
    let theta = SMatrix::<f64, RIGID_BODY_PARAMETERS, 1>::from(model.platform().parameters());
    let (a, b) = platform_regressor(model, data, twist);
    Momentum {
        momentum: legs.momentum + a * theta,
        rest: legs.rest + b * theta,
    }
}
