//! Writing a [`Report`] into a folder, whole or not at all (native only).
//!
//! `sosmc reproduce --out DIR` and the lab's "Reproduce the paper" button
//! both write this way, so a report folder never holds half a report:
//!
//! 1. [`stage`] checks the target (a file, or a folder with something in it
//!    without `force`, is refused) and makes a new folder beside it, on the
//!    same file system, so that the final rename is atomic; a place where no
//!    folder can be made is refused here, before any simulation runs;
//! 2. [`Staged::write`] writes `report.html`, `report.md` and the SVG figures
//!    into that folder, checks the target again (it may have changed while
//!    the report was built) and renames the folder into its place; an
//!    existing target (empty, or replaced with `force`) is moved aside first,
//!    put back if the rename fails, and removed after.
//!
//! A [`Staged`] dropped before it is written removes its folder: a build that
//! failed or was cancelled leaves nothing beside the target.

use crate::Report;
use std::fmt;
use std::path::{Path, PathBuf};

/// Why a report could not be written. Each message names the target; none
/// suggests a command-line flag (the CLI adds `--out` and `--force`).
#[derive(Debug)]
pub enum WriteError {
    /// The target exists and is not a folder (a file, or a link).
    NotAFolder(PathBuf),
    /// The target is a folder with something in it, and `force` was not given.
    NotEmpty(PathBuf),
    /// The target does not end in a folder name (`/`, `..`).
    NoName(PathBuf),
    /// The target's contents could not be listed.
    Unreadable(PathBuf, std::io::Error),
    /// No folder could be made beside the target (`parent` is where).
    CannotWriteIn {
        target: PathBuf,
        parent: PathBuf,
        error: std::io::Error,
    },
    /// Writing the files or the rename failed; the target is as it was.
    Write(PathBuf, std::io::Error),
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::NotAFolder(p) => write!(f, "{}: exists and is not a folder", p.display()),
            WriteError::NotEmpty(p) => write!(f, "{}: exists and is not empty", p.display()),
            WriteError::NoName(p) => write!(f, "{}: not a folder name", p.display()),
            WriteError::Unreadable(p, e) => write!(f, "{}: {e}", p.display()),
            WriteError::CannotWriteIn {
                target,
                parent,
                error,
            } => write!(
                f,
                "{}: cannot write in {}: {error}",
                target.display(),
                parent.display()
            ),
            WriteError::Write(p, e) => write!(
                f,
                "cannot write the report to {}: {e} (nothing written)",
                p.display()
            ),
        }
    }
}

impl std::error::Error for WriteError {}

/// Refuses a target that is not a folder, or a folder with something in it
/// unless `force` (a target that does not exist yet is fine).
pub fn check_target(out: &Path, force: bool) -> Result<(), WriteError> {
    match std::fs::symlink_metadata(out) {
        Err(_) => Ok(()),
        Ok(m) if !m.is_dir() => Err(WriteError::NotAFolder(out.to_path_buf())),
        Ok(_) => {
            let empty = std::fs::read_dir(out)
                .map_err(|e| WriteError::Unreadable(out.to_path_buf(), e))?
                .next()
                .is_none();
            if empty || force {
                Ok(())
            } else {
                Err(WriteError::NotEmpty(out.to_path_buf()))
            }
        }
    }
}

/// A new, empty folder beside the target, where the report is written
/// before it takes the target's place. Removed on drop unless written.
#[derive(Debug)]
pub struct Staged {
    tmp: PathBuf,
    out: PathBuf,
    force: bool,
    /// Set once the folder has taken the target's place.
    placed: bool,
}

/// Checks `out` ([`check_target`]) and makes the folder beside it that the
/// report will be written into; see the module's documentation.
pub fn stage(out: &Path, force: bool) -> Result<Staged, WriteError> {
    check_target(out, force)?;
    let name = out
        .file_name()
        .ok_or_else(|| WriteError::NoName(out.to_path_buf()))?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp = parent.join(format!(
        ".{}.reproduce-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::create_dir(&tmp).map_err(|error| WriteError::CannotWriteIn {
        target: out.to_path_buf(),
        parent: parent.clone(),
        error,
    })?;
    Ok(Staged {
        tmp,
        out: out.to_path_buf(),
        force,
        placed: false,
    })
}

impl Staged {
    /// The target this will be written to.
    pub fn target(&self) -> &Path {
        &self.out
    }

    /// The staging folder beside the target (gone once the report is placed,
    /// or when this is dropped unwritten). Whoever cannot wait for that drop,
    /// such as an app closing while a build runs on another thread, removes
    /// it by this path.
    pub fn staging(&self) -> &Path {
        &self.tmp
    }

