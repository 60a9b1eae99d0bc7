//! What the papers' laws do here, each checked by its mechanism: the
//! quantity the explanation names is measured, bounds are derived from the
//! gains, and where a law fails the test shows that removing the cause
//! removes the failure.

mod common;

use common::{controller_figure, find, inline, run_all, shipped, variant, Run};
use hexapod_control::adaptive_sliding::{
    self, gradient_limit, null_direction, payload_parameters, ESTIMATE_SIGNALS, SLIDING_SIGNALS,
};
use hexapod_control::AdaptiveSlidingGains;
use hexapod_core::dynamics::{self, regressor};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Pose, TaskVector};
use hexapod_sim::{MemorySink, Scenario};
use nalgebra::{SymmetricEigen, Vector6};

/// RMS and maximum of a column from `from_s` on.
fn window(sink: &MemorySink, column: &str, from_s: f64) -> (f64, f64) {
    let t = sink.column("time_s").unwrap();
    let v = sink.column(column).unwrap();
    let w: Vec<f64> = t
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= from_s)
        .map(|(_, v)| v)
        .collect();
    let rms = (w.iter().map(|x| x * x).sum::<f64>() / w.len() as f64).sqrt();
    (rms, w.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
}

/// The total variation per second of the forces that the reference alone
/// needs (inverse dynamics along it, friction included): what a law that does
/// not chatter varies by.
fn smooth_variation(s: &Scenario) -> f64 {
    let model = &s.model;
    let mut data = model.make_data();
    let mut previous: Option<TaskVector> = None;
    let mut variation = 0.0;
    for k in 0..s.ticks() {
        let t = k as f64 * s.period_s();
        let (x, xd, xdd) = s.trajectory.evaluate(t);
        let r = hexapod_control::Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd)
            .unwrap();
        let f = *dynamics::inverse(
            model,
            &mut data,
            &r.pose,
            &r.twist,
            &r.accel,
            &TaskVector::zeros(),
            dynamics::FrictionMode::Included,
        )
        .unwrap();
        if let Some(p) = previous {
            variation += (f - p).abs().sum();
        }
        previous = Some(f);
    }
    variation / s.duration_s
}

/// Iqbal & Bhatti with the boundary layer, `K_d·T/δ = 1.5 < 2`: the sampled
/// layer is a stable loop, so the forces vary no more than three times what
/// the reference alone needs, and inside it `|s_i| ≤ δ` holds the errors to
/// `δ/λ` per coordinate once the platform has caught up. With sign, and with
/// `K_d·T/δ = 3 > 2`, the forces chatter at over a hundred times that.
#[test]
fn boundary_layer_holds_the_sliding_variable_without_chattering() {
    let s = shipped("iqbal-bhatti-tracking");
    let runs = run_all(&s);
    let smooth = smooth_variation(&s);
    let sign = find(&runs, "sign");
    let sat = find(&runs, "sat");
    let fast = find(&runs, "sat, K_d = 30 (K_d T / delta = 3)");
    assert!(sign.outcome.stop.is_none() && sat.outcome.stop.is_none());
    println!(
        "smooth {smooth:.3e}, sat {:.3e}, sign {:.3e}, K_d = 30 {:.3e} N/s",
        sat.outcome.chattering_per_s, sign.outcome.chattering_per_s, fast.outcome.chattering_per_s
    );
    assert!(sat.outcome.chattering_per_s < 3.0 * smooth);
    assert!(sign.outcome.chattering_per_s > 100.0 * smooth);
    assert!(fast.outcome.chattering_per_s > 100.0 * smooth);
    assert!((controller_figure(sat, "sampled_layer", "effective_product") - 1.5).abs() < 1e-9);
    assert!((controller_figure(fast, "sampled_layer", "effective_product") - 3.0).abs() < 1e-9);
    // after 2 s the layer holds s, and s holds e
    let (delta, lambda) = (0.01, 5.0);
    let t = sat.records.column("time_s").unwrap();
    let s_cols: Vec<Vec<f64>> = hexapod_control::direct_sliding_mode::SLIDING_SIGNALS
        .iter()
        .map(|c| sat.records.column(c).unwrap())
        .collect();
    let later: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= 2.0).collect();
    let inside = later
        .iter()
        .filter(|&&k| s_cols.iter().all(|c| c[k].abs() <= delta))
        .count();
    assert!(
        inside as f64 > 0.99 * later.len() as f64,
        "{inside} of {}",
        later.len()
    );
    for axis in ["err_x_m", "err_y_m", "err_z_m"] {
        let (_, max) = window(&sat.records, axis, 2.0);
        assert!(max < delta / lambda, "{axis}: {max}");
    }
}

