//! The Loop section: how far the lab's loop is from the paper's ideal one.
//! The control rate (the law sampled every k integration steps, its output
//! held in between), a computation delay, and motors with a first-order lag
//! on rotor speed (`mixer.control_period`, `mixer.delay`, `mixer.motor`,
//! shared by A and B). Below them, the sensors and the estimator
//! (`sensors`): the law on the estimate of an IMU and late position fixes
//! instead of the true state. Everything off is the paper's loop, bit for bit.
//!
//! As the integration section does, a choice the core's validation refuses
//! is not taken and its message stays under the section until one is: the
//! rules (a whole number of steps, RK4 for motors, no per-stage control with
//! a sampled loop) are stated once, in the core.

use super::field::NumRow;
use egui::{Id, Ui};
use sosmc::Scenario;
use sosmc::actuation::MotorConfig;
use sosmc::sensing::{ImuConfig, SensorsConfig};

/// Control every k integration steps, the choices offered.
const EVERY: [u32; 7] = [1, 2, 4, 5, 8, 10, 20];

fn refusal_id() -> Id {
    Id::unique("sosmc_loop_refusal")
}

/// k of the scenario's control period (1: every step, the ideal loop).
fn every_of(sc: &Scenario) -> u32 {
    sc.mixer
        .control_period
        .map_or(1, |p| (p / sc.dt).round().max(1.0) as u32)
}

fn rate_label(k: u32, dt: f64) -> String {
    let hz = 1.0 / (f64::from(k) * dt);
    if k == 1 {
        format!("{} Hz (every step)", sosmc::table::short(hz))
    } else {
        format!("{} Hz (every {k} steps)", sosmc::table::short(hz))
    }
}

/// The section. Returns true when the scenario changed.
pub fn loop_ui(ui: &mut Ui, sc: &mut Scenario) -> bool {
    let mut cand = sc.clone();
    rate_ui(ui, sc, &mut cand);
    delay_ui(ui, sc, &mut cand);
    motors_ui(ui, sc, &mut cand);
    sensors_ui(ui, sc, &mut cand);
    super::scenario::take_if_valid(ui, refusal_id(), sc, cand)
}

