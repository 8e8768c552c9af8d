//! The loop's sections of a scenario as a file gives them: `mixer` (with
//! `mixer.motor` and its τ) and `sensors`, and the step grid their times are
//! set on. Plain data and the checks of the grid: the scenario holds these,
//! the mixer, the loop (`crate::actuation`) and the estimator
//! (`crate::sensing`) read them, so none of those needs to import another for
//! them. Imports only `crate::state`.

pub mod grid;
pub mod mixer;
pub mod motor;
pub mod sensors;
pub mod tau;

pub use mixer::MixerConfig;
pub use motor::MotorConfig;
pub use sensors::{AttitudeConfig, ImuConfig, KalmanConfig, PositionConfig, SensorsConfig};
pub use tau::Tau;
