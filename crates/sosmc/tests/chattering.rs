//! Chattering measured on finished runs ([`sosmc::spectrum`]): the index
//! against the metrics' total variation, the pure sign's half-rate flip, and
//! the boundary layer's quiet spectrum.

use sosmc::spectrum::{SpectrumOptions, analyse};
use sosmc::{Scenario, run};

fn paper(phi: f64) -> Scenario {
    let mut sc = Scenario {
        record_every: 1,
        ..Default::default()
    };
    sc.controller.gains.boundary_layer = phi;
    sc
}

/// With every step recorded, the index times the run's length is the
/// metrics' total variation of u2 and u3 (commanded and applied).
#[test]
fn the_index_is_the_metrics_total_variation_per_second() {
    let sc = paper(0.05);
    let r = run(&sc).expect("valid");
    let c = analyse(&sc, &r, &SpectrumOptions::default());
    let m = &r.metrics;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-12);
    assert!(close(c.index.commanded[1] * sc.duration, m.chattering.u2));
    assert!(close(c.index.commanded[2] * sc.duration, m.chattering.u3));
    assert!(close(
        c.index.applied[2] * sc.duration,
        m.chattering_applied.u3
    ));
    assert_eq!(c.sample_rate, 1000.0);
    assert_eq!(c.segment, 2048);
    assert_eq!(c.segments, (50_000 - 2048) / 1024 + 1);
    assert_eq!(c.bandwidth_from, "default");
}

/// The pure sign (Φ = 0) at dt = 1 ms: u2, u3 and s3 flip at every step, so
/// their dominant line is the half-rate artefact, within 2 % of 500 Hz; with
/// Φ = 0.05 the power of u2, u3 above the bandwidth is at least a hundred
/// times lower (3.5e-3 of it measured), and so is the index (3e-4 measured).
#[test]
fn the_pure_sign_flips_at_half_the_rate_and_the_boundary_layer_does_not() {
    let (sc0, sc1) = (paper(0.0), paper(0.05));
    let (r0, r1) = (run(&sc0).expect("valid"), run(&sc1).expect("valid"));
    assert!(!r0.outcome.is_diverged() && !r1.outcome.is_diverged());
    let opts = SpectrumOptions::default();
    let (c0, c1) = (analyse(&sc0, &r0, &opts), analyse(&sc1, &r1, &opts));
    let (s0, s1) = (c0.spectra.expect("long"), c1.spectra.expect("long"));
    for (name, sp) in [("u2", &s0.u2), ("u3", &s0.u3)] {
        let l = sp.dominant.expect("a line");
        assert!((l.freq - 500.0).abs() < 10.0, "{name}: {l:?}");
        assert!(sp.fraction_above_bandwidth > 0.5, "{name}: {sp:?}");
    }
    for (name, a, b) in [("u2", &s0.u2, &s1.u2), ("u3", &s0.u3, &s1.u3)] {
        assert!(
            b.power_above_bandwidth < 1e-2 * a.power_above_bandwidth,
            "{name}: {} vs {}",
            b.power_above_bandwidth,
            a.power_above_bandwidth
        );
    }
    assert!(c1.index.commanded[2] < 1e-2 * c0.index.commanded[2]);
}

/// A recorded trajectory decimated by 10 is analysed at 100 Hz, and too short
/// a run has an index but no spectra.
#[test]
fn the_rate_follows_the_recording_and_a_short_run_has_no_spectrum() {
    let mut sc = paper(0.05);
    sc.record_every = 10;
    let r = run(&sc).expect("valid");
    let c = analyse(&sc, &r, &SpectrumOptions::default());
    assert_eq!(c.sample_rate, 100.0);
    assert_eq!(c.segment, 256);
    let mut short = paper(0.05);
    short.duration = 0.03;
    let r = run(&short).expect("valid");
    let c = analyse(&short, &r, &SpectrumOptions::default());
    assert!(c.spectra.is_none());
    assert_eq!(c.segment, 0);
    assert!(c.index.commanded[0] > 0.0);
}

