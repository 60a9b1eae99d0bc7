//! What the papers' controllers do here, asserted: Iqbal & Bhatti's boundary
//! layer against sign, Wu & Gu's sliding term against adaptation alone, and
//! the two obstacles in Wu & Gu's identification (an unidentifiable payload
//! vector, and a dead zone that the robust term keeps the state in).

mod common;

use common::shipped;
use hexapod_control::{AdaptiveSlidingGains, Reference};
use hexapod_core::dynamics::regressor;
use hexapod_sim::{run, MemorySink, Outcome, Scenario};
use nalgebra::{Matrix6, SymmetricEigen, Vector6};

fn run_all(s: &Scenario) -> Vec<(String, Outcome, MemorySink)> {
    s.controllers
        .iter()
        .map(|e| {
            let mut c = e.build(&s.model);
            let mut sink = MemorySink::with_capacity(s.ticks());
            let out = run(s, c.as_mut(), &mut sink, &mut |_, _| {});
            (e.label.clone(), out, sink)
        })
        .collect()
}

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

/// The boundary layer cuts the chattering (total variation of the forces per
/// second) at least tenfold while the tracking error grows by less than 20 %;
/// with K_d·T/δ = 3 > 2 the sampled layer chatters like sign again.
#[test]
fn boundary_layer_cuts_chattering_without_losing_tracking() {
    let runs = run_all(&shipped("iqbal-bhatti-tracking"));
    let find = |label: &str| runs.iter().find(|(l, _, _)| l.starts_with(label)).unwrap();
    let (_, sign, _) = find("sign");
    let (_, sat, _) = find("sat");
    let (_, fast, _) = find("sat, K_d = 30");
    assert!(sign.stop.is_none() && sat.stop.is_none());
    assert!(
        sign.chattering_per_s > 10.0 * sat.chattering_per_s,
        "{} vs {}",
        sign.chattering_per_s,
        sat.chattering_per_s
    );
    let (e_sign, e_sat) = (
        sign.tracking.position_m.rms(),
        sat.tracking.position_m.rms(),
    );
    assert!(e_sat < 1.2 * e_sign, "sat {e_sat:e} vs sign {e_sign:e}");
    assert!(fast.chattering_per_s > 100.0 * sat.chattering_per_s);
}

/// The regulator brings the platform home; with sat it settles to round-off.
#[test]
fn regulator_returns_home() {
    let runs = run_all(&shipped("iqbal-bhatti-regulation"));
    for (label, out, sink) in &runs {
        assert!(out.stop.is_none(), "{label}: {:?}", out.stop);
        let last = sink.rows() - 1;
        let err: f64 = (13..19)
            .map(|c| sink.row(last)[c].abs())
            .fold(0.0, f64::max);
        assert!(err < 5e-3, "{label}: final error {err}");
    }
    let (_, _, sat) = runs.iter().find(|(l, _, _)| l == "sat").unwrap();
    let last = sat.rows() - 1;
    assert!((13..19).all(|c| sat.row(last)[c].abs() < 1e-9));
}

/// On the circle with 500 N from 5 s, the sliding term keeps the x error far
/// below what adaptation alone leaves.
#[test]
fn sliding_term_rejects_the_disturbance() {
    let runs = run_all(&shipped("wu-gu-disturbance"));
    let (_, robust, rs) = &runs[0];
    let (_, plain, ps) = &runs[1];
    assert!(robust.stop.is_none() && plain.stop.is_none());
    let (rms_r, max_r) = window(rs, "err_x_m", 5.0);
    let (rms_p, max_p) = window(ps, "err_x_m", 5.0);
    assert!(
        rms_p > 5.0 * rms_r && max_p > 5.0 * max_r,
        "F_a+F_s {rms_r:e}/{max_r:e}, F_a {rms_p:e}/{max_p:e}"
    );
}

/// In the regressor the m·r_z² column is the sum of the Ixx and Iyy columns,
/// so the information matrix ∫Y_aᵀY_a dt over the paper's sine is singular:
/// its smallest eigenvalue is round-off, with eigenvector ∝ (0, 1, 1, 0, 0, −1),
/// while the other five are well away from zero.
#[test]
fn wu_gu_payload_vector_is_not_identifiable() {
    let s = shipped("wu-gu-identification");
    let model = &s.model;
    let mut data = model.make_data();
    let mut info = Matrix6::<f64>::zeros();
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        let (x, xd, xdd) = s.trajectory.evaluate(t);
        let r = Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd).unwrap();
        regressor::regressor(model, &mut data, &r.twist, &r.accel);
        let ya = regressor::wu_gu_payload_regressor(&data);
        info += ya.transpose() * ya * 1e-3;
    }
    let eig = SymmetricEigen::new(info);
    let (imin, _) = eig.eigenvalues.argmin();
    let sorted = {
        let mut v: Vec<f64> = eig.eigenvalues.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        v
    };
    println!("information eigenvalues {sorted:?}");
    assert!(sorted[0] < 1e-12 * sorted[5], "{sorted:?}");
    assert!(
        sorted[1] > 1e-6 * sorted[5],
        "five combinations are learnable: {sorted:?}"
    );
    let v = eig.eigenvectors.column(imin).into_owned();
    let expected = Vector6::new(0.0, 1.0, 1.0, 0.0, 0.0, -1.0).normalize();
    assert!((v.dot(&expected).abs() - 1.0).abs() < 1e-9, "{v}");
}

