//! The lab's "Reproduce the paper": the report `sosmc reproduce` writes
//! (`sosmc_report::build`, default options), built off the frame with its
//! stages on a progress bar.
//!
//! - Natively: a folder is chosen (rfd, or typed when no dialog opens), checked
//!   and staged by `sosmc_report::write` before anything runs (a folder with
//!   something in it is only replaced once the user says so), the report is
//!   built on a background thread with every core (`sosmc_report::threads`,
//!   the CLI's runner), then written whole or not at all. Cancel stops the
//!   batches; nothing is written.
//! - In the browser: one web worker builds it (`{type: "report"}` to
//!   `batch-worker.js`, `platform::job::report_on_worker`) but for its robustness
//!   set, the longest batch by far, which runs on the studies' pool of web
//!   workers ([`super::runner::Runner`], every core: in one worker the whole
//!   report took 34 s in headless Chromium on this project's 2-core machine
//!   while it was busy, over the 30 s; on the pool 17.6 s busy,
//!   12.5–12.9 s quiet, against 16 s on one thread); the rows go back to the report's
//!   worker, which writes the report, and the page offers `report.html`
//!   (self-contained, figures inline) as a download. Cancel terminates the
//!   workers. Where no worker starts, the report is built on the page's own
//!   thread instead, once a few frames have shown that the page is about to
//!   freeze until it is done: slow to look at, but the button still works.
//!
//! Both builds off the frame are one [`JobHandle`] (natively
//! `platform::job::on_thread`, its batches cut by a cancel); only what truly
//! differs for the user is per target: the folder natively (its dialog,
//! staging and write), the download in the browser's hook command.
//!
//! The browser hook (`{"study": {"reproduce": {...}}}`, [`parse`]) drives the
//! same path, natively naming the folder instead of the dialog.
//!
//! May import: the runner, the platform (job handle, backgrounds, dialogs,
//! downloads), the report crate.

use super::runner::Runner;
use crate::platform::background::Background;
use crate::platform::job::{self, Ctx, Ended, JobEvent, JobHandle, ReportEvent, Stage, Stop};
use crate::platform::{self, StageError};
use serde::Deserialize;
use serde_json::{Value, json};
use std::sync::{Arc, Mutex};
use web_time::Instant;

/// The name the browser offers the report under.
pub const DOWNLOAD_NAME: &str = "sosmc-report.html";

/// Frames the "the page freezes" notice is drawn before a main-thread build.
const NOTICE_FRAMES: u8 = 3;

/// A report that was built and handed over.
#[derive(Clone, Debug, PartialEq)]
pub struct Built {
    /// Natively the folder written; in the browser the file name offered.
    pub place: String,
    /// The verdicts in one line (`sosmc_report::Report::verdict_line`).
    pub verdicts: String,
    /// One `claim: holds` per claim.
    pub claims: Vec<String>,
    pub figures: usize,
    /// Size of report.html, bytes.
    pub html_bytes: usize,
    /// Wall time of the build (and write), s.
    pub seconds: f64,
}

/// The whole build's fraction when `done` of the robustness set's `total`
/// runs are: that batch spans 0.35…0.95 of the report's stages.
fn batch_fraction(done: usize, total: usize) -> f64 {
    let from = sosmc_report::study::ROBUSTNESS_FROM;
    from + (0.95 - from) * done as f64 / total.max(1) as f64
}

/// How the last build ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Built(Built),
    Failed(String),
    Cancelled,
}

/// How a build off the frame ends.
enum Finished {
    /// Natively: built and written.
    Built(Built),
    /// Natively: cancelled before anything was written.
    Cancelled,
    /// In the browser: the worker's answer (`sosmc_worker::report_text`'s
    /// JSON), whose page is then offered as a download.
    Page(String),
}

/// The staging folder a native build writes into at the end, and the lock
/// the thread holds while it writes: [`Reproduce::abandon`] takes it so that
/// it never deletes the folder under a write under way.
type Staging = (std::path::PathBuf, Arc<Mutex<()>>);

