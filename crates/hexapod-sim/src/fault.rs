//! Faults a scenario injects during a run — what goes wrong on a real
//! machine: an encoder that freezes, jumps, drops out or turns noisy; a drive
//! that loses force or saturates early; commands that reach the drives late.
//! (A payload that shifts is a `[[plant.payload]]` phase.) Encoder faults act
//! on the readings before the rates and the pose are taken from them; drive
//! faults on the force after the controller's command and its limits.

use std::collections::VecDeque;

use nalgebra::Vector6;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

/// What goes wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// The reading of `leg` stays at its value when the fault starts.
    EncoderFreeze {
        /// The leg, 0-based.
        leg: usize,
    },
    /// The reading of `leg` is off by `offset_m` [m] (a lost count burst).
    EncoderJump {
        /// The leg, 0-based.
        leg: usize,
        /// Offset [m].
        offset_m: f64,
    },
    /// The encoder of `leg` loses its count: from the fault on it reads as
    /// if the joint had been at 0 when it began, counting on from there (an
    /// incremental encoder that lost its reference).
    EncoderDropout {
        /// The leg, 0-based.
        leg: usize,
    },
    /// Extra white noise on every reading [m].
    NoiseBurst {
        /// Standard deviation [m].
        noise_m: f64,
    },
    /// The drive of `leg` delivers only `fraction` of its force (0: none).
    DriveLoss {
        /// The leg, 0-based.
        leg: usize,
        /// Share of the force delivered [-].
        fraction: f64,
    },
    /// The drive of `leg` saturates at `limit_n` [N].
    DriveSaturation {
        /// The leg, 0-based.
        leg: usize,
        /// Force limit [N].
        limit_n: f64,
    },
    /// Commands reach the drives `delay_s` [s] late (a whole number of ticks).
    CommandDelay {
        /// Delay [s].
        delay_s: f64,
    },
}

/// A fault and when it acts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// What goes wrong.
    pub kind: FaultKind,
    /// From when [s].
    pub from_s: f64,
    /// Until when [s] (infinite: to the end).
    pub to_s: f64,
}

impl Fault {
    fn active(&self, t_s: f64) -> bool {
        t_s >= self.from_s && t_s < self.to_s
    }

    /// A name for summaries.
    pub fn describe(&self) -> String {
        let until = if self.to_s.is_finite() {
            format!(" until {:.3} s", self.to_s)
        } else {
            String::new()
        };
        let what = match self.kind {
            FaultKind::EncoderFreeze { leg } => format!("encoder of leg {} frozen", leg + 1),
            FaultKind::EncoderJump { leg, offset_m } => {
                format!("encoder of leg {} off by {offset_m} m", leg + 1)
            }
            FaultKind::EncoderDropout { leg } => {
                format!("encoder of leg {} lost its count (reads from 0)", leg + 1)
            }
            FaultKind::NoiseBurst { noise_m } => format!("encoder noise of {noise_m} m"),
            FaultKind::DriveLoss { leg, fraction } => {
                format!(
                    "drive of leg {} delivers {:.0} % of its force",
                    leg + 1,
                    100.0 * fraction
                )
            }
            FaultKind::DriveSaturation { leg, limit_n } => {
                format!("drive of leg {} saturates at {limit_n} N", leg + 1)
            }
            FaultKind::CommandDelay { delay_s } => format!("commands {delay_s} s late"),
        };
        format!("{what} from {:.3} s{until}", self.from_s)
    }
}

/// The faults of a run with their state: frozen readings, the delay line,
/// the noise generator.
#[derive(Debug)]
pub struct Faults {
    list: Vec<Fault>,
    frozen: [Option<f64>; 6],
    lost: [Option<f64>; 6],
    delay: VecDeque<Vector6<f64>>,
    delay_ticks: usize,
    rng: ChaCha8Rng,
}

