//! How a command ends: its exit code, and writing to stdout without panicking.
//!
//! Exit codes: 0 the run completed; 2 bad input (file, JSON, flag value) — the
//! same code clap uses for a bad command line; 3 a run diverged (its result is
//! still printed, so the user sees when and why).

use std::io::Write;

/// Exit code of bad input: unreadable or invalid scenario, bad flag value.
pub const BAD_INPUT: u8 = 2;
/// Exit code of a run that diverged.
pub const DIVERGED: u8 = 3;

/// What a command that ran reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    /// At least one run diverged.
    Diverged,
    /// A batch command's own code: 0, or 130 after Ctrl-C. (A diverged run
    /// inside a batch is a result, counted in its output, not a failure.)
    Code(u8),
}

impl Status {
    pub fn code(self) -> u8 {
        match self {
            Status::Ok => 0,
            Status::Diverged => DIVERGED,
            Status::Code(c) => c,
        }
    }
}

/// Why a command refused to run. The message is one line, without the `error:` prefix.
#[derive(Debug)]
pub struct BadInput(pub String);

impl BadInput {
    pub fn new(msg: impl Into<String>) -> Self {
        Self(msg.into())
    }
}

/// Writes `text` to stdout. A closed pipe (`sosmc presets | head -1`) is not an
/// error worth a panic, so write failures are ignored.
pub fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes());
    let _ = out.flush();
}

/// Writes one line to stderr, ignoring failures for the same reason.
pub fn warn(line: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}
