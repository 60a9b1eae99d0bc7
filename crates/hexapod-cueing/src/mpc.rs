//! Model-predictive cueing: at every step of the law, the platform's six
//! accelerations over a horizon of ≥ 2 s (held over blocks that lengthen
//! along it) that make the pilot's perception — the otoliths' states are
//! unknowns of the programme; the canals, whose time constants are long
//! against the horizon, pass rates at their high-frequency gain — follow
//! the vehicle's, inside the legs' strokes and speeds, with tilt at most
//! its rate limit.
//!
//! The programme is linear time-varying: the specific force `Rᵀ(a − g)` and
//! the legs' lengths are linearised along the trajectory the last solution
//! planned (shifted by one step), the legs' lengths by finite differences of
//! the inverse kinematics, so that the same code holds for any leg (leg
//! lengths of a Stewart platform, slider positions of a PUS machine).
//! Each actuator must be able to stop before its limit at `a_max`,
//! `v² ≤ 2·a_max·(q_max − q)` (linearised about the planned speed), and the
//! stroke and stopping constraints are soft (one slack per block, costed).
//! So is the absence of false cues: at each block's end the perceived
//! surge and sway may pass their thresholds only the way the vehicle's
//! predicted perception does (an exact penalty, priced per second and per
//! threshold): without it the plan winds up, running the platform the
//! wrong way first to gain travel for a long cue the prediction holds.
//! The vehicle's future force is predicted (`prediction`) from its
//! present value and trend, decaying toward 1 g, or held once it has been
//! steady.
//!
//! The programme keeps its size for the whole run: a solver crate is set up
//! once (`qp`) and only its numbers change; the step writes into buffers
//! made at construction (the solver crate's own solve allocates once).
//! When a solve fails or overruns its time budget the platform goes on
//! along the last plan (it was feasible, and it is what the MPC was
//! doing: no jolt), for at most `stale_plan_s`; past that the step is the
//! classical washout's, which runs beside the MPC on the same input, and
//! the platform is pulled onto the washout's motion until a solve succeeds.

use std::time::Instant;

use hexapod_core::input::{read_table, table_checker, TableError};
use hexapod_core::{Data, Model};
use nalgebra::{SVector, Vector3, Vector6};
use serde::Deserialize;

use super::cue::Cue;
use super::judge::delivered_at;
use super::law::{CueingLaw, LawConfig, LawSetup};
use super::lti::Lti;
use super::perception::{otolith, FORCE_THRESHOLD_M_S2, G_M_S2, RATE_THRESHOLD_DEG_S};
use super::prediction::{Prediction, PredictionParams};
use super::programme::{
    add_slack, add_square, legs_linearised, mid_attitude, put_false_cue_rows, put_row, BlockAt,
    BlockMotion, Lin, P, V,
};
use super::qp::{solver, Qp, QpSolver, QpSolverKind};
use super::washout::{ClassicalWashout, WashoutParams};
use super::LawError;

/// The most blocks a horizon may have.
pub const MAX_BLOCKS: usize = 12;
/// Unknowns per block: the pose and velocity at its end (the block's
/// accelerations are their difference over its length), the otoliths'
/// states there (3 × 2), the actuators' slack, the false cue's slack.
const PER_BLOCK: usize = 20;
/// Where each unknown sits in its block.
const XO: usize = 12;
const SLACK: usize = 18;
const FALSE: usize = 19;
/// Equalities per block: the pose (6), the otoliths (6).
const EQ_PER_BLOCK: usize = 12;
/// Inequalities per block: six stroke and six stopping (toward the nearer
/// end), six leg-speed (the way the plan moves), four tilt-rate, one slack
/// sign, four false-cue (surge and sway, either way) and their slack's sign.
const INEQ_PER_BLOCK: usize = 28;
/// Where each kind of inequality sits in its block's rows.
const STROKE_ROWS: usize = 0;
const STOP_ROWS: usize = 6;
const SPEED_ROWS: usize = 12;
const TILT_ROWS: usize = 18;
const SLACK_ROW: usize = 22;
const FALSE_ROWS: usize = 23;
const FALSE_ROW: usize = 27;

