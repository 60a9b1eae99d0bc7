//! How good a cue is: the vehicle's and the platform's motion at the head
//! through the same vestibular model, and the figures of the difference.

use nalgebra::{Rotation3, Vector3};

use super::perception::{Perceived, Vestibular, FORCE_THRESHOLD_M_S2, G_M_S2};
use super::signal::VehicleMotion;
use crate::cue::{head_offset, Cue};

/// What the platform gives at the head (at the {P} origin) for `cue`:
/// specific force `Rᵀ(a − g)` and angular velocity `Rᵀ·E(rpy)·rpẏ`, in the
/// platform's frame.
pub fn delivered(cue: &Cue) -> VehicleMotion {
    let (roll, pitch, yaw) = (cue.rpy_rad.x, cue.rpy_rad.y, cue.rpy_rad.z);
    let r = Rotation3::from_euler_angles(roll, pitch, yaw);
    let gravity = Vector3::new(0.0, 0.0, -G_M_S2);
    // ω = E(rpy)·rpẏ for R = Rz(yaw)·Ry(pitch)·Rx(roll) (docs/conventions.md)
    let omega = hexapod_core::math::so3::euler_rate_matrix(&cue.rpy_rad) * cue.rpy_rate_rad_s;
    VehicleMotion {
        force_m_s2: r.transpose() * (cue.acceleration_m_s2 - gravity),
        rate_rad_s: r.transpose() * omega,
    }
}

/// What the platform gives at a head `head_m` from the {P} origin (in {P}):
/// the {P} origin's acceleration plus `α×r + ω×(ω×r)`, then as
/// [`delivered`].
pub fn delivered_at(cue: &Cue, head_m: &Vector3<f64>) -> VehicleMotion {
    let [_, _, extra] = head_offset(cue, head_m);
    delivered(&Cue {
        acceleration_m_s2: cue.acceleration_m_s2 + extra,
        ..*cue
    })
}

/// The figures of one run of a cueing law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Judgement {
    /// RMS over the run of the perceived specific force's error (vector norm) [m/s²].
    pub perceived_force_rms_error_m_s2: f64,
    /// Its largest [m/s²].
    pub perceived_force_peak_error_m_s2: f64,
    /// RMS of the perceived angular velocity's error [rad/s].
    pub perceived_rate_rms_error_rad_s: f64,
    /// Correlation of the perceived platform and vehicle specific force
    /// (their x and y parts, means removed) [-].
    pub correlation: f64,
    /// How much later than in the vehicle the pilot feels the onset: on
    /// each of x and y where the vehicle's perceived force first passes its
    /// threshold, the time until the platform's passes it the same way; the
    /// largest over the two (0 without an onset; the rest of the run when
    /// the platform's never does) [s].
    pub delay_s: f64,
    /// How long the perceived force points the wrong way above threshold:
    /// on x or y, above its threshold and of the other sign than the
    /// vehicle's perception (or the vehicle's below threshold) [s].
    pub false_cue_time_s: f64,
}

/// What a pilot perceives of each of `motions`, sampled every `h_s`
/// seconds from rest, adapted.
pub fn perceive(h_s: f64, motions: &[VehicleMotion]) -> Vec<Perceived> {
    let mut v = Vestibular::new(h_s);
    motions
        .iter()
        .map(|m| v.step(&m.force_m_s2, &m.rate_rad_s))
        .collect()
}

/// Judge a run: `vehicle[k]` and `platform[k]` the motions at the head at
/// `t = k·h_s`.
pub fn judge(h_s: f64, vehicle: &[VehicleMotion], platform: &[VehicleMotion]) -> Judgement {
    judge_perceived(h_s, &perceive(h_s, vehicle), &perceive(h_s, platform))
}

/// Judge two perceptions sampled every `h_s` seconds (see [`judge`]).
pub fn judge_perceived(h_s: f64, vehicle: &[Perceived], platform: &[Perceived]) -> Judgement {
    let n = vehicle.len().min(platform.len());
    let (mut fv, mut fp) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let (mut sum_f, mut peak_f, mut sum_w, mut false_cue) = (0.0, 0.0_f64, 0.0, 0usize);
    for k in 0..n {
        let (a, b) = (&vehicle[k], &platform[k]);
        let e = (b.force_m_s2 - a.force_m_s2).norm();
        sum_f += e * e;
        peak_f = peak_f.max(e);
        sum_w += (b.rate_rad_s - a.rate_rad_s).norm_squared();
        let wrong = (0..2).any(|i| {
            let th = FORCE_THRESHOLD_M_S2[i];
            let (x, y) = (a.force_m_s2[i], b.force_m_s2[i]);
            y.abs() > th && (x.abs() <= th || x.signum() != y.signum())
        });
        false_cue += usize::from(wrong);
        fv.push([a.force_m_s2.x, a.force_m_s2.y]);
        fp.push([b.force_m_s2.x, b.force_m_s2.y]);
    }
    // the correlation of the surge and sway perceptions, means removed
    let correlation = if n < 2 {
        0.0
    } else {
        let mean = |v: &[[f64; 2]], c: usize| v.iter().map(|x| x[c]).sum::<f64>() / n as f64;
        let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
        for c in 0..2 {
            let (mx, my) = (mean(&fv, c), mean(&fp, c));
            for (a, b) in fv.iter().zip(&fp) {
                let (x, y) = (a[c] - mx, b[c] - my);
                sxy += x * y;
                sxx += x * x;
                syy += y * y;
            }
        }
        if sxx > 0.0 && syy > 0.0 {
            sxy / (sxx * syy).sqrt()
        } else {
            0.0
        }
    };
    // onsets: the first sample above threshold, and its sign
    let onset = |v: &[[f64; 2]], c: usize, from: usize, sign: f64| {
        (from..v.len()).find(|&k| {
            v[k][c].abs() > FORCE_THRESHOLD_M_S2[c] && (sign == 0.0 || v[k][c].signum() == sign)
        })
    };
    let mut delay = 0usize;
    for c in 0..2 {
        if let Some(kv) = onset(&fv, c, 0, 0.0) {
            let sign = fv[kv][c].signum();
            let kp = onset(&fp, c, kv, sign).unwrap_or(n);
            delay = delay.max(kp - kv);
        }
    }
    let count = n.max(1) as f64;
    Judgement {
        perceived_force_rms_error_m_s2: (sum_f / count).sqrt(),
        perceived_force_peak_error_m_s2: peak_f,
        perceived_rate_rms_error_rad_s: (sum_w / count).sqrt(),
        correlation,
        delay_s: delay as f64 * h_s,
        false_cue_time_s: false_cue as f64 * h_s,
    }
}
