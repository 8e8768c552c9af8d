//! # sosmc-export
//!
//! The bridge from the lab to a flight controller: a scenario's controller as
//! the `sosmc-fw` configuration ([`fw_config`]). Its tests hold the firmware law
//! to the core's (`tests/core_equivalence.rs`).
//!
//! The `c-abi` feature (default) adds the C ABI's side: [`c_config`] and the
//! software-in-the-loop controller that calls `sosmc_fw_step` through it. Without
//! it the crate is pure Rust over `sosmc-fw` and builds for wasm32 (the lab in
//! the browser flies [`sil::RustFirmwareController`] and exports through [`export()`]).

pub mod config;
pub mod export;
pub mod sil;
pub mod tolerance;
pub mod vectors;

pub use config::{firmware_lacks, fw_config};
#[cfg(feature = "c-abi")]
pub use export::c_config;
pub use export::{Export, Format, config_from_json, convert, export};
/// The firmware crates, for callers that only depend on this one.
pub use sosmc_fw;
#[cfg(feature = "c-abi")]
pub use sosmc_fw_c;