/// The MPC's tuning.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpcParams {
    /// The horizon [s] (at least 2 s).
    pub horizon_s: f64,
    /// Blocks over which the accelerations are held, the first one step
    /// long, the others growing geometrically to fill the horizon.
    pub blocks: usize,
    /// Factor on the vehicle's specific force's departure from 1 g [-].
    pub force_scale: f64,
    /// Weight of the perceived-force error, in units of its thresholds.
    pub force_weight: f64,
    /// Weight of the perceived roll- and pitch-rate error, in units of
    /// their thresholds.
    pub rate_weight: f64,
    /// Weight of the perceived yaw-rate error, in units of its threshold:
    /// apart, because yaw never serves the tilt, so a yaw the vehicle does
    /// not make buys no force and is a false cue of its own.
    pub yaw_rate_weight: f64,
    /// Weight of the displacement from home [1/m²].
    pub position_weight: f64,
    /// Weight of the attitude from home [1/rad²].
    pub angle_weight: f64,
    /// Weight of the velocity [s²/m², s²/rad²].
    pub velocity_weight: f64,
    /// Weight of the acceleration, per second of block [s⁴/m²].
    pub acceleration_weight: f64,
    /// Weight of each block's change of acceleration from the block before
    /// (the first from the one applied last) [s⁴/m²]: what keeps the plan
    /// from chattering from step to step.
    pub jerk_weight: f64,
    /// Cost per second of the perceived surge or sway force pointing the
    /// wrong way above its threshold (the other way than the vehicle's
    /// predicted perception, or either way where that is below threshold),
    /// per threshold of excess: a soft constraint at each block's end
    /// (0: none).
    pub false_cue_weight: f64,
    /// How fast the weights fade along the horizon (`exp(−t/τ)`) [s].
    pub horizon_decay_s: f64,
    /// How the vehicle's force and rate over the horizon are predicted
    /// (its keys sit beside the MPC's own: [`config`] reads them).
    #[serde(skip)]
    pub prediction: PredictionParams,
    /// Largest roll and pitch rate of the platform [rad/s] (the file gives °/s).
    #[serde(
        rename = "tilt_rate_limit_deg_s",
        deserialize_with = "crate::config::degrees"
    )]
    pub tilt_rate_limit_rad_s: f64,
    /// How far inside its stroke each actuator is kept [m].
    pub leg_margin_m: f64,
    /// Largest actuator speed [m/s].
    pub leg_speed_max_m_s: f64,
    /// The deceleration each actuator can always brake at [m/s²].
    pub leg_brake_m_s2: f64,
    /// Cost per metre of slack (and per m² of its square).
    pub slack_weight: f64,
    /// Most iterations of a solve.
    pub max_iterations: u32,
    /// The longest a step may take before its solve is given up (the
    /// solver is stopped at it): the last plan is followed, or past
    /// `stale_plan_s` the washout's step is used [s].
    pub time_budget_s: f64,
    /// How long after its solve a plan may still be followed when the
    /// solves that came after it failed or overran [s] (0: straight to
    /// the washout).
    pub stale_plan_s: f64,
    /// The QP solver.
    pub solver: QpSolverKind,
}

impl Default for MpcParams {
    /// The one tuning the shipped cueing scenarios run, found by `cargo run
    /// --release -p hexapod-sim --example tune_mpc` (`docs/motion-cueing.md`)
    /// and written here rounded to the digits that guide gives; the
    /// search's unrounded end point differs by less than 0.05 % in each
    /// weight, far inside the targets' room (`SEARCH_ROOM`).
    fn default() -> Self {
        Self {
            horizon_s: 2.0,
            blocks: 6,
            force_scale: 1.0,
            force_weight: 1.0,
            rate_weight: 0.0005,
            yaw_rate_weight: 8.4,
            position_weight: 0.161,
            angle_weight: 200.0,
            velocity_weight: 21.6,
            acceleration_weight: 1e-3,
            jerk_weight: 0.003125,
            false_cue_weight: 100.0,
            horizon_decay_s: 2.86,
            prediction: PredictionParams::default(),
            tilt_rate_limit_rad_s: 3f64.to_radians(),
            leg_margin_m: 0.016,
            leg_speed_max_m_s: 0.5,
            leg_brake_m_s2: 2.0,
            slack_weight: 1e4,
            max_iterations: 200,
            // 2 ms inside the 5 ms a step may take: the iteration running
            // when the budget is spent (about 0.1 ms), the work after the
            // solve, and the core taken away after the solver's last look
            // at the clock (up to 1.2 ms seen on this 2-core virtual
            // machine) fit in the rest; a step's own work has come to
            // 2.9 ms at most (`docs/motion-cueing.md`)
            time_budget_s: 3e-3,
            stale_plan_s: 0.25,
            solver: QpSolverKind::Clarabel,
        }
    }
}

