//! `sweep.html` and its plots: per controller how often it holds the
//! target and where it fails, the distribution of every figure, every
//! figure against every drawn parameter, the stops by kind, and the worst
//! draws with the command that reruns each alone.

use std::collections::BTreeMap;
use std::path::Path;

use hexapod_sim::sweep::{Draw, Row, FIGURES};
use plotters::prelude::*;

use super::SweepInfo;
use crate::plot::COLORS;
use crate::style::{escape, STYLE};
use crate::{write_file, ReportError};

/// The rows of each controller, in the info's order.
fn by_controller<'a>(info: &SweepInfo, draws: &'a [Draw]) -> Vec<(String, Vec<&'a Row>)> {
    info.controllers
        .iter()
        .map(|c| {
            let rows = draws
                .iter()
                .flat_map(|d| &d.rows)
                .filter(|r| &r.controller == c)
                .collect();
            (c.clone(), rows)
        })
        .collect()
}

/// The `q`-quantile of sorted values (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
    Some(sorted[i])
}

fn figure_values(rows: &[&Row], k: usize) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().filter_map(|r| r.figures[k]).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Figure `k` as its column shows it over `groups`: its name as a person
/// reads it, the factor and the prefixed unit (`units::column`).
fn figure_unit(groups: &[(String, Vec<&Row>)], k: usize) -> (String, f64, String) {
    let (name, unit) = crate::units::split(FIGURES[k]);
    let values = groups
        .iter()
        .flat_map(|(_, rows)| rows.iter().filter_map(|r| r.figures[k]));
    let (factor, unit) = crate::units::column(values, &unit);
    (name, factor, unit)
}

/// A figure in its column's unit, a dash where the run has none.
fn show(x: Option<f64>, factor: f64) -> String {
    x.map_or_else(|| "–".to_string(), |x| crate::units::cell(x, factor))
}

fn colour(k: usize) -> RGBColor {
    COLORS[k % COLORS.len()]
}

/// The axis of a figure: log10 of it when its values span more than a
/// decade and are all positive.
fn axis(values: &[f64]) -> (bool, f64, f64) {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return (false, 0.0, 1.0);
    }
    if lo > 0.0 && hi / lo > 10.0 {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = 0.05 * (b - a);
        (true, a - pad, b + pad)
    } else {
        let (a, b) = linear(values);
        (false, a, b)
    }
}

/// A linear axis around `values`, a little wider.
fn linear(values: &[f64]) -> (f64, f64) {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    (lo - pad, hi + pad)
}

/// A tick's label for a figure in `unit`: the value (10 to it on a log
/// axis) in the prefixed unit that reads best (`30 µm`, `1 mm`), the unit
/// with it since one log axis spans several prefixes.
fn tick(log: bool, v: f64, unit: &str) -> String {
    let value = if log { 10f64.powf(v) } else { v };
    let (number, unit) = crate::units::show(value, unit);
    // a log axis's ticks are round: no trailing zeros
    let number = if log && number.contains('.') {
        number
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        number
    };
    format!("{number} {unit}").trim_end().to_string()
}

/// A figure's name as a person reads it and its unit (`rms_position_error_m`
/// → `RMS position error`, `m`).
fn named(figure: &str) -> (String, String) {
    crate::units::split(figure)
}

fn plot_err(path: &str, e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot {
        path: path.into(),
        message: e.to_string(),
    }
}

