//! The centre's study views: the Robustness tab ([`robustness`]), the Sweep
//! tab's grid ([`sweep_ui`]) and optimiser ([`optimise_ui`]) with their shared
//! cost weights ([`weights_ui`]), and the report's button and window
//! ([`reproduce_ui`]), and their progress bars ([`progress`]). `sweep_ui` uses
//! `optimise_ui`, never the reverse.
//!
//! May import: the model, `crate::study` (read only), the actions, the
//! panels' shared colours and formatting, egui.

pub mod optimise_ui;
pub mod progress;
pub mod questions_ui;
pub mod reproduce_ui;
pub mod robustness;
pub mod sweep_ui;
pub mod weights_ui;
