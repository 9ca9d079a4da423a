//! Every key of every evsim file, once: its unit, whether it is required or what its default is,
//! its valid and typical range and its meaning. `evsim keys` prints it, `docs/keys.md` is
//! generated from it (a test fails when that file is stale), `evsim new` writes templates from
//! it, the plausibility warnings take their typical ranges from it, and a missing key is
//! reported with every other missing one. Tests hold it to the readers: every key a file
//! accepts is here and nothing else, and each documented default is the value a run takes.

mod kind;
pub(crate) mod schema;

pub use kind::{find, markdown, reads, template, text, typical, Kind};

/// Whether a key must be given, and what its absence means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// It must be given.
    Required,
    /// Its default, as a TOML value (`0.9`, `"permanent_magnet"`, `[]`).
    Default(&'static str),
    /// It may be left out; what that means (no default value).
    Optional(&'static str),
    /// One of a group of keys, or forms, must be given; what the group is.
    Alternative(&'static str),
}

/// How a key appears in the template `evsim new` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Example {
    /// Set to this value (the template runs as written).
    Set(&'static str),
    /// Shown commented out with this value (another form, or an optional key).
    Commented(&'static str),
    /// Left out of the template (one of many keys of one kind, listed by `evsim keys`).
    Omitted,
}

/// One key of a file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// The dotted path (`body.mass_kg`; `motor.unit[].machine` in an array of tables).
    pub path: &'static str,
    /// The unit, as the key's name carries it (`kg`, `N/(m/s)²`), or "" for none.
    pub unit: &'static str,
    /// Required, or its default.
    pub need: Need,
    /// The values the reader accepts.
    pub valid: &'static str,
    /// The range a road vehicle's value lies in; outside it evsim warns (`--strict`: refuses).
    pub typical: Option<(f64, f64)>,
    /// What it is.
    pub meaning: &'static str,
    /// How the template shows it.
    pub example: Example,
}

/// A kind of file's keys as its reader takes them: what [`or_missing`] checks a file against.
#[derive(Clone, Copy)]
pub(crate) struct Reader {
    /// The kind's name, as `evsim keys` takes it (`vehicle`).
    pub kind: &'static str,
    /// Its keys, in file order.
    pub keys: &'static [Key],
    /// Whether a file (its table) reads a key: a vehicle reads only its own powertrain's
    /// sections. Every key for the other kinds.
    pub reads: fn(&Key, &toml::Table) -> bool,
}

impl Reader {
    /// The key at `path`.
    pub(crate) fn find(self, path: &str) -> Option<&'static Key> {
        self.keys.iter().find(|k| k.path == path)
    }

    /// The typical range of the key at `path`, where it has one.
    pub(crate) fn typical(self, path: &str) -> Option<(f64, f64)> {
        self.find(path).and_then(|k| k.typical)
    }

    /// A kind whose files read every key of the list.
    pub(crate) const fn every_key(kind: &'static str, keys: &'static [Key]) -> Self {
        Reader {
            kind,
            keys,
            reads: |_, _| true,
        }
    }
}

/// The section of a path (`body` of `body.mass_kg`, `motor.unit[]` of `motor.unit[].machine`,
/// "" for a top-level key) and the key's own name.
fn split(path: &str) -> (&str, &str) {
    path.rsplit_once('.').unwrap_or(("", path))
}

/// What `table` leaves out that a file `reader` reads must have, in file order: each
/// [`Need::Required`] key (of a nested section or an array of tables, only where the section is
/// there), and each top-level section that holds only alternatives (named `[road_load]`).
pub(crate) fn missing(reader: Reader, table: &toml::Table) -> Vec<String> {
    let mut out = Vec::new();
    let mut sections_seen: Vec<&str> = Vec::new();
    for key in reader.keys {
        let (section, name) = split(key.path);
        if !(reader.reads)(key, table) {
            continue;
        }
        if let Some(array) = section.strip_suffix("[]") {
            if key.need != Need::Required {
                continue;
            }
            if let Some(toml::Value::Array(entries)) = get(table, array) {
                for (i, e) in entries.iter().enumerate() {
                    if e.as_table().is_some_and(|t| !t.contains_key(name)) {
                        out.push(format!("{array}[{i}].{name}"));
                    }
                }
            }
            continue;
        }
        let holder = if section.is_empty() {
            Some(table)
        } else {
            get(table, section).and_then(toml::Value::as_table)
        };
        let nested = section.contains('.');
        match key.need {
            Need::Required if holder.is_none() && nested => {}
            Need::Required if !holder.is_some_and(|t| t.contains_key(name)) => {
                out.push(key.path.to_string())
            }
            Need::Alternative(_) if holder.is_none() && !nested && !section.is_empty() => {
                let only_alternatives = reader
                    .keys
                    .iter()
                    .filter(|k| split(k.path).0 == section)
                    .all(|k| !matches!(k.need, Need::Required));
                if only_alternatives && !sections_seen.contains(&section) {
                    out.push(format!("[{section}]"));
                    sections_seen.push(section);
                }
            }
            _ => {}
        }
    }
    out
}

/// `error` (a file that does not fit its schema), or, where that is a missing key, the error
/// that lists every key `table` leaves out; or, where the table also holds a key its section
/// does not take, that key (a misspelt key is the likelier cause of a missing one), with the
/// keys the section takes.
pub(crate) fn or_missing(
    reader: Reader,
    origin: &str,
    table: &toml::Table,
    error: crate::Error,
) -> crate::Error {
    let is_missing =
        matches!(&error, crate::Error::Toml { message, .. } if message.contains("missing field"));
    if !is_missing {
        return error;
    }
    // A misspelt key is the likelier cause of a missing one: name it first, with the keys its
    // section takes.
    if let Some((section, name)) = unknown(reader.keys, table).into_iter().next() {
        let expected: Vec<String> = reader
            .keys
            .iter()
            .filter(|k| split(k.path).0 == section)
            .map(|k| format!("`{}`", split(k.path).1))
            .collect();
        let place = if section.is_empty() {
            String::new()
        } else {
            format!(" in `{section}`")
        };
        return crate::Error::Toml {
            origin: origin.to_string(),
            message: format!(
                "unknown field `{name}`{place}, expected one of {}",
                expected.join(", ")
            ),
        };
    }
    let keys = missing(reader, table);
    if keys.is_empty() {
        return error;
    }
    crate::Error::Missing {
        origin: origin.to_string(),
        kind: reader.kind,
        keys,
    }
}

/// [`or_missing`] for a file's text (the error as it is where the text does not parse).
pub(crate) fn text_or_missing(
    reader: Reader,
    origin: &str,
    text: &str,
    error: crate::Error,
) -> crate::Error {
    match text.parse::<toml::Table>() {
        Ok(t) => or_missing(reader, origin, &t, error),
        Err(_) => error,
    }
}

/// The keys of `table` that a file of these `keys` does not take, as (section, name).
fn unknown(keys: &[Key], table: &toml::Table) -> Vec<(String, String)> {
    fn walk(keys: &[Key], prefix: &str, t: &toml::Table, out: &mut Vec<(String, String)>) {
        for (name, value) in t {
            let path = if prefix.is_empty() {
                name.clone()
            } else {
                format!("{prefix}.{name}")
            };
            let is_section = |p: &str| keys.iter().any(|k| k.path.starts_with(&format!("{p}.")));
            match value {
                toml::Value::Table(inner) if is_section(&path) => walk(keys, &path, inner, out),
                toml::Value::Array(items) if is_section(&format!("{path}[]")) => {
                    for item in items.iter().filter_map(toml::Value::as_table) {
                        walk(keys, &format!("{path}[]"), item, out);
                    }
                }
                _ if keys.iter().any(|k| k.path == path) => {}
                _ => out.push((prefix.to_string(), name.clone())),
            }
        }
    }
    let mut out = Vec::new();
    walk(keys, "", table, &mut out);
    out
}

fn get<'a>(table: &'a toml::Table, dotted: &str) -> Option<&'a toml::Value> {
    let mut parts = dotted.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}