/// What one step of the MPC did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcStep {
    /// The cue.
    pub cue: Cue,
    /// Whether this step's own solve was given up (failed or overran): the
    /// last plan was followed, or the washout's step taken.
    pub fallback: bool,
    /// Whether the washout's step was taken (no plan fresh enough).
    pub washout: bool,
    /// The solver's iterations.
    pub iterations: u32,
    /// How long the step took [s].
    pub time_s: f64,
}

/// The model-predictive cueing law, stepped at a fixed rate.
pub struct MpcCueing {
    params: MpcParams,
    model: Model,
    data: Data,
    h_s: f64,
    /// Block lengths and starts [s].
    tau: [f64; MAX_BLOCKS],
    start: [f64; MAX_BLOCKS],
    blocks: usize,
    /// Per block: the otolith's discretization over it.
    otolith_blocks: Vec<Lti<2>>,
    /// The vehicle's and the platform's perception, one step at a time.
    vehicle_otoliths: [Lti<2>; 3],
    platform_otoliths: [Lti<2>; 3],
    /// The platform's pose from home (x, y, z, roll, pitch, yaw) and rates.
    pose: Vector6<f64>,
    velocity: Vector6<f64>,
    /// The last plan's accelerations per block.
    plan: [Vector6<f64>; MAX_BLOCKS],
    /// Steps since the plan was made (its time now is `plan_age·h`), and
    /// whether it is a solve's (not the washout's acceleration held).
    plan_age: usize,
    plan_solved: bool,
    /// The accelerations applied over the last step.
    applied: Vector6<f64>,
    warm: Vec<f64>,
    qp: Qp,
    solver: Box<dyn QpSolver>,
    washout: ClassicalWashout,
    fallbacks: usize,
    washout_steps: usize,
    /// The vehicle's motion over the horizon, from what it has done.
    prediction: Prediction,
    /// The pilot's head in {P} [m].
    head_m: Vector3<f64>,
}

impl std::fmt::Debug for MpcCueing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MpcCueing")
            .field("params", &self.params)
            .field("fallbacks", &self.fallbacks)
            .finish_non_exhaustive()
    }
}

/// Why an MPC cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MpcError {
    /// The solver is not in this build.
    #[error("the QP solver \"{0}\" is not in this build (build with the `osqp` feature)")]
    SolverMissing(&'static str),
    /// Too many or too few blocks.
    #[error("{0} blocks: expected 2 to {MAX_BLOCKS}")]
    Blocks(usize),
    /// OSQP asked to price false cues, which it does not hold.
    #[error("false cues priced ({0}) with OSQP: its ADMM does not hold the price (plans left the legs' strokes); set false_cue_weight = 0 or use Clarabel")]
    FalseCuesWithOsqp(f64),
    /// A horizon shorter than the blocks can fill.
    #[error("a horizon of {0} s: expected at least 2 s and more than the blocks' first steps")]
    Horizon(f64),
}

