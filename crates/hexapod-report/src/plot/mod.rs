//! SVG plots of a run, drawn from the recorded columns. Long series are
//! reduced to the minimum and maximum of each of at most 100 buckets, which
//! keeps every peak (and every chattering band) visible in a small file.

use std::path::Path;

use hexapod_sim::{MemorySink, Summary};
use plotters::prelude::*;

mod cueing;
mod estimates;
mod joints;
mod motion;

pub use cueing::cueing;
pub use estimates::{parameters, signals};
pub use joints::{joint_errors, joints, phases};
pub use motion::{control, errors, fk_path, forces, path, tracking};

use crate::ReportError;

thread_local! {
    /// The time axes the plot being drawn has, as `[x_start, x_end, t_start,
    /// t_end]` (pixels from the plot's left edge, seconds): where a cursor at
    /// a time crosses each panel. Filled by [`panel`], read by [`draw`].
    static TIME_AXES: std::cell::RefCell<Vec<[f64; 4]>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Draw one of [`PLOTS`]; returns whether it drew anything and, if so, its
/// time axes (`[x_start_px, x_end_px, t_start_s, t_end_s]` per panel).
pub fn draw(
    drawer: Draw,
    sink: &MemorySink,
    path: &Path,
    summary: &Summary,
) -> Result<Option<Vec<[f64; 4]>>, ReportError> {
    TIME_AXES.with(|a| a.borrow_mut().clear());
    let drawn = crate::drawn_to(path, |p| drawer(sink, p, summary))?;
    Ok(drawn.then(|| TIME_AXES.with(|a| a.borrow().clone())))
}

/// A plot drawer: returns whether it drew anything.
pub type Draw = fn(&MemorySink, &Path, &Summary) -> Result<bool, ReportError>;

/// Every plot of a run: file name, title, drawer.
pub const PLOTS: [(&str, &str, Draw); 12] = [
    ("tracking.svg", "Reference and actual pose", tracking),
    ("path.svg", "Path in the x–y plane", path),
    ("errors.svg", "Tracking errors", errors),
    (
        "joints.svg",
        "Actuated coordinates, desired and actual",
        joints,
    ),
    (
        "joint_errors.svg",
        "Joint errors, reversals marked",
        joint_errors,
    ),
    (
        "fk_path.svg",
        "Position by forward kinematics of the readings",
        fk_path,
    ),
    ("phases.svg", "Joint errors in each learning phase", phases),
    ("forces.svg", "Leg forces", forces),
    ("control.svg", "Control action per axis", control),
    ("signals.svg", "Controller signals", signals),
    ("parameters.svg", "Parameter estimates", parameters),
    (
        "cueing.svg",
        "Perceived specific force and rate, vehicle and platform",
        cueing,
    ),
];

/// Buckets of a series across a panel: two points (its minimum and maximum)
/// each, about a point per two pixels of a 420-pixel panel's
/// plotting area — peaks and chattering bands survive, the files stay small.
const BUCKETS: usize = 100;

/// Room right of a panel's data for its legend [px].
const LEGEND_WIDTH: u32 = 100;

/// Marks drawn in one panel at most; past that they would hide the data.
const MAX_MARKS: usize = 40;
const AXES: [(&str, &str); 6] = [
    ("x_m", "x [m]"),
    ("y_m", "y [m]"),
    ("z_m", "z [m]"),
    ("roll_rad", "roll [rad]"),
    ("pitch_rad", "pitch [rad]"),
    ("yaw_rad", "yaw [rad]"),
];
pub(crate) const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Keep the min and max of each bucket, in time order.
fn reduce(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * BUCKETS {
        return t.iter().zip(y).map(|(a, b)| (*a, *b)).collect();
    }
    let size = n.div_ceil(BUCKETS);
    let mut out = Vec::with_capacity(2 * BUCKETS);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
    }
    out
}

fn range(series: &[&[f64]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &v in s.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0)).max(1e-15);
    (lo - pad, hi + pad)
}

fn err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The same colour for the same role in every plot: references and desired
/// values blue, actual values red, truths black, the papers' values green;
/// other series by their place.
fn colour_of(name: &str, k: usize) -> RGBColor {
    if name.starts_with("reference") || name.starts_with("desired") {
        COLORS[0]
    } else if name.starts_with("actual") {
        COLORS[1]
    } else if name.starts_with("true") {
        RGBColor(20, 20, 20)
    } else if name.starts_with("paper") {
        COLORS[2]
    } else {
        COLORS[k % COLORS.len()]
    }
}

/// The factor and the axis title that show `series` (in the unit between
/// the brackets of `label`) in the prefixed unit that keeps the largest
/// value between 1 and 1000; units that take no prefix stay as they are.
fn scaled_unit(label: &str, series: &[(&str, &[f64])]) -> (f64, String) {
    let Some((name, rest)) = label.rsplit_once(" [") else {
        return (1.0, label.to_string());
    };
    let unit = rest.trim_end_matches(']');
    if !["m", "rad", "N", "N·m", "m/s", "rad/s"].contains(&unit) {
        return (1.0, label.to_string());
    }
    let big = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .filter(|x| x.is_finite())
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    if big == 0.0 {
        return (1.0, label.to_string());
    }
    let (factor, prefix) = crate::units::prefix(big);
    (factor, format!("{name} [{prefix}{unit}]"))
}

