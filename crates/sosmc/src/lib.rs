//! # sosmc
//!
//! A nonlinear quadrotor (Newton–Euler, 12 states) under a second-order
//! sliding-mode controller whose under-actuated sliding surfaces come from
//! placing the poles of a third-order characteristic equation.
//!
//! No UI, threads, file system or clock: the same code runs natively and on
//! `wasm32-unknown-unknown`. Trigonometry goes through the `libm` crate so that
//! both can give bit-identical trajectories; the test command checks this on
//! the paper run (a checksum of every state at every step).
//!
//! ```
//! let scenario = sosmc::Scenario::default().with_preset(sosmc::Preset::S33);
//! let result = sosmc::run(&scenario).expect("valid scenario");
//! assert!(!result.outcome.is_diverged());
//! assert!(result.metrics.rmse.x < 0.2);
//! ```

pub mod actuation;
pub mod axes;
pub mod batch;
pub mod complex;
pub mod control;
pub mod cost;
pub mod csv;
pub mod disturbance;
pub mod eigen;
pub mod fastest;
pub mod integrate;
pub mod job;
pub mod linearize;
pub mod lockstep;
pub mod loop_config;
pub mod margins;
pub mod metrics;
pub mod mixer;
pub mod montecarlo;
pub mod noise;
pub mod optimize;
pub mod oscillation;
pub mod params;
pub mod patch;
pub mod path;
pub mod plant;
pub mod quantity;
pub mod record;
pub mod reference;
pub mod scenario;
pub mod sensing;
pub mod shape_search;
pub mod sim;
pub mod spectrum;
pub mod state;
pub mod stepper;
pub mod sweep;
pub mod table;
pub mod yardstick;

pub use complex::Complex;
pub use control::pid::{Pid, PidGains};
pub use control::placement::{Cubic, Design, Preset};
pub use control::sliding::Sliding;
pub use control::sosmc::{Gains, Placement, Schedule, Sosmc};
pub use control::super_twisting::{SuperTwisting, SuperTwistingGains};
pub use control::{ControlInput, ControlOutput, Controller};
pub use linearize::{RealisedPoles, realised_poles, realised_poles_of};
pub use metrics::{Axes, Metrics};
pub use montecarlo::MonteCarlo;
pub use params::QuadParams;
pub use reference::{ReferenceConfig, Shape, Waypoint};
pub use scenario::{ControlUpdate, ControllerKind, Scenario, ScenarioError};
pub use sim::{
    ChannelDesign, Outcome, RunOptions, Sample, SimResult, run, run_with, run_with_controller,
};
pub use state::{Inputs, State};

/// The paper's scenario file, as shipped in `assets/scenarios/paper.json`.
pub const PAPER_SCENARIO_JSON: &str = include_str!("../../../assets/scenarios/paper.json");
