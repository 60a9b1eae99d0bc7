//! `index.html`: one self-contained page — the table and every plot inline.

use std::path::Path;

use crate::{table, ReportError, RunReport};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The HTML report; reads the plots from `dir` to inline them.
pub fn index(
    _dir: &Path,
    title: &str,
    runs: &[RunReport],
    notes: &[String],
) -> Result<String, ReportError> {
    let mut h = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{0}</title>\n\
         <style>body{{font-family:sans-serif;margin:2em;max-width:1400px}}\
         table{{border-collapse:collapse;font-size:13px}}td,th{{border:1px solid #bbb;padding:3px 6px;text-align:right}}\
         td:first-child,td:nth-child(2),td:nth-child(4){{text-align:left}}th{{background:#eee}}\
         svg{{max-width:100%;height:auto;display:block;margin:1em 0}}</style></head><body>\n<h1>{0}</h1>\n",
        escape(title)
    );
    for n in notes {
        h.push_str(&format!("<p>{}</p>\n", escape(n)));
    }
    h.push_str("<table><tr>");
    for head in table::HEADERS {
        h.push_str(&format!("<th>{}</th>", escape(head)));
    }
    h.push_str("</tr>\n");
    for run in runs {
        h.push_str("<tr>");
        for (i, cell) in table::row(run).iter().enumerate() {
            if i == 0 {
                h.push_str(&format!(
                    "<td><a href=\"#{}\">{}</a></td>",
                    escape(&run.folder),
                    escape(cell)
                ));
            } else {
                h.push_str(&format!("<td>{}</td>", escape(cell)));
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    let comparison = table::comparison(runs);
    if !comparison.is_empty() {
        h.push_str("<h2>Comparison of the controllers</h2>\n");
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
    for run in runs {
        let s = &run.summary;
        h.push_str(&format!(
            "<h2 id=\"{}\">{} · {}</h2>\n<p>{}</p>\n",
            escape(&run.folder),
            escape(&s.scenario),
            escape(&s.controller),
            escape(&s.description)
        ));
        let extras = table::extras(run);
        if !extras.is_empty() {
            h.push_str("<pre>");
            h.push_str(&escape(&extras.join("\n")));
            h.push_str("</pre>\n");
        }
        for (file, title) in &run.plots {
            // linked, not inlined: the page stays small and loads each plot
            // from its run's folder
            h.push_str(&format!(
                "<img src=\"{}/{}\" alt=\"{}\" loading=\"lazy\">\n",
                escape(&run.folder),
                escape(file),
                escape(title)
            ));
        }
    }
    h.push_str("</body></html>\n");
    Ok(h)
}
