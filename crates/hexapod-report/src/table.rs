//! The table of key figures, one row per run, shared by the Markdown and HTML pages.

use hexapod_sim::summary::{AfterDisturbance, CueingFigures};

use crate::RunReport;

/// The table of every run, one row each: its headers (each scaled
/// column's unit chosen for the whole column, `units::column`) and its
/// cells.
pub fn key_table(runs: &[RunReport]) -> (Vec<String>, Vec<Vec<String>>) {
    use crate::units::{cell, column};
    let per_step = |r: &RunReport| {
        let s = &r.summary;
        1e6 * s.timing.controller_s / (s.duration_s * s.control_hz).max(1.0)
    };
    type Get = fn(&RunReport) -> f64;
    let scaled: [(&str, &str, Get); 7] = [
        ("RMS position error", "m", |r| {
            r.summary.tracking.rms_position_error_m
        }),
        ("max position error", "m", |r| {
            r.summary.tracking.max_position_error_m
        }),
        ("RMS orientation error", "rad", |r| {
            r.summary.tracking.rms_orientation_error_rad
        }),
        ("max orientation error", "rad", |r| {
            r.summary.tracking.max_orientation_error_rad
        }),
        ("peak force", "N", |r| r.summary.peak_force_n),
        ("saturation", "s", |r| r.summary.saturation_time_s),
        ("chattering", "N/s", |r| r.summary.chattering_per_s),
    ];
    let units: Vec<(f64, String)> = scaled
        .iter()
        .map(|(_, unit, get)| column(runs.iter().map(get), unit))
        .collect();
    let mut headers = vec![
        "scenario".to_string(),
        "controller".to_string(),
        "simulated [s]".to_string(),
        "stopped".to_string(),
    ];
    for ((name, _, _), (_, unit)) in scaled.iter().zip(&units) {
        headers.push(format!("{name} [{unit}]"));
    }
    headers.push("controller [µs/step]".to_string());
    headers.push("wall time [s]".to_string());
    let rows = runs
        .iter()
        .map(|r| {
            let s = &r.summary;
            let mut cells = vec![
                s.scenario.clone(),
                s.controller.clone(),
                crate::units::plain(s.duration_s),
                s.stopped.clone().unwrap_or_else(|| "no".to_string()),
            ];
            for ((_, _, get), (factor, _)) in scaled.iter().zip(&units) {
                cells.push(cell(get(r), *factor));
            }
            cells.push(cell(per_step(r), 1.0));
            cells.push(cell(s.wall_time_s, 1.0));
            cells
        })
        .collect();
    (headers, rows)
}

/// A run's estimated parameters beside the truth and the paper's values, as
/// Markdown lines (none for a run that estimates nothing).
pub fn parameter_table(run: &RunReport) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(list) = &run.summary.parameters {
        out.push(
            "| parameter | true | estimate | error | paper (its truth → learned) | paper's error |"
                .to_string(),
        );
        out.push("| --- | --- | --- | --- | --- | --- |".to_string());
        for p in list {
            let e = p.estimate;
            let dash = || "–".to_string();
            // the paper's error against its own truth where its experiment
            // is not ours
            let paper_truth = p.paper_true.or(p.truth);
            let paper_err = match (p.paper, paper_truth) {
                (Some(v), Some(t)) => format!("{:+.1} %", 100.0 * (v - t) / t),
                _ => dash(),
            };
            let paper = match (p.paper, p.paper_true) {
                (Some(v), Some(t)) => format!("{t} → {v}"),
                (Some(v), None) => format!("{v}"),
                _ => dash(),
            };
            let (truth, error, paper, paper_err) = match p.truth {
                Some(t) => (
                    format!("{t:.4}"),
                    format!("{:+.3} %", 100.0 * (e - t) / t),
                    paper,
                    paper_err,
                ),
                None => (dash(), dash(), paper, paper_err),
            };
            out.push(format!(
                "| {} | {truth} | {e:.4} | {error} | {paper} | {paper_err} |",
                p.name,
            ));
        }
    }
    out
}

