//! The plotted quantities of a recorded run: each one's name, title, axis
//! label with its unit, where in a [`Sample`] it is read and its setpoint if
//! it has one. One catalogue for every face that draws a trajectory (the
//! report's figures, the lab's plots), as `table` is for the metrics and `csv`
//! for the columns, so a quantity has one label and one reading everywhere.
//!
//! Owns the catalogue only; imports `sim::Sample` and `state::idx`, no UI type.

use crate::sim::Sample;
use crate::state::idx;

/// Where a quantity is read in a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// State `i` of the 12 (`state::idx`).
    State(usize),
    /// The commanded input u(i+1).
    Input(usize),
    /// The sliding variable s(i+1).
    Surface(usize),
    /// The commanded ω² of rotor i+1.
    RotorSq(usize),
}

/// One quantity of the trajectory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quantity {
    /// Short ASCII name (the report's figure is `fig-{name}.svg`).
    pub name: &'static str,
    /// What a plot of it shows, in words.
    pub title: &'static str,
    /// The axis label: the symbol and its unit.
    pub label: &'static str,
    pub source: Source,
    /// The index of its setpoint in `Sample::r` (x, y, z, ψ), if it has one.
    pub setpoint: Option<usize>,
}

impl Quantity {
    /// Its value at a sample.
    pub fn value(&self, s: &Sample) -> f64 {
        match self.source {
            Source::State(i) => s.x[i],
            Source::Input(i) => s.u[i],
            Source::Surface(i) => s.s[i],
            Source::RotorSq(i) => s.omega_sq[i],
        }
    }

    /// Its setpoint at a sample, if it has one.
    pub fn reference(&self, s: &Sample) -> Option<f64> {
        self.setpoint.map(|i| s.r[i])
    }

    /// The state it is, if it is one: a run on sensors stores its estimate too.
    pub fn state(&self) -> Option<usize> {
        match self.source {
            Source::State(i) => Some(i),
            _ => None,
        }
    }
}

const fn tracked(
    name: &'static str,
    title: &'static str,
    label: &'static str,
    i: usize,
    r: usize,
) -> Quantity {
    Quantity {
        name,
        title,
        label,
        source: Source::State(i),
        setpoint: Some(r),
    }
}

const fn plain(
    name: &'static str,
    title: &'static str,
    label: &'static str,
    source: Source,
) -> Quantity {
    Quantity {
        name,
        title,
        label,
        source,
        setpoint: None,
    }
}

/// x, y, z and ψ, each against its setpoint.
pub const POSITION: &[Quantity] = &[
    tracked("x", "x against the reference", "x (m)", idx::X, 0),
    tracked("y", "y against the reference", "y (m)", idx::Y, 1),
    tracked("z", "z against the reference", "z (m)", idx::Z, 2),
    tracked("psi", "ψ against the reference", "ψ (rad)", idx::PSI, 3),
];

/// Roll and pitch.
pub const ATTITUDE: &[Quantity] = &[
    plain("phi", "roll φ", "φ (rad)", Source::State(idx::PHI)),
    plain("theta", "pitch θ", "θ (rad)", Source::State(idx::THETA)),
];

/// The linear velocities.
pub const VELOCITY: &[Quantity] = &[
    plain("vx", "velocity ẋ", "ẋ (m/s)", Source::State(idx::DX)),
    plain("vy", "velocity ẏ", "ẏ (m/s)", Source::State(idx::DY)),
    plain("vz", "velocity ż", "ż (m/s)", Source::State(idx::DZ)),
];

/// The angular rates.
pub const RATES: &[Quantity] = &[
    plain("dphi", "roll rate φ̇", "φ̇ (rad/s)", Source::State(idx::DPHI)),
    plain(
        "dtheta",
        "pitch rate θ̇",
        "θ̇ (rad/s)",
        Source::State(idx::DTHETA),
    ),
    plain("dpsi", "yaw rate ψ̇", "ψ̇ (rad/s)", Source::State(idx::DPSI)),
];

