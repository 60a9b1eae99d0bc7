//! A supervisor between the controller and the drives, as a motion-platform
//! controller has one: it watches the readings and, when one goes wrong,
//! takes the drives from the controller and brings the platform to a safe
//! state — rather than letting a fault end at a stroke end.
//!
//! It trips on: a reading that is not finite or that jumps further than the
//! joint can move in a tick; a joint faster than `max_joint_speed_m_s`; a
//! joint that could not stop inside its soft limits (the range less
//! `soft_margin_m`) braking at `braking_m_s2` (`q + q̇|q̇|/(2a)` past a soft
//! limit); a following error (reading against reference) past
//! `max_following_error_m`; forward kinematics of the readings failing (the
//! watchdog). While
//! armed it only limits the rate of the commands (`max_force_rate_n_s`).
//! Tripped, it reacts:
//!
//! - **hold**: joint PD on the positions at the trip, plus the forces that
//!   hold the platform against gravity at its last good pose;
//! - **home**: the same along a quintic ramp from there to the home pose's
//!   joint positions over `home_time_s`;
//! - **cut**: no force at all (what cutting the drives without brakes does).
//!
//! A reading that jumped (an incremental encoder that lost its count and
//! counts on) is re-referenced by the jump and used on; a leg whose reading
//! cannot be trusted otherwise (not finite, too fast) gets only its gravity
//! force, since it cannot close a loop.

use hexapod_control::Measurement;
use hexapod_core::dynamics;
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Data, Model, Pose};
use nalgebra::Vector6;

/// Ticks a reading must stay exactly the same, with a following error past
/// the limit, to be taken for a frozen encoder.
const FROZEN_TICKS: usize = 5;

/// What the supervisor does once tripped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reaction {
    /// Hold the joints where they were.
    Hold,
    /// Ramp the joints to home.
    Home,
    /// Cut the drives.
    Cut,
}

/// The settings of `[supervisor]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupervisorSpec {
    /// Soft limits: the joint range shrunk by this at both ends [m].
    pub soft_margin_m: f64,
    /// The deceleration a joint can brake with [m/s²].
    pub braking_m_s2: f64,
    /// Fastest joint allowed [m/s]; `None` for no limit.
    pub max_joint_speed_m_s: Option<f64>,
    /// Fastest change of a command allowed [N/s]; `None` for no limit.
    pub max_force_rate_n_s: Option<f64>,
    /// Largest difference allowed between a reading and the reference's
    /// joint position (the following error) [m]; `None` for no limit.
    pub max_following_error_m: Option<f64>,
    /// Trip when forward kinematics of the readings fails.
    pub watchdog: bool,
    /// What to do once tripped.
    pub reaction: Reaction,
    /// Stiffness of hold and home [N/m].
    pub stiffness_n_m: f64,
    /// Damping of hold and home [N·s/m].
    pub damping_n_s_m: f64,
    /// Time of the ramp home [s].
    pub home_time_s: f64,
}

/// Why and when the supervisor tripped.
#[derive(Debug, Clone, PartialEq)]
pub struct Trip {
    /// When [s].
    pub time_s: f64,
    /// Why, in words.
    pub reason: String,
    /// The leg whose reading caused it, if one did.
    pub leg: Option<usize>,
}

/// The supervisor and its state.
#[derive(Debug, Clone)]
pub struct Supervisor {
    spec: SupervisorSpec,
    model: Model,
    data: Data,
    home_q_m: Vector6<f64>,
    soft: [[f64; 2]; 6],
    /// The last good (re-referenced) readings before a trip [m].
    last_good_q_m: Option<Vector6<f64>>,
    /// Last tick's re-referenced readings [m], to see a jump in.
    last_q_m: Option<Vector6<f64>>,
    /// Ticks each raw reading has stayed exactly the same.
    unchanged_ticks: [usize; 6],
    last_raw_q_m: Vector6<f64>,
    last_good_pose: Pose,
    last_command: Option<Vector6<f64>>,
    trip: Option<Trip>,
    trip_q_m: Vector6<f64>,
    /// The forces that hold the platform at its last good pose [N].
    gravity_n: Vector6<f64>,
    distrusted: [bool; 6],
    /// Added to each reading: the jump of a re-referenced encoder [m].
    offset_m: Vector6<f64>,
    /// The last re-referenced readings, to take the rates of the
    /// re-referenced legs from (the sensors' rates carry the jump).
    previous_q_m: Option<Vector6<f64>>,
    last_good_rates_m_s: Vector6<f64>,
}