/// One Markdown table comparing the controllers of the scenarios that ask
/// for it (`comparison = true`) side by side (rows: controllers; per
/// scenario: RMS and maximum position error, peak force, chattering,
/// controller time per step), or nothing when there are no such runs.
pub fn comparison(runs: &[RunReport]) -> Vec<String> {
    let mut scenarios: Vec<&str> = Vec::new();
    let mut controllers: Vec<&str> = Vec::new();
    for r in runs.iter().filter(|r| r.summary.comparison) {
        if !scenarios.contains(&r.summary.scenario.as_str()) {
            scenarios.push(&r.summary.scenario);
        }
        if !controllers.contains(&r.summary.controller.as_str()) {
            controllers.push(&r.summary.controller);
        }
    }
    if scenarios.is_empty() {
        return Vec::new();
    }
    // one unit a column, over the runs compared
    let compared: Vec<&RunReport> = runs.iter().filter(|r| r.summary.comparison).collect();
    let unit = |get: fn(&RunReport) -> f64, unit: &str| {
        crate::units::column(compared.iter().map(|r| get(r)), unit)
    };
    let (rms_f, rms_u) = unit(|r| r.summary.tracking.rms_position_error_m, "m");
    let (max_f, max_u) = unit(|r| r.summary.tracking.max_position_error_m, "m");
    let (force_f, force_u) = unit(|r| r.summary.peak_force_n, "N");
    let (chat_f, chat_u) = unit(|r| r.summary.chattering_per_s, "N/s");
    let mut head = vec!["controller".to_string()];
    for s in &scenarios {
        for c in [
            format!("RMS error [{rms_u}]"),
            format!("max error [{max_u}]"),
            format!("peak force [{force_u}]"),
            format!("chattering [{chat_u}]"),
            "µs/step".to_string(),
        ] {
            head.push(format!("{s}: {c}"));
        }
    }
    let mut out = vec![
        format!("| {} |", head.join(" | ")),
        format!("|{}", " --- |".repeat(head.len())),
    ];
    for c in &controllers {
        let mut cells = vec![c.to_string()];
        for s in &scenarios {
            match runs
                .iter()
                .find(|r| r.summary.scenario == *s && r.summary.controller == *c)
            {
                Some(r) => {
                    let m = &r.summary;
                    let cell = crate::units::cell;
                    cells.push(cell(m.tracking.rms_position_error_m, rms_f));
                    cells.push(cell(m.tracking.max_position_error_m, max_f));
                    cells.push(cell(m.peak_force_n, force_f));
                    cells.push(cell(m.chattering_per_s, chat_f));
                    cells.push(cell(
                        1e6 * m.timing.controller_s / (m.duration_s * m.control_hz).max(1.0),
                        1.0,
                    ));
                }
                None => cells.extend(std::iter::repeat_n("–".to_string(), 5)),
            }
        }
        out.push(format!("| {} |", cells.join(" | ")));
    }
    out
}

