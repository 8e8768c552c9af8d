//! The optimum characteristic equation: minimise a [`Cost`] over the x–θ
//! channel's poles (y–φ linked), inside a region of the left half-plane.
//!
//! The search runs argmin's Nelder–Mead (a derivative-free simplex method:
//! each evaluation is a whole simulation, noisy in its parameters at the
//! scale of a step's discretisation, with no gradient to offer; three
//! parameters suit a simplex well). It searches unconstrained variables
//! mapped into the allowed region, so every point it tries satisfies the
//! constraints by construction and no point is wasted on a refusal.
//!
//! The region is the usual one of pole placement: every pole decays at least
//! at a rate α (Re p ≤ −α, so the slowest mode's 2 % settling is at most
//! ln 50/α), the pair is damped at least ζmin (ζ ≥ ζmin, within the sector
//! |arg(−p)| ≤ arccos ζmin), and no pole is faster than R (|p| ≤ R). With
//! σ(t) = 1/(1 + e^−t):
//!
//! - `pair` form: real = −(α + (R − α)·σ(a)); ζ = ζ₀ + (1 − ζ₀)·σ(b) with
//!   ζ₀ = max(ζmin, α/R) (below α/R no pair has both Re p ≤ −α and |p| ≤ R);
//!   ωn = α/ζ + (R − α/ζ)·σ(c); the pair is −ζωn ± jωn√(1 − ζ²);
//! - `reals` form: three real poles rᵢ = −(α + (R − α)·σ(aᵢ)).
//!
//! Why each limit: with tracking error as the only cost, faster poles keep
//! helping on paper until the discrete loop, the rotor limits or the tilt
//! guard break, which is not a design, so R caps them. With chattering and
//! tilt weighted, the cost instead rewards the gentlest loop, and without α
//! and ζmin the search drifts to a pair on the imaginary axis (seen: ζ = 0.000
//! at ωn = 0.93 rad/s under a robust cost), a loop that never settles. The
//! optimum the search reports is the optimum *inside* this region, and
//! [`Problem::limits_at`] names the limits it sits on.
//!
//! It starts from the presets: each is evaluated (as it is, even where it
//! lies outside the region), then Nelder–Mead runs from the best `starts` of
//! them, each start clamped into the region, sharing the evaluation budget.
//! The best point evaluated inside the region is the result
//! ([`Problem::best_of`]), so it is never worse than the best preset inside
//! it.
//!
//! With `robust`, a design's cost is the mean of its cost over a fixed Monte
//! Carlo set of plants (one seed), so the optimum is robust rather than tuned
//! to the nominal plant; a design any of whose plants diverges costs +∞.

use crate::batch::{Row, Spec, Variant};
use crate::control::placement::{Design, Preset};
use crate::cost::Cost;
use crate::montecarlo::MonteCarlo;
use crate::scenario::Scenario;
use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// How the poles are parametrised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Form {
    /// One real pole and a complex pair.
    Pair,
    /// Three real poles.
    Reals,
}

impl Form {
    pub fn from_name(s: &str) -> Result<Form, String> {
        match s {
            "pair" => Ok(Form::Pair),
            "reals" => Ok(Form::Reals),
            _ => Err(format!("unknown form `{s}` (pair or reals)")),
        }
    }
}

/// The default ζmin, near 1/√2: the pair alone overshoots by at most
/// e^(−πζ/√(1−ζ²)) = 4.6 %. Every preset's pair lies inside it (the paper's
/// −2.2 ± 2.2j has ζ = 0.707, s33's 0.72, table1's 0.91). Under the default
/// cost the optimum sits on this limit (the cost keeps preferring a less
/// damped, gentler loop: at ζmin = 0.5 it sits at 0.5), so the limit is a
/// design choice the user is shown and can change.
pub const DEFAULT_MIN_ZETA: f64 = 0.7;

/// The default α (rad/s): the slowest mode's 2 % settling estimate
/// ln 50/α = 9.8 s is inside the paper's 10 s between waypoints. Every
/// preset's slowest pole (−0.5 at the slowest) lies inside it.
pub const DEFAULT_MIN_DECAY: f64 = 0.4;

fn default_min_zeta() -> f64 {
    DEFAULT_MIN_ZETA
}

fn default_min_decay() -> f64 {
    DEFAULT_MIN_DECAY
}

