//! What every batch command shares: running a [`Spec`] on all cores with a
//! progress bar and Ctrl-C, slicing it with `--shard`, writing its part files
//! whole or not at all, and the terminal table of its distributions.

use crate::exit::{BadInput, emit, warn};
use crate::table::Table;
use sosmc::batch::{Cell, GroupSummary, Part, Shard, Spec};
use sosmc_batch::Progress;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Exit code after Ctrl-C (128 + SIGINT, what shells report).
pub const INTERRUPTED: u8 = 130;

/// Where a study's results go.
#[derive(Debug)]
pub struct Outputs {
    pub csv: Option<PathBuf>,
    /// `--json` alone: JSON on stdout instead of the table; `--json PATH`: a file.
    pub json: Option<Option<PathBuf>>,
    pub shard: Option<Shard>,
    /// 0: one thread per core.
    pub threads: usize,
}

impl From<&crate::args::BatchOutArgs> for Outputs {
    fn from(a: &crate::args::BatchOutArgs) -> Self {
        Self {
            csv: a.csv.clone(),
            json: a.json.clone(),
            shard: a.shard,
            threads: a.threads,
        }
    }
}

/// Where a CSV's sidecar goes: `PATH.json` beside `PATH`
/// ([`sosmc::batch::sidecar_name`]).
pub fn sidecar_path(csv: &Path) -> PathBuf {
    let mut s = csv.as_os_str().to_owned();
    s.push(".json");
    PathBuf::from(s)
}

impl Outputs {
    /// Refuses, before anything runs, an output file whose folder does not
    /// exist, and a `--json PATH` that is the `--csv` file's sidecar.
    pub fn check(&self) -> Result<(), BadInput> {
        if let (Some(csv), Some(Some(json))) = (&self.csv, &self.json)
            && sidecar_path(csv) == *json
        {
            return Err(BadInput::new(format!(
                "--json `{}` is where `--csv {}` writes its sidecar (the batch's header); give --json another name",
                json.display(),
                csv.display()
            )));
        }
        let files = self.csv.iter().chain(self.json.iter().flatten());
        for p in files {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if !dir.is_dir() {
                return Err(BadInput::new(format!(
                    "cannot write `{}`: folder `{}` does not exist",
                    p.display(),
                    dir.display()
                )));
            }
        }
        Ok(())
    }
}

/// How a study ended.
pub struct Ran {
    pub part: Part,
    pub cancelled: bool,
    pub seconds: f64,
}

/// Ctrl-C sets this (once per process: the handler is global).
static INTERRUPT: AtomicBool = AtomicBool::new(false);

pub fn install_ctrl_c() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if INTERRUPT.swap(true, Ordering::SeqCst) {
                // A second Ctrl-C: the user does not want to wait for runs under way.
                std::process::exit(i32::from(INTERRUPTED));
            }
        });
    });
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPT.load(Ordering::SeqCst)
}

/// Runs the spec's runs (the shard's, with `--shard`) on all cores, with a
/// progress bar on a terminal's stderr; Ctrl-C stops it with the finished runs kept.
pub fn run(spec: &Spec, out: &Outputs) -> Ran {
    install_ctrl_c();
    let indices: Vec<usize> = match out.shard {
        Some(s) => s.indices(spec.len()).collect(),
        None => (0..spec.len()).collect(),
    };
    let progress = Arc::new(Progress::new());
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(indices.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} runs, {per_sec}, {eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b
    });
    let t0 = Instant::now();
    let outcome = std::thread::scope(|scope| {
        let worker = {
            let progress = Arc::clone(&progress);
            let indices = &indices;
            scope.spawn(move || sosmc_batch::run(spec, indices, out.threads, &progress))
        };
        while !worker.is_finished() {
            if INTERRUPT.load(Ordering::SeqCst) {
                progress.cancel();
            }
            if let Some(b) = &bar {
                b.set_position(progress.done() as u64);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        worker.join()
    });
    let seconds = t0.elapsed().as_secs_f64();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let outcome = match outcome {
        Ok(o) => o,
        // A run panicked: a bug, not bad input. Say so and keep nothing half.
        Err(_) => {
            warn("error: a run panicked (a bug in the simulation); nothing written");
            std::process::exit(101);
        }
    };
    Ran {
        part: Part {
            batch: spec.header(out.shard),
            rows: outcome.rows,
        },
        cancelled: outcome.cancelled,
        seconds,
    }
}

/// Writes `text` to `path` whole or not at all: to a temporary file beside
/// it, then renamed over it.
pub fn write_whole(path: &Path, text: &str) -> Result<(), BadInput> {
    write_all_whole(&[(path, text)])
}

/// Writes each `(path, text)` whole or not at all: every file to a temporary
/// beside it first, renamed into place only once all are written (a CSV and
/// its sidecar are written together or neither is).
pub fn write_all_whole(files: &[(&Path, &str)]) -> Result<(), BadInput> {
    let fail =
        |p: &Path, e: std::io::Error| BadInput::new(format!("cannot write `{}`: {e}", p.display()));
    let mut staged: Vec<PathBuf> = Vec::with_capacity(files.len());
    let clean = |staged: &[PathBuf]| {
        for t in staged {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, text) in files {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let tmp = path.with_file_name(format!(".{name}.{}.partial", std::process::id()));
        staged.push(tmp.clone());
        if let Err(e) = std::fs::write(&tmp, text) {
            clean(&staged);
            return Err(fail(path, e));
        }
    }
    for (k, ((path, _), tmp)) in files.iter().zip(&staged).enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            clean(&staged[k..]);
            return Err(fail(path, e));
        }
    }
    Ok(())
}

