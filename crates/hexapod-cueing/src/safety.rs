//! The safety layer between a cueing law and the platform, so that no law,
//! however tuned and whatever the vehicle does, can command the legs past
//! their limits or faster than the drives can stop them.
//!
//! A cue passes untouched while the piece of reference it makes (the
//! quintic from the last knot, checked at four points) is *admissible*:
//! every actuator at least the margin inside its stroke; every leg able to
//! stop before the margin, braking at `a_brake` after one more step at its
//! rate and acceleration; the platform able to come to rest, all legs
//! braking together, inside the strokes and no more than
//! [`CONDITION_ROOM`]·[`condition_limit`] conditioned (the parallel
//! singularities are walls no joint's room shows); the rates alone
//! (gravity, velocity products, friction) asking at most 30 % of any
//! drive's peak force, so that braking has the rest; and the whole motion
//! at most 70 % (the other 30 % left to the controller's feedback), by the
//! inverse dynamics with friction. `a_brake` is half the joint acceleration
//! every actuator can give at once within half its drive's peak at home,
//! whatever the signs (`analysis::sizing::joint_acceleration_capacity_m_s2`).
//!
//! The first cue that is not admissible makes the layer *govern*: the
//! reference becomes the state of a double integrator, its acceleration
//! linear over each step (so the quintic piece is exactly that cubic), that
//! tracks the cue drawn toward home by the largest factor keeping its pose
//! inside the strokes and within [`condition_limit`]. The tracking
//! acceleration is scaled until no drive is asked past 70 %; where that
//! piece would leave a leg unable to stop, it is blended with the hardest
//! braking the drives allow (every leg at once, in joint space, up to 90 %
//! of the peak) as far as keeps them all able to; where nothing does, the
//! braking alone; and only where even that crosses a stroke's margin
//! within the step, a hold. The state starts where the last admissible cue
//! was, so the reference stays continuous in position and rate; the layer
//! lets the law's cues through again once the state has rejoined one.
//!
//! Home must itself be inside by the margin. Nothing here allocates.

use hexapod_core::analysis::sizing::joint_acceleration_capacity_m_s2;
use hexapod_core::dynamics;
use hexapod_core::kinematics::{self, inverse_position};
use hexapod_core::math::hermite::hermite5;
use hexapod_core::math::so3::{euler_rate_matrix, euler_rate_matrix_derivative};
use hexapod_core::pose::{motion_from_coordinates, split, stack};
use hexapod_core::{Data, DynamicsError, FrictionMode, Model, Pose};
use nalgebra::{Vector3, Vector6};

use super::cue::Cue;

/// How far inside its stroke every actuator's reference is kept [m]: 10 mm
/// for the actuator itself, and 5 mm for the controller's tracking.
pub const SAFETY_MARGIN_M: f64 = 0.015;

/// Bisection steps of the pose's factor: to 2⁻³⁰.
const STEPS: usize = 30;

/// Bisection steps of the governor's scalings: to 2⁻¹².
const GOVERNOR_STEPS: usize = 12;

/// Where a piece of reference between two knots is checked, as shares of
/// the step: the controller follows the quintic piece, not only its ends.
const PIECE_POINTS: [f64; 4] = [0.25, 0.5, 0.75, 1.0];

/// Share of each drive's peak force the reference may ask [-].
pub const FORCE_SHARE: f64 = 0.7;

/// Share of the joint acceleration capacity within [`CAPACITY_SHARE`] that
/// the braking bound counts on [-]: the governor brakes twice as hard, so
/// the bound keeps room for the step's discreteness and for the mass
/// matrix's change away from home.
const BRAKING_SHARE: f64 = 0.5;

/// Share of each drive's peak force that braking a leg toward its margin
/// may ask [-]: stopping in time comes before most of the controller's
/// headroom.
const BRAKING_FORCE_SHARE: f64 = 0.9;