/// A Markdown table of disturbance rejection: for every scenario with an
/// external wrench and several controllers, the RMS and maximum x error from
/// the wrench's start, and each run's ratio to the best of its scenario.
pub fn disturbance(runs: &[RunReport]) -> Vec<String> {
    let mut out = Vec::new();
    let x = |r: &RunReport, k: fn(&AfterDisturbance) -> Option<f64>| {
        r.summary.after_disturbance.as_ref().and_then(k)
    };
    let rms_x = |a: &AfterDisturbance| a.rms_x_error_m;
    let max_x = |a: &AfterDisturbance| a.max_x_error_m;
    let mut names: Vec<&str> = runs.iter().map(|r| r.summary.scenario.as_str()).collect();
    names.dedup();
    let (rms_f, rms_u) = crate::units::column(runs.iter().filter_map(|r| x(r, rms_x)), "m");
    let (max_f, max_u) = crate::units::column(runs.iter().filter_map(|r| x(r, max_x)), "m");
    for name in names {
        let group: Vec<&RunReport> = runs
            .iter()
            .filter(|r| r.summary.scenario == name && x(r, rms_x).is_some())
            .collect();
        if group.len() < 2 {
            continue;
        }
        if out.is_empty() {
            out.push(format!("| scenario | controller | RMS x error after [{rms_u}] | max x error after [{max_u}] | RMS ratio to best | max ratio to best |"));
            out.push("| --- | --- | --- | --- | --- | --- |".to_string());
        }
        let best_rms = group
            .iter()
            .filter_map(|r| x(r, rms_x))
            .fold(f64::INFINITY, f64::min);
        let best_max = group
            .iter()
            .filter_map(|r| x(r, max_x))
            .fold(f64::INFINITY, f64::min);
        for r in group {
            let (rms, max) = (
                x(r, rms_x).unwrap_or(f64::NAN),
                x(r, max_x).unwrap_or(f64::NAN),
            );
            out.push(format!(
                "| {name} | {} | {} | {} | {:.2} | {:.2} |",
                r.summary.controller,
                crate::units::cell(rms, rms_f),
                crate::units::cell(max, max_f),
                rms / best_rms,
                max / best_max
            ));
        }
    }
    out
}

/// A Markdown table of joint-space tracking and of the pose by forward
/// kinematics of the readings over each scenario's evaluation window, for
/// the runs whose sensors give the pose that way (as Kim, Kim & Ryu's do),
/// in µm; nothing when there are none.
pub fn joint_space(runs: &[RunReport]) -> Vec<String> {
    let um = |x: f64| crate::units::cell(x, 1e6);
    let mut out = Vec::new();
    for r in runs {
        let x = &r.summary;
        // a run with faults is judged in the faults' table: after a trip it
        // no longer follows the reference by design
        let (Some(j), Some(f), None) = (&x.joint_tracking, &x.fk_path, &x.faults) else {
            continue;
        };
        if out.is_empty() {
            out.push("| scenario | controller | window [s] | joint RMS [µm] | joint max [µm] | reversal peak [µm] | reversals | FK to desired, max [µm] | FK to desired, RMS [µm] | FK to true, max [µm] |".to_string());
            out.push("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |".to_string());
        }
        let w = &j.window_s;
        out.push(format!(
            "| {} | {} | {}–{} | {} | {} | {} | {} | {} | {} | {} |",
            r.summary.scenario,
            r.summary.controller,
            crate::units::seconds(w[0]),
            crate::units::seconds(w[1]),
            um(j.rms_m),
            um(j.max_m),
            um(j.reversal_peak_m),
            j.reversals,
            um(f.max_error_to_desired_m),
            um(f.rms_error_to_desired_m),
            um(f.max_error_to_true_m),
        ));
    }
    out
}

/// A Markdown table of the runs with injected faults or a supervisor: what
/// went wrong, whether and why the supervisor took the drives, how far the
/// platform went after that, when it was at rest, how close any joint came
/// to its stroke end, and how the run ended.
pub fn faults(runs: &[RunReport]) -> Vec<String> {
    let mut out = Vec::new();
    for r in runs {
        let Some(f) = &r.summary.faults else {
            continue;
        };
        if out.is_empty() {
            out.push("| scenario | controller | faults | supervisor | tripped at [s] | why | travel after trip [mm] | at rest after [s] | least margin to stroke end [mm] | ended |".to_string());
            out.push("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |".to_string());
        }
        let num = |x: Option<f64>, scale: f64, digits: usize| {
            x.map_or_else(|| "–".to_string(), |x| format!("{:.digits$}", x * scale))
        };
        let trip = f.trip.as_ref();
        let injected: Vec<&str> = f.injected.iter().map(String::as_str).collect();
        let tripped = f.tripped;
        let rest = match trip {
            Some(t) if t.at_rest_after_s.is_none() => "not at rest".to_string(),
            _ => num(trip.and_then(|t| t.at_rest_after_s), 1.0, 3),
        };
        let ended = r
            .summary
            .stopped
            .as_deref()
            .map_or_else(|| "ran to the end".to_string(), |s| format!("stopped: {s}"));
        out.push(format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.summary.scenario,
            r.summary.controller,
            if injected.is_empty() {
                "none".to_string()
            } else {
                injected.join("; ")
            },
            f.supervisor.unwrap_or("–"),
            match trip {
                Some(t) if tripped => num(Some(t.tripped_at_s), 1.0, 3),
                _ => "did not trip".to_string(),
            },
            trip.map_or("–", |t| t.reason.as_str()),
            num(trip.map(|t| t.travel_after_trip_m), 1e3, 1),
            rest,
            num(f.min_margin_to_range_m, 1e3, 1),
            ended.replace('|', "/"),
        ));
    }
    out
}

