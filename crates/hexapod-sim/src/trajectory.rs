//! Reference trajectories in pose coordinates `x = [x, y, z, roll, pitch, yaw]`
//! [m, rad] (Z-Y-X Euler angles), with analytic first and second derivatives.
//! A trajectory is a base pose plus a sum of components, each an offset in
//! those six coordinates.

use std::f64::consts::TAU;

use hexapod_core::math::hermite::hermite5;
use nalgebra::Vector6;

/// Position, velocity and acceleration in pose coordinates.
pub type Sample = (Vector6<f64>, Vector6<f64>, Vector6<f64>);

/// The plane a circle lies in, by the two axes of {B} it spans.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// x then y.
    Xy,
    /// x then z.
    Xz,
    /// y then z.
    Yz,
}

impl Plane {
    fn axes(self) -> (usize, usize) {
        match self {
            Plane::Xy => (0, 1),
            Plane::Xz => (0, 2),
            Plane::Yz => (1, 2),
        }
    }
}

/// A time window `[start, end]` [s] with quintic ramps of `ramp_s` [s] in
/// and out: a windowed term is `S(t)·term(t − start)`, its envelope `S` rising
/// from 0 to 1 over the first `ramp_s` along `10τ³ − 15τ⁴ + 6τ⁵` and falling
/// back over the last, zero outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start [s].
    pub start_s: f64,
    /// End [s].
    pub end_s: f64,
    /// Ramp at each end [s] (at most half the window).
    pub ramp_s: f64,
}

impl Window {
    /// The envelope and its first two derivatives at `t` [s].
    fn envelope(&self, t: f64) -> (f64, f64, f64) {
        if t <= self.start_s || t >= self.end_s {
            return (0.0, 0.0, 0.0);
        }
        let r = self.ramp_s;
        let smooth = |u: f64| {
            let tau = u / r;
            (
                tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau),
                30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / r,
                60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (r * r),
            )
        };
        if r > 0.0 && t < self.start_s + r {
            smooth(t - self.start_s)
        } else if r > 0.0 && t > self.end_s - r {
            let (e, de, dde) = smooth(self.end_s - t);
            (e, -de, dde)
        } else {
            (1.0, 0.0, 0.0)
        }
    }
}

/// One term of a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub enum Component {
    /// `A ⊙ sin(ωt + φ)` per coordinate, `ω = 2π/period` (Wu & Gu's
    /// `[a sin ωt … b sin ωt]`).
    Sine {
        /// Amplitude per coordinate [m, rad].
        amplitude: Vector6<f64>,
        /// Period [s].
        period_s: f64,
        /// Phase per coordinate [rad].
        phase_rad: Vector6<f64>,
        /// Where the term lives: everywhere, or inside a window with ramps.
        window: Option<Window>,
    },
    /// A circle of `radius_m` in `plane`, once per `period_s`, that passes
    /// through the base pose at t = 0: `r(cos(θ + φ) − cos φ, sin(θ + φ) − sin φ)`.
    /// The angle `θ(t)` stays 0 until `start_s`, then its rate rises from 0 to
    /// `ω = 2π/period` over `ramp_s` along the quintic smoothstep (so the
    /// acceleration is continuous), then stays `ω`; with both 0, `θ = ωt`.
    Circle {
        /// Radius [m].
        radius_m: f64,
        /// Time for one turn at full speed [s].
        period_s: f64,
        /// Plane of the circle.
        plane: Plane,
        /// Angle on the circle at t = 0 [rad].
        phase_rad: f64,
        /// Time at rest before the circle starts [s].
        start_s: f64,
        /// Time the rate takes to reach `ω` [s].
        ramp_s: f64,
    },
    /// A smooth step: `offset · s(τ)` with the quintic `s = 10τ³ − 15τ⁴ + 6τ⁵`,
    /// `τ = (t − start)/duration` clamped to [0, 1]; zero velocity and
    /// acceleration at both ends.
    Step {
        /// Total displacement [m, rad].
        offset: Vector6<f64>,
        /// When the step begins [s].
        start_s: f64,
        /// How long it takes [s].
        duration_s: f64,
    },
    /// A constant offset (regulation about a pose off the base).
    Constant {
        /// Offset [m, rad].
        offset: Vector6<f64>,
    },
    /// Knots every `step_s` from `start_s` of an offset with its rate and
    /// acceleration (a cueing law's output at its own rate), joined by
    /// quintic Hermite pieces: position, velocity and acceleration are
    /// continuous and equal the knots' at the knots. Before the first knot
    /// the first holds, after the last the last (at rest).
    Sampled {
        /// Time of the first knot [s].
        start_s: f64,
        /// Time between knots [s].
        step_s: f64,
        /// The knots: offset [m, rad], rate, acceleration.
        knots: Vec<[Vector6<f64>; 3]>,
    },
}

