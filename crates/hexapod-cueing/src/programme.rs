//! How the cueing programmes are written: linear expressions of the
//! unknowns, costs and rows made from them, and the pieces of a block
//! (held accelerations over a time `τ`) that every programme linearises
//! the same way — the platform's specific force and angular velocity at
//! the head about a nominal motion, the legs about a nominal pose. The
//! real-time MPC (`mpc`) and the clairvoyant reference (`clairvoyant`)
//! are both made of these.

use hexapod_core::kinematics::inverse_position;
use hexapod_core::math::so3::euler_rate_matrix;
use hexapod_core::{Data, Model, Pose};
use nalgebra::{Matrix3, Rotation3, SVector, Vector3, Vector6};

use super::lti::Lti;
use super::perception::G_M_S2;
use super::qp::Qp;

/// The most terms of one linear expression.
pub(super) const TERMS: usize = 24;

/// Where a block's pose and velocity sit among its unknowns.
pub(super) const P: usize = 0;
pub(super) const V: usize = 6;

/// A linear expression of the unknowns, `c + Σ coefficient·z[index]`,
/// its terms always written (zeros too), so that the programme's pattern
/// never depends on its numbers.
#[derive(Clone, Copy)]
pub(super) struct Lin {
    pub c: f64,
    terms: [(usize, f64); TERMS],
    len: usize,
}

impl Lin {
    pub fn constant(c: f64) -> Self {
        Lin {
            c,
            terms: [(0, 0.0); TERMS],
            len: 0,
        }
    }

    pub fn var(index: usize, coefficient: f64) -> Self {
        let mut l = Self::constant(0.0);
        l.push(index, coefficient);
        l
    }

    #[inline]
    pub fn push(&mut self, index: usize, coefficient: f64) {
        self.terms[self.len] = (index, coefficient);
        self.len += 1;
    }

    pub fn add(&mut self, s: f64, other: &Lin) {
        self.c += s * other.c;
        for &(i, v) in &other.terms[..other.len] {
            self.push(i, s * v);
        }
    }

    /// `s·self`.
    pub fn scaled(&self, s: f64) -> Lin {
        let mut l = Lin::constant(0.0);
        l.add(s, self);
        l
    }
}

/// Add `w·(lin − target)²` to the cost `½·zᵀPz + qᵀz` (P's upper triangle).
pub(super) fn add_square(qp: &mut Qp, lin: &Lin, target: f64, w: f64) {
    let r = lin.c - target;
    let terms = &lin.terms[..lin.len];
    for (a, &(ia, ga)) in terms.iter().enumerate() {
        qp.q[ia] += 2.0 * w * r * ga;
        for (b, &(ib, gb)) in terms.iter().enumerate().skip(a) {
            let v = 2.0 * w * ga * gb;
            // a pair of two terms stands for (a, b) and (b, a): once above
            // the diagonal, twice on it when both terms are one unknown's
            let v = if b > a && ia == ib { 2.0 * v } else { v };
            qp.p.add(ia.min(ib), ia.max(ib), v);
        }
    }
}

/// A slack `z[index] ≥ 0` (its sign in row `row`) priced `w` per unit
/// and per unit squared: linear, an exact penalty.
pub(super) fn add_slack(qp: &mut Qp, index: usize, row: usize, w: f64) {
    add_square(qp, &Lin::var(index, 1.0), 0.0, w);
    qp.q[index] += w;
    put_row(qp, row, &Lin::var(index, -1.0));
}

/// Row `row` of the constraints: `lin = 0` (an equality row) or `lin ≤ 0`.
pub(super) fn put_row(qp: &mut Qp, row: usize, lin: &Lin) {
    for &(i, v) in &lin.terms[..lin.len] {
        qp.g.add(row, i, v);
    }
    qp.h[row] = -lin.c;
}

/// The share of a threshold of perception a plan keeps a perceived force
/// inside where it would be a false cue beyond: the plan's perception is
/// linearised and seen only at block ends.
pub(super) const FALSE_CUE_BAND: f64 = 0.8;

/// No false cue on one axis at a block's end, rows `row` and `row + 1`
/// (`sign·y − band ≤ slack`, in units of the band, for either sign): the
/// platform's perceived force `y` may pass the threshold `threshold` only
/// the way the vehicle's `felt_vehicle` does; a side the vehicle's
/// perception leaves free keeps its row, all zeros, so that the pattern
/// never changes. The slack is the unknown `slack`.
pub(super) fn put_false_cue_rows(
    qp: &mut Qp,
    row: usize,
    y: &Lin,
    felt_vehicle: f64,
    threshold: f64,
    slack: usize,
) {
    let band = FALSE_CUE_BAND * threshold;
    let sides = [
        (1.0, felt_vehicle > threshold),
        (-1.0, felt_vehicle < -threshold),
    ];
    for (r, (sign, free)) in sides.into_iter().enumerate() {
        let mut side = if free {
            y.scaled(0.0)
        } else {
            let mut l = y.scaled(sign / band);
            l.c -= 1.0;
            l
        };
        side.push(slack, -1.0);
        put_row(qp, row + r, &side);
    }
}

