//! The clairvoyant reference: the MPC's programme made for the whole run
//! at once, the vehicle's motion known from start to end. It is not a
//! law a simulator can run (no pilot's future is known); it says what the
//! platform could do at best under the same limits — the legs' strokes
//! and speeds, the tilt's rate — and so how much of a cueing law's error
//! is the law's and how much the platform's.
//!
//! The run is cut into blocks of `block_s` over which the six
//! accelerations are held. The cost is the perceived specific force's
//! error at every block's end (the judge's vector norm, in units of the
//! fore-aft threshold) and the MPC's prices of the perceived rates and
//! of false cues (on the vehicle's true perception); there is no washout
//! to home (the whole run is planned, nothing is left for later). The specific force and the legs are linearised about the
//! plan, and the programme solved again about its own solution, `passes`
//! times (sequential quadratic programming).

use hexapod_core::Model;
use nalgebra::{SVector, Vector3, Vector6};

use super::cue::Cue;
use super::evaluate::{evaluate_law, Case, Evaluation};
use super::judge::perceive;
use super::law::{CueingLaw, LawConfig, LawSetup};
use super::lti::Lti;
use super::perception::{otolith, FORCE_THRESHOLD_M_S2, G_M_S2, RATE_THRESHOLD_DEG_S};
use super::programme::{
    add_slack, add_square, legs_linearised, mid_attitude, put_false_cue_rows, put_row, BlockAt,
    BlockMotion, Lin, P, V,
};
use super::qp::{solver, Qp, QpSolverKind};
use super::signal::VehicleMotion;

/// Unknowns per block: pose and velocity at its end, the otoliths' states
/// there (3 × 2), the legs' slack, the false cues' slack.
const PER_BLOCK: usize = 20;
const XO: usize = 12;
const SLACK: usize = 18;
const FALSE: usize = 19;
/// Equalities per block: the pose (6), the otoliths (6).
const EQ_PER_BLOCK: usize = 12;
/// Inequalities per block: twelve stroke (both ends), twelve leg-speed
/// (both ways), four tilt-rate, the slack's sign, four false-cue (surge
/// and sway, either way) and their slack's sign.
const INEQ_PER_BLOCK: usize = 34;
/// Where each kind of inequality sits in its block's rows.
const STROKE_ROWS: usize = 0;
const SPEED_ROWS: usize = 12;
const TILT_ROWS: usize = 24;
const SLACK_ROW: usize = 28;
const FALSE_ROWS: usize = 29;
const FALSE_ROW: usize = 33;

/// The reference's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClairvoyantParams {
    /// How long each block's accelerations are held [s] (a whole number
    /// of the law's steps).
    pub block_s: f64,
    /// How many times the programme is solved about its own solution.
    pub passes: usize,
    /// Weight of the perceived roll- and pitch-rate error, in units of
    /// their thresholds (as the MPC's).
    pub rate_weight: f64,
    /// Weight of the perceived yaw-rate error (as the MPC's).
    pub yaw_rate_weight: f64,
    /// Cost per second of a perceived surge or sway force the wrong way
    /// above its threshold, per threshold of excess, as the MPC's (0: no
    /// price, the reference free to buy force with false cues).
    pub false_cue_weight: f64,
    /// Weight of the accelerations, per second [s⁴/m²]: only what keeps
    /// the programme's solution unique.
    pub acceleration_weight: f64,
    /// Weight of each block's pose and velocity's departure from the
    /// pass before's, per second [1/m², s²/m²]: a proximal term that keeps
    /// each pass near where the legs were linearised, and vanishes as the
    /// passes converge.
    pub proximal_weight: f64,
    /// Whether the plan may move before the vehicle does: a law that
    /// cannot know the future cannot, so without it the reference bounds
    /// every causal law from below (on the same costs and limits).
    pub anticipate: bool,
    /// Largest roll and pitch rate [rad/s].
    pub tilt_rate_limit_rad_s: f64,
    /// How far inside its stroke each actuator is kept [m].
    pub leg_margin_m: f64,
    /// Largest actuator speed [m/s].
    pub leg_speed_max_m_s: f64,
    /// Cost per metre of slack (and per m² of its square).
    pub slack_weight: f64,
    /// Most iterations of a solve.
    pub max_iterations: u32,
}

