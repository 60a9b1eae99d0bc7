//! Honegger, Codourey & Burdet's linear form on the shipped Hexaglides: the
//! effective parameters against hand values, `Φ·p` against the engine's
//! inverse dynamics, and what the paper's twelve leave out.

use hexapod_control::adaptive_feedforward::{
    effective_parameters, paper_regressor, FrictionColumns, PaperRegressor, NAMES,
};
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::{DMatrix, DVector, Vector6};
use proptest::prelude::*;

fn model(name: &str) -> Model {
    Model::load(format!(
        "{}/../../models/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The effective truth, by hand from the model files: the slider with half a
/// bar, the platform with six bar halves at its joints (whose y values sum to
/// −0.32 m), the inertias about {T}'s origin; for the uniform bar the
/// transverse inertia beyond the halves, `10·0.92²/12 − 10·0.92²/4`.
#[test]
fn effective_parameters_are_the_lumped_bodies() {
    let lumped = effective_parameters(&model("hexaglide")).unwrap();
    let half = 5.0;
    let joints: [(f64, f64); 6] = [
        (0.07, -0.20),
        (-0.07, -0.20),
        (0.23, -0.16),
        (-0.23, -0.16),
        (0.07, 0.20),
        (-0.07, 0.20),
    ];
    let sum = |f: &dyn Fn(f64, f64) -> f64| joints.iter().map(|&(x, y)| f(x, y)).sum::<f64>();
    let want = [
        ("m_s", 155.0 + half),
        ("b1", 120.0),
        ("b6", 120.0),
        ("m7", 45.0 + 6.0 * half),
        ("m7_rz", 45.0 * 0.4),
        ("m7_ry", half * sum(&|_, y| y)),
        ("I7xx", 14.347 + 45.0 * 0.16 + half * sum(&|_, y| y * y)),
        ("I7yy", 14.347 + 45.0 * 0.16 + half * sum(&|x, _| x * x)),
        ("I7zz", 2.340 + half * sum(&|x, y| x * x + y * y)),
        ("dI_bar", 0.0),
    ];
    for (name, value) in want {
        let k = NAMES.iter().position(|n| *n == name).unwrap();
        assert!(
            (lumped[k] - value).abs() < 1e-9,
            "{name}: {} vs {value}",
            lumped[k]
        );
    }
    assert!((lumped[12] + 1.6).abs() < 1e-12);
    let rigid = effective_parameters(&model("hexaglide-rigid")).unwrap();
    assert!((rigid[13] - (10.0 * 0.92 * 0.92 / 12.0 - 10.0 * 0.92 * 0.92 / 4.0)).abs() < 1e-9);
    for k in 0..13 {
        assert!((rigid[k] - lumped[k]).abs() < 1e-9, "{}", NAMES[k]);
    }
}

fn state() -> impl Strategy<Value = (Vector6<f64>, Vector6<f64>, Vector6<f64>)> {
    let six = |a: f64, b: f64| {
        (-a..a, -a..a, -a..a, -b..b, -b..b, -b..b)
            .prop_map(|(x, y, z, r, p, w)| Vector6::new(x, y, z, r, p, w))
    };
    (six(0.05, 0.1), six(0.3, 0.5), six(3.0, 5.0))
}

/// Forces of `Φ·p` over the first `n` parameters against the engine's
/// inverse dynamics (Coulomb friction as the model regularizes it).
fn mismatch(m: &Model, n: usize, x: &Vector6<f64>, v: &Vector6<f64>, a: &Vector6<f64>) -> f64 {
    let mut data = m.make_data();
    let pose = Pose::from_coordinates(&(m.home().coordinates() + x));
    let (twist, accel) = (TaskVector::from(*v), TaskVector::from(*a));
    let phi = paper_regressor(m, &mut data, &pose, &twist, &accel, FrictionColumns::Model).unwrap();
    let p = effective_parameters(m).unwrap();
    let form = phi.columns(0, n) * p.rows(0, n);
    let exact = *dynamics::inverse(
        m,
        &mut data,
        &pose,
        &twist,
        &accel,
        &TaskVector::zeros(),
        FrictionMode::Included,
    )
    .unwrap();
    (form - exact).amax() / exact.amax().max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// With `m7_ry` the form is the lumped machine's dynamics; with `dI_bar`
    /// too, the uniform bars'.
    #[test]
    fn paper_form_is_the_inverse_dynamics((x, v, a) in state()) {
        prop_assert!(mismatch(&model("hexaglide"), 13, &x, &v, &a) < 1e-9);
        prop_assert!(mismatch(&model("hexaglide-rigid"), 14, &x, &v, &a) < 1e-9);
        // the paper's own machine: its twelve are the whole dynamics
        prop_assert!(mismatch(&model("hexaglide-paper"), 12, &x, &v, &a) < 1e-9);
    }
}

/// The machine of the paper's Table 1: its effective parameters are Table
/// 1's actual values (`PAPER_ACTUAL`) except `m7·r_z`, no first moment
/// across and no bar inertia beyond the paper's form; and Table 1's own
/// `m7·r_z` could not belong to the same body — its centre of mass 1.237 m
/// from {T}'s origin would need an inertia across z of at least
/// `(m7·r_z)²/m7` about that origin, three times Table 1's.
#[test]
fn the_papers_machine_has_table_1s_parameters_as_near_as_a_body_can() {
    use hexapod_control::adaptive_feedforward::PAPER_ACTUAL;
    let p = effective_parameters(&model("hexaglide-paper")).unwrap();
    for (k, name) in NAMES.iter().enumerate() {
        let want = match *name {
            "m7_rz" => 45.0 * 0.6729207,
            "m7_ry" | "dI_bar" => 0.0,
            _ => PAPER_ACTUAL[k].unwrap(),
        };
        assert!(
            (p[k] - want).abs() < 1e-5 * want.abs().max(1.0),
            "{name}: {} vs {want}",
            p[k]
        );
    }
    let k = |n: &str| NAMES.iter().position(|x| *x == n).unwrap();
    let (m7, m7rz, ixx, izz) = (
        PAPER_ACTUAL[k("m7")].unwrap(),
        PAPER_ACTUAL[k("m7_rz")].unwrap(),
        PAPER_ACTUAL[k("I7xx")].unwrap(),
        PAPER_ACTUAL[k("I7zz")].unwrap(),
    );
    assert!(m7rz * m7rz / m7 > 3.0 * ixx);
    // the nearest body: the inertia about the centre of mass a thin plate's,
    // I_xx = I_yy = I_zz / 2, on the triangle inequality's edge
    let across = p[k("I7xx")] - p[k("m7_rz")].powi(2) / p[k("m7")];
    assert!((across - izz / 2.0).abs() < 1e-5, "{across}");
}

/// The regressor along the learning scenario's translation about home (x
/// 0.10 m at 1.0 Hz, y 0.08 m at 0.7 Hz, z 0.06 m at 1.3 Hz), at 400 instants.
fn along_translation(m: &Model) -> Vec<PaperRegressor> {
    let mut data = m.make_data();
    let w = [1.0, 0.7, 1.3].map(|f: f64| std::f64::consts::TAU * f);
    let amp = [0.10, 0.08, 0.06];
    let per_axis =
        |f: &dyn Fn(usize) -> f64| Vector6::from_fn(|i, _| if i < 3 { f(i) } else { 0.0 });
    (0..400)
        .map(|k| {
            let t = 1.0 + k as f64 * 0.045;
            let x = per_axis(&|i| amp[i] * (w[i] * t).sin());
            let v = per_axis(&|i| amp[i] * w[i] * (w[i] * t).cos());
            let a = per_axis(&|i| -amp[i] * w[i] * w[i] * (w[i] * t).sin());
            let pose = Pose::from_coordinates(&(m.home().coordinates() + x));
            paper_regressor(
                m,
                &mut data,
                &pose,
                &TaskVector::from(v),
                &TaskVector::from(a),
                FrictionColumns::Model,
            )
            .unwrap()
        })
        .collect()
}

/// What the paper's twelve leave out. Along the translation of the learning
/// scenario, the missing first moment `m7_ry·Φ_ry` is 2–14 % of the largest
/// slider force at each instant, and the best least-squares fit of the
/// parameters translation excites leaves exactly the part of it outside
/// their span; the fit is then off by up to 10 % in the platform's mass.
#[test]
fn twelve_parameters_miss_the_first_moment_by_what_it_predicts() {
    let m = model("hexaglide");
    let p = effective_parameters(&m).unwrap();
    let (mut rows, mut forces, mut missing) = (Vec::new(), Vec::new(), Vec::new());
    let (mut share_lo, mut share_hi) = (f64::MAX, 0.0_f64);
    for phi in along_translation(&m) {
        let tau = phi.columns(0, 13) * p.rows(0, 13);
        let ry = phi.column(12) * p[12];
        let share = ry.amax() / tau.amax();
        share_lo = share_lo.min(share);
        share_hi = share_hi.max(share);
        for i in 0..6 {
            // translation excites the masses, frictions and m7·r_z alone
            rows.push(phi.row(i).columns(0, 9).into_owned());
            forces.push(tau[i]);
            missing.push(ry[i]);
        }
    }
    assert!(
        share_lo > 0.02 && share_hi < 0.15,
        "{share_lo} … {share_hi}"
    );
    let a = DMatrix::from_rows(&rows);
    let b = DVector::from_vec(forces);
    let fit = a.clone().svd(true, true).solve(&b, 1e-12).unwrap();
    let residual = &b - &a * &fit;
    // the residual is the missing column's part outside the twelve's span
    let r = DVector::from_vec(missing);
    let coeffs = a.clone().svd(true, true).solve(&r, 1e-12).unwrap();
    let predicted = &r - &a * coeffs;
    assert!((&residual - &predicted).amax() < 1e-9 * b.amax());
    // the residual is at most a few per cent of the largest force, up to
    // 15 % of the forces of an instant
    let per_instant = (0..b.len() / 6)
        .map(|k| residual.rows(6 * k, 6).amax() / b.rows(6 * k, 6).amax())
        .fold(0.0, f64::max);
    assert!(per_instant > 0.05 && per_instant < 0.2, "{per_instant}");
    // and the fit pays for it in the platform's mass and first moment:
    // m7 ≈ 10 % low, m7·r_z ≈ 7 % high, where the thirteen fit exactly
    let off = |k: usize| (fit[k] - p[k]) / p[k];
    assert!(off(7) < -0.05 && off(7) > -0.15, "m7 {}", off(7));
    assert!(off(8) > 0.03 && off(8) < 0.12, "m7_rz {}", off(8));
}

/// On the uniform bars the thirteen leave out `dI_bar·Φ_dI`: along the
/// translation up to about 2 % of the largest slider force of the run
/// (7 % of the forces of an instant).
#[test]
fn thirteen_parameters_miss_the_uniform_bars_inertia() {
    let m = model("hexaglide-rigid");
    let p = effective_parameters(&m).unwrap();
    let (mut worst, mut part, mut peak) = (0.0_f64, 0.0_f64, 0.0_f64);
    for phi in along_translation(&m) {
        let tau = phi * p;
        let di = (phi.column(13) * p[13]).amax();
        worst = worst.max(di / tau.amax());
        part = part.max(di);
        peak = peak.max(tau.amax());
    }
    let global = part / peak;
    assert!(global > 0.01 && global < 0.03, "{global}");
    assert!(worst < 0.1, "{worst}");
}
