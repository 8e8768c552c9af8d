//! A lockstep check small enough for every target: natively, and on wasm32
//! with or without `simd128` (where the big bit-for-bit test in `tests.rs`
//! is too slow to run): short runs of each law, in the ideal loop and in a
//! sampled one, in lanes give their scalar runs bit for bit.

use super::{LANES, run_all};
use crate::control::sliding::Sliding;
use crate::scenario::{ControllerKind, Scenario, ScenarioError};
use crate::sim::{RunOptions, SimResult, run_with};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn laws_and_loops_in_lanes_are_their_scalar_runs_here() {
    let mut base = Scenario::default();
    base.duration = 1.5;
    for w in &mut base.reference.waypoints {
        w.t *= 0.05;
    }
    let mut runs = Vec::new();
    for (i, m) in [1.0, 1.15, 0.9].into_iter().enumerate() {
        let mut st = base.clone();
        st.controller.kind = ControllerKind::SuperTwisting;
        st.plant.m *= m;
        st.controller.super_twisting.k2[i] *= 2.0;
        let mut im = base.clone();
        im.controller.gains.sliding = Sliding::Implicit;
        im.controller.gains.boundary_layer = [0.0, 0.05, 0.2][i];
        im.plant.m *= m;
        let mut pid = base.clone();
        pid.controller.kind = ControllerKind::Pid;
        pid.plant.m *= m;
        // A sampled loop: 2–4 steps a sample, a delay of 0–2.5 steps, some jittered.
        let mut looped = [st.clone(), im.clone(), pid.clone(), base.clone()];
        for (n, sc) in looped.iter_mut().enumerate() {
            sc.mixer.control_period = Some(sc.dt * (2 + (i + n) % 3) as f64);
            sc.mixer.delay = sc.dt * [0.0, 1.0, 2.5][(i + 2 * n) % 3];
            if n % 2 == 1 {
                // Jittered: each sample up to 0.6 of a period late.
                sc.mixer.jitter = 0.6 * sc.mixer.control_period.unwrap_or(sc.dt);
                sc.mixer.jitter_seed = 7 + i as u64;
            }
        }
        runs.extend([st, im, pid]);
        runs.extend(looped);
    }
    let refs: Vec<&Scenario> = runs.iter().collect();
    lanes_are_scalar_runs(&refs, LANES);
}

/// Flies `runs` in lockstep on `lanes` lanes (with every state's checksum)
/// and asserts each result is its scalar run's, bit for bit (the Debug form
/// prints every f64 so that it reads back to the same bits); the results.
pub(super) fn lanes_are_scalar_runs(
    runs: &[&Scenario],
    lanes: usize,
) -> Vec<Result<SimResult, ScenarioError>> {
    let opts = RunOptions { checksum: true };
    let lock = run_all(runs, lanes, opts);
    assert_eq!(lock.len(), runs.len());
    for (i, (a, sc)) in lock.iter().zip(runs).enumerate() {
        let b = run_with(sc, opts);
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{lanes} lanes, run {i}");
    }
    lock
}