impl Faults {
    /// The faults of a scenario, for a run at `period_s` [s]; the noise is
    /// drawn from `seed`.
    pub fn new(list: &[Fault], period_s: f64, seed: u64) -> Self {
        let delay_ticks = list
            .iter()
            .filter_map(|f| match f.kind {
                FaultKind::CommandDelay { delay_s } => Some((delay_s / period_s).round() as usize),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        Self {
            list: list.to_vec(),
            frozen: [None; 6],
            lost: [None; 6],
            delay: VecDeque::with_capacity(delay_ticks + 2),
            delay_ticks,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x6661_756c_7473),
        }
    }

    /// Whether there are any.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The encoder faults on the readings `q_m` [m] at `t_s` [s].
    pub fn readings(&mut self, t_s: f64, q_m: &mut Vector6<f64>) {
        for f in &self.list {
            let on = f.active(t_s);
            match f.kind {
                FaultKind::EncoderFreeze { leg } => {
                    if on {
                        q_m[leg] = *self.frozen[leg].get_or_insert(q_m[leg]);
                    } else {
                        self.frozen[leg] = None;
                    }
                }
                FaultKind::EncoderJump { leg, offset_m } if on => q_m[leg] += offset_m,
                FaultKind::EncoderDropout { leg } => {
                    if on {
                        q_m[leg] -= *self.lost[leg].get_or_insert(q_m[leg]);
                    } else {
                        self.lost[leg] = None;
                    }
                }
                FaultKind::NoiseBurst { noise_m } if on => {
                    for q in q_m.iter_mut() {
                        let n: f64 = self.rng.sample(StandardNormal);
                        *q += noise_m * n;
                    }
                }
                _ => {}
            }
        }
    }

    /// The command that reaches the drives at this tick: `command` itself, or
    /// the one of `delay` ticks ago (the first command until then).
    pub fn delayed(&mut self, t_s: f64, command: &Vector6<f64>) -> Vector6<f64> {
        let active = self
            .list
            .iter()
            .any(|f| matches!(f.kind, FaultKind::CommandDelay { .. }) && f.active(t_s));
        if self.delay_ticks == 0 {
            return *command;
        }
        self.delay.push_back(*command);
        while self.delay.len() > self.delay_ticks + 1 {
            self.delay.pop_front();
        }
        if active {
            self.delay[0]
        } else {
            *command
        }
    }

    /// The drive faults on the force targets `target_n` [N] at `t_s` [s].
    pub fn drives(&self, t_s: f64, target_n: &mut Vector6<f64>) {
        for f in self.list.iter().filter(|f| f.active(t_s)) {
            match f.kind {
                FaultKind::DriveLoss { leg, fraction } => target_n[leg] *= fraction,
                FaultKind::DriveSaturation { leg, limit_n } => {
                    target_n[leg] = target_n[leg].clamp(-limit_n, limit_n)
                }
                _ => {}
            }
        }
    }

    /// The faults, for summaries.
    pub fn list(&self) -> &[Fault] {
        &self.list
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fault(kind: FaultKind) -> Fault {
        Fault {
            kind,
            from_s: 1.0,
            to_s: 2.0,
        }
    }

    /// Each fault acts on its leg, inside its window only.
    #[test]
    fn faults_act_where_and_when_they_say() {
        let mut f = Faults::new(
            &[
                fault(FaultKind::EncoderFreeze { leg: 0 }),
                fault(FaultKind::EncoderJump {
                    leg: 1,
                    offset_m: 0.01,
                }),
                fault(FaultKind::EncoderDropout { leg: 2 }),
                fault(FaultKind::DriveLoss {
                    leg: 3,
                    fraction: 0.25,
                }),
                fault(FaultKind::DriveSaturation {
                    leg: 4,
                    limit_n: 100.0,
                }),
            ],
            1e-3,
            1,
        );
        let mut q = Vector6::repeat(1.2);
        f.readings(0.5, &mut q);
        assert_eq!(q, Vector6::repeat(1.2));
        let mut q = Vector6::repeat(1.3);
        f.readings(1.0, &mut q);
        assert_eq!((q[0], q[1], q[2], q[3]), (1.3, 1.31, 0.0, 1.3));
        let mut q = Vector6::repeat(1.4);
        f.readings(1.5, &mut q);
        assert_eq!(q[0], 1.3, "frozen at its value when the fault began");
        assert!((q[2] - 0.1).abs() < 1e-12, "counts on from 0: {}", q[2]);
        let mut q = Vector6::repeat(1.5);
        f.readings(2.0, &mut q);
        assert_eq!(q, Vector6::repeat(1.5));
        let mut force = Vector6::repeat(400.0);
        f.drives(1.5, &mut force);
        assert_eq!((force[3], force[4], force[5]), (100.0, 100.0, 400.0));
    }

    /// A 3 ms delay at 1 kHz: the drives get the command of three ticks ago.
    #[test]
    fn delayed_commands_arrive_late() {
        let mut f = Faults::new(
            &[Fault {
                kind: FaultKind::CommandDelay { delay_s: 0.003 },
                from_s: 0.0,
                to_s: f64::INFINITY,
            }],
            1e-3,
            1,
        );
        let got: Vec<f64> = (0..6)
            .map(|k| f.delayed(k as f64 * 1e-3, &Vector6::repeat(k as f64))[0])
            .collect();
        assert_eq!(got, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0]);
    }
}