/// A limit of the search region that a design sits on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// A pole decays at the slowest rate allowed (Re p = −α).
    MinDecay,
    /// The pair is damped at the least allowed (ζ = ζmin).
    MinZeta,
    /// A pole is as fast as allowed (|p| = R).
    MaxPole,
}

impl Limit {
    pub fn key(self) -> &'static str {
        match self {
            Limit::MinDecay => "min_decay",
            Limit::MinZeta => "min_zeta",
            Limit::MaxPole => "max_pole",
        }
    }

    /// What it means, for a reader: "Re p = −α (min-decay)".
    pub fn text(self) -> &'static str {
        match self {
            Limit::MinDecay => "a pole at the slowest decay allowed, Re p = −α (--min-decay)",
            Limit::MinZeta => "the pair at the least damping allowed, ζ = ζmin (--min-zeta)",
            Limit::MaxPole => "a pole at the size bound, |p| = R (--max-pole)",
        }
    }
}

/// A fixed Monte Carlo set of plants to average the cost over.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Robust {
    pub draws: usize,
    pub spread_pct: f64,
    pub seed: u64,
}

/// What to optimise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    pub base: Scenario,
    pub cost: Cost,
    pub form: Form,
    /// R: every pole stays within |p| ≤ R (rad/s).
    pub max_pole: f64,
    /// ζmin: the pair's damping ratio is at least this (0 < ζmin < 1).
    #[serde(default = "default_min_zeta")]
    pub min_zeta: f64,
    /// α: every pole has Re p ≤ −α (rad/s, 0 ≤ α).
    #[serde(default = "default_min_decay")]
    pub min_decay: f64,
    /// Evaluations in all (presets included).
    pub max_evals: usize,
    /// The presets to start from (their costs are reported too).
    pub presets: Vec<Preset>,
    /// Nelder–Mead runs from the best this many presets.
    pub starts: usize,
    pub robust: Option<Robust>,
}

/// A search as the CLI's `sosmc optimize` flags and Python's
/// `sosmc.optimize` keywords give it, read into a [`Problem`] in one place:
/// the cost and its weights, the region, the starts, the robust set.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// A cost expression (`rmse.x + 0.001*chattering.u2`); None: [`crate::cost::DEFAULT`].
    pub cost: Option<String>,
    /// `NAME=W,...` set on the cost (`chattering=0.01`).
    pub weights: Option<String>,
    /// The presets to start from; empty: all of them.
    pub start: Vec<Preset>,
    pub starts: usize,
    /// Plants of the Monte Carlo set each design is priced over; None: the nominal plant.
    pub robust: Option<usize>,
    pub spread_pct: f64,
    pub seed: u64,
    pub max_evals: usize,
    pub form: Form,
    pub max_pole: f64,
    pub min_zeta: f64,
    pub min_decay: f64,
}

impl Settings {
    /// The problem over `base`, checked ([`Problem::validate`]); refusals are
    /// (setting, problem), the setting named as the CLI's flag (`max-pole`).
    pub fn problem(&self, base: Scenario) -> Result<Problem, (&'static str, String)> {
        let mut cost = Cost::parse(self.cost.as_deref().unwrap_or(crate::cost::DEFAULT))
            .map_err(|e| ("cost", e))?;
        if let Some(w) = &self.weights {
            cost = cost.with_weights(w).map_err(|e| ("weights", e))?;
            if cost.terms.is_empty() {
                return Err((
                    "weights",
                    "every term's weight is 0: nothing is left to minimise".into(),
                ));
            }
        }
        let mut p = Problem::new(base);
        p.cost = cost;
        p.form = self.form;
        p.max_pole = self.max_pole;
        p.min_zeta = self.min_zeta;
        p.min_decay = self.min_decay;
        p.max_evals = self.max_evals;
        p.starts = self.starts;
        if !self.start.is_empty() {
            p.presets = self.start.clone();
        }
        p.robust = self.robust.map(|draws| Robust {
            draws,
            spread_pct: self.spread_pct,
            seed: self.seed,
        });
        p.validate()?;
        Ok(p)
    }
}

impl Problem {
    pub fn new(base: Scenario) -> Self {
        Self {
            base,
            cost: Cost::default(),
            form: Form::Pair,
            max_pole: 10.0,
            min_zeta: DEFAULT_MIN_ZETA,
            min_decay: DEFAULT_MIN_DECAY,
            max_evals: 300,
            presets: Preset::ALL.to_vec(),
            starts: 2,
            robust: None,
        }
    }

