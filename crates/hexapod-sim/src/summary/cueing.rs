//! A cueing run's figures: the vehicle's and the platform's motion at the
//! head through one vestibular model.

use super::{CueingFigures, CueingSeries};
use crate::record::MemorySink;
use crate::scenario::Scenario;

/// `"cueing"`: the vehicle's and the platform's motion at the head — the
/// platform's from the plant's true pose, differentiated over the control
/// ticks — through the same vestibular model, at the law's rate; the law's
/// tilt rate, the closest any actuator came to its range's end, the law's
/// step times.
pub(super) fn cueing_figures(
    scenario: &Scenario,
    c: &crate::scenario::CueingSpec,
    log: &crate::reference::CueingLog,
    sink: &MemorySink,
) -> (CueingFigures, CueingSeries) {
    use hexapod_cueing::cue::Cue;
    use hexapod_cueing::judge::{delivered, judge_perceived, perceive};
    let col = |name: &str| sink.column(name).unwrap_or_default();
    let t = col("time_s");
    let axes: Vec<Vec<f64>> = crate::columns::AXES.iter().map(|a| col(a)).collect();
    let h = scenario.period_s();
    let stride = ((scenario.control_hz / c.rate_hz).round() as usize).max(1);
    let (mut vehicle, mut platform, mut times) = (Vec::new(), Vec::new(), Vec::new());
    let mut k = stride;
    while k + 1 < t.len() {
        let at =
            |j: usize, k: usize| nalgebra::Vector3::new(axes[j][k], axes[j + 1][k], axes[j + 2][k]);
        let rate = |j: usize, i: usize| (axes[j + i][k + 1] - axes[j + i][k - 1]) / (2.0 * h);
        // the head's position in {B}, differentiated twice
        let head = |k: usize| {
            let r = at(3, k);
            at(0, k) + nalgebra::Rotation3::from_euler_angles(r.x, r.y, r.z) * c.head_m
        };
        let accel = (head(k + 1) - head(k) * 2.0 + head(k - 1)) / (h * h);
        let cue = Cue {
            position_m: at(0, k),
            acceleration_m_s2: accel,
            rpy_rad: at(3, k),
            rpy_rate_rad_s: nalgebra::Vector3::new(rate(3, 0), rate(3, 1), rate(3, 2)),
            ..Cue::default()
        };
        platform.push(delivered(&cue));
        vehicle.push(c.signal.at(t[k]));
        times.push(t[k]);
        k += stride;
    }
    let step = h * stride as f64;
    let law_step_time_s = times
        .iter()
        .map(|t| {
            let k = (t * c.rate_hz).round() as usize;
            log.step_times_s.get(k).copied().unwrap_or(0.0)
        })
        .collect();
    let series = CueingSeries {
        time_s: times,
        vehicle: perceive(step, &vehicle),
        platform: perceive(step, &platform),
        law_step_time_s,
    };
    let j = judge_perceived(step, &series.vehicle, &series.platform);
    let mut margin = f64::INFINITY;
    for (i, leg) in scenario.model.legs().iter().enumerate() {
        for q in sink
            .joint(hexapod_core::JointColumn::Position, i + 1)
            .unwrap_or_default()
        {
            margin = margin.min(leg.range.margin_m(q));
        }
    }
    let mut steps = log.step_times_s.clone();
    steps.sort_by(f64::total_cmp);
    let quantile = |q: f64| {
        steps
            .get(((steps.len().max(1) - 1) as f64 * q).round() as usize)
            .copied()
    };
    let value = CueingFigures {
        law: c.law.to_string(),
        rate_hz: c.rate_hz,
        judgement: j,
        tilt_rate_max_rad_s: log.tilt_rate_max_rad_s,
        leg_margin_min_m: margin,
        solve_time_p99_s: quantile(0.99),
        solve_time_max_s: steps.last().copied(),
        fallbacks: log.fallbacks,
        washout_steps: log.washout_steps,
        safety_limited_steps: log.safety_limited_steps,
    };
    (value, series)
}