impl Supervisor {
    /// A supervisor for `model` (its ranges, its home, its statics).
    pub fn new(spec: SupervisorSpec, model: &Model) -> Self {
        let mut data = model.make_data();
        let home_q_m = inverse_position(model, &mut data, model.home())
            .copied()
            .unwrap_or_else(|_| Vector6::zeros());
        let soft = std::array::from_fn(|i| {
            let r = model.legs()[i].range;
            [r.min_m + spec.soft_margin_m, r.max_m - spec.soft_margin_m]
        });
        Self {
            spec,
            model: model.clone(),
            data,
            home_q_m,
            soft,
            last_good_q_m: None,
            last_q_m: None,
            unchanged_ticks: [0; 6],
            last_raw_q_m: Vector6::repeat(f64::NAN),
            last_good_pose: *model.home(),
            last_command: None,
            trip: None,
            trip_q_m: Vector6::zeros(),
            gravity_n: Vector6::zeros(),
            distrusted: [false; 6],
            offset_m: Vector6::zeros(),
            previous_q_m: None,
            last_good_rates_m_s: Vector6::zeros(),
        }
    }

    /// Why and when it tripped, if it did.
    pub fn trip(&self) -> Option<&Trip> {
        self.trip.as_ref()
    }

    /// Look at this tick's readings (`measured`, `None` where forward
    /// kinematics of them failed) and trip if one is wrong. A reading that
    /// jumps further than a joint moves in a tick is re-referenced by the
    /// jump, before and after a trip (an encoder that lost its count, or
    /// found it again).
    pub fn watch(
        &mut self,
        t_s: f64,
        period_s: f64,
        q_m: &Vector6<f64>,
        rates_m_s: &Vector6<f64>,
        measured: Option<&Measurement>,
    ) {
        for i in 0..6 {
            if q_m[i] == self.last_raw_q_m[i] {
                self.unchanged_ticks[i] += 1;
            } else {
                self.unchanged_ticks[i] = 0;
            }
        }
        self.last_raw_q_m = *q_m;
        let fastest = self.spec.max_joint_speed_m_s;
        let mut jumped = None;
        if let (Some(vmax), Some(last)) = (fastest, self.last_q_m) {
            for i in 0..6 {
                let step = q_m[i] + self.offset_m[i] - last[i];
                if step.is_finite() && step.abs() > 2.0 * vmax * period_s {
                    self.offset_m[i] -= step;
                    jumped.get_or_insert((i, step));
                }
            }
        }
        let q_m = q_m + self.offset_m;
        if q_m.iter().all(|q| q.is_finite()) {
            self.last_q_m = Some(q_m);
        }
        if self.trip.is_some() {
            return;
        }
        let mut reason: Option<(String, Option<usize>)> = jumped.map(|(i, step)| {
            (
                format!(
                    "the reading of leg {} jumped {step:.4} m in one tick (re-referenced)",
                    i + 1
                ),
                None,
            )
        });
        for i in 0..6 {
            if reason.is_some() {
                break;
            }
            let (q, v) = (q_m[i], rates_m_s[i]);
            if !q.is_finite() || !v.is_finite() {
                reason = Some((
                    format!("the reading of leg {} is not a number", i + 1),
                    Some(i),
                ));
                break;
            }
            if let Some(vmax) = fastest {
                if v.abs() > vmax {
                    reason = Some((
                        format!("leg {} moves at {v:.3} m/s, past {vmax} m/s", i + 1),
                        Some(i),
                    ));
                    break;
                }
            }
            let stop = q + v * v.abs() / (2.0 * self.spec.braking_m_s2);
            let [lo, hi] = self.soft[i];
            if stop < lo || stop > hi {
                reason = Some((
                    format!(
                        "leg {} would stop at {stop:.4} m braking at {} m/s², past its soft limits [{lo:.4}, {hi:.4}] m",
                        i + 1,
                        self.spec.braking_m_s2
                    ),
                    None,
                ));
            }
        }
        if reason.is_none() && self.spec.watchdog && measured.is_none() {
            reason = Some((
                "forward kinematics of the readings failed".to_string(),
                None,
            ));
        }
        match reason {
            Some((reason, leg)) => self.trip_now(t_s, &q_m, reason, leg),
            None => {
                self.last_good_q_m = Some(q_m);
                self.last_good_rates_m_s = *rates_m_s;
                if let Some(m) = measured {
                    self.last_good_pose = m.pose;
                }
            }
        }
    }