/// Sampled at 1 kHz, the paper's robust term holds |s| inside the boundary
/// layer nearly all the time, so the dead zone stops the learning: from zero,
/// the estimated mass is still far from 45.2 kg after 20 s.
#[test]
fn wu_gu_dead_zone_stops_the_learning() {
    let s = shipped("wu-gu-identification");
    let runs = run_all(&s);
    let (_, out, sink) = &runs[0];
    assert!(out.stop.is_none(), "{:?}", out.stop);
    let phi = AdaptiveSlidingGains::paper().boundary_layer;
    let names = hexapod_control::adaptive_sliding::SLIDING_SIGNALS;
    let cols: Vec<Vec<f64>> = names.iter().map(|n| sink.column(n).unwrap()).collect();
    let outside = (0..sink.rows())
        .filter(|&k| cols.iter().any(|c| c[k].abs() > phi))
        .count();
    assert!(
        (outside as f64) < 0.2 * sink.rows() as f64,
        "{outside} of {} ticks outside",
        sink.rows()
    );
    let m_hat = *sink.column("m_hat_kg").unwrap().last().unwrap();
    println!(
        "{outside} of {} ticks outside the layer; m̂ = {m_hat:.3} kg",
        sink.rows()
    );
    assert!(m_hat < 0.5 * 45.2, "m̂ = {m_hat} kg");
}

/// Inside the layer the paper's law is a velocity loop of gain K_D + k/Φ on
/// s; sampled at T it is stable only while (K_D + k/Φ)·T/μ < 2 for every
/// effective mass μ of M. With the paper's gains at 1 kHz the product is
/// about 2.4: at (past) the limit, hence the chattering of every run.
#[test]
fn wu_gu_layer_gain_sits_at_the_sampling_limit() {
    let s = shipped("wu-gu-identification");
    let product = hexapod_control::adaptive_sliding::layer_gain_product(
        &s.model,
        &AdaptiveSlidingGains::paper(),
        1e-3,
    );
    println!("(K_D + k/Φ)·T/μ_min = {product:.3}");
    assert!(product > 1.5 && product < 4.0, "{product}");
    let (_, out, _) = &run_all(&s)[0];
    assert!(out.chattering_per_s > 1e5, "{}", out.chattering_per_s);
}

/// Ours — the five identifiable combinations by least squares on the filtered
/// momentum balance, inside the same sliding controller with the same gains —
/// ends with every Table 1 parameter within 1 % of the truth on the paper's
/// trajectory (with drifting friction, a push and real sensors), and gets
/// there within a few seconds. The paper's law, run beside it, does not.
#[test]
fn least_squares_identifies_the_payload_within_one_percent() {
    let s = shipped("wu-gu-identification");
    let runs = run_all(&s);
    let (_, ours, sink) = runs.iter().find(|(l, _, _)| l.starts_with("ours")).unwrap();
    assert!(ours.stop.is_none(), "{:?}", ours.stop);
    let truth = [45.2, 11.9, 12.6, 11.3, 11.3];
    let columns = &hexapod_control::adaptive_sliding::ESTIMATE_SIGNALS[..5];
    let series: Vec<Vec<f64>> = columns.iter().map(|c| sink.column(c).unwrap()).collect();
    let last = sink.rows() - 1;
    for (k, c) in columns.iter().enumerate() {
        let rel = (series[k][last] - truth[k]) / truth[k];
        println!("{c}: {:.4} ({:+.3} %)", series[k][last], 100.0 * rel);
        assert!(rel.abs() < 0.01, "{c}: {} vs {}", series[k][last], truth[k]);
    }
    let first = (0..sink.rows())
        .find(|&i| (0..5).all(|k| (series[k][i] - truth[k]).abs() < 0.01 * truth[k]))
        .map(|i| i as f64 * 1e-3);
    println!("first within 1 % at {first:?} s");
    assert!(first.is_some_and(|t| t < 5.0), "{first:?}");
    let (_, _, paper) = &runs[0];
    let m_paper = *paper.column("m_hat_kg").unwrap().last().unwrap();
    assert!((m_paper - 45.2).abs() > 0.1 * 45.2);
}
