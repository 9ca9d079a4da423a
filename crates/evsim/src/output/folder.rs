//! Output folders that evsim keeps tidy: each command records the files it wrote in a manifest
//! (`.evsim-manifest`), and before writing again it removes those (so that no figure of an
//! earlier run stays beside the new ones) and refuses a folder holding files it did not write.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The manifest's file name, in the output folder.
pub const MANIFEST: &str = ".evsim-manifest";

fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// The names the manifest of `dir` lists (none where there is no manifest).
pub fn recorded(dir: &Path) -> Vec<String> {
    fs::read_to_string(dir.join(MANIFEST))
        .map(|t| {
            t.lines()
                .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default()
}

/// Makes `dir` ready for a command's files: creates it if missing; where it holds entries the
/// manifest does not list, refuses (naming them) unless `force`; and, unless `keep_previous`
/// (a sweep's shards and `--resume` add to a folder), removes the files an earlier command
/// recorded there.
pub fn prepare_folder(dir: &Path, force: bool, keep_previous: bool) -> Result<()> {
    super::create_folder(dir)?;
    let listed = recorded(dir);
    let mut foreign: Vec<String> = fs::read_dir(dir)
        .map_err(write_error(dir))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != MANIFEST && !listed.contains(n))
        .collect();
    foreign.sort();
    if !foreign.is_empty() && !force {
        return Err(Error::ForeignFiles {
            path: dir.to_path_buf(),
            files: foreign,
        });
    }
    if keep_previous {
        return Ok(());
    }
    for name in &listed {
        let path = dir.join(name);
        if path.is_file() {
            fs::remove_file(&path).map_err(write_error(&path))?;
        }
    }
    let manifest = dir.join(MANIFEST);
    if manifest.exists() {
        fs::remove_file(&manifest).map_err(write_error(&manifest))?;
    }
    Ok(())
}

/// Adds the files `written` (in `dir`) to its manifest.
pub fn record_written(dir: &Path, written: &[PathBuf]) -> Result<()> {
    let mut names = recorded(dir);
    for p in written {
        if let Some(name) = p.file_name().map(|n| n.to_string_lossy().into_owned()) {
            if !names.contains(&name) {
                names.push(name);
            }
        }
    }
    let text = format!(
        "# Files evsim wrote in this folder; the next command that writes here removes them first.\n{}\n",
        names.join("\n")
    );
    let manifest = dir.join(MANIFEST);
    fs::write(&manifest, text).map_err(write_error(&manifest))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_is_cleared_of_its_own_files_and_kept_from_others() {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().join("o");
        prepare_folder(&dir, false, false).unwrap();
        for n in ["a.png", "b.csv"] {
            fs::write(dir.join(n), "x").unwrap();
        }
        record_written(&dir, &[dir.join("a.png"), dir.join("b.csv")]).unwrap();
        assert_eq!(recorded(&dir), ["a.png", "b.csv"]);
        // Written again: its own files go.
        prepare_folder(&dir, false, false).unwrap();
        assert!(!dir.join("a.png").exists() && !dir.join("b.csv").exists());
        // A file of someone else's: refused, named; with force, kept and written beside.
        fs::write(dir.join("notes.txt"), "mine").unwrap();
        let e = prepare_folder(&dir, false, false).unwrap_err();
        assert!(e.to_string().contains("notes.txt"), "{e}");
        assert!(e.is_input_error());
        prepare_folder(&dir, true, false).unwrap();
        assert_eq!(fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine");
        // Shards add to a folder: what is there stays.
        fs::remove_file(dir.join("notes.txt")).unwrap();
        fs::write(dir.join("s1.csv"), "1").unwrap();
        record_written(&dir, &[dir.join("s1.csv")]).unwrap();
        prepare_folder(&dir, false, true).unwrap();
        assert!(dir.join("s1.csv").exists());
    }
}
