//! A trajectory recorded at every step, thinned afterwards to what a run with
//! `record_every = N` would have stored: the samples at steps 0, N, 2N, …
//! and, when the run completed, the final state (the simulation's own rule,
//! [`crate::sim`]). A command that needs every step for an analysis (the
//! chattering spectrum, [`crate::spectrum`]) runs once at `record_every = 1`
//! and still writes the trajectory the user asked for.

use crate::sim::{Outcome, Sample, SimResult};

/// The samples of `r` (recorded at every step) that `record_every = every` keeps.
pub fn decimated(r: &SimResult, every: u32) -> Vec<Sample> {
    let every = every.max(1) as usize;
    let last = r.samples.len().saturating_sub(1);
    let completed = r.outcome == Outcome::Completed;
    r.samples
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