impl Default for ClairvoyantParams {
    /// The MPC's limits and perception weights (`MpcParams::default()`).
    fn default() -> Self {
        let mpc = super::mpc::MpcParams::default();
        Self {
            block_s: 0.02,
            passes: 8,
            rate_weight: mpc.rate_weight,
            yaw_rate_weight: mpc.yaw_rate_weight,
            false_cue_weight: mpc.false_cue_weight,
            acceleration_weight: 1e-4,
            proximal_weight: 10.0,
            anticipate: false,
            tilt_rate_limit_rad_s: mpc.tilt_rate_limit_rad_s,
            leg_margin_m: mpc.leg_margin_m,
            leg_speed_max_m_s: mpc.leg_speed_max_m_s,
            slack_weight: mpc.slack_weight,
            max_iterations: 400,
        }
    }
}

/// Why the reference could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClairvoyantError {
    /// A block that is not a whole number of steps, or no step at all.
    #[error("block of {block_s} s with steps of {h_s} s: expected a whole number (≥ 1) of steps")]
    Block {
        /// The block asked for [s].
        block_s: f64,
        /// The law's step [s].
        h_s: f64,
    },
    /// No motion to plan.
    #[error("no vehicle motion to plan")]
    Empty,
    /// The solver gave no solution.
    #[error("pass {0}: the QP solver gave no solution")]
    Unsolved(usize),
    /// The plan left the legs' reach, where they cannot be linearised.
    #[error("pass {0}: the plan leaves the legs' reach")]
    OutOfReach(usize),
}

/// A planned run: the accelerations of each block, held.
#[derive(Debug, Clone, PartialEq)]
pub struct ClairvoyantPlan {
    /// Each block's accelerations (x, y, z [m/s²], roll, pitch, yaw rates' [rad/s²]).
    pub accelerations: Vec<Vector6<f64>>,
    /// Steps per block.
    pub steps_per_block: usize,
    /// The largest change of the planned pose (any coordinate, m or rad)
    /// between the last two passes: how far from converged the plan is.
    pub last_change: f64,
}