/// A build off the frame: natively a thread that builds and writes the
/// folder, in the browser the report's web worker.
struct Off {
    handle: JobHandle<ReportEvent, Finished>,
    /// The robustness set's batch on the pool, once the report's worker sent it.
    batch: Option<Runner>,
    /// Runs the report's worker flew before the batch.
    before: usize,
    /// Runs done when the robustness set's batch started, once it has (a
    /// thread's build, whose runs the handle counts).
    batch_from: Option<usize>,
    staging: Option<Staging>,
}

enum Job {
    Idle,
    Off(Box<Off>),
    /// No worker: built on the page's thread after this many more frames.
    MainThread(u8),
}

/// The button's state: the build under way, and how the last one ended.
pub struct Reproduce {
    /// The report's window is shown.
    pub open: bool,
    /// The stage's fraction of the whole (0…1) and its words.
    pub fraction: f64,
    pub stage: String,
    /// Simulations flown so far (batches; natively the single runs of the
    /// optimiser are not counted).
    pub runs: usize,
    pub outcome: Option<Outcome>,
    /// A folder with something in it was chosen: replace its contents?
    pub confirm: Option<std::path::PathBuf>,
    /// No folder dialog opened (or it was cancelled): the folder typed instead.
    pub typed: Option<String>,
    /// Said beside the progress (the main-thread fallback).
    pub note: Option<String>,
    job: Job,
    /// Where it is built: a native thread (batches on every core), a web
    /// worker (its robustness set on the pool), or in the browser the page's
    /// own thread in one frame when no worker starts (the page freezes).
    backend: Background,
    started: Option<Instant>,
    elapsed: f64,
    /// The last report's page, for "download again" (browser only).
    html: Option<String>,
}

impl Default for Reproduce {
    fn default() -> Self {
        Self {
            open: false,
            fraction: 0.0,
            stage: String::new(),
            runs: 0,
            outcome: None,
            confirm: None,
            typed: None,
            note: None,
            job: Job::Idle,
            backend: Background::OFF_FRAME,
            started: None,
            elapsed: 0.0,
            html: None,
        }
    }
}

impl Reproduce {
    pub fn running(&self) -> bool {
        !matches!(self.job, Job::Idle)
    }

    pub fn backend(&self) -> Background {
        self.backend
    }

    /// Whether the build needs every frame (its runs happen in frames: the
    /// browser's main-thread fallback, or the pool's fallback to frames).
    pub fn needs_frames(&self) -> bool {
        match &self.job {
            Job::MainThread(_) => true,
            Job::Off(o) => o
                .batch
                .as_ref()
                .is_some_and(|b| b.backend() == Background::Frames),
            _ => false,
        }
    }

    /// How soon the next frame is needed while it builds: every frame when
    /// its runs happen in frames; natively 0.25 s (under Xvfb's software
    /// Vulkan the release build took 8.7 s at ten frames a second, 5.9–6.2 s
    /// at four, against the CLI's 4.6 s); in the browser 0.25 s near a hand-off between the workers (the
    /// frame passes the batch on), else 1 s: a software renderer's frame of
    /// the whole lab costs a core for a few hundred ms, which the two workers need.
    pub fn repaint_after(&self) -> Option<std::time::Duration> {
        let ms = |n| Some(std::time::Duration::from_millis(n));
        match &self.job {
            _ if self.needs_frames() => None,
            Job::Off(o)
                if o.batch
                    .as_ref()
                    .is_some_and(|b| b.done() * 10 < b.total() * 9) =>
            {
                ms(1000)
            }
            _ => ms(250),
        }
    }

    /// Wall time of the build under way or of the last one, s.
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Whether the last report's page is kept for "download again".
    pub fn has_html(&self) -> bool {
        self.html.is_some()
    }