impl MpcCueing {
    /// The MPC on `model`'s legs with `params`, stepped every `h_s`
    /// seconds, the washout `fallback` beside it; at rest, at home.
    pub fn new(
        model: &Model,
        params: MpcParams,
        fallback: WashoutParams,
        h_s: f64,
    ) -> Result<Self, MpcError> {
        let m = params.blocks;
        if !(2..=MAX_BLOCKS).contains(&m) {
            return Err(MpcError::Blocks(m));
        }
        if params.horizon_s.is_nan() || params.horizon_s < 2.0 || params.horizon_s <= m as f64 * h_s
        {
            return Err(MpcError::Horizon(params.horizon_s));
        }
        if params.solver == QpSolverKind::Osqp && params.false_cue_weight > 0.0 {
            return Err(MpcError::FalseCuesWithOsqp(params.false_cue_weight));
        }
        let solver = solver(
            params.solver,
            PER_BLOCK * m,
            (EQ_PER_BLOCK + INEQ_PER_BLOCK) * m,
        )
        .ok_or(MpcError::SolverMissing(params.solver.name()))?;
        // the first block one step; the others growing by a ratio r with
        // h·(1 + r + … + r^(m−1)) = horizon
        let total = |r: f64| h_s * (0..m).map(|k| r.powi(k as i32)).sum::<f64>();
        let (mut lo, mut hi) = (1.0, 10.0);
        while total(hi) < params.horizon_s {
            hi *= 2.0;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if total(mid) < params.horizon_s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let ratio = 0.5 * (lo + hi);
        let mut tau = [0.0; MAX_BLOCKS];
        let mut start = [0.0; MAX_BLOCKS];
        let mut t = 0.0;
        for k in 0..m {
            tau[k] = h_s * ratio.powi(k as i32);
            start[k] = t;
            t += tau[k];
        }
        let otolith_blocks = (0..m).map(|k| Lti::new(&otolith(), tau[k])).collect();
        let adapted = |h: f64| -> [Lti<2>; 3] {
            let mut o: [Lti<2>; 3] = std::array::from_fn(|_| Lti::new(&otolith(), h));
            o[2].settle(G_M_S2);
            o
        };
        let (vehicle_otoliths, platform_otoliths) = (adapted(h_s), adapted(h_s));
        Ok(Self {
            params,
            model: model.clone(),
            data: model.make_data(),
            h_s,
            tau,
            start,
            blocks: m,
            otolith_blocks,
            vehicle_otoliths,
            platform_otoliths,
            pose: Vector6::zeros(),
            velocity: Vector6::zeros(),
            plan: [Vector6::zeros(); MAX_BLOCKS],
            plan_age: 1,
            plan_solved: false,
            applied: Vector6::zeros(),
            warm: vec![0.0; PER_BLOCK * m],
            qp: Qp::new(
                PER_BLOCK * m,
                (EQ_PER_BLOCK + INEQ_PER_BLOCK) * m,
                EQ_PER_BLOCK * m,
            ),
            solver,
            washout: ClassicalWashout::new(fallback, h_s),
            fallbacks: 0,
            washout_steps: 0,
            prediction: Prediction::new(params.prediction, h_s),
            head_m: Vector3::zeros(),
        })
    }

    /// The same law for a pilot whose head is `head_m` from the {P}
    /// origin (in {P}): the force costed is the head's (its fall-back's too).
    pub fn with_head(mut self, head_m: Vector3<f64>) -> Self {
        self.head_m = head_m;
        self.washout = self.washout.with_head(head_m);
        self
    }

    /// Its tuning.
    pub fn params(&self) -> &MpcParams {
        &self.params
    }

    /// How many steps gave up their solve (failed or overran).
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// How many of those were the washout's (no plan fresh enough).
    pub fn washout_steps(&self) -> usize {
        self.washout_steps
    }

    /// The cue for the vehicle's specific force `force_m_s2` and angular
    /// velocity `rate_rad_s` at the head over the next step.
    pub fn step(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> MpcStep {
        self.step_with(force_m_s2, rate_rad_s, true)
    }

    /// The step as it is when its solve is given up before it starts: what
    /// a real-time loop calls when the solver has missed its deadline (and
    /// how the fall-back is tested without depending on the machine's speed).
    pub fn step_overrun(
        &mut self,
        force_m_s2: &Vector3<f64>,
        rate_rad_s: &Vector3<f64>,
    ) -> MpcStep {
        self.step_with(force_m_s2, rate_rad_s, false)
    }

    /// The mean acceleration of the plan over `[t, t + h]` of its time, so
    /// that following it step by step keeps its velocities at every step's
    /// end (none past its horizon).
    fn planned_accel(&self, t: f64) -> Vector6<f64> {
        let h = self.h_s;
        let mut sum = Vector6::zeros();
        for j in 0..self.blocks {
            let (a, b) = (self.start[j], self.start[j] + self.tau[j]);
            let overlap = (b.min(t + h) - a.max(t)).max(0.0);
            sum += self.plan[j] * overlap;
        }
        sum / h
    }

    fn step_with(
        &mut self,
        force_m_s2: &Vector3<f64>,
        rate_rad_s: &Vector3<f64>,
        try_solve: bool,
    ) -> MpcStep {
        let clock = Instant::now();
        let shadow = self.washout.step(force_m_s2, rate_rad_s);
        self.prediction.observe(force_m_s2);
        let solved = if try_solve {
            self.solve(force_m_s2, rate_rad_s, clock)
        } else {
            None
        };
        let elapsed = clock.elapsed().as_secs_f64();
        let h = self.h_s;
        let lim = self.params.tilt_rate_limit_rad_s;
        let age_s = self.plan_age as f64 * h;
        let (mut accel, fallback, washout, iterations) = match solved {
            Some((a, it)) if elapsed <= self.params.time_budget_s => (a, false, false, it),
            other if self.plan_solved && age_s < self.params.stale_plan_s - 1e-9 => {
                // on along the last plan, which was feasible and is what the
                // MPC was doing
                let a = self.planned_accel(age_s);
                (a, true, false, other.map_or(0, |(_, it)| it))
            }
            other => {
                // onto the washout's motion: its acceleration plus a gentle
                // pull (critically damped at 3 rad/s, at most 1 m/s² and
                // 0.1 rad/s²)
                let w: f64 = 3.0;
                let join =
                    |a: &Vector3<f64>, b: &Vector3<f64>| Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z);
                let pose = join(&shadow.position_m, &shadow.rpy_rad);
                let vel = join(&shadow.velocity_m_s, &shadow.rpy_rate_rad_s);
                let acc = join(&shadow.acceleration_m_s2, &shadow.rpy_accel_rad_s2);
                let mut pull = (pose - self.pose) * (w * w) + (vel - self.velocity) * (2.0 * w);
                for d in 0..6 {
                    let most = if d < 3 { 1.0 } else { 0.1 };
                    pull[d] = pull[d].clamp(-most, most);
                }
                (acc + pull, true, true, other.map_or(0, |(_, it)| it))
            }
        };
        if fallback {
            self.fallbacks += 1;
            // along the plan or onto the washout, the tilt's rate limit
            // kept exactly
            for d in [3, 4] {
                let v = self.velocity[d];
                accel[d] = accel[d].clamp((-lim - v) / h, (lim - v) / h);
            }
        }
        if washout {
            self.washout_steps += 1;
            // the next solve is linearised about this acceleration, held
            self.plan = [accel; MAX_BLOCKS];
            self.plan_solved = false;
            self.plan_age = 1;
        } else if fallback {
            self.plan_age += 1;
        } else {
            self.plan_solved = true;
            self.plan_age = 1;
        }
        let cue = Cue::from_motion(&self.pose, &self.velocity, &accel);
        // the perceptions move on with what was felt over this step
        let felt = delivered_at(&cue, &self.head_m);
        for k in 0..3 {
            self.vehicle_otoliths[k].step(force_m_s2[k]);
            self.platform_otoliths[k].step(felt.force_m_s2[k]);
        }
        self.applied = accel;
        self.pose += self.velocity * h + accel * (h * h / 2.0);
        self.velocity += accel * h;
        MpcStep {
            cue,
            fallback,
            washout,
            iterations,
            time_s: clock.elapsed().as_secs_f64(),
        }
    }

    /// The programme of this step, solved: the first block's accelerations
    /// and the iterations; `None` when the solver gives no solution, the
    /// step's time budget (from `started`) runs out inside the solver, or
    /// the planned trajectory leaves the legs' reach.
    fn solve(
        &mut self,
        force_m_s2: &Vector3<f64>,
        rate_rad_s: &Vector3<f64>,
        started: Instant,
    ) -> Option<(Vector6<f64>, u32)> {
        let p = self.params;
        let m = self.blocks;
        let h = self.h_s;
        let eq_rows = EQ_PER_BLOCK * m;
        // the last plan shifted by a step: the trajectory linearised about
        let mut a_nom = [Vector6::zeros(); MAX_BLOCKS];
        for (j, a) in a_nom.iter_mut().enumerate().take(m) {
            let t = self.start[j] + self.tau[j] / 2.0 + self.plan_age as f64 * h;
            let i = (0..m).rev().find(|&i| self.start[i] <= t).unwrap_or(0);
            *a = self.plan[i];
        }
        let rest = Vector3::new(0.0, 0.0, G_M_S2);
        let head = self.head_m;
        let (qmin, qmax): ([f64; 6], [f64; 6]) = (
            std::array::from_fn(|i| self.model.legs()[i].range.min_m + p.leg_margin_m),
            std::array::from_fn(|i| self.model.legs()[i].range.max_m - p.leg_margin_m),
        );
        let force_th = FORCE_THRESHOLD_M_S2;
        let rate_th = RATE_THRESHOLD_DEG_S.map(f64::to_radians);

        self.qp.p.begin();
        self.qp.g.begin();
        self.qp.q.fill(0.0);
        // the state now, which the first block starts from
        let (pose0, vel0) = (self.pose, self.velocity);
        let xo0: [SVector<f64, 2>; 3] = std::array::from_fn(|k| *self.platform_otoliths[k].state());
        // the nominal state at the block's start, and the vehicle's perception
        let (mut pose_n, mut vel_n, mut xo_n) = (pose0, vel0, xo0);
        let mut xo_v: [SVector<f64, 2>; 3] =
            std::array::from_fn(|k| *self.vehicle_otoliths[k].state());
        let mut accel_before: [Lin; 6] = std::array::from_fn(|d| Lin::constant(self.applied[d]));
        for (j, &a_n) in a_nom.iter().enumerate().take(m) {
            let tau = self.tau[j];
            let (tm, te) = (self.start[j] + tau / 2.0, self.start[j] + tau);
            let wj = tau * (-te / p.horizon_decay_s).exp();
            let base = PER_BLOCK * j;
            let row0 = eq_rows + INEQ_PER_BLOCK * j;
            let at = BlockAt {
                first: j == 0,
                base,
                per_block: PER_BLOCK,
            };
            let theta_n = mid_attitude(&pose_n, &vel_n, &a_n, tau);
            // the block's acceleration, (V_end − V_start)/τ; its mid-block
            // rate and attitude; the pose at its end
            let motion = BlockMotion::new(&at, tau, &pose0, &vel0);
            let accel = motion.accel;
            let mut eq = EQ_PER_BLOCK * j;
            at.put_pose_rows(&mut self.qp, eq, tau, &pose0, &vel0);
            eq += 6;
            // the platform's specific force and rate over the block
            let (force, omega, f_bar) = motion.felt(&theta_n, &a_n, &head);
            // the vehicle's predicted input at mid-block
            let f_v = self
                .prediction
                .force_m_s2(tm, force_m_s2, &rest, p.force_scale);
            let w_v = rate_rad_s * self.prediction.fade(tm);
            for k in 0..3 {
                let o = &self.otolith_blocks[j];
                let (_, _, c, _) = o.matrices();
                at.put_otolith_rows(&mut self.qp, eq, XO + 2 * k, &xo0[k], o, &force[k]);
                eq += 2;
                xo_v[k] = o.propagate(&xo_v[k], f_v[k]);
                xo_n[k] = o.propagate(&xo_n[k], f_bar[k]);
                let y = at.otolith_output(XO + 2 * k, c);
                let w = p.force_weight * wj / (force_th[k] * force_th[k]);
                let felt_v = c.dot(&xo_v[k]);
                add_square(&mut self.qp, &y, felt_v, w);
                if k < 2 {
                    let row = row0 + FALSE_ROWS + 2 * k;
                    put_false_cue_rows(&mut self.qp, row, &y, felt_v, force_th[k], base + FALSE);
                }
                // the canals pass a rate over the horizon's seconds at their
                // high-frequency gain: the rate itself is costed
                let rw = if k == 2 {
                    p.yaw_rate_weight
                } else {
                    p.rate_weight
                };
                let w = rw * wj / (rate_th[k] * rate_th[k]);
                add_square(&mut self.qp, &omega[k], w_v[k], w);
            }
            debug_assert_eq!(eq, EQ_PER_BLOCK * (j + 1));
            // washout to home, smoothness, the slack's price
            for d in 0..6 {
                let wp = if d < 3 {
                    p.position_weight
                } else {
                    p.angle_weight
                };
                add_square(&mut self.qp, &Lin::var(base + P + d, 1.0), 0.0, wp * wj);
                add_square(
                    &mut self.qp,
                    &Lin::var(base + V + d, 1.0),
                    0.0,
                    p.velocity_weight * wj,
                );
                add_square(&mut self.qp, &accel[d], 0.0, p.acceleration_weight * tau);
                let mut change = accel[d];
                change.add(-1.0, &accel_before[d]);
                add_square(&mut self.qp, &change, 0.0, p.jerk_weight);
            }
            accel_before = accel;
            add_slack(&mut self.qp, base + SLACK, row0 + SLACK_ROW, p.slack_weight);
            let wf = p.false_cue_weight * wj;
            add_slack(&mut self.qp, base + FALSE, row0 + FALSE_ROW, wf);

            // the nominal state at the block's end; the warm start
            pose_n += vel_n * tau + a_n * (tau * tau / 2.0);
            vel_n += a_n * tau;
            for d in 0..6 {
                self.warm[base + P + d] = pose_n[d];
                self.warm[base + V + d] = vel_n[d];
            }
            for (k, x) in xo_n.iter().enumerate() {
                for (s_, x) in x.iter().enumerate() {
                    self.warm[base + XO + 2 * k + s_] = *x;
                }
            }
            self.warm[base + SLACK] = 0.0;
            self.warm[base + FALSE] = 0.0;

            // the legs at the block's end, linearised about the plan
            let (q_bar, jac) = legs_linearised(&self.model, &mut self.data, &pose_n)?;
            let slack = Lin::var(base + SLACK, -1.0);
            let (legs, speeds) = at.legs(&q_bar, &jac, &pose_n);
            for i in 0..6 {
                let (q, v) = (&legs[i], &speeds[i]);
                let v_bar: f64 = (0..6).map(|d| jac[i][d] * vel_n[d]).sum();
                let mid = 0.5 * (qmin[i] + qmax[i]);
                // the nearer end of the stroke
                let mut row = Lin::constant(0.0);
                if q_bar[i] >= mid {
                    row.add(1.0, q);
                    row.c -= qmax[i];
                } else {
                    row.add(-1.0, q);
                    row.c += qmin[i];
                }
                row.add(1.0, &slack);
                put_row(&mut self.qp, row0 + STROKE_ROWS + i, &row);
                // v² ≤ 2a(q_max − q) toward the upper end, 2a(q − q_min) toward
                // the lower, v² linearised about the planned speed
                let a = p.leg_brake_m_s2;
                let mut stop = Lin::constant(-v_bar * v_bar);
                stop.add(2.0 * v_bar, v);
                if v_bar >= 0.0 {
                    stop.add(2.0 * a, q);
                    stop.c -= 2.0 * a * qmax[i];
                } else {
                    stop.add(-2.0 * a, q);
                    stop.c += 2.0 * a * qmin[i];
                }
                stop.add(1.0, &slack);
                put_row(&mut self.qp, row0 + STOP_ROWS + i, &stop);
                // the speed toward the way the plan moves
                let mut speed = Lin::constant(-p.leg_speed_max_m_s);
                speed.add(if v_bar >= 0.0 { 1.0 } else { -1.0 }, v);
                put_row(&mut self.qp, row0 + SPEED_ROWS + i, &speed);
            }
            at.put_tilt_rows(&mut self.qp, row0 + TILT_ROWS, p.tilt_rate_limit_rad_s);
        }
        self.qp.p.finish();
        self.qp.g.finish();
        let left_s = p.time_budget_s - started.elapsed().as_secs_f64();
        let outcome = self
            .solver
            .solve(&self.qp, &self.warm, p.max_iterations, left_s);
        if !outcome.solved {
            return None;
        }
        let z = self.solver.solution();
        if z.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let mut before = self.velocity;
        for j in 0..m {
            let v = Vector6::from_fn(|d, _| z[PER_BLOCK * j + V + d]);
            self.plan[j] = (v - before) / self.tau[j];
            before = v;
        }
        Some((self.plan[0], outcome.iterations))
    }
}

/// The law's name in a scenario (`law = "mpc"`).
pub const LAW: &str = "mpc";

/// The MPC's settings: `[cueing.mpc]` (its own keys and its prediction's)
/// and `[cueing.washout]`, the fall-back's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MpcConfig {
    /// The MPC's tuning.
    pub mpc: MpcParams,
    /// The fall-back washout's.
    pub washout: WashoutParams,
}