/// The control rate (the law every k steps) and, when sampled, its release
/// jitter, into `cand`.
fn rate_ui(ui: &mut Ui, sc: &Scenario, cand: &mut Scenario) {
    let mut every = every_of(sc);
    ui.horizontal(|ui| {
        let label = ui.label("control rate");
        egui::ComboBox::from_id_salt("control_rate")
            .selected_text(rate_label(every, sc.dt))
            .show_ui(ui, |ui| {
                for k in EVERY {
                    ui.selectable_value(&mut every, k, rate_label(k, sc.dt));
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(
                "the law sampled every k integration steps, its output held (zero-order \
                 hold) in between; every step is the paper's loop",
            );
    });
    if every != every_of(sc) {
        cand.mixer.control_period = (every > 1).then(|| f64::from(every) * sc.dt);
        // A jitter as long as the new period would be refused: it goes.
        if cand.mixer.jitter >= f64::from(every) * sc.dt {
            cand.mixer.jitter = 0.0;
        }
    }
    if every > 1 {
        let mut jitter_ms = sc.mixer.jitter * 1e3;
        let period_ms = f64::from(every) * sc.dt * 1e3;
        if ui
            .add(
                NumRow::new("sample jitter", &mut jitter_ms)
                    .label("jitter")
                    .range(0.0..=period_ms)
                    .accept(0.0..=1e6)
                    .digits(3)
                    .tip("ms, each sample released late by up to this, uniformly (on the step grid; 0: none)"),
            )
            .changed()
        {
            cand.mixer.jitter = jitter_ms * 1e-3;
        }
    } else if sc.mixer.jitter != 0.0 {
        // Back to every step: a jitter has no period to live in.
        cand.mixer.jitter = 0.0;
    }
}

/// The computation delay, into `cand`.
fn delay_ui(ui: &mut Ui, sc: &Scenario, cand: &mut Scenario) {
    let mut delay_ms = sc.mixer.delay * 1e3;
    if ui
        .add(
            NumRow::new("computation delay", &mut delay_ms)
                .label("delay")
                .range(0.0..=20.0)
                .accept(0.0..=1e6)
                .digits(3)
                .tip("ms from the sample to the output's use (0: none)"),
        )
        .changed()
    {
        cand.mixer.delay = delay_ms * 1e-3;
    }
}

/// The motors' lag (τ, one for all four) and their limits, into `cand`.
fn motors_ui(ui: &mut Ui, sc: &Scenario, cand: &mut Scenario) {
    let mut motors = sc.mixer.motor.is_some();
    ui.checkbox(&mut motors, "motors with a lag").on_hover_text(
        "first-order lag on rotor speed: the mixer's ω² is what each motor is asked for, \
             thrust and torques follow the speed it delivers (RK4 only)",
    );
    if motors != sc.mixer.motor.is_some() {
        cand.mixer.motor = motors.then(|| MotorConfig::lag(0.02));
    }
    if let (true, Some(m)) = (motors, sc.mixer.motor) {
        // A τ per rotor shows as its mean; an edit sets all four.
        let mut tau_ms = m.tau.common().unwrap_or_else(|| m.tau.mean()) * 1e3;
        if m.tau.common().is_none() {
            ui.label(format!(
                "per rotor τ = {} s (the row edits all four)",
                m.tau
            ));
        }
        if ui
            .add(
                NumRow::new("motor τ", &mut tau_ms)
                    .label("τ")
                    .range(1.0..=100.0)
                    .accept(1e-3..=1e6)
                    .tip("ms, the time constant of the rotor-speed lag"),
            )
            .changed()
        {
            cand.mixer.motor = Some(MotorConfig {
                tau: (tau_ms * 1e-3).into(),
                ..m
            });
        }
        let limited = limits_ui(ui, sc, m);
        if limited != m {
            // Taken with the τ row's edit, if both changed in one frame.
            let tau = cand.mixer.motor.map_or(m.tau, |c| c.tau);
            cand.mixer.motor = Some(MotorConfig { tau, ..limited });
        }
    }
}

/// The motors' limits: a speed range [ω_min, ω_max] (a demand outside it
/// asks for the nearer end, ω² < 0 included) and a slew limit |ω̇| ≤ r
/// (`mixer.motor.omega_min`, `omega_max`, `slew`). Each is off by default;
/// switched on it starts from the scenario's hover speed
/// ω_h = √(m·g/(4b)) of the plant: the range [0, 2·ω_h] (four times the
/// hover thrust) and r = 10·ω_h per second (rest to hover in 0.1 s), so the
/// first look at a limit is one that binds in manoeuvres and not at hover.
/// Returns the motor with the rows' values; the core's validation
/// (min ≤ max, r > 0) decides whether the scenario takes it.
fn limits_ui(ui: &mut Ui, sc: &Scenario, m: MotorConfig) -> MotorConfig {
    let hover = sc.plant.hover_omega_sq().max(0.0).sqrt();
    let next = speed_limits_ui(ui, m, hover);
    slew_limit_ui(ui, m, next, hover)
}

/// The speed range's switch and its two rows ([`limits_ui`]): `m` with
/// `omega_min` and `omega_max` as the rows leave them.
fn speed_limits_ui(ui: &mut Ui, m: MotorConfig, hover: f64) -> MotorConfig {
    let mut next = m;
    let mut speed = m.omega_min.is_some() || m.omega_max.is_some();
    ui.checkbox(&mut speed, "rotor speed limits").on_hover_text(
        "the speed a motor is asked for stays in [ω min, ω max]: a demand outside it \
         (ω² < 0 included) gets the nearer end",
    );
    if speed != (m.omega_min.is_some() || m.omega_max.is_some()) {
        next.omega_min = speed.then_some(0.0);
        next.omega_max = speed.then_some(round3(2.0 * hover));
    }
    if speed && (m.omega_min.is_some() || m.omega_max.is_some()) {
        let top = 5.0 * hover;
        let mut lo = m.omega_min.unwrap_or(0.0);
        if ui
            .add(
                NumRow::new("rotor ω min", &mut lo)
                    .label("ω min")
                    .range(0.0..=top)
                    .accept(0.0..=1e9)
                    .digits(4)
                    .tip("rad/s, the lowest speed a motor is asked for"),
            )
            .changed()
        {
            next.omega_min = Some(lo);
        }
        let mut hi = m.omega_max.unwrap_or(top);
        let tip_max = format!(
            "rad/s, the highest speed a motor is asked for (hover: {})",
            sosmc::table::short(hover)
        );
        if ui
            .add(
                NumRow::new("rotor ω max", &mut hi)
                    .label("ω max")
                    .range(0.0..=top)
                    .accept(0.0..=1e9)
                    .digits(4)
                    .tip(&tip_max),
            )
            .changed()
        {
            next.omega_max = Some(hi);
        }
    }
    next
}

/// The slew limit's switch and its row ([`limits_ui`]): `next` with the
/// `slew` the row leaves, read from the motor as it was drawn, `m`.
fn slew_limit_ui(ui: &mut Ui, m: MotorConfig, mut next: MotorConfig, hover: f64) -> MotorConfig {
    let mut slew = m.slew.is_some();
    ui.checkbox(&mut slew, "rotor slew limit")
        .on_hover_text("the rotor's acceleration is at most r: ω̇ = clamp((ω_d − ω)/τ, −r, r)");
    if slew != m.slew.is_some() {
        next.slew = slew.then_some(round3(10.0 * hover));
    }
    if let (true, Some(r)) = (slew, m.slew) {
        let mut r = r;
        if ui
            .add(
                NumRow::new("rotor slew", &mut r)
                    .label("slew r")
                    .range(0.01..=100.0 * hover.max(0.01))
                    .accept(1e-9..=1e12)
                    .digits(4)
                    .tip("rad/s², the largest |dω/dt| of a rotor"),
            )
            .changed()
        {
            next.slew = Some(r);
        }
    }
    next
}

/// `x` to three significant digits, so a default shows as typed.
fn round3(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(2 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// Position-fix rates offered, Hz.
const FIX_RATES: [f64; 5] = [20.0, 50.0, 100.0, 200.0, 500.0];

/// The sensors' rows: the law on the estimate of an IMU and late position
/// fixes (`sensors`), or on the true state.
fn sensors_ui(ui: &mut Ui, sc: &Scenario, cand: &mut Scenario) {
    let mut on = sc.sensors.is_some();
    ui.checkbox(&mut on, "sensors and estimator").on_hover_text(
        "the law sees an estimate, not the true state: a 1 kHz IMU (gyro and \
         accelerometer noise and bias walk) and late position and yaw fixes, through a \
         Mahony attitude filter and a Kalman filter of position, velocity and \
         accelerometer bias; dashed lines in the plots are the estimate",
    );
    if on != sc.sensors.is_some() {
        cand.sensors = on.then(SensorsConfig::default);
    }
    let Some(cur) = sc.sensors.filter(|_| on) else {
        return;
    };
    let mut next = cur;
    fix_rows_ui(ui, &cur, &mut next);
    imu_noise_ui(ui, &cur, &mut next);
    if next != cur {
        cand.sensors = Some(next);
    }
}

/// The position fixes' rows ([`sensors_ui`]): their rate, latency and noise,
/// read from `cur` and written into `next`.
fn fix_rows_ui(ui: &mut Ui, cur: &SensorsConfig, next: &mut SensorsConfig) {
    ui.horizontal(|ui| {
        let label = ui.label("fixes");
        egui::ComboBox::from_id_salt("fix_rate")
            .selected_text(format!("{} Hz", sosmc::table::short(cur.position.rate)))
            .show_ui(ui, |ui| {
                for hz in FIX_RATES {
                    ui.selectable_value(
                        &mut next.position.rate,
                        hz,
                        format!("{} Hz", sosmc::table::short(hz)),
                    );
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text("position and yaw fixes per second (motion capture, GNSS-like)");
    });
    let mut latency_ms = cur.position.latency * 1e3;
    if ui
        .add(
            NumRow::new("fix latency", &mut latency_ms)
                .label("latency")
                .range(0.0..=100.0)
                .accept(0.0..=1e3)
                .digits(3)
                .tip("ms from taking a fix to its arrival at the estimator"),
        )
        .changed()
    {
        next.position.latency = latency_ms * 1e-3;
    }
    let mut sigma_mm = cur.position.sigma_position * 1e3;
    if ui
        .add(
            NumRow::new("fix σ", &mut sigma_mm)
                .label("σ fix")
                .range(0.0..=50.0)
                .accept(0.0..=1e6)
                .digits(3)
                .tip("mm, the noise of each position coordinate of a fix"),
        )
        .changed()
    {
        next.position.sigma_position = sigma_mm * 1e-3;
    }
}

/// The IMU's noise row ([`sensors_ui`]), read from `cur` and written into `next`.
fn imu_noise_ui(ui: &mut Ui, cur: &SensorsConfig, next: &mut SensorsConfig) {
    // The IMU's noise as a multiple of the defaults (a BMI088's datasheet densities).
    let base = ImuConfig::default();
    let mut scale = cur.imu.gyro_noise / base.gyro_noise;
    if ui
        .add(
            NumRow::new("IMU noise", &mut scale)
                .label("IMU ×")
                .range(0.0..=100.0)
                .accept(0.0..=1e6)
                .digits(3)
                .tip("gyro and accelerometer noise densities, × the BMI088's (vibration raises them)"),
        )
        .changed()
    {
        next.imu.gyro_noise = base.gyro_noise * scale;
        next.imu.accel_noise = base.accel_noise * scale;
    }
}
