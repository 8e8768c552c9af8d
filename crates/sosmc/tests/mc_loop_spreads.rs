//! Monte Carlo spreads of the loop beyond τ: an extra computation delay drawn
//! per plant, and one factor per plant on the sensors' noises. Without them a
//! study's draws, rows and JSON are what they were.

use sosmc::Scenario;
use sosmc::batch::{Spec, Variant};
use sosmc::montecarlo::{DELAY_COLUMN, MonteCarlo, PARAM_COLUMNS, SENSOR_NOISE_COLUMN};
use sosmc::sensing::SensorsConfig;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn study(delay: f64, noise_pct: f64) -> MonteCarlo {
    let sc = Scenario {
        duration: 2.0,
        sensors: Some(SensorsConfig::default()),
        ..Default::default()
    };
    let mut mc = MonteCarlo::new(
        6,
        20.0,
        5,
        vec![Variant {
            name: "sensed".into(),
            scenario: sc,
        }],
    );
    mc.wind = 0.3;
    mc.delay_spread = delay;
    mc.sensor_noise_pct = noise_pct;
    mc
}

#[test]
fn without_the_spreads_a_study_is_as_before() {
    let (plain, drawn) = (study(0.0, 0.0), study(0.01, 50.0));
    plain.validate().expect("valid");
    drawn.validate().expect("valid");
    let text = serde_json::to_string(&plain).expect("json");
    assert!(
        !text.contains("delay_spread") && !text.contains("sensor_noise"),
        "{text}"
    );
    assert_eq!(
        Spec::MonteCarlo(plain.clone()).param_columns(),
        PARAM_COLUMNS
    );
    let cols = Spec::MonteCarlo(drawn.clone()).param_columns();
    assert_eq!(
        cols[PARAM_COLUMNS.len()..],
        [DELAY_COLUMN, SENSOR_NOISE_COLUMN]
    );
    for d in 0..plain.draws {
        let (a, b) = (plain.draw(d), drawn.draw(d));
        assert_eq!(
            (a.factors, a.wind, a.noise_seed, a.tau_factors),
            (b.factors, b.wind, b.noise_seed, b.tau_factors),
            "draw {d}"
        );
        assert_eq!((a.extra_delay, a.sensor_noise), (0.0, 1.0));
        let job = Spec::MonteCarlo(plain.clone()).job(d).expect("job");
        let sc = job.scenario.expect("valid");
        assert_eq!(sc.mixer.delay, 0.0);
        assert_eq!(sc.sensors, Some(SensorsConfig::default()));
    }
}

#[test]
fn each_plant_gets_its_delay_and_noise_factor() {
    let mc = study(0.01, 50.0);
    let spec = Spec::MonteCarlo(mc.clone());
    let base = SensorsConfig::default();
    let mut delays = Vec::new();
    for d in 0..mc.draws {
        let draw = mc.draw(d);
        assert!((0.0..0.01).contains(&draw.extra_delay), "{draw:?}");
        assert!((0.5..=1.5).contains(&draw.sensor_noise), "{draw:?}");
        let job = spec.job(d).expect("job");
        let n = PARAM_COLUMNS.len();
        assert_eq!(job.params[n], draw.extra_delay);
        assert_eq!(job.params[n + 1], draw.sensor_noise);
        let sc = job.scenario.expect("valid");
        assert_eq!(sc.mixer.delay, draw.extra_delay);
        let s = sc.sensors.expect("sensors");
        assert_eq!(s.imu.gyro_noise, base.imu.gyro_noise * draw.sensor_noise);
        assert_eq!(s.imu.accel_noise, base.imu.accel_noise * draw.sensor_noise);
        assert_eq!(
            s.position.sigma_position,
            base.position.sigma_position * draw.sensor_noise
        );
        assert_eq!(
            s.position.sigma_yaw,
            base.position.sigma_yaw * draw.sensor_noise
        );
        delays.push(draw.extra_delay);
    }
    delays.sort_by(f64::total_cmp);
    delays.dedup();
    assert_eq!(delays.len(), mc.draws, "every plant its own delay");
    let rows = sosmc::batch::run_serial(&spec, 0..spec.len());
    assert!(
        rows.iter().all(|r| r.status == sosmc::batch::Status::Ok),
        "{rows:?}"
    );
}

