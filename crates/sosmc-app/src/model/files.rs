//! Saving and loading: scenario JSON (the core's format) and trajectory CSV.
//!
//! What a file action is for, its title and default name. Natively a file
//! dialog is tried first; when none can open (no portal, headless) the app
//! falls back to a path typed into an egui prompt. In the browser, files are
//! downloaded and uploaded. Both are the platform's ([`crate::platform`]).
//!
//! May import: the lab's `Side`.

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
}

impl FileAction {
    pub fn default_name(self) -> String {
        match self {
            FileAction::Import(s) | FileAction::ExportScenario(s) => {
                format!("sosmc-{}.json", s.key())
            }
            FileAction::ExportCsv(s) => format!("sosmc-{}-trajectory.csv", s.key()),
        }
    }
    pub fn title(self) -> String {
        match self {
            FileAction::Import(s) => format!("Import scenario into {}", s.name()),
            FileAction::ExportScenario(s) => format!("Export scenario {}", s.name()),
            FileAction::ExportCsv(s) => format!("Export trajectory {} (CSV)", s.name()),
        }
    }
    pub fn is_import(self) -> bool {
        matches!(self, FileAction::Import(_))
    }
}