/// Where a block sits among the unknowns: its own start at `base`, and
/// its start's values — the previous block's unknowns (`per_block`
/// before), or for the first block the state now.
#[derive(Clone, Copy)]
pub(super) struct BlockAt {
    pub first: bool,
    pub base: usize,
    pub per_block: usize,
}

impl BlockAt {
    /// Add `coefficient` times the value at the block's start of its
    /// unknown at `offset` to `l`: `now` for the first block, the previous
    /// block's unknown for the others.
    pub fn start(&self, l: &mut Lin, offset: usize, now: f64, coefficient: f64) {
        if self.first {
            l.c += coefficient * now;
        } else {
            l.push(self.base - self.per_block + offset, coefficient);
        }
    }

    /// The pose's equality rows from row `row`: `P_end = P_start +
    /// τ/2·(V_start + V_end)`, exact for a held acceleration (the state now
    /// `pose0`, `vel0`).
    pub fn put_pose_rows(
        &self,
        qp: &mut Qp,
        row: usize,
        tau: f64,
        pose0: &Vector6<f64>,
        vel0: &Vector6<f64>,
    ) {
        for d in 0..6 {
            let mut l = Lin::var(self.base + P + d, 1.0);
            l.push(self.base + V + d, -tau / 2.0);
            self.start(&mut l, P + d, pose0[d], -1.0);
            self.start(&mut l, V + d, vel0[d], -tau / 2.0);
            put_row(qp, row + d, &l);
        }
    }
}

impl BlockAt {
    /// One otolith's two equality rows from row `row`: its state at the
    /// block's end (the unknowns at offset `xo` of the block) is the exact
    /// discretization's (`otolith`, over the block) from its state at the
    /// start (`x_now` for the first block) under the block's force `force`.
    pub fn put_otolith_rows(
        &self,
        qp: &mut Qp,
        row: usize,
        xo: usize,
        x_now: &SVector<f64, 2>,
        otolith: &Lti<2>,
        force: &Lin,
    ) {
        let (ad, bd, _, _) = otolith.matrices();
        for r in 0..2 {
            let mut l = Lin::var(self.base + xo + r, 1.0);
            for s in 0..2 {
                self.start(&mut l, xo + s, x_now[s], -ad[(r, s)]);
            }
            l.add(-bd[r], force);
            put_row(qp, row + r, &l);
        }
    }

    /// The otolith's output at the block's end, `c·x` of its states at
    /// offset `xo`.
    pub fn otolith_output(&self, xo: usize, c: &SVector<f64, 2>) -> Lin {
        let mut y = Lin::constant(0.0);
        for s in 0..2 {
            y.push(self.base + xo + s, c[s]);
        }
        y
    }

    /// The legs at the block's end and their speeds, linearised about the
    /// nominal pose `pose_n` where they are `q_bar` with Jacobian `jac`
    /// (`legs_linearised`): `q̄ + J·(P − P̄)` and `J·V`.
    pub fn legs(
        &self,
        q_bar: &[f64; 6],
        jac: &[[f64; 6]; 6],
        pose_n: &Vector6<f64>,
    ) -> ([Lin; 6], [Lin; 6]) {
        let mut q: [Lin; 6] = std::array::from_fn(|i| Lin::constant(q_bar[i]));
        let mut v = [Lin::constant(0.0); 6];
        for i in 0..6 {
            for d in 0..6 {
                q[i].push(self.base + P + d, jac[i][d]);
                q[i].c -= jac[i][d] * pose_n[d];
                v[i].push(self.base + V + d, jac[i][d]);
            }
        }
        (q, v)
    }

    /// The tilt's rate limit, four rows from `row`: the roll and pitch
    /// rates at the block's end within `±limit_rad_s`.
    pub fn put_tilt_rows(&self, qp: &mut Qp, row: usize, limit_rad_s: f64) {
        for (r, d) in [3usize, 4].into_iter().enumerate() {
            for (s, sign) in [1.0, -1.0].into_iter().enumerate() {
                let mut tilt = Lin::var(self.base + V + d, sign);
                tilt.c = -limit_rad_s;
                put_row(qp, row + 2 * r + s, &tilt);
            }
        }
    }
}

/// A block's motion as expressions of the unknowns: its accelerations
/// `(V_end − V_start)/τ`, its mid-block attitude rates and attitude.
pub(super) struct BlockMotion {
    pub accel: [Lin; 6],
    pub rate_mid: [Lin; 3],
    pub theta_mid: [Lin; 3],
}

