//! Stability margins of the linearised closed loop, per channel, with the loop
//! broken at the actuator input.
//!
//! The loop of [`crate::linearize`] is split, by central differences at the
//! same hover point, into the plant (and controller states) with the inputs
//! held, Ẋ = A0·X + B·u, and the control law u = K·X (X = the 12 plant states
//! and the controller's own). Its Jacobian is A0 + B·K. Breaking input i
//! (u1 thrust: z; u2 roll: y–φ; u3 pitch: x–θ; u4 yaw: ψ) with the other three
//! closed, Ãi = A0 + Σ_{j≠i} b_j k_j, the return ratio in the usual
//! negative-feedback sign is
//!
//! ```text
//! L_i(s) = −k_i (sI − Ãi)⁻¹ b_i,     closed loop: 1 + L_i(s) = 0
//! ```
//!
//! - **Gain margins**: with the channel's gain scaled by κ the loop meets
//!   1 + κ·L(jω) = 0 where L(jω) is real and negative: κ = −1/L(jω) at each
//!   phase crossover (ω = 0 included). The loop at κ = 1 is stable, so it
//!   stays stable for κ strictly between the largest crossing below 1
//!   (`gain_down`, 0 when there is none) and the smallest above 1
//!   (`gain_up`, None = unbounded).
//! - **Phase margin**: at each gain crossover |L(jω_c)| = 1, PM = arg L + 180°
//!   wrapped into (−180°, 180°]; the smallest is reported.
//! - **Delay margin**: an input delay τ multiplies L by e^{−jωτ}, a pure phase
//!   lag ωτ; the loop first meets −1 at τ = ((arg L + π) mod 2π)/ω_c, the
//!   smallest over the crossovers (None when |L| < 1 at every frequency: no
//!   delay destabilises it).
//!
//! Frequencies: 4,001 points log-spaced over [1e-4, 1e4] rad/s, each
//! crossing then bisected to 1e-12 relative. An unstable design has no
//! margins: [`Margins::Unstable`].

use crate::control::Controller;
use crate::control::pid::Pid;
use crate::control::sosmc::Sosmc;
use crate::eigen::eigenvalues;
use crate::scenario::{ControllerKind, Scenario, ScenarioError};
use nalgebra::{Complex as C64, DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Channel names, in the order of the inputs u1…u4.
pub const CHANNELS: [&str; 4] = ["z", "y-phi", "x-theta", "psi"];

/// The loop split at the actuator: Ẋ = A0·X + B·u, u = K·X (row-major).
#[derive(Clone, Debug)]
pub struct SplitLoop {
    pub a0: Vec<Vec<f64>>,
    /// n × 4.
    pub b: Vec<Vec<f64>>,
    /// 4 × n.
    pub k: Vec<Vec<f64>>,
}

impl SplitLoop {
    pub fn n(&self) -> usize {
        self.a0.len()
    }

    /// A0 + Σ_j gain_j·b_j k_j.
    pub fn closed(&self, gain: [f64; 4]) -> Vec<Vec<f64>> {
        let n = self.n();
        let mut a = self.a0.clone();
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                for (c, g) in gain.iter().enumerate() {
                    *v += g * self.b[i][c] * self.k[c][j];
                }
            }
        }
        debug_assert_eq!(a.len(), n);
        a
    }

    /// L_i(jω) = −k_i (jωI − Ãi)⁻¹ b_i; None when the matrix is singular there.
    pub fn return_ratio(&self, ch: usize, w: f64) -> Option<C64<f64>> {
        let n = self.n();
        let mut gain = [1.0; 4];
        gain[ch] = 0.0;
        let a = self.closed(gain);
        let m = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j {
                C64::new(0.0, w)
            } else {
                C64::new(0.0, 0.0)
            };
            d - C64::new(a[i][j], 0.0)
        });
        let b = DVector::from_fn(n, |i, _| C64::new(self.b[i][ch], 0.0));
        let x = m.lu().solve(&b)?;
        let mut g = C64::new(0.0, 0.0);
        for j in 0..n {
            g += C64::new(self.k[ch][j], 0.0) * x[j];
        }
        Some(-g)
    }
}

