//! `hexapod check MODEL|SCENARIO`: validate a model and print its key
//! figures, those every kind of leg has and those of its own kind; or
//! validate a scenario (its reference reachable, in range, never across a
//! parallel singularity nor past a passive limit) and say how close its
//! reference comes to those limits.

use anyhow::Result;
use hexapod_core::dynamics;
use hexapod_core::kinematics::{condition_number, inverse_position};
use serde::Serialize;

use crate::args::CheckArgs;
use crate::input::PoseOut;
use crate::Outcome;

/// The figures `check` reports.
#[derive(Debug, Serialize)]
struct Figures {
    name: String,
    file: String,
    /// The kind of leg's key in model files (`"ups"`, `"pus"`).
    leg_kind: &'static str,
    /// What the text calls the coordinates and their range.
    #[serde(skip)]
    coordinate_words: (&'static str, &'static str),
    /// `"ball-screw"` or `"linear-motor"`.
    drive_kind: &'static str,
    home: PoseOut,
    /// The actuated coordinates at home: leg lengths (UPS), slider positions (PUS) [m].
    home_joints_m: [f64; 6],
    /// Each joint's range [m].
    joint_ranges_m: [[f64; 2]; 6],
    /// Distance of each joint at home to the lower and the upper end of its range [m].
    home_range_margins_m: [[f64; 2]; 6],
    /// PUS legs: how far each link is at home from its serial singularity.
    serial_singularity: Option<SerialSingularity>,
    condition_number: f64,
    characteristic_length_m: f64,
    static_forces_n: [f64; 6],
    moving_mass_kg: f64,
    peak_force_n: f64,
    reflected_mass_kg: f64,
}

/// Nearness of PUS links to the serial singularity (a link perpendicular to its rail).
#[derive(Debug, Serialize)]
struct SerialSingularity {
    /// Angle of each link at home from the plane perpendicular to its rail [deg].
    home_link_angles_deg: [f64; 6],
    /// The smallest angle the model allows [deg].
    margin_deg: f64,
}

/// Run the command.
pub fn run(args: &CheckArgs) -> Result<Outcome> {
    if super::is_scenario(&args.model)? {
        return scenario(args);
    }
    let model = super::load(&args.model)?;
    let mut data = model.make_data();
    let home = *model.home();
    // a validated model's home is reachable and non-singular
    let q = *inverse_position(&model, &mut data, &home)?;
    let cond = condition_number(&model, &data);
    let transmission: [f64; 6] = std::array::from_fn(|i| data.legs[i].transmission);
    let forces = *dynamics::static_forces(&model, &mut data, &home)?;
    let legs = model.legs();
    let first = &legs[0];
    let serial_singularity =
        first
            .kind
            .serial_singularity_margin_rad()
            .map(|margin| SerialSingularity {
                home_link_angles_deg: transmission.map(|c| c.abs().min(1.0).asin().to_degrees()),
                margin_deg: margin.to_degrees(),
            });
    let figures = Figures {
        name: model.name().to_string(),
        file: model.source().display().to_string(),
        leg_kind: first.kind.name(),
        coordinate_words: first.kind.coordinate_words(),
        drive_kind: first.drive.kind_name(),
        home: PoseOut::from(&home),
        home_joints_m: q.into(),
        joint_ranges_m: std::array::from_fn(|i| [legs[i].range.min_m, legs[i].range.max_m]),
        home_range_margins_m: std::array::from_fn(|i| {
            [q[i] - legs[i].range.min_m, legs[i].range.max_m - q[i]]
        }),
        serial_singularity,
        condition_number: cond,
        characteristic_length_m: model.characteristic_length_m(),
        static_forces_n: forces.into(),
        moving_mass_kg: model.moving_mass_kg(),
        peak_force_n: first.drive.peak_force_n(),
        reflected_mass_kg: first.drive.reflected_mass_kg(),
    };
    if args.json {
        crate::output::line(format_args!("{}", serde_json::to_string_pretty(&figures)?))?;
    } else {
        crate::output::line(format_args!("{}", text(&figures, model.description())))?;
    }
    Ok(Outcome::Success)
}

fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join("  ")
}

/// One line of the text output: a label padded to a column, then the value.
fn line(label: &str, value: impl std::fmt::Display) -> String {
    format!("  {label:<26}{value}")
}

fn text(f: &Figures, description: &str) -> String {
    let (joint, range) = f.coordinate_words;
    let same_range = f.joint_ranges_m.iter().all(|r| *r == f.joint_ranges_m[0]);
    let range_text = if same_range {
        format!(
            "{range} {} … {} m",
            f.joint_ranges_m[0][0], f.joint_ranges_m[0][1]
        )
    } else {
        format!("{range} per leg")
    };
    let smallest = |k: usize| {
        f.home_range_margins_m
            .iter()
            .map(|m| m[k])
            .fold(f64::INFINITY, f64::min)
    };
    let mut out = vec![format!("{} ({}): valid", f.name, f.file)];
    if !description.is_empty() {
        out.push(format!("  {description}"));
    }
    out.push(line(
        "legs",
        format!("6 × {}, {} drive, {range_text}", f.leg_kind, f.drive_kind),
    ));
    out.push(line(
        "home pose",
        format!(
            "position {} m, rpy {} rad",
            list(&f.home.position, 4),
            list(&f.home.rpy, 4)
        ),
    ));
    out.push(line(
        &format!("home {joint}"),
        format!("{} m", list(&f.home_joints_m, 6)),
    ));
    out.push(line(
        &format!("margin to the {range} ends"),
        format!(
            "{:.4} m below, {:.4} m above (smallest)",
            smallest(0),
            smallest(1)
        ),
    ));
    if let Some(s) = &f.serial_singularity {
        out.push(line(
            "links from perpendicular",
            format!(
                "{} deg (serial singularity below {:.1} deg)",
                list(&s.home_link_angles_deg, 2),
                s.margin_deg
            ),
        ));
    }
    out.push(line(
        "condition number at home",
        format!(
            "{:.4} (rotations scaled by {:.4} m, the RMS platform-joint radius)",
            f.condition_number, f.characteristic_length_m
        ),
    ));
    out.push(line("static forces [N]", list(&f.static_forces_n, 6)));
    out.push(line(
        "total moving mass",
        format!(
            "{:.3} kg (platform with payload and leg bodies)",
            f.moving_mass_kg
        ),
    ));
    out.push(line("peak drive force", format!("{:.2} N", f.peak_force_n)));
    out.push(line(
        "reflected drive mass",
        format!("{:.3} kg per joint", f.reflected_mass_kg),
    ));
    out.join("\n")
}

/// `check SCENARIO`: reading it checks the reference; then how close it comes.
fn scenario(args: &CheckArgs) -> Result<Outcome> {
    let scenario = hexapod_sim::Scenario::load(&args.model)?;
    let c = hexapod_sim::sizing::reference_clearance(&scenario)?;
    if args.json {
        crate::output::line(serde_json::json!({
            "scenario": scenario.name,
            "file": scenario.path.display().to_string(),
            "reference": c,
        }))?;
        return Ok(Outcome::Success);
    }
    crate::output::line(format_args!(
        "{}: valid; its reference stays reachable, in range and on home's side of every parallel singularity for {} s",
        scenario.name, scenario.duration_s
    ))?;
    crate::output::line(format_args!(
        "  Jacobian: smallest inverse condition {:.4} at t = {:.3} s, smallest relative determinant {:.3e} at t = {:.3} s",
        c.min_inverse_condition,
        c.min_inverse_condition_at_s,
        c.min_relative_determinant,
        c.min_relative_determinant_at_s
    ))?;
    crate::output::line(format_args!(
        "  closest to a joint's range end: leg {} at {:.4} m, t = {:.3} s",
        c.min_joint_margin_leg, c.min_joint_margin_m, c.min_joint_margin_at_s
    ))?;
    if let Some(l) = c.min_link_clearance_m {
        crate::output::line(format_args!(
            "  smallest clearance between two legs: {l:.4} m"
        ))?;
    }
    Ok(Outcome::Success)
}
