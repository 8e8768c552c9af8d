//! The lab's model: controllers A and B ([`side`]) on one plant and their runs
//! ([`lab`]), changes to them as JSON merge patches ([`patch`]), the whole
//! experiment in the URL hash ([`hash`]), the trajectory CSV ([`csv`]), the
//! playback clock ([`playback`]), what a file action is for ([`files`]), a
//! side flown or exported as the firmware ([`firmware`]), and a side's
//! chattering spectrum ([`chattering`]).
//!
//! May import: the core (`sosmc`) and `sosmc-export` (pure Rust, the firmware's
//! runs and exports) only; nothing of the UI, the platform or the app.

pub mod chattering;
pub mod csv;
pub mod files;
pub mod firmware;
pub mod hash;
pub mod lab;
pub mod patch;
pub mod playback;
pub mod side;
