//! The loop's sweep axes (`control_rate`, `delay`, `motor_tau`, and the
//! sensors' `fix_latency`, `imu_noise`): each cell is
//! the single run with the field its axis names set, a line along one of them
//! flies the base elsewhere, values a scenario refuses are refused by axis.

use sosmc::actuation::{MotorConfig, Tau};
use sosmc::batch::{self, Spec, Status, Variant};
use sosmc::sweep::{Axis, LOOP_COLUMNS, PARAM_COLUMNS, Param, Sweep};
use sosmc::{Preset, Scenario};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn short() -> Scenario {
    let mut sc = Scenario::default().with_preset(Preset::S33);
    sc.duration = 4.0;
    sc
}

fn axis(s: &str) -> Axis {
    Axis::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn sweep(base: Scenario, x: &str, y: Option<&str>, hold: &[(Param, f64)]) -> Sweep {
    let x = axis(x);
    let y = y.map_or_else(|| Sweep::one_cell_y(&base, &x, hold), axis);
    let sw = Sweep {
        base,
        x,
        y,
        hold: hold.to_vec(),
    };
    sw.validate().unwrap_or_else(|e| panic!("{e:?}"));
    sw
}

/// The row of one run of `sc`, as a batch of one flies it.
fn single(sc: Scenario) -> batch::Row {
    batch::run_one(
        &Spec::List(vec![Variant {
            name: "sweep".into(),
            scenario: sc,
        }]),
        0,
    )
    .expect("one run")
}

#[test]
fn each_cell_is_the_run_with_its_fields_set() {
    let sw = sweep(
        short(),
        "delay=0:0.004:3",
        Some("control_rate=1000:250:2"),
        &[],
    );
    let spec = Spec::Sweep(Box::new(sw.clone()));
    assert_eq!(spec.len(), 6);
    for k in 0..spec.len() {
        let (ix, iy) = (k % 3, k / 3);
        let mut own = short();
        own.mixer.delay = [0.0, 0.002, 0.004][ix];
        // The field `--control-rate HZ` sets: 1/HZ (1 kHz is the base's own
        // rate, left as the ideal loop).
        if iy == 1 {
            own.mixer.control_period = Some(1.0 / 250.0);
        }
        let job = spec.job(k).expect("job");
        assert_eq!(job.scenario.as_ref().expect("valid"), &own, "cell {k}");
        let (row, want) = (batch::run_one(&spec, k).expect("row"), single(own));
        assert_eq!(row.status, Status::Ok, "cell {k}: {}", row.reason);
        assert_eq!(row.metrics, want.metrics, "cell {k}");
        let cols = spec.param_columns();
        assert_eq!(cols[PARAM_COLUMNS.len()..], LOOP_COLUMNS);
        let loop_params = &row.params[PARAM_COLUMNS.len()..];
        assert_eq!(loop_params[0], [1000.0, 250.0][iy], "cell {k} rate");
        assert_eq!(loop_params[1], [0.0, 0.002, 0.004][ix], "cell {k} delay");
        assert_eq!(loop_params[2], 0.0, "no motors: instant rotors");
    }
    // The design's columns are the base's: the loop changes no pole.
    let row = batch::run_one(&spec, 0).expect("row");
    let real = sosmc::sweep::Coords::of(&short().controller.placement.x_theta).real;
    assert_eq!(row.params[2], real);
}

#[test]
fn the_motor_tau_axis_sets_every_rotors_lag_and_keeps_its_limits() {
    let mut base = short();
    base.mixer.motor = Some(MotorConfig {
        slew: Some(400.0),
        ..MotorConfig::lag(0.01)
    });
    let sw = sweep(
        base.clone(),
        "motor_tau=0.02:0.05:2",
        None,
        &[(Param::Delay, 0.002)],
    );
    // A line along τ: the one-cell y is the base's control rate, left as it is.
    assert_eq!(sw.y.param, Param::ControlRate);
    let spec = Spec::Sweep(Box::new(sw));
    for (k, tau) in [(0, 0.02), (1, 0.05)] {
        let mut own = base.clone();
        own.mixer.delay = 0.002;
        own.mixer.motor = Some(MotorConfig {
            tau: Tau::uniform(tau),
            slew: Some(400.0),
            ..MotorConfig::lag(tau)
        });
        let job = spec.job(k).expect("job");
        assert_eq!(job.scenario.as_ref().expect("valid"), &own, "cell {k}");
        assert_eq!(job.params[PARAM_COLUMNS.len() + 2], tau);
        let (row, want) = (batch::run_one(&spec, k).expect("row"), single(own));
        assert_eq!(row.metrics, want.metrics, "cell {k}");
    }
    // Without motors the axis gives a lag without limits, as --motor-tau
    // does; its 0 is the base's instant rotors.
    let sw = sweep(short(), "motor_tau=0:0.03:2", None, &[]);
    let spec = Spec::Sweep(Box::new(sw));
    let sc = spec.job(1).expect("job").scenario.expect("valid");
    assert_eq!(sc.mixer.motor, Some(MotorConfig::lag(0.03)));
    assert_eq!(spec.job(0).expect("job").scenario.expect("valid"), short());
}

#[test]
fn a_line_at_the_bases_own_values_flies_the_base() {
    // x = the base's delay, y (one cell) = its rate: the ideal loop itself.
    let sw = sweep(short(), "delay=0:0:1", None, &[]);
    let job = Spec::Sweep(Box::new(sw)).job(0).expect("job");
    assert_eq!(job.scenario.expect("valid"), short());
}

#[test]
fn values_the_scenario_refuses_are_refused_by_axis() {
    let refused = |x: &str, y: &str, hold: &[(Param, f64)]| {
        Sweep {
            base: short(),
            x: axis(x),
            y: axis(y),
            hold: hold.to_vec(),
        }
        .validate()
        .expect_err(x)
    };
    let (what, why) = refused("delay=0:0.002:2", "control_rate=1000:300:2", &[]);
    assert_eq!(what, "y");
    assert!(
        why.contains("control_rate = 300") && why.contains("mixer.control_period"),
        "{why}"
    );
    let (what, why) = refused("delay=-0.001:0.002:2", "control_rate=1000:250:2", &[]);
    assert_eq!(what, "x");
    assert!(why.contains("mixer.delay"), "{why}");
    let (what, why) = refused(
        "delay=0:0.002:2",
        "control_rate=1000:250:2",
        &[(Param::MotorTau, -1.0)],
    );
    assert_eq!(what, "hold");
    assert!(why.contains("mixer.motor.tau"), "{why}");
    let (what, why) = refused("delay=0:0.002:2", "real=-1:-2:2", &[]);
    assert_eq!(what, "y");
    assert!(why.contains("different families"), "{why}");
}

#[test]
fn a_pole_sweep_keeps_its_columns() {
    let sw = sweep(short(), "real=-0.5:-1:2", None, &[]);
    assert_eq!(Spec::Sweep(Box::new(sw)).param_columns(), PARAM_COLUMNS);
}

/// The sensor axes: a cell is the run with the default sensors (a base has
/// none) and the axis's field set; the row carries both values.
#[test]
fn the_sensor_axes_set_latency_and_imu_noise() {
    use sosmc::sensing::{ImuConfig, SensorsConfig};
    let sw = sweep(
        short(),
        "fix_latency=0:0.02:2",
        Some("imu_noise=1:10:2"),
        &[],
    );
    let spec = Spec::Sweep(Box::new(sw));
    assert_eq!(spec.len(), 4);
    let base = ImuConfig::default();
    for k in 0..spec.len() {
        let (ix, iy) = (k % 2, k / 2);
        let mut s = SensorsConfig::default();
        s.position.latency = [0.0, 0.02][ix];
        s.imu.gyro_noise = [1.0, 10.0][iy] * base.gyro_noise;
        s.imu.accel_noise = [1.0, 10.0][iy] * base.accel_noise;
        let mut own = short();
        own.sensors = Some(s);
        let job = spec.job(k).expect("job");
        assert_eq!(job.scenario.as_ref().expect("valid"), &own, "cell {k}");
        let (row, want) = (batch::run_one(&spec, k).expect("row"), single(own));
        assert_eq!(row.status, Status::Ok, "cell {k}: {}", row.reason);
        assert_eq!(row.metrics, want.metrics, "cell {k}");
        let loop_params = &row.params[PARAM_COLUMNS.len()..];
        assert_eq!(loop_params[3], [0.0, 0.02][ix], "cell {k} latency");
        assert!(
            (loop_params[4] - [1.0, 10.0][iy]).abs() < 1e-12,
            "cell {k} noise"
        );
    }
    // A latency the sensors refuse is refused by its axis.
    let bad = Sweep {
        base: short(),
        x: axis("fix_latency=0:2:2"),
        y: axis("imu_noise=1:1:1"),
        hold: vec![],
    };
    let e = format!("{:?}", bad.validate().expect_err("2 s of latency"));
    assert!(e.contains("latency"), "{e}");
}