/// The plan for the vehicle's motion `vehicle[k]` at `t = k·h_s` at the
/// pilot's head, `head_m` from the {P} origin (in {P}), from rest at home.
pub fn plan(
    model: &Model,
    vehicle: &[VehicleMotion],
    h_s: f64,
    head_m: &Vector3<f64>,
    params: &ClairvoyantParams,
) -> Result<ClairvoyantPlan, ClairvoyantError> {
    let per = (params.block_s / h_s).round();
    if !(per >= 1.0 && (per * h_s - params.block_s).abs() <= 1e-9 * params.block_s.max(1.0)) {
        return Err(ClairvoyantError::Block {
            block_s: params.block_s,
            h_s,
        });
    }
    if vehicle.is_empty() {
        return Err(ClairvoyantError::Empty);
    }
    let per = per as usize;
    // the first sample at which the vehicle leaves rest; a plan that may
    // not anticipate holds still until the block it falls in, and is
    // planned from there
    let rest = VehicleMotion::rest();
    let onset = vehicle
        .iter()
        .position(|v| (v.force_m_s2 - rest.force_m_s2).amax() > 1e-9 || v.rate_rad_s.amax() > 1e-9)
        .unwrap_or(vehicle.len());
    let still_blocks = if params.anticipate { 0 } else { onset / per };
    let blocks = vehicle.len().div_ceil(per) - still_blocks;
    let offset = still_blocks * per;
    if blocks == 0 {
        // the vehicle never moves: nor does the platform
        return Ok(ClairvoyantPlan {
            accelerations: vec![Vector6::zeros(); still_blocks],
            steps_per_block: per,
            last_change: 0.0,
        });
    }
    let tau = per as f64 * h_s;
    let n = PER_BLOCK * blocks;
    let m = (EQ_PER_BLOCK + INEQ_PER_BLOCK) * blocks;
    let mut qp = Qp::new(n, m, EQ_PER_BLOCK * blocks);
    let mut solver = solver(QpSolverKind::Clarabel, n, m).ok_or(ClairvoyantError::Unsolved(0))?;
    let mut data = model.make_data();
    // what the pilot in the vehicle perceives: the platform's otoliths at
    // a block's end give the output of the sample after it
    let felt = perceive(h_s, vehicle);
    let felt_at = |k: usize| felt[(offset + k).min(felt.len() - 1)];
    let motion_at = |k: usize| vehicle[(offset + k).min(vehicle.len() - 1)];
    let oto = Lti::<2>::new(&otolith(), tau);
    let (_, _, c, _) = oto.matrices();
    let xo0: [SVector<f64, 2>; 3] = std::array::from_fn(|k| {
        let mut o = oto.clone();
        if k == 2 {
            o.settle(G_M_S2);
        }
        *o.state()
    });
    let rate_th = RATE_THRESHOLD_DEG_S.map(f64::to_radians);
    let force_ths = FORCE_THRESHOLD_M_S2;
    let force_th = force_ths[0];
    let (qmin, qmax): ([f64; 6], [f64; 6]) = (
        std::array::from_fn(|i| model.legs()[i].range.min_m + params.leg_margin_m),
        std::array::from_fn(|i| model.legs()[i].range.max_m - params.leg_margin_m),
    );
    let (pose0, vel0) = (Vector6::zeros(), Vector6::zeros());
    // the nominal motion, the accelerations of each block: rest at first
    let mut nominal = vec![Vector6::<f64>::zeros(); blocks];
    let mut warm = vec![0.0; n];
    let mut last_poses: Vec<Vector6<f64>> = Vec::new();
    let mut last_change = f64::INFINITY;
    for pass in 1..=params.passes.max(1) {
        qp.p.begin();
        qp.g.begin();
        qp.q.fill(0.0);
        let (mut pose_n, mut vel_n) = (pose0, vel0);
        let mut xo_n = xo0;
        for (j, a_n) in nominal.iter().enumerate() {
            let base = PER_BLOCK * j;
            let row0 = EQ_PER_BLOCK * blocks + INEQ_PER_BLOCK * j;
            let at = BlockAt {
                first: j == 0,
                base,
                per_block: PER_BLOCK,
            };
            let theta_n = mid_attitude(&pose_n, &vel_n, a_n, tau);
            let motion = BlockMotion::new(&at, tau, &pose0, &vel0);
            at.put_pose_rows(&mut qp, EQ_PER_BLOCK * j, tau, &pose0, &vel0);
            let (force, omega, f_bar) = motion.felt(&theta_n, a_n, head_m);
            let end = (j + 1) * per;
            let felt_v = felt_at(end).force_m_s2;
            let rate_v = motion_at(j * per + per / 2).rate_rad_s;
            let mut eq = EQ_PER_BLOCK * j + 6;
            for k in 0..3 {
                at.put_otolith_rows(&mut qp, eq, XO + 2 * k, &xo0[k], &oto, &force[k]);
                eq += 2;
                xo_n[k] = oto.propagate(&xo_n[k], f_bar[k]);
                let y = at.otolith_output(XO + 2 * k, c);
                add_square(&mut qp, &y, felt_v[k], tau / (force_th * force_th));
                if k < 2 {
                    let row = row0 + FALSE_ROWS + 2 * k;
                    put_false_cue_rows(&mut qp, row, &y, felt_v[k], force_ths[k], base + FALSE);
                }
                let rw = if k == 2 {
                    params.yaw_rate_weight
                } else {
                    params.rate_weight
                };
                add_square(
                    &mut qp,
                    &omega[k],
                    rate_v[k],
                    rw * tau / (rate_th[k] * rate_th[k]),
                );
            }
            // the nominal state at the block's end; the plan kept near it
            pose_n += vel_n * tau + a_n * (tau * tau / 2.0);
            vel_n += a_n * tau;
            let w = params.proximal_weight * tau;
            for d in 0..6 {
                add_square(
                    &mut qp,
                    &motion.accel[d],
                    0.0,
                    params.acceleration_weight * tau,
                );
                add_square(&mut qp, &Lin::var(base + P + d, 1.0), pose_n[d], w);
                add_square(&mut qp, &Lin::var(base + V + d, 1.0), vel_n[d], w);
            }
            add_slack(&mut qp, base + SLACK, row0 + SLACK_ROW, params.slack_weight);
            add_slack(
                &mut qp,
                base + FALSE,
                row0 + FALSE_ROW,
                params.false_cue_weight * tau,
            );

            for d in 0..6 {
                warm[base + P + d] = pose_n[d];
                warm[base + V + d] = vel_n[d];
            }
            for (k, x) in xo_n.iter().enumerate() {
                warm[base + XO + 2 * k] = x[0];
                warm[base + XO + 2 * k + 1] = x[1];
            }
            warm[base + SLACK] = 0.0;
            warm[base + FALSE] = 0.0;

            // the legs at the block's end, linearised about the nominal
            let (q_bar, jac) = legs_linearised(model, &mut data, &pose_n)
                .ok_or(ClairvoyantError::OutOfReach(pass))?;
            let (legs, speeds) = at.legs(&q_bar, &jac, &pose_n);
            for (i, (q, v)) in legs.iter().zip(&speeds).enumerate() {
                for (r, sign, bound) in [(0, 1.0, qmax[i]), (1, -1.0, qmin[i])] {
                    // sign·(q − bound) ≤ slack
                    let mut row = q.scaled(sign);
                    row.c -= sign * bound;
                    row.push(base + SLACK, -1.0);
                    put_row(&mut qp, row0 + STROKE_ROWS + 2 * i + r, &row);
                    let mut speed = v.scaled(sign);
                    speed.c -= params.leg_speed_max_m_s;
                    put_row(&mut qp, row0 + SPEED_ROWS + 2 * i + r, &speed);
                }
            }
            at.put_tilt_rows(&mut qp, row0 + TILT_ROWS, params.tilt_rate_limit_rad_s);
        }
        qp.p.finish();
        qp.g.finish();
        let outcome = solver.solve(&qp, &warm, params.max_iterations, f64::INFINITY);
        let z = solver.solution();
        if !outcome.solved || z.iter().any(|x| !x.is_finite()) {
            return Err(ClairvoyantError::Unsolved(pass));
        }
        let mut before = vel0;
        let mut poses = Vec::with_capacity(blocks);
        for (j, a) in nominal.iter_mut().enumerate() {
            let v = Vector6::from_fn(|d, _| z[PER_BLOCK * j + V + d]);
            *a = (v - before) / tau;
            before = v;
            poses.push(Vector6::from_fn(|d, _| z[PER_BLOCK * j + P + d]));
        }
        if !last_poses.is_empty() {
            last_change = poses
                .iter()
                .zip(&last_poses)
                .map(|(a, b)| (a - b).amax())
                .fold(0.0, f64::max);
        }
        last_poses = poses;
    }
    let mut accelerations = vec![Vector6::zeros(); still_blocks];
    accelerations.extend(nominal);
    Ok(ClairvoyantPlan {
        accelerations,
        steps_per_block: per,
        last_change,
    })
}

