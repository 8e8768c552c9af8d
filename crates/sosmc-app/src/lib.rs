//! The SOSMC lab front end: two controllers on one quadrotor, re-simulated on
//! every edit, shown as a 3D view, plots, a metrics table and an s-plane.
//!
//! The app owns no physics: every number comes from the `sosmc` crate. Data
//! flows one way: a panel edits a draft [`sosmc::Scenario`], [`lab::Lab`]
//! re-runs the controller the edit touched, and the views read the results.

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

#[cfg(target_arch = "wasm32")]
pub mod warmup;
#[cfg(target_arch = "wasm32")]
pub mod web;
/// Web workers for the studies' batches.
#[cfg(target_arch = "wasm32")]
pub mod workers;

pub use app::SosmcApp;
pub use lab::{Lab, Side};
