//! Every key of every evsim file, once: its unit, whether it is required or what its default is,
//! its valid and typical range and its meaning. `evsim keys` prints it, `docs/keys.md` is
//! generated from it (a test fails when that file is stale), `evsim new` writes templates from
//! it, the plausibility warnings take their typical ranges from it, and a missing key is
//! reported with every other missing one. Tests hold it to the readers: every key a file
//! accepts is here and nothing else, and each documented default is the value a run takes.

mod files;
mod sizing;
mod vehicle;

use std::fmt::Write as _;

/// The kinds of file evsim reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// A vehicle file (`--vehicle`).
    Vehicle,
    /// A paper-model scenario (`evsim run FILE` with `[motor]`, `[battery]`, `[controller]`).
    Scenario,
    /// A drive scenario (a vehicle file and a cycle, `evsim run FILE`).
    Drive,
    /// A sweep file (`evsim sweep FILE`).
    Sweep,
    /// A sizing file (`evsim size FILE`).
    Sizing,
}

impl Kind {
    /// Every kind, in the order `evsim keys` lists them.
    pub const ALL: [Kind; 5] = [
        Kind::Vehicle,
        Kind::Scenario,
        Kind::Drive,
        Kind::Sweep,
        Kind::Sizing,
    ];

    /// The name on the command line (`evsim keys vehicle`).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Vehicle => "vehicle",
            Kind::Scenario => "scenario",
            Kind::Drive => "drive",
            Kind::Sweep => "sweep",
            Kind::Sizing => "sizing",
        }
    }

    /// The kind of this name.
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// What such a file is, in a line.
    pub fn title(self) -> &'static str {
        match self {
            Kind::Vehicle => "Vehicle file (`evsim run --vehicle FILE`, the base of a sweep)",
            Kind::Scenario => "Paper scenario (`evsim run FILE`: the paper's DC drive on a speed and torque cycle)",
            Kind::Drive => "Drive scenario (`evsim run FILE`: a vehicle file on a cycle, with the run's settings)",
            Kind::Sweep => "Sweep file (`evsim sweep FILE`)",
            Kind::Sizing => "Sizing file (`evsim size FILE`)",
        }
    }

    /// Its keys, in file order.
    pub fn keys(self) -> &'static [Key] {
        match self {
            Kind::Vehicle => vehicle::KEYS,
            Kind::Scenario => files::SCENARIO,
            Kind::Drive => files::DRIVE,
            Kind::Sweep => files::SWEEP,
            Kind::Sizing => sizing::SIZING,
        }
    }
}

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

/// A key, its fields in order (for the lists' tables).
pub(super) const fn key(
    path: &'static str,
    unit: &'static str,
    need: Need,
    valid: &'static str,
    typical: Option<(f64, f64)>,
    meaning: &'static str,
    example: Example,
) -> Key {
    Key {
        path,
        unit,
        need,
        valid,
        typical,
        meaning,
        example,
    }
}

/// The key at `path` in a file of `kind`.
pub fn find(kind: Kind, path: &str) -> Option<&'static Key> {
    kind.keys().iter().find(|k| k.path == path)
}

/// The typical range of a key, if it has one.
pub fn typical(kind: Kind, path: &str) -> Option<(f64, f64)> {
    find(kind, path).and_then(|k| k.typical)
}

/// The section of a path (`body` of `body.mass_kg`, `motor.unit[]` of `motor.unit[].machine`,
/// "" for a top-level key) and the key's own name.
fn split(path: &str) -> (&str, &str) {
    path.rsplit_once('.').unwrap_or(("", path))
}