/// A plan played back a step at a time, as the MPC plays its own.
#[derive(Debug, Clone)]
pub struct Replay {
    plan: ClairvoyantPlan,
    h_s: f64,
    step: usize,
    pose: Vector6<f64>,
    velocity: Vector6<f64>,
}

impl ClairvoyantPlan {
    /// The plan played back at steps of `h_s`, from rest at home.
    pub fn replay(self, h_s: f64) -> Replay {
        Replay {
            plan: self,
            h_s,
            step: 0,
            pose: Vector6::zeros(),
            velocity: Vector6::zeros(),
        }
    }
}

impl CueingLaw for Replay {
    fn cue(&mut self, _force_m_s2: &Vector3<f64>, _rate_rad_s: &Vector3<f64>) -> Cue {
        let a = &self.plan.accelerations;
        let block = (self.step / self.plan.steps_per_block).min(a.len() - 1);
        let accel = a[block];
        let cue = Cue::from_motion(&self.pose, &self.velocity, &accel);
        let h = self.h_s;
        self.pose += self.velocity * h + accel * (h * h / 2.0);
        self.velocity += accel * h;
        self.step += 1;
        cue
    }
}

/// The reference on every case at `rate_hz`, with `model`'s legs, judged
/// as the laws are (`tune::evaluate_law`, the head at the {P} origin); the
/// plans' last changes beside.
pub fn evaluate_clairvoyant(
    model: &Model,
    params: &ClairvoyantParams,
    rate_hz: f64,
    cases: &[Case],
) -> Result<(Evaluation, Vec<f64>), (String, ClairvoyantError)> {
    let h = 1.0 / rate_hz;
    let mut plans = Vec::with_capacity(cases.len());
    for case in cases {
        let steps = (case.duration_s * rate_hz).ceil() as usize;
        let vehicle: Vec<VehicleMotion> =
            (0..steps).map(|k| case.signal.at(k as f64 * h)).collect();
        plans.push(
            plan(model, &vehicle, h, &Vector3::zeros(), params)
                .map_err(|e| (case.name.clone(), e))?,
        );
    }
    let changes = plans.iter().map(|p| p.last_change).collect();
    let mut plans = plans.into_iter();
    let eval = evaluate_law(model, rate_hz, cases, || {
        Box::new(plans.next().expect("a plan per case").replay(h)) as Box<dyn CueingLaw>
    });
    Ok((eval, changes))
}