/// Tick labels for values spanning `lo..hi` (already in a scaled unit,
/// so mostly between 1 and 1000): plain decimals, as many as tell six
/// ticks apart (530.02, not 5.300e2); exponents only for magnitudes no
/// prefix brings near 1.
fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let big = lo.abs().max(hi.abs());
    let step = (hi - lo) / 6.0;
    // a tick at zero computed as 1e-28
    if v.abs() < 1e-9 * big.max(step) {
        return "0".to_string();
    }
    if !(1e-4..1e7).contains(&big) {
        return format!("{v:.2e}");
    }
    let decimals = if step > 0.0 {
        (-step.log10()).ceil().clamp(0.0, 6.0) as usize
    } else {
        2
    };
    format!("{v:.decimals$}")
}

/// One panel: a few named series over time, with dashed vertical marks at
/// `marks_s` [s].
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    y_label: &str,
    t: &[f64],
    series: &[(&str, &[f64])],
    marks_s: &[f64],
) -> Result<(), String> {
    let t_start = t.first().copied().unwrap_or(0.0);
    let t_end = t.last().copied().unwrap_or(1.0).max(t_start + 1e-9);
    // values in the prefixed unit that keeps them between 1 and 1000 (µm,
    // mrad, kN), the unit in the axis title
    let (factor, y_label) = scaled_unit(y_label, series);
    let scaled: Vec<(&str, Vec<f64>)> = series
        .iter()
        .map(|(n, v)| (*n, v.iter().map(|x| x * factor).collect()))
        .collect();
    let series: Vec<(&str, &[f64])> = scaled.iter().map(|(n, v)| (*n, v.as_slice())).collect();
    let all: Vec<&[f64]> = series.iter().map(|(_, s)| *s).collect();
    let (lo, hi) = range(&all);
    // a reference against the actual value needs no legend: the colours say
    // it (and the plot's title); other legends sit right of the data
    let roles_only = series.len() == 2
        && series
            .iter()
            .all(|(n, _)| ["reference", "desired", "actual"].contains(n));
    let legend = series.len() > 1 && !roles_only;
    // the unit stands once, on the axis, in its scaled form: a caption
    // that repeats the unscaled one ("x [m]" over an axis in mm) drops it
    let caption = match caption.rsplit_once(" [") {
        Some((name, _)) if caption.ends_with(']') && y_label.contains('[') => name,
        _ => caption,
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(8)
        .margin_right(if legend { LEGEND_WIDTH } else { 8 })
        .x_label_area_size(32)
        .y_label_area_size(62)
        .build_cartesian_2d(t_start..t_end, lo..hi)
        .map_err(|e| e.to_string())?;
    let (xs, _) = chart.plotting_area().get_pixel_range();
    TIME_AXES.with(|a| {
        a.borrow_mut()
            .push([xs.start as f64, xs.end as f64, t_start, t_end])
    });
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(y_label.as_str())
        .y_label_formatter(&|v| tick_label(*v, lo, hi))
        .max_light_lines(0)
        .x_labels(6)
        .y_labels(6)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    if marks_s.len() <= MAX_MARKS {
        for &m in marks_s {
            chart
                .draw_series(LineSeries::new(
                    vec![(m, lo), (m, hi)],
                    COLORS[3].mix(0.5).stroke_width(1),
                ))
                .map_err(|e| e.to_string())?;
        }
    }
    for (k, (name, y)) in series.iter().enumerate() {
        let color = colour_of(name, k);
        chart
            .draw_series(LineSeries::new(reduce(t, y), color.stroke_width(1)))
            .map_err(|e| e.to_string())?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    if legend {
        // drawn on the panel beside the data: a swatch and a name per series
        let (bx, by) = area.get_base_pixel();
        let (_, ys) = chart.plotting_area().get_pixel_range();
        let x = xs.end - bx + 6;
        for (k, (name, _)) in series.iter().enumerate() {
            let y = ys.start - by + 6 + 13 * k as i32;
            let color = colour_of(name, k);
            area.draw(&PathElement::new(
                vec![(x, y), (x + 14, y)],
                color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?;
            area.draw(&Text::new(
                name.to_string(),
                (x + 18, y - 5),
                ("sans-serif", 10).into_font().color(&BLACK),
            ))
            .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// A panel to draw: caption, y-axis label, named series.
type Panel = (String, String, Vec<(String, Vec<f64>)>);

fn grid(path: &Path, title: &str, panels: &[Panel], t: &[f64]) -> Result<(), ReportError> {
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols);
    // a lone panel gets the room a whole row of three would have
    let (w, h) = if panels.len() == 1 {
        (1000, 420)
    } else {
        (420, 300)
    };
    let size = (w * cols as u32, h * rows as u32 + 30);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(title, ("sans-serif", 18))
        .map_err(|e| err(path, e))?;
    let areas = root.split_evenly((rows, cols));
    for (area, (caption, ylabel, series)) in areas.iter().zip(panels) {
        let refs: Vec<(&str, &[f64])> = series
            .iter()
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        panel(area, caption, ylabel, t, &refs, &[]).map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))
}

fn column(sink: &MemorySink, name: &str) -> Vec<f64> {
    sink.column(name).unwrap_or_default()
}