/// Writes the part files asked for, prints the distributions (or the JSON)
/// and the time taken; the exit code (130 when interrupted).
pub fn finish(ran: &Ran, out: &Outputs, title: &str) -> Result<u8, BadInput> {
    let code = finish_files(ran, out)?;
    if !matches!(out.json, Some(None)) {
        emit(&summary_table(&ran.part, title));
    }
    report_rate(ran, out);
    Ok(code)
}

/// Writes `--csv`/`--json PATH` (or JSON on stdout); 130 when interrupted, else 0.
pub fn finish_files(ran: &Ran, out: &Outputs) -> Result<u8, BadInput> {
    if let Some(p) = &out.csv {
        let side = sidecar_path(p);
        write_all_whole(&[
            (p.as_path(), &ran.part.to_csv()),
            (side.as_path(), &ran.part.csv_sidecar()),
        ])?;
    }
    match &out.json {
        Some(Some(p)) => write_whole(p, &ran.part.to_json())?,
        Some(None) => emit(&ran.part.to_json()),
        None => {}
    }
    Ok(if ran.cancelled { INTERRUPTED } else { 0 })
}

/// The runs' count and rate on stderr, and what an interruption kept.
pub fn report_rate(ran: &Ran, out: &Outputs) {
    let n = ran.part.rows.len();
    let rate = if ran.seconds > 0.0 {
        n as f64 / ran.seconds
    } else {
        0.0
    };
    warn(&format!(
        "{n} runs in {:.2} s ({rate:.0} runs/s)",
        ran.seconds
    ));
    if ran.cancelled {
        let want = match out.shard {
            Some(s) => s.len_of(ran.part.batch.runs),
            None => ran.part.batch.runs,
        };
        let files: Vec<String> = out
            .csv
            .iter()
            .chain(out.json.iter().flatten())
            .map(|p| format!("`{}`", p.display()))
            .collect();
        warn(&format!(
            "interrupted: stopped after {n} of {want} runs{}",
            if files.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} hold those (sosmc merge refuses a part that is short)",
                    files.join(" and ")
                )
            }
        ));
    }
}

fn cell(c: Cell) -> String {
    match c {
        Cell::Value(v) => sosmc::table::number(v),
        Cell::Never => "never".into(),
        Cell::Absent => "-".into(),
    }
}

/// One block per group: its counts, then each metric's mean, p5, p50, p95 and worst.
pub fn summary_table(part: &Part, title: &str) -> String {
    let mut s = format!("{title}\n");
    if let Some(sh) = part.batch.shard {
        s.push_str(&format!(
            "shard {sh}: {} of the batch's {} runs\n",
            part.rows.len(),
            part.batch.runs
        ));
    }
    for g in part.summary() {
        s.push('\n');
        s.push_str(&group_block(&g));
    }
    s
}

fn group_block(g: &GroupSummary) -> String {
    let mut head = format!(
        "{}: {} runs, {} ok, {} diverged",
        g.group, g.runs, g.ok, g.diverged
    );
    if g.invalid > 0 {
        head.push_str(&format!(", {} refused", g.invalid));
    }
    let mut t = Table::with_header([
        "metric (runs that flew)",
        "mean",
        "p5",
        "p50",
        "p95",
        "worst",
    ]);
    for st in &g.metrics {
        if st.n == 0 && st.never == 0 {
            continue;
        }
        let label = sosmc::table::label(&st.key).unwrap_or_else(|| st.key.clone());
        let label = if st.never > 0 {
            format!("{label} [{} never]", st.never)
        } else {
            label
        };
        t.row([
            label,
            cell(st.mean),
            cell(st.p5),
            cell(st.p50),
            cell(st.p95),
            cell(st.worst),
        ]);
    }
    format!("{head}\n{}", t.render())
}