/// The reference's name in a scenario (`law = "clairvoyant"`).
pub const LAW: &str = "clairvoyant";

/// The clairvoyant reference's settings: none a scenario sets (the
/// defaults of [`ClairvoyantParams`]), so its `[cueing]` table holds only
/// the keys every law shares.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClairvoyantConfig {
    /// The planner's settings.
    #[serde(skip, default)]
    pub params: ClairvoyantParams,
}

/// The clairvoyant reference's settings from a `[cueing]` table.
pub fn config(
    table: &toml::Table,
    _step_s: f64,
) -> Result<Box<dyn LawConfig>, hexapod_core::input::TableError> {
    let c: ClairvoyantConfig = hexapod_core::input::read_table(table)?;
    Ok(Box::new(c))
}

impl LawConfig for ClairvoyantConfig {
    fn law(&self) -> &'static str {
        LAW
    }
    /// The plan of the whole run, from the vehicle's motion at every knot.
    fn build(&self, setup: &LawSetup) -> Result<Box<dyn CueingLaw>, crate::LawError> {
        let h = setup.step_s;
        let vehicle: Vec<VehicleMotion> = (0..=setup.steps)
            .map(|k| setup.signal.at(k as f64 * h))
            .collect();
        let plan = plan(setup.model, &vehicle, h, &setup.head_m, &self.params)?;
        Ok(Box::new(plan.replay(h)))
    }
    fn plans_ahead(&self) -> bool {
        true
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
