//! Figures of a run in joint space, for every controller: how closely the
//! true actuated coordinates follow their reference, above all around the
//! reversals of the reference rate where friction changes sign (Kim, Kim &
//! Ryu's Fig. 8), and how far the pose by forward kinematics of the readings
//! strays (their Fig. 9). Both read the recorded columns by name over the
//! scenario's evaluation window.

use hexapod_core::JointColumn;
use serde::Serialize;

use crate::record::MemorySink;

/// Time before a reversal of `q̇_d` that its peak error looks at [s].
pub const REVERSAL_BEFORE_S: f64 = 0.05;
/// Time after a reversal of `q̇_d` that its peak error looks at [s].
pub const REVERSAL_AFTER_S: f64 = 0.3;

/// `"joint_tracking"`: the true `q − q_d` over the window, all six joints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointTracking {
    /// RMS over the window and the joints [m].
    pub rms_m: f64,
    /// Largest magnitude [m].
    pub max_m: f64,
    /// Largest magnitude within −50…+300 ms of a sign change of `q̇_d` [m]
    /// (0 without reversals).
    pub reversal_peak_m: f64,
    /// Sign changes of `q̇_d` inside the window, summed over the joints.
    pub reversals: usize,
    /// Times of those reversals [s], per joint (for plots).
    #[serde(skip)]
    pub reversal_times_s: [Vec<f64>; 6],
    /// The window `[from, to)` [s].
    pub window_s: [f64; 2],
}

/// `"fk_path"`: the platform position by forward kinematics of the
/// readings (the controller's measured pose) over the window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FkPath {
    /// Largest distance to the reference position [m].
    pub max_error_to_desired_m: f64,
    /// RMS distance to the reference position [m].
    pub rms_error_to_desired_m: f64,
    /// Largest distance to the true position [m].
    pub max_error_to_true_m: f64,
    /// The window `[from, to)` [s].
    pub window_s: [f64; 2],
}

fn col(sink: &MemorySink, name: &str) -> Vec<f64> {
    sink.column(name).unwrap_or_default()
}

/// Row indices of `t` inside `[from, to)`.
fn window(t: &[f64], (from, to): (f64, f64)) -> std::ops::Range<usize> {
    let a = t.partition_point(|&x| x < from);
    let b = t.partition_point(|&x| x < to);
    a..b.max(a)
}

/// The sign changes of `v`, skipping exact zeros (a reference at rest has
/// `q̇_d = 0` and starting from rest is no reversal): the index of the first
/// sample of the new sign.
pub fn sign_changes(v: &[f64]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut last = 0.0_f64;
    for (k, &x) in v.iter().enumerate() {
        if x == 0.0 || !x.is_finite() {
            continue;
        }
        if last != 0.0 && x.signum() != last.signum() {
            out.push(k);
        }
        last = x;
    }
    out
}

/// `"joint_tracking"` of a recorded run over `window_s`; `None` if the
/// window holds no row.
pub fn joint_tracking(sink: &MemorySink, window_s: (f64, f64)) -> Option<JointTracking> {
    let t = col(sink, "time_s");
    let rows = window(&t, window_s);
    if rows.is_empty() {
        return None;
    }
    let (mut sum, mut n, mut max, mut peak, mut reversals) = (0.0, 0usize, 0.0_f64, 0.0_f64, 0);
    let mut reversal_times_s: [Vec<f64>; 6] = Default::default();
    for (i, times) in reversal_times_s.iter_mut().enumerate() {
        let q = sink.joint(JointColumn::Position, i + 1).unwrap_or_default();
        let qr = sink
            .joint(JointColumn::Reference, i + 1)
            .unwrap_or_default();
        let qdr = sink
            .joint(JointColumn::ReferenceRate, i + 1)
            .unwrap_or_default();
        let e = |k: usize| q[k] - qr[k];
        for k in rows.clone() {
            sum += e(k) * e(k);
            n += 1;
            max = max.max(e(k).abs());
        }
        for k in sign_changes(&qdr) {
            if !rows.contains(&k) {
                continue;
            }
            reversals += 1;
            times.push(t[k]);
            let around = window(
                &t,
                (t[k] - REVERSAL_BEFORE_S, t[k] + REVERSAL_AFTER_S + 1e-12),
            );
            for j in around {
                peak = peak.max(e(j).abs());
            }
        }
    }
    Some(JointTracking {
        rms_m: (sum / n.max(1) as f64).sqrt(),
        max_m: max,
        reversal_peak_m: peak,
        reversals,
        reversal_times_s,
        window_s: [window_s.0, window_s.1],
    })
}