/// Each figure against each drawn parameter: a panel per parameter, a
/// colour per controller, the target drawn where it applies.
fn scatter(
    info: &SweepInfo,
    groups: &[(String, Vec<&Row>)],
    k: usize,
) -> Result<String, ReportError> {
    let name = FIGURES[k];
    let file = format!("scatter-{name}.svg");
    let all: Vec<f64> = groups
        .iter()
        .flat_map(|(_, r)| figure_values(r, k))
        .collect();
    let (log, ylo, yhi) = axis(&all);
    let n = info.parameters.len().max(1);
    let cols = n.min(3);
    let rows = n.div_ceil(cols);
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (1200, 80 + 300 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(&file, e))?;
        let (top, body) = root.split_vertically(50);
        // the legend: a swatch and label per controller
        for (c, (label, _)) in groups.iter().enumerate() {
            let x = 20 + 230 * c as i32;
            top.draw(&Circle::new((x, 25), 5, colour(c).filled()))
                .map_err(|e| plot_err(&file, e))?;
            top.draw(&Text::new(label.clone(), (x + 10, 18), ("sans-serif", 14)))
                .map_err(|e| plot_err(&file, e))?;
        }
        let panels = body.split_evenly((rows, cols));
        for (p, (path, _)) in info.parameters.iter().enumerate() {
            let xs: Vec<f64> = groups
                .iter()
                .flat_map(|(_, r)| r.iter().map(|r| r.values[p]))
                .collect();
            let (xlo, xhi) = linear(&xs);
            let mut chart = ChartBuilder::on(&panels[p])
                .caption(path, ("sans-serif", 14))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(70)
                .build_cartesian_2d(xlo..xhi, ylo..yhi)
                .map_err(|e| plot_err(&file, e))?;
            let (title, unit) = named(name);
            let ylabel = |v: &f64| tick(log, *v, &unit);
            chart
                .configure_mesh()
                .y_desc(title.as_str())
                .y_label_formatter(&ylabel)
                .x_labels(5)
                .y_labels(6)
                .draw()
                .map_err(|e| plot_err(&file, e))?;
            for (c, (_, rows)) in groups.iter().enumerate() {
                let points = rows.iter().filter_map(|r| {
                    r.figures[k].map(|y| (r.values[p], if log { y.log10() } else { y }))
                });
                chart
                    .draw_series(points.map(|xy| Circle::new(xy, 3, colour(c).filled())))
                    .map_err(|e| plot_err(&file, e))?;
            }
            if let Some((figure, max)) = &info.target {
                if figure == name {
                    let y = if log { max.log10() } else { *max };
                    if y > ylo && y < yhi {
                        chart
                            .draw_series(LineSeries::new(
                                [(xlo, y), (xhi, y)],
                                BLACK.stroke_width(1),
                            ))
                            .map_err(|e| plot_err(&file, e))?;
                    }
                }
            }
        }
        root.present().map_err(|e| plot_err(&file, e))?;
    }
    Ok(svg)
}

/// The distribution of a figure: a histogram per controller on shared bins.
fn histogram(groups: &[(String, Vec<&Row>)], k: usize) -> Result<String, ReportError> {
    let name = FIGURES[k];
    let file = format!("histogram-{name}.svg");
    let all: Vec<f64> = groups
        .iter()
        .flat_map(|(_, r)| figure_values(r, k))
        .collect();
    let (log, lo, hi) = axis(&all);
    const BINS: usize = 24;
    let width = (hi - lo) / BINS as f64;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 40 + 150 * groups.len() as u32))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(&file, e))?;
        let panels = root.split_evenly((groups.len().max(1), 1));
        for (c, (label, rows)) in groups.iter().enumerate() {
            let mut counts = [0usize; BINS];
            for v in figure_values(rows, k) {
                let x = if log { v.log10() } else { v };
                let b = (((x - lo) / width) as usize).min(BINS - 1);
                counts[b] += 1;
            }
            let top = counts.iter().copied().max().unwrap_or(0).max(1);
            let mut chart = ChartBuilder::on(&panels[c])
                .caption(label, ("sans-serif", 14))
                .margin(8)
                .x_label_area_size(28)
                .y_label_area_size(40)
                .build_cartesian_2d(lo..hi, 0..top + 1)
                .map_err(|e| plot_err(&file, e))?;
            let (title, unit) = named(name);
            let xlabel = |v: &f64| tick(log, *v, &unit);
            chart
                .configure_mesh()
                .x_desc(title.as_str())
                .x_label_formatter(&xlabel)
                .y_labels(3)
                .draw()
                .map_err(|e| plot_err(&file, e))?;
            chart
                .draw_series(
                    counts
                        .iter()
                        .enumerate()
                        .filter(|(_, n)| **n > 0)
                        .map(|(b, n)| {
                            let x0 = lo + b as f64 * width;
                            Rectangle::new([(x0, 0), (x0 + width, *n)], colour(c).mix(0.7).filled())
                        }),
                )
                .map_err(|e| plot_err(&file, e))?;
        }
        root.present().map_err(|e| plot_err(&file, e))?;
    }
    Ok(svg)
}

