//! # sosmc-fw
//!
//! The lab's control laws as a flight controller runs them: the second-order
//! sliding-mode controller (surfaces, reaching laws with the boundary layer Φ,
//! the placed polynomials as numbers, the hover schedule), the cascaded PID
//! baseline, and the rotor mixer with its limits.
//!
//! `#![no_std]`, no allocation, no panic on any input, generic over [`Real`]
//! (`f32` on the MCU, `f64` to hold it to the lab's core: `tests/core_equivalence.rs`).
//! A [`Controller`] is built from a [`Config`] (refused with the field named when
//! a value is unusable) and stepped once per control period; non-finite inputs
//! give a [`status`] bit and the last safe output.
//!
//! ```
//! use sosmc_fw::{Config, Controller, Input, Reference};
//! let mut c = Controller::<f32>::new(Config::paper()).expect("the paper's design is valid");
//! let r = Reference { pos: [0.6, 0.6, 0.5, 0.5], vel: [0.0; 4], acc: [0.0; 4] };
//! let out = c.step(&Input { x: [0.0; 12], r });
//! assert_eq!(out.status & sosmc_fw::status::HELD, 0);
//! assert!(out.u[0] > 0.0);
//! ```

#![no_std]

pub mod controller;
pub mod mixer;
pub mod model;
pub mod pid;
pub mod real;
pub mod sosmc;

pub use controller::{Config, ConfigError, Controller, Input, Law, Output, status};
pub use mixer::Limits;
pub use model::{Derived, Model, Trig};
pub use pid::PidGains;
pub use real::Real;
pub use sosmc::{Cubic, Design, Gains, Reference, Schedule};