/// Share of each drive's peak force that the motion's rates alone may ask
/// (gravity, the velocity products, friction) [-]: the rest of
/// [`BRAKING_FORCE_SHARE`] is what braking counts on, so a reference
/// spinning too fast to be stopped is as inadmissible as one too close.
const COAST_SHARE: f64 = 0.3;

/// Share of each drive's peak force the braking bound's deceleration is
/// made from [-]: the capacity within it, at rest at home, is twice the
/// bound's deceleration, and it fits in what braking has beside coasting.
const CAPACITY_SHARE: f64 = 0.5;

/// The governor's tracking of the drawn cue: natural frequency `ω·h` per
/// step and damping ratio (critically damped, a quarter of the law's rate).
const TRACKING_OMEGA_STEPS: f64 = 0.25;

/// The state error under which the governed reference has rejoined the cue
/// [m or rad, and per second]: a jump this small at the hand-over moves the
/// interpolated acceleration by well under 0.01 m/s².
const REJOIN: (f64, f64) = (1e-7, 1e-6);

/// How much worse conditioned than home the reference may take the
/// platform [-]: the Jacobian's scaled condition number at most this many
/// times home's, so that it keeps away from the parallel singularities,
/// where the forces any motion asks grow without bound (the shipped cues
/// stay under twice home's).
pub const CONDITION_FACTOR: f64 = 2.0;

/// How far past [`condition_limit`] the governed reference may go while
/// it brakes toward a target within it [-].
const CONDITION_ROOM: f64 = 1.5;

/// The largest condition number the reference may reach on `model`
/// ([`CONDITION_FACTOR`] times home's) [-].
pub fn condition_limit(model: &Model, data: &mut Data) -> f64 {
    match inverse_position(model, data, model.home()) {
        Ok(_) => CONDITION_FACTOR * kinematics::condition_number(model, data),
        Err(_) => f64::INFINITY,
    }
}

/// Whether every actuator is `margin_m` inside its stroke at home's pose
/// coordinates plus `offset`, the platform no worse conditioned than
/// `condition_max`.
fn fits(
    model: &Model,
    data: &mut Data,
    offset: &Vector6<f64>,
    (margin_m, condition_max): (f64, f64),
) -> bool {
    let pose = Pose::from_coordinates(&(model.home().coordinates() + offset));
    inverse_position(model, data, &pose).is_ok()
        && model
            .legs()
            .iter()
            .enumerate()
            .all(|(i, leg)| leg.range.margin_m(data.q_m[i]) >= margin_m)
        && kinematics::condition_number(model, data) <= condition_max
}

/// The largest factor in [0, 1] by which `cue`'s pose keeps every
/// actuator `margin_m` inside its stroke and the platform within
/// [`condition_limit`] (1 when the cue already does).
pub fn factor(model: &Model, data: &mut Data, cue: &Cue, margin_m: f64) -> f64 {
    let limits = (margin_m, condition_limit(model, data));
    factor_within(model, data, cue, limits)
}

/// [`factor`] for limits `(margin [m], condition number)` known.
fn factor_within(model: &Model, data: &mut Data, cue: &Cue, limits: (f64, f64)) -> f64 {
    let offset = stack(&cue.position_m, &cue.rpy_rad);
    if fits(model, data, &offset, limits) {
        return 1.0;
    }
    let (mut inside, mut outside) = (0.0, 1.0);
    for _ in 0..STEPS {
        let mid = 0.5 * (inside + outside);
        if fits(model, data, &(offset * mid), limits) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

/// A pose offset from home with its rate and acceleration, stacked
/// `[x, y, z, roll, pitch, yaw]` [m, rad, and per second, per second²].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Motion {
    x: Vector6<f64>,
    v: Vector6<f64>,
    a: Vector6<f64>,
}

impl Motion {
    fn of(cue: &Cue) -> Self {
        Self {
            x: stack(&cue.position_m, &cue.rpy_rad),
            v: stack(&cue.velocity_m_s, &cue.rpy_rate_rad_s),
            a: stack(&cue.acceleration_m_s2, &cue.rpy_accel_rad_s2),
        }
    }

    fn knot(&self) -> [Vector6<f64>; 3] {
        [self.x, self.v, self.a]
    }

    fn cue(&self, tilt_rate_rad_s: [f64; 2]) -> Cue {
        let part = |w: &Vector6<f64>, r: usize| Vector3::new(w[r], w[r + 1], w[r + 2]);
        Cue {
            position_m: part(&self.x, 0),
            velocity_m_s: part(&self.v, 0),
            acceleration_m_s2: part(&self.a, 0),
            rpy_rad: part(&self.x, 3),
            rpy_rate_rad_s: part(&self.v, 3),
            rpy_accel_rad_s2: part(&self.a, 3),
            tilt_rate_rad_s,
        }
    }
}

/// What the checks found along a piece of reference.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Check {
    /// Every actuator inside its stroke by the margin.
    inside: bool,
    /// And able to stop before the margin.
    can_stop: bool,
    /// The largest actuator force as a share of its drive's peak [-].
    load: f64,
}