/// Write `sweep.html` and its plots into `dir`.
pub(super) fn write(dir: &Path, info: &SweepInfo, draws: &[Draw]) -> Result<(), ReportError> {
    let groups = by_controller(info, draws);
    let mut h = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width\"><title>Sweep: {0}</title>\
         <style>{STYLE}</style></head><body>\n<h1>Sweep: {0}</h1>\n<p>{1}</p>\n",
        escape(&info.name),
        escape(&info.description)
    );
    let done: Vec<usize> = draws.iter().map(|d| d.draw).collect();
    h.push_str(&format!(
        "<p class=\"note\">{} of {} draws of <code>{}</code>, each through {} controllers. \
         Figures are those of a run's <code>summary.json</code>, over the whole run; a run that \
         stopped early has none and counts as failing. The table: <a href=\"{}\">{}</a>.</p>\n",
        done.len(),
        info.draws,
        escape(&info.scenario),
        info.controllers.len(),
        super::TABLE,
        super::TABLE
    ));
    if done.len() < info.draws {
        let missing: Vec<String> = (0..info.draws)
            .filter(|k| done.binary_search(k).is_err())
            .take(20)
            .map(|k| k.to_string())
            .collect();
        h.push_str(&format!(
            "<p class=\"note\">Incomplete: {} draws missing (first: {}). \
             <code>hexapod sweep … --resume</code> finishes them.</p>\n",
            info.draws - done.len(),
            missing.join(", ")
        ));
    }

    h.push_str(
        "<h2>What was drawn</h2>\n<table><tr><th>parameter</th><th>distribution</th></tr>\n",
    );
    for (p, d) in &info.parameters {
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td></tr>\n",
            escape(p),
            escape(d)
        ));
    }
    h.push_str("</table>\n");

    if let Some((figure, max)) = &info.target {
        let k = FIGURES.iter().position(|f| f == figure).unwrap_or(0);
        let (name, factor, unit) = figure_unit(&groups, k);
        let (bound, bound_unit) = crate::units::show(*max, &crate::units::split(figure).1);
        h.push_str(&format!(
            "<h2 id=\"target\">Which controller holds {} ≤ {bound} {bound_unit}</h2>\n<table><tr><th>controller</th>\
             <th>holds on</th><th>stopped</th><th>median [{unit}]</th><th>90 % [{unit}]</th><th>worst [{unit}]</th><th>the draws where it fails span</th></tr>\n",
            escape(&name)
        ));
        for (label, rows) in &groups {
            let holds = rows
                .iter()
                .filter(|r| r.figures[k].is_some_and(|v| v <= *max))
                .count();
            let stopped = rows.iter().filter(|r| r.stopped.is_some()).count();
            let v = figure_values(rows, k);
            let failing: Vec<&&Row> = rows
                .iter()
                .filter(|r| !r.figures[k].is_some_and(|v| v <= *max))
                .collect();
            let span = if failing.is_empty() {
                "none fails".to_string()
            } else {
                info.parameters
                    .iter()
                    .enumerate()
                    .map(|(p, (path, _))| {
                        let lo = failing
                            .iter()
                            .map(|r| r.values[p])
                            .fold(f64::INFINITY, f64::min);
                        let hi = failing
                            .iter()
                            .map(|r| r.values[p])
                            .fold(f64::NEG_INFINITY, f64::max);
                        format!(
                            "{path} {}…{}",
                            crate::units::plain(lo),
                            crate::units::plain(hi)
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            h.push_str(&format!(
                "<tr><td>{}</td><td class=\"num\">{holds} of {} ({:.0} %)</td><td class=\"num\">{stopped}</td>\
                 <td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
                escape(label),
                rows.len(),
                100.0 * holds as f64 / rows.len().max(1) as f64,
                show(quantile(&v, 0.5), factor),
                show(quantile(&v, 0.9), factor),
                if stopped > 0 { "stopped".to_string() } else { show(v.last().copied(), factor) },
                escape(&span)
            ));
        }
        h.push_str("</table>\n");
    }

    h.push_str("<h2>Every figure: median and 90 % of the draws that ran to the end</h2>\n<table><tr><th>controller</th>");
    let units: Vec<(String, f64, String)> = (0..FIGURES.len())
        .map(|k| figure_unit(&groups, k))
        .collect();
    for (name, _, unit) in &units {
        h.push_str(&format!("<th>{} [{}]</th>", escape(name), escape(unit)));
    }
    h.push_str("</tr>\n");
    for (label, rows) in &groups {
        h.push_str(&format!("<tr><td>{}</td>", escape(label)));
        for (k, (_, factor, _)) in units.iter().enumerate() {
            let v = figure_values(rows, k);
            h.push_str(&format!(
                "<td class=\"num\">{} ({})</td>",
                show(quantile(&v, 0.5), *factor),
                show(quantile(&v, 0.9), *factor)
            ));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");

    h.push_str("<h2>Stops</h2>\n<table><tr><th>controller</th><th>stopped early</th><th>by kind</th></tr>\n");
    for (label, rows) in &groups {
        let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
        for r in rows.iter() {
            if let Some(k) = &r.stop_kind {
                *kinds.entry(k.as_str()).or_default() += 1;
            }
        }
        let stopped: usize = kinds.values().sum();
        let list: Vec<String> = kinds.iter().map(|(k, n)| format!("{k}: {n}")).collect();
        h.push_str(&format!(
            "<tr><td>{}</td><td class=\"num\">{stopped} of {} ({:.0} %)</td><td>{}</td></tr>\n",
            escape(label),
            rows.len(),
            100.0 * stopped as f64 / rows.len().max(1) as f64,
            escape(&list.join("; "))
        ));
    }
    h.push_str("</table>\n");

    // the worst draws of each controller by the target's figure (or the
    // RMS position error), stopped runs first, with the command to rerun one
    let k = info
        .target
        .as_ref()
        .and_then(|(f, _)| FIGURES.iter().position(|x| x == f))
        .unwrap_or(0);
    h.push_str(&format!(
        "<h2>Worst draws by {}</h2>\n<p>Rerun one alone, with every output of a single run: \
         <code>hexapod sweep {} --draw K --out DIR</code>.</p>\n<table><tr><th>controller</th><th>draw</th>",
        crate::units::split(FIGURES[k]).0,
        escape(&info.scenario)
    ));
    for (p, _) in &info.parameters {
        h.push_str(&format!("<th>{}</th>", escape(p)));
    }
    let (name, factor, unit) = figure_unit(&groups, k);
    h.push_str(&format!(
        "<th>{} [{}]</th><th>stopped</th></tr>\n",
        escape(&name),
        escape(&unit)
    ));
    for (label, rows) in &groups {
        let mut worst: Vec<&&Row> = rows.iter().collect();
        worst.sort_by(|a, b| match (a.figures[k], b.figures[k]) {
            (None, None) => a.draw.cmp(&b.draw),
            (None, Some(_)) => std::cmp::Ordering::Less,
            (Some(_), None) => std::cmp::Ordering::Greater,
            (Some(x), Some(y)) => y.total_cmp(&x).then(a.draw.cmp(&b.draw)),
        });
        for r in worst.iter().take(3) {
            h.push_str(&format!(
                "<tr><td>{}</td><td class=\"num\">{}</td>",
                escape(label),
                r.draw
            ));
            for v in &r.values {
                h.push_str(&format!(
                    "<td class=\"num\">{}</td>",
                    crate::units::plain(*v)
                ));
            }
            h.push_str(&format!(
                "<td class=\"num\">{}</td><td>{}</td></tr>\n",
                show(r.figures[k], factor),
                escape(r.stopped.as_deref().unwrap_or(""))
            ));
        }
    }
    h.push_str("</table>\n");

    h.push_str("<h2>Every figure against every drawn parameter</h2>\n");
    for (k, f) in FIGURES.iter().enumerate() {
        let svg = scatter(info, &groups, k)?;
        let file = format!("scatter-{f}.svg");
        write_file(&dir.join(&file), svg.as_bytes())?;
        h.push_str(&format!("<h3>{f}</h3>\n<img src=\"{file}\" alt=\"{f} against each drawn parameter\" style=\"max-width:100%\">\n"));
    }
    h.push_str("<h2>Distributions</h2>\n");
    for (k, f) in FIGURES.iter().enumerate() {
        let svg = histogram(&groups, k)?;
        let file = format!("histogram-{f}.svg");
        write_file(&dir.join(&file), svg.as_bytes())?;
        h.push_str(&format!("<h3>{f}</h3>\n<img src=\"{file}\" alt=\"distribution of {f}\" style=\"max-width:100%\">\n"));
    }
    h.push_str("</body></html>\n");
    write_file(&dir.join(super::PAGE), h.as_bytes())
}

/// Per controller: how many of its runs hold the target, of how many.
pub fn holding(info: &SweepInfo, draws: &[Draw]) -> Vec<(String, usize, usize)> {
    let Some((figure, max)) = &info.target else {
        return Vec::new();
    };
    let k = FIGURES.iter().position(|f| f == figure).unwrap_or(0);
    by_controller(info, draws)
        .into_iter()
        .map(|(label, rows)| {
            let holds = rows
                .iter()
                .filter(|r| r.figures[k].is_some_and(|v| v <= *max))
                .count();
            (label, holds, rows.len())
        })
        .collect()
}
