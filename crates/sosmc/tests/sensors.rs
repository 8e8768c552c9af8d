//! The sensors and the estimator (`sensors`): absent, nothing changes; present,
//! the law flies on an estimate whose errors behave as the filters' design says.

use sosmc::sensing::SensorsConfig;
use sosmc::{RunOptions, Scenario, SimResult, run_with};

fn with_sensors(duration: f64, edit: impl FnOnce(&mut SensorsConfig)) -> Scenario {
    let mut s = SensorsConfig::default();
    edit(&mut s);
    Scenario {
        duration,
        sensors: Some(s),
        ..Default::default()
    }
}

fn fly(sc: &Scenario) -> SimResult {
    run_with(sc, RunOptions { checksum: true }).expect("valid scenario")
}

fn quiet(s: &mut SensorsConfig) {
    s.imu.gyro_noise = 0.0;
    s.imu.gyro_bias_walk = 0.0;
    s.imu.accel_noise = 0.0;
    s.imu.accel_bias_walk = 0.0;
    s.position.sigma_position = 0.0;
    s.position.sigma_yaw = 0.0;
    s.position.latency = 0.0;
}

#[test]
fn without_sensors_the_paper_run_is_untouched() {
    let r = fly(&Scenario::default());
    assert_eq!(r.checksum, Some(0x05b3_ecac_beca_dd85));
    assert!(r.estimated.is_empty() && r.estimation.is_none());
    let json = serde_json::to_string(&r).expect("serialises");
    assert!(
        !json.contains("\"estimated\"") && !json.contains("\"estimation\""),
        "{json:.200}"
    );
}

/// Noiseless sensors: what is left is the filters' own error (the
/// accelerometer's pull towards level in accelerated flight), small beside
/// the tracking error, and the flight barely moves.
#[test]
fn noiseless_sensors_estimate_the_state_closely() {
    let ideal = fly(&Scenario::default());
    let r = fly(&with_sensors(50.0, quiet));
    let e = r.estimation.expect("estimated");
    println!("{e:?} rmse {:?}", r.metrics.rmse);
    assert!(e.rmse_position < 1e-3, "{e:?}");
    assert!(e.rmse_tilt < 5e-3, "{e:?}");
    for (a, b) in [
        (r.metrics.rmse.x, ideal.metrics.rmse.x),
        (r.metrics.rmse.y, ideal.metrics.rmse.y),
    ] {
        assert!((a - b).abs() < 0.05 * b, "{a} against the ideal {b}");
    }
}

/// A gyro's turn-on bias leaves a standing tilt error of bias/k_p in the
/// complementary filter (k_i = 0); Mahony's integral term removes it.
#[test]
fn the_integral_term_removes_a_gyro_bias() {
    let biased = |ki: f64| {
        with_sensors(50.0, |s| {
            s.imu.gyro_bias = [0.02, -0.02, 0.0];
            s.attitude.ki = ki;
        })
    };
    let plain = fly(&biased(0.0)).estimation.expect("estimated");
    let mahony = fly(&biased(0.05)).estimation.expect("estimated");
    println!("plain {plain:?}\nmahony {mahony:?}");
    assert!(plain.rmse_tilt > 0.05, "{plain:?}");
    assert!(mahony.rmse_tilt < 0.4 * plain.rmse_tilt, "{mahony:?}");
}

/// A vertical accelerometer bias is the Kalman filter's third state: the
/// position estimate stays within millimetres and the flight within a few per
/// cent. A horizontal one is read by the attitude filter as a tilt: the
/// estimate leans by b/g (the filter cannot tell the two apart, which is why
/// flight controllers calibrate the accelerometer at rest).
#[test]
fn an_accelerometer_bias_is_absorbed_or_read_as_tilt() {
    let clean = fly(&with_sensors(50.0, |_| {}));
    let r = fly(&with_sensors(50.0, |s| s.imu.accel_bias = [0.0, 0.0, 0.3]));
    let e = r.estimation.expect("estimated");
    assert!(e.rmse_position < 5e-3, "{e:?}");
    assert!((r.metrics.rmse.z - clean.metrics.rmse.z).abs() < 0.05 * clean.metrics.rmse.z);
    assert!((r.metrics.rmse.x - clean.metrics.rmse.x).abs() < 0.05 * clean.metrics.rmse.x);
    let r = fly(&with_sensors(50.0, |s| s.imu.accel_bias = [0.2, -0.2, 0.0]));
    let e = r.estimation.expect("estimated");
    let lean = libm::atan(libm::sqrt(0.08) / 9.81);
    assert!(
        (e.rmse_tilt - lean).abs() < 0.25 * lean,
        "{e:?} against {lean}"
    );
}

