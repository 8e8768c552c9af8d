//! How a study's work runs: the one answer the five studies (Robustness,
//! the sweep, the optimiser, the questions, the report) give the app, the
//! progress bars and the browser hook.
//!
//! Off the frame the platform offers native threads (`sosmc-batch`'s pool
//! on every core, or one thread for a single job) or, in the browser, web
//! workers (the batch pool, or one worker for a single job), both started
//! the same way on both targets: a batch through [`super::pool::Pool`], a
//! job through [`super::job::JobHandle`]; where neither starts, the work runs in frames on the page's (or the
//! window's) own thread, about [`FRAME_BUDGET_MS`] of it per frame so the
//! UI keeps drawing. [`Background::OFF_FRAME`] is the platform's choice, the
//! one `cfg(target_arch)` decision every study starts from.
//!
//! May import: nothing of the lab.

use std::time::Duration;

/// Time spent on runs inside one frame when a study runs in frames, ms: half
/// a 60 Hz frame (16.7 ms), so the UI keeps drawing while a study runs on
/// the page's own thread.
pub const FRAME_BUDGET_MS: f64 = 8.0;

/// Where a study's work is computed, with one name each in the hook's state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Background {
    /// Native threads (`sosmc-batch`: every core, or one thread for one job).
    Threads,
    /// Browser web workers (the batch pool, or one worker for one job).
    Workers,
    /// Inside the UI's frames on its own thread: a time budget per frame
    /// (the report's fallback in the browser takes one frame, and freezes the page).
    Frames,
}

impl Background {
    /// The platform's way off the frame: threads natively, web workers in the
    /// browser (a study falls back to [`Background::Frames`] when it cannot start).
    pub const OFF_FRAME: Background = if cfg!(target_arch = "wasm32") {
        Background::Workers
    } else {
        Background::Threads
    };

    /// Where a study starts: in frames when asked (the hook's `"frames":
    /// true`, the tests that drive that path natively), else
    /// [`Background::OFF_FRAME`]. A study that cannot start there falls back
    /// to frames and says why.
    pub fn asked(in_frames: bool) -> Background {
        if in_frames {
            Background::Frames
        } else {
            Background::OFF_FRAME
        }
    }

    /// The name the browser hook reports (`state().study.*.backend`) and the
    /// progress bars show.
    pub fn key(self) -> &'static str {
        match self {
            Background::Threads => "threads",
            Background::Workers => "workers",
            Background::Frames => "frames",
        }
    }

    /// Its name with the `n` threads or workers computing (`threads ×2`);
    /// the name alone for none (the frames compute on the page's thread).
    pub fn counted(self, n: usize) -> String {
        match n {
            0 => self.key().to_string(),
            n => format!("{} ×{n}", self.key()),
        }
    }

    /// Its words in a sentence ("built on …").
    pub fn label(self) -> &'static str {
        match self {
            Background::Threads => "every core",
            Background::Workers => "web workers",
            Background::Frames => "the page's own thread",
        }
    }

    /// How soon the next frame is wanted while the work runs: at once (None)
    /// in frames, where each frame does some of it; else after `ms`, just
    /// often enough to draw the progress.
    pub fn repaint_after(self, ms: u64) -> Option<Duration> {
        (self != Background::Frames).then(|| Duration::from_millis(ms))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_backend_has_its_own_name_and_frames_repaint_at_once() {
        let all = [Background::Threads, Background::Workers, Background::Frames];
        let keys: Vec<&str> = all.iter().map(|b| b.key()).collect();
        assert_eq!(keys, ["threads", "workers", "frames"]);
        assert_eq!(Background::Frames.repaint_after(50), None);
        assert_eq!(
            Background::Threads.repaint_after(50),
            Some(Duration::from_millis(50))
        );
        assert_ne!(Background::OFF_FRAME, Background::Frames);
        assert_eq!(Background::asked(true), Background::Frames);
        assert_eq!(Background::asked(false), Background::OFF_FRAME);
    }
}
