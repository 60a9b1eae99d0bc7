//! The model as MuJoCo's MJCF: the platform a free body, each leg the chain
//! it is, each loop closed by a `connect` equality between a site at the
//! leg's end and a site at the platform joint, a force actuator per actuated
//! joint. Masses and inertias are hexapod's exactly, so MuJoCo's dynamics
//! solved with the loops as hard constraints are hexapod's (`docs/mujoco.md`,
//! checked in `crates/hexapod-py/tests/test_mujoco.py`).
//!
//! Frames: a leg body's z axis lies along its link at home (UPS: from the
//! base joint to the platform joint; PUS: the slider's z along its rail,
//! the link's z from the slider joint to the platform joint), and the two
//! hinges of its universal joint turn about that body's x and then y axes.
//! The slide joint's coordinate is hexapod's `q` itself (leg length, slider
//! position from the rail's start), so joint ranges and keyframes carry over.

use std::fmt::Write;

use nalgebra::{UnitQuaternion, Vector3};

use crate::kinematics::inverse_position;
use crate::model::Model;

/// Inertia given to the axes a body has none about (a slender leg's own
/// axis, a slider that does not turn), which MuJoCo wants positive [kg·m²].
/// It changes no motion hexapod models: a leg's spin and a slider's
/// rotation are not degrees of freedom of the mechanism.
pub const NEGLIGIBLE_INERTIA_KG_M2: f64 = 1e-12;

/// Impedance of the loop-closing equalities (MuJoCo's `solimp` d): the
/// share of a constraint's acceleration error removed in one step; 1 − d
/// is about the relative error of MuJoCo's own (soft) solution.
pub const LOOP_IMPEDANCE: f64 = 0.9999;

pub(crate) fn v3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// A number as MJCF takes it, every digit kept (shortest round trip).
pub(crate) fn num(x: f64) -> String {
    let x = x + 0.0; // no −0
    format!("{x:?}")
}

pub(crate) fn quat(q: &UnitQuaternion<f64>) -> String {
    let q = q.into_inner();
    format!("{} {} {} {}", num(q.w), num(q.i), num(q.j), num(q.k))
}