impl Check {
    const BROKEN: Check = Check {
        inside: false,
        can_stop: false,
        load: f64::INFINITY,
    };

    fn admissible(&self) -> bool {
        self.inside && self.can_stop && self.load <= FORCE_SHARE
    }

    fn and(self, other: Check) -> Check {
        Check {
            inside: self.inside && other.inside,
            can_stop: self.can_stop && other.can_stop,
            load: self.load.max(other.load),
        }
    }
}

/// The safety layer of one run, stepped with the law at its rate.
#[derive(Debug, Clone)]
pub struct SafetyLayer {
    margin_m: f64,
    h_s: f64,
    /// The deceleration the braking bound counts on [m/s²].
    brake_m_s2: f64,
    /// The largest condition number of the Jacobian allowed [-].
    condition_max: f64,
    /// The last knot given (the governed state, or the last cue passed).
    last: Motion,
    governing: bool,
}

impl SafetyLayer {
    /// A layer keeping `margin_m` for a law stepped every `h_s` seconds on
    /// `model`, its braking from the drives at home; fails where home is
    /// singular.
    pub fn new(model: &Model, margin_m: f64, h_s: f64) -> Result<Self, DynamicsError> {
        let mut data = model.make_data();
        let capacity =
            joint_acceleration_capacity_m_s2(model, &mut data, model.home(), CAPACITY_SHARE)?;
        let zero = Vector6::zeros();
        Ok(Self {
            margin_m,
            h_s,
            brake_m_s2: BRAKING_SHARE * capacity,
            condition_max: condition_limit(model, &mut data),
            last: Motion {
                x: zero,
                v: zero,
                a: zero,
            },
            governing: false,
        })
    }

    /// The deceleration the braking bound counts on [m/s²].
    pub fn brake_m_s2(&self) -> f64 {
        self.brake_m_s2
    }

    /// Whether the layer is governing the reference (its last knot was not
    /// the law's cue).
    pub fn governing(&self) -> bool {
        self.governing
    }

    /// `cue` as the platform may follow it; `None` when it passes untouched.
    pub fn apply(&mut self, model: &Model, data: &mut Data, cue: &Cue) -> Option<Cue> {
        let wanted = Motion::of(cue);
        if !self.governing {
            if self.piece(model, data, &wanted).admissible() {
                self.last = wanted;
                return None;
            }
            self.governing = true;
        }
        let f = factor_within(model, data, cue, (self.margin_m, self.condition_max));
        let next = self.govern(model, data, f, &wanted);
        // rejoined: the next cue is judged afresh from the law's own
        if (next.x - wanted.x).amax() <= REJOIN.0
            && (next.v - wanted.v).amax() <= REJOIN.1
            && self.piece(model, data, &wanted).admissible()
        {
            self.governing = false;
            self.last = wanted;
        } else {
            self.last = next;
        }
        Some(next.cue(cue.tilt_rate_rad_s.map(|r| r * f)))
    }

