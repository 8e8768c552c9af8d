//! Placeholder for the web-worker backend of the lab's studies (wasm32 only).
//!
//! The real module (written on another branch) runs a batch's indices on web
//! workers; this stand-in has its API and never starts, so the study runner
//! takes its frame fallback until the real file replaces this one at merge.

use sosmc::batch::Row;

/// Web workers running a batch (this placeholder never holds any).
pub struct Workers {
    total: usize,
}

impl Workers {
    /// Starts `indices` of the batch whose JSON (serde_json of
    /// `sosmc::batch::Spec`) is `spec_json` on up to `count` web workers
    /// (0 = navigator.hardwareConcurrency). Err when workers cannot start
    /// (then the runner uses the frame fallback): always, here.
    pub fn start(_spec_json: &str, _indices: &[usize], _count: usize) -> Result<Workers, String> {
        Err("web workers not available".into())
    }

    /// Rows finished since the last call, in any order (each has its `run` index).
    pub fn take_rows(&mut self) -> Vec<Row> {
        Vec::new()
    }

    pub fn done(&self) -> usize {
        0
    }

    pub fn total(&self) -> usize {
        self.total
    }

    pub fn finished(&self) -> bool {
        true
    }

    pub fn cancel(&mut self) {}

    pub fn worker_count(&self) -> usize {
        0
    }

    /// Why it failed after starting, if it did (a worker error): the runner
    /// then runs the rest on the frame fallback.
    pub fn error(&self) -> Option<String> {
        None
    }
}
