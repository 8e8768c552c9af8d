//! The lab's model: controllers A and B on one plant and their runs
//! ([`lab`]), changes to them as JSON merge patches ([`patch`]), the whole
//! experiment in the URL hash ([`hash`]), the trajectory CSV ([`csv`]), the
//! playback clock ([`playback`]) and what a file action is for ([`files`]).
//!
//! May import: the core (`sosmc`) only; nothing of the UI, the platform or the app.

pub mod csv;
pub mod files;
pub mod hash;
pub mod lab;
pub mod patch;
pub mod playback;