    fn begin(&mut self, backend: Background) {
        self.open = true;
        self.fraction = 0.0;
        self.stage = "starting".into();
        self.runs = 0;
        self.outcome = None;
        self.confirm = None;
        self.typed = None;
        self.note = None;
        self.backend = backend;
        self.started = Some(Instant::now());
        self.elapsed = 0.0;
    }

    fn finish(&mut self, outcome: Outcome) {
        self.job = Job::Idle;
        if let Outcome::Built(b) = &outcome {
            self.elapsed = b.seconds;
            self.fraction = 1.0;
        }
        self.outcome = Some(outcome);
    }

    /// Stops the build: nothing is written (natively the batches stop after
    /// the runs under way; in the browser the worker is terminated).
    pub fn cancel(&mut self) {
        match &mut self.job {
            Job::Idle => {}
            Job::Off(o) => match o.handle.cancel() {
                // The thread answers Cancelled within a run or two.
                Ended::Later => self.stage = "cancelling".into(),
                // The worker was terminated.
                Ended::Now => self.finish(Outcome::Cancelled),
            },
            Job::MainThread(_) => self.finish(Outcome::Cancelled),
        }
    }

    /// Takes what the build did since the last frame. Returns whether it
    /// still runs.
    pub fn tick(&mut self) -> bool {
        if let Some(t0) = self.started
            && self.running()
        {
            self.elapsed = t0.elapsed().as_secs_f64();
        }
        match &mut self.job {
            Job::Idle => return false,
            Job::Off(_) => self.tick_off(),
            Job::MainThread(n) => {
                if *n > 0 {
                    *n -= 1;
                } else {
                    self.build_here();
                }
            }
        }
        self.running()
    }

    /// State for the browser hook's `state().study.reproduce`.
    pub fn state(&self) -> Value {
        let outcome = self.outcome.as_ref().map(|o| match o {
            Outcome::Built(b) => json!({
                "kind": "built",
                "place": b.place,
                "verdicts": b.verdicts,
                "claims": b.claims,
                "figures": b.figures,
                "html_bytes": b.html_bytes,
                "seconds": b.seconds,
            }),
            Outcome::Failed(e) => json!({"kind": "failed", "message": e}),
            Outcome::Cancelled => json!({"kind": "cancelled"}),
        });
        json!({
            "open": self.open,
            "running": self.running(),
            "fraction": self.fraction,
            "stage": self.stage,
            "runs": self.runs,
            "backend": self.backend.key(),
            "elapsed_ms": self.elapsed * 1e3,
            "note": self.note,
            "confirm": self.confirm.as_ref().map(|p| p.display().to_string()),
            "outcome": outcome,
        })
    }
}

/// The report's folder: natively chosen, staged and written; in the browser
/// the platform refuses every folder, and none is ever asked for there.
impl Reproduce {
    /// The button: natively the folder dialog ([`Reproduce::choose_and_start`]),
    /// in the browser the build with its download ([`Reproduce::start_web`]).
    pub fn start_here(&mut self) -> Result<(), String> {
        if platform::PATHS {
            self.choose_and_start();
            Ok(())
        } else {
            self.start_web(false)
        }
    }

    /// The folder dialog, then [`Reproduce::start_in`]; when no dialog opens
    /// (or it is cancelled) the window asks for a typed folder.
    pub fn choose_and_start(&mut self) {
        self.open = true;
        if self.running() {
            return;
        }
        let picked = platform::pick_folder(
            "Reproduce the paper: the folder for report.html, report.md and the figures",
        );
        match picked {
            Some(dir) => self.start_or_report(&dir, false),
            None => {
                self.typed = Some(
                    std::env::current_dir()
                        .map(|d| d.join("sosmc-report").display().to_string())
                        .unwrap_or_else(|_| "sosmc-report".into()),
                )
            }
        }
    }