#[test]
fn bad_spreads_are_refused_by_name() {
    let e = study(-0.01, 0.0).validate().expect_err("negative");
    assert_eq!(e.0, "delay-spread");
    let e = study(2.0, 0.0).validate().expect_err("too long");
    assert_eq!(e.0, "delay-spread");
    let e = study(0.0, 95.0).validate().expect_err("too wide");
    assert_eq!(e.0, "sensor-noise-spread");
    let mut mc = study(0.0, 20.0);
    mc.variants[0].scenario.sensors = None;
    let e = mc.validate().expect_err("no sensors");
    assert_eq!(e.0, "sensor-noise-spread");
    assert!(e.1.contains("no sensors"), "{}", e.1);
}

/// The control period's spread: each plant's period is the scenario's k
/// steps times its factor, rounded to whole steps, never below one step or
/// down to the jitter; the other draws stay as they were.
#[test]
fn each_plant_gets_a_whole_step_control_period() {
    use sosmc::montecarlo::CONTROL_PERIOD_COLUMN;
    let mut plain = study(0.0, 0.0);
    plain.variants[0].scenario.mixer.control_period = Some(0.004);
    let mut mc = plain.clone();
    mc.control_period_pct = 60.0;
    mc.validate().expect("valid");
    assert!(
        !serde_json::to_string(&plain)
            .expect("json")
            .contains("control_period_pct")
    );
    let cols = Spec::MonteCarlo(mc.clone()).param_columns();
    assert_eq!(cols[PARAM_COLUMNS.len()..], [CONTROL_PERIOD_COLUMN]);
    let spec = Spec::MonteCarlo(mc.clone());
    let mut steps = Vec::new();
    for d in 0..mc.draws {
        let (a, b) = (plain.draw(d), mc.draw(d));
        assert_eq!(
            (
                a.factors,
                a.wind,
                a.noise_seed,
                a.extra_delay,
                a.sensor_noise
            ),
            (
                b.factors,
                b.wind,
                b.noise_seed,
                b.extra_delay,
                b.sensor_noise
            ),
            "draw {d}"
        );
        assert_eq!(a.period_factor, 1.0);
        assert!((0.4..=1.6).contains(&b.period_factor), "{b:?}");
        let job = spec.job(d).expect("job");
        let sc = job.scenario.expect("valid");
        let t = sc.mixer.control_period.expect("sampled");
        let k = t / sc.dt;
        // Whole steps, the rounding of 4·f, at least one.
        let want = (4.0 * b.period_factor).round().max(1.0);
        assert_eq!(k.round(), want, "draw {d}: {t}");
        assert!((k - k.round()).abs() < 1e-9, "draw {d}: {t}");
        assert_eq!(job.params[PARAM_COLUMNS.len()], t);
        sc.validate().expect("the drawn loop is valid");
        steps.push(want as u32);
    }
    steps.sort_unstable();
    steps.dedup();
    assert!(steps.len() > 1, "the periods differ: {steps:?}");
    // With a jitter of 2.5 ms the period stays above it: 3 steps at least.
    let mut jittered = mc.clone();
    jittered.variants[0].scenario.mixer.jitter = 0.0025;
    jittered.validate().expect("valid");
    let spec = Spec::MonteCarlo(jittered.clone());
    for d in 0..jittered.draws {
        let sc = spec.job(d).expect("job").scenario.expect("valid");
        let t = sc.mixer.control_period.expect("sampled");
        assert!(t >= 0.003 - 1e-12, "draw {d}: {t}");
        sc.validate().expect("valid with its jitter");
    }
    let rows = sosmc::batch::run_serial(&spec, 0..spec.len());
    assert!(
        rows.iter().all(|r| r.status == sosmc::batch::Status::Ok),
        "{rows:?}"
    );
    // Refusals by name: too wide, and a law run every step.
    let mut wide = mc.clone();
    wide.control_period_pct = 95.0;
    assert_eq!(
        wide.validate().expect_err("too wide").0,
        "control-rate-spread"
    );
    let mut every = mc;
    every.variants[0].scenario.mixer.control_period = None;
    let e = every.validate().expect_err("no period");
    assert_eq!(e.0, "control-rate-spread");
    assert!(e.1.contains("--control-rate"), "{}", e.1);
}
