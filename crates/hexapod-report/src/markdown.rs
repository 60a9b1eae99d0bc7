//! `index.md`: the table of key figures and links to every plot.

use crate::{table, RunReport};

/// The Markdown report.
pub fn index(title: &str, runs: &[RunReport], notes: &[String]) -> String {
    let mut md = format!("# {title}\n\n");
    for n in notes {
        md.push_str(n);
        md.push_str("\n\n");
    }
    md.push_str(&format!("| {} |\n", table::HEADERS.join(" | ")));
    md.push_str(&format!("|{}\n", " --- |".repeat(table::HEADERS.len())));
    for run in runs {
        md.push_str(&format!("| {} |\n", table::row(run).join(" | ")));
    }
    let comparison = table::comparison(runs);
    if !comparison.is_empty() {
        md.push_str("\n## Comparison of the controllers\n\n");
        md.push_str(&comparison.join("\n"));
        md.push('\n');
    }
    let disturbance = table::disturbance(runs);
    if !disturbance.is_empty() {
        md.push_str("\n## Disturbance rejection\n\n");
        md.push_str(&disturbance.join("\n"));
        md.push('\n');
    }
    let joints = table::joint_space(runs);
    if !joints.is_empty() {
        md.push_str("\n## Joint space and the pose by forward kinematics of the readings\n\n");
        md.push_str(&joints.join("\n"));
        md.push('\n');
    }
    for run in runs {
        let s = &run.summary;
        md.push_str(&format!(
            "\n## {} · {}\n\n{}\n\n",
            s.scenario, s.controller, s.description
        ));
        let extras = table::extras(run);
        if !extras.is_empty() {
            md.push_str(&extras.join("\n"));
            md.push_str("\n\n");
        }
        md.push_str(&format!(
            "Files: [`summary.json`]({0}/summary.json), [`{1}`]({0}/{1})\n\n",
            run.folder,
            crate::timeseries::FILE
        ));
        for (file, title) in &run.plots {
            md.push_str(&format!("![{title}]({}/{file})\n\n", run.folder));
        }
    }
    md
}
