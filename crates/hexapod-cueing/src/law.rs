//! A cueing law as the judging sees it, and the one trait every law
//! answers the loop and the judging through: the vehicle's specific force
//! and angular velocity at the head in, the platform's cue out, a step at a
//! time.

use nalgebra::Vector3;

use crate::cue::Cue;
use crate::washout::ClassicalWashout;

/// A cueing law as the judging sees it: the vehicle's specific force and
/// angular velocity at the head in, the platform's cue out, a step at a time.
pub trait CueLaw {
    /// The cue for the next step.
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue;
    /// Steps that gave up their own solve so far.
    fn fallbacks(&self) -> usize {
        0
    }
    /// Of those, the steps given to a fall-back law.
    fn washout_steps(&self) -> usize {
        0
    }
}

impl CueLaw for ClassicalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueLaw for crate::optimal::OptimalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueLaw for crate::mpc::MpcCueing {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s).cue
    }
    fn fallbacks(&self) -> usize {
        crate::mpc::MpcCueing::fallbacks(self)
    }
    fn washout_steps(&self) -> usize {
        crate::mpc::MpcCueing::washout_steps(self)
    }
}