    /// Writes the report's files and puts the folder in the target's place.
    pub fn write(mut self, report: &Report) -> Result<(), WriteError> {
        // The target may have been filled while the report was built.
        check_target(&self.out, self.force)?;
        write_files(&self.tmp, report)
            .and_then(|()| put_in_place(&self.tmp, &self.out))
            .map_err(|e| WriteError::Write(self.out.clone(), e))?;
        self.placed = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.placed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// [`stage`] then [`Staged::write`]: `report.html`, `report.md` and the
/// figures in `out`, whole or not at all.
pub fn write_dir(report: &Report, out: &Path, force: bool) -> Result<(), WriteError> {
    stage(out, force)?.write(report)
}

fn write_files(dir: &Path, r: &Report) -> std::io::Result<()> {
    std::fs::write(dir.join("report.html"), &r.html)?;
    std::fs::write(dir.join("report.md"), &r.markdown)?;
    for (name, svg) in &r.figures {
        std::fs::write(dir.join(name), svg)?;
    }
    Ok(())
}

/// `tmp` takes `out`'s place; an existing `out` is moved aside and removed.
fn put_in_place(tmp: &Path, out: &Path) -> std::io::Result<()> {
    if out.exists() {
        let mut old = tmp.as_os_str().to_owned();
        old.push(".old");
        let old = PathBuf::from(old);
        std::fs::rename(out, &old)?;
        if let Err(e) = std::fs::rename(tmp, out) {
            // Put the old folder back: the user keeps what they had.
            let _ = std::fs::rename(&old, out);
            return Err(e);
        }
        let _ = std::fs::remove_dir_all(&old);
        Ok(())
    } else {
        std::fs::rename(tmp, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> Report {
        Report {
            html: "<!doctype html><p>r</p>".into(),
            markdown: "# r\n".into(),
            figures: vec![("fig-a.svg".into(), "<svg/>".into())],
            verdicts: Vec::new(),
            readme_table: String::new(),
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("sosmc-report-write-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    /// Names in `dir`'s parent that start like a staging folder of `dir`.
    fn leftovers(dir: &Path) -> Vec<String> {
        let name = dir.file_name().map(|n| n.to_string_lossy().into_owned());
        let Some(name) = name else { return Vec::new() };
        std::fs::read_dir(dir.parent().unwrap_or(Path::new(".")))
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(&format!(".{name}.reproduce")))
            .collect()
    }

    #[test]
    fn a_new_folder_gets_every_file_and_nothing_is_left_beside_it() {
        let d = scratch("new");
        write_dir(&report(), &d, false).expect("written");
        for f in ["report.html", "report.md", "fig-a.svg"] {
            assert!(d.join(f).is_file(), "{f}");
        }
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
        // An empty folder is taken as it is.
        let e = scratch("empty");
        std::fs::create_dir_all(&e).expect("dir");
        write_dir(&report(), &e, false).expect("written into an empty folder");
        assert!(e.join("report.html").is_file());
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_dir_all(&e);
    }

    #[test]
    fn a_busy_folder_is_refused_unless_forced_and_a_file_always() {
        let d = scratch("busy");
        std::fs::create_dir_all(&d).expect("dir");
        std::fs::write(d.join("keep.txt"), "mine").expect("file");
        let e = write_dir(&report(), &d, false).expect_err("refused");
        assert!(matches!(e, WriteError::NotEmpty(_)), "{e}");
        assert!(e.to_string().contains("not empty"), "{e}");
        assert!(d.join("keep.txt").is_file() && !d.join("report.html").exists());
        write_dir(&report(), &d, true).expect("forced");
        assert!(d.join("report.html").is_file() && !d.join("keep.txt").exists());
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
        let f = d.join("report.html");
        let e = write_dir(&report(), &f, true).expect_err("a file");
        assert!(e.to_string().contains("not a folder"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_staged_folder_dropped_unwritten_leaves_nothing_and_a_late_file_is_refused() {
        let d = scratch("late");
        let s = stage(&d, false).expect("staged");
        assert_eq!(leftovers(&d).len(), 1);
        drop(s);
        assert!(leftovers(&d).is_empty() && !d.exists());
        // Something appears in the target while the report is built.
        let s = stage(&d, false).expect("staged");
        std::fs::create_dir_all(&d).expect("dir");
        std::fs::write(d.join("new.txt"), "x").expect("file");
        let e = s.write(&report()).expect_err("refused");
        assert!(matches!(e, WriteError::NotEmpty(_)), "{e}");
        assert!(leftovers(&d).is_empty() && !d.join("report.html").exists());
        let _ = std::fs::remove_dir_all(&d);
    }
}
