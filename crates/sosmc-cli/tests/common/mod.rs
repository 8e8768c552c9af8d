//! Runs the built `sosmc` binary and collects what it printed.

#![allow(dead_code)] // each test file uses part of this

use std::path::PathBuf;
use std::process::Command;

pub struct Out {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

impl Out {
    /// stdout and stderr together, for "the output mentions X".
    pub fn all(&self) -> String {
        format!("{}\n{}", self.stdout, self.stderr)
    }
}

pub fn sosmc(args: &[&str]) -> Out {
    let o = Command::new(env!("CARGO_BIN_EXE_sosmc"))
        .args(args)
        .output()
        .expect("the test binary runs");
    Out {
        code: o.status.code(),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// A path in cargo's per-test scratch directory (unique per name).
pub fn scratch(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("sosmc-cli-{name}"))
}

/// Writes a scenario file and returns its path as a string.
pub fn scenario_file(name: &str, json: &str) -> String {
    let p = scratch(&format!("{name}.json"));
    std::fs::write(&p, json).expect("scratch dir is writable");
    p.to_string_lossy().into_owned()
}

/// Parses stdout as JSON.
pub fn json(out: &Out) -> serde_json::Value {
    serde_json::from_str(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}):\n{}", out.stdout))
}
