//! The scenario's plant as a machine: the true model (whose payload may
//! change during the run), friction, drives with their limits and lag,
//! external wrenches, the sensors and the injected faults — everything the
//! controller cannot see, stepped by RK4 substeps over each tick.

use hexapod_control::Reference;
use hexapod_core::dynamics::{self, DynamicsError, FrictionMode};
use hexapod_core::kinematics::first_out_of_range;
use hexapod_core::TaskVector;
use nalgebra::Vector6;

use super::{Machine, MachineView, Sensed};
use crate::fault::Faults;
use crate::integrator::rk4_step;
use crate::plant::{Plant, PlantState};
use crate::scenario::Scenario;
use crate::sensor::Sensors;
use crate::stop::StopReason;

/// The simulated plant with its sensors and drives.
pub struct SimulatedMachine {
    plant: Plant,
    sensors: Sensors,
    /// The drive faults and the command delay (the encoder faults live in
    /// the sensors).
    faults: Faults,
    state: PlantState,
    /// True `q` and `q̇` of `state` [m, m/s], kept from the range check.
    q: Vector6<f64>,
    qd: Vector6<f64>,
    /// What reaches the drives this tick, after the delay, the limits and
    /// the drive faults [N].
    target_n: Vector6<f64>,
    period_s: f64,
    substeps: usize,
}

fn finite_state(s: &PlantState) -> bool {
    s.pose.position_m.iter().all(|x| x.is_finite())
        && s.pose.rotation.coords.iter().all(|x| x.is_finite())
        && s.twist.iter().all(|x| x.is_finite())
        && s.drive_n.iter().all(|x| x.is_finite())
}

impl SimulatedMachine {
    /// The scenario's plant at `start` (the reference at the run's start,
    /// plus the scenario's offset), at rest or moving with the reference as
    /// the scenario says, its drives holding it. Scenario validation checked
    /// that this start is reachable.
    pub fn new(scenario: &Scenario, start: &Reference) -> Self {
        let model = &scenario.model;
        let mut plant = scenario.plant();
        let (twist, accel) = if scenario.initial_at_rest {
            (TaskVector::zeros(), TaskVector::zeros())
        } else {
            (start.twist, start.accel)
        };
        let drive_n = {
            let true_model = plant.model();
            let mut d = true_model.make_data();
            *dynamics::inverse(
                true_model,
                &mut d,
                &start.pose,
                &twist,
                &accel,
                &TaskVector::zeros(),
                FrictionMode::Excluded,
            )
            .expect("validated scenarios start at a state with forces")
        };
        let state = PlantState {
            pose: start.pose,
            twist,
            drive_n,
        };
        let (q, qd) = plant
            .joints(&state)
            .expect("validated scenarios start where every leg reaches");
        let period_s = scenario.period_s();
        Self {
            sensors: Sensors::with_faults(
                scenario.sensors,
                model,
                scenario.seed,
                Faults::new(&scenario.faults, period_s, scenario.seed),
            ),
            faults: Faults::new(&scenario.faults, period_s, scenario.seed),
            plant,
            state,
            q,
            qd,
            target_n: drive_n,
            period_s,
            substeps: scenario.substeps,
        }
    }

    /// The plant (its true model and its kinematics at the present state).
    pub fn plant(&self) -> &Plant {
        &self.plant
    }
}

impl Machine for SimulatedMachine {
    /// Moves the plant to the payload phase of `t_s` first (with fresh
    /// kinematics on a change), then reads the sensors of the true state.
    fn measure(&mut self, t_s: f64) -> Result<Sensed, StopReason> {
        if self.plant.advance_to(t_s) {
            (self.q, self.qd) = self
                .plant
                .joints(&self.state)
                .map_err(|error| StopReason::LegUnreachable { error, time_s: t_s })?;
        }
        let s = &self.state;
        let measurement =
            self.sensors
                .measure_at(t_s, &s.pose, &s.twist, &self.q, &self.qd, self.period_s);
        Ok(Sensed {
            readings: *self.sensors.readings(),
            measurement,
            last_pose: *self.sensors.last_pose(),
        })
    }

    /// What reaches the drives: late if commands are delayed, clamped to
    /// the drives' limits, cut by a failing drive.
    fn drive(&mut self, t_s: f64, command_n: &Vector6<f64>) -> bool {
        let arriving = self.faults.delayed(t_s, command_n);
        let (mut target, clamped) = self.plant.actuator.saturate(&arriving);
        self.faults.drives(t_s, &mut target);
        self.target_n = target;
        clamped
    }

    /// The plant's RK4 substeps with the target held (after each: a finite
    /// state, every leg reaching, every joint in its range).
    fn advance(&mut self, t_s: f64) -> Result<(), StopReason> {
        let h = self.period_s / self.substeps as f64;
        let lag = self.plant.actuator.lag_s > 0.0;
        let target = self.target_n;
        for s in 0..self.substeps {
            let ts = t_s + s as f64 * h;
            self.state =
                rk4_step(&mut self.plant, &self.state, ts, h, &target).map_err(|e| match e {
                    DynamicsError::Kinematics(error) => {
                        StopReason::LegUnreachable { error, time_s: ts }
                    }
                    error => StopReason::PlantFailed { error, time_s: ts },
                })?;
            if !lag {
                self.state.drive_n = target;
            }
            let time_s = ts + h;
            if !finite_state(&self.state) {
                return Err(StopReason::NonFinite {
                    quantity: "plant state",
                    time_s,
                });
            }
            (self.q, self.qd) = self
                .plant
                .joints(&self.state)
                .map_err(|error| StopReason::LegUnreachable { error, time_s })?;
            if let Some((leg, q_m)) = first_out_of_range(self.plant.model(), &self.q) {
                let range = self.plant.model().legs()[leg].range;
                return Err(StopReason::JointOutOfRange {
                    leg,
                    q_m,
                    range_m: [range.min_m, range.max_m],
                    time_s,
                });
            }
        }
        Ok(())
    }

    /// The true state; the delivered forces are the lagging drives' own
    /// with a lag, else this tick's target.
    fn view(&self) -> MachineView<'_> {
        MachineView {
            pose: &self.state.pose,
            q_m: &self.q,
            applied_n: if self.plant.actuator.lag_s > 0.0 {
                &self.state.drive_n
            } else {
                &self.target_n
            },
            // the plant's kinematics are those of `state` (from `joints` before)
            jacobian: self.plant.jacobian(),
        }
    }

    fn state(&self) -> PlantState {
        self.state
    }
}
