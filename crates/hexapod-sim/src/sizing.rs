//! What a scenario's reference asks of each actuator: along the reference
//! at the control rate, inverse dynamics of the true plant (with friction,
//! no disturbance) — the numbers a drive catalogue asks for.

use hexapod_control::Reference;
use hexapod_core::dynamics::{self, DynamicsError, FrictionMode};
use hexapod_core::kinematics::IkError;
use hexapod_core::TaskVector;

use crate::scenario::Scenario;

/// One actuator's needs along the reference.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ActuatorNeeds {
    /// Largest force magnitude [N].
    pub peak_force_n: f64,
    /// RMS force [N].
    pub rms_force_n: f64,
    /// Largest joint speed [m/s].
    pub peak_speed_m_s: f64,
    /// Largest mechanical power `|F·q̇|` [W].
    pub peak_power_w: f64,
    /// Peak force times peak speed [W] (a drive's rating corner).
    pub peak_force_times_peak_speed_w: f64,
    /// The stroke used: smallest and largest joint position [m].
    pub stroke_m: [f64; 2],
}

/// Why the reference could not be sized.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizingError {
    /// A leg cannot reach the reference.
    #[error("the reference is out of reach at t = {time_s:.4} s: {error}")]
    Unreachable {
        /// When [s].
        time_s: f64,
        /// The leg's error.
        error: IkError,
    },
    /// Inverse dynamics has no answer there.
    #[error("inverse dynamics fails at t = {time_s:.4} s: {error}")]
    Dynamics {
        /// When [s].
        time_s: f64,
        /// Why.
        error: DynamicsError,
    },
}

/// The needs of each actuator along `scenario`'s reference, at its control
/// rate over its duration, on the plant's model at the start of the run.
pub fn reference_needs(scenario: &Scenario) -> Result<[ActuatorNeeds; 6], SizingError> {
    let model = &scenario.plant_phases[0].1;
    let mut data = model.make_data();
    let mut out = [ActuatorNeeds {
        stroke_m: [f64::INFINITY, f64::NEG_INFINITY],
        ..Default::default()
    }; 6];
    let mut sum_sq = [0.0; 6];
    let ticks = scenario.ticks();
    let none = TaskVector::zeros();
    for k in 0..=ticks {
        let t = k as f64 * scenario.period_s();
        let (x, xd, xdd) = scenario.trajectory.evaluate(t);
        let r = Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd)
            .map_err(|error| SizingError::Unreachable { time_s: t, error })?;
        let f = *dynamics::inverse(
            model,
            &mut data,
            &r.pose,
            &r.twist,
            &r.accel,
            &none,
            FrictionMode::Included,
        )
        .map_err(|error| SizingError::Dynamics { time_s: t, error })?;
        for i in 0..6 {
            let n = &mut out[i];
            n.peak_force_n = n.peak_force_n.max(f[i].abs());
            sum_sq[i] += f[i] * f[i];
            n.peak_speed_m_s = n.peak_speed_m_s.max(r.qd_m_s[i].abs());
            n.peak_power_w = n.peak_power_w.max((f[i] * r.qd_m_s[i]).abs());
            n.stroke_m = [n.stroke_m[0].min(r.q_m[i]), n.stroke_m[1].max(r.q_m[i])];
        }
    }
    for i in 0..6 {
        out[i].rms_force_n = (sum_sq[i] / (ticks + 1) as f64).sqrt();
        out[i].peak_force_times_peak_speed_w = out[i].peak_force_n * out[i].peak_speed_m_s;
    }
    Ok(out)
}

/// How close a scenario's reference comes to the limits of the workspace.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Clearance {
    /// The smallest scaled inverse condition of the Jacobian along the
    /// reference [-] (0 at a parallel singularity).
    pub min_inverse_condition: f64,
    /// When [s].
    pub min_inverse_condition_at_s: f64,
    /// The smallest relative determinant of the Jacobian [-]
    /// (`analysis::relative_determinant`, home's sign).
    pub min_relative_determinant: f64,
    /// When [s].
    pub min_relative_determinant_at_s: f64,
    /// The closest any actuated joint comes to an end of its range [m].
    pub min_joint_margin_m: f64,
    /// Which leg (1-based).
    pub min_joint_margin_leg: usize,
    /// When [s].
    pub min_joint_margin_at_s: f64,
    /// The smallest clearance between two legs [m], where the model gives
    /// the links a radius.
    pub min_link_clearance_m: Option<f64>,
}

/// The reference's [`Clearance`], every control tick, on the plant's model
/// at the start of the run. That it never crosses a parallel singularity
/// nor leaves the limits was checked when the scenario was read.
pub fn reference_clearance(scenario: &Scenario) -> Result<Clearance, SizingError> {
    use hexapod_core::analysis::{home_sign, passive, relative_determinant, singularity};
    let model = &scenario.plant_phases[0].1;
    let mut data = model.make_data();
    let sign = home_sign(model, &mut data);
    let mut c = Clearance {
        min_inverse_condition: f64::INFINITY,
        min_inverse_condition_at_s: 0.0,
        min_relative_determinant: f64::INFINITY,
        min_relative_determinant_at_s: 0.0,
        min_joint_margin_m: f64::INFINITY,
        min_joint_margin_leg: 1,
        min_joint_margin_at_s: 0.0,
        min_link_clearance_m: None,
    };
    for k in 0..=scenario.ticks() {
        let t = k as f64 * scenario.period_s();
        let (x, xd, xdd) = scenario.trajectory.evaluate(t);
        let r = Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd)
            .map_err(|error| SizingError::Unreachable { time_s: t, error })?;
        // the reference's kinematics leave the Jacobian at its pose in `data`
        let ic = singularity::inverse_condition(&data, model.characteristic_length_m());
        if ic < c.min_inverse_condition {
            (c.min_inverse_condition, c.min_inverse_condition_at_s) = (ic, t);
        }
        let det = relative_determinant(model, &data) * sign;
        if det < c.min_relative_determinant {
            (c.min_relative_determinant, c.min_relative_determinant_at_s) = (det, t);
        }
        for (i, leg) in model.legs().iter().enumerate() {
            let m = leg.range.margin_m(r.q_m[i]);
            if m < c.min_joint_margin_m {
                (
                    c.min_joint_margin_m,
                    c.min_joint_margin_leg,
                    c.min_joint_margin_at_s,
                ) = (m, i + 1, t);
            }
        }
        if let Some((clear, _)) = passive::link_clearance(model, &data) {
            c.min_link_clearance_m = Some(c.min_link_clearance_m.map_or(clear, |m| m.min(clear)));
        }
    }
    Ok(c)
}
