//! The step grid t_k = k·dt that the loop's times are set on: a time read as
//! a whole number of steps (a period, a sensor's interval), a delay rounded up
//! to whole steps. Shared by the scenario's checks and by the loop and the
//! sensors that run on it (`crate::actuation::timing` has the rest).

/// Relative tolerance when a time is read as a whole number of steps.
pub const GRID_TOL: f64 = 1e-9;

/// Steps in `t` seconds, if `t` is a whole number (≥ 1) of steps of `dt`.
pub fn whole_steps(t: f64, dt: f64) -> Option<u64> {
    let r = t / dt;
    let n = libm::round(r);
    (n >= 1.0 && (r - n).abs() <= GRID_TOL * n).then_some(n as u64)
}

/// The delay in steps, rounded up (module doc).
pub fn delay_steps(delay: f64, dt: f64) -> u64 {
    let r = delay / dt;
    libm::ceil(r - GRID_TOL * r.max(1.0)).max(0.0) as u64
}