    /// (setting, problem) for a problem that cannot run.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if !(self.max_pole.is_finite() && self.max_pole > 0.0) {
            return Err(("max-pole", "must be a finite number > 0".into()));
        }
        if !(self.min_zeta > 0.0 && self.min_zeta < 1.0) {
            return Err((
                "min-zeta",
                format!("must be above 0 and below 1, got {}", self.min_zeta),
            ));
        }
        if !(self.min_decay.is_finite() && self.min_decay >= 0.0) {
            return Err((
                "min-decay",
                format!("must be a finite number ≥ 0, got {}", self.min_decay),
            ));
        }
        // Every pole decays at most as fast as |p| ≤ R allows: the region is
        // empty unless α < R (a pair then needs ζ ≥ α/R, which the map keeps).
        if self.min_decay >= self.max_pole {
            return Err((
                "min-decay",
                format!(
                    "{} leaves no poles: it must be below max-pole ({})",
                    self.min_decay, self.max_pole
                ),
            ));
        }
        if self.presets.is_empty() {
            return Err(("start", "give at least one preset to start from".into()));
        }
        if self.starts == 0 {
            return Err(("starts", "must be at least 1".into()));
        }
        if self.max_evals < self.presets.len() + 4 {
            return Err((
                "max-evals",
                format!(
                    "must be at least {} (the {} presets and a first simplex)",
                    self.presets.len() + 4,
                    self.presets.len()
                ),
            ));
        }
        if self.cost.terms.is_empty() {
            return Err(("cost", "has no terms".into()));
        }
        if let Some(r) = self.robust {
            MonteCarlo::new(
                r.draws,
                r.spread_pct,
                r.seed,
                vec![Variant {
                    name: "x".into(),
                    scenario: self.base.clone(),
                }],
            )
            .validate()
            .map_err(|(k, m)| (if k == "runs" { "robust" } else { k }, m))?;
        }
        self.base
            .validate()
            .map_err(|e| ("scenario", e.to_string()))?;
        Ok(())
    }

    /// The scenario flying `d` (SOSMC, y–φ linked).
    pub fn scenario(&self, d: Design) -> Scenario {
        let mut sc = self.base.clone();
        sc.controller.kind = crate::scenario::ControllerKind::Sosmc;
        sc.controller.placement.x_theta = d;
        sc.controller.placement.y_phi = None;
        sc
    }

    /// The batch that prices `d`: one run, or the robust set.
    pub fn spec(&self, d: Design) -> Spec {
        let v = Variant {
            name: "design".into(),
            scenario: self.scenario(d),
        };
        match self.robust {
            None => Spec::List(vec![v]),
            Some(r) => Spec::MonteCarlo(MonteCarlo::new(r.draws, r.spread_pct, r.seed, vec![v])),
        }
    }

    /// The cost of the rows of [`Problem::spec`]: their mean (+∞ if any is).
    pub fn cost_of(&self, rows: &[Row]) -> f64 {
        if rows.is_empty() {
            return f64::INFINITY;
        }
        let sum: f64 = rows.iter().map(|r| self.cost.of_row(r)).sum();
        sum / rows.len() as f64
    }

    /// The design a search point stands for (inside the region, by the maps
    /// of the module's doc).
    pub fn design(&self, x: &[f64; 3]) -> Design {
        let (r, a) = (self.max_pole, self.min_decay);
        let s = |t: f64| 1.0 / (1.0 + libm::exp(-t));
        let real = |t: f64| -(a + (r - a) * s(t));
        match self.form {
            Form::Pair => {
                let z_lo = self.zeta_lo();
                let z = z_lo + (1.0 - z_lo) * s(x[1]);
                // ζ < 1 in floating point too: σ(b) < 1 for finite b, but
                // 1 − ζ can round to 0; keep the pair a pair.
                let z = z.min(1.0 - 1e-12);
                let w_lo = a / z;
                let wn = w_lo + (r - w_lo) * s(x[2]);
                Design::RealAndPair {
                    real: real(x[0]),
                    // z·(α/z) can round an ulp above α: Re p ≤ −α exactly.
                    re: -(z * wn).max(a),
                    im: wn * libm::sqrt(1.0 - z * z),
                }
            }
            Form::Reals => Design::RealPoles([real(x[0]), real(x[1]), real(x[2])]),
        }
    }

    /// The search point nearest a design: each coordinate clamped into the
    /// region (within 0.5 %–99.5 % of its range), so a preset outside it
    /// starts from the region's nearest edge.
    pub fn point(&self, d: &Design) -> [f64; 3] {
        let (r, a) = (self.max_pole, self.min_decay);
        // σ⁻¹ of v's place in [lo, hi].
        let inv = |v: f64, lo: f64, hi: f64| {
            let u = ((v - lo) / (hi - lo)).clamp(0.005, 0.995);
            let u = if u.is_nan() { 0.5 } else { u };
            libm::log(u / (1.0 - u))
        };
        let c = crate::sweep::Coords::of(d);
        match self.form {
            Form::Pair => {
                let z_lo = self.zeta_lo();
                let z = c.zeta.clamp(z_lo, 1.0);
                let b = inv(z, z_lo, 1.0);
                let z = z_lo + (1.0 - z_lo) * (1.0 / (1.0 + libm::exp(-b)));
                let w_lo = a / z;
                [inv(-c.real, a, r), b, inv(c.wn, w_lo, r)]
            }
            Form::Reals => {
                let mut p = d.poles().map(|p| p.re);
                p.sort_by(f64::total_cmp);
                p.map(|v| inv(-v, a, r))
            }
        }
    }

    /// The least ζ the pair's map uses: ζmin, or α/R when that is larger
    /// (a pair with Re p ≤ −α and |p| ≤ R has ζ ≥ α/R).
    pub fn zeta_lo(&self) -> f64 {
        self.min_zeta.max(self.min_decay / self.max_pole)
    }

    /// The region's limits that `d` lies on, within 1 % of each one's range
    /// (the size bound and the decay rate) or of ζ's: where the optimum sits
    /// on one, the limit, not the cost alone, has set it.
    pub fn limits_at(&self, d: &Design) -> Vec<Limit> {
        let (r, a) = (self.max_pole, self.min_decay);
        let tol = 0.01 * (r - a);
        let poles = d.poles();
        let mut out = Vec::new();
        if poles.iter().any(|p| -p.re < a + tol) {
            out.push(Limit::MinDecay);
        }
        if self.form == Form::Pair {
            let c = crate::sweep::Coords::of(d);
            if c.im > 0.0 && c.zeta < self.min_zeta + 0.01 * (1.0 - self.min_zeta) {
                out.push(Limit::MinZeta);
            }
        }
        if poles.iter().any(|p| p.abs() > r - tol) {
            out.push(Limit::MaxPole);
        }
        out
    }

    /// The optimum of a search path: its cheapest evaluation inside the
    /// region. A preset flown as it is may lie outside (under a user's
    /// tighter α or ζmin); it is reported but cannot be the optimum. With
    /// none inside, the base design at +∞.
    pub fn best_of(&self, path: &[Eval]) -> Eval {
        path.iter()
            .copied()
            .filter(|e| self.admits(&e.design))
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .unwrap_or(Eval {
                design: self.base.controller.placement.x_theta,
                cost: f64::INFINITY,
                start: None,
            })
    }

    /// True when `d` lies inside the region (with a rounding allowance).
    pub fn admits(&self, d: &Design) -> bool {
        let eps = 1e-9 * self.max_pole;
        let poles = d.poles();
        let c = crate::sweep::Coords::of(d);
        // A `reals` search is over three real poles: its optimum is one too.
        let form_ok = self.form == Form::Pair || poles.iter().all(|p| p.im == 0.0);
        form_ok
            && poles
                .iter()
                .all(|p| p.re <= -self.min_decay + eps && p.abs() <= self.max_pole + eps)
            && (c.im == 0.0 || c.zeta >= self.min_zeta - 1e-9)
    }
}

