//! The classical washout's properties: a sustained surge force is given by
//! tilt at no more than the rate limit, the displacement washes out, the
//! force the platform then gives at the head is the scaled vehicle force,
//! and a pilot at rest gets a platform at rest.

use hexapod_cueing::perception::G_M_S2;
use hexapod_cueing::washout::{ClassicalWashout, TEXTBOOK};
use nalgebra::{Rotation3, Vector3};

/// The specific force the platform gives at the {P} origin for its cue:
/// `Rᵀ(a − g)` in the platform's frame.
fn platform_force(c: &hexapod_cueing::cue::Cue) -> Vector3<f64> {
    let r = Rotation3::from_euler_angles(c.rpy_rad.x, c.rpy_rad.y, c.rpy_rad.z);
    r.transpose() * (c.acceleration_m_s2 - Vector3::new(0.0, 0.0, -G_M_S2))
}

#[test]
fn a_pilot_at_rest_gets_a_platform_at_rest() {
    let mut w = ClassicalWashout::new(TEXTBOOK, 0.01);
    for _ in 0..3000 {
        let c = w.step(&Vector3::new(0.0, 0.0, G_M_S2), &Vector3::zeros());
        assert!(
            c.position_m.norm() < 1e-12 && c.rpy_rad.norm() < 1e-12,
            "{c:?}"
        );
    }
}

#[test]
fn a_sustained_surge_force_is_tilt_at_the_rate_limit_and_washes_out() {
    let p = TEXTBOOK;
    let h = 0.01;
    let mut w = ClassicalWashout::new(p, h);
    let surge = 1.0;
    let mut peak_rate: f64 = 0.0;
    let mut peak_x: f64 = 0.0;
    let mut last = None;
    for k in 0..(60.0 / h) as usize {
        let t = k as f64 * h;
        let f = Vector3::new(if t >= 1.0 { surge } else { 0.0 }, 0.0, G_M_S2);
        let c = w.step(&f, &Vector3::zeros());
        peak_rate = peak_rate
            .max(c.tilt_rate_rad_s[1].abs())
            .max(c.tilt_rate_rad_s[0].abs());
        peak_x = peak_x.max(c.position_m.x.abs());
        last = Some(c);
    }
    let c = last.unwrap();
    assert!(peak_rate <= p.tilt_rate_limit_rad_s + 1e-12, "{peak_rate}");
    // the scaled force in steady state, by gravity alone: pitch nose up
    let pitch = -(p.force_scale * surge / G_M_S2).asin();
    assert!(
        (c.rpy_rad.y - pitch).abs() < 1e-6,
        "{} vs {pitch}",
        c.rpy_rad.y
    );
    assert!(
        c.position_m.norm() < 1e-3 * peak_x.max(1e-3),
        "washed out: {:?}",
        c.position_m
    );
    let felt = platform_force(&c);
    assert!((felt.x - p.force_scale * surge).abs() < 1e-4, "{felt:?}");
    // the onset came by translation first: the platform moved forward
    assert!(peak_x > 0.01, "{peak_x}");
}

/// The rates and accelerations the washout gives are the derivatives of its
/// positions and angles (central differences over the step).
#[test]
fn the_cue_rates_are_the_derivatives_of_the_cue() {
    let h = 0.001;
    let mut w = ClassicalWashout::new(TEXTBOOK, h);
    let cues: Vec<_> = (0..8000)
        .map(|k| {
            let t = k as f64 * h;
            let f = Vector3::new(
                (1.3 * t).sin(),
                0.5 * (0.7 * t).cos() - 0.5,
                G_M_S2 + 0.3 * (2.0 * t).sin(),
            );
            let r = Vector3::new(
                0.2 * (1.1 * t).sin(),
                0.1 * (0.9 * t).sin(),
                0.3 * (0.5 * t).sin(),
            );
            w.step(&f, &r)
        })
        .collect();
    let mut worst: f64 = 0.0;
    for k in 1..cues.len() - 1 {
        let (a, b, c) = (&cues[k - 1], &cues[k], &cues[k + 1]);
        let v = (c.position_m - a.position_m) / (2.0 * h);
        let acc = (c.velocity_m_s - a.velocity_m_s) / (2.0 * h);
        worst = worst
            .max((v - b.velocity_m_s).norm())
            .max((acc - b.acceleration_m_s2).norm() * 0.1);
        // the rotational high-pass's part of the rates (no tilt about yaw)
        let yaw_rate = (c.rpy_rad.z - a.rpy_rad.z) / (2.0 * h);
        worst = worst.max((yaw_rate - b.rpy_rate_rad_s.z).abs());
    }
    assert!(worst < 1e-3, "{worst}");
}

/// The pilot-eye-point transform: with the head 1 m above and 0.5 m ahead
/// of {P}, the head — the {P} origin's position plus `R·r`, differentiated
/// twice numerically — moves as the washout without an offset moves {P};
/// and an angular acceleration about pitch is felt at that head as the
/// tangential `α×r`.
#[test]
fn the_head_moves_as_the_filters_say() {
    use hexapod_cueing::cue::Cue;
    use hexapod_cueing::judge::delivered_at;
    let head = Vector3::new(0.5, 0.0, 1.0);
    let h = 0.01;
    let mut plain = ClassicalWashout::new(TEXTBOOK, h);
    let mut eye = ClassicalWashout::new(TEXTBOOK, h).with_head(head);
    let (mut heads, mut wanted) = (Vec::new(), Vec::new());
    for k in 0..400 {
        let t = k as f64 * h;
        // a pitch and yaw manoeuvre, the force at rest: the tilt stays still
        let rate = Vector3::new(0.0, 0.3 * (2.0 * t).sin(), 0.2 * (1.5 * t).sin());
        let f = Vector3::new(0.0, 0.0, G_M_S2);
        let c = eye.step(&f, &rate);
        let r = Rotation3::from_euler_angles(c.rpy_rad.x, c.rpy_rad.y, c.rpy_rad.z);
        heads.push(c.position_m + r * head);
        wanted.push(plain.step(&f, &rate));
    }
    // without the transform, the head of the plain law's platform
    let untransformed: Vec<Vector3<f64>> = wanted
        .iter()
        .map(|c| {
            c.position_m
                + Rotation3::from_euler_angles(c.rpy_rad.x, c.rpy_rad.y, c.rpy_rad.z) * head
        })
        .collect();
    let (mut worst, mut without): (f64, f64) = (0.0, 0.0);
    for k in 1..heads.len() - 1 {
        let second = |p: &[Vector3<f64>]| (p[k + 1] - p[k] * 2.0 + p[k - 1]) / (h * h);
        worst = worst.max((second(&heads) - wanted[k].acceleration_m_s2).norm());
        without = without.max((second(&untransformed) - wanted[k].acceleration_m_s2).norm());
        assert!((heads[k] - head - wanted[k].position_m).norm() < 1e-12);
    }
    // the second difference of cues from inputs held over 10 ms steps is
    // good to about 1 %; without the transform the head is 30 times off
    assert!(worst < 1e-2, "{worst} m/s²");
    assert!(without > 30.0 * worst, "{without} against {worst} m/s²");
    // α about pitch with the head 1 m up: the head accelerates along +x
    let cue = Cue {
        rpy_accel_rad_s2: Vector3::new(0.0, 0.5, 0.0),
        ..Cue::default()
    };
    let felt = delivered_at(&cue, &Vector3::new(0.0, 0.0, 1.0));
    assert!((felt.force_m_s2 - Vector3::new(0.5, 0.0, G_M_S2)).norm() < 1e-12);
}
