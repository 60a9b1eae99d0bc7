//! Design analysis against answers found another way: travel against
//! bisection on each leg's own length, the UPS determinant along a line
//! against its cubic, worst-case forces against every corner of the box.

use hexapod_core::analysis::singularity::{distance_along, ups_determinant_polynomial};
use hexapod_core::analysis::sizing::peak_forces;
use hexapod_core::analysis::travel::{travel, Axis};
use hexapod_core::analysis::Limit;
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::Vector3;

fn shipped(name: &str) -> Model {
    Model::load(format!(
        "{}/../../models/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// Along z from home every leg of the flight simulator lengthens alike:
/// travel ends where the first leg reaches its maximum (up) or minimum
/// (down), found here by bisecting each leg's own length.
#[test]
fn travel_along_z_ends_where_a_leg_reaches_its_range_end() {
    let m = shipped("flight-sim-6-3");
    let mut d = m.make_data();
    let [down, up] = travel(&m, &mut d, m.home(), Axis::Z);
    let length = |d: &mut hexapod_core::Data, z: f64, k: usize| {
        inverse_position(&m, d, &Axis::Z.moved(m.home(), z)).unwrap()[k]
    };
    let solve = |d: &mut hexapod_core::Data, target: f64, k: usize, mut lo: f64, mut hi: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (length(d, mid, k) - target) * (length(d, lo, k) - target) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let r = m.legs()[0].range;
    let top = (0..6)
        .map(|k| solve(&mut d, r.max_m, k, 0.0, 1.0))
        .fold(f64::INFINITY, f64::min);
    let bottom = (0..6)
        .map(|k| solve(&mut d, r.min_m, k, -1.0, 0.0))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((up.at - top).abs() < 1e-9, "{} vs {top}", up.at);
    assert!((down.at - bottom).abs() < 1e-9, "{} vs {bottom}", down.at);
    assert!(
        matches!(up.limit, Some(Limit::JointMax { slider: false, .. })),
        "{:?}",
        up.limit
    );
    assert!(
        matches!(down.limit, Some(Limit::JointMin { slider: false, .. })),
        "{:?}",
        down.limit
    );
    assert_eq!(
        up.limit
            .unwrap()
            .to_string()
            .split(' ')
            .skip(2)
            .collect::<Vec<_>>()
            .join(" "),
        "at its maximum length"
    );
}

/// Every axis of every machine: the end is feasible, a hair beyond is not,
/// and the limit named is the one found there.
#[test]
fn every_travel_end_is_the_edge_of_the_feasible_poses() {
    use hexapod_core::analysis::{home_sign, limit_at};
    for name in ["flight-sim-6-3", "hexaslide", "hexaglide"] {
        let m = shipped(name);
        let mut d = m.make_data();
        let sign = home_sign(&m, &mut d);
        for axis in Axis::ALL {
            for end in travel(&m, &mut d, m.home(), axis) {
                let Some(limit) = end.limit else { continue };
                let inside = axis.moved(m.home(), end.at * (1.0 - 1e-9));
                let beyond = axis.moved(m.home(), end.at + end.at.signum() * 1e-9);
                assert_eq!(limit_at(&m, &mut d, &inside, sign), None, "{name} {axis:?}");
                assert_eq!(
                    limit_at(&m, &mut d, &beyond, sign),
                    Some(limit),
                    "{name} {axis:?}"
                );
            }
        }
    }
}

/// The UPS determinant along a line at a fixed (tilted) orientation is a
/// cubic: the interpolated degree-4 to 6 coefficients vanish, and the
/// nearest sign change found by search is the cubic's nearest root.
#[test]
fn ups_determinant_along_a_line_is_a_cubic_whose_root_the_search_finds() {
    let m = shipped("flight-sim-6-3");
    let tilted = Pose::from_rpy(
        Vector3::new(0.02, -0.01, 1.05),
        Vector3::new(0.1, -0.2, 0.3),
    );
    // downwards the platform meets the base's plane, where it is singular
    for dir in [-Vector3::z(), Vector3::new(0.3, -0.5, -0.8).normalize()] {
        let c = ups_determinant_polynomial(&m, &tilted, &dir).unwrap();
        let big = c.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        for (k, ck) in c.iter().enumerate().skip(4) {
            assert!(ck.abs() < 1e-9 * big, "c{k} = {ck:e} of {big:e}");
        }
        // the smallest positive root of c0 + c1 s + c2 s² + c3 s³ (here in
        // units of 0.1 m, as interpolated: s in metres then)
        let p = |s: f64| c[0] + s * (c[1] + s * (c[2] + s * c[3]));
        let mut root = None;
        let mut s = 0.0;
        while s < 3.0 {
            if p(s) * p(s + 1e-3) <= 0.0 {
                let (mut lo, mut hi) = (s, s + 1e-3);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if p(lo) * p(mid) <= 0.0 {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                root = Some(lo);
                break;
            }
            s += 1e-3;
        }
        let mut d = m.make_data();
        let found = distance_along(&m, &mut d, &tilted, &dir, false, 3.0);
        match (root, found) {
            (Some(r), Some(f)) => assert!((r - f).abs() < 1e-9 && f > 0.5, "{r} vs {f}"),
            other => panic!("expected a singularity within 3 m: {other:?}"),
        }
    }
}

/// The worst case over the box is attained at a corner, and no corner
/// exceeds it: checked against all 64 corners through inverse dynamics.
#[test]
fn peak_forces_are_the_worst_corner_of_the_box() {
    for name in ["flight-sim-6-3", "hexaslide", "hexaglide"] {
        let m = shipped(name);
        let mut d = m.make_data();
        let pose = m
            .home()
            .perturbed(&TaskVector::new(0.01, -0.01, 0.005, 0.02, 0.01, -0.02));
        let twist = TaskVector::new(0.1, 0.0, -0.05, 0.0, 0.2, 0.1);
        let center = TaskVector::new(0.5, 0.0, 0.0, 0.0, 1.0, 0.0);
        let half = TaskVector::new(5.0, 5.0, 5.0, 10.0, 10.0, 10.0);
        let peaks = peak_forces(&m, &mut d, &pose, &twist, &center, &half).unwrap();
        let none = TaskVector::zeros();
        let mut worst = [0.0_f64; 6];
        for corner in 0..64 {
            let a = TaskVector::from_fn(|j, _| {
                center[j]
                    + if corner >> j & 1 == 1 {
                        half[j]
                    } else {
                        -half[j]
                    }
            });
            let f = dynamics::inverse(&m, &mut d, &pose, &twist, &a, &none, FrictionMode::Included)
                .unwrap();
            for i in 0..6 {
                worst[i] = worst[i].max(f[i].abs());
            }
        }
        for i in 0..6 {
            assert!(
                (peaks[i].force_n - worst[i]).abs() <= 1e-9 * worst[i],
                "{name} {i}: {} vs {}",
                peaks[i].force_n,
                worst[i]
            );
            let f = dynamics::inverse(
                &m,
                &mut d,
                &pose,
                &twist,
                &peaks[i].corner,
                &none,
                FrictionMode::Included,
            )
            .unwrap();
            assert!((f[i].abs() - peaks[i].force_n).abs() <= 1e-9 * worst[i]);
        }
    }
}

/// The slice integrator on one spherical shell, whose line lengths are
/// known in closed form: 4/3·π·(R³ − r³).
#[test]
fn slices_integrate_a_shell_to_its_volume() {
    use hexapod_core::analysis::volume::{integrate, Bounds};
    let (r, big) = (0.95, 1.6);
    let mut length = |x: f64, z: f64| {
        let rho2 = x * x + z * z;
        let outer = (big * big - rho2).max(0.0).sqrt();
        let inner = (r * r - rho2).max(0.0).sqrt();
        2.0 * (outer - inner)
    };
    let b = Bounds {
        min: Vector3::repeat(-big),
        max: Vector3::repeat(big),
    };
    let v = integrate(&mut length, &b, 1e-6);
    let exact = 4.0 / 3.0 * std::f64::consts::PI * (big.powi(3) - r.powi(3));
    assert!((v / exact - 1.0).abs() < 1e-5, "{v} vs {exact}");
}

/// The constant-orientation workspace's volume by slices against a Monte
/// Carlo estimate of 10⁷ samples, within four of its standard errors,
/// with and without passive limits.
#[test]
fn workspace_volume_agrees_with_monte_carlo() {
    use hexapod_core::analysis::volume::{bounds, volume};
    use hexapod_core::analysis::{home_sign, limit_at};
    // the shipped machines, and with tight passive limits (cones and links
    // that bind at these orientations: the edges found by their quadratics
    // for UPS, bracketed for PUS and for the links)
    let tight = |name: &str, extra: &str| {
        let path = format!("{}/../../models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap() + extra;
        Model::from_toml_str(&text, &path).unwrap()
    };
    let cases = [
        ("flight-sim-6-3", shipped("flight-sim-6-3"), [0.0; 3]),
        ("hexaslide", shipped("hexaslide"), [0.0; 3]),
        // lines along its rails, where the Jacobian is constant
        ("hexaglide", shipped("hexaglide"), [0.0; 3]),
        (
            "flight-sim-6-3, 25° cones, 0.1 m legs",
            tight(
                "flight-sim-6-3",
                "\n[passive_limits]\nbase_cone_deg = 25.0\nplatform_cone_deg = 25.0\nlink_radius_m = 0.1\n",
            ),
            [5.0, 5.0, 5.0],
        ),
        (
            "hexaslide, 30° cones, 0.03 m links",
            tight(
                "hexaslide",
                "\n[passive_limits]\nbase_cone_deg = 30.0\nplatform_cone_deg = 30.0\nlink_radius_m = 0.03\n",
            ),
            [0.0; 3],
        ),
    ];
    for (name, m, rpy_deg) in cases {
        let mut d = m.make_data();
        let rotation = Pose::from_rpy(
            Vector3::zeros(),
            Vector3::from(rpy_deg).map(f64::to_radians),
        )
        .rotation;
        let v = volume(&m, &mut d, &rotation, 1e-5);
        let b = bounds(&m, &rotation);
        let sign = home_sign(&m, &mut d);
        // a fixed low-discrepancy-free generator: SplitMix64
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut next = || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 10_000_000;
        let mut hits = 0usize;
        for _ in 0..n {
            let p = Vector3::new(
                b.min.x + (b.max.x - b.min.x) * next(),
                b.min.y + (b.max.y - b.min.y) * next(),
                b.min.z + (b.max.z - b.min.z) * next(),
            );
            if limit_at(
                &m,
                &mut d,
                &Pose {
                    position_m: p,
                    rotation,
                },
                sign,
            )
            .is_none()
            {
                hits += 1;
            }
        }
        let box_v = (b.max - b.min).product();
        let frac = hits as f64 / n as f64;
        let mc = box_v * frac;
        let sigma = box_v * (frac * (1.0 - frac) / n as f64).sqrt();
        eprintln!("{name}: slices {v:.6e} m³, Monte Carlo {mc:.6e} ± {sigma:.1e} m³");
        assert!(
            (v - mc).abs() < 4.0 * sigma,
            "{name}: {v} vs {mc} ± {sigma}"
        );
    }
}

/// The segments' distance against a dense search over both parameters,
/// refined: never above it, and within its resolution.
#[test]
fn segment_distance_is_the_closest_approach() {
    use hexapod_core::analysis::passive::segment_distance;
    let mut state = 7_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for case in 0..300 {
        let mut v = || Vector3::new(next(), next(), next());
        let (p0, mut p1, q0, mut q1) = (v(), v(), v(), v());
        // parallel and degenerate segments too
        if case % 10 == 0 {
            q1 = q0 + (p1 - p0) * 0.7;
        }
        if case % 17 == 0 {
            p1 = p0;
        }
        let d = segment_distance(&p0, &p1, &q0, &q1);
        let at = |s: f64, t: f64| ((p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t)).norm();
        let n = 200;
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for i in 0..=n {
            for j in 0..=n {
                let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
                let x = at(s, t);
                if x < best.0 {
                    best = (x, s, t);
                }
            }
        }
        assert!(
            d <= best.0 + 1e-12,
            "case {case}: {d} above the search's {}",
            best.0
        );
        assert!(
            best.0 - d < 2e-2,
            "case {case}: {d} far below the search's {}",
            best.0
        );
        // the minimum is attained: a point pair at distance d exists (refine the search)
        let (mut s, mut t, mut h) = (best.1, best.2, 1.0 / n as f64);
        for _ in 0..60 {
            let mut moved = false;
            for (ds, dt) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
                let (s2, t2) = ((s + ds).clamp(0.0, 1.0), (t + dt).clamp(0.0, 1.0));
                if at(s2, t2) < at(s, t) {
                    (s, t) = (s2, t2);
                    moved = true;
                }
            }
            if !moved {
                h *= 0.5;
            }
        }
        let refined = at(s, t);
        assert!(
            d <= refined + 1e-12 && refined - d < 1e-7,
            "case {case}: {d} vs refined {refined}"
        );
    }
}

/// Where travel ends at a joint's cone, the angle between the leg and the
/// cone's axis — from the geometry of the model's legs, not from `Data` —
/// is the cone's half-angle.
#[test]
fn travel_ends_at_the_cone_where_the_joint_angle_is_its_half_angle() {
    use hexapod_core::leg::LegKind;
    let m = shipped("flight-sim-6-3-limits");
    let mut d = m.make_data();
    let home = *m.home();
    let leg_vector = |pose: &Pose, i: usize| {
        let leg = &m.legs()[i];
        let LegKind::Ups(u) = &leg.kind else {
            unreachable!()
        };
        pose.position_m + pose.rotation * leg.platform_joint_p_m - u.base_joint_b_m
    };
    let mut seen = 0;
    for axis in [Axis::Roll, Axis::Pitch] {
        for end in travel(&m, &mut d, &home, axis) {
            let Some(Limit::PlatformJointCone { leg }) = end.limit else {
                continue;
            };
            let pose = axis.moved(&home, end.at);
            // the cone's axis: the leg's direction at home, turning with the platform
            let axis_p = home.rotation.inverse() * leg_vector(&home, leg).normalize();
            let angle = (pose.rotation * axis_p).angle(&leg_vector(&pose, leg));
            assert!(
                (angle - 45f64.to_radians()).abs() < 1e-9,
                "{axis:?} end {}: leg {} at {}°",
                end.at,
                leg + 1,
                angle.to_degrees()
            );
            seen += 1;
        }
    }
    assert!(seen >= 3, "the 45° platform cones stop roll and pitch");
    // the same machine without its passive limits goes further
    let free = shipped("flight-sim-6-3");
    let mut df = free.make_data();
    let [lo, hi] = travel(&free, &mut df, &home, Axis::Roll);
    let [llo, lhi] = travel(&m, &mut d, &home, Axis::Roll);
    assert!(lo.at < llo.at && hi.at > lhi.at);
}

/// The piece of the workspace that holds home, where the answer is known:
/// the Hexaglide's platform cannot rise through the plane of rails 1 and 3
/// (z = 0), where all its joints and those two rails are coplanar and the
/// Jacobian is singular — its determinant only touches zero there, without
/// changing sign. So home's piece is the feasible set below z = 0, checked
/// against 10⁷ samples.
#[test]
fn the_connected_volume_stops_at_a_singular_plane() {
    use hexapod_core::analysis::volume::{bounds, connected_volume};
    use hexapod_core::analysis::{home_sign, limit_at, relative_determinant};
    let m = shipped("hexaglide");
    let mut d = m.make_data();
    let home = *m.home();
    let v = connected_volume(&m, &mut d, &home, 1e-4);
    assert_eq!(v.pieces, 2, "{v:?}");
    let b = bounds(&m, &home.rotation);
    let sign = home_sign(&m, &mut d);
    let mut state = 0x5151_2020_7373_abcd_u64;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    // the plane is singular wherever the legs reach it
    let mut on_plane = 0;
    for _ in 0..2000 {
        let p = Vector3::new(
            b.min.x + (b.max.x - b.min.x) * next(),
            b.min.y + (b.max.y - b.min.y) * next(),
            0.0,
        );
        let pose = Pose {
            position_m: p,
            rotation: home.rotation,
        };
        if inverse_position(&m, &mut d, &pose).is_ok() {
            assert!(relative_determinant(&m, &d).abs() < 1e-12, "{p:?}");
            on_plane += 1;
        }
    }
    assert!(on_plane > 100);
    let n = 10_000_000;
    let (mut below, mut all) = (0usize, 0usize);
    for _ in 0..n {
        let p = Vector3::new(
            b.min.x + (b.max.x - b.min.x) * next(),
            b.min.y + (b.max.y - b.min.y) * next(),
            b.min.z + (b.max.z - b.min.z) * next(),
        );
        let pose = Pose {
            position_m: p,
            rotation: home.rotation,
        };
        if limit_at(&m, &mut d, &pose, sign).is_none() {
            all += 1;
            below += usize::from(p.z < 0.0);
        }
    }
    let box_v = (b.max - b.min).product();
    let estimate = |hits: usize| {
        let f = hits as f64 / n as f64;
        (box_v * f, box_v * (f * (1.0 - f) / n as f64).sqrt())
    };
    let ((cb, sb), (ca, sa)) = (estimate(below), estimate(all));
    eprintln!(
        "hexaglide: home's piece {:.5} vs below the plane {cb:.5} ± {sb:.1e} m³; all {:.5} vs {ca:.5} ± {sa:.1e} m³",
        v.connected_m3, v.all_m3
    );
    assert!((v.connected_m3 - cb).abs() < 4.0 * sb);
    assert!((v.all_m3 - ca).abs() < 4.0 * sa);
}

/// A tilt towards azimuth 0 is a turn about y, towards 90° a turn about −x:
/// the orientation workspace's largest tilts there are the travel's pitch
/// and roll ends.
#[test]
fn tilts_along_the_axes_are_the_rotation_travel() {
    use hexapod_core::analysis::home_sign;
    use hexapod_core::analysis::region::max_tilt;
    for name in ["flight-sim-6-3-limits", "hexaslide"] {
        let m = shipped(name);
        let mut d = m.make_data();
        let home = *m.home();
        let sign = home_sign(&m, &mut d);
        let [_, pitch_hi] = travel(&m, &mut d, &home, Axis::Pitch);
        let [roll_lo, _] = travel(&m, &mut d, &home, Axis::Roll);
        let t0 = max_tilt(&m, &mut d, &home, 0.0, 0.0, sign);
        let t90 = max_tilt(&m, &mut d, &home, std::f64::consts::FRAC_PI_2, 0.0, sign);
        assert!(
            (t0.tilt_rad - pitch_hi.at).abs() < 1e-9,
            "{name}: {t0:?} vs {pitch_hi:?}"
        );
        assert!(
            (t90.tilt_rad + roll_lo.at).abs() < 1e-9,
            "{name}: {t90:?} vs {roll_lo:?}"
        );
        assert_eq!(t0.limit, pitch_hi.limit);
    }
}

/// The largest cube and tilt cone are feasible throughout (10⁵ samples
/// each inside them) and cannot grow: a slightly larger one has infeasible
/// poses on its surface.
#[test]
fn the_largest_cube_and_cone_are_feasible_and_cannot_grow() {
    use hexapod_core::analysis::region::{largest_cube, largest_tilt_cone, tilt_torsion};
    use hexapod_core::analysis::{home_sign, limit_at};
    let mut state = 99_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for name in ["flight-sim-6-3", "hexaslide", "hexaglide"] {
        let m = shipped(name);
        let mut d = m.make_data();
        let home = *m.home();
        let sign = home_sign(&m, &mut d);
        let cube = largest_cube(&m, &mut d, &home, 25);
        let h = cube.half_side_m;
        assert!(
            h > 0.05 && h < 1.0 && cube.limit.is_some(),
            "{name}: {cube:?}"
        );
        let at = |p: Vector3<f64>| Pose {
            position_m: p,
            rotation: home.rotation,
        };
        for _ in 0..100_000 {
            let p =
                home.position_m + Vector3::new(next(), next(), next()).map(|u| (2.0 * u - 1.0) * h);
            assert_eq!(
                limit_at(&m, &mut d, &at(p), sign),
                None,
                "{name}: {p:?} in the cube"
            );
        }
        // a cube a micrometre larger holds a pose that is not feasible
        let p = cube.beyond_m.unwrap();
        let off = (p - home.position_m).abs().max();
        assert!(off > h && off < h + 1e-6, "{name}: {off} vs {h}");
        assert_eq!(limit_at(&m, &mut d, &at(p), sign), cube.limit, "{name}");
        let (cone, azimuth, _) = largest_tilt_cone(&m, &mut d, &home);
        let tilted = |phi: f64, theta: f64| Pose {
            position_m: home.position_m,
            rotation: tilt_torsion(phi, theta, 0.0) * home.rotation,
        };
        for _ in 0..100_000 {
            let pose = tilted(std::f64::consts::TAU * next(), cone * next().sqrt());
            assert_eq!(
                limit_at(&m, &mut d, &pose, sign),
                None,
                "{name}: inside the cone"
            );
        }
        assert!(limit_at(&m, &mut d, &tilted(azimuth, cone + 1e-6), sign).is_some());
        eprintln!(
            "{name}: cube ±{h:.6} m, cone {:.4}° towards {:.2}°",
            cone.to_degrees(),
            azimuth.to_degrees()
        );
    }
}

/// The bound over a box of twists and accelerations is never below a force
/// reached in the boxes — every corner of both (64 × 64) and random inner
/// points — and the corners' largest is what `reached_n` says.
#[test]
fn force_bounds_hold_over_the_velocity_box() {
    use hexapod_core::analysis::sizing::force_bounds;
    let mut state = 5_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    for name in ["flight-sim-6-3", "hexaglide"] {
        let m = shipped(name);
        let mut d = m.make_data();
        let home = *m.home();
        let v0 = TaskVector::new(0.1, -0.05, 0.0, 0.0, 0.1, 0.0);
        let s = TaskVector::new(0.4, 0.4, 0.3, 0.5, 0.5, 0.5);
        let a0 = TaskVector::zeros();
        let r = TaskVector::new(3.0, 3.0, 3.0, 5.0, 5.0, 5.0);
        let bounds = force_bounds(&m, &mut d, &home, (&v0, &s), (&a0, &r)).unwrap();
        let none = TaskVector::zeros();
        let mut corner_max = [0.0_f64; 6];
        let sign = |bit: u32, k: usize| if bit >> k & 1 == 1 { 1.0 } else { -1.0 };
        for cv in 0..64_u32 {
            let v = TaskVector::from_fn(|j, _| v0[j] + sign(cv, j) * s[j]);
            for ca in 0..64_u32 {
                let a = TaskVector::from_fn(|j, _| a0[j] + sign(ca, j) * r[j]);
                let f =
                    *dynamics::inverse(&m, &mut d, &home, &v, &a, &none, FrictionMode::Included)
                        .unwrap();
                for i in 0..6 {
                    corner_max[i] = corner_max[i].max(f[i].abs());
                    assert!(f[i].abs() <= bounds[i].force_n, "{name} leg {i}");
                }
            }
        }
        for _ in 0..20_000 {
            let v = TaskVector::from_fn(|j, _| v0[j] + next() * s[j]);
            let a = TaskVector::from_fn(|j, _| a0[j] + next() * r[j]);
            let f = *dynamics::inverse(&m, &mut d, &home, &v, &a, &none, FrictionMode::Included)
                .unwrap();
            for i in 0..6 {
                assert!(f[i].abs() <= bounds[i].force_n, "{name} leg {i} inside");
            }
        }
        for i in 0..6 {
            assert!(
                (corner_max[i] - bounds[i].reached_n).abs() < 1e-9 * corner_max[i],
                "{name} leg {i}"
            );
            eprintln!(
                "{name} leg {}: bound {:.1} N, corners {:.1} N",
                i + 1,
                bounds[i].force_n,
                corner_max[i]
            );
        }
    }
}

/// The envelope over a grid is the largest of each pose's worst case, on
/// however many threads.
#[test]
fn the_envelope_is_the_largest_worst_case_over_the_poses() {
    use hexapod_core::analysis::sizing::envelope;
    use hexapod_core::analysis::{home_sign, limit_at};
    let m = shipped("hexaslide");
    let mut d = m.make_data();
    let home = *m.home();
    let sign = home_sign(&m, &mut d);
    let poses: Vec<Pose> = (0..1000)
        .map(|k| Pose {
            position_m: home.position_m
                + Vector3::new((k % 10) as f64, ((k / 10) % 10) as f64, (k / 100) as f64)
                    .map(|u| (u - 4.5) * 0.03),
            rotation: home.rotation,
        })
        .collect();
    let half = TaskVector::new(2.0, 2.0, 2.0, 4.0, 4.0, 4.0);
    let feasible = |d: &mut hexapod_core::Data, p: &Pose| limit_at(&m, d, p, sign).is_none();
    let go = std::sync::atomic::AtomicBool::new(false);
    let one = envelope(&m, &poses, &half, 1, &feasible, &go);
    let three = envelope(&m, &poses, &half, 3, &feasible, &go);
    assert_eq!((one.peak_force_n, one.at), (three.peak_force_n, three.at));
    let bits = |e: &hexapod_core::analysis::sizing::Envelope| {
        e.per_pose_n.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&one), bits(&three));
    assert_eq!(one.evaluated, poses.len());
    // once stopped, no pose is evaluated and none counts
    let stopped = envelope(
        &m,
        &poses,
        &half,
        3,
        &feasible,
        &std::sync::atomic::AtomicBool::new(true),
    );
    assert_eq!(stopped.evaluated, 0);
    assert!(stopped.per_pose_n.iter().all(|v| v.is_nan()));
    let mut top = [0.0_f64; 6];
    for p in &poses {
        if limit_at(&m, &mut d, p, sign).is_none() {
            let peaks = peak_forces(
                &m,
                &mut d,
                p,
                &TaskVector::zeros(),
                &TaskVector::zeros(),
                &half,
            )
            .unwrap();
            for i in 0..6 {
                top[i] = top[i].max(peaks[i].force_n);
            }
        }
    }
    assert_eq!(one.peak_force_n, top);
    assert!(one.per_pose_n.iter().filter(|v| v.is_finite()).count() > 500);
}

/// The joint acceleration capacity is exact: random joint accelerations
/// inside ±a from rest need no more than the share of the peak force less
/// gravity's and the rest friction's part (checked by the inverse
/// dynamics, independent of the capacity's mass matrix), and the worst sign
/// pattern of the binding leg reaches that force exactly.
#[test]
fn joint_acceleration_capacity_is_reached_by_the_worst_sign_pattern() {
    use hexapod_core::analysis::sizing::joint_acceleration_capacity_m_s2;
    for name in ["flight-sim-6-3", "hexaslide", "hexaglide"] {
        let m = shipped(name);
        let mut d = m.make_data();
        let home = m.home();
        let share = 0.5;
        let a = joint_acceleration_capacity_m_s2(&m, &mut d, home, share).unwrap();
        assert!(a > 0.0 && a.is_finite(), "{name}: {a}");
        let zero = TaskVector::zeros();
        // forces for joint accelerations q̈ from rest: ẍ = J⁻¹ q̈
        let mut forces = |qdd: &TaskVector| {
            inverse_position(&m, &mut d, home).unwrap();
            let x = d.jacobian.lu().solve(qdd).unwrap();
            *dynamics::inverse(&m, &mut d, home, &zero, &x, &zero, FrictionMode::Excluded).unwrap()
        };
        let g = forces(&zero);
        let room = |i: usize| {
            let l = &m.legs()[i];
            share * l.drive.peak_force_n() - l.friction.coulomb_n.max(l.friction.static_n)
        };
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let qdd = TaskVector::from_fn(|_, _| a * next());
            let f = forces(&qdd);
            for i in 0..6 {
                assert!(
                    f[i].abs() <= room(i) + 1e-6,
                    "{name} leg {i}: {} N > {}",
                    f[i],
                    room(i)
                );
            }
        }
        // the binding leg and its worst pattern: q̈ⱼ = a·sign(M_q,ij)·sign(Gᵢ)
        let m_q = nalgebra::Matrix6::from_fn(|i, j| {
            let e = TaskVector::from_fn(|k, _| if k == j { 1.0 } else { 0.0 });
            forces(&e)[i] - g[i]
        });
        let binding = (0..6)
            .min_by(|&i, &k| {
                let c = |i: usize| (room(i) - g[i].abs()) / m_q.row(i).abs().sum();
                c(i).total_cmp(&c(k))
            })
            .unwrap();
        let worst =
            TaskVector::from_fn(|j, _| a * m_q[(binding, j)].signum() * g[binding].signum());
        let f = forces(&worst)[binding];
        assert!(
            (f.abs() - room(binding)).abs() < 1e-6 * room(binding),
            "{name}: {f} N against {}",
            room(binding)
        );
    }
}