/// Late fixes are compared with the estimate of their own time: 50 ms of
/// latency costs little, where comparing with the current estimate would
/// err by the distance flown in 50 ms (centimetres on this flight).
#[test]
fn late_fixes_are_compared_with_their_own_time() {
    let at = |latency: f64| {
        fly(&with_sensors(50.0, |s| s.position.latency = latency))
            .estimation
            .expect("estimated")
    };
    let (now, late) = (at(0.0), at(0.05));
    println!("now {now:?}\nlate {late:?}");
    assert!(
        late.rmse_position < 2.0 * now.rmse_position + 1e-3,
        "{late:?} {now:?}"
    );
}

#[test]
fn a_seed_repeats_and_another_differs() {
    let a = fly(&with_sensors(3.0, |s| s.seed = 5));
    let b = fly(&with_sensors(3.0, |s| s.seed = 5));
    let c = fly(&with_sensors(3.0, |s| s.seed = 6));
    assert_eq!(a.checksum, b.checksum);
    assert_eq!(a.estimated, b.estimated);
    assert_ne!(a.checksum, c.checksum);
}

/// One estimate per stored sample, also after a run recorded at every step
/// is thinned (`record::run_analysed`); the first is the initial state.
#[test]
fn estimates_are_stored_beside_the_samples() {
    let sc = with_sensors(2.0, |_| {});
    let r = fly(&sc);
    assert_eq!(r.estimated.len(), r.samples.len());
    // The first estimate is the initial state moved by one IMU read.
    let first = r.estimated[0];
    assert!(
        first
            .iter()
            .zip(&sc.initial)
            .all(|(a, b)| (a - b).abs() < 1e-2),
        "{first:?}"
    );
    let (thin, _) =
        sosmc::record::run_analysed(&sc, RunOptions::default()).expect("valid scenario");
    assert_eq!(thin.samples.len(), r.samples.len());
    assert_eq!(thin.estimated, r.estimated);
}

#[test]
fn bad_sensor_fields_are_refused_by_name() {
    let field = |sc: Scenario| match sc.validate() {
        Err(sosmc::ScenarioError::Invalid { field, problem }) => format!("{field}: {problem}"),
        other => panic!("refused as invalid: {other:?}"),
    };
    let e = field(with_sensors(1.0, |s| s.imu.rate = 300.0));
    assert!(
        e.starts_with("sensors.imu.rate:") && e.contains("whole number"),
        "{e}"
    );
    let e = field(with_sensors(1.0, |s| s.imu.rate = 2000.0));
    assert!(e.starts_with("sensors.imu.rate:"), "{e}");
    let e = field(with_sensors(1.0, |s| s.position.latency = 2.0));
    assert!(e.starts_with("sensors.position.latency:"), "{e}");
    let e = field(with_sensors(1.0, |s| s.position.sigma_position = f64::NAN));
    assert!(e.starts_with("sensors.position.sigma_position:"), "{e}");
    let e = field(with_sensors(1.0, |s| s.attitude.k_yaw = 500.0));
    assert!(e.starts_with("sensors.attitude.k_yaw:"), "{e}");
    let e = field(with_sensors(1.0, |s| s.kalman.accel_psd = 0.0));
    assert!(e.starts_with("sensors.kalman.accel_psd:"), "{e}");
    let mut sc = with_sensors(1.0, |_| {});
    sc.noise.sigma_angle = 0.01;
    assert!(field(sc).starts_with("noise:"));
    let text = r#"{"sensors": {"imu": {"rat": 100}}}"#;
    let e = Scenario::from_json(text)
        .expect_err("unknown field")
        .to_string();
    assert!(e.starts_with("sensors.imu"), "{e}");
    assert!(Scenario::from_json(r#"{"sensors": {}}"#).is_ok());
    let sc = with_sensors(1.0, |_| {});
    let e = sosmc::stepper::Stepper::new(&sc)
        .err()
        .map(|e| e.to_string());
    assert!(e.is_some_and(|e| e.starts_with("sensors:")));
}