/// The motion-cueing runs, one row each: how the pilot's perception on the
/// platform compares with the vehicle's (`docs/motion-cueing.md`).
pub fn cueing(runs: &[RunReport]) -> Vec<String> {
    let mut out = Vec::new();
    for r in runs {
        let Some(c) = &r.summary.cueing else {
            continue;
        };
        if out.is_empty() {
            out.push("| scenario | law | perceived force RMS error [m/s²] | peak [m/s²] | rate RMS error [mrad/s] | correlation | delay [s] | false cue [s] | tilt rate max [°/s] | closest leg [mm] | law step p99 [ms] | max [ms] | fall-backs (to the washout) | limited steps |".to_string());
            out.push(
                "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
                    .to_string(),
            );
        }
        let num = |x: f64, scale: f64, digits: usize| format!("{:.digits$}", x * scale);
        let ms = |x: Option<f64>| x.map_or_else(|| "–".to_string(), |x| format!("{:.3}", x * 1e3));
        let fallbacks = format!("{} ({})", c.fallbacks, c.washout_steps);
        out.push(format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.summary.scenario,
            r.summary.controller,
            num(c.judgement.perceived_force_rms_error_m_s2, 1.0, 3),
            num(c.judgement.perceived_force_peak_error_m_s2, 1.0, 3),
            num(c.judgement.perceived_rate_rms_error_rad_s, 1e3, 1),
            num(c.judgement.correlation, 1.0, 3),
            num(c.judgement.delay_s, 1.0, 2),
            num(c.judgement.false_cue_time_s, 1.0, 2),
            num(c.tilt_rate_max_rad_s, 180.0 / std::f64::consts::PI, 2),
            num(c.leg_margin_min_m, 1e3, 0),
            ms(c.solve_time_p99_s),
            ms(c.solve_time_max_s),
            fallbacks,
            c.safety_limited_steps,
        ));
    }
    out
}

