//! Saving and loading: scenario JSON (the core's format), trajectory CSV, and
//! a side's design exported for a firmware (C header, Rust or JSON).
//!
//! What a file action is for, its title and default name. Natively a file
//! dialog is tried first; when none can open (no portal, headless) the app
//! falls back to a path typed into an egui prompt. In the browser, files are
//! downloaded and uploaded. Both are the platform's ([`crate::platform`]).
//!
//! May import: the lab's `Side`, the firmware export's formats.

use crate::model::firmware::{Format, extension, format_label};
use crate::model::lab::Side;

/// What a file operation is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileAction {
    /// Read a scenario file into a side.
    Import(Side),
    /// Write a side's scenario.
    ExportScenario(Side),
    /// Write a side's trajectory as CSV.
    ExportCsv(Side),
    /// Write a side's design as a firmware reads it (what `sosmc export` writes).
    ExportFirmware(Side, Format),
}

impl FileAction {
    pub fn default_name(self) -> String {
        match self {
            FileAction::Import(s) | FileAction::ExportScenario(s) => {
                format!("sosmc-{}.json", s.key())
            }
            FileAction::ExportCsv(s) => format!("sosmc-{}-trajectory.csv", s.key()),
            FileAction::ExportFirmware(s, f) => {
                format!("sosmc-{}-firmware.{}", s.key(), extension(f))
            }
        }
    }
    pub fn title(self) -> String {
        match self {
            FileAction::Import(s) => format!("Import scenario into {}", s.name()),
            FileAction::ExportScenario(s) => format!("Export scenario {}", s.name()),
            FileAction::ExportCsv(s) => format!("Export trajectory {} (CSV)", s.name()),
            FileAction::ExportFirmware(s, f) => {
                format!("Export {} for firmware ({})", s.name(), format_label(f))
            }
        }
    }
    /// The native dialog's filter: its name and the extension.
    pub fn filter(self) -> (&'static str, &'static str) {
        match self {
            FileAction::ExportCsv(_) => ("CSV", "csv"),
            FileAction::ExportFirmware(_, f) => (format_label(f), extension(f)),
            _ => ("Scenario JSON", "json"),
        }
    }
    /// The MIME type of the file in the browser's download.
    pub fn mime(self) -> &'static str {
        match self {
            FileAction::ExportCsv(_) => "text/csv",
            FileAction::ExportFirmware(_, f) => crate::model::firmware::mime(f),
            _ => "application/json",
        }
    }
    pub fn is_import(self) -> bool {
        matches!(self, FileAction::Import(_))
    }
}
