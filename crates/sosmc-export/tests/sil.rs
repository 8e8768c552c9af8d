//! The paper's scenario flown by the f32 firmware through its C ABI against the
//! f64 core: every metric within its tolerance (the table is printed with
//! `--nocapture`, and is the note's).

use sosmc::{ControllerKind, RunOptions, Scenario};
use sosmc_export::sil::{differences, run_firmware};

/// Relative tolerance on every metric except the ones below.
const REL: f64 = 1e-3;

fn compare(sc: &Scenario) {
    let core = sosmc::run(sc).expect("valid");
    let (fw, status) = run_firmware(sc, RunOptions::default()).expect("valid");
    assert!(!core.outcome.is_diverged() && !fw.outcome.is_diverged());
    assert_eq!(
        status & sosmc_fw::status::HELD,
        0,
        "the firmware held an output"
    );
    let rows = differences(&core, &fw);
    assert!(rows.len() > 30);
    eprintln!("| metric | f64 core | f32 firmware | abs diff | rel diff |\n|---|---|---|---|---|");
    let mut bad = Vec::new();
    for d in &rows {
        let shown = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or("-".into());
        eprintln!(
            "| {} | {} | {} | {:.2e} | {:.2e} |",
            d.label,
            shown(d.core),
            shown(d.firmware),
            d.abs(),
            d.rel()
        );
        // Chattering sums |Δu| over 50,000 steps: f32's rounding noise in u2, u3
        // (~1e-6 per step) adds to it, so it is held to 5 %; the other metrics
        // are integrals or extremes of the trajectory, to 0.1 % (or 1e-6 absolute).
        let tol = if d.key.starts_with("chattering") {
            0.05
        } else {
            REL
        };
        if !(d.rel() <= tol || d.abs() <= 1e-6) {
            bad.push(format!(
                "{}: core {:?} firmware {:?}",
                d.key, d.core, d.firmware
            ));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn the_paper_run_in_f32_matches_the_f64_core() {
    compare(&Scenario::default());
}

#[test]
fn the_pid_baseline_in_f32_matches_too() {
    let mut sc = Scenario::default();
    sc.controller.kind = ControllerKind::Pid;
    compare(&sc);
}

/// At a 500 Hz control rate (the example controller's), plant and law both at dt = 2 ms.
#[test]
fn at_500_hz_too() {
    let mut sc = Scenario::default();
    sc.dt = 0.002;
    compare(&sc);
}

/// The law at 500 Hz on a plant simulated at 1 kHz (held between steps): the f32
/// firmware against the f64 core's law held the same way.
#[test]
fn a_500_hz_law_on_a_1_khz_plant() {
    use sosmc_export::sil::{Held, run_firmware_at};
    let sc = Scenario::default();
    let c = &sc.controller;
    let mut core_law = Held::new(sosmc::Sosmc::new(&c.model, c.gains, c.placement), 2);
    let core =
        sosmc::run_with_controller(&sc, &mut core_law, RunOptions::default()).expect("valid");
    let (fw, status) = run_firmware_at(&sc, 500.0, RunOptions::default()).expect("valid");
    assert_eq!(status & sosmc_fw::status::HELD, 0);
    // Held at 500 Hz it flies differently from the 1 kHz law...
    let full = sosmc::run(&sc).expect("valid");
    assert!((full.metrics.rmse.x - core.metrics.rmse.x).abs() > 1e-7);
    // ... and the f32 firmware matches the f64 law at the same rate.
    for d in differences(&core, &fw) {
        let tol = if d.key.starts_with("chattering") || d.key.contains("chattering") {
            0.05
        } else {
            REL
        };
        assert!(
            d.rel() <= tol || d.abs() <= 1e-6,
            "{}: {:?} vs {:?}",
            d.key,
            d.core,
            d.firmware
        );
    }
    assert!(sosmc_export::sil::steps_per_period(&sc, 300.0).is_err());
}

/// The two doors to the law, the C ABI and `sosmc_fw` called directly (the lab's,
/// in the browser too), hand it the same f32 numbers: the same run, bit for bit,
/// for both laws; and both refuse per-stage control with the same message.
#[test]
fn the_rust_door_flies_what_the_c_abi_flies() {
    use sosmc_export::sil::run_firmware_rust;
    for kind in [ControllerKind::Sosmc, ControllerKind::Pid] {
        let mut sc = Scenario::default();
        sc.controller.kind = kind;
        let (c, st_c) = run_firmware(&sc, RunOptions::default()).expect("valid");
        let (r, st_r) = run_firmware_rust(&sc, RunOptions::default()).expect("valid");
        assert_eq!(c.metrics, r.metrics, "{kind:?}");
        assert_eq!(c.samples.len(), r.samples.len());
        assert!(c.samples.iter().zip(&r.samples).all(|(a, b)| a.x == b.x));
        assert_eq!(st_c, st_r);
    }
    let mut sc = Scenario::default();
    sc.control_update = sosmc::ControlUpdate::Stage;
    let e_c = run_firmware(&sc, RunOptions::default()).unwrap_err();
    let e_r = run_firmware_rust(&sc, RunOptions::default()).unwrap_err();
    assert_eq!(e_c, e_r);
    assert!(e_r.contains("control_update"), "{e_r}");
}

/// A law the firmware does not have is refused by both doors and by the
/// export, naming the field, instead of flying the nearest law it has.
#[test]
fn laws_the_firmware_lacks_are_refused() {
    use sosmc_export::sil::run_firmware_rust;
    let mut sc = Scenario::default();
    sc.controller.gains.sliding = sosmc::Sliding::Implicit;
    for e in [
        run_firmware(&sc, RunOptions::default()).unwrap_err(),
        run_firmware_rust(&sc, RunOptions::default()).unwrap_err(),
        sosmc_export::export(&sc, "test", true).unwrap_err(),
    ] {
        assert!(e.contains("controller.gains.sliding"), "{e}");
    }
}