    fn trip_now(&mut self, t_s: f64, q_m: &Vector6<f64>, reason: String, leg: Option<usize>) {
        self.trip_q_m = self.last_good_q_m.unwrap_or(*q_m);
        self.gravity_n = dynamics::static_forces(&self.model, &mut self.data, &self.last_good_pose)
            .copied()
            .unwrap_or_else(|_| Vector6::zeros());
        if let Some(i) = leg {
            self.distrusted[i] = true;
        }
        self.trip = Some(Trip {
            time_s: t_s,
            reason,
            leg,
        });
    }

    /// Compare the readings `q_m` with the reference's joint positions
    /// `reference_q_m` [m] and trip on a following error past the limit —
    /// what a drive that lost its force shows first.
    pub fn follow(&mut self, t_s: f64, q_m: &Vector6<f64>, reference_q_m: &Vector6<f64>) {
        let Some(limit) = self.spec.max_following_error_m else {
            return;
        };
        if self.trip.is_some() {
            return;
        }
        let q_m = q_m + self.offset_m;
        if let Some(i) = (0..6).find(|&i| (q_m[i] - reference_q_m[i]).abs() > limit) {
            let error = q_m[i] - reference_q_m[i];
            let reason = format!(
                "leg {} is {error:.4} m from its reference, past {limit} m",
                i + 1
            );
            // a reading that has not moved while the error grew is a frozen
            // encoder, not a stuck joint: its leg cannot close a loop
            if self.unchanged_ticks[i] >= FROZEN_TICKS {
                let frozen = format!(
                    "{reason}; its reading has not changed for {} ticks (frozen)",
                    self.unchanged_ticks[i]
                );
                self.trip_now(t_s, &q_m, frozen, Some(i));
            } else {
                self.trip_now(t_s, &q_m, reason, None);
            }
        }
    }

    /// The forces to send: the controller's (rate-limited) while armed, the
    /// reaction's once tripped.
    pub fn command(
        &mut self,
        t_s: f64,
        period_s: f64,
        q_m: &Vector6<f64>,
        rates_m_s: &Vector6<f64>,
        controller_n: &Vector6<f64>,
    ) -> Vector6<f64> {
        let out = match &self.trip {
            None => *controller_n,
            Some(trip) => {
                let gravity = self.gravity_n;
                let target = match self.spec.reaction {
                    Reaction::Cut => return self.remember(Vector6::zeros()),
                    Reaction::Hold => self.trip_q_m,
                    Reaction::Home => {
                        let tau = ((t_s - trip.time_s) / self.spec.home_time_s).clamp(0.0, 1.0);
                        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
                        self.trip_q_m + (self.home_q_m - self.trip_q_m) * s
                    }
                };
                let q_m = q_m + self.offset_m;
                // a re-referenced leg's rate from its re-referenced readings
                let rates = Vector6::from_fn(|i, _| match self.previous_q_m {
                    _ if self.offset_m[i] == 0.0 => rates_m_s[i],
                    Some(previous) => (q_m[i] - previous[i]) / period_s,
                    None => self.last_good_rates_m_s[i],
                });
                self.previous_q_m = Some(q_m);
                Vector6::from_fn(|i, _| {
                    if self.distrusted[i] || !q_m[i].is_finite() || !rates[i].is_finite() {
                        gravity[i]
                    } else {
                        gravity[i] + self.spec.stiffness_n_m * (target[i] - q_m[i])
                            - self.spec.damping_n_s_m * rates[i]
                    }
                })
            }
        };
        // limit how fast any command changes, the reaction's too
        let limited = match (self.spec.max_force_rate_n_s, self.last_command) {
            (Some(rate), Some(last)) => {
                let step = rate * period_s;
                Vector6::from_fn(|i, _| out[i].clamp(last[i] - step, last[i] + step))
            }
            _ => out,
        };
        self.remember(limited)
    }