/// The rotation that turns z onto `u`.
pub(crate) fn z_onto(u: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::z(), u).unwrap_or_else(|| {
        // u = −z: half a turn about x
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

/// The actuated slide joint `legN_q` along the body's z, its coordinate
/// hexapod's `q`, with a comment on the friction it leaves out.
pub(crate) fn slide_joint(
    w: &mut String,
    indent: &str,
    n: usize,
    leg: &crate::model::Leg,
    reflected_mass_kg: f64,
    what: &str,
) {
    let _ = writeln!(
        w,
        "{indent}<!-- {what}; the drive's reflected mass as armature; viscous friction as damping (hexapod's Coulomb force with its Stribeck rise, a tanh of q̇/{} m/s, is not MuJoCo's frictionloss and is left out) -->",
        num(leg.friction.smoothing_m_s)
    );
    let _ = writeln!(
        w,
        "{indent}<joint name=\"leg{n}_q\" type=\"slide\" axis=\"0 0 1\" range=\"{} {}\" armature=\"{}\" damping=\"{}\"/>",
        num(leg.range.min_m),
        num(leg.range.max_m),
        num(reflected_mass_kg),
        num(leg.friction.viscous_n_s_m)
    );
}

/// The universal joint: hinges about the body's x, then its turned y.
pub(crate) fn universal_joint(w: &mut String, indent: &str, n: usize) {
    let _ = writeln!(
        w,
        "{indent}<joint name=\"leg{n}_u1\" type=\"hinge\" axis=\"1 0 0\"/>"
    );
    let _ = writeln!(
        w,
        "{indent}<joint name=\"leg{n}_u2\" type=\"hinge\" axis=\"0 1 0\"/>"
    );
}

/// A slender body's inertia: centre `com_z_m` along its z, `transverse`
/// about the axes across it, none to speak of about its own.
pub(crate) fn slender_inertial(
    w: &mut String,
    indent: &str,
    com_z_m: f64,
    mass_kg: f64,
    transverse_kg_m2: f64,
) {
    let _ = writeln!(
        w,
        "{indent}<inertial pos=\"0 0 {}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
        num(com_z_m),
        num(mass_kg),
        num(transverse_kg_m2),
        num(transverse_kg_m2),
        num(NEGLIGIBLE_INERTIA_KG_M2)
    );
}

/// Why a model cannot be written as MJCF.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MjcfError {
    /// The home pose has no inverse kinematics (a validated model always has).
    #[error("the home pose has no inverse kinematics: {0}")]
    Home(String),
}

/// `model` as an MJCF document.
pub fn mjcf(model: &Model) -> Result<String, MjcfError> {
    let mut data = model.make_data();
    let home = *model.home();
    let q_home =
        *inverse_position(model, &mut data, &home).map_err(|e| MjcfError::Home(e.to_string()))?;
    let legs = model.legs();
    let p = model.platform();
    let g = model.gravity_b_m_s2();
    let rotation = home.rotation;
    let mut x = String::new();
    let w = &mut x;
    // writing to a String cannot fail
    let _ = writeln!(
        w,
        "<!-- {} exported by hexapod {}: {} -->",
        model.name(),
        env!("CARGO_PKG_VERSION"),
        model.description()
    );
    let _ = writeln!(w, "<mujoco model=\"{}\">", model.name());
    let _ = writeln!(
        w,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>"
    );
    let _ = writeln!(
        w,
        "  <!-- hexapod integrates with RK4 at the control period (1 ms by default); contacts play no part -->"
    );
    let _ = writeln!(
        w,
        "  <option timestep=\"0.001\" integrator=\"RK4\" gravity=\"{}\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-12\">",
        v3(g)
    );
    let _ = writeln!(w, "    <flag contact=\"disable\"/>");
    let _ = writeln!(w, "  </option>");
    let _ = writeln!(w, "  <default>");
    let _ = writeln!(
        w,
        "    <geom contype=\"0\" conaffinity=\"0\" rgba=\"0.6 0.65 0.7 1\"/>"
    );
    let _ = writeln!(
        w,
        "    <!-- the loops: stiff (time constant 2 ms, the least MuJoCo takes at this step) and with impedance {LOOP_IMPEDANCE} -->"
    );
    let _ = writeln!(w, "    <equality solref=\"0.002 1\" solimp=\"{LOOP_IMPEDANCE} {LOOP_IMPEDANCE} 0.001 0.5 2\"/>");
    let _ = writeln!(w, "  </default>");
    let _ = writeln!(w, "  <worldbody>");
    let _ = writeln!(w, "    <light pos=\"0 0 4\" dir=\"0 0 -1\"/>");
    let _ = writeln!(
        w,
        "    <geom name=\"floor\" type=\"plane\" size=\"3 3 0.01\" rgba=\"0.9 0.9 0.9 1\"/>"
    );

    // the platform: a free body at home, its origin the {P} origin
    let i = p.inertia_com_kg_m2;
    let _ = writeln!(
        w,
        "    <body name=\"platform\" pos=\"{}\" quat=\"{}\">",
        v3(&home.position_m),
        quat(&rotation)
    );
    let _ = writeln!(w, "      <freejoint name=\"platform\"/>");
    let _ = writeln!(
        w,
        "      <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>",
        v3(&p.com_m),
        num(p.mass_kg),
        num(i[(0, 0)]),
        num(i[(1, 1)]),
        num(i[(2, 2)]),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 2)])
    );
    let radius = legs
        .iter()
        .map(|l| l.platform_joint_p_m.norm())
        .fold(0.0, f64::max);
    let _ = writeln!(
        w,
        "      <geom type=\"cylinder\" size=\"{} 0.01\" rgba=\"0.3 0.45 0.7 0.8\"/>",
        num(radius)
    );
    for (k, leg) in legs.iter().enumerate() {
        let _ = writeln!(
            w,
            "      <site name=\"platform_joint{}\" pos=\"{}\" size=\"0.02\"/>",
            k + 1,
            v3(&leg.platform_joint_p_m)
        );
    }
    let _ = writeln!(w, "    </body>");

    let mut keyframe = vec![home.position_m.x, home.position_m.y, home.position_m.z];
    let r = rotation.into_inner();
    keyframe.extend([r.w, r.i, r.j, r.k]);
    for (k, leg) in legs.iter().enumerate() {
        let n = k + 1;
        let a_home = home.position_m + rotation * leg.platform_joint_p_m;
        keyframe.extend(leg.kind.write_mjcf_chain(w, n, leg, &a_home, q_home[k]));
    }
    let _ = writeln!(w, "  </worldbody>");
    let _ = writeln!(w, "  <equality>");
    for k in 1..=legs.len() {
        let _ = writeln!(
            w,
            "    <connect name=\"loop{k}\" site1=\"leg{k}_end\" site2=\"platform_joint{k}\"/>"
        );
    }
    let _ = writeln!(w, "  </equality>");
    let _ = writeln!(w, "  <actuator>");
    for (k, leg) in legs.iter().enumerate() {
        let f = leg.drive.peak_force_n();
        let _ = writeln!(
            w,
            "    <motor name=\"leg{0}\" joint=\"leg{0}_q\" gear=\"1\" ctrlrange=\"{1} {2}\"/>",
            k + 1,
            num(-f),
            num(f)
        );
    }
    let _ = writeln!(w, "  </actuator>");
    let _ = writeln!(w, "  <keyframe>");
    let _ = writeln!(
        w,
        "    <key name=\"home\" qpos=\"{}\"/>",
        keyframe
            .iter()
            .map(|x| num(*x))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let _ = writeln!(w, "  </keyframe>");
    let _ = writeln!(w, "</mujoco>");
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> Model {
        Model::load(format!(
            "{}/../../models/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    /// Every shipped machine: six motors named in leg order with the drive's
    /// force as their range, six loops, and a home keyframe of 7 + 6·3
    /// coordinates whose slide joints hold the home joint positions.
    #[test]
    fn every_machine_exports_its_chains_loops_and_home() {
        for name in ["flight-sim-6-3", "hexaslide", "hexaglide"] {
            let model = shipped(name);
            let xml = mjcf(&model).unwrap();
            for k in 1..=6 {
                assert!(
                    xml.contains(&format!("<motor name=\"leg{k}\" joint=\"leg{k}_q\"")),
                    "{name} leg {k}"
                );
                assert!(xml.contains(&format!(
                    "<connect name=\"loop{k}\" site1=\"leg{k}_end\" site2=\"platform_joint{k}\"/>"
                )));
            }
            let f = model.legs()[0].drive.peak_force_n();
            assert!(xml.contains(&format!("ctrlrange=\"{} {}\"", num(-f), num(f))));
            let key = xml.split("<key name=\"home\" qpos=\"").nth(1).unwrap();
            let qpos: Vec<f64> = key
                .split('"')
                .next()
                .unwrap()
                .split(' ')
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(qpos.len(), 7 + 18, "{name}");
            let mut data = model.make_data();
            let q = *inverse_position(&model, &mut data, model.home()).unwrap();
            let slide = model.legs()[0].kind.mjcf_slide_index();
            let slides: Vec<f64> = (0..6).map(|k| qpos[7 + 3 * k + slide]).collect();
            assert_eq!(slides, q.as_slice().to_vec(), "{name}");
            assert_eq!(xml.matches("<body name=\"platform\"").count(), 1);
        }
    }
}
