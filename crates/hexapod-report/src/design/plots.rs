//! Pictures of a workspace: plane slices coloured by the Jacobian's scaled
//! inverse condition with the limits' and the parallel singularity's
//! boundaries drawn, the orientation workspace at a point as the largest
//! tilt per azimuth (one curve per torsion), and the actuator force
//! envelope as a map.

use std::path::Path;

use hexapod_core::analysis::slice::{slice, Cell, Slice};
use hexapod_core::analysis::Limit;
use hexapod_core::{Model, Pose};
use plotters::prelude::*;

use super::figures::WorkspaceFigures;
use crate::ReportError;

fn err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Cells per side of a slice.
pub const SLICE_CELLS: usize = 160;

/// The classes of limits the slices tell apart: name and colour.
const CLASSES: [(&str, RGBColor); 5] = [
    ("stroke or rail end", RGBColor(214, 39, 40)),
    ("reach or serial margin", RGBColor(255, 127, 14)),
    ("parallel singularity", RGBColor(0, 0, 0)),
    ("joint cone", RGBColor(148, 103, 189)),
    ("legs touching", RGBColor(140, 86, 75)),
];

fn class(l: &Limit) -> usize {
    match l {
        Limit::JointMin { .. } | Limit::JointMax { .. } => 0,
        Limit::Unreachable { .. } | Limit::SerialSingularity { .. } => 1,
        Limit::ParallelSingularity => 2,
        Limit::BaseJointCone { .. } | Limit::PlatformJointCone { .. } => 3,
        Limit::LinkInterference { .. } => 4,
    }
}

/// A perceptually ordered map of `x` in [0, 1] (viridis, by its ends and
/// three stops between, interpolated).
fn viridis(x: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = x.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The colour of a cell: its condition (in 20 steps) where feasible, light
/// grey where not.
fn fill(c: &Cell) -> RGBColor {
    if c.limit.is_none() {
        viridis((c.inverse_condition * 20.0).floor() / 20.0 + 0.025)
    } else {
        RGBColor(236, 236, 236)
    }
}

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// A colour bar of the map's 20 steps in `side`, titled, with the labels of
/// its top, middle and bottom.
fn colour_bar<DB: DrawingBackend>(
    side: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    labels: [String; 3],
    path: &Path,
) -> Result<(), ReportError> {
    let style = ("sans-serif", 11).into_font();
    side.draw(&Text::new(title, (6, 14), style.clone()))
        .map_err(|e| err(path, e))?;
    for k in 0..20 {
        let y = 26 + 8 * (19 - k);
        side.draw(&Rectangle::new(
            [(8, y), (26, y + 8)],
            viridis(k as f64 / 20.0 + 0.025).filled(),
        ))
        .map_err(|e| err(path, e))?;
    }
    for (v, y) in labels.iter().zip([26, 26 + 80, 26 + 160]) {
        side.draw(&Text::new(v.as_str(), (32, y - 4), style.clone()))
            .map_err(|e| err(path, e))?;
    }
    Ok(())
}

/// Draw `s` into `path` (SVG), titled `title`.
pub fn slice_svg(s: &Slice, title: &str, path: &Path) -> Result<(), ReportError> {
    let (du, dv) = (s.u_range.1 - s.u_range.0, s.v_range.1 - s.v_range.0);
    // equal scales on both axes
    let w = 420.0;
    let h = (w * dv / du).clamp(180.0, 640.0);
    let size = (w as u32 + 80 + 190, h as u32 + 80);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let (plot, side) = root.split_horizontally(w as u32 + 80);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 14))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(48)
        .build_cartesian_2d(s.u_range.0..s.u_range.1, s.v_range.0..s.v_range.1)
        .map_err(|e| err(path, e))?;
    chart
        .configure_mesh()
        .x_desc(format!("{} [m]", AXIS_NAMES[s.axes.0]))
        .y_desc(format!("{} [m]", AXIS_NAMES[s.axes.1]))
        .max_light_lines(0)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| err(path, e))?;
    let n = s.n;
    let (cu, cv) = (du / n as f64, dv / n as f64);
    let corner =
        |col: usize, row: usize| (s.u_range.0 + col as f64 * cu, s.v_range.0 + row as f64 * cv);
    // runs of one colour along each row, one rectangle each
    let mut rects = Vec::new();
    for row in 0..n {
        let mut start = 0;
        for col in 1..=n {
            let same = col < n && fill(&s.cells[row * n + col]) == fill(&s.cells[row * n + start]);
            if !same {
                let colour = fill(&s.cells[row * n + start]);
                rects.push(Rectangle::new(
                    [corner(start, row), corner(col, row + 1)],
                    colour.filled(),
                ));
                start = col;
            }
        }
    }
    chart.draw_series(rects).map_err(|e| err(path, e))?;
    // boundaries: a feasible cell beside an infeasible one takes the
    // neighbour's class; a change of the determinant's side is the singularity
    let mut marks: Vec<Rectangle<(f64, f64)>> = Vec::new();
    let at = |c: usize, r: usize| &s.cells[r * n + c];
    for row in 0..n {
        for col in 0..n {
            let me = at(col, row);
            let mut neighbours = Vec::with_capacity(4);
            if col + 1 < n {
                neighbours.push(at(col + 1, row));
            }
            if row + 1 < n {
                neighbours.push(at(col, row + 1));
            }
            if col > 0 {
                neighbours.push(at(col - 1, row));
            }
            if row > 0 {
                neighbours.push(at(col, row - 1));
            }
            let singular = neighbours
                .iter()
                .any(|o| me.side != 0 && o.side != 0 && o.side != me.side)
                && me.side > 0;
            let colour = if singular {
                Some(CLASSES[2].1)
            } else if me.limit.is_none() {
                neighbours
                    .iter()
                    .find_map(|o| o.limit.as_ref())
                    .map(|l| CLASSES[class(l)].1)
            } else {
                None
            };
            if let Some(c) = colour {
                marks.push(Rectangle::new(
                    [corner(col, row), corner(col + 1, row + 1)],
                    c.filled(),
                ));
            }
        }
    }
    chart.draw_series(marks).map_err(|e| err(path, e))?;
    // the legend: the condition's scale, then the boundaries
    let style = ("sans-serif", 11).into_font();
    colour_bar(
        &side,
        "inverse condition (scaled)",
        ["1".into(), "0.5".into(), "0".into()],
        path,
    )?;
    let mut y = 206;
    side.draw(&Rectangle::new(
        [(8, y), (26, y + 10)],
        RGBColor(236, 236, 236).filled(),
    ))
    .map_err(|e| err(path, e))?;
    side.draw(&Text::new("not feasible", (32, y), style.clone()))
        .map_err(|e| err(path, e))?;
    for (name, colour) in CLASSES {
        y += 16;
        side.draw(&Rectangle::new([(8, y), (26, y + 10)], colour.filled()))
            .map_err(|e| err(path, e))?;
        side.draw(&Text::new(name, (32, y), style.clone()))
            .map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))
}

