//! `index.html`: the page a user opens first. The papers' table on top, then
//! the controllers side by side, then every run folded: its key figures, its
//! replay and its plots (linked from the run's folder, not inlined, so the
//! page stays small). Self-contained: styles and the replay viewer are in
//! the page, the data next to it; it works from a file without network.

use crate::claims::{self, ClaimsFile};
use crate::style::{escape, STYLE};
use crate::{table, RunReport};

/// The replay viewer and the self-test, as the page embeds them.
const VIEWER: &str = include_str!("viewer.js");

/// The HTML report.
pub fn index(
    title: &str,
    runs: &[RunReport],
    notes: &[String],
    claims: Option<&ClaimsFile>,
    sweeps: &[crate::sweep::SweepReport],
    design: &[crate::design::page::DesignReport],
) -> String {
    let mut h = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width\"><title>{0}</title>\
         <style>{STYLE}</style></head><body>\n<h1>{0}</h1>\n",
        escape(title)
    );
    for n in notes {
        h.push_str(&format!("<p class=\"note\">{}</p>\n", escape(n)));
    }
    h.push_str(
        "<nav><a href=\"#papers\">The papers</a><a href=\"#comparison\">Controllers side by side</a>",
    );
    let faults = table::faults(runs);
    if !faults.is_empty() {
        h.push_str("<a href=\"#faults\">Faults</a>");
    }
    let swept = crate::sweep::index_table(sweeps);
    if !swept.is_empty() {
        h.push_str("<a href=\"#sweeps\">Sweeps</a>");
    }
    let cueing = table::cueing(runs);
    if !cueing.is_empty() {
        h.push_str("<a href=\"#cueing\">Motion cueing</a>");
    }
    if !design.is_empty() {
        h.push_str("<a href=\"#design\">Design analysis</a>");
    }
    h.push_str("<a href=\"#runs\">Every run</a></nav>\n");
    if let Some(c) = claims {
        papers(&mut h, c, runs);
    }
    let comparison = table::comparison(runs);
    if !comparison.is_empty() {
        h.push_str("<h2 id=\"comparison\">Controllers side by side</h2>\n");
        h.push_str(&table::html_table(&comparison, escape));
    }
    let disturbance = table::disturbance(runs);
    if !disturbance.is_empty() {
        h.push_str("<h2>Disturbance rejection</h2>\n");
        h.push_str(&table::html_table(&disturbance, escape));
    }
    let joints = table::joint_space(runs);
    if !joints.is_empty() {
        h.push_str("<h2>Joint space and the pose by forward kinematics of the readings</h2>\n");
        h.push_str(&table::html_table(&joints, escape));
    }
    if !faults.is_empty() {
        h.push_str("<h2 id=\"faults\">Faults and the supervisor</h2>\n");
        h.push_str(&table::html_table(&faults, escape));
    }
    if !cueing.is_empty() {
        h.push_str("<h2 id=\"cueing\">Motion cueing</h2>\n<p>What a pilot would perceive on the platform against the vehicle, through the vestibular model (docs/motion-cueing.md); each run's plot cueing.svg shows both per axis. The clairvoyant reference knows the vehicle's whole motion and is planned before the run (its step's maximum is that planning): not a law a simulator can run, but what the platform could do at best under the same limits, for a law that cannot move before the vehicle does.</p>\n");
        h.push_str(&table::html_table(&cueing, escape));
        let ratios = table::cueing_ratios(runs);
        if !ratios.is_empty() {
            h.push_str("<p>The optimal washout, the model-predictive cueing and the clairvoyant reference against the classical washout, signal by signal (below 1: theirs is smaller).</p>\n");
            h.push_str(&table::html_table(&ratios, escape));
        }
    }
    if !swept.is_empty() {
        h.push_str("<h2 id=\"sweeps\">Sweeps</h2>\n");
        h.push_str(&sweep_table(&swept));
    }
    h.push_str(&crate::design::page::html(design, escape));
    h.push_str("<h2 id=\"runs\">Every run</h2>\n<details><summary>All runs at a glance</summary>\n<table><tr>");
    let (headers, rows) = table::key_table(runs);
    for head in &headers {
        h.push_str(&format!("<th>{}</th>", escape(head)));
    }
    h.push_str("</tr>\n");
    for (run, row) in runs.iter().zip(&rows) {
        h.push_str("<tr>");
        for (i, cell) in row.iter().enumerate() {
            if i == 0 {
                h.push_str(&format!(
                    "<td><a href=\"#{}\">{}</a></td>",
                    escape(&run.folder),
                    escape(cell)
                ));
            } else {
                h.push_str(&format!("<td class=\"num\">{}</td>", escape(cell)));
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></details>\n");
    for run in runs {
        run_section(&mut h, run);
    }
    h.push_str("<pre id=\"selftest\"></pre>\n<script>\n");
    h.push_str(VIEWER);
    h.push_str("</script>\n</body></html>\n");
    h
}

/// The sweeps' Markdown table as HTML, the `[name](link)` cells as links.
fn sweep_table(lines: &[String]) -> String {
    let mut h = String::from("<table>");
    for (i, line) in lines.iter().enumerate() {
        if i == 1 {
            continue;
        }
        let tag = if i == 0 { "th" } else { "td" };
        h.push_str("<tr>");
        for cell in line.trim().trim_matches('|').split('|') {
            let cell = cell.trim();
            let inner = match cell.strip_prefix('[').and_then(|c| c.split_once("](")) {
                Some((name, link)) => format!(
                    "<a href=\"{}\">{}</a>",
                    escape(link.trim_end_matches(')')),
                    escape(name)
                ),
                None => escape(cell),
            };
            h.push_str(&format!("<{tag}>{inner}</{tag}>"));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    h
}

/// The papers' table: a row per claim.
fn papers(h: &mut String, claims: &ClaimsFile, runs: &[RunReport]) {
    h.push_str(
        "<h2 id=\"papers\">The papers</h2>\n<table><tr><th>paper · machine</th><th>claim</th>\
         <th>measured as</th><th>the paper says</th><th>the paper's law here</th>\
         <th>hexapod's law or the paper's better variant</th><th>target</th><th>met</th></tr>\n",
    );
    for row in claims::rows(claims, runs) {
        let c = row.claim;
        let cell =
            |f: &Option<(&RunReport, Option<f64>)>, figure: &Option<claims::Figure>| match f {
                Some((run, value)) => format!(
                    "<td class=\"num\"><a href=\"#{}\">{}</a>{}</td>",
                    escape(&run.folder),
                    value.map_or("none".to_string(), |v| format!(
                        "{} {}",
                        claims::number(v),
                        escape(&c.unit)
                    )),
                    figure.as_ref().and_then(|f| f.note.as_deref()).map_or(
                        String::new(),
                        |n| format!("<br><small>{}</small>", escape(n))
                    )
                ),
                None => "<td>–</td>".to_string(),
            };
        let met = match row.met {
            Some(true) => "<td class=\"met\">yes</td>",
            Some(false) => "<td class=\"missed\">no</td>",
            None => "<td>–</td>",
        };
        h.push_str(&format!(
            "<tr><td>{} · {}</td><td>{}</td><td>{}</td><td>{}</td>{}{}<td>{}</td>{met}</tr>\n",
            escape(&c.paper),
            escape(&c.machine),
            escape(&c.claim),
            escape(&c.measure),
            escape(&c.paper_says),
            cell(&row.theirs, &c.theirs),
            cell(&row.ours, &c.ours),
            escape(&claims::target_text(c)),
        ));
    }
    h.push_str("</table>\n");
}

/// One run, folded: key figures, parameters, records, replay, plots.
fn run_section(h: &mut String, run: &RunReport) {
    let s = &run.summary;
    let headline = match &s.stopped {
        Some(reason) => format!("stopped: {reason}"),
        None => {
            let (v, u) = crate::units::show(s.tracking.rms_position_error_m, "m");
            format!("RMS position error {v} {u}")
        }
    };
    h.push_str(&format!(
        "<details class=\"run\" id=\"{}\"><summary><b>{}</b> · {} <small>— {}</small></summary>\n<p>{}</p>\n<div class=\"figs\"><div>",
        escape(&run.folder),
        escape(&s.scenario),
        escape(&s.controller),
        escape(&headline),
        escape(&s.description)
    ));
    h.push_str("<table><tr><th>figure</th><th>value</th><th>unit</th></tr>\n");
    for [name, value, unit] in table::key_figures(run) {
        h.push_str(&format!(
            "<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
            escape(&name),
            escape(&value),
            escape(&unit)
        ));
    }
    h.push_str("</table>");
    let parameters = table::parameter_table(run);
    if !parameters.is_empty() {
        h.push_str(&table::html_table(&parameters, escape));
    }
    for (title, heads, rows) in table::run_records(run) {
        h.push_str(&format!(
            "<table><tr><th colspan=\"{}\">{}</th></tr><tr>",
            heads.len(),
            escape(&title)
        ));
        for head in &heads {
            h.push_str(&format!("<th>{}</th>", escape(head)));
        }
        h.push_str("</tr>");
        for row in rows {
            h.push_str("<tr>");
            for cell in row {
                h.push_str(&format!("<td>{}</td>", escape(&cell)));
            }
            h.push_str("</tr>");
        }
        h.push_str("</table>\n");
    }
    h.push_str(&format!(
        "</div><div class=\"replay\" data-id=\"{0}\" data-src=\"{0}/{1}\"><canvas width=\"560\" height=\"400\"></canvas>\
         <div class=\"controls\"><button type=\"button\">▶ play</button><select>\
         <option value=\"0.25\">¼×</option><option value=\"1\" selected>1×</option><option value=\"4\">4×</option></select>\
         <input type=\"range\" min=\"0\" max=\"0\" value=\"0\"><span class=\"time\"></span></div>\
         <small>drag to turn · legs coloured by force, blue 0 to red at the run's peak</small></div></div>\n",
        escape(&run.folder),
        crate::replay::FILE
    ));
    h.push_str(&format!(
        "<p>Files: <a href=\"{0}/summary.json\">summary.json</a>, <a href=\"{0}/{1}\">{1}</a></p>\n",
        escape(&run.folder),
        crate::timeseries::FILE
    ));
    for p in &run.plots {
        // plots over time carry the replay's cursor, placed by their axes
        let axes: Vec<String> = p
            .time_axes
            .iter()
            .map(|[x0, x1, t0, t1]| format!("[{x0},{x1},{t0},{t1}]"))
            .collect();
        let data = if axes.is_empty() {
            String::new()
        } else {
            format!(" data-axes=\"[{}]\"", axes.join(","))
        };
        h.push_str(&format!(
            "<div class=\"plot\"{data}><img src=\"{}/{}\" alt=\"{}\" loading=\"lazy\"></div>\n",
            escape(&run.folder),
            escape(&p.file),
            escape(&p.title)
        ));
    }
    h.push_str("</details>\n");
}
