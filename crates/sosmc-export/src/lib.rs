//! # sosmc-export
//!
//! The bridge from the lab to a flight controller: a scenario's controller as
//! the `sosmc-fw` configuration ([`fw_config`]). Its tests hold the firmware law
//! to the core's (`tests/core_equivalence.rs`).

pub mod config;
pub mod export;
pub mod sil;
pub mod tolerance;
pub mod vectors;

pub use config::fw_config;
pub use export::{Export, Format, c_config, config_from_json, convert, export};
/// The firmware crates, for callers that only depend on this one.
pub use sosmc_fw;
pub use sosmc_fw_c;
