//! Actuator sizing over a box of accelerations. At a fixed state (pose and
//! twist) the actuator forces are affine in the platform's acceleration:
//! `F(ẍ) = c + A·(ẍ − ẍ₀)`, `c = F(ẍ₀)`, `A = ∂F/∂ẍ = J⁻ᵀ M` (friction
//! depends on the joint rates, fixed by the twist). Over the box
//! `|ẍ_j − ẍ₀_j| ≤ r_j` each force's largest magnitude is therefore exactly
//! `|c_i| + Σ_j |A_ij| r_j`, at the corner `ẍ₀ + sign(c_i)·sign(A_ij)·r_j`.

use crate::data::Data;
use crate::dynamics::{self, DynamicsError, FrictionMode};
use crate::model::Model;
use crate::pose::{Pose, TaskVector};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The worst case of one actuator over the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The largest force magnitude [N].
    pub force_n: f64,
    /// The acceleration `[a; α]` in {B} that gives it [m/s², rad/s²].
    pub corner: TaskVector,
}

/// The exact worst-case force of each actuator over accelerations
/// `center ± half_widths` at the state (`pose`, `twist`), with the joints'
/// friction and no external wrench.
pub fn peak_forces(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    twist: &TaskVector,
    center: &TaskVector,
    half_widths: &TaskVector,
) -> Result<[Peak; 6], DynamicsError> {
    let none = TaskVector::zeros();
    let c = *dynamics::inverse(
        model,
        data,
        pose,
        twist,
        center,
        &none,
        FrictionMode::Included,
    )?;
    // the columns of A = J⁻ᵀ·∂Q/∂ẍ by unit steps of the generalized force
    // at the kinematics just computed (exact: Q is affine in ẍ)
    let q0 = data.generalized_force;
    let lu = data.jacobian.transpose().lu();
    let mut a = nalgebra::Matrix6::zeros();
    for j in 0..6 {
        let mut e = *center;
        e[j] += 1.0;
        let qj = *dynamics::newton_euler::generalized_force(model, data, twist, &e);
        let col = lu
            .solve(&(qj - q0))
            .ok_or(DynamicsError::SingularJacobian)?;
        a.set_column(j, &col);
    }
    Ok(std::array::from_fn(|i| {
        let s = if c[i] >= 0.0 { 1.0 } else { -1.0 };
        let corner =
            TaskVector::from_fn(|j, _| center[j] + s * a[(i, j)].signum() * half_widths[j]);
        let force_n = c[i].abs()
            + (0..6)
                .map(|j| a[(i, j)].abs() * half_widths[j])
                .sum::<f64>();
        Peak { force_n, corner }
    }))
}

/// A bound on one actuator's force over a box of velocities and
/// accelerations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// No force in the boxes is larger than this [N].
    pub force_n: f64,
    /// The largest force reached at a corner of the velocity box, each with
    /// its worst acceleration [N]: the bound is at most `force_n − reached_n`
    /// above the true maximum.
    pub reached_n: f64,
}