/// The commanded inputs u1…u4.
pub const INPUTS: &[Quantity] = &[
    plain("u1", "thrust u1 (commanded)", "u1 (N)", Source::Input(0)),
    plain("u2", "roll input u2 (commanded)", "u2", Source::Input(1)),
    plain("u3", "pitch input u3 (commanded)", "u3", Source::Input(2)),
    plain("u4", "yaw input u4 (commanded)", "u4", Source::Input(3)),
];

/// The sliding variables s1…s4.
pub const SURFACES: &[Quantity] = &[
    plain("s1", "sliding surface s1 (z)", "s1", Source::Surface(0)),
    plain("s2", "sliding surface s2 (ψ)", "s2", Source::Surface(1)),
    plain("s3", "sliding surface s3 (x–θ)", "s3", Source::Surface(2)),
    plain("s4", "sliding surface s4 (y–φ)", "s4", Source::Surface(3)),
];

/// The commanded rotor ω².
pub const ROTORS: &[Quantity] = &[
    plain(
        "w1sq",
        "rotor ω1² (commanded)",
        "ω1² (rad²/s²)",
        Source::RotorSq(0),
    ),
    plain("w2sq", "rotor ω2² (commanded)", "ω2²", Source::RotorSq(1)),
    plain("w3sq", "rotor ω3² (commanded)", "ω3²", Source::RotorSq(2)),
    plain("w4sq", "rotor ω4² (commanded)", "ω4²", Source::RotorSq(3)),
];

/// The groups the paper plots, in its order: position, attitude, velocity,
/// inputs, surfaces.
pub const PAPER: [&[Quantity]; 5] = [POSITION, ATTITUDE, VELOCITY, INPUTS, SURFACES];

/// Every quantity the paper plots, one after another.
pub fn paper() -> impl Iterator<Item = &'static Quantity> {
    PAPER.into_iter().flatten()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Sample {
        let mut s = Sample {
            t: 0.5,
            x: [0.0; 12],
            u: [10.0, 11.0, 12.0, 13.0],
            u_applied: [0.0; 4],
            s: [20.0, 21.0, 22.0, 23.0],
            c: [0.0; 8],
            r: [30.0, 31.0, 32.0, 33.0],
            omega_sq: [40.0, 41.0, 42.0, 43.0],
        };
        for (i, v) in s.x.iter_mut().enumerate() {
            *v = i as f64;
        }
        s
    }

    #[test]
    fn each_quantity_reads_its_own_field() {
        let s = sample();
        let q = &POSITION[1];
        assert_eq!((q.value(&s), q.reference(&s)), (idx::Y as f64, Some(31.0)));
        assert_eq!(ATTITUDE[1].value(&s), idx::THETA as f64);
        assert_eq!(RATES[2].value(&s), idx::DPSI as f64);
        assert_eq!(INPUTS[3].value(&s), 13.0);
        assert_eq!(SURFACES[2].value(&s), 22.0);
        assert_eq!(ROTORS[0].value(&s), 40.0);
        assert_eq!(INPUTS[0].reference(&s), None);
        assert_eq!(VELOCITY[0].state(), Some(idx::DX));
        assert_eq!(SURFACES[0].state(), None);
    }

    #[test]
    fn the_paper_plots_seventeen_quantities_with_distinct_names() {
        let names: Vec<&str> = paper().map(|q| q.name).collect();
        assert_eq!(names.len(), 17);
        let all = [
            POSITION, ATTITUDE, VELOCITY, RATES, INPUTS, SURFACES, ROTORS,
        ];
        let mut every: Vec<&str> = all.into_iter().flatten().map(|q| q.name).collect();
        let n = every.len();
        every.sort_unstable();
        every.dedup();
        assert_eq!(every.len(), n, "a name is used twice");
    }
}
