//! The SOSMC lab front end: two controllers on one quadrotor, re-simulated on
//! every edit, shown as a 3D view, plots, a metrics table and an s-plane.
//!
//! The app owns no physics: every number comes from the `sosmc` crate. Data
//! flows one way: a panel edits a draft [`sosmc::Scenario`], [`lab::Lab`]
//! re-runs the controller the edit touched, and the views read the results.

/// The eframe app: the one place the lab's state changes (actions, the
/// hook's changes), the frame's logic step and layout.
pub mod app;
/// The lab's model: A and B and their runs, patches, the URL hash, files.
pub mod model;
/// The browser's and the native window's differences, behind one API.
pub mod platform;
/// The studies' models: Robustness, sweep, optimiser, report, their hook parts.
pub mod study;
/// The panels and the study views: they read state and return actions.
pub mod ui;
/// The 3D view: results → scene, camera, meshes, the GPU pass.
pub mod view3d;
/// The browser entry: owns the running app (`window.sosmcLab`).
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::SosmcApp;
pub use model::lab::{Lab, Side};
