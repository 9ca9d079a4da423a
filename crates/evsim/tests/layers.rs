//! The library's layers, as ARCHITECTURE.md draws them: a module uses only modules of its own
//! layer or below. Every `crate::` path of every source file (outside comments and test
//! modules) is resolved through the crate's `pub use` re-exports to the module that defines it,
//! and that module's layer must not be above the file's. A room (`thermal`, `paper`,
//! `powertrain`) spans layers: each of its parts sits in the layer of what it is.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// From the bottom up: each layer's modules, by path prefix (the longest prefix decides).
const LAYERS: &[&[&str]] = &[
    // 0. Numbers and files.
    &["error", "hash", "lane", "table", "quadrant", "files"],
    // 1. Plain data and components: cycles, parts, controllers, the chassis, results, keys;
    // a room's root, which only names its parts.
    &[
        "paper",
        "thermal",
        "cycle",
        "components",
        "control",
        "chassis",
        "results",
        "keys",
        "thermal::model",
        "thermal::results",
        "paper::battery",
        "paper::controller",
        "paper::ledger",
        "paper::results",
        "paper::quadrature",
        "paper::stats",
        "powertrain::dc::results",
        "powertrain::conventional::results",
        "powertrain::conventional::fuel",
        "powertrain::parallel::results",
    ],
    // 2. The run's kernel: its state, books, prepared cycle, paths, searches, summary.
    &[
        "run::core",
        "run::totals",
        "run::prepared",
        "run::paths",
        "run::search",
        "run::boundary",
        "run::summary",
    ],
    // 3. The powertrains, each a room with its step.
    &["powertrain"],
    // 4. Vehicles and their files.
    &["vehicle", "thermal::file"],
    // 5. The run loops and the run API, the thermal loop, the paper's run and scenario files.
    &[
        "run",
        "thermal::run",
        "paper::run",
        "paper::scenario",
        "drive_scenario",
    ],
    // 6. Writing results: files, plots, charts.
    &["output", "thermal::charts", "paper::plots", "paper::save"],
    // 7. Studies over many runs; the list of every file kind's keys, gathered from the rooms
    // that declare them.
    &["label", "sweep", "sizing", "calibrate", "epa", "keys::kind"],
];

fn layer(module: &str) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for (l, prefixes) in LAYERS.iter().enumerate() {
        for p in *prefixes {
            let matches = module == *p || module.starts_with(&format!("{p}::"));
            if matches && best.is_none_or(|(_, len)| p.len() > len) {
                best = Some((l, p.len()));
            }
        }
    }
    best.map(|(l, _)| l)
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `run::backward` for `src/run/backward.rs`, `run` for `src/run/mod.rs`, "" for `lib.rs`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts.join("::")
}

/// The text of a file without its comments and its `#[cfg(test)] mod tests`.
fn code(text: &str) -> String {
    let text = match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => &text[..i],
        None => text,
    };
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The paths (`a::b::C`) that follow `crate::` in `code`.
fn crate_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().last();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue;
        }
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .unwrap_or(rest.len());
        let path = rest[..end].trim_end_matches(':');
        if !path.is_empty() {
            out.push(path.to_string());
        }
    }
    out
}

/// Each `pub use` of `module`'s file, as (the name it makes, the path it names).
fn reexports(module: &str, code: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let absolute = |target: &str| -> String {
        if let Some(t) = target.strip_prefix("crate::") {
            t.to_string()
        } else if let Some(t) = target.strip_prefix("super::") {
            let mut parts: Vec<&str> = module.split("::").collect();
            parts.pop();
            parts.push(t);
            parts.retain(|p| !p.is_empty());
            parts.join("::")
        } else if module.is_empty() {
            target.to_string()
        } else {
            format!("{module}::{target}")
        }
    };
    let name = |alias: &str| {
        if module.is_empty() {
            alias.to_string()
        } else {
            format!("{module}::{alias}")
        }
    };
    for statement in code.split(';') {
        let s = statement.trim();
        let Some(body) = s
            .strip_prefix("pub use ")
            .or_else(|| s.strip_prefix("pub(crate) use "))
        else {
            continue;
        };
        let body: String = body.split_whitespace().collect::<Vec<_>>().join(" ");
        match body.split_once("::{") {
            Some((base, list)) => {
                for item in list.trim_end_matches('}').split(',') {
                    let item = item.trim();
                    if item.is_empty() {
                        continue;
                    }
                    let (path, alias) = match item.split_once(" as ") {
                        Some((p, a)) => (p.trim(), a.trim()),
                        None => (item, item.rsplit("::").next().unwrap_or(item)),
                    };
                    out.push((name(alias), absolute(&format!("{base}::{path}"))));
                }
            }
            None => {
                let (path, alias) = match body.split_once(" as ") {
                    Some((p, a)) => (p.trim().to_string(), a.trim().to_string()),
                    None => (body.clone(), body.rsplit("::").next().unwrap().to_string()),
                };
                out.push((name(&alias), absolute(&path)));
            }
        }
    }
    out
}

