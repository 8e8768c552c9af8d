//! The SOSMC lab front end: two controllers on one quadrotor, re-simulated on
//! every edit, shown as a 3D view, plots, a metrics table and an s-plane.
//!
//! The app owns no physics: every number comes from the `sosmc` crate. Data
//! flows one way: a panel edits a draft [`sosmc::Scenario`], [`model::lab::Lab`]
//! re-runs the controller the edit touched, and the views read the results.
//!
//! The modules (each one's opening comment says what it owns and may import):
//! - [`app`]: the eframe app, the one place the lab's state changes (actions,
//!   the hook's changes), the frame's logic step and layout.
//! - [`model`]: A and B and their runs, patches, the URL hash, files.
//! - [`study`]: the studies' models (Robustness, sweep, optimiser, report) and
//!   their hook parts.
//! - [`ui`]: the panels and the study views; they read state and return actions.
//! - [`view3d`]: results → scene, camera, meshes, the GPU pass.
//! - [`platform`]: the browser's and the native window's differences behind one API.
//! - `web` (wasm32 only): the browser entry, which owns the running app
//!   (`window.sosmcLab`).

pub mod app;
pub mod model;
pub mod platform;
pub mod study;
pub mod ui;
pub mod view3d;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::SosmcApp;
pub use model::lab::{Lab, Side};
