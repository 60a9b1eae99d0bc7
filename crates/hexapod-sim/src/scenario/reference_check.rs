//! The run's reference checked: finite, reachable by every leg, inside the
//! ranges, at joint speeds and accelerations a machine can have, clear of
//! parallel singularities, its start one the plant can hold.

use hexapod_control::Reference;
use hexapod_core::dynamics;
use hexapod_core::input::plausible_bound;
use hexapod_core::kinematics::out_of_range;
use hexapod_core::Model;
use nalgebra::Vector6;

use super::error::Ck;
use super::ScenarioError;
use crate::trajectory::Trajectory;

/// The reference is checked at no more than this many instants (for runs
/// longer than 1000 s at 1 kHz, every `duration/RANGE_CHECK_SAMPLES`), so
/// that the check stays within about a second; the loop checks every step
/// anyway.
const RANGE_CHECK_SAMPLES: f64 = 1e6;

/// The reference, sampled at the control rate (`period_s`), must be
/// finite with its two derivatives, reachable by every leg, keep every
/// joint inside its range at speeds and accelerations a machine can have
/// (the plausible bounds of m/s and m/s² keys), stay clear of parallel
/// singularities and (where the model gives them) inside its passive limits
/// for the whole run.
pub(super) fn check_reference_in_range(
    ck: &Ck,
    model: &Model,
    traj: &Trajectory,
    duration_s: f64,
    period_s: f64,
) -> Result<(), ScenarioError> {
    let mut data = model.make_data();
    let sign = hexapod_core::analysis::home_sign(model, &mut data);
    let step = period_s.max(duration_s / RANGE_CHECK_SAMPLES);
    let steps = (duration_s / step).ceil() as usize;
    let (speed_bound, _) = plausible_bound("_m_s").unwrap_or((f64::INFINITY, ""));
    let (accel_bound, _) = plausible_bound("_m_s2").unwrap_or((f64::INFINITY, ""));
    for k in 0..=steps {
        let t = (k as f64 * step).min(duration_s);
        let (x, v, a) = traj.evaluate(t);
        let finite = |v: &Vector6<f64>| v.iter().all(|c| c.is_finite());
        if !(finite(&x) && finite(&v) && finite(&a)) {
            return Err(ck.invalid(
                "trajectory",
                format!(
                    "a reference at t = {t:.3} s whose {} is not finite",
                    if !finite(&x) {
                        "pose"
                    } else if !finite(&v) {
                        "rate"
                    } else {
                        "acceleration"
                    }
                ),
                "terms whose pose, rate and acceleration are finite at every control tick",
            ));
        }
        if let Err(e) = Reference::from_coordinates(model, &mut data, t, &x, &v, &a) {
            return Err(ck.invalid(
                "trajectory",
                format!("a pose at t = {t:.3} s where {e}"),
                "a reference every leg reaches",
            ));
        }
        let fastest = data.qd_m_s.amax();
        let hardest = data.qdd_m_s2.amax();
        let too_fast = !fastest.is_finite() || fastest > speed_bound;
        if too_fast || !hardest.is_finite() || hardest > accel_bound {
            let (i, what, value, bound, unit) = if too_fast {
                (data.qd_m_s.iamax(), "speed", fastest, speed_bound, "m/s")
            } else {
                (
                    data.qdd_m_s2.iamax(),
                    "acceleration",
                    hardest,
                    accel_bound,
                    "m/s²",
                )
            };
            return Err(ck.invalid(
                "trajectory",
                format!(
                    "leg {} at a joint {what} of {value:.3e} {unit} at t = {t:.3} s",
                    i + 1
                ),
                &format!("a reference no joint follows faster than {bound:e} {unit}"),
            ));
        }
        if let Some((i, q)) = out_of_range(model, &data) {
            let range = model.legs()[i].range;
            return Err(ck.invalid(
                "trajectory",
                format!("leg {} at q = {q:.4} m at t = {t:.3} s", i + 1),
                &format!(
                    "a reference inside the joint range [{}, {}] m",
                    range.min_m, range.max_m
                ),
            ));
        }
        // a reference through a parallel singularity asks for forces no leg
        // can give (the Jacobian's determinant leaves home's sign, or vanishes)
        if hexapod_core::analysis::parallel_singular(model, &data, sign) {
            return Err(ck.invalid(
                "trajectory",
                format!("a pose at t = {t:.3} s past a parallel singularity"),
                "a reference that keeps the Jacobian's determinant the sign it has at home, away from zero",
            ));
        }
        if let Some(limit) = hexapod_core::analysis::passive::passive_limit(model, &data) {
            return Err(ck.invalid(
                "trajectory",
                format!("a pose at t = {t:.3} s with {limit}"),
                "a reference inside the model's passive limits (joint cones, link clearance)",
            ));
        }
    }
    Ok(())
}

/// The start (the reference at t = 0 plus the initial offset) must be a pose
/// every leg of the plant reaches, inside the ranges, with forces that hold it.
pub(super) fn check_start(
    ck: &Ck,
    plant: &Model,
    traj: &Trajectory,
    offset: &Vector6<f64>,
) -> Result<(), ScenarioError> {
    let (x0, _, _) = traj.evaluate(0.0);
    let pose = hexapod_core::Pose::from_coordinates(&(x0 + offset));
    let mut data = plant.make_data();
    if let Err(e) = dynamics::static_forces(plant, &mut data, &pose) {
        return Err(ck.invalid(
            "initial.offset",
            format!("a start where {e}"),
            "a start every leg reaches, away from singularities",
        ));
    }
    if let Some((i, q)) = out_of_range(plant, &data) {
        return Err(ck.invalid(
            "initial.offset",
            format!("a start with leg {} at q = {q:.4} m", i + 1),
            "a start with every joint inside its range",
        ));
    }
    Ok(())
}