/// What `table` leaves out that a file of `kind` must have, in file order: each
/// [`Need::Required`] key (of a nested section or an array of tables, only where the section is
/// there), and each top-level section that holds only alternatives (named `[road_load]`).
pub fn missing(kind: Kind, table: &toml::Table) -> Vec<String> {
    let mut out = Vec::new();
    let mut sections_seen: Vec<&str> = Vec::new();
    // A vehicle file's sections of another powertrain than its own are not asked for.
    let powertrain = match table.get("powertrain") {
        Some(toml::Value::String(p)) => p.as_str(),
        _ => "electric",
    };
    for key in kind.keys() {
        let (section, name) = split(key.path);
        if kind == Kind::Vehicle && !vehicle::of_powertrain(key.path, powertrain) {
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
                let only_alternatives = kind
                    .keys()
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
    kind: Kind,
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
    if let Some((section, name)) = unknown(kind, table).into_iter().next() {
        let expected: Vec<String> = kind
            .keys()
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
    let keys = missing(kind, table);
    if keys.is_empty() {
        return error;
    }
    crate::Error::Missing {
        origin: origin.to_string(),
        kind: kind.name(),
        keys,
    }
}

/// [`or_missing`] for a file's text (the error as it is where the text does not parse).
pub(crate) fn text_or_missing(
    kind: Kind,
    origin: &str,
    text: &str,
    error: crate::Error,
) -> crate::Error {
    match text.parse::<toml::Table>() {
        Ok(t) => or_missing(kind, origin, &t, error),
        Err(_) => error,
    }
}

/// The keys of `table` that a file of `kind` does not take, as (section, name).
fn unknown(kind: Kind, table: &toml::Table) -> Vec<(String, String)> {
    fn walk(kind: Kind, prefix: &str, t: &toml::Table, out: &mut Vec<(String, String)>) {
        for (name, value) in t {
            let path = if prefix.is_empty() {
                name.clone()
            } else {
                format!("{prefix}.{name}")
            };
            let is_section = |p: &str| {
                kind.keys()
                    .iter()
                    .any(|k| k.path.starts_with(&format!("{p}.")))
            };
            match value {
                toml::Value::Table(inner) if is_section(&path) => walk(kind, &path, inner, out),
                toml::Value::Array(items) if is_section(&format!("{path}[]")) => {
                    for item in items.iter().filter_map(toml::Value::as_table) {
                        walk(kind, &format!("{path}[]"), item, out);
                    }
                }
                _ if find(kind, &path).is_some() => {}
                _ => out.push((prefix.to_string(), name.clone())),
            }
        }
    }
    let mut out = Vec::new();
    walk(kind, "", table, &mut out);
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

fn need_text(need: Need) -> String {
    match need {
        Need::Required => "required".into(),
        Need::Default(v) => format!("default {v}"),
        Need::Optional(what) => format!("optional: {what}"),
        Need::Alternative(what) => format!("one of: {what}"),
    }
}

fn typical_text(t: Option<(f64, f64)>, unit: &str) -> String {
    match t {
        Some((lo, hi)) if unit.is_empty() => format!("{lo} to {hi}"),
        Some((lo, hi)) => format!("{lo} to {hi} {unit}"),
        None => String::new(),
    }
}

/// The keys of `kind` as the terminal table `evsim keys KIND` prints.
pub fn text(kind: Kind) -> String {
    let mut out = format!("{}\n", kind.title());
    let width = kind.keys().iter().map(|k| k.path.len()).max().unwrap_or(0);
    let mut section = None;
    for k in kind.keys() {
        let (s, _) = split(k.path);
        if section != Some(s) {
            let _ = writeln!(out, "\n  [{}]", if s.is_empty() { "top level" } else { s });
            section = Some(s);
        }
        let unit = if k.unit.is_empty() { "-" } else { k.unit };
        let _ = writeln!(out, "  {:width$}  {unit:8}  {}", k.path, need_text(k.need));
        let mut detail = format!("valid: {}", k.valid);
        if k.typical.is_some() {
            let _ = write!(detail, "; typical: {}", typical_text(k.typical, k.unit));
        }
        let _ = writeln!(out, "  {:width$}  {}", "", k.meaning);
        let _ = writeln!(out, "  {:width$}  {detail}", "");
    }
    out
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// Every kind's keys as Markdown (`docs/keys.md`).
pub fn markdown() -> String {
    let mut out = String::from(
        "# Keys\n\n\
         Every key of every evsim file: its unit, whether it is required (or its default), the \
         values evsim accepts, the range a road vehicle's value lies in (outside it evsim warns; \
         `--strict` makes that an error), and what it is. Generated from `crates/evsim/src/keys` \
         by `evsim keys --markdown`; a test fails when this file is stale. `evsim keys KIND` \
         prints the same in the terminal and `evsim new KIND` a complete, commented template.\n",
    );
    for kind in Kind::ALL {
        let _ = write!(
            out,
            "\n## {}\n\n| key | unit | required or default | valid | typical | meaning |\n|---|---|---|---|---|---|\n",
            kind.title()
        );
        for k in kind.keys() {
            let _ = writeln!(
                out,
                "| `{}` | {} | {} | {} | {} | {} |",
                k.path,
                cell(k.unit),
                cell(&need_text(k.need)),
                cell(k.valid),
                cell(&typical_text(k.typical, k.unit)),
                cell(k.meaning)
            );
        }
    }
    out
}

/// A complete, commented template of `kind` that evsim reads and runs as written (`evsim new`):
/// every key, set or commented out, with its unit, need and meaning.
pub fn template(kind: Kind) -> String {
    let mut out = match kind {
        Kind::Vehicle => String::from(
            "# A vehicle file: every key, with its unit and meaning (`evsim keys vehicle`).\n\
             # The values are a mid-size AWD sedan's (the 2022 Model 3 of vehicles/); lines\n\
             # commented out are other forms of a section or optional keys.\n\
             #   evsim run --vehicle FILE --cycle udds\n",
        ),
        Kind::Scenario => String::from(
            "# A paper scenario: the DC drive of Mohd, Hassan & Aziz (2015) on a speed and torque\n\
             # cycle (`evsim keys scenario`).\n#   evsim run FILE\n",
        ),
        Kind::Drive => String::from(
            "# A drive scenario: a vehicle file on a cycle, with the run's settings\n\
             # (`evsim keys drive`).\n#   evsim run FILE\n",
        ),
        Kind::Sweep => String::from(
            "# A sweep: a base vehicle on one or more cycles (or the paper scenario), with\n\
             # parameters varied over grids and random draws (`evsim keys sweep`).\n\
             #   evsim sweep FILE --out DIR\n",
        ),
        Kind::Sizing => String::from(
            "# A sizing: the base vehicle's pack, motor and gearing (any numeric keys) sized to\n\
             # requirements at the least mass, cost or consumption, the mass a fixed point of the\n\
             # components' sizes (`evsim keys sizing`, docs/sizing.md).\n\
             #   evsim size FILE --out DIR\n",
        ),
    };
    let mut section: Option<&str> = None;
    for k in kind.keys() {
        let (s, name) = split(k.path);
        if section != Some(s) {
            if !s.is_empty() {
                let all_commented = kind
                    .keys()
                    .iter()
                    .filter(|x| split(x.path).0 == s)
                    .all(|x| matches!(x.example, Example::Commented(_) | Example::Omitted));
                let header = match s.strip_suffix("[]") {
                    Some(array) => format!("[[{array}]]"),
                    None => format!("[{s}]"),
                };
                let hash = if all_commented { "# " } else { "" };
                let _ = write!(out, "\n{hash}{header}\n");
            }
            section = Some(s);
        }
        let unit = if k.unit.is_empty() {
            String::new()
        } else {
            format!(" ({})", k.unit)
        };
        let comment = format!("{}{unit}; {}", k.meaning, need_text(k.need));
        let (hash, value) = match k.example {
            Example::Set(v) => ("", v),
            Example::Commented(v) => ("# ", v),
            Example::Omitted => continue,
        };
        let _ = writeln!(out, "{hash}{name} = {value}    # {comment}");
    }
    out
}

#[cfg(test)]
mod tests;
