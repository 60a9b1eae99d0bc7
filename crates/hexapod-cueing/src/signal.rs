//! The vehicle's motion at the pilot's head that a cueing law is given:
//! specific force [m/s²] and angular velocity [rad/s] in the head frame, as
//! a function of time — standard signals by name, or samples read from a
//! CSV file (time, f_x, f_y, f_z, ω_x, ω_y, ω_z) at 50 Hz or faster,
//! linearly interpolated.

use std::path::Path;

use nalgebra::Vector3;

use super::perception::G_M_S2;

/// The vehicle's motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleMotion {
    /// Specific force at the head, head frame [m/s²] (`[0, 0, 9.81]` at rest).
    pub force_m_s2: Vector3<f64>,
    /// Angular velocity of the head, head frame [rad/s].
    pub rate_rad_s: Vector3<f64>,
}

impl VehicleMotion {
    /// At rest, level.
    pub fn rest() -> Self {
        Self {
            force_m_s2: Vector3::new(0.0, 0.0, G_M_S2),
            rate_rad_s: Vector3::zeros(),
        }
    }
}

/// A signal of the vehicle's motion.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// A longitudinal (x) or lateral (y) step of specific force from `at_s`.
    Step {
        /// Which axis: 0 x (surge), 1 y (sway).
        axis: usize,
        /// Its size [m/s²].
        amplitude_m_s2: f64,
        /// When it starts [s].
        at_s: f64,
    },
    /// A trapezoid of surge force: rise, hold, fall, each `ramp_s`/`hold_s` long.
    Trapezoid {
        /// Its height [m/s²].
        amplitude_m_s2: f64,
        /// When the rise starts [s].
        at_s: f64,
        /// The rise and the fall [s].
        ramp_s: f64,
        /// The hold [s].
        hold_s: f64,
    },
    /// A sum of surge sines `Σ aₖ sin(2π fₖ t + φₖ)`.
    Sines {
        /// `(amplitude [m/s²], frequency [Hz], phase [rad])` of each.
        terms: Vec<(f64, f64, f64)>,
    },
    /// An airliner's take-off: the ground roll at 2 m/s² from `at_s` for
    /// 8 s, rotation at 3 °/s nose up for 3 s to 9°, then the climb at that
    /// attitude, gaining speed at 1 m/s² (gravity then gives g·sin 9° of the
    /// surge force).
    Takeoff {
        /// When the roll starts [s].
        at_s: f64,
    },
    /// A coordinated turn at 100 m/s: roll to a 45° bank over 3 s
    /// (smoothstep), hold for 10 s, roll back over 3 s. Coordinated: no
    /// lateral force, the vertical force `g/cos φ`, the turn's rate
    /// `g·tan φ/V` about the vertical, seen in the banked head frame.
    CoordinatedTurn {
        /// When the roll-in starts [s].
        at_s: f64,
    },
    /// A car's double lane change at 20 m/s: one period of a 4 m/s² lateral
    /// sine over 2.5 s out, 2 s straight, the same reversed back; the yaw
    /// rate `a_y/V`.
    LaneChange {
        /// When the first change starts [s].
        at_s: f64,
    },
    /// A car braking from 20 m/s to standstill at 6 m/s², the deceleration
    /// ramping in over 0.3 s; it ends when the car stops.
    Braking {
        /// When the brake is applied [s].
        at_s: f64,
    },
    /// Samples read from a CSV file, interpolated linearly.
    Samples {
        /// Times [s], increasing.
        time_s: Vec<f64>,
        /// The motion at each.
        motion: Vec<VehicleMotion>,
    },
}

/// Why a CSV of vehicle motion could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SignalError {
    /// The file could not be read.
    #[error("cannot read '{path}': {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A line is not what it should be.
    #[error("'{path}' line {line}: {message}")]
    Line {
        /// The file.
        path: std::path::PathBuf,
        /// 1-based.
        line: usize,
        /// What is wrong and what was expected.
        message: String,
    },
}

