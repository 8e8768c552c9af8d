//! Native and wasm32 must fly the paper's run bit for bit alike.
//!
//! `sosmc::run_with(.., RunOptions { checksum: true })` folds the bits of every
//! state at every step into one FNV-1a hash. The test command runs this test
//! natively first, reads the hash it prints, and bakes it into the wasm32 build
//! through `SOSMC_NATIVE_CHECKSUM` (a compile-time env var, so cargo rebuilds the
//! test when it changes). The wasm32 run then has to reproduce it exactly: a
//! platform `sin`/`cos` or a fused multiply-add anywhere in the step would show
//! up here as a different hash long before it shows up in a plot.

use sosmc::{RunOptions, Scenario};

/// The hash the native build produced, when the test command passed one in.
const NATIVE_CHECKSUM: Option<&str> = option_env!("SOSMC_NATIVE_CHECKSUM");

fn paper_checksum() -> u64 {
    let sc = Scenario::default();
    // The default scenario is built in, not user input: failing to run it is a bug.
    let result = sosmc::run_with(&sc, RunOptions { checksum: true })
        .expect("the built-in paper scenario validates");
    assert!(
        !result.outcome.is_diverged(),
        "the paper's run diverged: {:?}",
        result.outcome
    );
    result
        .checksum
        .expect("a checksum was asked for, so the result carries one")
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn paper_run_checksum_matches_native() {
    let ours = paper_checksum();
    let hex = format!("{ours:016x}");
    // The test command greps this line out of the native run (`--nocapture`).
    println!("SOSMC_CHECKSUM={hex}");
    match NATIVE_CHECKSUM.map(str::trim).filter(|s| !s.is_empty()) {
        Some(native) => assert_eq!(
            hex,
            native.to_ascii_lowercase(),
            "this target's trajectory differs from the native one"
        ),
        None => assert_ne!(ours, 0, "a checksum of zero means nothing was hashed"),
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn checksum_is_repeatable_and_sensitive() {
    // Same input, same hash: the run has no hidden state (clock, RNG, globals).
    assert_eq!(paper_checksum(), paper_checksum());
    // A one-ulp change of the start must change the hash, or the hash sees nothing.
    let mut sc = Scenario::default();
    sc.initial[6] = f64::from_bits(sc.initial[6].to_bits() + 1);
    let nudged = sosmc::run_with(&sc, RunOptions { checksum: true })
        .expect("a one-ulp change keeps the scenario valid")
        .checksum;
    assert_ne!(nudged, Some(paper_checksum()));
}