    /// [`Reproduce::start_in`], its refusal shown in the window.
    pub fn start_or_report(&mut self, dir: &std::path::Path, force: bool) {
        if let Err(e) = self.start_in(dir, force)
            && self.confirm.is_none()
        {
            self.outcome = Some(Outcome::Failed(e));
        }
    }

    /// Checks and stages `dir` (a folder with something in it is refused
    /// unless `force`, and then [`Reproduce::confirm`] asks), then builds the
    /// report on a background thread and writes it there.
    pub fn start_in(&mut self, dir: &std::path::Path, force: bool) -> Result<(), String> {
        let staged = self.prepare_in(dir, force)?;
        self.start_staged(staged)
    }

    /// The checks of [`Reproduce::start_in`], and the staging folder beside
    /// `dir` (removed again if the returned value is dropped unused). A
    /// refusal opens the window with its reason; a folder with something in
    /// it asks there ([`Reproduce::confirm`]).
    pub fn prepare_in(
        &mut self,
        dir: &std::path::Path,
        force: bool,
    ) -> Result<platform::Staged, String> {
        self.open = true;
        if self.running() {
            return Err("a report is being built already".into());
        }
        self.typed = None;
        match platform::stage_folder(dir, force) {
            Ok(s) => Ok(s),
            Err(StageError::NotEmpty(e)) => {
                self.outcome = None;
                self.confirm = Some(dir.to_path_buf());
                Err(format!("{e}: replace its contents?"))
            }
            Err(StageError::Other(e)) => Err(format!("{e} (nothing written)")),
        }
    }

    /// Builds the report on a background thread and writes it into the
    /// folder [`Reproduce::prepare_in`] staged.
    pub fn start_staged(&mut self, staged: platform::Staged) -> Result<(), String> {
        let staging = staged.staging().to_path_buf();
        let write_lock = Arc::new(Mutex::new(()));
        let lock = write_lock.clone();
        let handle = job::on_thread(
            "sosmc-report",
            "the report's thread stopped with an error (nothing written)",
            Stop::InsideBatches,
            move |ctx| build_and_write(staged, ctx, &lock),
        )
        .map_err(|e| format!("no thread could start: {e} (nothing written)"))?;
        self.begin(Background::Threads);
        self.job = Job::Off(Box::new(Off {
            handle,
            batch: None,
            before: 0,
            batch_from: None,
            staging: Some((staging, write_lock)),
        }));
        Ok(())
    }
}

/// The background thread's work: build, then write (unless cancelled).
fn build_and_write(
    staged: platform::Staged,
    ctx: &Ctx<'_, ReportEvent, Finished>,
    write_lock: &Mutex<()>,
) -> Result<Finished, String> {
    let t0 = Instant::now();
    let runner = ctx.runner();
    let built =
        sosmc_report::build_with(&sosmc_report::Options::default(), &runner, &mut |f, w| {
            // The window is gone (the app closed): the build just finishes.
            ctx.emit(ReportEvent::Stage(Stage {
                fraction: f,
                what: w.to_string(),
                runs: None,
            }));
        });
    // Cancelled (or the app closing) is decided under the lock: once this
    // holds it, `abandon` waits for the write to end.
    let _writing = write_lock
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if ctx.stopped() {
        // `staged` is dropped: its folder goes, the target is untouched.
        return Ok(Finished::Cancelled);
    }
    let place = staged.target().display().to_string();
    built.and_then(|report| {
        let html_bytes = report.html.len();
        staged.write(&report).map_err(|e| e.to_string()).map(|()| {
            Finished::Built(Built {
                place,
                verdicts: report.verdict_line(),
                claims: report
                    .verdicts
                    .iter()
                    .map(sosmc_report::Verdict::line)
                    .collect(),
                figures: report.figures.len(),
                html_bytes,
                seconds: t0.elapsed().as_secs_f64(),
            })
        })
    })
}

