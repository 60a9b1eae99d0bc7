//! `[supervisor]`: what stands between the controller and the drives.

use serde::Deserialize;

use hexapod_core::Model;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;
use crate::supervisor::{Reaction, SupervisorSpec};

/// `[supervisor]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupervisorFile {
    /// Soft limits inside the range [m]; default 0.02.
    #[serde(default = "default_soft_margin_m")]
    pub soft_margin_m: f64,
    /// Braking deceleration [m/s²]; default 5.
    #[serde(default = "default_braking_m_s2")]
    pub braking_m_s2: f64,
    /// Fastest joint [m/s]; none: no limit.
    pub max_joint_speed_m_s: Option<f64>,
    /// Fastest command change [N/s]; none: no limit.
    pub max_force_rate_n_s: Option<f64>,
    /// Largest following error [m]; none: no limit.
    pub max_following_error_m: Option<f64>,
    /// Trip when forward kinematics fails; default true.
    #[serde(default = "yes")]
    pub watchdog: bool,
    /// `"hold"`, `"home"` or `"cut"`.
    pub reaction: String,
    /// Stiffness of hold and home [N/m]; needed by both, refused with cut.
    pub stiffness_n_m: Option<f64>,
    /// Damping of hold and home [N·s/m]; needed by both, refused with cut.
    pub damping_n_s_m: Option<f64>,
    /// Time of the ramp home [s]; default 3.
    #[serde(default = "default_home_time_s")]
    pub home_time_s: f64,
}

/// 2 cm: hexapod's choice (no paper gives soft limits); a joint braking
/// at the default 5 m/s² stops within it from 0.44 m/s (v²/2a).
fn default_soft_margin_m() -> f64 {
    0.02
}

/// 5 m/s², about half a g: hexapod's choice, a deceleration to assume of
/// a joint unless the machine's is known.
fn default_braking_m_s2() -> f64 {
    5.0
}

fn yes() -> bool {
    true
}

/// 3 s: hexapod's choice, a slow ramp home (a quintic's peak speed is
/// 1.875 × distance / time).
fn default_home_time_s() -> f64 {
    3.0
}

impl SupervisorFile {
    /// The supervisor's settings.
    /// The supervisor's settings, checked against the `model` it guards:
    /// its soft limits must leave every joint a range to move in.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        model: &Model,
    ) -> Result<SupervisorSpec, ScenarioError> {
        let (leg, range) = model.shortest_stroke();
        let half_stroke_m = 0.5 * range.stroke_m();
        let soft_margin_m = ck.non_negative("supervisor.soft_margin_m", self.soft_margin_m)?;
        if soft_margin_m >= half_stroke_m {
            return Err(ck.invalid(
                "supervisor.soft_margin_m",
                soft_margin_m,
                &format!(
                    "a margin below half the shortest stroke, leg {}'s [{}, {}] m: below {half_stroke_m} m (soft limits past the middle leave no range)",
                    leg + 1,
                    range.min_m,
                    range.max_m
                ),
            ));
        }
        let s = self;
        let reaction = match s.reaction.as_str() {
            "hold" => Reaction::Hold,
            "home" => Reaction::Home,
            "cut" => Reaction::Cut,
            other => {
                return Err(ck.invalid(
                    "supervisor.reaction",
                    format!("\"{other}\""),
                    "\"hold\", \"home\" or \"cut\"",
                ))
            }
        };
        let loop_key = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
            match (reaction, v) {
                (Reaction::Cut, None) => Ok(0.0),
                (Reaction::Cut, Some(_)) => Err(ck.invalid(
                    &format!("supervisor.{name}"),
                    "given",
                    "only with reaction = \"hold\" or \"home\"",
                )),
                (_, Some(x)) => ck.positive(&format!("supervisor.{name}"), x),
                (_, None) => Err(ck.invalid(
                    &format!("supervisor.{name}"),
                    "missing",
                    "a value: holding or going home closes a loop on the joints",
                )),
            }
        };
        Ok(SupervisorSpec {
            soft_margin_m,
            braking_m_s2: ck.positive("supervisor.braking_m_s2", s.braking_m_s2)?,
            max_joint_speed_m_s: s
                .max_joint_speed_m_s
                .map(|v| ck.positive("supervisor.max_joint_speed_m_s", v))
                .transpose()?,
            max_force_rate_n_s: s
                .max_force_rate_n_s
                .map(|v| ck.positive("supervisor.max_force_rate_n_s", v))
                .transpose()?,
            max_following_error_m: s
                .max_following_error_m
                .map(|v| ck.positive("supervisor.max_following_error_m", v))
                .transpose()?,
            watchdog: s.watchdog,
            reaction,
            stiffness_n_m: loop_key("stiffness_n_m", s.stiffness_n_m)?,
            damping_n_s_m: loop_key("damping_n_s_m", s.damping_n_s_m)?,
            home_time_s: ck.positive("supervisor.home_time_s", s.home_time_s)?,
        })
    }
}