/// Knots `[x, ẋ, ẍ]` every `step_s` [s] from `start_s` [s], joined by
/// quintic Hermite pieces, at `t` [s]: the first knot's pose (at rest)
/// before them, the last's after. Allocates nothing.
pub fn sampled(knots: &[[Vector6<f64>; 3]], start_s: f64, step_s: f64, t: f64) -> Sample {
    let z = Vector6::zeros();
    let Some(last) = knots.last() else {
        return (z, z, z);
    };
    let u = (t - start_s) / step_s;
    if u <= 0.0 {
        return (knots[0][0], z, z);
    }
    let k = u.floor() as usize;
    if k + 1 >= knots.len() {
        return (last[0], z, z);
    }
    hermite5(&knots[k], &knots[k + 1], step_s, u - k as f64)
}

impl Component {
    /// This term's offset and its derivatives at `t` [s].
    pub fn evaluate(&self, t: f64) -> Sample {
        let z = Vector6::zeros();
        match self {
            Component::Sine {
                amplitude,
                period_s,
                phase_rad,
                window,
            } => {
                let w = TAU / period_s;
                let (local, (e, de, dde)) = match window {
                    None => (t, (1.0, 0.0, 0.0)),
                    Some(win) => (t - win.start_s, win.envelope(t)),
                };
                if e == 0.0 && de == 0.0 && dde == 0.0 {
                    return (z, z, z);
                }
                let mut s = Vector6::zeros();
                let mut c = Vector6::zeros();
                for i in 0..6 {
                    (s[i], c[i]) = (w * local + phase_rad[i]).sin_cos();
                }
                let x = amplitude.component_mul(&s);
                let v = amplitude.component_mul(&c) * w;
                let a = -x * (w * w);
                // the product rule on envelope × sine
                (x * e, v * e + x * de, a * e + v * (2.0 * de) + x * dde)
            }
            Component::Circle {
                radius_m,
                period_s,
                plane,
                phase_rad,
                start_s,
                ramp_s,
            } => {
                let w = TAU / period_s;
                let (th, w, dw) = if *start_s == 0.0 && *ramp_s == 0.0 {
                    (w * t, w, 0.0)
                } else {
                    ramped_angle(w, t - start_s, *ramp_s)
                };
                let (a, b) = plane.axes();
                let (s, c) = (th + phase_rad).sin_cos();
                let (s0, c0) = phase_rad.sin_cos();
                let (mut x, mut v, mut acc) = (z, z, z);
                x[a] = radius_m * (c - c0);
                x[b] = radius_m * (s - s0);
                v[a] = -radius_m * w * s;
                v[b] = radius_m * w * c;
                acc[a] = -radius_m * (w * w * c + dw * s);
                acc[b] = radius_m * (dw * c - w * w * s);
                (x, v, acc)
            }
            Component::Step {
                offset,
                start_s,
                duration_s,
            } => {
                let tau = (t - start_s) / duration_s;
                if tau <= 0.0 {
                    (z, z, z)
                } else if tau >= 1.0 {
                    (*offset, z, z)
                } else {
                    let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
                    let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration_s;
                    let dds =
                        60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (duration_s * duration_s);
                    (offset * s, offset * ds, offset * dds)
                }
            }
            Component::Constant { offset } => (*offset, z, z),
            Component::Sampled {
                start_s,
                step_s,
                knots,
            } => sampled(knots, *start_s, *step_s, t),
        }
    }
}

/// The angle [rad], its rate [rad/s] and acceleration [rad/s²] at time `u`
/// [s] after the start of a rate that rises from 0 to `w` over `ramp` [s]
/// as `w·S(u/ramp)`, `S(τ) = 10τ³ − 15τ⁴ + 6τ⁵`: the angle is
/// `w·ramp·(5τ⁴/2 − 3τ⁵ + τ⁶)` during the ramp and gains `w·ramp/2` over it.
fn ramped_angle(w: f64, u: f64, ramp: f64) -> (f64, f64, f64) {
    if u >= ramp && u >= 0.0 {
        (w * (u - 0.5 * ramp), w, 0.0)
    } else if u <= 0.0 {
        (0.0, 0.0, 0.0)
    } else {
        let tau = u / ramp;
        let t2 = tau * tau;
        let angle = w * ramp * t2 * t2 * (2.5 - 3.0 * tau + t2);
        let rate = w * t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2);
        let accel = w * 30.0 * t2 * (1.0 - tau) * (1.0 - tau) / ramp;
        (angle, rate, accel)
    }
}

/// A base pose plus a sum of components.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Base pose coordinates [m, rad].
    pub base: Vector6<f64>,
    /// The terms added to it.
    pub components: Vec<Component>,
}