/// The optimal washout, the MPC and the clairvoyant reference against the
/// classical washout on each scenario that runs them (the runs whose
/// cueing law, `"cueing"`'s `law`, is each, whatever their labels): the
/// ratios of their perceived-force RMS and peak errors and of their
/// false-cue times, and the means over the scenarios.
pub fn cueing_ratios(runs: &[RunReport]) -> Vec<String> {
    const LAWS: [(&str, &str); 3] = [
        ("optimal washout", "optimal"),
        ("mpc", "MPC"),
        ("clairvoyant", "clairvoyant"),
    ];
    type Figure = fn(&CueingFigures) -> f64;
    const KEYS: [(Figure, &str); 3] = [
        (
            |c| c.judgement.perceived_force_rms_error_m_s2,
            "perceived force RMS error",
        ),
        (
            |c| c.judgement.perceived_force_peak_error_m_s2,
            "peak error",
        ),
        (|c| c.judgement.false_cue_time_s, "false-cue time"),
    ];
    fn law_of(r: &RunReport) -> Option<&str> {
        r.summary.cueing.as_ref().map(|c| c.law.as_str())
    }
    let figure = |scenario: &str, law: &str, key: Figure| {
        runs.iter()
            .find(|r| r.summary.scenario == scenario && law_of(r) == Some(law))
            .and_then(|r| r.summary.cueing.as_ref())
            .map(key)
    };
    let mut scenarios: Vec<&str> = Vec::new();
    for r in runs {
        if LAWS.iter().any(|(l, _)| law_of(r) == Some(*l))
            && !scenarios.contains(&r.summary.scenario.as_str())
        {
            scenarios.push(&r.summary.scenario);
        }
    }
    if scenarios.is_empty() {
        return Vec::new();
    }
    let columns: Vec<(&str, Figure)> = KEYS
        .iter()
        .flat_map(|(k, _)| LAWS.iter().map(move |(l, _)| (*l, *k)))
        .collect();
    let mut head = vec!["scenario".to_string()];
    for (_, name) in KEYS {
        for (_, short) in LAWS {
            head.push(format!("{name}, {short} / washout"));
        }
    }
    let mut out = vec![
        format!("| {} |", head.join(" | ")),
        format!("|{}", " --- |".repeat(head.len())),
    ];
    let mut sums = vec![0.0; columns.len()];
    let mut counts = vec![0usize; columns.len()];
    for s in &scenarios {
        let cells: Vec<String> = columns
            .iter()
            .enumerate()
            .map(
                |(i, (law, k))| match (figure(s, law, *k), figure(s, "classical washout", *k)) {
                    (Some(m), Some(w)) if w > 0.0 => {
                        sums[i] += m / w;
                        counts[i] += 1;
                        format!("{:.2}", m / w)
                    }
                    (Some(0.0), Some(_)) => "none, as the washout".to_string(),
                    (Some(m), Some(_)) => format!("{m:.2} s against 0"),
                    _ => "–".to_string(),
                },
            )
            .collect();
        out.push(format!("| {s} | {} |", cells.join(" | ")));
    }
    let mean: Vec<String> = (0..columns.len())
        .map(|i| {
            if counts[i] > 0 {
                format!("{:.2}", sums[i] / counts[i] as f64)
            } else {
                "–".to_string()
            }
        })
        .collect();
    out.push(format!("| mean | {} |", mean.join(" | ")));
    out
}

