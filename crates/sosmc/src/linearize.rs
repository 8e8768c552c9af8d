//! Realised closed-loop poles: the eigenvalues of the Jacobian of the whole
//! closed loop ẋ = f(x, u(x, z)), ż = g(x, z) at a hover point, by central
//! differences, for any [`Controller`]: the 12 plant states plus the
//! controller's own states z (a PID's integrals), so their modes are there too.
//!
//! With Table 1's gains each under-actuated channel of the SOSMC shows its
//! three designed poles (moved by drag unless placement is drag-aware) plus its
//! surface pole −(ε/Φ + n); z and ψ show −cz, −cψ and −(ε/Φ + n). Shown beside
//! the designed poles, they tell how far the paper's small-angle design is
//! from the loop.
//!
//! A linearisation means something only at an equilibrium: when the loop's
//! derivative at the hover point is not zero (the controller's model has the
//! wrong mass, a wind blows), [`RealisedPoles::at_equilibrium`] is false and
//! `residual` says how far off it is.

use crate::complex::Complex;
use crate::control::pid::Pid;
use crate::control::sosmc::Sosmc;
use crate::control::{ControlInput, Controller};
use crate::eigen::eigenvalues;
use crate::plant::{Wrench, derivative};
use crate::reference::RefSample;
use crate::scenario::{ControllerKind, Scenario, ScenarioError};
use crate::state::{N_STATES, State, Trig, idx};

/// Largest |derivative| at the operating point still called an equilibrium.
/// At a true hover it is rounding (below 1e-12); a 1 % mass error gives ~0.1 m/s².
pub const EQUILIBRIUM_TOL: f64 = 1e-6;

/// Realised poles of the scenario's own controller (`controller.kind`) at hover
/// on `pose` = (x, y, z, ψ), sorted by real part (slowest first).
///
/// The SOSMC's switching term ε·sat(s/Φ) is linear near s = 0 with slope ε/Φ;
/// with Φ = 0 (pure sign) it has no derivative, so the loop is linearised
/// without it and `switching_included` is false.
pub fn realised_poles(sc: &Scenario, pose: [f64; 4]) -> Result<RealisedPoles, ScenarioError> {
    sc.validate()?;
    let c = &sc.controller;
    match c.kind {
        ControllerKind::Sosmc => {
            let mut gains = c.gains;
            let switching = gains.boundary_layer > 0.0;
            if !switching {
                gains.eps = [0.0; 4];
            }
            let mut ctl = Sosmc::new(&c.model, gains, c.placement);
            linearise(sc, &mut ctl, pose, switching)
        }
        ControllerKind::Pid => linearise(sc, &mut Pid::new(&c.model, c.pid), pose, true),
        ControllerKind::SuperTwisting => Err(no_linearisation()),
    }
}

/// Why the super-twisting loop has no realised poles: its reaching term
/// k1·|s|^½·sign(s) has an infinite slope at s = 0 and its v̇ = −k2·sign(s)
/// a jump, so the Jacobian at hover (where s = 0) does not exist; its surfaces
/// are reached in finite time, not at a rate a pole gives. The sliding
/// dynamics on s = 0 are the designed polynomials, as for the SOSMC.
pub fn no_linearisation() -> ScenarioError {
    ScenarioError::Invalid {
        field: "controller.kind".into(),
        problem: "the super-twisting loop has no linearisation at hover: |s|^½ has an infinite \
                  slope and sign(s) a jump at s = 0 (its surfaces are reached in finite time, not \
                  at poles; on them the dynamics are the designed polynomials)"
            .into(),
    }
}

/// Realised poles of any controller on the scenario's plant, at hover on `pose`,
/// with the controller's internal states at their present values.
pub fn realised_poles_of<C: Controller>(
    sc: &Scenario,
    ctl: &mut C,
    pose: [f64; 4],
) -> Result<RealisedPoles, ScenarioError> {
    sc.validate()?;
    linearise(sc, ctl, pose, true)
}

