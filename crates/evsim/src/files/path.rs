//! Dotted key paths in a TOML table (`battery.capacity_ah`): read, set, and `--set
//! key.path=value` overrides, for every file kind.

use crate::error::{Error, Result};

/// Sets `a.b.c = value` in a TOML table; the value is read as TOML (`1.5`, `true`, `"text"`,
/// `[1, 2]`), and anything that is not valid TOML is taken as a string.
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<()> {
    let bad = |message: &str| Error::Override {
        assignment: assignment.to_string(),
        message: message.to_string(),
    };
    let (path, raw) = assignment
        .split_once('=')
        .ok_or_else(|| bad("expected key.path=value"))?;
    let path = path.trim();
    let raw = raw.trim();
    if path.is_empty() || path.split('.').any(|k| k.trim().is_empty()) {
        return Err(bad("the key path is empty or has an empty part"));
    }
    if raw.is_empty() {
        return Err(bad("the value is empty"));
    }
    let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"));
    // A number written with thousands separators (`2,000`) would be taken as text and refused
    // with "expected f64": say what it is instead.
    if let Some(meant) = value.is_none().then(|| comma_number(raw)).flatten() {
        return Err(bad(&format!(
            "`{raw}` is not a number as TOML writes one: no thousands separators, a point for \
             the decimals (`{meant}`)"
        )));
    }
    let value = value.unwrap_or_else(|| toml::Value::String(raw.to_string()));
    set_value(table, path, value).map_err(|message| bad(&message))
}

/// Every value of `table` that is not a section, with its dotted path, depth first in the
/// table's order (an array of tables is a value here: a dotted path cannot reach inside it).
pub fn leaves(table: &toml::Table) -> Vec<(String, &toml::Value)> {
    fn walk<'t>(table: &'t toml::Table, prefix: &str, out: &mut Vec<(String, &'t toml::Value)>) {
        for (name, value) in table {
            let path = if prefix.is_empty() {
                name.clone()
            } else {
                format!("{prefix}.{name}")
            };
            match value {
                toml::Value::Table(t) => walk(t, &path, out),
                v => out.push((path, v)),
            }
        }
    }
    let mut out = Vec::new();
    walk(table, "", &mut out);
    out
}

/// A file's text with `overrides` set: the text itself when there are none, else its keys
/// with the overrides applied under a comment naming them (the file's comments are not kept),
/// which reads back to the same file.
pub fn text_with_overrides(origin: &str, text: &str, overrides: &[String]) -> Result<String> {
    if overrides.is_empty() {
        return Ok(text.to_string());
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut table: toml::Table = toml::from_str(text).map_err(|e| Error::toml(origin, &e))?;
    for a in overrides {
        apply_override(&mut table, a)?;
    }
    let body =
        toml::to_string(&table).map_err(|e| Error::invalid(origin, "name", e.to_string()))?;
    Ok(format!("# {origin} with {}\n{body}", overrides.join(", ")))
}

/// The number a value written with commas means, if it is one: thousands separators
/// (`2,000` → `2000`, each group after the first of three digits) or a decimal comma (`1,5` →
/// `1.5`).
fn comma_number(raw: &str) -> Option<String> {
    let groups: Vec<&str> = raw.split(',').collect();
    let digits = |g: &str| !g.is_empty() && g.bytes().all(|b| b.is_ascii_digit());
    let head = groups[0].strip_prefix(['-', '+']).unwrap_or(groups[0]);
    if groups.len() < 2 || !digits(head) {
        return None;
    }
    let tail = &groups[1..];
    let (last, middle) = tail.split_last()?;
    let (last_int, decimals) = last.split_once('.').unwrap_or((last, ""));
    let thousands = head.len() <= 3
        && middle.iter().all(|g| g.len() == 3 && digits(g))
        && last_int.len() == 3
        && digits(last_int)
        && (decimals.is_empty() || digits(decimals));
    if thousands {
        return Some(raw.replace(',', ""));
    }
    (groups.len() == 2 && digits(last)).then(|| raw.replace(',', "."))
}

/// The value at a dotted `path` in `table` (`None` where a part is missing or not a section).
pub fn get_value<'t>(table: &'t toml::Table, path: &str) -> Option<&'t toml::Value> {
    let mut parts = path.split('.').map(str::trim).peekable();
    let mut current = table;
    while let Some(part) = parts.next() {
        let value = current.get(part)?;
        if parts.peek().is_none() {
            return Some(value);
        }
        current = value.as_table()?;
    }
    None
}

