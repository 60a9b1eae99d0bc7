//! Actuator limits and dynamics: the force limit that the motor's peak torque
//! gives through the screw lead (`2π·T/lead`), and an optional first-order
//! drive lag `τ·Ḟ = F_cmd − F`.

use nalgebra::Vector6;

/// What stands between the controller's command and the force on the leg.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorModel {
    /// Largest force magnitude per leg [N] (infinite when limits are off).
    pub limit_n: Vector6<f64>,
    /// Time constant of the drive [s]; 0 for none.
    pub lag_s: f64,
}

impl ActuatorModel {
    /// The command clamped to the limits, and whether any leg was clamped.
    #[inline]
    pub fn saturate(&self, command_n: &Vector6<f64>) -> (Vector6<f64>, bool) {
        let mut out = *command_n;
        let mut clamped = false;
        for i in 0..6 {
            let l = self.limit_n[i];
            if out[i] > l {
                out[i] = l;
                clamped = true;
            } else if out[i] < -l {
                out[i] = -l;
                clamped = true;
            }
        }
        (out, clamped)
    }

    /// Rate of the drive force [N/s] towards the clamped command; zero without lag.
    #[inline]
    pub fn drive_rate(&self, target_n: &Vector6<f64>, drive_n: &Vector6<f64>) -> Vector6<f64> {
        if self.lag_s > 0.0 {
            (target_n - drive_n) / self.lag_s
        } else {
            Vector6::zeros()
        }
    }
}
