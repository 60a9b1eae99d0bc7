//! Fixed-step classical Runge-Kutta (RK4) for the plant, with the drive target
//! and the external wrench held over each step, and a lagging drive's force
//! taken from its exact exponential over the step. Allocates nothing.

use hexapod_core::DynamicsError;
use nalgebra::Vector6;

use crate::plant::{Plant, PlantRate, PlantState};

/// One RK4 step of `h` [s] from `state` at `t_s` [s]; fails where a stage
/// leaves the poses every leg can reach.
pub fn rk4_step(
    plant: &mut Plant,
    state: &PlantState,
    t_s: f64,
    h: f64,
    target_n: &Vector6<f64>,
) -> Result<PlantState, DynamicsError> {
    // the wrench is held at its value at the start of the step, so a step in
    // the schedule that falls on a step boundary is taken exactly
    let wrench = plant.wrench(t_s);
    // with the target held, a lagging drive follows an exponential that is
    // known over the whole step: each stage takes it at its own time, and
    // the step ends on it exactly — stable for any lag, even one far
    // shorter than the step
    let lag = plant.actuator.lag_s;
    let drive_at = |fraction: f64| -> Vector6<f64> {
        if lag > 0.0 {
            target_n + (state.drive_n - target_n) * (-fraction * h / lag).exp()
        } else {
            state.drive_n
        }
    };
    let stage = |rate: &PlantRate, fraction: f64| {
        let mut s = state.advanced(rate, fraction * h);
        s.drive_n = drive_at(fraction);
        s
    };
    let k1 = plant.rate(state, t_s, target_n, &wrench)?;
    let k2 = plant.rate(&stage(&k1, 0.5), t_s + h / 2.0, target_n, &wrench)?;
    let k3 = plant.rate(&stage(&k2, 0.5), t_s + h / 2.0, target_n, &wrench)?;
    let k4 = plant.rate(&stage(&k3, 1.0), t_s + h, target_n, &wrench)?;
    let mix = PlantRate {
        position: (k1.position + (k2.position + k3.position) * 2.0 + k4.position) / 6.0,
        rotation: (k1.rotation + (k2.rotation + k3.rotation) * 2.0 + k4.rotation) / 6.0,
        twist: (k1.twist + (k2.twist + k3.twist) * 2.0 + k4.twist) / 6.0,
        drive: Vector6::zeros(),
    };
    let mut next = state.advanced(&mix, h);
    next.drive_n = drive_at(1.0);
    Ok(next)
}
