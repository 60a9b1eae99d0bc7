//! `hexapod check MODEL`: validate a model and print its key figures.

use anyhow::Result;
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::kinematics::{condition_number, inverse_position};
use hexapod_core::model::LegKind;
use hexapod_core::TaskVector;
use serde::Serialize;

use crate::args::CheckArgs;
use crate::input::PoseOut;
use crate::Outcome;

/// The figures `check` reports.
#[derive(Debug, Serialize)]
struct Figures {
    name: String,
    file: String,
    leg_kind: &'static str,
    home: PoseOut,
    home_lengths_m: [f64; 6],
    stroke_m: [f64; 2],
    condition_number: f64,
    characteristic_length_m: f64,
    static_forces_n: [f64; 6],
    moving_mass_kg: f64,
    peak_force_n: f64,
    reflected_rotor_mass_kg: f64,
}

/// Run the command.
pub fn run(args: &CheckArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let mut data = model.make_data();
    let home = *model.home();
    let lengths = *inverse_position(&model, &mut data, &home);
    let cond = condition_number(&model, &data);
    let zero = TaskVector::zeros();
    let forces = *dynamics::inverse(
        &model,
        &mut data,
        &home,
        &zero,
        &zero,
        &zero,
        FrictionMode::Excluded,
    );
    let leg = &model.legs()[0];
    let figures = Figures {
        name: model.name().to_string(),
        file: model.source().display().to_string(),
        leg_kind: match leg.kind {
            LegKind::Ups(_) => "ups",
        },
        home: PoseOut::from(&home),
        home_lengths_m: lengths.into(),
        stroke_m: [leg.stroke.min_m, leg.stroke.max_m],
        condition_number: cond,
        characteristic_length_m: model.characteristic_length_m(),
        static_forces_n: forces.into(),
        moving_mass_kg: model.moving_mass_kg(),
        peak_force_n: leg.actuator.peak_force_n(),
        reflected_rotor_mass_kg: leg.actuator.reflected_mass_kg(),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&figures)?);
    } else {
        print_text(&figures, model.description());
    }
    Ok(Outcome::Success)
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.4}"))
        .collect::<Vec<_>>()
        .join("  ")
}

fn print_text(f: &Figures, description: &str) {
    println!("{} ({}): valid", f.name, f.file);
    if !description.is_empty() {
        println!("  {description}");
    }
    println!(
        "  legs                      6 × {}, stroke {} … {} m",
        f.leg_kind, f.stroke_m[0], f.stroke_m[1]
    );
    println!(
        "  home pose                 position {} m, rpy {} rad",
        list(&f.home.position),
        list(&f.home.rpy)
    );
    println!("  home leg lengths [m]      {}", list(&f.home_lengths_m));
    println!(
        "  condition number at home  {:.4} (rotations scaled by {:.4} m)",
        f.condition_number, f.characteristic_length_m
    );
    println!(
        "  static leg forces [N]     {}",
        f.static_forces_n
            .iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join("  ")
    );
    println!(
        "  total moving mass         {:.3} kg (platform with payload and leg bodies)",
        f.moving_mass_kg
    );
    println!("  peak leg force            {:.1} N", f.peak_force_n);
    println!(
        "  reflected rotor mass      {:.3} kg per leg",
        f.reflected_rotor_mass_kg
    );
}