/// The regulator brings the platform home; with sat the layer's exponential
/// convergence takes the error to round-off, with sign it chatters at the
/// size of `K_d·T²`.
#[test]
fn regulator_returns_home() {
    let runs = run_all(&shipped("iqbal-bhatti-regulation"));
    let last_error = |r: &Run| {
        let cols = [
            "err_x_m",
            "err_y_m",
            "err_z_m",
            "err_roll_rad",
            "err_pitch_rad",
            "err_yaw_rad",
        ];
        cols.iter()
            .map(|c| r.records.column(c).unwrap().last().unwrap().abs())
            .fold(0.0, f64::max)
    };
    for label in ["sign", "sat"] {
        let r = find(&runs, label);
        assert!(r.outcome.stop.is_none(), "{label}: {:?}", r.outcome.stop);
        assert!(last_error(r) < 5e-3, "{label}: {}", last_error(r));
    }
    assert!(last_error(find(&runs, "sat")) < 1e-9);
}

/// On the circle with 500 N along x from 5 s: adaptation alone resists the
/// push only by `K_D s` with `s ≈ λ e`, so `e_x → D/(K_D·λ) = 500/(3000·10)`
/// = 16.7 mm; the sliding term adds `k/Φ` inside the layer, so `e_x` is at
/// most `D/((K_D + k_min/Φ)·λ)` with `k_min` ≥ 1000 N: under 1.4 mm.
#[test]
fn sliding_term_rejects_the_disturbance_as_its_gain_predicts() {
    let runs = run_all(&shipped("wu-gu-disturbance"));
    let robust = find(&runs, "paper: F_a + F_s");
    let plain = find(&runs, "paper: F_a");
    assert!(robust.outcome.stop.is_none() && plain.outcome.stop.is_none());
    let g = AdaptiveSlidingGains::paper();
    let d = 500.0;
    // the last second, once each has settled against the push
    let (_, max_r) = window(&robust.records, "err_x_m", 9.0);
    let (rms_p, _) = window(&plain.records, "err_x_m", 9.0);
    let predicted_plain = d / (g.damping * g.lambda);
    assert!(
        (rms_p - predicted_plain).abs() < 0.15 * predicted_plain,
        "F_a: {rms_p:e} vs {predicted_plain:e}"
    );
    let k_min = 1000.0;
    let bound = d / ((g.damping + k_min / g.boundary_layer) * g.lambda);
    assert!(max_r < bound, "F_a + F_s: {max_r:e} vs {bound:e}");
}

/// In the regressor the m·r_z² column is the sum of the Ixx and Iyy columns,
/// so the information matrix ∫Y_aᵀY_a dt over the paper's sine is singular:
/// its smallest eigenvalue is round-off, with eigenvector ∝ (0, 1, 1, 0, 0, −1),
/// while the other five are well away from zero.
#[test]
fn wu_gu_payload_vector_is_not_identifiable() {
    let s = shipped("wu-gu-identification");
    let reference = |t: f64| s.trajectory.evaluate(t);
    let info = adaptive_sliding::information_matrix(&s.model, &reference, 2.0, 1e-3);
    let eig = SymmetricEigen::new(info);
    let (imin, _) = eig.eigenvalues.argmin();
    let mut sorted: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    sorted.sort_by(f64::total_cmp);
    println!("information eigenvalues {sorted:?}");
    assert!(sorted[0].abs() < 1e-12 * sorted[5], "{sorted:?}");
    assert!(
        sorted[1] > 1e-2 * sorted[5],
        "five combinations are learnable: {sorted:?}"
    );
    let v = eig.eigenvectors.column(imin).into_owned();
    assert!(
        (v.dot(&null_direction().normalize()).abs() - 1.0).abs() < 1e-9,
        "{v}"
    );
}