    /// One step of the governed reference toward the cue `wanted` drawn
    /// inside by `f`, in the order of the module's description: tracking,
    /// the blend with braking, braking, and a hold as the last resort.
    fn govern(&self, model: &Model, data: &mut Data, f: f64, wanted: &Motion) -> Motion {
        let h = self.h_s;
        let (x, v) = (self.last.x, self.last.v);
        let omega = TRACKING_OMEGA_STEPS / h;
        let track = wanted.a * f
            + (wanted.x * f - x) * (omega * omega)
            + (wanted.v * f - v) * (2.0 * omega);
        // the acceleration moves linearly from the last knot's to the next
        // one's over the step, so the quintic piece between the knots is
        // exactly this cubic (no overshoot between the points checked)
        let a0 = self.last.a;
        let step = |a: Vector6<f64>| Motion {
            x: x + v * h + (a0 / 3.0 + a / 6.0) * (h * h),
            v: v + (a0 + a) * (0.5 * h),
            a,
        };
        // `a` scaled down until no drive is asked past `share` of its peak
        let within = |a: Vector6<f64>, share: f64, data: &mut Data| {
            a * largest(|s| self.piece(model, data, &step(a * s)).load <= share)
        };
        let go = within(track, FORCE_SHARE, data);
        let going = self.piece(model, data, &step(go));
        if going.inside && going.can_stop {
            return step(go);
        }
        let Some(hardest) = self.braking(model, data, &x, &v) else {
            return if going.inside { step(go) } else { self.hold(x) };
        };
        let brake = within(hardest, BRAKING_FORCE_SHARE, data);
        let braking = self.piece(model, data, &step(brake));
        if braking.inside && braking.can_stop {
            // as much of the tracking as still lets every leg stop
            let l = largest(|l| {
                let c = self.piece(model, data, &step(go * l + brake * (1.0 - l)));
                c.inside && c.can_stop
            });
            return step(go * l + brake * (1.0 - l));
        }
        if braking.inside {
            step(brake)
        } else if going.inside {
            step(go)
        } else {
            self.hold(x)
        }
    }

    /// The pose acceleration that brakes every leg at once, each at
    /// `min(|q̇ᵢ|/h, 2·a_brake)` against its rate (twice what the braking
    /// bound counts on, so that a state inside the bound stays inside it),
    /// whatever the others do: the joint accelerations taken back to the
    /// pose through the Jacobian, less the part the rates give alone.
    /// `None` where the state has no kinematics.
    fn braking(
        &self,
        model: &Model,
        data: &mut Data,
        x: &Vector6<f64>,
        v: &Vector6<f64>,
    ) -> Option<Vector6<f64>> {
        let none = Vector6::zeros();
        let coordinates = model.home().coordinates() + x;
        let (pose, twist, _) = motion_from_coordinates(&coordinates, v, &none);
        kinematics::inverse(model, data, &pose, &twist, &none).ok()?;
        let hardest = 2.0 * self.brake_m_s2;
        let wanted = Vector6::from_fn(|i, _| {
            let qd = data.qd_m_s[i];
            -qd.signum() * (qd.abs() / self.h_s).min(hardest)
        });
        // J·[a; α] = q̈ − q̈(rates alone), then rpy'' = E⁻¹·(α − Ė·rpy')
        let accel = data.jacobian.lu().solve(&(wanted - data.qdd_m_s2))?;
        let (rpy, rate) = (split(&coordinates).1, split(v).1);
        let alpha = split(&accel).1 - euler_rate_matrix_derivative(&rpy, &rate) * rate;
        let rpy_accel = euler_rate_matrix(&rpy).lu().solve(&alpha)?;
        let a = stack(&Vector3::new(accel[0], accel[1], accel[2]), &rpy_accel);
        a.iter().all(|x| x.is_finite()).then_some(a)
    }

    /// The reference held still where it is: the last resort, when even
    /// the hardest braking would cross the margin within the step.
    fn hold(&self, x: Vector6<f64>) -> Motion {
        Motion {
            x,
            v: Vector6::zeros(),
            a: Vector6::zeros(),
        }
    }