/// One channel's margins.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelMargins {
    /// `z`, `y-phi`, `x-theta`, `psi`.
    pub channel: String,
    /// The loop stays stable for gains up to this factor (None: any gain above 1).
    pub gain_up: Option<f64>,
    /// … and down to this factor (0: any gain down to 0).
    pub gain_down: f64,
    /// Frequency of the crossing that sets `gain_up`, rad/s.
    pub gain_up_freq: Option<f64>,
    /// Smallest phase margin over the gain crossovers, degrees (None: |L| < 1 everywhere).
    pub phase_deg: Option<f64>,
    /// Its crossover frequency, rad/s.
    pub crossover: Option<f64>,
    /// Smallest input delay that destabilises the loop, s (None: none does).
    pub delay: Option<f64>,
}

/// The margins of a design, or the fact that it is unstable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Margins {
    Stable {
        channels: Vec<ChannelMargins>,
    },
    /// The linearised loop has a pole with Re ≥ 0: no margin means anything.
    Unstable {
        rightmost: crate::Complex,
    },
}

/// The scenario's loop at hover on `pose`, split at the actuator. The
/// switching term is treated as in [`crate::realised_poles`] (linear with
/// slope ε/Φ; dropped when Φ = 0).
pub fn split_loop(sc: &Scenario, pose: [f64; 4]) -> Result<SplitLoop, ScenarioError> {
    sc.validate()?;
    let c = &sc.controller;
    match c.kind {
        ControllerKind::Sosmc => {
            let mut gains = c.gains;
            if gains.boundary_layer <= 0.0 {
                gains.eps = [0.0; 4];
            }
            split(sc, &mut Sosmc::new(&c.model, gains, c.placement), pose)
        }
        ControllerKind::Pid => split(sc, &mut Pid::new(&c.model, c.pid), pose),
        ControllerKind::SuperTwisting => Err(crate::linearize::no_linearisation()),
    }
}