/// One evaluated design.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Eval {
    pub design: Design,
    pub cost: f64,
    /// Which start's search tried it (None for the presets themselves).
    pub start: Option<usize>,
}

/// What a search found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Found {
    pub best: Eval,
    /// Every evaluation in order: the search path.
    pub path: Vec<Eval>,
    /// Each preset's cost.
    pub presets: Vec<(Preset, f64)>,
    /// Simulations flown (evaluations × plants).
    pub runs: usize,
    /// True when the caller's observer asked to stop.
    pub stopped: bool,
}

/// A search point: the vector arithmetic Nelder–Mead needs, written here for
/// three numbers (argmin-math's `Vec` backend would pull in a random-number
/// crate that does not build for wasm32 without a JavaScript dependency).
#[derive(Clone, Debug, PartialEq)]
pub struct Point(pub [f64; 3]);

impl argmin_math::ArgminAdd<Point, Point> for Point {
    fn add(&self, o: &Point) -> Point {
        Point(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }
}

impl argmin_math::ArgminSub<Point, Point> for Point {
    fn sub(&self, o: &Point) -> Point {
        Point(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }
}

impl argmin_math::ArgminMul<f64, Point> for Point {
    fn mul(&self, k: &f64) -> Point {
        Point(self.0.map(|v| v * k))
    }
}

/// The start and a step along each axis (in σ-space).
fn first_simplex(x0: &[f64; 3], step: f64) -> Vec<Point> {
    let mut simplex = vec![Point(*x0)];
    for i in 0..3 {
        let mut x = *x0;
        x[i] += step;
        simplex.push(Point(x));
    }
    simplex
}

/// The cost function argmin sees: it prices a point through the caller's
/// runner and records every evaluation.
struct Priced<'a, 'o> {
    problem: &'a Problem,
    runner: &'a dyn Fn(&Spec) -> Vec<Row>,
    log: &'a RefCell<Log<'o>>,
    start: usize,
    /// The path length at which this start's share is spent.
    limit: usize,
}

struct Log<'a> {
    path: Vec<Eval>,
    /// The search point of each evaluation (None for the presets).
    points: Vec<Option<[f64; 3]>>,
    runs: usize,
    stopped: bool,
    observe: &'a mut dyn FnMut(&Eval) -> bool,
}

impl Log<'_> {
    fn record(&mut self, e: Eval, runs: usize) {
        self.runs += runs;
        self.path.push(e);
        if !(self.observe)(&e) {
            self.stopped = true;
        }
    }
}

