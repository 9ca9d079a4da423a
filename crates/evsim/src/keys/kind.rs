//! The kinds of file evsim reads, each with its reader's keys: what `evsim keys` prints,
//! `docs/keys.md` holds and `evsim new` writes. Each list is its reader's declaration
//! ([`super::schema`]), gathered here above every room that declares one.

use std::fmt::Write as _;

use super::{split, Example, Key, Need, Reader};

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
        self.reader().keys
    }

    /// Its keys as its reader takes them.
    pub(crate) fn reader(self) -> Reader {
        match self {
            Kind::Vehicle => crate::vehicle::reader(),
            Kind::Scenario => crate::paper::scenario::reader(),
            Kind::Drive => crate::drive_scenario::reader(),
            Kind::Sweep => crate::sweep::spec::reader(),
            Kind::Sizing => crate::sizing::spec::reader(),
        }
    }
}

/// The key at `path` in a file of `kind`.
pub fn find(kind: Kind, path: &str) -> Option<&'static Key> {
    kind.keys().iter().find(|k| k.path == path)
}

/// Whether a file of `kind` whose table is `table` reads the key at `path`: a vehicle file reads
/// only its own powertrain's sections (a conventional car no `[charger]`); the other kinds read
/// all their keys. A path no key of `kind` has is not read.
pub fn reads(kind: Kind, table: &toml::Table, path: &str) -> bool {
    find(kind, path).is_some_and(|k| (kind.reader().reads)(k, table))
}

/// The typical range of a key, if it has one.
pub fn typical(kind: Kind, path: &str) -> Option<(f64, f64)> {
    find(kind, path).and_then(|k| k.typical)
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
    // A vehicle template is of the default powertrain: another kind's sections (a power
    // split's [generator], which has [motor]'s keys) are written commented out.
    let default_file = toml::Table::new();
    let read = |k: &Key| (kind.reader().reads)(k, &default_file);
    let mut section: Option<&str> = None;
    for k in kind.keys() {
        let (s, name) = split(k.path);
        if section != Some(s) {
            if !s.is_empty() {
                let all_commented = kind
                    .keys()
                    .iter()
                    .filter(|x| split(x.path).0 == s)
                    .all(|x| {
                        !read(x) || matches!(x.example, Example::Commented(_) | Example::Omitted)
                    });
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
            Example::Set(v) if read(k) => ("", v),
            Example::Set(v) | Example::Commented(v) => ("# ", v),
            Example::Omitted => continue,
        };
        let _ = writeln!(out, "{hash}{name} = {value}    # {comment}");
    }
    out
}

#[cfg(test)]
mod tests;
