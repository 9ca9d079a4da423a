//! Every shell command in README.md runs as written, in order, in a fresh temporary folder
//! holding only the repository's input files (vehicles/, scenarios/, examples/, data/):
//! `cargo run --release -- ARGS` and `target/release/evsim ARGS` run this build of evsim. The
//! commands that are not evsim's (building, testing, Python) are skipped and listed below; the
//! Parquet commands run where the test is built with the `parquet` feature. What they write
//! lands under `out/`, which git ignores.

use std::path::Path;
use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Commands of the README that this test does not run, by how they start: building, testing,
/// Python, and the browser page (its build installs toolchains; `serve` runs until stopped;
/// `.ci/run` builds and tests the page).
const NOT_EVSIM: [&str; 8] = [
    "cargo test",
    "cargo build",
    "pip ",
    "python",
    "maturin",
    "web/",
    "cargo run --release -- serve",
    "node ",
];

/// The shell lines of the README's `sh` blocks, comments and blank lines left out.
fn commands(readme: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_sh = false;
    for line in readme.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            in_sh = !in_sh && t == "```sh";
            continue;
        }
        if !in_sh || t.is_empty() || t.starts_with('#') {
            continue;
        }
        // A trailing comment: `#` after two spaces (the README's style), not inside a word.
        let command = match t.find("  #") {
            Some(i) => t[..i].trim_end(),
            None => t,
        };
        out.push(command.to_string());
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn every_readme_command_runs_as_written() {
    let readme = std::fs::read_to_string(format!("{ROOT}/README.md")).unwrap();
    let commands = commands(&readme);
    assert!(commands.len() >= 20, "{commands:?}");
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for folder in ["vehicles", "scenarios", "examples", "data"] {
        copy_dir(&Path::new(ROOT).join(folder), &d.join(folder));
    }
    // `cargo run --release --` and `target/release/evsim` are this build's binary.
    let evsim = env!("CARGO_BIN_EXE_evsim");
    std::fs::create_dir_all(d.join("target/release")).unwrap();
    std::os::unix::fs::symlink(evsim, d.join("target/release/evsim")).unwrap();
    std::fs::create_dir_all(d.join("bin")).unwrap();
    let shim = "#!/bin/sh\n\
        if [ \"$1\" = run ] && [ \"$2\" = --release ] && [ \"$3\" = -- ]; then shift 3; exec \"$EVSIM\" \"$@\"; fi\n\
        echo \"cargo: only 'cargo run --release --' runs here: $*\" >&2; exit 97\n";
    let cargo = d.join("bin/cargo");
    std::fs::write(&cargo, shim).unwrap();
    std::fs::set_permissions(&cargo, std::os::unix::fs::PermissionsExt::from_mode(0o755)).unwrap();
    let path = format!(
        "{}:{}",
        d.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut failures = Vec::new();
    let mut ran = 0;
    for command in &commands {
        if NOT_EVSIM.iter().any(|p| command.starts_with(p)) {
            continue;
        }
        if command.contains("parquet") && !cfg!(feature = "parquet") {
            continue;
        }
        let o = Command::new("sh")
            .arg("-c")
            .arg(command)
            .current_dir(d)
            .env("PATH", &path)
            .env("EVSIM", evsim)
            .output()
            .unwrap();
        ran += 1;
        if !o.status.success() {
            failures.push(format!(
                "{command}\n  exit {:?}: {}",
                o.status.code(),
                String::from_utf8_lossy(&o.stderr).trim()
            ));
        }
    }
    assert!(ran >= 18, "only {ran} commands ran");
    assert!(
        failures.is_empty(),
        "README commands that fail as written:\n{}",
        failures.join("\n")
    );
    // What they wrote is under out/ (ignored by git): the working tree stays as it was.
    let mut written: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| {
            ![
                "vehicles",
                "scenarios",
                "examples",
                "data",
                "target",
                "bin",
                "out",
            ]
            .contains(&n.as_str())
        })
        .collect();
    written.sort();
    assert!(
        written.is_empty(),
        "README commands wrote outside out/: {written:?}"
    );
    let ignored = std::fs::read_to_string(format!("{ROOT}/.gitignore")).unwrap();
    assert!(
        ignored.lines().any(|l| l.trim() == "out/"),
        "out/ is not ignored"
    );
}