fn linearise<C: Controller>(
    sc: &Scenario,
    ctl: &mut C,
    pose: [f64; 4],
    switching_included: bool,
) -> Result<RealisedPoles, ScenarioError> {
    let hp = HoverPoint::new(sc, ctl, pose);
    let (n, x0, z0) = (hp.x0.len(), hp.x0.clone(), hp.z0.clone());
    let mut f = |xa: &[f64]| -> Vec<f64> {
        let (u, g) = hp.law(ctl, xa);
        let mut d = hp.rates(xa, &u);
        d.extend(g);
        d
    };
    let residual = f(&x0).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let h = 1e-6;
    let mut jac = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut xp = x0.clone();
        let mut xm = x0.clone();
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (f(&xp), f(&xm));
        for i in 0..n {
            jac[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    ctl.set_internal(&z0);
    let none = || ScenarioError::Invalid {
        field: "controller".into(),
        problem: "the linearised loop has no finite eigenvalues".into(),
    };
    let poles = eigenvalues(&jac).ok_or_else(none)?;
    let modes = modes(&jac)
        .into_iter()
        .map(|(name, states)| {
            let block: Vec<Vec<f64>> = states
                .iter()
                .map(|&i| states.iter().map(|&j| jac[i][j]).collect())
                .collect();
            eigenvalues(&block).map(|poles| Mode { name, poles })
        })
        .collect::<Option<Vec<Mode>>>()
        .ok_or_else(none)?;
    Ok(RealisedPoles {
        poles,
        switching_included,
        residual,
        at_equilibrium: residual.is_finite() && residual <= EQUILIBRIUM_TOL,
        modes,
    })
}

/// The hover point a linearisation is taken at, shared by the realised poles
/// and the margins ([`crate::margins`]): the plant, the steady part of the
/// disturbance (wind; a gust is transient), the reference held at `pose`, and
/// the loop's state X0 = (x0, z0) with the controller's own states z0 as it has them.
pub(crate) struct HoverPoint {
    plant: crate::params::Derived,
    wind: Wrench,
    r: RefSample,
    dt: f64,
    /// X0: the 12 plant states at `pose`, then z0.
    pub x0: Vec<f64>,
    /// The controller's own states at the start, restored after a linearisation.
    pub z0: Vec<f64>,
}

impl HoverPoint {
    pub fn new<C: Controller>(sc: &Scenario, ctl: &C, pose: [f64; 4]) -> Self {
        let z0 = ctl.internal();
        let mut x0 = vec![0.0; N_STATES + z0.len()];
        x0[idx::X] = pose[0];
        x0[idx::Y] = pose[1];
        x0[idx::Z] = pose[2];
        x0[idx::PSI] = pose[3];
        x0[N_STATES..].copy_from_slice(&z0);
        Self {
            plant: sc.plant.derived(),
            wind: Wrench {
                force: sc.disturbance.wind_force,
                torque: sc.disturbance.wind_torque,
            },
            r: RefSample {
                pos: pose,
                ..Default::default()
            },
            dt: sc.dt,
            x0,
            z0,
        }
    }

    /// The law at X = (x, z): u(x, z) and the controller states' rates g(x, z).
    pub fn law<C: Controller>(&self, ctl: &mut C, xa: &[f64]) -> ([f64; 4], Vec<f64>) {
        let x: State = std::array::from_fn(|i| xa[i]);
        ctl.set_internal(&xa[N_STATES..]);
        let t = Trig::of(&x);
        let inp = ControlInput {
            t: 0.0,
            dt: self.dt,
            x: &x,
            trig: &t,
            r: &self.r,
        };
        (ctl.peek(&inp).u, ctl.internal_rate(&inp))
    }

    /// The law's sliding variables s1…s4 at X = (x, z).
    pub fn sliding<C: Controller>(&self, ctl: &mut C, xa: &[f64]) -> [f64; 4] {
        let x: State = std::array::from_fn(|i| xa[i]);
        ctl.set_internal(&xa[N_STATES..]);
        let t = Trig::of(&x);
        let inp = ControlInput {
            t: 0.0,
            dt: self.dt,
            x: &x,
            trig: &t,
            r: &self.r,
        };
        ctl.peek(&inp).s
    }

    /// The plant's rates f(x, u) at X's plant part.
    pub fn rates(&self, xa: &[f64], u: &[f64; 4]) -> Vec<f64> {
        let x: State = std::array::from_fn(|i| xa[i]);
        derivative(&self.plant, &x, &Trig::of(&x), u, &self.wind).to_vec()
    }
}

/// Entries of the Jacobian at most this large count as "no coupling" (central
/// differences with h = 1e-6 leave rounding of about 1e-9 where the true
/// derivative is zero; real couplings are of order 1e-2 and up).
const COUPLING_TOL: f64 = 1e-6;

/// The loop's modes: groups of states the Jacobian does not couple to any
/// other group (the x–θ chain, the y–φ chain, z, ψ at ψ = 0; the two chains
/// merge at ψ ≠ 0), with the controller's states joined to what they couple
/// to. Each group's block has exactly the eigenvalues of that mode, because the
/// Jacobian is block-triangular (in fact block-diagonal) in these groups.
fn modes(jac: &[Vec<f64>]) -> Vec<(String, Vec<usize>)> {
    const GROUPS: [(&str, [usize; 4]); 4] = [
        ("x-theta", [idx::X, idx::DX, idx::THETA, idx::DTHETA]),
        ("y-phi", [idx::Y, idx::DY, idx::PHI, idx::DPHI]),
        ("z", [idx::Z, idx::DZ, idx::Z, idx::DZ]),
        ("psi", [idx::PSI, idx::DPSI, idx::PSI, idx::DPSI]),
    ];
    let n = jac.len();
    // Union-find over the states, seeded with the four named groups.
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    fn join(p: &mut [usize], a: usize, b: usize) {
        let (ra, rb) = (root(p, a), root(p, b));
        if ra != rb {
            p[ra.max(rb)] = ra.min(rb);
        }
    }
    for (_, g) in GROUPS {
        for &s in &g[1..] {
            join(&mut parent, g[0], s);
        }
    }
    for i in 0..n {
        for j in 0..n {
            if i != j && jac[i][j].abs() > COUPLING_TOL {
                join(&mut parent, i, j);
            }
        }
    }
    let mut out: Vec<(Vec<&str>, Vec<usize>)> = Vec::new();
    let mut of_root: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        let k = *of_root[r].get_or_insert_with(|| {
            out.push((Vec::new(), Vec::new()));
            out.len() - 1
        });
        out[k].1.push(i);
    }
    for (name, g) in GROUPS {
        let r = root(&mut parent, g[0]);
        if let Some(k) = of_root[r] {
            out[k].0.push(name);
        }
    }
    // In the order x–θ, y–φ, z, ψ, then any controller state on its own.
    let rank = |names: &[&str]| {
        GROUPS
            .iter()
            .position(|(g, _)| names.first() == Some(g))
            .unwrap_or(GROUPS.len())
    };
    out.sort_by_key(|(names, _)| rank(names));
    out.into_iter()
        .map(|(names, states)| {
            let name = if names.is_empty() {
                "controller state".to_string()
            } else {
                names.join(" + ")
            };
            (name, states)
        })
        .collect()
}

/// One mode of the linearised loop and its poles.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mode {
    /// `x-theta`, `y-phi`, `z`, `psi`, or several joined by ` + ` where they couple.
    pub name: String,
    pub poles: Vec<Complex>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RealisedPoles {
    pub poles: Vec<Complex>,
    /// False when Φ = 0 forced the switching term out of the linearisation.
    pub switching_included: bool,
    /// Largest |derivative| of the closed loop at the operating point.
    pub residual: f64,
    /// True when `residual` is at most [`EQUILIBRIUM_TOL`]: only then do the
    /// poles describe the loop near that point.
    pub at_equilibrium: bool,
    /// The same poles split by mode (where the loop separates).
    pub modes: Vec<Mode>,
}

impl RealisedPoles {
    /// True when every pole is strictly in the left half-plane.
    pub fn stable(&self) -> bool {
        self.poles.iter().all(|p| p.re < 0.0)
    }
}