/// A hover where the describing function's assumptions hold: ψ = 0 (x–θ
/// alone), the pure sign with ε3 = ε4 = 0.1 (the rotors never asked for
/// ω² < 0), a small offset to start it, the law at 250 Hz and motors of
/// τ = 30 ms. Measured: a limit cycle at 16.5 Hz in u3 (s3's line at
/// 14.7 Hz, a broader peak); predicted 18.4 Hz by the describing function
/// (within 15 %), 17.3 Hz with all the relay's harmonics (within 7 %); both
/// above it (the continuous loop with the hold's mean lag switches sooner
/// than the sampled one). The s3 amplitude at u3's line within 20 %.
#[test]
fn the_describing_function_predicts_the_sampled_relays_cycle() {
    use sosmc::actuation::MotorConfig;
    let mut sc = paper(0.0);
    sc.duration = 20.0;
    sc.controller.gains.eps[2] = 0.1;
    sc.controller.gains.eps[3] = 0.1;
    let w = &mut sc.reference.waypoints;
    w.truncate(1);
    w[0].psi = 0.0;
    sc.initial = [0.0; 12];
    sc.initial[sosmc::state::idx::X] = 0.59;
    sc.initial[sosmc::state::idx::Y] = 0.61;
    sc.initial[sosmc::state::idx::Z] = 0.5;
    sc.mixer.control_period = Some(0.004);
    sc.mixer.motor = Some(MotorConfig::lag(0.03));
    let r = run(&sc).expect("valid");
    assert!(!r.outcome.is_diverged());
    assert_eq!(r.metrics.unrealisable_steps, 0, "the rotors stay above 0");
    let c = analyse(&sc, &r, &SpectrumOptions::default());
    let s = c.spectra.expect("long enough");
    let measured = s.u3.dominant.expect("a line");
    let s3 = s.s3.dominant.expect("a line");
    let m = c.measured.and_then(|m| m.x_theta).expect("a cycle");
    assert_eq!(m.freq, measured.freq);
    let s3_at = m.amplitude_s.expect("s3 at u3's line");
    let p = c.predicted.expect("sosmc").x_theta;
    let cycle = p.cycle.expect("the relay cycles");
    assert!(!cycle.half_rate);
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        rel(cycle.freq, measured.freq) < 0.15,
        "{cycle:?} vs {measured:?}"
    );
    assert!(rel(s3.freq, measured.freq) < 0.15, "{s3:?}");
    // All the relay's harmonics (Tsypkin): 17.3 Hz, within 7 %.
    let exact = p.exact.expect("the relay's exact cycle");
    assert!(
        rel(exact.freq, measured.freq) < 0.07 && exact.freq < cycle.freq,
        "{exact:?} vs {measured:?}"
    );
    assert!(rel(cycle.amplitude_s, s3_at) < 0.2, "{cycle:?} vs {s3_at}");
}

/// The same hover through the other paths of the prediction: a delay of
/// one period (4 ms: the cycle slows to 9.7 Hz, predicted 10.3 Hz by the
/// describing function and 9.8 Hz, within 2 %, with all harmonics), a boundary layer thin enough that its slope
/// ε/Φ = 1000 overcomes the loop's 1/|P| (a saturation cycle, as the
/// relay's), and the paper's Φ = 0.05 (no cycle predicted, and the commanded
/// u3's power above the motors' 5.3 Hz is below 1e-6 of the relay's).
#[test]
fn delay_and_boundary_layer_move_the_prediction_as_the_runs_move() {
    use sosmc::actuation::MotorConfig;
    let hover = |phi: f64, delay: f64| {
        let mut sc = paper(phi);
        sc.duration = 20.0;
        sc.controller.gains.eps[2] = 0.1;
        sc.controller.gains.eps[3] = 0.1;
        sc.reference.waypoints.truncate(1);
        sc.reference.waypoints[0].psi = 0.0;
        sc.initial = [0.0; 12];
        sc.initial[sosmc::state::idx::X] = 0.59;
        sc.initial[sosmc::state::idx::Y] = 0.61;
        sc.initial[sosmc::state::idx::Z] = 0.5;
        sc.mixer.control_period = Some(0.004);
        sc.mixer.delay = delay;
        sc.mixer.motor = Some(MotorConfig::lag(0.03));
        let r = run(&sc).expect("valid");
        assert!(!r.outcome.is_diverged());
        analyse(&sc, &r, &SpectrumOptions::default())
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    let relay = hover(0.0, 0.0);
    for (name, c) in [("delay", hover(0.0, 0.004)), ("thin", hover(1e-4, 0.0))] {
        let m = c.measured.and_then(|m| m.x_theta).expect("a cycle");
        let p = c.predicted.expect("sosmc").x_theta;
        let cy = p.cycle.expect("a predicted cycle");
        assert!(rel(cy.freq, m.freq) < 0.15, "{name}: {cy:?} vs {m:?}");
        if name == "delay" {
            assert!(m.freq < 11.0 && cy.freq < 11.0, "{name}: {cy:?} vs {m:?}");
            // All harmonics: 9.79 Hz against 9.73, amplitudes within 3 %.
            let e = p.exact.expect("the relay's exact cycle");
            assert!(rel(e.freq, m.freq) < 0.02, "{e:?} vs {m:?}");
            assert!(rel(e.amplitude_u, m.amplitude_u) < 0.05, "{e:?} vs {m:?}");
        } else {
            assert_eq!(p.nonlinearity, "saturation");
        }
    }
    let layer = hover(0.05, 0.0);
    assert!(layer.predicted.expect("sosmc").x_theta.cycle.is_none());
    let (a, b) = (
        layer.spectra.expect("long").u3.power_above_bandwidth,
        relay.spectra.expect("long").u3.power_above_bandwidth,
    );
    assert!(a < 1e-6 * b, "{a} vs {b}");
}
