//! SVG plots of a run, drawn from the recorded columns. Long series are
//! reduced to the minimum and maximum of each of at most 100 buckets, which
//! keeps every peak (and every chattering band) visible in a small file.

use std::path::Path;

use hexapod_sim::{MemorySink, Summary};
use plotters::prelude::*;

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
    let drawn = drawer(sink, path, summary)?;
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

/// Tick labels for values spanning `lo..hi`: plain decimals where they
/// read well, exponents otherwise.
fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let big = lo.abs().max(hi.abs());
    if (0.1..1e4).contains(&big) && hi - lo > 1e-3 * big {
        format!("{v:.2}")
    } else {
        format!("{v:.3e}")
    }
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

/// Reference against actual pose, one panel per coordinate.
pub fn tracking(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let t = column(sink, "time_s");
    let panels: Vec<_> = AXES
        .iter()
        .map(|(c, label)| {
            (
                label.to_string(),
                label.to_string(),
                vec![
                    ("reference".to_string(), column(sink, &format!("ref_{c}"))),
                    ("actual".to_string(), column(sink, c)),
                ],
            )
        })
        .collect();
    grid(
        path,
        &format!("{scenario}: reference (blue) and actual pose (red)"),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// Tracking error (reference − actual) per coordinate.
pub fn errors(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let t = column(sink, "time_s");
    let panels: Vec<_> = AXES
        .iter()
        .map(|(c, label)| {
            (
                format!("error in {label}"),
                label.to_string(),
                vec![("error".to_string(), column(sink, &format!("err_{c}")))],
            )
        })
        .collect();
    grid(
        path,
        &format!("{scenario}: tracking error (reference − actual)"),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// Commanded force of every leg.
pub fn forces(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let t = column(sink, "time_s");
    let series = (1..=6)
        .map(|i| {
            (
                format!("leg {i}"),
                column(sink, &format!("force_cmd_leg{i}_n")),
            )
        })
        .collect();
    grid(
        path,
        &format!("{scenario}: commanded leg forces"),
        &[("leg forces".to_string(), "force [N]".to_string(), series)],
        &t,
    )?;
    Ok(true)
}

/// The controller's own signals, one panel each (the first six); nothing when it has none.
pub fn signals(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let scenario = &summary.scenario;
    let names: Vec<String> = sink
        .columns()
        .iter()
        .skip(hexapod_sim::columns::Columns::STANDARD)
        .cloned()
        .collect();
    if names.is_empty() {
        return Ok(false);
    }
    let t = column(sink, "time_s");
    let panels: Vec<_> = names
        .iter()
        .take(6)
        .map(|n| (n.clone(), n.clone(), vec![(n.clone(), column(sink, n))]))
        .collect();
    grid(
        path,
        &format!("{scenario}: controller signals"),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// Estimates of any controller that exposes them, against the true values
/// and the paper's, one panel per parameter (like Wu & Gu's Fig. 2), from the
/// summary's `"parameters"` (each names its recorded column and unit);
/// nothing for controllers that estimate nothing.
pub fn parameters(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let Some(list) = &summary.parameters else {
        return Ok(false);
    };
    let t = column(sink, "time_s");
    let mut panels: Vec<Panel> = Vec::new();
    // the true values of each group's members, drawn as flat lines when few
    let mut truths: std::collections::BTreeMap<usize, Vec<f64>> = Default::default();
    for p in list {
        let name = p.name.clone();
        let unit = p.unit.as_str();
        let c = p.column.as_str();
        if let Some(group) = p.group.as_deref() {
            // one panel per group, one series per estimate, its truth dashed
            // as a flat line when every member shares it
            let at = match panels.iter().position(|(caption, _, _)| caption == group) {
                Some(at) => at,
                None => {
                    panels.push((group.to_string(), group.to_string(), Vec::new()));
                    panels.len() - 1
                }
            };
            panels[at].2.push((name, column(sink, c)));
            if let Some(truth) = p.truth {
                truths.entry(at).or_default().push(truth);
            }
            continue;
        }
        let mut series = vec![("estimate".to_string(), column(sink, c))];
        if let Some(truth) = p.truth {
            series.push(("true".to_string(), vec![truth; t.len()]));
        }
        if let Some(paper) = p.paper {
            series.push(("paper's Table 1".to_string(), vec![paper; t.len()]));
        }
        panels.push((name.clone(), format!("{name} [{unit}]"), series));
    }
    for (at, mut values) in truths {
        values.sort_by(f64::total_cmp);
        values.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
        if values.len() <= 4 {
            for v in values {
                panels[at]
                    .2
                    .push((format!("true {v:.4}"), vec![v; t.len()]));
            }
        }
    }
    panels.truncate(18);
    grid(
        path,
        &format!(
            "{}: {} — parameter estimates",
            summary.scenario, summary.controller
        ),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// Desired and actual actuated coordinates, one panel per joint (like Kim,
/// Kim & Ryu's Fig. 7).
pub fn joints(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let t = column(sink, "time_s");
    let panels: Vec<Panel> = (1..=6)
        .map(|i| {
            (
                format!("joint {i}"),
                "q [m]".to_string(),
                vec![
                    (
                        "desired".to_string(),
                        column(sink, &format!("q_ref_leg{i}_m")),
                    ),
                    ("actual".to_string(), column(sink, &format!("q_leg{i}_m"))),
                ],
            )
        })
        .collect();
    grid(
        path,
        &format!(
            "{}: {} — actuated coordinates, desired (blue) and actual (red)",
            summary.scenario, summary.controller
        ),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// The true joint errors `q − q_d`, one panel per joint, with each sign
/// change of `q̇_d` marked (like Kim, Kim & Ryu's Fig. 8) where there are at
/// most forty.
pub fn joint_errors(
    sink: &MemorySink,
    path: &Path,
    summary: &Summary,
) -> Result<bool, ReportError> {
    let t = column(sink, "time_s");
    let cols = 3;
    let size = (420 * cols as u32, 300 * 2 + 30);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — joint errors q − q_d (reversals of q̇_d marked)",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| err(path, e))?;
    for (i, area) in root.split_evenly((2, cols)).iter().enumerate() {
        let q = column(sink, &format!("q_leg{}_m", i + 1));
        let qr = column(sink, &format!("q_ref_leg{}_m", i + 1));
        let e: Vec<f64> = q.iter().zip(&qr).map(|(a, b)| a - b).collect();
        let reversals: Vec<f64> = hexapod_sim::joint_figures::sign_changes(&column(
            sink,
            &format!("qd_ref_leg{}_m_s", i + 1),
        ))
        .into_iter()
        .filter_map(|k| t.get(k).copied())
        .collect();
        let um: Vec<f64> = e.iter().map(|x| x * 1e6).collect();
        panel(
            area,
            &format!("joint {}", i + 1),
            "q − q_d [µm]",
            &t,
            &[("error", &um)],
            &reversals,
        )
        .map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// The joint errors `q − q_d` within each phase of a controller that learns
/// in phases (the summary's `"learning"`), one panel per phase, in µm;
/// nothing for other runs.
pub fn phases(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let Some(list) = summary
        .controller_figures
        .get("learning")
        .and_then(|l| l["phases"].as_array())
    else {
        return Ok(false);
    };
    let t = column(sink, "time_s");
    let errors: Vec<Vec<f64>> = (1..=6)
        .map(|i| {
            let q = column(sink, &format!("q_leg{i}_m"));
            let r = column(sink, &format!("q_ref_leg{i}_m"));
            q.iter().zip(&r).map(|(a, b)| (a - b) * 1e6).collect()
        })
        .collect();
    // caption, the phase's times, its named series
    type PhasePanel = (String, Vec<f64>, Vec<(String, Vec<f64>)>);
    let mut panels: Vec<PhasePanel> = Vec::new();
    for p in list {
        let (from, to) = (
            p["start_s"].as_f64().unwrap_or(0.0),
            p["end_s"].as_f64().unwrap_or(0.0),
        );
        let rows: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= from && t[k] < to)
            .collect();
        if rows.is_empty() {
            continue;
        }
        let tt: Vec<f64> = rows.iter().map(|&k| t[k]).collect();
        let series = (0..6)
            .map(|i| {
                (
                    format!("joint {}", i + 1),
                    rows.iter().map(|&k| errors[i][k]).collect(),
                )
            })
            .collect();
        let rms = p["tracking_rms_m"].as_f64().unwrap_or(f64::NAN) * 1e6;
        panels.push((
            format!("{} (RMS {rms:.1} µm)", p["name"].as_str().unwrap_or("?")),
            tt,
            series,
        ));
    }
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols);
    let root =
        SVGBackend::new(path, (420 * cols as u32, 300 * rows as u32 + 30)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — joint errors q − q_d in each phase",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| err(path, e))?;
    for (area, (caption, tt, series)) in root.split_evenly((rows, cols)).iter().zip(&panels) {
        let refs: Vec<(&str, &[f64])> = series
            .iter()
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        panel(area, caption, "q − q_d [µm]", tt, &refs, &[]).map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// The position the controller was given — by forward kinematics of the
/// readings — in the x–y plane against the reference, and its distance to
/// the reference and to the truth over time (like Kim, Kim & Ryu's Fig. 9);
/// nothing for runs whose sensors give the true pose.
pub fn fk_path(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    if summary.fk_path.is_none() {
        return Ok(false);
    }
    let t = column(sink, "time_s");
    let get = |n: &str| column(sink, n);
    let (rx, ry, rz) = (get("ref_x_m"), get("ref_y_m"), get("ref_z_m"));
    let (mx, my, mz) = (get("meas_x_m"), get("meas_y_m"), get("meas_z_m"));
    let (x, y, z) = (get("x_m"), get("y_m"), get("z_m"));
    let dist = |a: [&Vec<f64>; 3], b: [&Vec<f64>; 3]| -> Vec<f64> {
        (0..t.len())
            .map(|k| {
                (0..3)
                    .map(|c| (a[c][k] - b[c][k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    * 1e6
            })
            .collect()
    };
    let to_desired = dist([&mx, &my, &mz], [&rx, &ry, &rz]);
    let to_true = dist([&mx, &my, &mz], [&x, &y, &z]);
    let root = SVGBackend::new(path, (1240, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — position by forward kinematics of the readings",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| err(path, e))?;
    let (left, right) = root.split_horizontally(600);
    xy_panel(
        &left,
        &[("desired", &rx, &ry), ("forward kinematics", &mx, &my)],
    )
    .map_err(|e| err(path, e))?;
    let panels = [(
        "distance from the desired and the true position".to_string(),
        "distance [µm]".to_string(),
        vec![
            ("to the desired".to_string(), to_desired),
            ("to the true".to_string(), to_true),
        ],
    )];
    let refs: Vec<(&str, &[f64])> = panels[0]
        .2
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    panel(&right, &panels[0].0, &panels[0].1, &t, &refs, &[]).map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// Paths in the x–y plane with equal scales on both axes.
fn xy_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    paths: &[(&str, &Vec<f64>, &Vec<f64>)],
) -> Result<(), String> {
    let xs: Vec<&[f64]> = paths.iter().map(|p| p.1.as_slice()).collect();
    let ys: Vec<&[f64]> = paths.iter().map(|p| p.2.as_slice()).collect();
    let (xl, xh) = range(&xs);
    let (yl, yh) = range(&ys);
    // equal scales on both axes, so that a circle looks like one
    let half = 0.5 * (xh - xl).max(yh - yl);
    let (cx, cy) = (0.5 * (xl + xh), 0.5 * (yl + yh));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .x_label_formatter(&|v| format!("{v:.3}"))
        .y_label_formatter(&|v| format!("{v:.3}"))
        .max_light_lines(0)
        .x_labels(6)
        .y_labels(6)
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, (name, xs, ys)) in paths.iter().enumerate() {
        let color = colour_of(name, k);
        let step = (xs.len() / 600).max(1);
        let points: Vec<(f64, f64)> = xs
            .iter()
            .zip(ys.iter())
            .step_by(step)
            .map(|(a, b)| (*a, *b))
            .collect();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(1)))
            .map_err(|e| e.to_string())?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    if !paths
        .iter()
        .all(|(n, _, _)| ["reference", "desired", "actual"].contains(n))
    {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The path of the {P} origin in the x–y plane, reference against actual
/// (like Wu & Gu's Fig. 3).
pub fn path(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let (rx, ry, x, y) = (
        column(sink, "ref_x_m"),
        column(sink, "ref_y_m"),
        column(sink, "x_m"),
        column(sink, "y_m"),
    );
    let root = SVGBackend::new(path, (620, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let root = root
        .titled(
            &format!(
                "{}: {} — path in the x–y plane, reference (blue) and actual (red)",
                summary.scenario, summary.controller
            ),
            ("sans-serif", 15),
        )
        .map_err(|e| err(path, e))?;
    xy_panel(&root, &[("reference", &rx, &ry), ("actual", &x, &y)]).map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))?;
    Ok(true)
}

/// The commanded wrench `Jᵀ·F` per axis of {B} (like Iqbal & Bhatti's Figs. 5 and 8).
pub fn control(sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let t = column(sink, "time_s");
    let labels = [
        "force x [N]",
        "force y [N]",
        "force z [N]",
        "moment x [N·m]",
        "moment y [N·m]",
        "moment z [N·m]",
    ];
    let panels: Vec<_> = hexapod_sim::columns::WRENCH
        .iter()
        .zip(labels)
        .map(|(w, label)| {
            (
                label.to_string(),
                label.to_string(),
                vec![(
                    "command".to_string(),
                    column(sink, &format!("wrench_cmd_{w}")),
                )],
            )
        })
        .collect();
    grid(
        path,
        &format!(
            "{}: {} — control action per axis (Jᵀ·F)",
            summary.scenario, summary.controller
        ),
        &panels,
        &t,
    )?;
    Ok(true)
}

/// A cueing run: what the pilot perceives of the specific force per axis
/// and of the angular velocity per axis, in the vehicle and on the platform
/// (the vestibular model's outputs, head frame), and how long each of the
/// law's steps took (the MPC's solve against its 10 ms period).
pub fn cueing(_sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let Some(c) = &summary.cueing_series else {
        return Ok(false);
    };
    let force = |i: usize, p: &[hexapod_cueing::perception::Perceived]| {
        p.iter().map(|x| x.force_m_s2[i]).collect::<Vec<f64>>()
    };
    let rate = |i: usize, p: &[hexapod_cueing::perception::Perceived]| {
        p.iter().map(|x| x.rate_rad_s[i]).collect::<Vec<f64>>()
    };
    let mut panels: Vec<Panel> = Vec::new();
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        panels.push((
            format!("perceived specific force, {axis}"),
            "f [m/s²]".to_string(),
            vec![
                ("vehicle".to_string(), force(i, &c.vehicle)),
                ("platform".to_string(), force(i, &c.platform)),
            ],
        ));
    }
    for (i, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
        panels.push((
            format!("perceived rate, {axis}"),
            "ω [rad/s]".to_string(),
            vec![
                ("vehicle".to_string(), rate(i, &c.vehicle)),
                ("platform".to_string(), rate(i, &c.platform)),
            ],
        ));
    }
    panels.push((
        "the law's step time".to_string(),
        "t [ms]".to_string(),
        vec![(
            "step".to_string(),
            c.law_step_time_s.iter().map(|t| t * 1e3).collect(),
        )],
    ));
    grid(
        path,
        &format!(
            "{}: what the pilot perceives in the vehicle and on the platform",
            summary.scenario
        ),
        &panels,
        &c.time_s,
    )?;
    Ok(true)
}