/// A bound on each actuator's force over twists `twist ± twist_half` and
/// accelerations `accel ± accel_half` at `pose`, with the joints' friction.
///
/// Without friction the force is `c + A·ẍ + g(δ)` with `δ` the twist's
/// offset from the box's centre and `g` a quadratic (the velocity terms of
/// the Newton-Euler equations are quadratic in the twist, and the mass
/// matrix does not depend on it): `gᵢ(δ) = bᵢ·δ + δᵀ Qᵢ δ`, with `bᵢ` and
/// `Qᵢ` read exactly off 6 + 6 + 15 evaluations. So
/// `|Fᵢ| ≤ |cᵢ| + Σⱼ|Aᵢⱼ| rⱼ + Σⱼ|bᵢⱼ| sⱼ + Σⱼₖ|Qᵢⱼₖ| sⱼ sₖ + fᵢ` with `r`,
/// `s` the half-widths and `fᵢ` the friction's bound over the joint rates
/// the box allows, `max(f_c, f_s) + b·max|q̇ᵢ|` (`|q̇ᵢ| ≤ |Jᵢ·v₀| +
/// Σⱼ|Jᵢⱼ| sⱼ`). The maximum of an indefinite quadratic over a box need
/// not be at a corner; the corners give the lower figure `reached_n`.
pub fn force_bounds(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    (twist, twist_half): (&TaskVector, &TaskVector),
    (accel, accel_half): (&TaskVector, &TaskVector),
) -> Result<[Bound; 6], DynamicsError> {
    let none = TaskVector::zeros();
    let rigid = |data: &mut Data, v: &TaskVector, a: &TaskVector| {
        dynamics::inverse(model, data, pose, v, a, &none, FrictionMode::Excluded).copied()
    };
    let c = rigid(data, twist, accel)?;
    let jacobian = data.jacobian;
    let mut a_map = nalgebra::Matrix6::zeros();
    for j in 0..6 {
        let mut e = *accel;
        e[j] += 1.0;
        a_map.set_column(j, &(rigid(data, twist, &e)? - c));
    }
    // g(δ) = F(v₀ + δ) − F(v₀) at unit offsets: exact for a quadratic
    let g = |data: &mut Data, d: &TaskVector| -> Result<TaskVector, DynamicsError> {
        Ok(rigid(data, &(twist + d), accel)? - c)
    };
    let unit = |j: usize| TaskVector::from_fn(|k, _| if k == j { 1.0 } else { 0.0 });
    let mut plus = [TaskVector::zeros(); 6];
    let mut minus = [TaskVector::zeros(); 6];
    for j in 0..6 {
        plus[j] = g(data, &unit(j))?;
        minus[j] = g(data, &-unit(j))?;
    }
    let mut linear = [[0.0; 6]; 6]; // [actuator][j]
    let mut quad = [[[0.0; 6]; 6]; 6]; // [actuator][j][k], symmetric
    for j in 0..6 {
        for i in 0..6 {
            linear[i][j] = 0.5 * (plus[j][i] - minus[j][i]);
            quad[i][j][j] = 0.5 * (plus[j][i] + minus[j][i]);
        }
        for k in j + 1..6 {
            let both = g(data, &(unit(j) + unit(k)))?;
            for i in 0..6 {
                let q = 0.5 * (both[i] - plus[j][i] - plus[k][i]);
                quad[i][j][k] = q;
                quad[i][k][j] = q;
            }
        }
    }
    let rates = jacobian * twist;
    let mut bounds = [Bound {
        force_n: 0.0,
        reached_n: 0.0,
    }; 6];
    for i in 0..6 {
        let f = &model.legs()[i].friction;
        let qd_max = rates[i].abs()
            + (0..6)
                .map(|j| jacobian[(i, j)].abs() * twist_half[j])
                .sum::<f64>();
        let friction = f.coulomb_n.max(f.static_n).max(0.0) + f.viscous_n_s_m * qd_max;
        let mut force = c[i].abs() + friction;
        for j in 0..6 {
            force += a_map[(i, j)].abs() * accel_half[j] + linear[i][j].abs() * twist_half[j];
            for k in 0..6 {
                force += quad[i][j][k].abs() * twist_half[j] * twist_half[k];
            }
        }
        bounds[i].force_n = force;
    }
    // the corners of the velocity box, each with the worst acceleration
    let accel_part: [f64; 6] = std::array::from_fn(|i| {
        (0..6)
            .map(|j| a_map[(i, j)].abs() * accel_half[j])
            .sum::<f64>()
    });
    for corner in 0..64_u32 {
        let v = TaskVector::from_fn(|j, _| {
            twist[j] + if corner >> j & 1 == 1 { 1.0 } else { -1.0 } * twist_half[j]
        });
        let centre =
            dynamics::inverse(model, data, pose, &v, accel, &none, FrictionMode::Included)?;
        for i in 0..6 {
            bounds[i].reached_n = bounds[i].reached_n.max(centre[i].abs() + accel_part[i]);
        }
    }
    Ok(bounds)
}

/// The envelope of [`peak_forces`] over many poses: per actuator the
/// largest worst-case force [N] and the pose index that needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Per actuator, the largest force over the poses [N].
    pub peak_force_n: [f64; 6],
    /// Per actuator, which pose (index into the caller's list) needs it.
    pub at: [usize; 6],
    /// Per pose, the largest of its six worst-case forces [N] (NaN where
    /// the pose is not feasible or was not reached).
    pub per_pose_n: Vec<f64>,
    /// How many poses were evaluated: all of them unless `stop` was set.
    pub evaluated: usize,
}