/// The tables the MPC reads.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MpcTables {
    #[serde(default)]
    mpc: toml::Table,
    #[serde(default)]
    washout: WashoutParams,
}

/// The MPC's settings from its keys of a `[cueing]` table, for a law
/// stepped every `step_s` seconds.
pub fn config(table: &toml::Table, step_s: f64) -> Result<Box<dyn LawConfig>, TableError> {
    let tables: MpcTables = read_table(table)?;
    // the prediction's keys (its own struct's) apart from the MPC's
    let prediction_keys = serde_aux::serde_introspection::serde_introspect::<PredictionParams>();
    let (prediction, own): (toml::Table, toml::Table) = tables
        .mpc
        .into_iter()
        .partition(|(k, _)| prediction_keys.contains(&k.as_str()));
    let mut p: MpcParams = read_table(&own).map_err(|e| match e {
        // the MPC's own keys are listed; the prediction's are keys too
        TableError::Parse { key, message } if message.starts_with("unknown field") => {
            TableError::Parse {
                key,
                message: format!(
                    "{}, or the prediction's `{}`",
                    message.trim(),
                    prediction_keys.join("`, `")
                ),
            }
            .within("mpc")
        }
        e => e.within("mpc"),
    })?;
    p.prediction = read_table(&prediction).map_err(|e| e.within("mpc"))?;
    p.check(step_s).map_err(|e| e.within("mpc"))?;
    tables.washout.check("washout")?;
    Ok(Box::new(MpcConfig {
        mpc: p,
        washout: tables.washout,
    }))
}