/// The orientation workspace of `f` into `path`: the largest tilt [deg]
/// towards each azimuth, one closed curve per torsion, drawn as a polar
/// plot (radius the tilt).
pub fn orientation_svg(f: &WorkspaceFigures, path: &Path) -> Result<(), ReportError> {
    let o = &f.orientation_workspace;
    let top = o
        .max_tilt_rad
        .iter()
        .flatten()
        .flatten()
        .fold(0.0_f64, |m, t| m.max(t.to_degrees()))
        .max(1.0);
    let r = (top / 10.0).ceil() * 10.0;
    let root = SVGBackend::new(path, (640, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let (plot, side) = root.split_horizontally(520);
    let p = o.position_m;
    let mut chart = ChartBuilder::on(&plot)
        .caption(
            format!(
                "Largest tilt per azimuth at [{:.3}, {:.3}, {:.3}] m",
                p[0], p[1], p[2]
            ),
            ("sans-serif", 14),
        )
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(40)
        .build_cartesian_2d(-r..r, -r..r)
        .map_err(|e| err(path, e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("tilt towards x [deg]")
        .y_desc("tilt towards y [deg]")
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| err(path, e))?;
    let mut ring = 10.0;
    while ring <= r + 1e-9 {
        let circle: Vec<(f64, f64)> = (0..=120)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 120.0;
                (ring * a.cos(), ring * a.sin())
            })
            .collect();
        chart
            .draw_series(LineSeries::new(circle, RGBColor(210, 210, 210)))
            .map_err(|e| err(path, e))?;
        ring += 10.0;
    }
    let style = ("sans-serif", 11).into_font();
    side.draw(&Text::new("torsion", (6, 40), style.clone()))
        .map_err(|e| err(path, e))?;
    for (k, (sigma, row)) in o.torsion_rad.iter().zip(&o.max_tilt_rad).enumerate() {
        let colour = viridis(k as f64 / (o.torsion_rad.len().max(2) - 1) as f64 * 0.9);
        let mut pts: Vec<(f64, f64)> = row
            .iter()
            .zip(&o.azimuth_rad)
            .filter_map(|(t, phi)| {
                t.map(|t| (t.to_degrees() * phi.cos(), t.to_degrees() * phi.sin()))
            })
            .collect();
        if let Some(first) = pts.first().copied() {
            pts.push(first);
        }
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(|e| err(path, e))?;
        let y = 56 + 16 * k as i32;
        side.draw(&PathElement::new(
            vec![(8, y + 5), (26, y + 5)],
            colour.stroke_width(2),
        ))
        .map_err(|e| err(path, e))?;
        side.draw(&Text::new(
            format!("{:+.0}°", sigma.to_degrees()),
            (32, y),
            style.clone(),
        ))
        .map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))
}

