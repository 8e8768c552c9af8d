//! The SOSMC lab front end: two controllers on one quadrotor, re-simulated on
//! every edit, shown as a 3D view, plots, a metrics table and an s-plane.
//!
//! The app owns no physics: every number comes from the `sosmc` crate. Data
//! flows one way: a panel edits a draft [`sosmc::Scenario`], [`lab::Lab`]
//! re-runs the controller the edit touched, and the views read the results.

pub mod action;
pub mod app;
pub mod csv;
pub mod files;
pub mod hash;
mod hook_change;
pub mod lab;
pub mod panels;
pub mod patch;
pub mod playback;
pub mod scene;
pub mod study;
pub mod widgets;

pub mod view3d;

pub mod platform;
/// The browser entry: owns the running app (`window.sosmcLab`).
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::SosmcApp;
pub use lab::{Lab, Side};