/// A Markdown table (lines of `| a | b |`) as an HTML table.
pub fn html_table(lines: &[String], escape: impl Fn(&str) -> String) -> String {
    let mut h = String::from("<table>");
    for (i, line) in lines.iter().enumerate() {
        if i == 1 {
            continue; // the |---| rule
        }
        let tag = if i == 0 { "th" } else { "td" };
        h.push_str("<tr>");
        for cell in line.trim().trim_matches('|').split('|') {
            h.push_str(&format!("<{tag}>{}</{tag}>", escape(cell.trim())));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    h
}

/// A run's key figures as rows a person reads: name, value, unit (scaled).
/// The standard ones first, then every number the scenario and the
/// controller added, under readable names; lists of records go to
/// [`run_records`], the parameters to their own table.
pub fn key_figures(run: &RunReport) -> Vec<[String; 3]> {
    use crate::units::{show, split};
    let s = &run.summary;
    let t = &s.tracking;
    let mut out: Vec<[String; 3]> = Vec::new();
    let mut push = |name: &str, value: f64, unit: &str| {
        let (v, u) = show(value, unit);
        out.push([name.to_string(), v, u]);
    };
    push("simulated", s.duration_s, "s");
    push("RMS position error", t.rms_position_error_m, "m");
    push("max position error", t.max_position_error_m, "m");
    push("RMS orientation error", t.rms_orientation_error_rad, "rad");
    push("max orientation error", t.max_orientation_error_rad, "rad");
    push("peak force", s.peak_force_n, "N");
    push("time saturated", s.saturation_time_s, "s");
    push("chattering", s.chattering_per_s, "N/s");
    push(
        "controller time per step",
        1e6 * s.timing.controller_s / (s.duration_s * s.control_hz).max(1.0),
        "µs",
    );
    push("wall time of the loop", s.wall_time_s, "s");
    if let Some(reason) = &s.stopped {
        out.push(["stopped".to_string(), reason.clone(), String::new()]);
    }
    for (key, value) in s
        .figure_groups()
        .iter()
        .filter(|(k, _)| k.as_str() != "parameters")
    {
        let (group, _) = split(key);
        let Some(obj) = value.as_object() else {
            continue;
        };
        for (field, v) in obj {
            let (name, unit) = split(field);
            let label = format!("{group} · {name}");
            match v {
                serde_json::Value::Number(n) => {
                    let (val, u) = show(n.as_f64().unwrap_or(f64::NAN), &unit);
                    out.push([label, val, u]);
                }
                serde_json::Value::Null => out.push([label, "none".to_string(), unit]),
                serde_json::Value::Bool(b) => out.push([label, b.to_string(), String::new()]),
                serde_json::Value::String(text) => out.push([label, text.clone(), String::new()]),
                serde_json::Value::Array(items) if items.iter().all(|x| x.is_number()) => {
                    let values: Vec<f64> = items.iter().filter_map(|x| x.as_f64()).collect();
                    let big = values.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                    let (factor, prefix) =
                        if ["m", "rad", "N"].contains(&unit.as_str()) && big > 0.0 {
                            crate::units::prefix(big)
                        } else {
                            (1.0, "")
                        };
                    let shown: Vec<String> = values
                        .iter()
                        .map(|x| crate::units::plain(x * factor))
                        .collect();
                    out.push([label, shown.join(", "), format!("{prefix}{unit}")]);
                }
                _ => {}
            }
        }
    }
    out
}

/// The lists of records a run's figures hold (a learning controller's
/// phases, say): title, column names, rows.
pub fn run_records(run: &RunReport) -> Vec<(String, Vec<String>, Vec<Vec<String>>)> {
    let mut out = Vec::new();
    for (key, value) in run.summary.figure_groups().iter() {
        let Some(obj) = value.as_object() else {
            continue;
        };
        for (field, v) in obj {
            let Some(list) = v.as_array() else { continue };
            if list.is_empty() || !list.iter().all(|e| e.is_object()) {
                continue;
            }
            let mut keys: Vec<String> = Vec::new();
            for e in list {
                for k in e.as_object().into_iter().flat_map(|o| o.keys()) {
                    if !keys.contains(k) {
                        keys.push(k.clone());
                    }
                }
            }
            // each numeric column in the prefixed unit its largest value needs
            let factors: Vec<(f64, String)> = keys
                .iter()
                .map(|k| {
                    let (_, unit) = crate::units::split(k);
                    let big = list
                        .iter()
                        .filter_map(|e| e[k].as_f64())
                        .fold(0.0_f64, |m, x| m.max(x.abs()));
                    if ["m", "rad", "N"].contains(&unit.as_str()) && big > 0.0 {
                        let (f, p) = crate::units::prefix(big);
                        (f, format!("{p}{unit}"))
                    } else {
                        (1.0, unit)
                    }
                })
                .collect();
            let heads: Vec<String> = keys
                .iter()
                .zip(&factors)
                .map(|(k, (_, unit))| {
                    let (name, _) = crate::units::split(k);
                    if unit.is_empty() {
                        name
                    } else {
                        format!("{name} [{unit}]")
                    }
                })
                .collect();
            let rows = list
                .iter()
                .map(|e| {
                    keys.iter()
                        .zip(&factors)
                        .map(|(k, (factor, _))| match &e[k] {
                            serde_json::Value::Number(n) => {
                                crate::units::plain(n.as_f64().unwrap_or(f64::NAN) * factor)
                            }
                            serde_json::Value::String(s) => s.clone(),
                            serde_json::Value::Null => "–".to_string(),
                            serde_json::Value::Array(a) => a
                                .iter()
                                .map(|x| x.as_str().map_or_else(|| x.to_string(), str::to_string))
                                .collect::<Vec<_>>()
                                .join(", "),
                            other => other.to_string(),
                        })
                        .collect()
                })
                .collect();
            let (g, _) = crate::units::split(key);
            let (f, _) = crate::units::split(field);
            out.push((format!("{g} · {f}"), heads, rows));
        }
    }
    out
}
