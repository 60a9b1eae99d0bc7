//! `[[faults]]`: what goes wrong during the run, each kind with its own keys.

use nalgebra::Vector6;
use serde::Deserialize;

use crate::fault::{Fault, FaultKind};
use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;

/// `[[faults]]`: the keys a kind does not use are refused with it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultFile {
    /// `"encoder-freeze"`, `"encoder-jump"`, `"encoder-dropout"`,
    /// `"noise-burst"`, `"drive-loss"`, `"drive-saturation"`, `"command-delay"`.
    pub kind: String,
    /// The leg, 1-based (encoder and drive faults).
    pub leg: Option<i64>,
    /// From when [s].
    pub at_s: f64,
    /// For how long [s]; none: to the end.
    pub duration_s: Option<f64>,
    /// `"encoder-jump"`: the offset [m].
    pub offset_m: Option<f64>,
    /// `"noise-burst"`: the standard deviation [m].
    pub noise_m: Option<f64>,
    /// `"drive-loss"`: the share of the force delivered [-]; none: 0 (the
    /// drive gives nothing).
    pub fraction: Option<f64>,
    /// `"drive-saturation"`: the force limit [N].
    pub limit_n: Option<f64>,
    /// `"command-delay"`: the delay [s].
    pub delay_s: Option<f64>,
}

/// `[[faults]]`: each kind with its own keys, legs 1-based in the file.
pub(in crate::scenario) fn faults(
    ck: &Ck,
    faults: &[FaultFile],
    duration_s: f64,
    drive_limit_n: &Vector6<f64>,
) -> Result<Vec<Fault>, ScenarioError> {
    let mut out = Vec::new();
    for (k, f) in faults.iter().enumerate() {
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
            "drive-saturation" => {
                let leg = leg()?;
                let limit_n = ck.non_negative(&format!("{key}.limit_n"), need("limit_n", f.limit_n)?)?;
                // beyond the drive's own limit the fault would change nothing
                let peak_n = drive_limit_n[leg];
                if limit_n >= peak_n {
                    return Err(ck.invalid(
                        &format!("{key}.limit_n"),
                        limit_n,
                        &format!("a limit below leg {}'s drive peak, {peak_n:.1} N (the drive saturates there anyway; `plant.actuator.force_limit = false` lifts it)", leg + 1),
                    ));
                }
                (FaultKind::DriveSaturation { leg, limit_n }, &["leg", "limit_n"])
            }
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
