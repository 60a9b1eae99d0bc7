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
fn shipped_model_is_valid() {
    let model = common::flight_sim();
    assert_eq!(model.name(), "flight-sim-6-3");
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
    expect("missing_lower_body", &["key `legs.lower`", "missing"]);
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
        &["key `legs.actuator.screw_lead_m` = 0", "positive"],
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

#[test]
fn coincident_base_joints_are_rejected() {
    expect(
        "coincident_base_joints",
        &["legs 1 and 2", "distinct base joints"],
    );
}

#[test]
fn home_outside_stroke_is_rejected() {
    expect(
        "home_outside_stroke",
        &[
            "key `home`",
            "leg 1 at 1.7",
            "inside its stroke [0.95, 1.6] m",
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
        &["key `legs.kind` = \"rps\"", "\"ups\""],
    );
}

#[test]
fn non_finite_numbers_are_rejected() {
    expect("nan_gravity", &["key `gravity_m_s2[1]` = NaN", "finite"]);
}