/// [`peak_forces`] at rest (zero twist, accelerations `±half_widths` about
/// zero) over `poses`, on `threads` threads; poses that `feasible` refuses
/// are skipped (NaN in `per_pose_n`). Once `stop` is set (a Ctrl-C) no
/// further pose is evaluated: the envelope is of those evaluated, and
/// `evaluated` says how many.
pub fn envelope(
    model: &Model,
    poses: &[Pose],
    half_widths: &TaskVector,
    threads: usize,
    feasible: &(dyn Fn(&mut Data, &Pose) -> bool + Sync),
    stop: &AtomicBool,
) -> Envelope {
    let counter = AtomicUsize::new(0);
    let evaluated = &counter;
    let threads = threads.max(1);
    let chunk = poses.len().div_ceil(threads).max(1);
    let parts: Vec<Vec<[f64; 6]>> = std::thread::scope(|s| {
        let handles: Vec<_> = poses
            .chunks(chunk)
            .map(|part| {
                s.spawn(move || {
                    let mut data = model.make_data();
                    let zero = TaskVector::zeros();
                    part.iter()
                        .map(|pose| {
                            if stop.load(Ordering::Relaxed) {
                                return [f64::NAN; 6];
                            }
                            evaluated.fetch_add(1, Ordering::Relaxed);
                            if !feasible(&mut data, pose) {
                                return [f64::NAN; 6];
                            }
                            match peak_forces(model, &mut data, pose, &zero, &zero, half_widths) {
                                Ok(p) => p.map(|p| p.force_n),
                                Err(_) => [f64::NAN; 6],
                            }
                        })
                        .collect()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("an envelope thread does not panic"))
            .collect()
    });
    let mut env = Envelope {
        peak_force_n: [0.0; 6],
        at: [0; 6],
        per_pose_n: Vec::with_capacity(poses.len()),
        evaluated: counter.load(Ordering::Relaxed),
    };
    for (k, forces) in parts.into_iter().flatten().enumerate() {
        for (i, f) in forces.iter().enumerate() {
            if *f > env.peak_force_n[i] {
                env.peak_force_n[i] = *f;
                env.at[i] = k;
            }
        }
        let top = forces.iter().fold(f64::NAN, |m, x| m.max(*x));
        env.per_pose_n.push(top);
    }
    env
}

/// The joint acceleration [m/s²] every actuator can give at once from rest
/// at `pose`: the largest `a` such that any joint accelerations with
/// `|q̈ᵢ| ≤ a` need no more than `force_share` of each drive's peak force,
/// after what holds the platform against gravity and the friction at rest.
///
/// From rest the forces are `F = G + M_q·q̈` with `M_q = A·J⁻¹` the
/// joint-space mass matrix (`A = ∂F/∂ẍ`, `ẍ = J⁻¹ q̈` with no velocity), so
/// `|Fᵢ| ≤ |Gᵢ| + a·Σⱼ|M_q,ij|` and `a = minᵢ (s·F_peak,i − |Gᵢ| −
/// max(f_c, f_s)ᵢ) / Σⱼ|M_q,ij|`: exact for the worst sign pattern, and 0
/// where some drive cannot even hold the platform.
pub fn joint_acceleration_capacity_m_s2(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    force_share: f64,
) -> Result<f64, DynamicsError> {
    let none = TaskVector::zeros();
    let rigid = |data: &mut Data, a: &TaskVector| {
        dynamics::inverse(model, data, pose, &none, a, &none, FrictionMode::Excluded).copied()
    };
    let g = rigid(data, &none)?;
    let j_inv = data
        .jacobian
        .try_inverse()
        .ok_or(DynamicsError::SingularJacobian)?;
    let mut a_map = nalgebra::Matrix6::zeros();
    for j in 0..6 {
        let mut e = none;
        e[j] = 1.0;
        a_map.set_column(j, &(rigid(data, &e)? - g));
    }
    let m_q = a_map * j_inv;
    let capacity = model
        .legs()
        .iter()
        .enumerate()
        .map(|(i, leg)| {
            let rest = leg.friction.coulomb_n.max(leg.friction.static_n);
            let room = force_share * leg.drive.peak_force_n() - g[i].abs() - rest;
            let row: f64 = m_q.row(i).iter().map(|x| x.abs()).sum();
            (room / row).max(0.0)
        })
        .fold(f64::INFINITY, f64::min);
    if capacity.is_finite() {
        Ok(capacity)
    } else {
        Err(DynamicsError::Overflow)
    }
}