impl BlockMotion {
    /// The block `at`, `tau` long, starting from the state now `pose0`,
    /// `vel0` when it is the first.
    pub fn new(at: &BlockAt, tau: f64, pose0: &Vector6<f64>, vel0: &Vector6<f64>) -> Self {
        let base = at.base;
        let accel = std::array::from_fn(|d| {
            let mut l = Lin::var(base + V + d, 1.0 / tau);
            at.start(&mut l, V + d, vel0[d], -1.0 / tau);
            l
        });
        let rate_mid = std::array::from_fn(|k| {
            let mut l = Lin::var(base + V + 3 + k, 0.5);
            at.start(&mut l, V + 3 + k, vel0[3 + k], 0.5);
            l
        });
        let theta_mid = std::array::from_fn(|k| {
            let mut l = Lin::var(base + V + 3 + k, tau / 8.0);
            at.start(&mut l, P + 3 + k, pose0[3 + k], 1.0);
            at.start(&mut l, V + 3 + k, vel0[3 + k], 3.0 * tau / 8.0);
            l
        });
        Self {
            accel,
            rate_mid,
            theta_mid,
        }
    }

    /// The platform's specific force at a head `head_m` from the {P}
    /// origin and its angular velocity over the block, linearised about
    /// the nominal mid-block attitude `theta_n` and the nominal
    /// accelerations `a_n`: `(force, rate, nominal force)`.
    pub fn felt(
        &self,
        theta_n: &Vector3<f64>,
        a_n: &Vector6<f64>,
        head_m: &Vector3<f64>,
    ) -> ([Lin; 3], [Lin; 3], Vector3<f64>) {
        let eps = 1e-6;
        let rest = Vector3::new(0.0, 0.0, G_M_S2);
        let rot = |t: &Vector3<f64>| Rotation3::from_euler_angles(t.x, t.y, t.z);
        let acc = a_n.fixed_rows::<3>(0).into_owned();
        let acc_ang = a_n.fixed_rows::<3>(3).into_owned();
        let r = rot(theta_n);
        // ∂(R·r)/∂θ for the head, and ∂(Rᵀ·v)/∂θ for the force
        let mut jr = Matrix3::zeros();
        let mut jt = Matrix3::zeros();
        let push = acc + rest;
        for c in 0..3 {
            let (mut tp, mut tn) = (*theta_n, *theta_n);
            tp[c] += eps;
            tn[c] -= eps;
            jr.set_column(c, &((rot(&tp) * head_m - rot(&tn) * head_m) / (2.0 * eps)));
            let df = (rot(&tp).transpose() * push - rot(&tn).transpose() * push) / (2.0 * eps);
            jt.set_column(c, &df);
        }
        let rt = r.transpose();
        let rt_jr = rt * jr;
        let f_bar = rt * (push + jr * acc_ang);
        let omega_map = rt * euler_rate_matrix(theta_n);
        let mut force = [Lin::constant(0.0); 3];
        let mut omega = [Lin::constant(0.0); 3];
        for k in 0..3 {
            let mut c = f_bar[k];
            for l in 0..3 {
                c -= rt[(k, l)] * acc[l] + rt_jr[(k, l)] * acc_ang[l] + jt[(k, l)] * theta_n[l];
            }
            force[k].c = c;
            for l in 0..3 {
                force[k].add(rt[(k, l)], &self.accel[l]);
                force[k].add(rt_jr[(k, l)], &self.accel[3 + l]);
                force[k].add(jt[(k, l)], &self.theta_mid[l]);
                omega[k].add(omega_map[(k, l)], &self.rate_mid[l]);
            }
        }
        (force, omega, f_bar)
    }
}

/// The nominal attitude at the middle of a block `tau` long that starts
/// at `pose_n`, `vel_n` and holds the accelerations `a_n`: where the
/// block's force is linearised.
pub(super) fn mid_attitude(
    pose_n: &Vector6<f64>,
    vel_n: &Vector6<f64>,
    a_n: &Vector6<f64>,
    tau: f64,
) -> Vector3<f64> {
    Vector3::from_fn(|k, _| pose_n[3 + k] + vel_n[3 + k] * tau / 2.0 + a_n[3 + k] * tau * tau / 8.0)
}

/// Leg coordinates at `pose` (from `model`'s home); `None` where out of reach.
pub(super) fn legs_at(model: &Model, data: &mut Data, pose: &Vector6<f64>) -> Option<[f64; 6]> {
    let home = model.home();
    let p = Pose::from_rpy(
        home.position_m + pose.fixed_rows::<3>(0),
        home.rpy_rad() + pose.fixed_rows::<3>(3),
    );
    inverse_position(model, data, &p).ok()?;
    Some(std::array::from_fn(|i| data.q_m[i]))
}

/// The legs at `pose` and their Jacobian by central differences of the
/// inverse kinematics (any leg: lengths or slider positions); `None`
/// where out of reach.
pub(super) fn legs_linearised(
    model: &Model,
    data: &mut Data,
    pose: &Vector6<f64>,
) -> Option<([f64; 6], [[f64; 6]; 6])> {
    let eps = 1e-6;
    let q = legs_at(model, data, pose)?;
    let mut jac = [[0.0; 6]; 6];
    for d in 0..6 {
        let (mut pp, mut pn) = (*pose, *pose);
        pp[d] += eps;
        pn[d] -= eps;
        let (qa, qb) = (legs_at(model, data, &pp)?, legs_at(model, data, &pn)?);
        for i in 0..6 {
            jac[i][d] = (qa[i] - qb[i]) / (2.0 * eps);
        }
    }
    Some((q, jac))
}
