//! The report's section on the shipped machines' workspaces: a table of
//! the figures and the pictures.

use super::figures::WorkspaceFigures;

/// One machine's workspace in the report.
#[derive(Debug, Clone)]
pub struct DesignReport {
    /// The figures at home.
    pub figures: WorkspaceFigures,
    /// Its folder, relative to the report.
    pub folder: String,
    /// The pictures in it: file and title.
    pub plots: Vec<(String, String)>,
}

/// The table's rows (Markdown), one per machine.
pub fn table(reports: &[DesignReport]) -> Vec<String> {
    if reports.is_empty() {
        return Vec::new();
    }
    let mut lines = vec![
        "| model | volume [m³] | x [m] | y [m] | z [m] | roll [°] | pitch [°] | yaw [°] | cube ± [m] | tilt cone [°] | inverse condition |".to_string(),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |".to_string(),
    ];
    for r in reports {
        let f = &r.figures;
        let m = |k: &str| {
            let [a, b] = f.travel[k];
            format!("{a:+.3} … {b:+.3}")
        };
        let d = |k: &str| {
            let [a, b] = f.travel[k];
            format!("{:+.1} … {:+.1}", a.to_degrees(), b.to_degrees())
        };
        lines.push(format!(
            "| {} | {:.4} | {} | {} | {} | {} | {} | {} | {:.4} | {:.1} | {:.3} |",
            f.model,
            f.volume_m3,
            m("x_m"),
            m("y_m"),
            m("z_m"),
            d("roll_rad"),
            d("pitch_rad"),
            d("yaw_rad"),
            f.largest_cube_half_side_m,
            f.largest_tilt_cone_rad.to_degrees(),
            f.inverse_condition
        ));
    }
    lines
}

/// The section of `index.md`: the table, then each machine's pictures.
pub fn markdown(reports: &[DesignReport]) -> String {
    if reports.is_empty() {
        return String::new();
    }
    let mut md = String::from("## Design analysis of the shipped machines\n\n");
    md.push_str(INTRO);
    md.push_str("\n\n");
    md.push_str(&table(reports).join("\n"));
    md.push_str("\n\n");
    for r in reports {
        md.push_str(&format!(
            "### {}\n\nFigures: [{1}/workspace.json]({1}/workspace.json)\n\n",
            r.figures.model, r.folder
        ));
        for (file, title) in &r.plots {
            md.push_str(&format!("![{title}]({}/{file})\n", r.folder));
        }
        md.push('\n');
    }
    md
}

/// What the section shows, in a sentence.
const INTRO: &str = "At each machine's home pose: the volume of the constant-orientation \
workspace (the piece that holds home), travel along and about each axis of {B} to the first \
limit, the largest cube of translations and cone of tilts that are feasible throughout, the \
Jacobian's scaled inverse condition (docs/design-analysis.md). The slices are coloured by the \
inverse condition and bordered by the limit that bounds them.";

/// The section of `index.html`.
pub fn html(reports: &[DesignReport], escape: impl Fn(&str) -> String) -> String {
    if reports.is_empty() {
        return String::new();
    }
    let mut h = String::from("<h2 id=\"design\">Design analysis of the shipped machines</h2>\n");
    h.push_str(&format!("<p>{}</p>\n", escape(INTRO)));
    h.push_str(&crate::table::html_table(&table(reports), &escape));
    for r in reports {
        h.push_str(&format!(
            "<details><summary>{} — slices and orientation workspace (<a href=\"{}/workspace.json\">workspace.json</a>)</summary>\n",
            escape(&r.figures.model),
            escape(&r.folder)
        ));
        h.push_str("<div class=\"gallery\">\n");
        for (file, title) in &r.plots {
            h.push_str(&format!(
                "<img src=\"{}/{}\" alt=\"{}\" loading=\"lazy\">\n",
                escape(&r.folder),
                escape(file),
                escape(title)
            ));
        }
        h.push_str("</div></details>\n");
    }
    h
}

/// Compute and draw the workspace of `model` at home into `dir`, `folder`
/// being `dir` relative to the report.
pub fn write(
    model: &hexapod_core::Model,
    dir: &std::path::Path,
    folder: &str,
) -> Result<DesignReport, crate::ReportError> {
    let home = *model.home();
    let figures = super::workspace_figures(
        model,
        &home,
        1e-4,
        None,
        &std::sync::atomic::AtomicBool::new(false),
    )
    .map_err(|e| crate::ReportError::Plot {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let plots = super::plots::write_workspace(model, &home, &figures, dir)?;
    let text = serde_json::to_string_pretty(&figures).expect("figures serialize");
    crate::write_file(&dir.join("workspace.json"), (text + "\n").as_bytes())?;
    Ok(DesignReport {
        figures,
        folder: folder.to_string(),
        plots,
    })
}
