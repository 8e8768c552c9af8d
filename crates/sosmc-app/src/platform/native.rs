//! The native side of the platform: file dialogs (rfd), files read and
//! written by path; no address bar, no uploads.
//!
//! May import: the lab, `files::FileAction`.

use super::Upload;
use crate::model::files::FileAction;
use crate::model::lab::Lab;
use std::path::{Path, PathBuf};

/// Natively there is no address bar: "".
pub fn location_hash() -> String {
    String::new()
}

/// Natively a link is its hash alone (`sosmc-app --link` reads that too).
pub fn page_url_with_hash(hash: &str) -> String {
    format!("#{hash}")
}

/// Natively nothing to keep in step after a frame.
pub fn after_frame(_lab: &Lab, _ctx: &egui::Context) {}

/// Natively files go through [`save_path`] and [`write_text`].
pub fn download(name: &str, _mime: &str, _text: &str) -> Result<(), String> {
    Err(format!(
        "{name}: natively a file is written through the file dialog"
    ))
}

/// Natively files go through [`open_path`] and [`read_text`]: never called.
pub fn upload(_ctx: &egui::Context, _accept: &str, _what: Upload) {}

/// Natively no upload ever arrives.
pub fn take_uploads() -> Vec<(Upload, String)> {
    Vec::new()
}

/// A path chosen with the native dialog for a file action, or None if it was
/// cancelled or none could open.
pub fn dialog_path(action: FileAction) -> Option<PathBuf> {
    let (filter, ext) = action.filter();
    if action.is_import() {
        open_path(&action.title(), filter, ext)
    } else {
        save_path(&action.title(), filter, ext, &action.default_name())
    }
}

/// A file to read, chosen with the native dialog (None: cancelled, or no dialog).
pub fn open_path(title: &str, filter: &str, ext: &str) -> Option<PathBuf> {
    rfd::FileDialog::new()
        .set_title(title)
        .add_filter(filter, &[ext])
        .pick_file()
}

/// A file to write, chosen with the native dialog (None: cancelled, or no dialog).
pub fn save_path(title: &str, filter: &str, ext: &str, name: &str) -> Option<PathBuf> {
    rfd::FileDialog::new()
        .set_title(title)
        .add_filter(filter, &[ext])
        .set_file_name(name)
        .save_file()
}

/// A folder chosen with the native dialog (None: cancelled, or no dialog).
pub fn pick_folder(title: &str) -> Option<PathBuf> {
    rfd::FileDialog::new().set_title(title).pick_folder()
}

/// Reads a text file, naming the path in the error.
pub fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Writes a text file, naming the path in the error.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Natively the report's folder: staged beside the target, written whole or
/// not at all (`sosmc_report::write`).
pub use sosmc_report::write::Staged;

/// Checks `dir` and stages the report's folder beside it (removed again if
/// the value is dropped unused): a folder with something in it is refused
/// unless `force`.
pub fn stage_folder(dir: &Path, force: bool) -> Result<Staged, super::StageError> {
    sosmc_report::write::stage(dir, force).map_err(|e| match e {
        sosmc_report::WriteError::NotEmpty(_) => super::StageError::NotEmpty(e.to_string()),
        e => super::StageError::Other(e.to_string()),
    })
}
