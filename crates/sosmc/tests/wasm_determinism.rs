//! Native and wasm32 must fly the paper's run bit for bit alike.
//!
//! `sosmc::run_with(.., RunOptions { checksum: true })` folds the bits of every
//! state at every step into one FNV-1a hash. The test command runs this test
//! natively first, reads the hash it prints, and bakes it into the wasm32 build
//! through `SOSMC_NATIVE_CHECKSUM` (a compile-time env var, so cargo rebuilds the
//! test when it changes). The wasm32 run then has to reproduce it exactly: a
//! platform `sin`/`cos` or a fused multiply-add anywhere in the step would show
//! up here as a different hash long before it shows up in a plot.

//!
//! A second hash covers what the paper run does not touch: a run with seeded
//! measurement noise, wind and the drag-aware, yaw-frame placement with RK45,
//! and the bits of the realised closed-loop poles (nalgebra's Schur
//! decomposition, built with `libm-force`). It travels the same way, as
//! `SOSMC_EXTRA=` in the native output and `SOSMC_NATIVE_EXTRA` at compile time.
//! It also folds in the bytes of a small Monte Carlo batch's CSV (drawn plants,
//! wind, per-plant noise seeds, every metric of every run), so a batch gives
//! the same file on every target.

use sosmc::{RunOptions, Scenario};

/// The hash the native build produced, when the test command passed one in.
const NATIVE_CHECKSUM: Option<&str> = option_env!("SOSMC_NATIVE_CHECKSUM");
/// The native hash of the noisy run and the realised poles.
const NATIVE_EXTRA: Option<&str> = option_env!("SOSMC_NATIVE_EXTRA");

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

fn fnv(mut h: u64, v: u64) -> u64 {
    for b in v.to_le_bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(FNV_PRIME);
    }
    h
}

/// The noisy, windy RK45 run's checksum folded with the realised poles' bits.
fn extra_checksum() -> u64 {
    let mut sc = Scenario::default();
    sc.duration = 12.0;
    sc.noise.seed = 7;
    sc.noise.sigma_angle = 0.002;
    sc.noise.sigma_rate = 0.01;
    sc.noise.sigma_position = 0.005;
    sc.noise.sigma_velocity = 0.01;
    sc.disturbance.wind_force = [0.05, -0.03, 0.0];
    sc.controller.placement.drag_aware = true;
    sc.controller.placement.yaw_frame = true;
    sc.integrator = sosmc::integrate::Method::Rk45;
    let run =
        sosmc::run_with(&sc, RunOptions { checksum: true }).expect("the noisy scenario validates");
    let mut h = fnv(FNV_OFFSET, run.checksum.expect("asked for"));
    let poles = sosmc::realised_poles(&Scenario::default(), [0.6, 0.6, 0.5, 0.5])
        .expect("the paper's scenario linearises");
    assert_eq!(poles.poles.len(), 12);
    for p in &poles.poles {
        h = fnv(fnv(h, p.re.to_bits()), p.im.to_bits());
    }
    for b in monte_carlo_csv().bytes() {
        h = fnv(h, u64::from(b));
    }
    h
}

/// 2 plants × 2 presets, drawn within ±30 % with wind and noise seeds.
fn monte_carlo_csv() -> String {
    use sosmc::batch::{self, Part, Spec, Variant};
    let mut sc = Scenario::default();
    sc.duration = 4.0;
    sc.noise.sigma_angle = 0.001;
    let variant = |p: sosmc::Preset| Variant {
        name: p.name().into(),
        scenario: sc.clone().with_preset(p),
    };
    let mut mc = sosmc::MonteCarlo::new(
        2,
        30.0,
        5,
        vec![
            variant(sosmc::Preset::S33),
            variant(sosmc::Preset::Reference),
        ],
    );
    mc.wind = 0.2;
    mc.vary_noise = true;
    let spec = Spec::MonteCarlo(mc);
    Part {
        batch: spec.header(None),
        rows: batch::run_serial(&spec, 0..spec.len()),
    }
    .to_csv()
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn noisy_run_and_realised_poles_match_native() {
    let hex = format!("{:016x}", extra_checksum());
    println!("SOSMC_EXTRA={hex}");
    if let Some(native) = NATIVE_EXTRA.map(str::trim).filter(|s| !s.is_empty()) {
        assert_eq!(
            hex,
            native.to_ascii_lowercase(),
            "this target's noisy run or realised poles differ from the native ones"
        );
    }
}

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
