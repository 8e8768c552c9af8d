//! `sosmc reproduce --out DIR`: the paper's study redone by `sosmc-report`
//! (batches on all cores with `sosmc-batch`), written as `DIR/report.html`
//! (one file, figures inline), `DIR/report.md` and its SVG figures beside it.
//!
//! The folder is written whole or not at all by `sosmc_report::write` (the
//! lab's "Reproduce the paper" button writes the same way): a DIR that exists
//! and is not empty is refused without `--force`; an unwritable place is
//! refused before any simulation runs.

use crate::args::ReproduceArgs;
use crate::exit::{BadInput, Status, emit, warn};
use sosmc_report::WriteError;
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
    // Checked and staged before any run: a refusal costs nothing.
    let staged = sosmc_report::write::stage(out, a.force).map_err(refusal)?;
    let t0 = Instant::now();
    let progress = sosmc_batch::Progress::new();
    let runner = sosmc_report::threads::runner(a.threads, &progress);
    let report = sosmc_report::build_with(&opts, &runner, &mut |f, what| {
        warn(&format!("[{:3.0} %] {what}", 100.0 * f));
    })
    .map_err(BadInput::new)?;
    let elapsed = t0.elapsed().as_secs_f64();
    staged.write(&report).map_err(refusal)?;
    let mut text = format!(
        "wrote {} ({} figures) and {} in {:.1} s\n\n",
        out.join("report.html").display(),
        report.figures.len(),
        out.join("report.md").display(),
        elapsed
    );
    for v in &report.verdicts {
        text.push_str(&v.line());
        text.push('\n');
    }
    emit(&text);
    Ok(Status::Ok)
}

/// The CLI's words for a write refusal: the flag it is about, and the way out
/// of a busy folder.
fn refusal(e: WriteError) -> BadInput {
    BadInput::new(match e {
        WriteError::Write(..) => e.to_string(),
        WriteError::NotEmpty(_) => format!("--out {e} (--force replaces its contents)"),
        _ => format!("--out {e}"),
    })
}