impl Reproduce {
    /// The app is closing: a build under way is cancelled and its staging
    /// folder removed now, since the process will not wait for the build's
    /// thread to drop it (that left a `.NAME.reproduce-PID` folder beside
    /// the target). The target itself was never touched. (The browser's
    /// build has no folder: nothing to remove.)
    pub fn abandon(&mut self) {
        if let Job::Off(o) = &mut self.job
            && let Some((staging, write_lock)) = &o.staging
        {
            o.handle.cancel();
            // A write under way finishes first (milliseconds): the report is
            // then in place, or its folder gone, and this removes nothing.
            let _writing = write_lock
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            let _ = std::fs::remove_dir_all(staging);
        }
    }

    /// Builds the report in a web worker (or, with `main_thread` or when no
    /// worker starts, on the page's own thread) and offers it as a download.
    pub fn start_web(&mut self, main_thread: bool) -> Result<(), String> {
        self.open = true;
        if self.running() {
            return Err("a report is being built already".into());
        }
        let worker = if main_thread {
            Err("asked to build on the page's own thread".to_string())
        } else {
            job::report_on_worker(Finished::Page)
        };
        match worker {
            Ok(handle) => {
                self.begin(Background::Workers);
                self.job = Job::Off(Box::new(Off {
                    handle,
                    batch: None,
                    before: 0,
                    batch_from: None,
                    staging: None,
                }));
            }
            Err(e) => {
                self.begin(Background::Frames);
                self.note = Some(format!(
                    "No web worker ({e}): the report is built on this page's own thread, \
                     which freezes the page until it is done (16 s on a quiet 2-core machine)."
                ));
                self.job = Job::MainThread(NOTICE_FRAMES);
            }
        }
        Ok(())
    }

    /// One frame of a build off the frame: its progress; in the browser the
    /// robustness set's batch started on the pool when it arrives and handed
    /// back when done; then the report (natively written by the thread, in
    /// the browser offered here).
    fn tick_off(&mut self) {
        let Job::Off(o) = &mut self.job else {
            return;
        };
        let Off {
            handle,
            batch,
            before,
            batch_from,
            ..
        } = &mut **o;
        if let Some(n) = handle.runs() {
            self.runs = n;
        }
        let on_worker = handle.backend() == Background::Workers;
        let mut failed = None;
        let mut ended = None;
        let mut page = None;
        for event in handle.poll() {
            match event {
                JobEvent::Progress(ReportEvent::Stage(s)) => {
                    self.fraction = s.fraction;
                    self.stage = s.what;
                    match s.runs {
                        Some(runs) => {
                            self.runs = runs;
                            *before = runs;
                        }
                        None => {
                            *batch_from = (self.stage == sosmc_report::study::ROBUSTNESS_STAGE)
                                .then_some(self.runs);
                        }
                    }
                }
                JobEvent::Progress(ReportEvent::Batch(text)) => {
                    match serde_json::from_str::<sosmc::batch::Spec>(&text) {
                        Ok(spec) => {
                            let n = spec.len();
                            let mut r = Runner::default();
                            r.start(Arc::new(spec), (0..n).collect());
                            *batch = Some(r);
                        }
                        Err(e) => failed = Some(format!("the robustness set's batch: {e}")),
                    }
                }
                JobEvent::Done(Ok(Finished::Page(text))) => page = Some(text),
                JobEvent::Done(Ok(Finished::Built(b))) => ended = Some(Outcome::Built(b)),
                JobEvent::Done(Ok(Finished::Cancelled)) => ended = Some(Outcome::Cancelled),
                JobEvent::Done(Err(e)) => ended = Some(Outcome::Failed(e)),
                JobEvent::Failed(e) if on_worker => {
                    failed = Some(format!("the report's web worker: {e}"));
                }
                JobEvent::Failed(e) => ended = Some(Outcome::Failed(e)),
            }
        }
        if let Some(b) = batch {
            b.poll();
            let (done, total) = (b.done(), b.total().max(1));
            self.fraction = batch_fraction(done, total);
            self.stage = format!(
                "{} ({done} of {total} runs, {})",
                sosmc_report::study::ROBUSTNESS_STAGE,
                b.backend_label()
            );
            self.runs = *before + done;
            if let Some(n) = b.note() {
                self.note = Some(n.to_string());
            }
            if b.finished() {
                match handle.send_rows(b.rows()) {
                    Ok(()) => {
                        self.fraction = 0.95;
                        self.stage = "writing the report".into();
                    }
                    Err(e) => failed = Some(e),
                }
                *batch = None;
            }
        } else if ended.is_none()
            && let Some(from) = *batch_from
        {
            // The robustness set's runs move the bar through its stage.
            let total = sosmc_report::Options::default().robustness_runs();
            let done = self.runs.saturating_sub(from).min(total);
            self.fraction = batch_fraction(done, total);
            self.stage = format!(
                "{} ({done} of {total} runs)",
                sosmc_report::study::ROBUSTNESS_STAGE
            );
        }
        if let Some(e) = failed {
            self.finish(Outcome::Failed(e));
        } else if let Some(outcome) = ended {
            self.finish(outcome);
        } else if let Some(text) = page {
            let seconds = self.elapsed;
            self.deliver(&text, seconds);
        }
    }

