//! The vestibular model against its analytic answers: the exact step
//! responses of the otolith and canal transfer functions (partial
//! fractions), their frequency responses, gravity and rest.

use hexapod_cueing::lti::Lti;
use hexapod_cueing::perception::*;
use nalgebra::Vector3;

/// The otolith's unit step response, by partial fractions:
/// `K[1 + (τa−τL)/(τL−τs)·e^{−t/τL} + (τa−τs)/(τs−τL)·e^{−t/τs}]`.
fn otolith_step(t: f64) -> f64 {
    let (k, ta, tl, ts) = (
        OTOLITH_GAIN,
        OTOLITH_TAU_A_S,
        OTOLITH_TAU_L_S,
        OTOLITH_TAU_S_S,
    );
    k * (1.0 + (ta - tl) / (tl - ts) * (-t / tl).exp() + (ta - ts) / (ts - tl) * (-t / ts).exp())
}

/// The canal's unit step response: `c·s/((s+a)(s+b)(s+c))·(1/s)` summed
/// over its three poles.
fn canal_step(axis: usize, t: f64) -> f64 {
    let (a, b, c) = (
        1.0 / CANAL_TAU_A_S,
        1.0 / CANAL_TAU_L_S[axis],
        1.0 / CANAL_TAU_S_S,
    );
    let r = |p: f64, q: f64, s: f64| c * (-p) / ((q - p) * (s - p)) * (-p * t).exp();
    r(a, b, c) + r(b, a, c) + r(c, a, b)
}

#[test]
fn step_responses_are_exact_at_the_samples() {
    for h in [1e-3, 0.01, 0.05] {
        let mut o = Lti::<2>::new(&otolith(), h);
        let mut worst: f64 = 0.0;
        for k in 0..(30.0 / h) as usize {
            let y = o.step(1.0);
            worst = worst.max((y - otolith_step(k as f64 * h)).abs());
        }
        assert!(worst < 1e-11, "otolith, h = {h}: {worst:e}");
        for axis in 0..3 {
            let mut c = Lti::<3>::new(&canal(axis), h);
            let mut worst: f64 = 0.0;
            for k in 0..(60.0 / h) as usize {
                let y = c.step(1.0);
                worst = worst.max((y - canal_step(axis, k as f64 * h)).abs());
            }
            assert!(worst < 1e-11, "canal {axis}, h = {h}: {worst:e}");
        }
    }
    // the analytic responses start at rest and settle where they should
    assert!(otolith_step(0.0).abs() < 1e-15);
    assert!((otolith_step(200.0) - OTOLITH_GAIN).abs() < 1e-12);
    assert!(canal_step(0, 0.0).abs() < 1e-15 && canal_step(0, 600.0).abs() < 1e-8);
}

/// A sine through the discrete filter, fitted in steady state, against
/// `H(jω)`: the hold delays the input by half a step, `ωh/2` of phase.
#[test]
fn frequency_responses_match_the_transfer_functions() {
    let h = 1e-3;
    for omega in [0.05, 0.3, 1.0, 3.0, 10.0] {
        let check =
            |name: &str, mut step: Box<dyn FnMut(f64) -> f64>, tf: (f64, f64), settle: f64| {
                let period = std::f64::consts::TAU / omega;
                let start = settle.max(5.0 * period);
                let end = start + 4.0 * period;
                // least squares of y on sin, cos and 1 over whole periods
                let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
                let n = (end / h) as usize;
                for k in 0..n {
                    let t = k as f64 * h;
                    let y = step((omega * t).sin());
                    if t >= start {
                        let (s, c) = ((omega * t).sin(), (omega * t).cos());
                        ss += s * s;
                        sc += s * c;
                        cc += c * c;
                        ys += y * s;
                        yc += y * c;
                    }
                }
                let det = ss * cc - sc * sc;
                let (a, b) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
                let (gain, phase) = (a.hypot(b), b.atan2(a));
                let (g, p) = tf;
                let p = p - 0.5 * omega * h;
                assert!(
                    (gain / g - 1.0).abs() < 2e-3,
                    "{name} at {omega} rad/s: gain {gain} vs {g}"
                );
                let dp = (phase - p + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                assert!(
                    dp.abs() < 2e-3,
                    "{name} at {omega} rad/s: phase {phase} vs {p}"
                );
            };
        let mut o = Lti::<2>::new(&otolith(), h);
        check(
            "otolith",
            Box::new(move |u| o.step(u)),
            otolith().gain_phase(omega),
            40.0,
        );
        for axis in 0..3 {
            let mut c = Lti::<3>::new(&canal(axis), h);
            check(
                "canal",
                Box::new(move |u| c.step(u)),
                canal(axis).gain_phase(omega),
                150.0,
            );
        }
    }
    // the otoliths pass a steady force at K; the canals none, and about 1 in their band
    assert!((otolith().gain_phase(0.0).0 - OTOLITH_GAIN).abs() < 1e-15);
    assert!(canal(1).gain_phase(0.0).0 == 0.0);
    let band = canal(1).gain_phase(1.0).0;
    assert!((band - 1.0).abs() < 0.03, "{band}");
}

#[test]
fn gravity_is_pinned_and_a_pilot_at_rest_feels_it_steadily() {
    assert_eq!(G_M_S2, 9.81);
    let model = hexapod_core::Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/flight-sim-6-3.toml"
    ))
    .unwrap();
    assert_eq!(model.gravity_b_m_s2().norm(), G_M_S2);
    let mut v = Vestibular::new(0.01);
    let at_rest = Vector3::new(0.0, 0.0, G_M_S2);
    for _ in 0..10_000 {
        let p = v.step(&at_rest, &Vector3::zeros());
        assert!(
            (p.force_m_s2 - at_rest * OTOLITH_GAIN).norm() < 1e-9,
            "{p:?}"
        );
        assert_eq!(p.rate_rad_s, Vector3::zeros());
    }
    assert_eq!(FORCE_THRESHOLD_M_S2, [0.063, 0.057, 0.154]);
    assert_eq!(RATE_THRESHOLD_DEG_S, [2.04, 2.07, 1.5]);
}