    /// The checks along the quintic piece from the last knot to `to`.
    fn piece(&self, model: &Model, data: &mut Data, to: &Motion) -> Check {
        let (k0, k1) = (self.last.knot(), to.knot());
        PIECE_POINTS.iter().fold(
            Check {
                inside: true,
                can_stop: true,
                load: 0.0,
            },
            |c, &s| {
                let (x, v, a) = hermite5(&k0, &k1, self.h_s, s);
                c.and(self.check(model, data, &Motion { x, v, a }))
            },
        )
    }

    /// The checks at one motion: the pose inside by the margin, each leg
    /// able to stop before it, and the forces the motion asks of the drives.
    fn check(&self, model: &Model, data: &mut Data, m: &Motion) -> Check {
        if !m.x.iter().chain(&m.v).chain(&m.a).all(|x| x.is_finite()) {
            return Check::BROKEN;
        }
        let (pose, twist, accel) =
            motion_from_coordinates(&(model.home().coordinates() + m.x), &m.v, &m.a);
        let none = Vector6::zeros();
        let mut forces = |accel: &Vector6<f64>| {
            dynamics::inverse(
                model,
                data,
                &pose,
                &twist,
                accel,
                &none,
                FrictionMode::Included,
            )
            .copied()
        };
        let (Ok(coasting), Ok(forces)) = (forces(&none), forces(&accel)) else {
            return Check::BROKEN;
        };
        let mut check = Check {
            inside: true,
            can_stop: true,
            load: 0.0,
        };
        for (i, leg) in model.legs().iter().enumerate() {
            let (q, qd, qdd) = (data.q_m[i], data.qd_m_s[i], data.qdd_m_s2[i]);
            // the room ahead of the leg in the direction it moves (or is
            // pushed), and the way it needs to stop: a step at its rate and
            // acceleration (the next knot takes a step to change them), then
            // braking at the bound's deceleration
            let toward = if qd != 0.0 { qd.signum() } else { qdd.signum() };
            let ahead = if toward > 0.0 {
                leg.range.max_m - q
            } else {
                q - leg.range.min_m
            } - self.margin_m;
            let (speed, push) = (qd.abs(), (qdd * toward).max(0.0));
            let h = self.h_s;
            let end = speed + push * h;
            let stop = speed * h + 0.5 * push * h * h + end * end / (2.0 * self.brake_m_s2);
            check.inside &= leg.range.margin_m(q) >= self.margin_m;
            check.can_stop &=
                stop <= ahead && coasting[i].abs() <= COAST_SHARE * leg.drive.peak_force_n();
            check.load = check.load.max(forces[i].abs() / leg.drive.peak_force_n());
        }
        // where the platform comes to rest braking all legs together, each
        // at most at the bound's deceleration: inside the strokes and away
        // from the singularities too, which no joint's room shows (the
        // target is kept within the condition limit; the reference, braking
        // toward it, within CONDITION_ROOM times it)
        let fastest = data.qd_m_s.amax();
        if check.can_stop && fastest > 0.0 {
            let coast_s = self.h_s + 0.5 * fastest / self.brake_m_s2;
            let limits = (self.margin_m, CONDITION_ROOM * self.condition_max);
            check.can_stop = fits(model, data, &(m.x + m.v * coast_s), limits);
        }
        if check.load.is_finite() {
            check
        } else {
            Check::BROKEN
        }
    }
}

/// The largest `s` in [0, 1] for which `ok` holds, by bisection from 0
/// (taken to hold there) when 1 does not.
fn largest(mut ok: impl FnMut(f64) -> bool) -> f64 {
    if ok(1.0) {
        return 1.0;
    }
    let (mut yes, mut no) = (0.0, 1.0);
    for _ in 0..GOVERNOR_STEPS {
        let mid = 0.5 * (yes + no);
        if ok(mid) {
            yes = mid;
        } else {
            no = mid;
        }
    }
    yes
}