    /// The main-thread fallback: blocks this frame until the report is built.
    fn build_here(&mut self) {
        let t0 = Instant::now();
        let runner = |spec: &sosmc::batch::Spec| sosmc::batch::run_serial(spec, 0..spec.len());
        let report = sosmc_report::build(&runner, &mut |_, _| {});
        let claims: Vec<String> = report
            .verdicts
            .iter()
            .map(sosmc_report::Verdict::line)
            .collect();
        let text = json!({
            "html": report.html,
            "verdicts": report.verdict_line(),
            "claims": claims,
            "figures": report.figures.len(),
        })
        .to_string();
        self.deliver(&text, t0.elapsed().as_secs_f64());
    }

    /// Reads the worker's answer (`sosmc_worker::report_text`'s JSON) and
    /// offers its page as a download.
    fn deliver(&mut self, text: &str, seconds: f64) {
        let v: Value = match serde_json::from_str(text) {
            Ok(v) => v,
            Err(e) => {
                self.finish(Outcome::Failed(format!("the report's text: {e}")));
                return;
            }
        };
        let Some(html) = v["html"].as_str().map(str::to_string) else {
            self.finish(Outcome::Failed("the report has no page".into()));
            return;
        };
        let built = Built {
            place: DOWNLOAD_NAME.into(),
            verdicts: v["verdicts"].as_str().unwrap_or_default().to_string(),
            claims: v["claims"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|c| c.as_str().map(str::to_string))
                .collect(),
            figures: v["figures"].as_u64().unwrap_or(0) as usize,
            html_bytes: html.len(),
            seconds,
        };
        let offered = platform::download(DOWNLOAD_NAME, "text/html", &html);
        self.html = Some(html);
        self.finish(match offered {
            Ok(()) => Outcome::Built(built),
            Err(e) => Outcome::Failed(format!("the download could not be offered: {e}")),
        });
    }

    /// Offers the last report's page again.
    pub fn download_again(&self) -> Result<(), String> {
        match &self.html {
            Some(h) => platform::download(DOWNLOAD_NAME, "text/html", h),
            None => Err("no report has been built yet".into()),
        }
    }
}

/// What a `{"study": {"reproduce": {...}}}` command asks for.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Command {
    /// Natively: the folder to write into (instead of the dialog).
    #[serde(deserialize_with = "folder")]
    pub dir: Option<String>,
    /// Replace a folder's contents.
    pub force: bool,
    /// In the browser: start (natively `dir` starts).
    pub run: bool,
    /// In the browser: build on the page's own thread (the no-worker fallback).
    pub main_thread: bool,
    pub cancel: bool,
}

