//! The platform behind one door: what differs between the native window and
//! the browser page. The app and the studies call the same functions on both
//! targets; this module (and its files) is where the `cfg(target_arch)` code
//! lives.
//!
//! - the address bar's hash ([`location_hash`], [`page_url_with_hash`],
//!   [`after_frame`] keeps it on the experiment; [`ADDRESS_BAR`]): the
//!   page's, none natively;
//! - files ([`PATHS`]): natively a dialog ([`dialog_path`], [`open_path`],
//!   [`pick_folder`]), [`read_text`]/[`write_text`] and the report's folder
//!   staged and written whole ([`stage_folder`], [`Staged`]); in the browser,
//!   where those answer None or Err, a [`download`] and an [`upload`] whose
//!   text arrives on a later frame in [`take_uploads`], which the app drains
//!   in its logic step (nothing reaches into the app or a panel from a
//!   callback);
//! - background work, one way to start it: [`background::Background`], how
//!   a study's work runs (threads, web workers or frames, one name each, and
//!   the platform's choice); [`pool::Pool`], a batch on every core (a thread
//!   over `sosmc-batch` natively, the web workers in the browser);
//!   [`job::JobHandle`], one job off the frame (the optimiser's search, a
//!   question, the report) on a thread natively or on the single web worker
//!   in the browser. In the browser only, `workers` (the batch web-worker
//!   pool and `SingleWorker`, the one-job worker, with its messages and
//!   errors handled once) and `warmup` (the simulation's code warmed up after
//!   the first frames).
//!
//! May import: the lab (the hash it writes), `files::FileAction`, the core,
//! `sosmc-report` and `sosmc-batch`; never the app, a panel or a study.

use crate::model::lab::Side;

pub mod background;
pub mod job;
pub mod pool;

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(not(target_arch = "wasm32"))]
pub use native::*;

#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::*;

#[cfg(target_arch = "wasm32")]
pub mod warmup;
#[cfg(target_arch = "wasm32")]
pub mod workers;

/// Whether this platform reads and writes files and folders by path, through
/// dialogs (natively); the browser uploads and offers downloads instead.
pub const PATHS: bool = !cfg!(target_arch = "wasm32");

/// Whether the lab has an address bar whose link reopens the experiment (the
/// browser's page); natively a link is only read (`--link`).
pub const ADDRESS_BAR: bool = cfg!(target_arch = "wasm32");

/// Why a folder could not be staged for the report.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StageError {
    /// It has something in it and `force` was not given: replace its
    /// contents only once the user says so.
    NotEmpty(String),
    /// Not a folder, not writable, or no folders at all (the browser).
    Other(String),
}

/// What a file chosen in the browser is for (its text arrives on a later frame).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Upload {
    /// A scenario file for a side.
    Scenario(Side),
    /// A reference time series for the reference editor.
    ReferenceCsv,
}
