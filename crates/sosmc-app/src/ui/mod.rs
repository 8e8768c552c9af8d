//! What the lab draws: the side panels ([`panels`]) and the centre's study
//! views ([`study`]). Each reads the lab and its studies and returns actions
//! ([`action`]); the app applies them after the frame. (Widget-bound
//! view state, a slider's draft or a study's settings being typed, is edited
//! in place by its widget, as in any egui app.)
//!
//! May import: the model, the studies' models (to read them), egui; never the
//! platform or the app. The action type lives here, beside the parts that
//! return it, so that the app imports the UI and never the other way round.

pub mod action;
pub mod panels;
pub mod study;
/// Named widget rectangles for the browser tests.
pub mod widgets;