/// A folder's path, trimmed; an empty one is refused.
fn folder<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    let s = String::deserialize(d)?;
    match s.trim() {
        "" => Err(serde::de::Error::custom(
            "expected a folder's path, not an empty text",
        )),
        t => Ok(Some(t.to_string())),
    }
}

/// Reads a command; an unknown field, a wrong type or a folder in the
/// browser is refused.
pub fn parse(v: &Value) -> Result<Command, String> {
    let c: Command = super::command::read(v, "study.reproduce")?;
    c.check_here()?;
    Ok(c)
}

/// A report command's start, checked (and natively its folder staged), to
/// be done once the rest of the change is checked too.
pub enum Prepared {
    /// The command starts nothing.
    Nothing,
    /// Natively: the staged folder the build writes into.
    Staged(platform::Staged),
    /// In the browser: start, on the page's own thread if true.
    Web(bool),
}

impl Command {
    /// Refuses what this build cannot do: a folder in the browser (it
    /// offers the report as a download).
    pub fn check_here(&self) -> Result<(), String> {
        if !platform::PATHS && self.dir.is_some() {
            return Err("study.reproduce.dir: the browser offers the report as a download".into());
        }
        Ok(())
    }

    /// Checks the command's start without starting anything: Err is the
    /// refusal to start (a build under way, a folder that is busy or not a
    /// folder, a run natively without a folder).
    pub fn prepare(&self, r: &mut Reproduce) -> Result<Prepared, String> {
        if platform::PATHS {
            if let Some(dir) = &self.dir {
                // Natively a cancel takes a run or two: a build under way still
                // refuses the start, as it would after the cancel.
                return r
                    .prepare_in(std::path::Path::new(dir), self.force)
                    .map(Prepared::Staged);
            } else if self.run {
                return Err(
                    "study.reproduce.run: natively the hook names the folder (\"dir\")".into(),
                );
            }
        } else if self.run {
            // In the browser a cancel ends the build at once.
            if r.running() && !self.cancel {
                r.open = true;
                return Err("a report is being built already".into());
            }
            return Ok(Prepared::Web(self.main_thread));
        }
        Ok(Prepared::Nothing)
    }

    /// Applies the command, its start prepared by [`Command::prepare`]:
    /// cancel, then start. Err is the refusal to start.
    pub fn apply(&self, r: &mut Reproduce, start: Prepared) -> Result<(), String> {
        if self.cancel {
            r.cancel();
        }
        match start {
            Prepared::Nothing => Ok(()),
            Prepared::Staged(staged) => r.start_staged(staged),
            Prepared::Web(main_thread) => r.start_web(main_thread),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_are_read_whole_and_refusals_name_the_field() {
        let c = parse(&json!({"dir": " /tmp/x ", "force": true})).expect("parses");
        assert_eq!(c.dir.as_deref(), Some("/tmp/x"));
        assert!(c.force && !c.run);
        let e = parse(&json!({"folder": "x"})).expect_err("unknown");
        assert!(e.contains("reproduce.folder"), "{e}");
        let e = parse(&json!({"force": 1})).expect_err("not a flag");
        assert!(e.contains("reproduce.force"), "{e}");
        let e = parse(&json!({"dir": ""})).expect_err("empty");
        assert!(e.contains("reproduce.dir"), "{e}");
        assert!(parse(&json!(3)).is_err());
    }

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn a_busy_folder_asks_before_anything_runs() {
        let d = std::env::temp_dir().join(format!("sosmc-app-repro-busy-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("dir");
        std::fs::write(d.join("keep.txt"), "mine").expect("file");
        let mut r = Reproduce::default();
        let e = r.start_in(&d, false).expect_err("asks");
        assert!(e.contains("not empty"), "{e}");
        assert_eq!(r.confirm.as_deref(), Some(d.as_path()));
        assert!(!r.running());
        assert_eq!(
            std::fs::read_to_string(d.join("keep.txt")).ok().as_deref(),
            Some("mine")
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}
