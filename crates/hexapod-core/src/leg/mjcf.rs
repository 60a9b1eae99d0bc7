//! Each kind of leg as the MJCF chain it is (`export::mjcf` writes the
//! platform, the loops, the motors and the keyframe around them): a UPS leg
//! a lower body on a universal joint at the base with an upper body sliding
//! in it, a PUS leg a slider on its rail with a link on a universal joint.

use std::fmt::Write;

use nalgebra::Vector3;

use super::LegKind;
use crate::export::mjcf::{
    num, quat, slender_inertial, slide_joint, universal_joint, v3, z_onto, NEGLIGIBLE_INERTIA_KG_M2,
};
use crate::model::Leg;

impl LegKind {
    /// Writes leg `n`'s bodies (1-based) into the world body, its platform
    /// joint at `a_home` in {B} at home [m] and its coordinate there
    /// `q_home_m`; the leg's three joint coordinates at home come back, in
    /// MJCF's order.
    pub(crate) fn write_mjcf_chain(
        &self,
        w: &mut String,
        n: usize,
        leg: &Leg,
        a_home: &Vector3<f64>,
        q_home_m: f64,
    ) -> [f64; 3] {
        let min = leg.range.min_m;
        match &leg.kind {
            LegKind::Ups(ups) => {
                let b = ups.base_joint_b_m;
                let u = (a_home - b).normalize();
                let (lo, up) = (&ups.lower, &ups.upper);
                let _ = writeln!(w, "    <!-- leg {n} (UPS): lower body turning about the base joint, upper body sliding in it -->");
                let _ = writeln!(
                    w,
                    "    <body name=\"leg{n}_lower\" pos=\"{}\" quat=\"{}\">",
                    v3(&b),
                    quat(&z_onto(&u))
                );
                universal_joint(w, "      ", n);
                slender_inertial(
                    w,
                    "      ",
                    lo.com_from_joint_m,
                    lo.mass_kg,
                    lo.transverse_inertia_kg_m2,
                );
                let _ = writeln!(
                    w,
                    "      <geom type=\"capsule\" fromto=\"0 0 0 0 0 {}\" size=\"0.03\"/>",
                    num(min)
                );
                let _ = writeln!(w, "      <body name=\"leg{n}_upper\">");
                slide_joint(
                    w,
                    "        ",
                    n,
                    leg,
                    ups.reflected_mass_kg,
                    "the leg length q",
                );
                slender_inertial(
                    w,
                    "        ",
                    -up.com_from_joint_m,
                    up.mass_kg,
                    up.transverse_inertia_kg_m2,
                );
                let _ = writeln!(w, "        <geom type=\"capsule\" fromto=\"0 0 {} 0 0 0\" size=\"0.02\" rgba=\"0.8 0.5 0.2 1\"/>", num(-min * 0.6));
                let _ = writeln!(w, "        <site name=\"leg{n}_end\" size=\"0.02\"/>");
                let _ = writeln!(w, "      </body>");
                let _ = writeln!(w, "    </body>");
                [0.0, 0.0, q_home_m]
            }
            LegKind::Pus(pus) => {
                let rail = &pus.rail;
                let a = rail.direction_b;
                let slider_frame = z_onto(&a);
                let slider_home = rail.start_b_m + a * q_home_m;
                let u = (a_home - slider_home) / pus.link_length_m;
                let link_frame = slider_frame.inverse() * z_onto(&u);
                let link = &pus.link;
                let _ = writeln!(
                    w,
                    "    <!-- leg {n} (PUS): slider on its rail, link on a universal joint -->"
                );
                let _ = writeln!(
                w,
                "    <geom type=\"capsule\" fromto=\"{} {}\" size=\"0.01\" rgba=\"0.4 0.4 0.4 1\"/>",
                v3(&rail.start_b_m),
                v3(&(rail.start_b_m + a * rail.length_m))
            );
                let _ = writeln!(
                    w,
                    "    <body name=\"leg{n}_slider\" pos=\"{}\" quat=\"{}\">",
                    v3(&rail.start_b_m),
                    quat(&slider_frame)
                );
                slide_joint(
                    w,
                    "      ",
                    n,
                    leg,
                    pus.reflected_mass_kg,
                    "the slider position q from the rail's start",
                );
                let _ = writeln!(
                    w,
                    "      <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
                    num(pus.slider_mass_kg),
                    num(NEGLIGIBLE_INERTIA_KG_M2),
                    num(NEGLIGIBLE_INERTIA_KG_M2),
                    num(NEGLIGIBLE_INERTIA_KG_M2)
                );
                let _ = writeln!(
                    w,
                    "      <geom type=\"box\" size=\"0.03 0.03 0.03\" rgba=\"0.8 0.5 0.2 1\"/>"
                );
                let _ = writeln!(
                    w,
                    "      <body name=\"leg{n}_link\" quat=\"{}\">",
                    quat(&link_frame)
                );
                universal_joint(w, "        ", n);
                slender_inertial(
                    w,
                    "        ",
                    link.com_from_slider_joint_m,
                    link.mass_kg,
                    link.transverse_inertia_kg_m2,
                );
                let _ = writeln!(
                    w,
                    "        <geom type=\"capsule\" fromto=\"0 0 0 0 0 {}\" size=\"0.015\"/>",
                    num(pus.link_length_m)
                );
                let _ = writeln!(
                    w,
                    "        <site name=\"leg{n}_end\" pos=\"0 0 {}\" size=\"0.02\"/>",
                    num(pus.link_length_m)
                );
                let _ = writeln!(w, "      </body>");
                let _ = writeln!(w, "    </body>");
                [q_home_m, 0.0, 0.0]
            }
        }
    }

    /// Where the actuated slide is among the leg's three MJCF joint
    /// coordinates (after the universal joint's two on a UPS leg, before
    /// them on a PUS leg).
    pub fn mjcf_slide_index(&self) -> usize {
        match self {
            LegKind::Ups(_) => 2,
            LegKind::Pus(_) => 0,
        }
    }
}