#[test]
fn no_module_uses_one_of_a_higher_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut modules = BTreeSet::new();
    let mut exported = BTreeMap::new();
    let mut texts = Vec::new();
    for f in &files {
        let module = module_of(&src, f);
        let text = code(&std::fs::read_to_string(f).unwrap());
        for (name, target) in reexports(&module, &text) {
            exported.insert(name, target);
        }
        modules.insert(module.clone());
        texts.push((f, module, text));
    }
    // A path through a re-export, to the module that defines it (a module's own path is left
    // as it is, though a function of the same name is re-exported: `crate::run`).
    let resolve = |mut path: String| {
        for _ in 0..8 {
            let parts: Vec<&str> = path.split("::").collect();
            let found = (1..=parts.len()).rev().find_map(|k| {
                let prefix = parts[..k].join("::");
                if modules.contains(&prefix) {
                    return Some(None);
                }
                exported.get(&prefix).map(|t: &String| {
                    Some(format!(
                        "{t}{}",
                        parts[k..]
                            .iter()
                            .map(|p| format!("::{p}"))
                            .collect::<String>()
                    ))
                })
            });
            match found.flatten() {
                Some(p) if p != path => path = p,
                _ => break,
            }
        }
        path
    };
    let mut wrong = BTreeSet::new();
    let mut checked = 0;
    for (f, module, text) in &texts {
        let name = f.file_name().unwrap().to_string_lossy();
        if module.is_empty() || name == "tests.rs" || name.ends_with("_tests.rs") {
            continue;
        }
        let Some(own) = layer(module) else {
            wrong.insert(format!("{module}: in no layer (add it to LAYERS)"));
            continue;
        };
        for path in crate_paths(text) {
            let target = resolve(path.clone());
            let Some(theirs) = layer(&target) else {
                continue;
            };
            checked += 1;
            if theirs > own {
                wrong.insert(format!(
                    "{module} (layer {own}) uses crate::{path} = {target} (layer {theirs})"
                ));
            }
        }
    }
    assert!(checked > 400, "only {checked} paths checked");
    assert!(
        wrong.is_empty(),
        "{}",
        wrong.into_iter().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_check_finds_a_use_of_a_higher_layer() {
    // A component using the run loops, through a re-export: the check resolves and flags it.
    let module = "components::battery";
    let paths = crate_paths("use crate::run::backward::drive_range;\nlet x = crate::Vehicle::new;");
    assert_eq!(paths, ["run::backward::drive_range", "Vehicle::new"]);
    assert!(layer("run::backward").unwrap() > layer(module).unwrap());
    assert_eq!(
        reexports("", "pub use vehicle::Vehicle;"),
        [("Vehicle".to_string(), "vehicle::Vehicle".to_string())]
    );
    assert_eq!(
        reexports(
            "thermal",
            "pub use run::{soaked, temperature_sweep as sweep};"
        ),
        [
            (
                "thermal::soaked".to_string(),
                "thermal::run::soaked".to_string()
            ),
            (
                "thermal::sweep".to_string(),
                "thermal::run::temperature_sweep".to_string()
            )
        ]
    );
}

/// A file over 500 lines holds more than one thing: every source file of the library and of
/// the shells (the binary, the binding) stays within it.
#[test]
fn no_source_file_is_over_500_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    for dir in ["evsim/src", "evsim-cli/src", "evsim-py/src"] {
        let dir = root.join(dir);
        if dir.is_dir() {
            sources(&dir, &mut files);
        }
    }
    assert!(files.len() > 100, "{} files", files.len());
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let lines = std::fs::read_to_string(f).unwrap().lines().count();
            (lines > 500).then(|| format!("{} ({lines} lines)", f.display()))
        })
        .collect();
    assert!(long.is_empty(), "over 500 lines: {long:?}");
}
