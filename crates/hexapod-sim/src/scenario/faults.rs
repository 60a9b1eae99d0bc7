//! `[[faults]]` and `[supervisor]`: what goes wrong during the run and what
//! stands between the controller and the drives.

use super::error::Ck;
use super::file::ScenarioFile;
use super::ScenarioError;
use crate::fault::{Fault, FaultKind};
use crate::supervisor::{Reaction, SupervisorSpec};

/// `[[faults]]`: each kind with its own keys, legs 1-based in the file.
pub(super) fn faults(
    ck: &Ck,
    file: &ScenarioFile,
    duration_s: f64,
) -> Result<Vec<Fault>, ScenarioError> {
    let mut out = Vec::new();
    for (k, f) in file.faults.iter().enumerate() {
        let key = format!("faults[{k}]");
        let from_s = ck.non_negative(&format!("{key}.at_s"), f.at_s)?;
        if from_s >= duration_s {
            return Err(ck.invalid(
                &format!("{key}.at_s"),
                from_s,
                &format!("a time inside the run (duration_s = {duration_s} s)"),
            ));
        }
        let to_s = match f.duration_s {
            Some(d) => from_s + ck.positive(&format!("{key}.duration_s"), d)?,
            None => f64::INFINITY,
        };
        let leg = || -> Result<usize, ScenarioError> {
            match f.leg {
                Some(l @ 1..=6) => Ok(l as usize - 1),
                Some(l) => Err(ck.invalid(&format!("{key}.leg"), l, "a leg from 1 to 6")),
                None => Err(ck.invalid(
                    &format!("{key}.leg"),
                    "missing",
                    "the leg (1 to 6) that fails",
                )),
            }
        };
        let need = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
            v.ok_or_else(|| {
                ck.invalid(
                    &format!("{key}.{name}"),
                    "missing",
                    &format!("a value: a \"{}\" fault needs it", f.kind),
                )
            })
        };
        let given: [(&str, bool); 6] = [
            ("leg", f.leg.is_some()),
            ("offset_m", f.offset_m.is_some()),
            ("noise_m", f.noise_m.is_some()),
            ("fraction", f.fraction.is_some()),
            ("limit_n", f.limit_n.is_some()),
            ("delay_s", f.delay_s.is_some()),
        ];
        let (kind, uses): (FaultKind, &[&str]) = match f.kind.as_str() {
            "encoder-freeze" => (FaultKind::EncoderFreeze { leg: leg()? }, &["leg"]),
            "encoder-jump" => (
                FaultKind::EncoderJump {
                    leg: leg()?,
                    offset_m: ck.finite(&format!("{key}.offset_m"), need("offset_m", f.offset_m)?)?,
                },
                &["leg", "offset_m"],
            ),
            "encoder-dropout" => (FaultKind::EncoderDropout { leg: leg()? }, &["leg"]),
            "noise-burst" => (
                FaultKind::NoiseBurst {
                    noise_m: ck.positive(&format!("{key}.noise_m"), need("noise_m", f.noise_m)?)?,
                },
                &["noise_m"],
            ),
            "drive-loss" => {
                let fraction = ck.non_negative(&format!("{key}.fraction"), f.fraction.unwrap_or(0.0))?;
                if fraction >= 1.0 {
                    return Err(ck.invalid(&format!("{key}.fraction"), fraction, "a share from 0 to below 1"));
                }
                (FaultKind::DriveLoss { leg: leg()?, fraction }, &["leg", "fraction"])
            }
            "drive-saturation" => (
                FaultKind::DriveSaturation {
                    leg: leg()?,
                    limit_n: ck.non_negative(&format!("{key}.limit_n"), need("limit_n", f.limit_n)?)?,
                },
                &["leg", "limit_n"],
            ),
            "command-delay" => {
                let delay_s = ck.positive(&format!("{key}.delay_s"), need("delay_s", f.delay_s)?)?;
                if delay_s > duration_s {
                    return Err(ck.invalid(
                        &format!("{key}.delay_s"),
                        delay_s,
                        &format!("a delay no longer than the run (duration_s = {duration_s} s)"),
                    ));
                }
                (FaultKind::CommandDelay { delay_s }, &["delay_s"])
            }
            other => {
                return Err(ck.invalid(
                    &format!("{key}.kind"),
                    format!("\"{other}\""),
                    "\"encoder-freeze\", \"encoder-jump\", \"encoder-dropout\", \"noise-burst\", \"drive-loss\", \"drive-saturation\" or \"command-delay\"",
                ))
            }
        };
        if let Some((name, _)) = given.iter().find(|(n, g)| *g && !uses.contains(n)) {
            return Err(ck.invalid(
                &format!("{key}.{name}"),
                "given",
                &format!("only with the faults that use it, not with \"{}\"", f.kind),
            ));
        }
        out.push(Fault { kind, from_s, to_s });
    }
    Ok(out)
}

/// `[supervisor]`.
pub(super) fn supervisor(
    ck: &Ck,
    file: &ScenarioFile,
) -> Result<Option<SupervisorSpec>, ScenarioError> {
    let Some(s) = &file.supervisor else {
        return Ok(None);
    };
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
    Ok(Some(SupervisorSpec {
        soft_margin_m: ck
            .non_negative("supervisor.soft_margin_m", s.soft_margin_m.unwrap_or(0.02))?,
        braking_m_s2: ck.positive("supervisor.braking_m_s2", s.braking_m_s2.unwrap_or(5.0))?,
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
        watchdog: s.watchdog.unwrap_or(true),
        reaction,
        stiffness_n_m: loop_key("stiffness_n_m", s.stiffness_n_m)?,
        damping_n_s_m: loop_key("damping_n_s_m", s.damping_n_s_m)?,
        home_time_s: ck.positive("supervisor.home_time_s", s.home_time_s.unwrap_or(3.0))?,
    }))
}