impl Trajectory {
    /// Pose coordinates and their derivatives at `t` [s]. Allocates nothing.
    pub fn evaluate(&self, t: f64) -> Sample {
        let mut out = (self.base, Vector6::zeros(), Vector6::zeros());
        for c in &self.components {
            let (x, v, a) = c.evaluate(t);
            out.0 += x;
            out.1 += v;
            out.2 += a;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of position and velocity against the analytic
    /// derivatives (h = 1e-5: truncation ~h²·|x'''| ≈ 1e-8, round-off ~1e-11).
    #[test]
    fn derivatives_match_central_differences() {
        let traj = Trajectory {
            base: Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            components: vec![
                Component::Sine {
                    amplitude: Vector6::new(0.1, 0.1, 0.1, 0.2, 0.2, 0.2),
                    period_s: 1.0,
                    phase_rad: Vector6::new(0.0, 0.3, 0.0, 1.0, 0.0, 0.0),
                    window: None,
                },
                Component::Sine {
                    amplitude: Vector6::new(0.05, 0.0, 0.02, 0.1, 0.0, 0.0),
                    period_s: 0.7,
                    phase_rad: Vector6::zeros(),
                    window: Some(Window {
                        start_s: 0.2,
                        end_s: 2.2,
                        ramp_s: 0.5,
                    }),
                },
                Component::Circle {
                    radius_m: 0.1,
                    period_s: 10.0,
                    plane: Plane::Xz,
                    phase_rad: 0.4,
                    start_s: 0.0,
                    ramp_s: 0.0,
                },
                Component::Circle {
                    radius_m: 0.15,
                    period_s: 3.0,
                    plane: Plane::Xy,
                    phase_rad: 0.0,
                    start_s: 0.3,
                    ramp_s: 1.5,
                },
                Component::Step {
                    offset: Vector6::new(0.05, 0.0, -0.02, 0.0, 0.1, 0.0),
                    start_s: 0.2,
                    duration_s: 0.5,
                },
                Component::Constant {
                    offset: Vector6::new(0.0, 0.01, 0.0, 0.0, 0.0, 0.02),
                },
            ],
        };
        let h = 1e-5;
        for &t in &[0.0, 0.31, 0.45, 0.9, 1.2, 1.75, 1.95, 2.5] {
            let (_, v, a) = traj.evaluate(t);
            let (xp, vp, _) = traj.evaluate(t + h);
            let (xm, vm, _) = traj.evaluate(t - h);
            assert!(((xp - xm) / (2.0 * h) - v).amax() < 1e-6, "t = {t}");
            assert!(((vp - vm) / (2.0 * h) - a).amax() < 1e-5, "t = {t}");
        }
        // the circles pass through the base at t = 0
        for circle in &traj.components[2..4] {
            assert!(circle.evaluate(0.0).0.amax() < 1e-15);
        }
    }

    /// The ramped circle rests until its start, reaches full rate at the end
    /// of the ramp with the angle `ω·ramp/2` behind an unramped one, and its
    /// angle is continuous with its rate there.
    #[test]
    fn ramped_circle_starts_at_rest_and_joins_the_full_rate() {
        let w = TAU / 10.0;
        assert_eq!(ramped_angle(w, -0.1, 2.0), (0.0, 0.0, 0.0));
        let (th, rate, acc) = ramped_angle(w, 2.0 - 1e-12, 2.0);
        assert!((th - w).abs() < 1e-10 && (rate - w).abs() < 1e-10 && acc.abs() < 1e-9);
        let (th, rate, acc) = ramped_angle(w, 5.0, 2.0);
        assert!((th - w * 4.0).abs() < 1e-15 && rate == w && acc == 0.0);
        // the rate is the derivative of the angle inside the ramp
        let h = 1e-6;
        for u in [0.1, 0.7, 1.3, 1.9] {
            let d = (ramped_angle(w, u + h, 2.0).0 - ramped_angle(w, u - h, 2.0).0) / (2.0 * h);
            assert!((d - ramped_angle(w, u, 2.0).1).abs() < 1e-9, "u = {u}");
        }
    }

    /// Sampled knots: the pieces pass through each knot with its rate and
    /// acceleration, and their analytic derivatives match central
    /// differences between knots.
    #[test]
    fn sampled_knots_are_joined_smoothly() {
        let f = |t: f64| {
            let x = Vector6::from_fn(|i, _| (0.7 * t + i as f64).sin() * 0.1);
            let v = Vector6::from_fn(|i, _| (0.7 * t + i as f64).cos() * 0.07);
            let a = Vector6::from_fn(|i, _| -(0.7 * t + i as f64).sin() * 0.049);
            [x, v, a]
        };
        let step = 0.01;
        let c = Component::Sampled {
            start_s: 0.0,
            step_s: step,
            knots: (0..200).map(|k| f(k as f64 * step)).collect(),
        };
        for k in 1..199 {
            let (x, v, a) = c.evaluate(k as f64 * step);
            let [x0, v0, a0] = f(k as f64 * step);
            assert!((x - x0).norm() < 1e-14 && (v - v0).norm() < 1e-13 && (a - a0).norm() < 1e-11);
        }
        let h = 1e-6;
        for t in [0.123, 0.5555, 1.987] {
            let (x, v, a) = c.evaluate(t);
            let (xp, vp, _) = c.evaluate(t + h);
            let (xm, vm, _) = c.evaluate(t - h);
            assert!(((xp - xm) / (2.0 * h) - v).norm() < 1e-7);
            assert!(((vp - vm) / (2.0 * h) - a).norm() < 1e-5);
            // and it is the smooth function it samples, to the pieces' order
            assert!((x - f(t)[0]).norm() < 1e-12);
        }
    }
}
