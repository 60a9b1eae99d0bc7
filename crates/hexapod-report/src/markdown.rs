//! `index.md`: the same report for reading on a code host — the papers'
//! table, the comparisons, then every run with its figures and plots.

use crate::claims::{self, ClaimsFile};
use crate::{table, RunReport};

/// The papers' table as Markdown lines.
fn papers(claims: &ClaimsFile, runs: &[RunReport]) -> Vec<String> {
    let mut out = vec![
        "| paper · machine | claim | measured as | the paper says | the paper's law here | hexapod's law or the paper's better variant | target | met |".to_string(),
        "| --- | --- | --- | --- | --- | --- | --- | --- |".to_string(),
    ];
    for row in claims::rows(claims, runs) {
        let c = row.claim;
        let cell = |f: &Option<(&RunReport, Option<f64>)>, figure: &Option<claims::Figure>| match f
        {
            Some((run, value)) => format!(
                "[{}](#{}){}",
                value.map_or("none".to_string(), |v| format!(
                    "{} {}",
                    claims::number(v),
                    c.unit
                )),
                anchor(&run.summary.scenario, &run.summary.controller),
                figure
                    .as_ref()
                    .and_then(|f| f.note.as_deref())
                    .map_or(String::new(), |n| format!(" ({n})"))
            ),
            None => "–".to_string(),
        };
        let met = match row.met {
            Some(true) => "yes",
            Some(false) => "**no**",
            None => "–",
        };
        out.push(format!(
            "| {} · {} | {} | {} | {} | {} | {} | {} | {met} |",
            c.paper,
            c.machine,
            c.claim,
            c.measure,
            c.paper_says,
            cell(&row.theirs, &c.theirs),
            cell(&row.ours, &c.ours),
            claims::target_text(c)
        ));
    }
    out
}

/// The anchor a code host gives the heading `## {scenario} · {controller}`.
fn anchor(scenario: &str, controller: &str) -> String {
    format!("{scenario} · {controller}")
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The Markdown report.
pub fn index(
    title: &str,
    runs: &[RunReport],
    notes: &[String],
    claims: Option<&ClaimsFile>,
    sweeps: &[crate::sweep::SweepReport],
    design: &[crate::design::page::DesignReport],
) -> String {
    let mut md = format!("# {title}\n\n");
    for n in notes {
        md.push_str(n);
        md.push_str("\n\n");
    }
    if let Some(c) = claims {
        md.push_str("## The papers\n\n");
        md.push_str(&papers(c, runs).join("\n"));
        md.push_str("\n\n");
    }
    let comparison = table::comparison(runs);
    if !comparison.is_empty() {
        md.push_str("## Comparison of the controllers\n\n");
        md.push_str(&comparison.join("\n"));
        md.push_str("\n\n");
    }
    let disturbance = table::disturbance(runs);
    if !disturbance.is_empty() {
        md.push_str("## Disturbance rejection\n\n");
        md.push_str(&disturbance.join("\n"));
        md.push_str("\n\n");
    }
    let joints = table::joint_space(runs);
    if !joints.is_empty() {
        md.push_str("## Joint space and the pose by forward kinematics of the readings\n\n");
        md.push_str(&joints.join("\n"));
        md.push_str("\n\n");
    }
    let faults = table::faults(runs);
    if !faults.is_empty() {
        md.push_str("## Faults and the supervisor\n\n");
        md.push_str(&faults.join("\n"));
        md.push_str("\n\n");
    }
    let cueing = table::cueing(runs);
    if !cueing.is_empty() {
        md.push_str("## Motion cueing\n\nThe clairvoyant reference knows the vehicle's whole motion and is planned before the run (its step's maximum is that planning): not a law a simulator can run, but what the platform could do at best under the same limits, for a law that cannot move before the vehicle does.\n\n");
        md.push_str(&cueing.join("\n"));
        md.push_str("\n\n");
        let ratios = table::cueing_ratios(runs);
        if !ratios.is_empty() {
            md.push_str("The optimal washout, the model-predictive cueing and the clairvoyant reference against the classical washout (below 1: theirs is smaller):\n\n");
            md.push_str(&ratios.join("\n"));
            md.push_str("\n\n");
        }
    }
    let swept = crate::sweep::index_table(sweeps);
    if !swept.is_empty() {
        md.push_str("## Sweeps\n\n");
        md.push_str(&swept.join("\n"));
        md.push_str("\n\n");
    }
    md.push_str(&crate::design::page::markdown(design));
    md.push_str("## Every run\n\n");
    let (headers, rows) = table::key_table(runs);
    md.push_str(&format!("| {} |\n", headers.join(" | ")));
    md.push_str(&format!("|{}\n", " --- |".repeat(headers.len())));
    for row in &rows {
        md.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    for run in runs {
        let s = &run.summary;
        md.push_str(&format!(
            "\n## {} · {}\n\n{}\n\n",
            s.scenario, s.controller, s.description
        ));
        md.push_str("| figure | value | unit |\n| --- | --- | --- |\n");
        for [name, value, unit] in table::key_figures(run) {
            md.push_str(&format!("| {name} | {value} | {unit} |\n"));
        }
        md.push('\n');
        let parameters = table::parameter_table(run);
        if !parameters.is_empty() {
            md.push_str(&parameters.join("\n"));
            md.push_str("\n\n");
        }
        for (title, heads, rows) in table::run_records(run) {
            md.push_str(&format!(
                "{title}\n\n| {} |\n|{}\n",
                heads.join(" | "),
                " --- |".repeat(heads.len())
            ));
            for row in rows {
                md.push_str(&format!("| {} |\n", row.join(" | ")));
            }
            md.push('\n');
        }
        md.push_str(&format!(
            "Files: [`summary.json`]({0}/summary.json), [`{1}`]({0}/{1})\n\n",
            run.folder,
            crate::timeseries::FILE
        ));
        for p in &run.plots {
            md.push_str(&format!("![{}]({}/{})\n\n", p.title, run.folder, p.file));
        }
    }
    md
}