impl MpcParams {
    /// Every value in its range for a law stepped every `step_s` seconds;
    /// errors name the key inside `[cueing.mpc]`.
    pub fn check(&self, step_s: f64) -> Result<(), TableError> {
        let ck = table_checker();
        if !(2..=MAX_BLOCKS).contains(&self.blocks) {
            return Err(ck.invalid(
                "blocks",
                self.blocks,
                &format!("a whole number from 2 to {MAX_BLOCKS}"),
            ));
        }
        ck.positive("horizon_s", self.horizon_s)?;
        if self.horizon_s < 2.0 || self.horizon_s <= self.blocks as f64 * step_s {
            return Err(ck.invalid(
                "horizon_s",
                self.horizon_s,
                "at least 2 s, and longer than one step per block",
            ));
        }
        let q = &self.prediction;
        for (name, x) in [
            ("force_scale", self.force_scale),
            ("acceleration_weight", self.acceleration_weight),
            ("horizon_decay_s", self.horizon_decay_s),
            ("prediction_decay_s", q.decay_s),
            ("jump_jerk_m_s3", q.jump_jerk_m_s3),
            ("steady_hold_s", q.steady_hold_s),
            ("oscillation_fit", q.oscillation_fit),
            (
                "tilt_rate_limit_deg_s",
                self.tilt_rate_limit_rad_s.to_degrees(),
            ),
            ("leg_speed_max_m_s", self.leg_speed_max_m_s),
            ("leg_brake_m_s2", self.leg_brake_m_s2),
            ("slack_weight", self.slack_weight),
        ] {
            ck.positive(name, x)?;
        }
        for (name, x) in [
            ("force_weight", self.force_weight),
            ("rate_weight", self.rate_weight),
            ("yaw_rate_weight", self.yaw_rate_weight),
            ("position_weight", self.position_weight),
            ("angle_weight", self.angle_weight),
            ("velocity_weight", self.velocity_weight),
            ("jerk_weight", self.jerk_weight),
            ("false_cue_weight", self.false_cue_weight),
            ("trend_horizon_s", q.trend_horizon_s),
            ("trend_filter_s", q.trend_filter_s),
            ("steady_jerk_m_s3", q.steady_jerk_m_s3),
            ("oscillation_memory_s", q.oscillation_memory_s),
            ("leg_margin_m", self.leg_margin_m),
            ("time_budget_s", self.time_budget_s),
            ("stale_plan_s", self.stale_plan_s),
        ] {
            ck.non_negative(name, x)?;
        }
        if !(1..=100_000).contains(&self.max_iterations) {
            return Err(ck.invalid(
                "max_iterations",
                self.max_iterations,
                "a whole number from 1 to 100000",
            ));
        }
        if !self.solver.available() {
            return Err(ck.invalid(
                "solver",
                format!("\"{}\"", self.solver.name()),
                "a solver in this build (\"osqp\" needs hexapod built with the `osqp` feature)",
            ));
        }
        // named here, by its key, before the MPC would refuse it
        // (`MpcError::FalseCuesWithOsqp`)
        if self.solver == QpSolverKind::Osqp && self.false_cue_weight > 0.0 {
            return Err(ck.invalid(
                "false_cue_weight",
                self.false_cue_weight,
                "0 with \"osqp\" (OSQP does not hold the false-cue price; use \"clarabel\" to price false cues)",
            ));
        }
        Ok(())
    }
}

impl LawConfig for MpcConfig {
    fn law(&self) -> &'static str {
        LAW
    }
    fn build(&self, setup: &LawSetup) -> Result<Box<dyn CueingLaw>, LawError> {
        Ok(Box::new(
            MpcCueing::new(setup.model, self.mpc, self.washout, setup.step_s)?
                .with_head(setup.head_m),
        ))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
