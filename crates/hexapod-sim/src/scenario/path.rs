//! A key path into a scenario's TOML — `plant.payload[0].com_m[2]` — and
//! setting a number there, so that a drawn plant is the scenario file with
//! a few values changed and is checked by the same reader as every file.

/// One step of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Step {
    Key(String),
    Index(usize),
}

/// The steps of `path`, or what is wrong with it.
pub(crate) fn parse(path: &str) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!("`{part}` is not a key (letters, digits and _)"));
        }
        steps.push(Step::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| format!("`{part}`: an unclosed ["))?;
            let index = rest[1..close]
                .parse::<usize>()
                .map_err(|_| format!("`{part}`: an index is a whole number ≥ 0"))?;
            steps.push(Step::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(format!("`{part}`: expected [ or . after ]"));
            }
        }
    }
    Ok(steps)
}

/// Set the number at `steps` in `root` to `value`. Tables on the way are
/// made when missing; an array element must already be there (the file
/// names the nominal one).
pub(crate) fn set(root: &mut toml::Table, steps: &[Step], value: f64) -> Result<(), String> {
    set_value(root, steps, toml::Value::Float(value))
}

/// Set the value at `steps` in `root` (a number replaces a number, any
/// other value what is there or nothing), making tables on the way.
pub(crate) fn set_value(
    root: &mut toml::Table,
    steps: &[Step],
    value: toml::Value,
) -> Result<(), String> {
    let Some((Step::Key(first), rest)) = steps.split_first() else {
        return Err("a path starts with a key".to_string());
    };
    set_key(root, first, first, rest, value)
}

/// Set `key` of `table` (reached by `at`), then follow `rest`.
fn set_key(
    table: &mut toml::Table,
    at: &str,
    key: &str,
    rest: &[Step],
    value: toml::Value,
) -> Result<(), String> {
    if rest.is_empty() {
        return match (table.get(key), &value) {
            (Some(old @ toml::Value::Table(_)), _)
            | (Some(old @ toml::Value::Boolean(_)), toml::Value::Float(_)) => {
                Err(format!("`{at}` is a {}, not a number", old.type_str()))
            }
            _ => {
                table.insert(key.to_string(), value);
                Ok(())
            }
        };
    }
    let slot = table
        .entry(key.to_string())
        .or_insert_with(|| match rest[0] {
            Step::Index(_) => toml::Value::Array(Vec::new()),
            Step::Key(_) => toml::Value::Table(toml::Table::new()),
        });
    set_in(slot, at, rest, value)
}

/// Follow `steps` from `slot` (reached by `at`); `steps` is not empty.
fn set_in(
    slot: &mut toml::Value,
    at: &str,
    steps: &[Step],
    value: toml::Value,
) -> Result<(), String> {
    let (step, rest) = steps.split_first().expect("set_key passes a step");
    match (step, slot) {
        (Step::Key(k), toml::Value::Table(t)) => set_key(t, &format!("{at}.{k}"), k, rest, value),
        (Step::Index(i), toml::Value::Array(a)) => {
            let len = a.len();
            let here = format!("{at}[{i}]");
            let next = a.get_mut(*i).ok_or_else(|| {
                format!(
                    "`{at}` has {len} element{}, no [{i}]: the scenario must give the nominal one",
                    if len == 1 { "" } else { "s" }
                )
            })?;
            match (rest.is_empty(), next) {
                (true, v @ (toml::Value::Float(_) | toml::Value::Integer(_))) => {
                    *v = value;
                    Ok(())
                }
                (true, other) => Err(format!("`{here}` is a {}, not a number", other.type_str())),
                (false, next) => set_in(next, &here, rest, value),
            }
        }
        (Step::Key(k), other) => Err(format!(
            "`{at}` is a {}, it has no key `{k}`",
            other.type_str()
        )),
        (Step::Index(i), other) => Err(format!(
            "`{at}` is a {}, it has no element [{i}]",
            other.type_str()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_and_set_numbers_in_place() {
        let mut t: toml::Table = toml::from_str(
            "[[plant.payload]]\nat_s = 0.0\ncom_m = [0.0, 0.0, 0.2]\n[plant.actuator]\nforce_limit = true\n",
        )
        .unwrap();
        set(&mut t, &parse("plant.payload[0].com_m[2]").unwrap(), 0.35).unwrap();
        set(&mut t, &parse("plant.payload[0].mass_kg").unwrap(), 60.0).unwrap();
        set(&mut t, &parse("plant.actuator.lag_s").unwrap(), 1e-3).unwrap();
        set(&mut t, &parse("plant.friction.scale").unwrap(), 1.2).unwrap();
        let p = &t["plant"]["payload"][0];
        assert_eq!(p["com_m"][2].as_float(), Some(0.35));
        assert_eq!(p["mass_kg"].as_float(), Some(60.0));
        assert_eq!(t["plant"]["actuator"]["lag_s"].as_float(), Some(1e-3));
        assert_eq!(t["plant"]["friction"]["scale"].as_float(), Some(1.2));
    }

    #[test]
    fn bad_paths_say_why() {
        assert!(parse("plant..x").unwrap_err().contains("not a key"));
        assert!(parse("plant.com_m[x]")
            .unwrap_err()
            .contains("whole number"));
        assert!(parse("plant.com_m[1").unwrap_err().contains("unclosed"));
        let mut t: toml::Table = toml::from_str("[plant.actuator]\nforce_limit = true\n").unwrap();
        let e = set(&mut t, &parse("plant.payload[0].mass_kg").unwrap(), 1.0).unwrap_err();
        assert!(e.contains("no [0]") && e.contains("nominal"), "{e}");
        let e = set(&mut t, &parse("plant.actuator.force_limit").unwrap(), 1.0).unwrap_err();
        assert!(e.contains("boolean, not a number"), "{e}");
        let e = set(&mut t, &parse("plant.actuator").unwrap(), 1.0).unwrap_err();
        assert!(e.contains("table, not a number"), "{e}");
    }
}
