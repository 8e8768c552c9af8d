//! A trajectory recorded at every step, thinned afterwards to what a run with
//! `record_every = N` would have stored: the samples at steps 0, N, 2N, …
//! and, when the run completed, the final state (the simulation's own rule,
//! [`crate::sim`]). A command that needs every step for an analysis (the
//! chattering spectrum, [`crate::spectrum`]) runs once at `record_every = 1`
//! and still writes the trajectory the user asked for.

use crate::scenario::{Scenario, ScenarioError};
use crate::sim::{Outcome, RunOptions, Sample, SimResult};
use crate::spectrum::{ChatteringSpectrum, SpectrumOptions};

/// Runs that would store more samples than this at every step are analysed
/// at their own `record_every` (the most a scenario may store,
/// [`crate::scenario::MAX_SAMPLES`]; 500,000 samples are about 165 MB).
pub const EVERY_STEP_LIMIT: u64 = crate::scenario::MAX_SAMPLES;

/// `sc` recording every step when its steps + 1 samples (the initial state
/// and one per step) fit in [`EVERY_STEP_LIMIT`]; a longer run keeps its own
/// `record_every`.
pub fn every_step(sc: &Scenario) -> Scenario {
    Scenario {
        record_every: if sc.steps() < EVERY_STEP_LIMIT {
            1
        } else {
            sc.record_every
        },
        ..sc.clone()
    }
}

/// Flies `sc` at every step, analyses its chattering
/// ([`crate::spectrum::analyse`], default options) and thins the trajectory
/// back to `sc.record_every`: the run a user asked for, plus the spectrum
/// (what `sosmc run` and Python's `sosmc.run` report).
pub fn run_analysed(
    sc: &Scenario,
    opts: RunOptions,
) -> Result<(SimResult, ChatteringSpectrum), ScenarioError> {
    let every = every_step(sc);
    let r = crate::run_with(&every, opts)?;
    Ok(analysed(sc, &every, r))
}

/// A run of [`every_step`]`(sc)` (by any law): its chattering spectrum, and
/// the run with its trajectory thinned back to `sc.record_every`.
pub fn analysed(
    sc: &Scenario,
    every: &Scenario,
    mut r: SimResult,
) -> (SimResult, ChatteringSpectrum) {
    let chatter = crate::spectrum::analyse(every, &r, &SpectrumOptions::default());
    r.samples = decimated(&r, sc.record_every);
    // The estimates are stored beside the samples, one for one.
    let completed = r.outcome == Outcome::Completed;
    r.estimated = thinned(&r.estimated, completed, sc.record_every);
    (r, chatter)
}

/// The samples of `r` (recorded at every step) that `record_every = every` keeps.
pub fn decimated(r: &SimResult, every: u32) -> Vec<Sample> {
    thinned(&r.samples, r.outcome == Outcome::Completed, every)
}

/// The items of a per-step record that `record_every = every` keeps: every
/// `every`-th, and the last one when the run completed.
fn thinned<T: Copy>(items: &[T], completed: bool, every: u32) -> Vec<T> {
    let every = every.max(1) as usize;
    let last = items.len().saturating_sub(1);
    items
        .iter()
        .enumerate()
        .filter(|(i, _)| i % every == 0 || (completed && *i == last))
        .map(|(_, s)| *s)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Every step is recorded only where steps + 1 samples are allowed: a
    /// run of exactly MAX_SAMPLES steps keeps its own record_every (and the
    /// scenario that results still validates).
    #[test]
    fn every_step_stays_within_the_sample_limit() {
        let at = |steps: u64| Scenario {
            duration: steps as f64 * 1e-3,
            dt: 1e-3,
            record_every: 100,
            ..Default::default()
        };
        let limit = crate::scenario::MAX_SAMPLES;
        assert_eq!(at(limit).steps(), limit);
        assert_eq!(every_step(&at(limit)).record_every, 100);
        let e = every_step(&at(limit - 1));
        assert_eq!(e.record_every, 1);
        assert!(e.validate().is_ok(), "{:?}", e.validate());
        assert!(every_step(&at(limit)).validate().is_ok());
    }

    /// Thinning a run recorded at every step gives exactly the samples of the
    /// run recorded every N steps: a completed run whose length is not a
    /// multiple of N (its final state appended), and a diverged one.
    #[test]
    fn thinning_matches_the_simulations_own_recording() {
        let mut sc = Scenario {
            duration: 1.234,
            record_every: 1,
            ..Default::default()
        };
        let mut diverging = sc.clone();
        diverging.limits.max_rate = 0.05;
        for base in [&mut sc, &mut diverging] {
            let full = crate::run(base).expect("valid");
            for n in [1u32, 7, 10] {
                let mut thin = base.clone();
                thin.record_every = n;
                let want = crate::run(&thin).expect("valid");
                assert_eq!(decimated(&full, n), want.samples, "every {n}");
            }
        }
        assert!(crate::run(&diverging).expect("valid").outcome.is_diverged());
    }
}
