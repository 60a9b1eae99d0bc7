//! Names and numbers as a person reads them: a summary key's unit suffix
//! (`_m`, `_rad`, `_n_s_m`, …) split off into a unit, and a value shown in
//! the scaled unit that keeps it between 1 and 1000 (µm, mm, mrad, kN).

/// Key suffixes and the units they stand for, longest first.
const SUFFIXES: [(&str, &str); 18] = [
    ("_n_s_m", "N·s/m"),
    ("_kg_m2", "kg·m²"),
    ("_per_s2", "1/s²"),
    ("_m_s2", "m/s²"),
    ("_rad_s", "rad/s"),
    ("_per_s", "1/s"),
    ("_kg_m", "kg·m"),
    ("_m_s", "m/s"),
    ("_n_m", "N/m"),
    ("_deg", "°"),
    ("_hz", "Hz"),
    ("_db", "dB"),
    ("_kg", "kg"),
    ("_rad", "rad"),
    ("_n", "N"),
    ("_s", "s"),
    ("_m", "m"),
    ("_um", "µm"),
];

/// Words of key names written as a person writes them.
const WORDS: [(&str, &str); 6] = [
    ("rms", "RMS"),
    ("fk", "FK"),
    ("max", "max"),
    ("min", "min"),
    ("kd", "K_d"),
    ("per axis", "per axis"),
];

/// `rms_x_error_m` → ("RMS x error", "m").
pub fn split(key: &str) -> (String, String) {
    let (stem, unit) = SUFFIXES
        .iter()
        .find(|(s, _)| key.ends_with(s) && key.len() > s.len())
        .map_or((key, ""), |(s, u)| (&key[..key.len() - s.len()], *u));
    let words: Vec<String> = stem
        .split('_')
        .map(|w| {
            WORDS
                .iter()
                .find(|(k, _)| *k == w)
                .map_or(w.to_string(), |(_, v)| v.to_string())
        })
        .collect();
    (words.join(" "), unit.to_string())
}

/// Units that take a metric prefix.
const SCALABLE: [&str; 6] = ["m", "rad", "N", "m/s", "rad/s", "N/s"];

/// `value` in `unit`, shown with three significant digits in the prefixed
/// unit that keeps it between 1 and 1000 (for the units that take one).
pub fn show(value: f64, unit: &str) -> (String, String) {
    if !value.is_finite() {
        return ("–".to_string(), unit.to_string());
    }
    if unit.is_empty() && value.fract() == 0.0 && value.abs() < 1e9 {
        // a count
        return (format!("{value:.0}"), String::new());
    }
    if SCALABLE.contains(&unit) && value != 0.0 {
        let (factor, prefix) = prefix(value.abs());
        return (plain(value * factor), format!("{prefix}{unit}"));
    }
    (plain(value), unit.to_string())
}

/// The factor and prefix that bring `magnitude` into [1, 1000).
pub fn prefix(magnitude: f64) -> (f64, &'static str) {
    if magnitude < 1e-9 {
        (1e12, "p")
    } else if magnitude < 1e-6 {
        (1e9, "n")
    } else if magnitude < 1e-3 {
        (1e6, "µ")
    } else if magnitude < 1.0 {
        (1e3, "m")
    } else if magnitude < 1e3 {
        (1.0, "")
    } else if magnitude < 1e6 {
        (1e-3, "k")
    } else {
        (1e-6, "M")
    }
}

/// One unit for a column of `values` in `unit`: the prefix that brings the
/// column's median magnitude into [1, 1000) (µm, mrad, kN), so that a table
/// gives its unit once, in the header (an outlier far above reads as a
/// grouped whole number, `123 456`); returns the factor and the prefixed
/// unit.
pub fn column(values: impl IntoIterator<Item = f64>, unit: &str) -> (f64, String) {
    let mut magnitudes: Vec<f64> = values
        .into_iter()
        .filter(|x| x.is_finite() && *x != 0.0)
        .map(f64::abs)
        .collect();
    if magnitudes.is_empty() || !SCALABLE.contains(&unit) {
        return (1.0, unit.to_string());
    }
    magnitudes.sort_by(f64::total_cmp);
    let (factor, chosen) = prefix(magnitudes[magnitudes.len() / 2]);
    (factor, format!("{chosen}{unit}"))
}

/// `x` times `factor` with three significant digits ([`plain`]); a dash
/// where it is not finite, and `< 0.001` where it is too small to show in
/// the column's unit without an exponent (the run's own figures give it).
pub fn cell(x: f64, factor: f64) -> String {
    let v = x * factor;
    if !v.is_finite() {
        "–".to_string()
    } else if v != 0.0 && v.abs() < 1e-3 {
        "< 0.001".to_string()
    } else {
        plain(v)
    }
}

/// A time [s] as written by hand: at most three decimals, no trailing
/// zeros (`2.5`, `22.5`, `0`, `10`).
pub fn seconds(x: f64) -> String {
    let rounded = (x * 1e3).round() / 1e3;
    format!("{rounded}")
}

/// Three significant digits, without exponent between 1e-6 and 1e5
/// (`0.000925`, a share of ticks); above, a whole number in groups of three
/// (`123 456`) up to 1e12.
pub fn plain(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".to_string()
    } else if (1e-6..1e5).contains(&a) {
        let digits = (2 - a.log10().floor() as i32).clamp(0, 8) as usize;
        format!("{x:.digits$}")
    } else if (1e5..1e12).contains(&a) {
        let digits = format!("{:.0}", a);
        let mut grouped = String::new();
        for (k, c) in digits.chars().enumerate() {
            if k > 0 && (digits.len() - k) % 3 == 0 {
                grouped.push(' ');
            }
            grouped.push(c);
        }
        if x < 0.0 {
            format!("-{grouped}")
        } else {
            grouped
        }
    } else {
        format!("{x:.2e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_values_read_as_written() {
        assert_eq!(split("rms_x_error_m"), ("RMS x error".into(), "m".into()));
        assert_eq!(split("b1_effective_n_s_m").1, "N·s/m");
        assert_eq!(
            split("settling_time_s"),
            ("settling time".into(), "s".into())
        );
        assert_eq!(show(3.4e-5, "m"), ("34.0".into(), "µm".into()));
        assert_eq!(show(0.0123, "rad"), ("12.3".into(), "mrad".into()));
        assert_eq!(show(1884.96, "N"), ("1.88".into(), "kN".into()));
        assert_eq!(show(89.2554, "kg"), ("89.3".into(), "kg".into()));
        // a column's unit from its median: most cells between 1 and 1000
        let (factor, unit) = column([1.479e-3, 2.2e-4, 3.1e-3, 0.0], "m");
        assert_eq!(unit, "mm");
        assert_eq!(cell(1.479e-3, factor), "1.48");
        assert_eq!(cell(2.2e-4, factor), "0.220");
        assert_eq!(column([12.0, 30.0], "s"), (1.0, "s".into()));
        // an outlier far above the median reads as a grouped whole number
        let (factor, unit) = column([2e-6, 3e-6, 0.2], "m");
        assert_eq!(unit, "µm");
        assert_eq!(cell(0.2, factor), "200 000");
        assert_eq!(cell(6.57e-10, 1e6), "< 0.001");
        assert_eq!(seconds(2.5), "2.5");
        assert_eq!(plain(9.25e-4), "0.000925");
        assert_eq!(seconds(10.0), "10");
    }
}
