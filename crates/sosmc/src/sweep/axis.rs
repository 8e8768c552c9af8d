//! A sweep's axes: which design or loop parameter, and its evenly spaced values.

use serde::{Deserialize, Serialize};
use std::fmt;

use super::MAX_COUNT;

/// A design parameter of the x–θ polynomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// The real pole r.
    Real,
    /// The pair's real part, −ζωn.
    Re,
    /// The pair's imaginary part, ωn√(1 − ζ²) (≥ 0).
    Im,
    /// The pair's damping ratio ζ.
    Zeta,
    /// The pair's natural frequency ωn.
    Wn,
    /// The design's speed ω0 = p0^(1/3) (of the shape family).
    Omega0,
    /// The normalised shape's a2 = p2/ω0 in μ³ + a2μ² + a1μ + 1 (shape family).
    A2,
    /// The normalised shape's a1 = p1/ω0² (shape family).
    A1,
    /// The law's sampling rate, Hz: `mixer.control_period` = 1/rate (loop family).
    ControlRate,
    /// The computation delay, s: `mixer.delay` (loop family).
    Delay,
    /// The rotors' lag τ, s, the same for all four: `mixer.motor.tau` (loop family).
    MotorTau,
    /// The position fixes' latency, s: `sensors.position.latency` (loop family;
    /// the default sensors if the base has none).
    FixLatency,
    /// The IMU's noise densities as a multiple of the defaults (gyro and
    /// accelerometer together): `sensors.imu.gyro_noise`, `.accel_noise` (loop family).
    ImuNoise,
}

/// Which way a sweep writes its designs: as poles (`real` and two of the
/// pair's `re`, `im`, `zeta`, `wn`) or as speed and shape (`omega0`, `a2`,
/// `a1`, λ³ + a2ω0 λ² + a1ω0² λ + ω0³), or the loop around the base's own
/// design (`control_rate`, `delay`, `motor_tau`). A sweep's axes and holds
/// are all of one family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    Poles,
    Shape,
    Loop,
}

impl Param {
    pub const ALL: [Param; 13] = [
        Param::Real,
        Param::Re,
        Param::Im,
        Param::Zeta,
        Param::Wn,
        Param::Omega0,
        Param::A2,
        Param::A1,
        Param::ControlRate,
        Param::Delay,
        Param::MotorTau,
        Param::FixLatency,
        Param::ImuNoise,
    ];

    /// The parameters of the x–θ polynomial (the poles and shape families).
    pub const DESIGN: [Param; 8] = [
        Param::Real,
        Param::Re,
        Param::Im,
        Param::Zeta,
        Param::Wn,
        Param::Omega0,
        Param::A2,
        Param::A1,
    ];

    /// The family the parameter belongs to.
    pub fn family(self) -> Family {
        match self {
            Param::Omega0 | Param::A2 | Param::A1 => Family::Shape,
            Param::ControlRate
            | Param::Delay
            | Param::MotorTau
            | Param::FixLatency
            | Param::ImuNoise => Family::Loop,
            _ => Family::Poles,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Param::Real => "real",
            Param::Re => "re",
            Param::Im => "im",
            Param::Zeta => "zeta",
            Param::Wn => "wn",
            Param::Omega0 => "omega0",
            Param::A2 => "a2",
            Param::A1 => "a1",
            Param::ControlRate => "control_rate",
            Param::Delay => "delay",
            Param::MotorTau => "motor_tau",
            Param::FixLatency => "fix_latency",
            Param::ImuNoise => "imu_noise",
        }
    }

    pub fn from_name(s: &str) -> Result<Param, String> {
        Param::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown axis `{s}` (one of: real, re, im, zeta, wn, omega0, a2, a1, \
                     control_rate, delay, motor_tau, fix_latency, imu_noise)"
                )
            })
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One axis: `count` values from `from` to `to` inclusive, evenly spaced
/// (either direction).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub param: Param,
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

impl Axis {
    /// Reads `NAME=FROM:TO:COUNT`.
    pub fn parse(s: &str) -> Result<Axis, String> {
        let (name, range) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}` is not NAME=FROM:TO:COUNT (e.g. real=-0.5:-3:8)"))?;
        let param = Param::from_name(name.trim())?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, count] = parts[..] else {
            return Err(format!("`{s}`: the range is FROM:TO:COUNT"));
        };
        let num = |t: &str| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{s}`: `{t}` is not a finite number"))
        };
        let count = count
            .trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}`: the count `{count}` is not a whole number"))?;
        let a = Axis {
            param,
            from: num(from)?,
            to: num(to)?,
            count,
        };
        a.validate().map_err(|e| format!("`{s}`: {e}"))?;
        Ok(a)
    }

    pub fn validate(&self) -> Result<(), String> {
        if self.count == 0 || self.count > MAX_COUNT {
            return Err(format!(
                "the count must be 1..={MAX_COUNT}, got {}",
                self.count
            ));
        }
        if !(self.from.is_finite() && self.to.is_finite()) {
            return Err("the range must be finite".into());
        }
        if self.count > 1 && self.from == self.to {
            return Err(format!(
                "FROM = TO = {} with {} cells: give two different ends, or a count of 1",
                self.from, self.count
            ));
        }
        Ok(())
    }

    /// The i-th value (i < count); the last is exactly `to`.
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            return self.from;
        }
        if i + 1 == self.count {
            return self.to;
        }
        self.from + (self.to - self.from) * i as f64 / (self.count - 1) as f64
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }
}
