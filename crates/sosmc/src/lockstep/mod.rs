//! Lockstep batches: several runs of a batch advance side by side, the law,
//! the mixer and the plant's RK4 step computed for four runs at once in a
//! structure-of-arrays step ([`lanes::F4`], which the compiler packs into SIMD
//! registers), with the per-step metrics of most steps ([`metrics`]), while
//! each run keeps its own scalar bookkeeping: divergence checks, the metrics'
//! rarer events, noise, reference, samples ([`lane`]).
//!
//! **Every run's result is bit for bit its scalar run's** ([`crate::sim::run_with`]):
//! the same `SimResult`, the same checksum of every state at every step.
//! How: each lane's arithmetic is the scalar loop's IEEE operations in the
//! same order (Rust neither fuses a multiply and an add nor reassociates, so
//! packing four lanes into one instruction changes no bit); where the scalar
//! code branches on a run's settings or state, each lane keeps the side its
//! own run takes ([`lanes::M4::select`]); the transcendentals are the scalar
//! libm calls per lane, where the scalar loop makes them (fresh sin/cos every
//! 16 steps and where an angle's increment is not small; the noise's draws),
//! the rotation in between being arithmetic ([`trig`]). The test
//! `lockstep_lanes_equal_scalar_runs` holds every lane to its scalar run over
//! random scenarios, diverging ones and ones of different lengths included.
//!
//! What it covers: the ideal loop and the sampled one (a control period, a
//! delay and jitter, without the rotors' dynamics: each lane's law samples
//! at its own steps, the others hold their last output, and each run's delay
//! line and release clock are its own), RK4 with the control held over the step (the default
//! `control_update`), the SOSMC with the explicit reaching law (the default)
//! or the implicit one, the PID baseline ([`pid`]) and the super-twisting law
//! ([`super_twisting`]), each law in groups of its own. Any other scenario
//! runs through [`crate::sim`] as before ([`qualifies`]).

pub mod group;
pub mod lane;
pub mod lanes;
pub mod metrics;
pub mod mixer;
pub mod pid;
pub mod plant;
pub mod sosmc;
pub mod super_twisting;
pub mod trig;

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
#[cfg(test)]
mod tests_on_every_target;

use crate::control::sliding::Sliding;
use crate::integrate::Method;
use crate::scenario::{ControlUpdate, ControllerKind, Scenario, ScenarioError};
use crate::sim::{RunOptions, SimResult};
pub use lanes::LANES;

/// Lanes a batch uses unless told otherwise: [`LANES`] natively (four) and on
/// wasm32 built with `simd128` (the browser's workers' second build: two, one
/// f64x2 register), where the lockstep step was measured faster (README,
/// "Speed"); 1 on baseline wasm32, where four lanes of scalar code were
/// measured slower than one run at a time (the same rows either way).
#[cfg(any(not(target_arch = "wasm32"), target_feature = "simd128"))]
pub const DEFAULT_LANES: usize = LANES;
/// Lanes a batch uses unless told otherwise (see the other definition).
#[cfg(all(target_arch = "wasm32", not(target_feature = "simd128")))]
pub const DEFAULT_LANES: usize = 1;

/// True when the lockstep step covers this scenario: the ideal loop or a
/// sampled one without motors, RK4 with the control held over the
/// step, the SOSMC (explicit or implicit sliding), the PID or the
/// super-twisting law, the law on the true state (no sensors).
pub fn qualifies(sc: &Scenario) -> bool {
    sc.integrator == Method::Rk4
        && sc.control_update == ControlUpdate::Held
        && sc.mixer.motor.is_none()
        && sc.sensors.is_none()
        && law_of(sc).is_some()
}

/// The lockstep law of a scenario's controller, if it has one.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Law {
    Sosmc,
    SosmcImplicit,
    Pid,
    SuperTwisting,
}

impl Law {
    const ALL: [Law; 4] = [Law::Sosmc, Law::SosmcImplicit, Law::Pid, Law::SuperTwisting];

    /// Flies a group of this law's runs (see [`group::run_group`]).
    fn run_group(self, runs: &[&Scenario], lanes: usize, opts: RunOptions) -> Vec<SimResult> {
        match self {
            Law::Sosmc => group::run_group::<sosmc::Sosmc4>(runs, lanes, opts),
            Law::SosmcImplicit => group::run_group::<sosmc::ImplicitSosmc4>(runs, lanes, opts),
            Law::Pid => group::run_group::<pid::Pid4>(runs, lanes, opts),
            Law::SuperTwisting => {
                group::run_group::<super_twisting::SuperTwisting4>(runs, lanes, opts)
            }
        }
    }
}

fn law_of(sc: &Scenario) -> Option<Law> {
    match sc.controller.kind {
        ControllerKind::Sosmc => Some(match sc.controller.gains.sliding {
            Sliding::Explicit => Law::Sosmc,
            Sliding::Implicit => Law::SosmcImplicit,
        }),
        ControllerKind::Pid => Some(Law::Pid),
        // The super-twisting's reaching term is its own: `sliding` is not read.
        ControllerKind::SuperTwisting => Some(Law::SuperTwisting),
    }
}

/// Runs every scenario as [`crate::sim::run_with`] would, the qualifying ones
/// in lockstep on `lanes` lanes (1: all of them one at a time, the scalar
/// path; more than [`LANES`] counts as [`LANES`]); results in the order given.
pub fn run_all(
    scenarios: &[&Scenario],
    lanes: usize,
    opts: RunOptions,
) -> Vec<Result<SimResult, ScenarioError>> {
    let mut out: Vec<Option<Result<SimResult, ScenarioError>>> =
        (0..scenarios.len()).map(|_| None).collect();
    let law = |sc: &Scenario| if qualifies(sc) { law_of(sc) } else { None };
    // One group per law; a lone qualifying run of a law would fly on one
    // lane of four: it flies alone.
    let grouped =
        |l: Law| lanes > 1 && scenarios.iter().filter(|sc| law(sc) == Some(l)).count() > 1;
    let grouped = Law::ALL.map(grouped);
    // Each law's runs and their places in `scenarios`.
    let mut groups: [(Vec<&Scenario>, Vec<usize>); 4] = Default::default();
    for (i, sc) in scenarios.iter().enumerate() {
        match (sc.validate(), law(sc)) {
            (Err(e), _) => out[i] = Some(Err(e)),
            (Ok(()), Some(l)) if grouped[l as usize] => {
                groups[l as usize].0.push(*sc);
                groups[l as usize].1.push(i);
            }
            (Ok(()), _) => out[i] = Some(crate::sim::run_with(sc, opts)),
        }
    }
    for (l, (runs, places)) in Law::ALL.into_iter().zip(groups) {
        if runs.is_empty() {
            continue;
        }
        for (i, r) in places.into_iter().zip(l.run_group(&runs, lanes, opts)) {
            out[i] = Some(Ok(r));
        }
    }
    out.into_iter()
        .map(|r| {
            // Every run is filled above: the group returns one result per run.
            r.unwrap_or_else(|| {
                Err(ScenarioError::Invalid {
                    field: "batch".into(),
                    problem: "a run of the lockstep group gave no result".into(),
                })
            })
        })
        .collect()
}
