//! # sosmc-report
//!
//! The paper's study redone and written up: every pole preset on the
//! paper's scenario, the lab's options on top of it (drag-aware placement,
//! yaw frame, control per RK4 stage), the PID baseline, the realised poles,
//! the optimiser's design and a Monte Carlo robustness set; the paper's
//! figures as SVG, the metrics table exactly as `sosmc compare` prints it,
//! and a verdict on each of the paper's claims computed from those numbers
//! ([`verdict`]).
//!
//! Pure Rust with no files, threads or clock, so the lab can build the same
//! report in the browser: batches go through the caller's `runner` (all
//! cores natively with `threads::runner`, `sosmc::batch::run_serial` in a
//! web worker on wasm32), and the caller writes the files (natively with
//! `write::write_dir`, whole or not at all; the browser offers the HTML as
//! a download). The two native-only modules are what `sosmc reproduce` and
//! the lab's "Reproduce the paper" button share.
//!
//! ```no_run
//! let runner = |spec: &sosmc::batch::Spec| {
//!     sosmc::batch::run_serial(spec, 0..spec.len())
//! };
//! let report = sosmc_report::build(&runner, &mut |fraction, what| {
//!     eprintln!("{:3.0} % {what}", 100.0 * fraction);
//! });
//! assert!(report.html.starts_with("<!doctype html>"));
//! ```

pub mod boundary;
pub mod chattering;
pub mod conditions;
pub mod conditions_md;
pub mod fair;
mod fair_md;
pub mod figures;
pub mod findings;
pub mod fmt;
pub mod optimum;
mod options_md;
pub mod readings;
pub mod readings_md;
pub mod render;
mod robustness_md;
pub mod sensitivity;
mod setup_md;
pub mod study;
pub mod svg;
pub mod tables;
#[cfg(not(target_arch = "wasm32"))]
pub mod threads;
pub mod verdict;
mod verdict_md;
#[cfg(not(target_arch = "wasm32"))]
pub mod write;

pub use study::{Options, Study};
pub use verdict::{Claim, Findings, Holds, Verdict};
#[cfg(not(target_arch = "wasm32"))]
pub use write::{WriteError, write_dir};

use sosmc::batch::{Row, Spec};

/// A finished report.
#[derive(Clone, Debug)]
pub struct Report {
    /// One self-contained page, figures inline.
    pub html: String,
    /// The same text; its figures are the files of [`Report::figures`], beside it.
    pub markdown: String,
    /// (file name, SVG text) of every figure.
    pub figures: Vec<(String, String)>,
    /// The verdicts, as the report states them.
    pub verdicts: Vec<Verdict>,
    /// The README's table (`sosmc reproduce --readme-table`).
    pub readme_table: String,
}

impl Report {
    /// The verdicts in one line, `claim: holds · claim: …` (what the lab shows
    /// when the report is done).
    pub fn verdict_line(&self) -> String {
        if self.verdicts.is_empty() {
            return "no verdicts (the report could not be built)".into();
        }
        self.verdicts
            .iter()
            .map(Verdict::line)
            .collect::<Vec<_>>()
            .join(" · ")
    }
}

/// Builds the report with the default [`Options`].
///
/// `runner` flies a batch and returns its rows in index order (see
/// [`sosmc::optimize::optimize`] for the same contract); `progress(fraction,
/// what)` is told as each part starts.
pub fn build(runner: &dyn Fn(&Spec) -> Vec<Row>, progress: &mut dyn FnMut(f64, &str)) -> Report {
    // The default options are valid and the paper's scenario flies: only a
    // runner that drops rows could make this fail, and then the error is the report.
    build_with(&Options::default(), runner, progress).unwrap_or_else(|e| Report {
        html: format!(
            "<!doctype html>\n<html><body><p>The report could not be built: {}</p></body></html>\n",
            svg::escape(&e)
        ),
        markdown: format!("The report could not be built: {e}\n"),
        figures: Vec::new(),
        verdicts: Vec::new(),
        readme_table: String::new(),
    })
}

/// Builds the report; refuses options that cannot run, naming the setting.
pub fn build_with(
    opts: &Options,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
    progress: &mut dyn FnMut(f64, &str),
) -> Result<Report, String> {
    let s = study::gather(opts, runner, progress)?;
    let r = from_study(&s);
    progress(1.0, "done");
    Ok(r)
}

/// The report of a study already run.
pub fn from_study(s: &Study) -> Report {
    let (blocks, figs, verdicts) = render::blocks(s);
    let flown: Vec<&study::Flown> = s.presets.iter().collect();
    Report {
        markdown: render::markdown(&blocks, &figs),
        html: render::html(&blocks, &figs),
        figures: figs.into_iter().map(|(n, svg, _)| (n, svg)).collect(),
        verdicts,
        readme_table: tables::readme_table(&flown),
    }
}

/// The README's table alone: the five presets on the paper's scenario (no
/// batch, no optimiser), fast enough for a test.
pub fn readme_table() -> Result<String, String> {
    let base = sosmc::Scenario::default();
    let mut flown = Vec::new();
    for p in sosmc::Preset::ALL {
        let sc = study::with_design(&base, p.design());
        let result = sosmc::run(&sc).map_err(|e| format!("{}: {e}", p.name()))?;
        flown.push(study::Flown {
            name: p.name().into(),
            scenario: sc,
            result,
            realised: None,
        });
    }
    Ok(tables::readme_table(&flown.iter().collect::<Vec<_>>()))
}
