//! What the controller sees when the vehicle measures itself: an IMU, a
//! position sensor and the estimator that turns their reads into the 12
//! states the laws take. Absent from a scenario (`sensors` not given), the
//! controller sees the true state, as in the paper.
//!
//! Per simulation step k (t_k = k·dt), with the IMU every N_i steps (h = N_i·dt)
//! and fixes every N_f steps, L steps late:
//!
//! ```text
//! k mod N_i = 0:  read gyro, accel; attitude filter (attitude.rs);
//!                 a_w = R̂·accel − g·e_z;  Kalman prediction over h per axis (kalman.rs)
//! k mod N_f = 0:  a fix of (x, y, z, ψ) is taken (position.rs)
//! a fix taken at j = k − L arrives: innovations against the estimate of step j,
//!                 corrections carried to now; the heading corrected
//! estimate:       (φ̂, θ̂, ψ̂) of q̂, Euler rates of ω̂ at them, p̂ and v̂ of the filter
//! ```
//!
//! The estimate is held between IMU reads; the law samples it at its own period.

mod attitude;
pub mod frames;
mod imu;
mod kalman;
mod position;

pub use crate::loop_config::sensors as config;
pub use crate::loop_config::{
    AttitudeConfig, ImuConfig, KalmanConfig, PositionConfig, SensorsConfig,
};
pub use crate::scenario::sensor_checks::validate;

use crate::loop_config::grid::{delay_steps, whole_steps};
use crate::scenario::Scenario;
use crate::state::{N_STATES, State, idx};
use attitude::AttitudeFilter;
use frames::{Quat, euler_rates, unwrap_near};
use imu::Imu;
use kalman::{AxisFilter, AxisState};
use position::PositionSensor;
use serde::{Deserialize, Serialize};

/// How far the estimate was from the truth over a run (every step counts).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EstimationError {
    /// RMS of |p̂ − p|, m.
    pub rmse_position: f64,
    /// RMS of |v̂ − v|, m/s.
    pub rmse_velocity: f64,
    /// RMS of the roll and pitch errors, √((Δφ² + Δθ²)), rad.
    pub rmse_tilt: f64,
    /// RMS of the yaw error, rad.
    pub rmse_yaw: f64,
    /// Largest √(Δφ² + Δθ²) seen, rad.
    pub max_tilt: f64,
}

/// What the simulation loop asks of the path from the state to the law.
/// [`TrueState`] answers with constants, so its loop is the one before
/// sensors existed.
pub(crate) trait Measure {
    /// The estimate at step `k` of the true state `x`, or `None` when the
    /// law sees `x` itself.
    fn step(&mut self, k: u64, x: &State) -> Option<State>;
    /// The estimate of the last step, if there is one.
    fn estimate(&self) -> Option<&State>;
    /// The run's estimation errors, if there was an estimate.
    fn finish(&self) -> Option<EstimationError>;
}

/// The paper's measurement: the law sees the true state.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrueState;

impl Measure for TrueState {
    #[inline(always)]
    fn step(&mut self, _k: u64, _x: &State) -> Option<State> {
        None
    }
    #[inline(always)]
    fn estimate(&self) -> Option<&State> {
        None
    }
    #[inline(always)]
    fn finish(&self) -> Option<EstimationError> {
        None
    }
}

impl Measure for Estimator {
    fn step(&mut self, k: u64, x: &State) -> Option<State> {
        Some(Estimator::step(self, k, x))
    }
    fn estimate(&self) -> Option<&State> {
        Some(&self.estimate)
    }
    fn finish(&self) -> Option<EstimationError> {
        Some(Estimator::finish(self))
    }
}

/// The sensors and the estimator over one run.
#[derive(Clone, Debug)]
pub struct Estimator {
    imu: Imu,
    imu_every: u64,
    sensor: PositionSensor,
    fix_period: f64,
    k_yaw: f64,
    attitude: AttitudeFilter,
    filter: AxisFilter,
    axes: [AxisState; 3],
    /// Body rate of the last read, bias removed.
    rate: [f64; 3],
    /// Estimated (x, y, z, ψ) of the last L + 1 steps, by step mod (L + 1).
    history: Vec<[f64; 4]>,
    estimate: State,
    dt: f64,
    g: f64,
    sums: [f64; 4],
    max_tilt: f64,
    steps: u64,
}

impl Estimator {
    /// The estimator of a validated scenario, or `None` when the controller
    /// sees the true state.
    pub fn new(sc: &Scenario) -> Option<Self> {
        let c = sc.sensors.as_ref()?;
        let dt = sc.dt;
        let imu_every = whole_steps(1.0 / c.imu.rate, dt).unwrap_or(1);
        let fix_every = whole_steps(1.0 / c.position.rate, dt).unwrap_or(1);
        let latency = delay_steps(c.position.latency, dt);
        let x0 = &sc.initial;
        let q = Quat::from_euler(x0[idx::PHI], x0[idx::THETA], x0[idx::PSI]);
        let sp = c.position.sigma_position;
        let filter = AxisFilter::new(
            [sp * sp, 1e-4, 0.04],
            c.kalman.accel_psd,
            c.kalman.bias_psd,
            sp,
        );
        let axes = [idx::X, idx::Y, idx::Z].map(|i| [x0[i], x0[i + 1], 0.0]);
        let pose = [x0[idx::X], x0[idx::Y], x0[idx::Z], x0[idx::PSI]];
        Some(Self {
            imu: Imu::new(&c.imu, imu_every as f64 * dt, c.seed),
            imu_every,
            sensor: PositionSensor::new(&c.position, fix_every, latency, c.seed),
            fix_period: fix_every as f64 * dt,
            k_yaw: c.attitude.k_yaw,
            attitude: AttitudeFilter::new(q, &c.attitude),
            filter,
            axes,
            rate: [0.0; 3],
            history: vec![pose; latency as usize + 1],
            estimate: *x0,
            dt,
            g: sc.plant.g,
            sums: [0.0; 4],
            max_tilt: 0.0,
            steps: 0,
        })
    }