/// Sets the value at a dotted key path, creating sections as needed; the error names the part
/// of the path that is a value, not a section.
pub fn set_value(
    table: &mut toml::Table,
    path: &str,
    value: toml::Value,
) -> std::result::Result<(), String> {
    let keys: Vec<&str> = path.split('.').map(str::trim).collect();
    let mut current = table;
    for (i, key) in keys.iter().enumerate() {
        if i + 1 == keys.len() {
            current.insert((*key).to_string(), value);
            return Ok(());
        }
        let entry = current
            .entry((*key).to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        current = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{}` is a value, not a section", keys[..=i].join(".")))?;
    }
    Err("the key path is empty".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn override_sets_nested_values_as_toml() {
        let mut t: toml::Table = toml::from_str("[motor]\na = 1.0\n").unwrap();
        apply_override(&mut t, "motor.a=2.5").unwrap();
        apply_override(&mut t, "motor.name=dc").unwrap();
        apply_override(&mut t, "x.y.z = [1, 2]").unwrap();
        assert_eq!(t["motor"]["a"].as_float(), Some(2.5));
        assert_eq!(t["motor"]["name"].as_str(), Some("dc"));
        assert_eq!(t["x"]["y"]["z"].as_array().map(Vec::len), Some(2));
        let e = apply_override(&mut t, "motor.a.b=1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`motor.a` is a value"), "{e}");
        assert!(apply_override(&mut t, "novalue").is_err());
        assert!(apply_override(&mut t, "motor..a=1").is_err());
    }

    #[test]
    fn a_text_with_overrides_reads_back_to_the_overridden_values() {
        let text = "# a comment\nname = \"car\"\n[body]\nmass_kg = 1500.0\n";
        assert_eq!(text_with_overrides("car.toml", text, &[]).unwrap(), text);
        let set = [
            "body.mass_kg=1900".to_string(),
            "body.extra=\"x y\"".to_string(),
        ];
        let out = text_with_overrides("car.toml", text, &set).unwrap();
        assert!(out.starts_with("# car.toml with body.mass_kg=1900, body.extra=\"x y\"\n"));
        let back: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(
            get_value(&back, "body.mass_kg"),
            Some(&toml::Value::Integer(1900))
        );
        assert_eq!(
            get_value(&back, "name").and_then(|v| v.as_str()),
            Some("car")
        );
        let e = text_with_overrides("car.toml", "[body\n", &set).unwrap_err();
        assert!(e.to_string().contains("car.toml"), "{e}");
    }

    #[test]
    fn a_number_with_thousands_separators_is_refused_with_the_number_meant() {
        let mut t = toml::Table::new();
        let e = apply_override(&mut t, "body.mass_kg=2,000")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`2,000`") && e.contains("(`2000`)"), "{e}");
        let e = apply_override(&mut t, "body.mass_kg=1,234,567.5")
            .unwrap_err()
            .to_string();
        assert!(e.contains("(`1234567.5`)"), "{e}");
        let e = apply_override(&mut t, "battery.soc_initial=0,95")
            .unwrap_err()
            .to_string();
        assert!(e.contains("(`0.95`)"), "{e}");
        // A list stays a list, and text with commas stays text.
        apply_override(&mut t, "a.b=[1, 2]").unwrap();
        apply_override(&mut t, "a.c=x,y").unwrap();
        assert_eq!(get_value(&t, "a.c").and_then(|v| v.as_str()), Some("x,y"));
    }
}