impl CostFunction for Priced<'_, '_> {
    type Param = Point;
    type Output = f64;

    fn cost(&self, x: &Point) -> Result<f64, Error> {
        let p = self.problem;
        if self.log.borrow().path.len() >= self.limit || self.log.borrow().stopped {
            // The budget is spent (or the caller stopped): price the point as
            // the worst without flying it, which leaves Nelder–Mead nothing to
            // gain, and its remaining iterations cost no simulation. (An error
            // here would reach an `unwrap` in argmin's first simplex.)
            return Ok(f64::INFINITY);
        }
        let d = p.design(&x.0);
        let spec = p.spec(d);
        let rows = (self.runner)(&spec);
        let cost = p.cost_of(&rows);
        self.log.borrow_mut().points.push(Some(x.0));
        self.log.borrow_mut().record(
            Eval {
                design: d,
                cost,
                start: Some(self.start),
            },
            rows.len(),
        );
        // Nelder–Mead orders points by cost: +∞ (a diverged design) sorts last.
        Ok(cost)
    }
}

/// Runs the search. `runner` flies a batch and returns its rows (all cores
/// natively, one after another on wasm32); `observe` sees every evaluation
/// as it happens and returns false to stop.
pub fn optimize(
    problem: &Problem,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
    observe: &mut dyn FnMut(&Eval) -> bool,
) -> Found {
    let log = RefCell::new(Log {
        path: Vec::new(),
        points: Vec::new(),
        runs: 0,
        stopped: false,
        observe,
    });
    let mut presets = Vec::with_capacity(problem.presets.len());
    for &p in &problem.presets {
        if log.borrow().stopped {
            break;
        }
        let d = p.design();
        let rows = runner(&problem.spec(d));
        let cost = problem.cost_of(&rows);
        presets.push((p, cost));
        log.borrow_mut().points.push(None);
        log.borrow_mut().record(
            Eval {
                design: d,
                cost,
                start: None,
            },
            rows.len(),
        );
    }
    let mut order: Vec<usize> = (0..presets.len()).collect();
    order.sort_by(|&a, &b| presets[a].1.total_cmp(&presets[b].1));
    let starts: Vec<usize> = order.into_iter().take(problem.starts).collect();
    let left = problem.max_evals.saturating_sub(log.borrow().path.len());
    for (k, &si) in starts.iter().enumerate() {
        if log.borrow().stopped {
            break;
        }
        // This start's share of what is left.
        let share = left / starts.len() + usize::from(k < left % starts.len());
        let limit = log.borrow().path.len() + share;
        let mut x0 = problem.point(&presets[si].0.design());
        let mut step = 0.6;
        // What a restart must beat: the start's own cost, if it is inside
        // the region (a clamped start may not reach an outside preset's).
        let mut best_here = if problem.admits(&presets[si].0.design()) {
            presets[si].1
        } else {
            f64::INFINITY
        };
        // Nelder–Mead stops when its simplex collapses, often with budget
        // left: restart it from the best point so far with half the step,
        // while that still improves and the share lasts.
        loop {
            let simplex = first_simplex(&x0, step);
            let priced = Priced {
                problem,
                runner,
                log: &log,
                start: k,
                limit,
            };
            let solver = NelderMead::new(simplex)
                .with_sd_tolerance(1e-6)
                .unwrap_or_else(|_| NelderMead::new(vec![Point(x0)]));
            // The log holds every point and the best of them: the solver's own
            // result (or an error of its) adds nothing to keep.
            let _ = Executor::new(priced, solver)
                .configure(|s| s.max_iters(share as u64))
                .timer(false)
                .run()
                .map(|r| r.state().get_best_cost());
            let l = log.borrow();
            if l.stopped || l.path.len() + 4 > limit {
                break;
            }
            let Some((i, e)) = l
                .path
                .iter()
                .enumerate()
                .filter(|(_, e)| e.start == Some(k))
                .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
            else {
                break;
            };
            if e.cost.total_cmp(&best_here).is_ge() || step < 0.02 {
                break;
            }
            best_here = e.cost;
            let Some(x) = l.points[i] else { break };
            x0 = x;
            step *= 0.5;
        }
    }
    let log = log.into_inner();
    let best = problem.best_of(&log.path);
    Found {
        best,
        path: log.path,
        presets,
        runs: log.runs,
        stopped: log.stopped,
    }
}