fn split<Ctl: Controller>(
    sc: &Scenario,
    ctl: &mut Ctl,
    pose: [f64; 4],
) -> Result<SplitLoop, ScenarioError> {
    let hp = crate::linearize::HoverPoint::new(sc, ctl, pose);
    let (n, x0, z0) = (hp.x0.len(), hp.x0.clone(), hp.z0.clone());
    // u(X) and the rates (f(x, u), g(x, z)) for a given u.
    let mut law = |xa: &[f64]| hp.law(ctl, xa);
    let rates = |xa: &[f64], u: &[f64; 4], g: &[f64]| -> Vec<f64> {
        let mut d = hp.rates(xa, u);
        d.extend_from_slice(g);
        d
    };
    let (u0, _) = law(&x0);
    let h = 1e-6;
    let mut a0 = vec![vec![0.0; n]; n];
    let mut k = vec![vec![0.0; n]; 4];
    for j in 0..n {
        let mut xp = x0.clone();
        let mut xm = x0.clone();
        xp[j] += h;
        xm[j] -= h;
        let (up, gp) = law(&xp);
        let (um, gm) = law(&xm);
        // The controller states' rates g(x, z) do not depend on u.
        let (fp, fm) = (rates(&xp, &u0, &gp), rates(&xm, &u0, &gm));
        for i in 0..n {
            a0[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
        for c in 0..4 {
            k[c][j] = (up[c] - um[c]) / (2.0 * h);
        }
    }
    let (_, g0) = law(&x0);
    let mut b = vec![vec![0.0; 4]; n];
    for c in 0..4 {
        // Inputs are of order m·g (u1) or far smaller: a step relative to each.
        let hu = 1e-6 * (1.0 + u0[c].abs());
        let mut up = u0;
        let mut um = u0;
        up[c] += hu;
        um[c] -= hu;
        let (fp, fm) = (rates(&x0, &up, &g0), rates(&x0, &um, &g0));
        for i in 0..n {
            b[i][c] = (fp[i] - fm[i]) / (2.0 * hu);
        }
    }
    ctl.set_internal(&z0);
    Ok(SplitLoop { a0, b, k })
}

/// The margins of the scenario's design at hover on `pose`.
pub fn margins(sc: &Scenario, pose: [f64; 4]) -> Result<Margins, ScenarioError> {
    let l = split_loop(sc, pose)?;
    margins_of(&l)
}

/// The margins of the two tilt channels alone (`y-phi`, `x-theta`), the
/// ones the pole placement designs: half the frequency sweeps of
/// [`margins`], for the report and the lab's panel.
pub fn tilt_margins(sc: &Scenario, pose: [f64; 4]) -> Result<Margins, ScenarioError> {
    let l = split_loop(sc, pose)?;
    margins_on(&l, &[1, 2])
}

/// The margins of a split loop.
pub fn margins_of(l: &SplitLoop) -> Result<Margins, ScenarioError> {
    margins_on(l, &[0, 1, 2, 3])
}

/// The margins of a split loop on the channels `chans` (indices into
/// [`CHANNELS`]).
pub fn margins_on(l: &SplitLoop, chans: &[usize]) -> Result<Margins, ScenarioError> {
    let none = || ScenarioError::Invalid {
        field: "controller".into(),
        problem: "the linearised loop has no finite eigenvalues".into(),
    };
    let poles = eigenvalues(&l.closed([1.0; 4])).ok_or_else(none)?;
    if let Some(p) = poles.first()
        && p.re >= 0.0
    {
        return Ok(Margins::Unstable { rightmost: *p });
    }
    Ok(Margins::Stable {
        channels: chans.iter().map(|c| channel(l, *c)).collect(),
    })
}

const W_LO: f64 = 1e-4;
const W_HI: f64 = 1e4;
const GRID: usize = 4001;

fn channel(l: &SplitLoop, ch: usize) -> ChannelMargins {
    let ws: Vec<f64> = (0..GRID)
        .map(|i| W_LO * libm::pow(W_HI / W_LO, i as f64 / (GRID - 1) as f64))
        .collect();
    let at = |w: f64| l.return_ratio(ch, w);
    let vals: Vec<Option<C64<f64>>> = ws.iter().map(|&w| at(w)).collect();
    // Bisection of a sign change of f on [a, b].
    let bisect = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        let fa0 = f(a);
        for _ in 0..200 {
            let m = libm::sqrt(a * b);
            if (f(m) > 0.0) == (fa0 > 0.0) {
                a = m;
            } else {
                b = m;
            }
            if b - a <= 1e-12 * b {
                break;
            }
        }
        libm::sqrt(a * b)
    };
    // Phase crossovers (Im L = 0, Re L < 0): gains κ = −1/Re L.
    let mut kappas: Vec<(f64, f64)> = Vec::new();
    if let Some(l0) = at(0.0)
        && l0.re < 0.0
    {
        kappas.push((-1.0 / l0.re, 0.0));
    }
    let im = |w: f64| at(w).map_or(0.0, |z| z.im);
    let mag1 = |w: f64| at(w).map_or(0.0, |z| libm::hypot(z.re, z.im) - 1.0);
    let mut crossings: Vec<(f64, f64, f64)> = Vec::new(); // (pm_deg, w, delay)
    for i in 1..GRID {
        let (Some(p), Some(q)) = (vals[i - 1], vals[i]) else {
            continue;
        };
        if (p.im > 0.0) != (q.im > 0.0) && p.im != 0.0 {
            let w = bisect(&im, ws[i - 1], ws[i]);
            if let Some(z) = at(w)
                && z.re < 0.0
            {
                kappas.push((-1.0 / z.re, w));
            }
        }
        let (mp, mq) = (libm::hypot(p.re, p.im) - 1.0, libm::hypot(q.re, q.im) - 1.0);
        if (mp > 0.0) != (mq > 0.0) {
            let w = bisect(&mag1, ws[i - 1], ws[i]);
            if let Some(z) = at(w) {
                let arg = libm::atan2(z.im, z.re);
                let pi = std::f64::consts::PI;
                // PM = arg L + π wrapped into (−π, π]; the delay's lag in [0, 2π).
                let mut pm = arg + pi;
                if pm > pi {
                    pm -= 2.0 * pi;
                }
                let lag = (arg + pi).rem_euclid(2.0 * pi);
                crossings.push((pm.to_degrees(), w, lag / w));
            }
        }
    }
    let up = kappas
        .iter()
        .filter(|(k, _)| *k > 1.0)
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let down = kappas
        .iter()
        .filter(|(k, _)| *k < 1.0)
        .map(|(k, _)| *k)
        .fold(0.0, f64::max);
    let pm = crossings.iter().min_by(|a, b| a.0.total_cmp(&b.0));
    let delay = crossings.iter().map(|c| c.2).min_by(f64::total_cmp);
    ChannelMargins {
        channel: CHANNELS[ch].into(),
        gain_up: up.map(|u| u.0),
        gain_down: down,
        gain_up_freq: up.map(|u| u.1),
        phase_deg: pm.map(|p| p.0),
        crossover: pm.map(|p| p.1),
        delay,
    }
}