/// `"fk_path"` of a recorded run over `window_s`; `None` if the window
/// holds no row.
pub fn fk_path(sink: &MemorySink, window_s: (f64, f64)) -> Option<FkPath> {
    let t = col(sink, "time_s");
    let rows = window(&t, window_s);
    if rows.is_empty() {
        return None;
    }
    let axes = ["x_m", "y_m", "z_m"];
    let fk: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| col(sink, &format!("meas_{a}")))
        .collect();
    let reference: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| col(sink, &format!("ref_{a}")))
        .collect();
    let truth: Vec<Vec<f64>> = axes.iter().map(|a| col(sink, a)).collect();
    let dist = |a: &[Vec<f64>], k: usize| {
        (0..3)
            .map(|c| (fk[c][k] - a[c][k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let (mut max_d, mut sum_d, mut max_t) = (0.0_f64, 0.0, 0.0_f64);
    for k in rows.clone() {
        let d = dist(&reference, k);
        max_d = max_d.max(d);
        sum_d += d * d;
        max_t = max_t.max(dist(&truth, k));
    }
    Some(FkPath {
        max_error_to_desired_m: max_d,
        rms_error_to_desired_m: (sum_d / rows.len() as f64).sqrt(),
        max_error_to_true_m: max_t,
        window_s: [window_s.0, window_s.1],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Sink;

    #[test]
    fn sign_changes_skip_rest_and_count_crossings() {
        let v = [0.0, 0.0, 0.1, 0.2, -0.1, -0.3, 0.0, 0.2, 0.1];
        assert_eq!(sign_changes(&v), vec![4, 7]);
        assert!(sign_changes(&[0.0, 1.0, 2.0]).is_empty());
    }

    /// A joint error that is 1 µm everywhere but 5 µm at 0.1 s after its one
    /// reversal gives RMS ≈ 1 µm, the peak at 5 µm and one reversal; rows
    /// outside the window count for nothing.
    #[test]
    fn joint_tracking_finds_the_peak_after_a_reversal() {
        let mut names = vec!["time_s".to_string()];
        for g in ["q_leg{}_m", "q_ref_leg{}_m", "qd_ref_leg{}_m_s"] {
            names.extend((1..=6).map(|i| g.replace("{}", &i.to_string())));
        }
        let mut sink = MemorySink::with_capacity(1000);
        sink.begin(&names).unwrap();
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let qd = if t < 0.5 { 0.1 } else { -0.1 };
            let e = if k == 600 {
                5e-6
            } else if t < 0.2 {
                1.0 // outside the window
            } else {
                1e-6
            };
            let mut row = vec![t];
            row.extend([0.3 + e; 6]);
            row.extend([0.3; 6]);
            row.extend([qd; 6]);
            sink.record(&row).unwrap();
        }
        let j = joint_tracking(&sink, (0.2, 1.0)).unwrap();
        assert_eq!(j.reversals, 6);
        assert!((j.reversal_peak_m - 5e-6).abs() < 1e-12);
        assert!((j.max_m - 5e-6).abs() < 1e-12);
        assert!((j.rms_m - 1e-6).abs() < 1e-7);
        assert!((j.reversal_times_s[0][0] - 0.5).abs() < 1e-12);
    }
}