/// A search's result as one JSON object, the form `sosmc optimize --json`
/// prints and the Python `sosmc.optimize` returns: `best` (design, poles,
/// polynomial, surface coefficients at hover, cost, every metric and the
/// outcome of the nominal run `flown`, the region's limits it sits on),
/// `cost`, `robust`, `max_pole`, `region`, `presets` (each one's cost,
/// design and whether it lies inside the region), `evals`, `runs`,
/// `seconds` (the caller's clock: the core has none), `stopped` and `path`.
/// A non-finite cost is null.
pub fn summary_json(
    problem: &Problem,
    found: &Found,
    flown: &crate::sim::SimResult,
    seconds: f64,
) -> serde_json::Value {
    use serde_json::{Map, Value, json};
    let finite = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    let g = problem.scenario(found.best.design).controller.model.g;
    let cubic = found.best.design.cubic();
    let c = crate::control::placement::channel_coefficients(&cubic, g, 0.0);
    let mut presets = Map::new();
    for (pr, cost) in &found.presets {
        presets.insert(
            pr.name().into(),
            json!({
                "cost": finite(*cost),
                "design": pr.design(),
                "inside_region": problem.admits(&pr.design()),
            }),
        );
    }
    json!({
        "best": {
            "design": found.best.design,
            "poles": found.best.design.poles().iter().map(|z| json!({"re": z.re, "im": z.im})).collect::<Vec<_>>(),
            "polynomial": cubic,
            "coefficients_at_hover": {"c1": c[0], "c2": c[1], "c3": c[2], "c4": c[3]},
            "cost": finite(found.best.cost),
            "metrics": flown.metrics,
            "outcome": flown.outcome,
            "limits": problem.limits_at(&found.best.design).iter().map(|l| l.key()).collect::<Vec<_>>(),
        },
        "region": {"max_pole": problem.max_pole, "min_zeta": problem.min_zeta, "min_decay": problem.min_decay},
        "cost": problem.cost.to_string(),
        "robust": problem.robust,
        "max_pole": problem.max_pole,
        "presets": presets,
        "evals": found.path.len(),
        "runs": found.runs,
        "seconds": seconds,
        "stopped": found.stopped,
        "path": found.path.iter().map(|e| json!({"design": e.design, "cost": finite(e.cost), "start": e.start})).collect::<Vec<_>>(),
    })
}
