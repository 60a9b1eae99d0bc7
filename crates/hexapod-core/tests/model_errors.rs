//! Every validation error names the file, the key and what was expected.

mod common;

use hexapod_core::Model;

fn bad(name: &str) -> String {
    let path = format!("{}/tests/data/bad/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let err = Model::load(&path).expect_err(name);
    let msg = err.to_string();
    assert!(
        msg.contains(&format!("{name}.toml")),
        "message does not name the file: {msg}"
    );
    msg
}

fn expect(name: &str, parts: &[&str]) {
    let msg = bad(name);
    for p in parts {
        assert!(msg.contains(p), "{name}: `{p}` not in: {msg}");
    }
}

#[test]
fn shipped_models_are_valid() {
    let names: Vec<&str> = common::machines().iter().map(|m| m.model.name()).collect();
    assert_eq!(
        names,
        [
            "flight-sim-6-3",
            "hexaslide",
            "hexaglide",
            "hexaglide-rigid"
        ]
    );
}

#[test]
fn missing_file_is_named() {
    let err = Model::load("no/such/model.toml").unwrap_err();
    assert!(
        err.to_string()
            .contains("cannot read model file 'no/such/model.toml'"),
        "{err}"
    );
}

#[test]
fn unknown_key_is_rejected_with_its_line() {
    expect(
        "unknown_key",
        &["unknown field `mas_kg`", "line 17", "key `platform.mas_kg`"],
    );
}

#[test]
fn syntax_error_gives_line_and_column() {
    expect("syntax_error", &["line 16, column 11"]);
}

#[test]
fn wrong_type_names_the_key() {
    expect("wrong_type", &["key `platform.mass_kg`", "invalid type"]);
}

#[test]
fn missing_key_is_named() {
    expect(
        "missing_platform_mass",
        &["missing field `mass_kg`", "platform"],
    );
    expect(
        "missing_lower_body",
        &["key `legs`", "missing field `lower`", "line 20"],
    );
}

#[test]
fn non_positive_masses_are_rejected() {
    expect(
        "negative_platform_mass",
        &["key `platform.mass_kg` = -45.2", "positive"],
    );
    expect(
        "zero_leg_mass",
        &["key `legs.lower.mass_kg` = 0", "positive"],
    );
}

#[test]
fn non_positive_lengths_are_rejected() {
    expect(
        "zero_stroke_min",
        &["key `legs.stroke_min_m` = 0", "positive"],
    );
    expect(
        "negative_base_radius",
        &["key `legs.base_radius_m` = -1", "positive"],
    );
    expect(
        "zero_screw_lead",
        &["key `legs.drive.screw_lead_m` = 0", "positive"],
    );
    expect(
        "negative_com_distance",
        &["key `legs.upper.com_from_joint_m` = -0.25", ">= 0"],
    );
    expect(
        "stroke_reversed",
        &[
            "key `legs.stroke_max_m` = 0.9",
            "more than legs.stroke_min_m",
        ],
    );
}

#[test]
fn non_physical_inertia_is_rejected() {
    expect(
        "inertia_not_positive_definite",
        &["key `platform.inertia_kg_m2`", "positive definite"],
    );
    expect(
        "inertia_triangle_inequality",
        &["key `platform.inertia_kg_m2`", "triangle inequality"],
    );
}

/// Legs may share a base joint (a 3-6 platform) or a platform joint (the 6-3
/// flight simulator), not both.
#[test]
fn repeated_leg_is_rejected() {
    expect(
        "repeated_leg",
        &[
            "key `legs`",
            "legs 1 and 2 with the same base and platform joints",
        ],
    );
}

#[test]
fn home_outside_stroke_is_rejected() {
    expect(
        "home_outside_stroke",
        &[
            "key `home`",
            "leg 1 at q = 1.7",
            "inside its range [0.95, 1.6] m",
        ],
    );
    expect(
        "pus_home_outside_rail",
        &[
            "key `home`",
            "leg 1 at q = 0.252941 m",
            "inside its range [0, 0.2] m",
        ],
    );
}

/// Keys inside a kind's own table keep their full path and line.
#[test]
fn pus_tables_name_their_keys() {
    expect(
        "pus_unknown_key",
        &[
            "key `legs.link.mas_kg`",
            "unknown field `mas_kg`",
            "line 43",
        ],
    );
    expect(
        "pus_with_ups_key",
        &["key `legs.stroke_min_m`", "unknown field `stroke_min_m`"],
    );
    expect(
        "linear_motor_with_screw",
        &[
            "key `legs.drive.screw_lead_m`",
            "unknown field `screw_lead_m`",
        ],
    );
    expect(
        "missing_legs_kind",
        &["key `legs.kind` = missing", "\"ups\"", "\"pus\""],
    );
}

#[test]
fn pus_values_are_checked() {
    expect(
        "pus_bad_branch",
        &["key `legs.branches[2]` = 0", "+1 or -1"],
    );
    expect(
        "pus_link_com_beyond",
        &[
            "key `legs.link.com_from_slider_joint_m` = 0.7",
            "at most legs.link_length_m = 0.6",
        ],
    );
    expect(
        "pus_missing_directions",
        &[
            "key `legs.rail_directions` = missing",
            "six rail directions",
        ],
    );
    expect(
        "pus_zero_direction",
        &["key `legs.rail_directions[5]`", "a non-zero direction"],
    );
    expect(
        "stribeck_without_velocity",
        &[
            "key `legs.friction.stribeck_velocity_m_s` = missing",
            "static_n differs",
        ],
    );
}

#[test]
fn unknown_drive_kind_is_rejected() {
    expect(
        "unknown_drive_kind",
        &[
            "key `legs.drive.kind` = \"hydraulic\"",
            "\"ball-screw\" or \"linear-motor\"",
        ],
    );
}

/// A home no link reaches, or one within the margin of the serial
/// singularity, is named with the leg and the reason.
#[test]
fn pus_home_must_be_reachable() {
    expect(
        "pus_home_unreachable",
        &[
            "key `home`",
            "leg 1: no position reaches the platform joint",
        ],
    );
    expect(
        "pus_home_near_singular",
        &[
            "key `home`",
            "leg 1: at the serial singularity",
            "margin is 60.000°",
        ],
    );
}

#[test]
fn singular_home_is_rejected() {
    expect(
        "singular_home",
        &["key `home`", "condition number", "non-singular"],
    );
}

#[test]
fn joint_lists_are_checked() {
    expect(
        "five_angles",
        &["key `legs.platform_angles_deg` = 5 angles", "6 angles"],
    );
    expect(
        "both_joint_forms",
        &["legs.base_*", "either `legs.base_joints_m`"],
    );
}

#[test]
fn unknown_leg_kind_is_rejected() {
    expect(
        "unknown_leg_kind",
        &["key `legs.kind` = \"rps\"", "\"ups\"", "\"pus\""],
    );
}

#[test]
fn non_finite_numbers_are_rejected() {
    expect("nan_gravity", &["key `gravity_m_s2[1]` = NaN", "finite"]);
}

#[test]
fn implausible_sizes_are_rejected() {
    expect(
        "implausible_mass",
        &[
            "key `platform.mass_kg` = 1e300",
            "a plausible value, at most 1e6 kg",
        ],
    );
    expect(
        "implausible_stroke",
        &["key `legs.stroke_max_m` = 1e6", "at most 1e3 m"],
    );
}

#[test]
fn passive_limits_are_checked() {
    expect(
        "passive_cone_too_wide",
        &[
            "key `passive_limits.base_cone_deg` = 180",
            "between 0 and 180",
        ],
    );
    expect(
        "passive_negative_radius",
        &["key `passive_limits.link_radius_m` = -0.02"],
    );
    expect("passive_unknown_key", &["link_radius_mm"]);
}

/// A PUS leg that repeats another — the same rail and the same platform
/// joint — is named as a UPS one is, not left to the singular home pose it
/// makes.
#[test]
fn repeated_pus_leg_is_rejected() {
    expect(
        "repeated_pus_leg",
        &[
            "key `legs`",
            "legs 1 and 2 with the same rail and platform joint",
        ],
    );
}