    fn remember(&mut self, command: Vector6<f64>) -> Vector6<f64> {
        self.last_command = Some(command);
        command
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Model {
        Model::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/flight-sim-6-3.toml"
        ))
        .unwrap()
    }

    fn spec() -> SupervisorSpec {
        SupervisorSpec {
            soft_margin_m: 0.05,
            braking_m_s2: 10.0,
            max_joint_speed_m_s: Some(2.0),
            max_following_error_m: None,
            max_force_rate_n_s: Some(1.0e5),
            watchdog: true,
            reaction: Reaction::Hold,
            stiffness_n_m: 1.0e5,
            damping_n_s_m: 2.0e3,
            home_time_s: 1.0,
        }
    }

    /// It trips when `q + q̇|q̇|/(2a)` passes a soft limit, not before: at
    /// 1 m/s towards the upper limit `1.6 − 0.05` m, braking at 10 m/s²
    /// needs 0.05 m.
    #[test]
    fn braking_prediction_trips_at_the_braking_distance() {
        let m = model();
        let v = Vector6::from_element(0.0) + Vector6::x() * 1.0;
        let mut q = Vector6::repeat(1.26);
        q[0] = 1.55 - 0.05 - 1e-4;
        let mut s = Supervisor::new(spec(), &m);
        s.watch(0.0, 1e-3, &q, &v, None);
        assert!(s.trip().is_some(), "no pose: the watchdog trips");
        let mut s = Supervisor::new(
            SupervisorSpec {
                watchdog: false,
                ..spec()
            },
            &m,
        );
        s.watch(0.0, 1e-3, &q, &v, None);
        assert!(s.trip().is_none(), "{:?}", s.trip());
        q[0] += 2e-4;
        s.watch(1e-3, 1e-3, &q, &v, None);
        let trip = s.trip().expect("past the braking distance");
        assert!(
            trip.reason.contains("would stop") && trip.reason.contains("leg 1"),
            "{}",
            trip.reason
        );
    }

    /// A reading that jumps is re-referenced: the hold acts on the reading
    /// as if it had counted on, and the command changes no faster than the
    /// force-rate limit.
    #[test]
    fn jumps_are_re_referenced_and_commands_rate_limited() {
        let m = model();
        let mut s = Supervisor::new(
            SupervisorSpec {
                watchdog: false,
                ..spec()
            },
            &m,
        );
        let q = Vector6::repeat(1.26);
        let v = Vector6::zeros();
        s.watch(0.0, 1e-3, &q, &v, None);
        let before = s.command(0.0, 1e-3, &q, &v, &Vector6::repeat(300.0));
        let mut jumped = q;
        jumped[2] -= 1.26;
        s.watch(1e-3, 1e-3, &jumped, &v, None);
        let trip = s.trip().expect("the jump trips");
        assert!(
            trip.reason.contains("leg 3") && trip.reason.contains("jumped"),
            "{}",
            trip.reason
        );
        // two ticks on, leg 3 moved 1 µm up: the hold pulls it back by k·1 µm
        // on top of the gravity force, as on every other leg at rest
        let mut later = jumped;
        later[2] += 1e-6;
        s.watch(2e-3, 1e-3, &later, &v, None);
        let mut c = s.command(2e-3, 1e-3, &later, &v, &Vector6::zeros());
        for k in 3..400 {
            c = s.command(k as f64 * 1e-3, 1e-3, &later, &v, &Vector6::zeros());
        }
        let mut data = m.make_data();
        let gravity = *dynamics::static_forces(&m, &mut data, m.home()).unwrap();
        assert!(
            (c[2] - (gravity[2] - 0.1)).abs() < 1e-6,
            "{} vs {}",
            c[2],
            gravity[2] - 0.1
        );
        assert!((c[0] - gravity[0]).abs() < 1e-6);
        // the first command after the trip moved at most 100 N from 300 N
        let mut s2 = Supervisor::new(
            SupervisorSpec {
                watchdog: false,
                ..spec()
            },
            &m,
        );
        s2.watch(0.0, 1e-3, &q, &v, None);
        s2.command(0.0, 1e-3, &q, &v, &before);
        s2.watch(1e-3, 1e-3, &jumped, &v, None);
        let first = s2.command(1e-3, 1e-3, &jumped, &v, &Vector6::zeros());
        assert!((first - before).amax() <= 100.0 + 1e-9);
    }
}