/// Why the paper's law does not learn here, and that removing the cause
/// lets it learn. The dead zone stops (11) while every `|s_i| ≤ Φ`; every
/// switching gain (8) along the sine (at least `D̃ + η` = 1000.1 N) exceeds the
/// whole payload's force `|Y_a p_a|` on every axis (at most ~660 N), so
/// inside the layer `k/Φ` holds `|s|` below Φ whatever the sampling: (11)
/// runs on few ticks and `m̂` stays near zero. With the dead zone off and
/// σ = 0 (`wu-gu-gradient-law`), the same law learns the mass.
#[test]
fn wu_gu_dead_zone_stops_the_learning_and_removing_it_restores_it() {
    let runs = run_all(&shipped("wu-gu-identification"));
    let paper = find(&runs, "paper: F_a + F_s");
    assert!(paper.outcome.stop.is_none(), "{:?}", paper.outcome.stop);
    let obstacles = &paper.summary.controller_figures["identification_obstacles"];
    let axes = |k: &str| -> Vec<f64> {
        obstacles[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (k_min, payload) = (
        axes("switching_gain_min_per_axis"),
        axes("payload_force_max_per_axis"),
    );
    for i in 0..6 {
        assert!(
            k_min[i] > payload[i],
            "axis {i}: k {} vs payload {}",
            k_min[i],
            payload[i]
        );
    }
    let adapting = paper.records.column("adapting").unwrap();
    let fraction = adapting.iter().sum::<f64>() / adapting.len() as f64;
    assert!(fraction < 0.2, "adapting on {fraction} of the ticks");
    let m_hat = *paper.records.column("m_hat_kg").unwrap().last().unwrap();
    assert!(m_hat < 0.1 * 45.2, "m̂ = {m_hat} kg");

    let open = run_all(&shipped("wu-gu-gradient-law"));
    let learning = find(&open, "F_a, no dead zone, σ = 0");
    let m_hat = *learning.records.column("m_hat_kg").unwrap().last().unwrap();
    assert!(
        (m_hat - 45.2).abs() < 0.01 * 45.2,
        "without the dead zone m̂ = {m_hat} kg"
    );
}

/// The gradient law (11) without dead zone and σ keeps `nᵀp̂` constant for the
/// null direction `n` (to round-off over 60 000 steps), so from zero it can
/// only go to the truth plus a multiple of `n`,
/// `[45.2, 4.675, 5.375, 11.3, 11.3, 10.05]`: the run ends within 0.2 of that
/// limit (in the units of `p_a`) and closer than halfway through, while its
/// distance to the truth stays that of the limit, 12.5. A converged run of the
/// paper's own law would have Izz and m·r_z exact and Ixx, Iyy shifted by the
/// same amount; Table 1 has neither.
#[test]
fn gradient_law_converges_to_the_truth_plus_its_null_direction() {
    let s = shipped("wu-gu-gradient-law");
    let runs = run_all(&s);
    let r = find(&runs, "F_a, no dead zone, σ = 0");
    assert!(r.outcome.stop.is_none());
    let truth = payload_parameters(s.model.platform());
    let limit = gradient_limit(&truth, &Vector6::zeros());
    let expected = Vector6::new(45.2, 4.675, 5.375, 11.3, 11.3, 10.05);
    assert!((limit - expected).amax() < 1e-12, "{limit}");
    let series: Vec<Vec<f64>> = ESTIMATE_SIGNALS
        .iter()
        .map(|c| r.records.column(c).unwrap())
        .collect();
    let at = |k: usize| Vector6::from_fn(|p, _| series[p][k]);
    let n = series[0].len();
    let invariant = (0..n)
        .map(|k| null_direction().dot(&at(k)).abs())
        .fold(0.0, f64::max);
    assert!(invariant < 1e-9, "nᵀp̂ drifted to {invariant}");
    let (mid, end) = ((at(n / 2) - limit).norm(), (at(n - 1) - limit).norm());
    assert!(
        end < 0.2 && end < mid,
        "distance to the limit {mid} → {end}"
    );
    assert!(((at(n - 1) - truth).norm() - (limit - truth).norm()).abs() < 0.2);
    // Table 1's errors are not those of a converged run
    let table = Vector6::new(45.1, 12.9, 14.7, 13.4, 11.3, f64::NAN);
    assert!((table[1] - truth[1] - (table[2] - truth[2])).abs() > 1.0);
    assert!((table[3] - truth[3]).abs() > 1.0);
}

/// Law (7) in Slotine–Li form makes `V = ½ sᵀM s + ½ p̃ᵀΓ⁻¹p̃` fall at least as
/// fast as `sᵀK_D s` along a run: F_a with `K_D` = 30 (small, so that `Ṁ`
/// matters), no dead zone, σ = 0, exact frictionless plant and model, ideal
/// sensors at 20 kHz. `V̇ + sᵀK_D s` never exceeds 1 % of `sᵀK_D s` plus
/// 5 mW — the explicit update of `p̂` lags `s` by a tick, which leaves
/// `|Y_a p̃|·|ṡ|·T ≈ 90 N · 1 m/s² · 50 µs ≈ 4.5 mW`. The printed reading
/// leaves `½ sᵀṀ s` in `V̇`: the same run with it exceeds the bound, by what
/// `½ sᵀṀ s` predicts.
#[test]
fn lyapunov_function_falls_along_a_fine_step_run() {
    let text = |coriolis: &str| {
        format!(
            r#"
            model = "../crates/hexapod-sim/tests/data/flight-sim-frictionless.toml"
            duration_s = 0.4
            [rates]
            control_hz = 20000.0
            [[trajectory.sine]]
            amplitude = [0.1, 0.1, 0.1, 0.2, 0.2, 0.2]
            period_s = 1.0
            [controller]
            kind = "adaptive-sliding"
            robust = false
            dead_zone = "none"
            sigma = 0.0
            damping = 30.0
            coriolis = "{coriolis}"
            initial_estimates = [36.0, 9.5, 10.0, 9.0, 9.0, 2.3]
            "#
        )
    };
    let g = AdaptiveSlidingGains {
        damping: 30.0,
        ..AdaptiveSlidingGains::paper()
    };
    let truth = Vector6::new(45.2, 11.9, 12.6, 11.3, 11.3, 2.825);
    let initial = Vector6::new(36.0, 9.5, 10.0, 9.0, 9.0, 2.3);
    let mut worst = Vec::new();
    for coriolis in ["slotine-li", "bias"] {
        let s = inline(&text(coriolis));
        let runs = run_all(&s);
        let r = &runs[0].1;
        assert!(r.outcome.stop.is_none());
        let model = &s.model;
        let mut data = model.make_data();
        let col = |c: &str| r.records.column(c).unwrap();
        let pose_cols: Vec<Vec<f64>> = ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"]
            .iter()
            .map(|c| col(c))
            .collect();
        let s_cols: Vec<Vec<f64>> = SLIDING_SIGNALS.iter().map(|c| col(c)).collect();
        let p_cols: Vec<Vec<f64>> = ESTIMATE_SIGNALS.iter().map(|c| col(c)).collect();
        let n = s_cols[0].len();
        let mut mass = Vec::with_capacity(n);
        let v: Vec<f64> = (0..n)
            .map(|k| {
                let pose = Pose::from_coordinates(&Vector6::from_fn(|i, _| pose_cols[i][k]));
                inverse_position(model, &mut data, &pose).unwrap();
                let m = *dynamics::mass_matrix(model, &mut data);
                mass.push(m);
                let sv = Vector6::from_fn(|i, _| s_cols[i][k]);
                // the estimates recorded at a tick are those after its update
                let kp = k.saturating_sub(1);
                let pt = Vector6::from_fn(|i, _| if k == 0 { initial[i] } else { p_cols[i][kp] })
                    - truth;
                0.5 * sv.dot(&(m * sv)) + 0.5 * pt.dot(&pt) / g.adaptation_gain
            })
            .collect();
        let dt = s.period_s();
        let mut excess: f64 = f64::NEG_INFINITY;
        let mut predicted_at_worst = 0.0;
        for k in 1..n - 1 {
            let sv = Vector6::from_fn(|i, _| s_cols[i][k]);
            let damping = g.damping * sv.norm_squared();
            let v_dot = (v[k + 1] - v[k - 1]) / (2.0 * dt);
            let m_dot = (mass[k + 1] - mass[k - 1]) / (2.0 * dt);
            let half_sms = 0.5 * sv.dot(&(m_dot * sv));
            let e = v_dot + damping - 0.01 * damping - 5e-3;
            if e > excess {
                excess = e;
                predicted_at_worst = half_sms;
            }
        }
        println!("{coriolis}: worst V̇ + sᵀK_D s beyond the bound {excess:e} W (½sᵀṀs there {predicted_at_worst:e} W)");
        worst.push((excess, predicted_at_worst));
    }
    assert!(
        worst[0].0 <= 0.0,
        "Slotine–Li: V̇ exceeds −sᵀK_D s by {} W",
        worst[0].0
    );
    let (excess, half_sms) = worst[1];
    assert!(excess > 0.0, "the printed reading should break the bound");
    assert!(
        half_sms > 0.5 * excess,
        "and by ½ sᵀṀ s: {excess} vs {half_sms}"
    );
}

/// Inside the layer the law (7) is a velocity loop of gain `K_D + k/Φ`,
/// sampled at `T`: with the paper's gains `(K_D + k_max/Φ)·T/μ_min` is 2.43 at
/// home (recomputed here from the Coulomb columns and the mass matrix), past
/// the sampled limit of 2, and the identification run chatters; with a layer
/// ten times thicker (0.24) the same run's forces vary over a hundred times less.
#[test]
fn wu_gu_layer_gain_is_past_the_sampling_limit() {
    let s = shipped("wu-gu-identification");
    let g = AdaptiveSlidingGains::paper();
    let product = adaptive_sliding::layer_gain_product(&s.model, &g, 1e-3);
    // the same from the engine's pieces
    let model = &s.model;
    let mut data = model.make_data();
    inverse_position(model, &mut data, model.home()).unwrap();
    let y = *regressor::regressor(
        model,
        &mut data,
        &TaskVector::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0),
        &TaskVector::zeros(),
    );
    let k_max = (0..6)
        .map(|i| {
            (0..6)
                .map(|j| y[(i, model.layout().coulomb(j))].abs())
                .sum::<f64>()
                * g.friction_bound_n
                + g.disturbance_bound
                + g.reaching
        })
        .fold(0.0, f64::max);
    let mu = dynamics::mass_matrix(model, &mut data)
        .symmetric_eigenvalues()
        .min();
    let expected = (g.damping + k_max / g.boundary_layer) * 1e-3 / mu;
    assert!((product - expected).abs() < 1e-12 * expected);
    assert!(product > 2.0, "{product}");
    let paper = run_all(&s);
    let thick = run_all(&variant(
        "wu-gu-identification",
        "identification_duration_s = 10.0",
        "identification_duration_s = 10.0\nboundary_layer = 0.3",
    ));
    let (c_paper, c_thick) = (
        find(&paper, "paper: F_a + F_s").outcome.chattering_per_s,
        find(&thick, "paper: F_a + F_s").outcome.chattering_per_s,
    );
    println!("chattering: paper's layer {c_paper:e}, thick layer {c_thick:e} N/s");
    assert!(c_paper > 100.0 * c_thick);
}

/// Ours — the five identifiable combinations by least squares on the filtered
/// momentum balance, inside the same sliding controller with the same gains —
/// ends with every Table 1 parameter within 1 % of the truth on the paper's
/// trajectory (with drifting friction, a push and real sensors), and gets
/// there within a few seconds.
#[test]
fn least_squares_identifies_the_payload_within_one_percent() {
    let s = shipped("wu-gu-identification");
    let runs = run_all(&s);
    let ours = find(&runs, "ours: least squares");
    assert!(ours.outcome.stop.is_none(), "{:?}", ours.outcome.stop);
    for p in ours.summary.parameters.as_ref().unwrap().iter().take(5) {
        let (t, e) = (p.truth.unwrap(), p.estimate);
        println!("{}: {e:.4} ({:+.3} %)", p.name, 100.0 * (e - t) / t);
        assert!((e - t).abs() < 0.01 * t, "{}: {e} vs {t}", p.name);
    }
    let first = ours
        .summary
        .parameters_within_1_percent
        .unwrap()
        .first_s
        .unwrap();
    assert!(first < 5.0, "first within 1 % at {first} s");
}

/// A payload switch at 10 s (45.2 → 80 kg): least squares without forgetting
/// has a gain that has shrunk like 1/t and is still far off at the end;
/// resetting its covariance when its residual jumps (once, just after the
/// switch) re-identifies every identifiable combination within 1 % of the new
/// truth in under 3 s, and it stays there. The paper's law, stopped in its
/// layer, does not move.
#[test]
fn payload_switch_is_reidentified_within_three_seconds() {
    let runs = run_all(&shipped("wu-gu-payload-switch"));
    let reset = find(&runs, "ours: least squares, reset on change");
    let none = find(&runs, "ours: least squares, no forgetting");
    let paper = find(&runs, "paper: F_a + F_s");
    let after = reset
        .summary
        .payload_switch
        .as_ref()
        .unwrap()
        .reidentified_after_s
        .unwrap();
    assert!(after < 3.0, "re-identified {after} s after the switch");
    let resets = reset.records.column("identifier_resets").unwrap();
    assert_eq!(*resets.last().unwrap(), 1.0);
    let t = reset.records.column("time_s").unwrap();
    let first_reset = t[resets.iter().position(|&r| r > 0.0).unwrap()];
    assert!(first_reset > 10.0 && first_reset < 10.5, "{first_reset}");
    assert!(none
        .summary
        .payload_switch
        .as_ref()
        .unwrap()
        .reidentified_after_s
        .is_none());
    let m_none = *none.records.column("m_hat_kg").unwrap().last().unwrap();
    assert!(
        (m_none - 80.0).abs() > 0.05 * 80.0,
        "no forgetting: m̂ = {m_none}"
    );
    let m_paper = *paper.records.column("m_hat_kg").unwrap().last().unwrap();
    assert!((m_paper - 45.2).abs() < 0.05 * 45.2, "paper: m̂ = {m_paper}");
}

/// Iqbal & Bhatti's claim that the law needs no mass properties, held to it:
/// with the model 30 % heavier the sampled layer's effective gain is
/// 1.3 × 1.5 = 1.95, still under 2, and it tracks as well, chattering more;
/// 30 % lighter it chatters less and tracks worse (less authority against the
/// friction it leaves out); knowing only the platform's mass (a point mass at
/// the {P} origin, massless legs) its rotational gain is near zero — the
/// smallest factor of the believed mass matrix over the true one — and the
/// orientation error grows over a hundredfold.
#[test]
fn direct_sliding_mode_with_a_wrong_model() {
    let runs = run_all(&shipped("iqbal-bhatti-model-error"));
    let exact = find(&runs, "sat, exact model");
    let heavy = find(&runs, "sat, model 30 % heavier");
    let light = find(&runs, "sat, model 30 % lighter");
    let mass_only = find(&runs, "sat, platform mass only");
    for r in [exact, heavy, light, mass_only] {
        assert!(r.outcome.stop.is_none());
    }
    let product = |r: &Run| controller_figure(r, "sampled_layer", "effective_product");
    assert!((product(heavy) - 1.95).abs() < 1e-9 && product(heavy) < 2.0);
    assert!((product(light) - 1.05).abs() < 1e-9);
    let rms = |r: &Run| r.outcome.tracking.position_m.rms();
    assert!(rms(heavy) < 1.1 * rms(exact));
    assert!(heavy.outcome.chattering_per_s > exact.outcome.chattering_per_s);
    assert!(light.outcome.chattering_per_s < exact.outcome.chattering_per_s);
    assert!(rms(light) > 1.5 * rms(exact));
    assert!(controller_figure(mass_only, "sampled_layer", "belief_factor_min") < 0.05);
    let rot = |r: &Run| r.outcome.tracking.orientation_rad.rms();
    assert!(
        rot(mass_only) > 100.0 * rot(exact),
        "{} vs {}",
        rot(mass_only),
        rot(exact)
    );
}

/// The appendix's X-Y-Z angles (`R = Rx(α)Ry(β)Rz(γ)`) against hexapod's Z-Y-X:
/// each makes its own angles' error slide, so both track the same sinusoid
/// within the layer's bound `δ/λ` per coordinate after 2 s, and they differ
/// by less than a tenth of that bound in position.
#[test]
fn appendix_angles_track_like_roll_pitch_yaw() {
    let runs = run_all(&shipped("iqbal-bhatti-tracking"));
    let zyx = find(&runs, "sat");
    let xyz = find(&runs, "sat, the appendix's X-Y-Z angles");
    assert!(xyz.outcome.stop.is_none());
    let bound = 0.01 / 5.0;
    for axis in ["err_x_m", "err_y_m", "err_z_m"] {
        let (_, max) = window(&xyz.records, axis, 2.0);
        assert!(max < bound, "{axis}: {max}");
        let a = zyx.records.column(axis).unwrap();
        let b = xyz.records.column(axis).unwrap();
        let diff = a
            .iter()
            .zip(&b)
            .skip(2000)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(
            diff < 0.1 * bound,
            "{axis}: the conventions differ by {diff}"
        );
    }
}

/// With a 2 ms drive lag the sampled layer's limit moves from `g·T = 2` to
/// 2.18 (`laws::sampled_layer_limit`): Iqbal & Bhatti at `K_d·T/δ = 2.1`
/// chatter without the lag and not with it; at 2.5 they chatter with it too.
#[test]
fn drive_lag_moves_the_sampled_layers_limit() {
    let lagged = run_all(&shipped("sliding-laws-drive-lag"));
    let free = run_all(&variant(
        "sliding-laws-drive-lag",
        "lag_s = 0.002",
        "lag_s = 0.0",
    ));
    let chat = |runs: &[(String, Run)], label: &str| find(runs, label).outcome.chattering_per_s;
    let smooth = chat(&lagged, "Iqbal & Bhatti sat, K_d T/δ = 1.5");
    let limit = controller_figure(
        find(&lagged, "Iqbal & Bhatti sat, K_d T/δ = 2.1"),
        "sampled_layer",
        "limit",
    );
    assert!((limit - 2.18).abs() < 0.01, "{limit}");
    assert!(chat(&lagged, "Iqbal & Bhatti sat, K_d T/δ = 2.1") < 20.0 * smooth);
    assert!(chat(&free, "Iqbal & Bhatti sat, K_d T/δ = 2.1") > 1000.0 * smooth);
    assert!(chat(&lagged, "Iqbal & Bhatti sat, K_d T/δ = 2.5") > 100.0 * smooth);
    for (label, r) in lagged.iter() {
        assert!(r.outcome.stop.is_none(), "{label}: {:?}", r.outcome.stop);
    }
}
