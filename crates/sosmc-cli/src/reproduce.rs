//! `sosmc reproduce --out DIR`: the paper's study redone by `sosmc-report`
//! (batches on all cores with `sosmc-batch`), written as `DIR/report.html`
//! (one file, figures inline), `DIR/report.md` and its SVG figures beside it.
//!
//! The folder is written whole or not at all: everything goes into a new
//! folder beside DIR first, which then takes DIR's place by a rename (an
//! existing DIR, empty or with `--force`, is moved aside first and removed
//! after). A DIR that exists and is not empty is refused without `--force`;
//! an unwritable place is refused before any simulation runs.

use crate::args::ReproduceArgs;
use crate::exit::{BadInput, Status, emit, warn};
use sosmc::batch::{Row, Spec, run_serial};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn reproduce(a: &ReproduceArgs) -> Result<Status, BadInput> {
    if a.readme_table {
        let t = sosmc_report::readme_table().map_err(BadInput::new)?;
        emit(&t);
        return Ok(Status::Ok);
    }
    let Some(out) = &a.out else {
        return Err(BadInput::new("--out DIR is needed"));
    };
    let opts = sosmc_report::Options {
        draws: a.runs,
        ..Default::default()
    };
    opts.validate()
        .map_err(|(k, m)| BadInput::new(format!("--{k}: {m}")))?;
    check_target(out, a.force)?;
    let tmp = temp_beside(out)?;
    let t0 = Instant::now();
    let threads = a.threads;
    let runner = |spec: &Spec| -> Vec<Row> {
        if spec.len() == 1 {
            run_serial(spec, 0..1)
        } else {
            let all: Vec<usize> = (0..spec.len()).collect();
            sosmc_batch::run(spec, &all, threads, &sosmc_batch::Progress::new()).rows
        }
    };
    let built = sosmc_report::build_with(&opts, &runner, &mut |f, what| {
        warn(&format!("[{:3.0} %] {what}", 100.0 * f));
    });
    let report = match built {
        Ok(r) => r,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(BadInput::new(e));
        }
    };
    let elapsed = t0.elapsed().as_secs_f64();
    if let Err(e) = write_all(&tmp, &report).and_then(|()| put_in_place(&tmp, out)) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(BadInput::new(format!(
            "cannot write the report to {}: {e} (nothing written)",
            out.display()
        )));
    }
    let mut text = format!(
        "wrote {} ({} figures) and {} in {:.1} s\n\n",
        out.join("report.html").display(),
        report.figures.len(),
        out.join("report.md").display(),
        elapsed
    );
    for v in &report.verdicts {
        text.push_str(&format!("{}: {}\n", v.claim.title(), v.holds.text()));
    }
    emit(&text);
    Ok(Status::Ok)
}

/// Refuses a target that is a file, or a non-empty folder without `--force`.
fn check_target(out: &Path, force: bool) -> Result<(), BadInput> {
    match std::fs::symlink_metadata(out) {
        Err(_) => Ok(()),
        Ok(m) if !m.is_dir() => Err(BadInput::new(format!(
            "--out {}: exists and is not a folder",
            out.display()
        ))),
        Ok(_) => {
            let empty = std::fs::read_dir(out)
                .map_err(|e| BadInput::new(format!("--out {}: {e}", out.display())))?
                .next()
                .is_none();
            if empty || force {
                Ok(())
            } else {
                Err(BadInput::new(format!(
                    "--out {}: exists and is not empty (--force replaces its contents)",
                    out.display()
                )))
            }
        }
    }
}

/// A new folder beside `out` (same file system, so the final rename is atomic).
fn temp_beside(out: &Path) -> Result<PathBuf, BadInput> {
    let name = out
        .file_name()
        .ok_or_else(|| BadInput::new(format!("--out {}: not a folder name", out.display())))?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp = parent.join(format!(
        ".{}.reproduce-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::create_dir(&tmp).map_err(|e| {
        BadInput::new(format!(
            "--out {}: cannot write in {}: {e}",
            out.display(),
            parent.display()
        ))
    })?;
    Ok(tmp)
}

fn write_all(dir: &Path, r: &sosmc_report::Report) -> std::io::Result<()> {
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
