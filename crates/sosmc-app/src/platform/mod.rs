//! The platform behind one door: what differs between the native window and
//! the browser page. The app calls the same functions on both targets; this
//! module (and its files) is where the `cfg(target_arch)` code lives.
//!
//! - the address bar's hash ([`location_hash`], [`page_url_with_hash`],
//!   [`after_frame`] keeps it on the experiment): the page's, none natively;
//! - files: natively a dialog (`open_path`, `save_path`, `pick_folder`, built
//!   natively only) and `read_text`/`write_text`; in the browser a [`download`]
//!   and an [`upload`] whose text arrives on a later frame in [`take_uploads`],
//!   which the app drains in its logic step (nothing reaches into the app
//!   or a panel from a callback);
//! - background work: [`background::Background`], how a study's work runs
//!   (threads, web workers or frames, one name each, and the platform's
//!   choice); in the browser `workers` (the batch web-worker pool,
//!   and `SingleWorker`, the one-job worker the optimiser and the report run
//!   on, with its messages and errors handled once) and `warmup` (the simulation's
//!   code warmed up after the first frames); natively the studies use
//!   threads (`sosmc-batch`).
//!
//! May import: the lab (the hash it writes) and `files::FileAction`; never the
//! app, a panel or a study.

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
/// Web workers for the studies' batches.
#[cfg(target_arch = "wasm32")]
pub mod workers;

/// Whether this platform writes files and folders by path (natively); the
/// browser offers downloads instead.
pub const PATHS: bool = !cfg!(target_arch = "wasm32");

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