/// The columns a vehicle-motion CSV has, in order.
pub const CSV_HEADER: [&str; 7] = ["time", "f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];

impl Signal {
    /// Read samples from a CSV file with the header [`CSV_HEADER`]: times
    /// increasing, no sample further than 20 ms (50 Hz) from the last.
    pub fn read_csv(path: &Path) -> Result<Signal, SignalError> {
        let text = std::fs::read_to_string(path).map_err(|source| SignalError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let bad = |line: usize, message: String| SignalError::Line {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        match lines.next() {
            Some((_, head)) => {
                let names: Vec<&str> = head.split(',').map(str::trim).collect();
                if names != CSV_HEADER {
                    return Err(bad(
                        1,
                        format!("header `{head}`: expected `{}`", CSV_HEADER.join(",")),
                    ));
                }
            }
            None => {
                return Err(bad(
                    1,
                    "an empty file: expected a header and samples".into(),
                ))
            }
        }
        let (mut time_s, mut motion) = (Vec::new(), Vec::new());
        for (k, line) in lines {
            let n = k + 1;
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != 7 {
                return Err(bad(n, format!("{} values: expected seven", cells.len())));
            }
            let mut v = [0.0; 7];
            for (c, cell) in cells.iter().enumerate() {
                let column = CSV_HEADER[c];
                let x = cell
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        bad(
                            n,
                            format!(
                                "column {} (`{column}`) = `{cell}`: expected a finite number",
                                c + 1
                            ),
                        )
                    })?;
                // the same plausible range as the keys of the unit
                let unit_key = match c {
                    0 => "_s",
                    1..=3 => "_m_s2",
                    _ => "_rad_s",
                };
                if let Some(expected) = hexapod_core::input::implausible(unit_key, x) {
                    return Err(bad(
                        n,
                        format!("column {} (`{column}`) = {x:e}: expected {expected}", c + 1),
                    ));
                }
                v[c] = x;
            }
            if let Some(&last) = time_s.last() {
                if v[0] <= last {
                    return Err(bad(
                        n,
                        format!("time {} after {last}: expected times increasing", v[0]),
                    ));
                }
                if v[0] - last > 0.02 + 1e-12 {
                    return Err(bad(
                        n,
                        format!(
                            "{:.4} s after the last sample: expected 50 Hz or faster",
                            v[0] - last
                        ),
                    ));
                }
            }
            time_s.push(v[0]);
            motion.push(VehicleMotion {
                force_m_s2: Vector3::new(v[1], v[2], v[3]),
                rate_rad_s: Vector3::new(v[4], v[5], v[6]),
            });
        }
        if time_s.len() < 2 {
            return Err(bad(1, "fewer than two samples".into()));
        }
        Ok(Signal::Samples { time_s, motion })
    }

    /// The motion at `t_s` (before the first sample or after the last, the
    /// nearest sample's).
    pub fn at(&self, t_s: f64) -> VehicleMotion {
        let mut m = VehicleMotion::rest();
        match self {
            Signal::Step {
                axis,
                amplitude_m_s2,
                at_s,
            } => {
                if t_s >= *at_s {
                    m.force_m_s2[*axis] += amplitude_m_s2;
                }
            }
            Signal::Trapezoid {
                amplitude_m_s2,
                at_s,
                ramp_s,
                hold_s,
            } => {
                let u = t_s - at_s;
                let shape = if u <= 0.0 {
                    0.0
                } else if u < *ramp_s {
                    u / ramp_s
                } else if u < ramp_s + hold_s {
                    1.0
                } else if u < 2.0 * ramp_s + hold_s {
                    1.0 - (u - ramp_s - hold_s) / ramp_s
                } else {
                    0.0
                };
                m.force_m_s2.x += amplitude_m_s2 * shape;
            }
            Signal::Sines { terms } => {
                m.force_m_s2.x += terms
                    .iter()
                    .map(|(a, f, p)| a * (std::f64::consts::TAU * f * t_s + p).sin())
                    .sum::<f64>();
            }
            Signal::Takeoff { at_s } => {
                let u = t_s - at_s;
                let (roll_end, rotate_s, rate) = (8.0, 3.0, -3f64.to_radians());
                // pitch (negative nose up, about y of z-up, y-left axes)
                let pitch = if u < roll_end {
                    0.0
                } else {
                    rate * (u - roll_end).min(rotate_s)
                };
                if (roll_end..roll_end + rotate_s).contains(&u) {
                    m.rate_rad_s.y = rate;
                }
                let along = if u < 0.0 {
                    0.0
                } else if u < roll_end {
                    2.0
                } else {
                    1.0
                };
                // the specific force in the pitched head frame: Rᵀ(a − g)
                let (sp, cp) = pitch.sin_cos();
                let a = Vector3::new(along * cp, 0.0, -along * sp);
                let f = a + Vector3::new(0.0, 0.0, G_M_S2);
                m.force_m_s2 = Vector3::new(cp * f.x - sp * f.z, f.y, sp * f.x + cp * f.z);
            }
            Signal::CoordinatedTurn { at_s } => {
                let (bank, ramp, hold, v) = (45f64.to_radians(), 3.0, 10.0, 100.0);
                let smooth = |x: f64| {
                    let x = x.clamp(0.0, 1.0);
                    (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x))
                };
                let u = t_s - at_s;
                let (shape, rate) = if u < ramp {
                    let (s, d) = smooth(u / ramp);
                    (s, d / ramp)
                } else if u < ramp + hold {
                    (1.0, 0.0)
                } else {
                    let (s, d) = smooth((u - ramp - hold) / ramp);
                    (1.0 - s, -d / ramp)
                };
                let (phi, phi_rate) = if u <= 0.0 {
                    (0.0, 0.0)
                } else {
                    (bank * shape, bank * rate)
                };
                let turn = G_M_S2 * phi.tan() / v;
                m.force_m_s2 = Vector3::new(0.0, 0.0, G_M_S2 / phi.cos());
                // banked right (about x forward, y left), turning right: the
                // heading's rate −g·tan φ/V about the vertical, in the banked frame
                m.rate_rad_s = Vector3::new(phi_rate, -phi.sin() * turn, -phi.cos() * turn);
            }
            Signal::LaneChange { at_s } => {
                let (a, period, straight, v) = (4.0, 2.5, 2.0, 20.0);
                let u = t_s - at_s;
                let back = period + straight;
                let ay = if (0.0..period).contains(&u) {
                    a * (std::f64::consts::TAU * u / period).sin()
                } else if (back..back + period).contains(&u) {
                    -a * (std::f64::consts::TAU * (u - back) / period).sin()
                } else {
                    0.0
                };
                m.force_m_s2.y = ay;
                m.rate_rad_s.z = ay / v;
            }
            Signal::Braking { at_s } => {
                let (decel, ramp, v0) = (6.0, 0.3, 20.0);
                let u = t_s - at_s;
                // speed lost during the ramp: decel·ramp/2; the rest at full decel
                let stop = ramp + (v0 - 0.5 * decel * ramp) / decel;
                if u > 0.0 && u < stop {
                    m.force_m_s2.x = -decel * (u / ramp).min(1.0);
                }
            }
            Signal::Samples { time_s, motion } => {
                let k = time_s.partition_point(|t| *t <= t_s);
                return match k {
                    0 => motion[0],
                    k if k >= time_s.len() => motion[time_s.len() - 1],
                    k => {
                        let w = (t_s - time_s[k - 1]) / (time_s[k] - time_s[k - 1]);
                        let (a, b) = (&motion[k - 1], &motion[k]);
                        VehicleMotion {
                            force_m_s2: a.force_m_s2.lerp(&b.force_m_s2, w),
                            rate_rad_s: a.rate_rad_s.lerp(&b.rate_rad_s, w),
                        }
                    }
                };
            }
        }
        m
    }
}