    /// The estimate at step `k` of the true state `x`: sensors read, filters
    /// advanced, late fixes applied.
    pub fn step(&mut self, k: u64, x: &State) -> State {
        if k.is_multiple_of(self.imu_every) {
            let read = self.imu.read(x, self.g);
            self.rate = self
                .attitude
                .update(&read.gyro, &read.accel, self.imu.period);
            // The first read has no interval behind it to predict over.
            if k > 0 {
                let f = self.attitude.q.rotate(&read.accel);
                let a = [f[0], f[1], f[2] - self.g];
                let h = self.imu.period;
                for (axis, ai) in self.axes.iter_mut().zip(a) {
                    AxisFilter::predict_state(axis, ai, h);
                }
                self.filter.predict_cov(h);
            }
        }
        let n = self.history.len() as u64;
        let psi_prev = self.estimate[idx::PSI];
        let mut e = self.attitude.q.to_euler();
        e[2] = unwrap_near(e[2], psi_prev);
        self.history[(k % n) as usize] = [self.axes[0][0], self.axes[1][0], self.axes[2][0], e[2]];
        if let Some(fix) = self.sensor.step(k, x) {
            self.apply_fix(k, fix.taken, &fix.pose);
            // The fix turned the heading: the angles again.
            e = self.attitude.q.to_euler();
            e[2] = unwrap_near(e[2], psi_prev);
        }
        self.estimate = self.assemble(e);
        self.accumulate(x);
        self.estimate
    }

    /// A fix taken at step `taken` arriving at `k`: its innovations against
    /// the estimate of that step, and the corrections carried to every step
    /// since (so that the next fix's innovation sees them too).
    fn apply_fix(&mut self, k: u64, taken: u64, z: &[f64; 4]) {
        let n = self.history.len() as u64;
        let then = self.history[(taken % n) as usize];
        let gain = self.filter.fix_gain();
        let age = (k - taken) as f64 * self.dt;
        for i in 0..3 {
            let nu = z[i] - then[i];
            let c = AxisFilter::correction(&gain, nu, age);
            for d in 0..3 {
                self.axes[i][d] += c[d];
            }
            // The position the correction adds at each step since the fix.
            let d0 = AxisFilter::correction(&gain, nu, 0.0);
            for j in taken..=k {
                let s = (j - taken) as f64 * self.dt;
                self.history[(j % n) as usize][i] += d0[0] + s * d0[1] - 0.5 * s * s * d0[2];
            }
        }
        let e_psi = unwrap_near(z[3] - then[3], 0.0);
        self.attitude.correct_yaw(e_psi, self.fix_period);
        let turned = self.k_yaw * self.fix_period * e_psi;
        for j in taken..=k {
            self.history[(j % n) as usize][3] += turned;
        }
    }

    /// The 12 states of the estimate, given the attitude's (φ̂, θ̂, ψ̂).
    fn assemble(&self, e: [f64; 3]) -> State {
        let psi = e[2];
        let rates = euler_rates(e[0], e[1], &self.rate);
        let mut s = [0.0; N_STATES];
        s[idx::PHI] = e[0];
        s[idx::DPHI] = rates[0];
        s[idx::THETA] = e[1];
        s[idx::DTHETA] = rates[1];
        s[idx::PSI] = psi;
        s[idx::DPSI] = rates[2];
        for (i, a) in [idx::X, idx::Y, idx::Z].into_iter().zip(&self.axes) {
            s[i] = a[0];
            s[i + 1] = a[1];
        }
        s
    }

    fn accumulate(&mut self, x: &State) {
        let e = &self.estimate;
        let d = |i: usize| (e[i] - x[i]) * (e[i] - x[i]);
        let sq = |is: [usize; 3]| d(is[0]) + d(is[1]) + d(is[2]);
        let tilt = d(idx::PHI) + d(idx::THETA);
        self.sums[0] += sq([idx::X, idx::Y, idx::Z]);
        self.sums[1] += sq([idx::DX, idx::DY, idx::DZ]);
        self.sums[2] += tilt;
        self.sums[3] += d(idx::PSI);
        self.max_tilt = self.max_tilt.max(libm::sqrt(tilt));
        self.steps += 1;
    }

    /// The run's estimation errors.
    pub fn finish(&self) -> EstimationError {
        let n = self.steps.max(1) as f64;
        let r = |s: f64| libm::sqrt(s / n);
        EstimationError {
            rmse_position: r(self.sums[0]),
            rmse_velocity: r(self.sums[1]),
            rmse_tilt: r(self.sums[2]),
            rmse_yaw: r(self.sums[3]),
            max_tilt: self.max_tilt,
        }
    }
}
