//! A lag time constant per rotor (`mixer.motor.tau` as an array) and the
//! Monte Carlo draw of it (`MonteCarlo::motor_tau_pct`): four equal values are
//! the scalar bit for bit, unequal ones disturb the attitude, and a study
//! without the draw flies what it flew before.

use sosmc::actuation::{MotorConfig, Tau};
use sosmc::batch::{Spec, Variant, run_one};
use sosmc::montecarlo::{MonteCarlo, PARAM_COLUMNS, TAU_COLUMNS};
use sosmc::state::idx;
use sosmc::{RunOptions, Scenario, SimResult, run_with};

fn with_motor(tau: Tau) -> Scenario {
    let mut sc = Scenario {
        duration: 10.0,
        record_every: 1,
        ..Default::default()
    };
    sc.mixer.motor = Some(MotorConfig {
        tau,
        ..MotorConfig::lag(0.03)
    });
    sc
}

fn fly(sc: &Scenario) -> SimResult {
    run_with(sc, RunOptions { checksum: true }).expect("valid scenario")
}

/// The largest |x_i| over the run.
fn peak(r: &SimResult, i: usize) -> f64 {
    r.samples.iter().map(|s| s.x[i].abs()).fold(0.0, f64::max)
}

#[test]
fn four_equal_taus_from_json_fly_the_scalar_bit_for_bit() {
    let one =
        Scenario::from_json(r#"{"duration": 10, "mixer": {"motor": {"tau": 0.03, "slew": 400}}}"#)
            .expect("scalar");
    let four = Scenario::from_json(
        r#"{"duration": 10, "mixer": {"motor": {"tau": [0.03, 0.03, 0.03, 0.03], "slew": 400}}}"#,
    )
    .expect("array");
    let (a, b) = (fly(&one), fly(&four));
    assert!(a.checksum.is_some());
    assert_eq!(a.checksum, b.checksum);
    assert_eq!(a.steps, b.steps);
    let (a, b) = (
        fly(&with_motor(Tau::uniform(0.03))),
        fly(&with_motor(Tau([0.03; 4]))),
    );
    assert_eq!(a.checksum, b.checksum);
}

/// A straight climb to z = 0.5 m at x = y = ψ = 0: every rotor asked for
/// the same ω², so only unequal lags can turn the vehicle.
fn climb(tau: Tau) -> Scenario {
    let mut sc = with_motor(tau);
    sc.reference.waypoints = vec![sosmc::reference::Waypoint {
        t: 0.0,
        x: 0.0,
        y: 0.0,
        z: 0.5,
        psi: 0.0,
    }];
    sc
}

#[test]
fn unequal_taus_disturb_yaw_and_roll() {
    let even = fly(&climb(Tau::uniform(0.03)));
    let uneven = fly(&climb(Tau([0.01, 0.05, 0.01, 0.05])));
    let side = fly(&climb(Tau([0.01, 0.01, 0.05, 0.05])));
    // Equal lags: the climb is symmetric to the bit.
    for i in [idx::PSI, idx::PHI, idx::THETA] {
        assert_eq!(peak(&even, i), 0.0, "state {i}");
    }
    // Rotors 1 and 3 faster than 2 and 4: their ω² leads, the yaw sum
    // ω1² − ω2² + ω3² − ω4² (× d/b) is a transient torque; roll and pitch
    // stay balanced.
    assert!(
        peak(&uneven, idx::PSI) > 1e-4,
        "{}",
        peak(&uneven, idx::PSI)
    );
    assert_eq!(peak(&uneven, idx::PHI), 0.0);
    assert_eq!(peak(&uneven, idx::THETA), 0.0);
    // Rotors 1 and 2 faster than 3 and 4: a tilt, and no yaw.
    assert!(peak(&side, idx::PHI) > 3e-5, "{}", peak(&side, idx::PHI));
    assert!(
        peak(&side, idx::THETA) > 3e-5,
        "{}",
        peak(&side, idx::THETA)
    );
    assert!(peak(&side, idx::PSI) < 1e-10, "{}", peak(&side, idx::PSI));
}

fn study(motor_tau_pct: f64) -> MonteCarlo {
    let mut sc = with_motor(Tau::uniform(0.03));
    sc.duration = 2.0;
    let mut mc = MonteCarlo::new(
        4,
        20.0,
        11,
        vec![Variant {
            name: "lagged".into(),
            scenario: sc,
        }],
    );
    mc.wind = 0.3;
    mc.motor_tau_pct = motor_tau_pct;
    mc
}

#[test]
fn a_study_without_the_tau_draw_flies_what_it_flew_before() {
    let (plain, drawn) = (study(0.0), study(30.0));
    plain.validate().expect("valid");
    drawn.validate().expect("valid");
    // The default writes no new key: the same JSON, so the same fingerprint.
    let text = serde_json::to_string(&plain).expect("json");
    assert!(!text.contains("motor_tau"), "{text}");
    let old: MonteCarlo = serde_json::from_str(&text).expect("reads back");
    assert_eq!(old, plain);
    assert_eq!(
        Spec::MonteCarlo(plain.clone()).param_columns(),
        PARAM_COLUMNS
    );
    let cols = Spec::MonteCarlo(drawn.clone()).param_columns();
    assert_eq!(cols[..PARAM_COLUMNS.len()], PARAM_COLUMNS);
    assert_eq!(cols[PARAM_COLUMNS.len()..], TAU_COLUMNS);
    for d in 0..plain.draws {
        let (a, b) = (plain.draw(d), drawn.draw(d));
        // The plant, wind and noise numbers are those of the study without τ.
        assert_eq!(
            (a.factors, a.wind, a.noise_seed),
            (b.factors, b.wind, b.noise_seed)
        );
        assert_eq!(a.tau_factors, [1.0; 4]);
        for f in b.tau_factors {
            assert!((0.7..=1.3).contains(&f) && f != 1.0, "draw {d}: {f}");
        }
        let (ja, jb) = (plain.job(d), drawn.job(d));
        let (sa, mut sb) = (ja.scenario.expect("ok"), jb.scenario.expect("ok"));
        let tau = sb.mixer.motor.expect("motor").tau;
        for (i, t) in tau.0.iter().enumerate() {
            assert_eq!(*t, 0.03 * b.tau_factors[i], "draw {d} rotor {i}");
        }
        assert_eq!(jb.params[PARAM_COLUMNS.len()..], tau.0);
        assert_eq!(ja.params[..], jb.params[..PARAM_COLUMNS.len()]);
        // Without the τ draw the plant is the same: set τ back and the
        // scenarios are one.
        sb.mixer.motor = sa.mixer.motor;
        assert_eq!(sa, sb);
    }
    // A drawn τ changes what is flown.
    let (ra, rb) = (
        run_one(&Spec::MonteCarlo(plain), 0).expect("row"),
        run_one(&Spec::MonteCarlo(drawn), 0).expect("row"),
    );
    assert_ne!(ra.metrics, rb.metrics);
}

#[test]
fn a_tau_draw_needs_motors_and_a_spread_in_range() {
    let mut mc = study(10.0);
    mc.variants[0].scenario.mixer.motor = None;
    let (what, why) = mc.validate().expect_err("no motor");
    assert_eq!(what, "motor-tau-spread");
    assert!(why.contains("mixer.motor"), "{why}");
    for bad in [-1.0, 95.0, f64::NAN] {
        let (what, _) = study(bad).validate().expect_err("out of range");
        assert_eq!(what, "motor-tau-spread");
    }
}
