//! What the lab's parts ask of it. Panels, study views, the menu bar and the
//! report's window read the state and return an [`Action`]; the app applies
//! every one in one place ([`crate::SosmcApp::apply`]) after the frame's
//! layout. Nothing else changes the lab's state, except the browser hook's
//! commands, which take the same steps between frames.
//!
//! It lives in `ui/`, beside the parts that return it: the app imports the
//! UI, the UI never the app.
//!
//! May import: the lab's vocabulary (sides, tabs, file actions, the reference
//! editor's CSV request) and the core's types; no widgets and no app state.

use crate::model::files::FileAction;
use crate::model::lab::Side;
use crate::study::CentreTab;
use sosmc::{ControllerKind, Preset, Scenario};

/// Everything a part of the lab can ask for, by area.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// An edit of the scenarios (the left panel, the s-plane).
    Edit(Edit),
    /// The Robustness tab and the banner of a loaded run.
    Study(StudyAction),
    /// The Sweep tab: its grid and the optimiser.
    Sweep(SweepAction),
    /// "Reproduce the paper": the menu bar's button and its window.
    Report(ReportAction),
    /// The File menu: an import or an export (a dialog natively, an upload
    /// or download in the browser).
    File(FileAction),
    /// The typed-path prompt (natively, when no dialog opened): the file
    /// action at that path.
    FileAt(FileAction, std::path::PathBuf),
    /// The reference editor: choose or read a reference CSV (the platform
    /// does it; the answer goes back to the editor).
    ReferenceCsv(crate::ui::panels::reference::CsvRequest),
    /// The File menu: back to the paper's comparison.
    ResetLab,
    /// The File menu, in the browser: copy the link to this experiment.
    CopyLink,
    /// The menu bar: the other theme.
    ToggleTheme,
    /// The menu bar: the 3D view's camera back to its start.
    ResetView,
}

/// An edit of the scenarios.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Set a side's poles to a preset.
    Preset(Side, Preset),
    /// Fly a side with another of the core's laws (its other law's settings are kept).
    Kind(Side, ControllerKind),
    /// Fly a side's SOSMC as the firmware builds it (`sosmc-fw` in f32).
    FirmwareSosmc(Side),
    /// Replace a side's scenario (controller or shared part).
    Set(Side, Box<Scenario>),
}

/// What the Robustness tab (or the banner of a loaded run) asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StudyAction {
    Run,
    Cancel,
    /// Load run k of the study into the 3D view and plots.
    Load(usize),
    /// Leave a loaded run for the nominal scenarios.
    Back,
    Tab(CentreTab),
}

/// What the Sweep tab asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SweepAction {
    Run,
    Cancel,
    /// Set B's poles to cell k's and re-run B.
    Pick(usize),
    Optimise,
    Stop,
    Apply,
    /// Ask one of the two questions of "optimum" (the optimum shape at ω0,
    /// the fastest within the bounds).
    Ask(crate::study::questions::Question),
    /// Stop the question under way.
    StopQuestion,
    /// Give a side the question's answer.
    ApplyAnswer(Side),
}

/// What the report's window (or its button) asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum ReportAction {
    /// Start: natively choose a folder (dialog), in the browser build and download.
    Start,
    /// Natively: build into this folder (`force`: replace its contents).
    StartIn(std::path::PathBuf, bool),
    Cancel,
    /// Show the window again (the build goes on).
    Show,
    /// In the browser: offer the last report again.
    DownloadAgain,
}
