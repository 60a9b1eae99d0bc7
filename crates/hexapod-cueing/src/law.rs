//! The two traits every cueing law answers through: [`CueingLaw`], the law
//! stepped (the vehicle's specific force and angular velocity at the head
//! in, the platform's cue out, a step at a time), and [`LawConfig`], its
//! checked settings, which build a fresh law for a run. Laws are found by
//! name in [`crate::registry`].

use std::any::Any;
use std::fmt;

use hexapod_core::Model;
use nalgebra::Vector3;

use crate::cue::Cue;
use crate::signal::Signal;
use crate::washout::ClassicalWashout;
use crate::LawError;

/// A cueing law, stepped at its own rate.
pub trait CueingLaw {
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

/// What a law is built for: the machine, the law's step, the pilot's head,
/// and the run (its vehicle motion and length, which only a law that plans
/// the whole run ahead reads).
#[derive(Debug, Clone, Copy)]
pub struct LawSetup<'a> {
    /// The machine whose legs the law keeps inside their strokes.
    pub model: &'a Model,
    /// The law's step [s].
    pub step_s: f64,
    /// The pilot's head in {P} [m].
    pub head_m: Vector3<f64>,
    /// The vehicle's motion at the head.
    pub signal: &'a Signal,
    /// The law's steps over the run: its cues are for knots `0..=steps`.
    pub steps: usize,
}

/// A law's checked settings, read from its scenario table by its
/// `config(table, step_s)` (`crate::registry`): immutable, shared by the
/// runs that use them, able to build a fresh law.
pub trait LawConfig: fmt::Debug + Send + Sync + Any {
    /// The name a scenario gives the law (`law = "…"`).
    fn law(&self) -> &'static str;
    /// A fresh law for `setup`, at rest.
    fn build(&self, setup: &LawSetup) -> Result<Box<dyn CueingLaw>, LawError>;
    /// Whether building the law plans the whole run ahead (a reference
    /// that knows the future): its time then counts as the first step's.
    fn plans_ahead(&self) -> bool {
        false
    }
    /// The settings as themselves, for a caller that knows the law.
    fn as_any(&self) -> &dyn Any;
}

impl CueingLaw for ClassicalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueingLaw for crate::optimal::OptimalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueingLaw for crate::mpc::MpcCueing {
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