/// The slices of a workspace `hexapod workspace --out` draws: x–y at five
/// heights evenly through the feasible positions' box (every piece), x–z
/// and y–z through the pose; each over that box, a tenth wider.
pub fn slices(model: &Model, pose: &Pose, _f: &WorkspaceFigures) -> Vec<(String, String, Slice)> {
    let mut data = model.make_data();
    let outer = hexapod_core::analysis::volume::bounds(model, &pose.rotation);
    let b = hexapod_core::analysis::volume::feasible_bounds(model, &mut data, &pose.rotation, 48)
        .unwrap_or(outer);
    let range = |k: usize| {
        let pad = 0.05 * (b.max[k] - b.min[k]).max(1e-3);
        (
            (b.min[k] - pad).max(outer.min[k]),
            (b.max[k] + pad).min(outer.max[k]),
        )
    };
    let (rx, ry, rz) = (range(0), range(1), range(2));
    let p = pose.position_m;
    let mut out = Vec::new();
    for k in 0..5 {
        let mut through = p;
        through.z = b.min.z + (b.max.z - b.min.z) * (k as f64 + 0.5) / 5.0;
        let s = slice(
            model,
            &mut data,
            &pose.rotation,
            (0, 1),
            through,
            (rx, ry),
            SLICE_CELLS,
        );
        out.push((
            format!("slice-xy-{}.svg", k + 1),
            format!("x–y at z = {:.3} m", through.z),
            s,
        ));
    }
    out.push((
        "slice-xz.svg".into(),
        format!("x–z at y = {:.3} m", p.y),
        slice(
            model,
            &mut data,
            &pose.rotation,
            (0, 2),
            p,
            (rx, rz),
            SLICE_CELLS,
        ),
    ));
    out.push((
        "slice-yz.svg".into(),
        format!("y–z at x = {:.3} m", p.x),
        slice(
            model,
            &mut data,
            &pose.rotation,
            (1, 2),
            p,
            (ry, rz),
            SLICE_CELLS,
        ),
    ));
    out
}

/// Draw every picture of the workspace of `f` into `dir`: the slices and
/// the orientation workspace. Returns the files and their titles.
pub fn write_workspace(
    model: &Model,
    pose: &Pose,
    f: &WorkspaceFigures,
    dir: &Path,
) -> Result<Vec<(String, String)>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files = Vec::new();
    for (file, title, s) in slices(model, pose, f) {
        let title = format!("{}: {title}", model.name());
        crate::drawn_to(&dir.join(&file), |p| slice_svg(&s, &title, p))?;
        files.push((file, title));
    }
    crate::drawn_to(&dir.join("orientation.svg"), |p| orientation_svg(f, p))?;
    files.push((
        "orientation.svg".into(),
        format!("{}: orientation workspace (tilt and torsion)", model.name()),
    ));
    Ok(files)
}

/// The force envelope's map into `path`: per x–y cell the largest
/// worst-case actuator force over z [kN], on a logarithmic scale (grey
/// where no height is feasible).
pub fn envelope_svg(
    title: &str,
    ranges: ((f64, f64), (f64, f64)),
    n: usize,
    map_n: &[f64],
    path: &Path,
) -> Result<(), ReportError> {
    crate::drawn_to(path, |p| draw_envelope(title, ranges, n, map_n, p))
}

fn draw_envelope(
    title: &str,
    (xr, yr): ((f64, f64), (f64, f64)),
    n: usize,
    map_n: &[f64],
    path: &Path,
) -> Result<(), ReportError> {
    let root = SVGBackend::new(path, (640, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let (plot, side) = root.split_horizontally(520);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 14))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(48)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(|e| err(path, e))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .max_light_lines(0)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| err(path, e))?;
    // a logarithmic scale: near a singularity the force grows without
    // bound and would leave the rest of a linear map one colour
    let (lo, hi) = map_n
        .iter()
        .filter(|v| v.is_finite() && **v > 0.0)
        .fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(*v), b.max(*v)));
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo * 1.01))
    } else {
        (1.0, 10.0)
    };
    let scale = |v: f64| (v / lo).ln() / (hi / lo).ln();
    let (cx, cy) = ((xr.1 - xr.0) / n as f64, (yr.1 - yr.0) / n as f64);
    // colours in 20 steps, runs of one colour along each row one rectangle
    let colour = |v: f64| {
        if v.is_finite() {
            viridis((scale(v) * 20.0).floor().min(19.0) / 20.0 + 0.025)
        } else {
            RGBColor(236, 236, 236)
        }
    };
    let mut rects = Vec::new();
    for row in 0..n {
        let mut start = 0;
        for col in 1..=n {
            if col < n && colour(map_n[row * n + col]) == colour(map_n[row * n + start]) {
                continue;
            }
            let (x0, y0) = (xr.0 + start as f64 * cx, yr.0 + row as f64 * cy);
            let x1 = xr.0 + col as f64 * cx;
            rects.push(Rectangle::new(
                [(x0, y0), (x1, y0 + cy)],
                colour(map_n[row * n + start]).filled(),
            ));
            start = col;
        }
    }
    chart.draw_series(rects).map_err(|e| err(path, e))?;
    colour_bar(
        &side,
        "largest force [kN], log scale",
        [hi, (lo * hi).sqrt(), lo].map(|v| format!("{:.3}", v / 1e3)),
        path,
    )?;
    root.present().map_err(|e| err(path, e))
}
