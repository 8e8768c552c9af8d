//! The Sweep tab's state: a pole-grid sweep of controller B's x–θ polynomial
//! (y–φ linked), one full run per cell, coloured by one metric or a weighted
//! cost.
//!
//! The grid itself is the core's [`Sweep`] (its axes, holds and the cells'
//! designs), flown as a `Spec::Sweep` by the same [`Runner`] as the
//! Robustness study, so its rows are the CLI's `sosmc sweep` rows. What is
//! held defaults to B's current design ([`sosmc::sweep::Coords::of`]), so the grid passes
//! through B's own poles. A loop sweep (control rate, delay, motor τ) flies
//! B's own design in every cell, its holds defaulting to B's loop
//! ([`Sweep::base_value`]); a click gives B the cell's loop. Everything the user sets is checked by the core
//! ([`Sweep::validate`], [`Cost::with_weights`]) before a run starts: a
//! refusal shows the core's message and runs nothing.

use super::runner::Runner;
use crate::model::lab::{Lab, Side};
use sosmc::batch::{Cell, Row, Spec, Status, metric_keys};
use sosmc::cost::Cost;
use sosmc::sweep::{Axis, Family, Param, Sweep, loop_axes};
use sosmc::{ControllerKind, Scenario};
use std::sync::Arc;

/// The metrics the tab's picker offers (any metric key works through the hook).
pub const METRICS: [&str; 10] = [
    "rmse.x",
    "rmse.y",
    "steady_state_error.x",
    "steady_state_error.y",
    "settling_time.x",
    "settling_time.y",
    "peak_tilt.theta",
    "peak_tilt.phi",
    "chattering.u2",
    "effort.u2",
];

/// What colours the grid.
#[derive(Clone, Debug, PartialEq)]
pub enum Measure {
    /// One metric, by its key in `metric_keys`.
    Metric(String),
    /// The weighted cost of [`Weights`].
    Cost,
}

impl Measure {
    /// `rmse.x`, or `cost` for the weighted cost.
    pub fn key(&self) -> &str {
        match self {
            Measure::Metric(k) => k,
            Measure::Cost => "cost",
        }
    }

    /// Reads a metric key or `cost`; an unknown name is refused with the list.
    pub fn parse(s: &str) -> Result<Measure, String> {
        if s == "cost" {
            return Ok(Measure::Cost);
        }
        let keys = metric_keys();
        if keys.iter().any(|k| k == s) {
            Ok(Measure::Metric(s.to_string()))
        } else {
            Err(format!(
                "unknown metric `{s}` (cost, or one of: {})",
                keys.join(", ")
            ))
        }
    }
}

/// Weights of the cost's terms, in the core's `--weights` names (a group such
/// as `chattering` is u2 and u3 together).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    pub rmse_x: f64,
    pub rmse_y: f64,
    pub chattering: f64,
    pub tilt: f64,
    pub effort: f64,
    pub settling: f64,
    pub steady: f64,
}

impl Default for Weights {
    /// The core's default cost ([`sosmc::cost::DEFAULT`]): RMSE x + y,
    /// 0.001 per N·m of chattering and 1 per rad of peak tilt; effort,
    /// settling and steady-state error count only once the user weights them.
    fn default() -> Self {
        Self {
            rmse_x: 1.0,
            rmse_y: 1.0,
            chattering: 0.001,
            tilt: 1.0,
            effort: 0.0,
            settling: 0.0,
            steady: 0.0,
        }
    }
}

impl Weights {
    /// (name as the core reads it, label). The groups are the core's:
    /// chattering and effort of u2 and u3, peak tilt of φ and θ, settling and
    /// steady-state error of x and y.
    pub const NAMES: [(&'static str, &'static str); 7] = [
        ("rmse.x", "RMSE x"),
        ("rmse.y", "RMSE y"),
        ("chattering", "chattering"),
        ("tilt", "peak tilt"),
        ("effort", "effort"),
        ("settling", "settling"),
        ("steady", "steady-state"),
    ];

    pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "rmse.x" => &mut self.rmse_x,
            "rmse.y" => &mut self.rmse_y,
            "chattering" => &mut self.chattering,
            "tilt" => &mut self.tilt,
            "effort" => &mut self.effort,
            "settling" => &mut self.settling,
            "steady" => &mut self.steady,
            _ => return None,
        })
    }

    pub fn get(&self, name: &str) -> f64 {
        let mut w = *self;
        w.get_mut(name).map_or(0.0, |v| *v)
    }

    /// The `NAME=W,…` text of the core's `--weights`.
    pub fn text(&self) -> String {
        Self::NAMES
            .iter()
            .map(|(n, _)| format!("{n}={}", self.get(n)))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// The core's cost of these weights: its message for a negative or
    /// non-finite weight; refused when every weight is 0 (a cost of 0
    /// everywhere ranks nothing).
    pub fn cost(&self) -> Result<Cost, String> {
        let c = Cost { terms: Vec::new() }.with_weights(&self.text())?;
        if c.terms.iter().all(|(w, _)| *w == 0.0) {
            return Err("every weight is 0: give at least one a weight > 0".into());
        }
        Ok(Cost {
            terms: c.terms.into_iter().filter(|(w, _)| *w > 0.0).collect(),
        })
    }
}

/// The sweep's controls, as the user set them.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSettings {
    pub x: Axis,
    pub y: Axis,
    /// What is held beyond the axes: a parameter and its value (None: B's
    /// current value, [`sosmc::sweep::Coords::of`] of B's x–θ design). No hold: the core
    /// takes what is left from the base design.
    pub hold: Option<(Param, Option<f64>)>,
    pub measure: Measure,
    pub weights: Weights,
}

impl Default for SweepSettings {
    /// The slow real pole against the pair's real part, the pair's imaginary
    /// part held at B's: the paper's design question.
    fn default() -> Self {
        Self {
            x: Axis {
                param: Param::Real,
                from: -0.3,
                to: -3.0,
                count: 12,
            },
            y: Axis {
                param: Param::Re,
                from: -1.0,
                to: -4.0,
                count: 12,
            },
            hold: Some((Param::Im, None)),
            measure: Measure::Metric("rmse.x".into()),
            weights: Weights::default(),
        }
    }
}

impl SweepSettings {
    /// The hold's value now (B's own when the user set none).
    pub fn hold_value(&self, b: &Scenario) -> Option<(Param, f64)> {
        self.hold
            .map(|(p, v)| (p, v.unwrap_or_else(|| Sweep::base_value(b, p))))
    }

    /// The core's sweep of these settings over B's scenario `b`, or the core's
    /// refusal (and the cost's, for the weighted cost).
    pub fn build(&self, b: &Scenario) -> Result<(Sweep, Option<Cost>), String> {
        let mut base: Scenario = b.clone();
        // The cells are SOSMC designs whatever B flies now (as `sosmc sweep`).
        base.controller.kind = ControllerKind::Sosmc;
        let sweep = Sweep {
            base,
            x: self.x,
            y: self.y,
            hold: self.hold_value(b).into_iter().collect(),
        };
        sweep
            .validate()
            .map_err(|(what, why)| format!("{what}: {why}"))?;
        let cost = match self.measure {
            Measure::Cost => Some(self.weights.cost().map_err(|e| format!("cost: {e}"))?),
            Measure::Metric(_) => None,
        };
        Ok((sweep, cost))
    }
}

/// Whether a grid or a search of B's x–θ design over `a` and one over `b`
/// fly the same context: the scenarios equal but for what every cell sets
/// itself (the x–θ design, y–φ linked, the SOSMC as controller), what an
/// SOSMC cell does not use (the PID's and the super-twisting's gains) and the trajectory's decimation
/// (no metric reads it). Picking a cell or applying an optimum changes only
/// those, so it does not make the grid shown stale; a new gain, Φ,
/// reference or plant does. It compares in place (it runs every frame, and
/// a CSV reference can hold many samples): the destructuring names every
/// field, so a field added to the scenario must be placed here.
pub fn same_context(a: &Scenario, b: &Scenario) -> bool {
    let Scenario {
        name,
        duration,
        dt,
        integrator,
        control_update,
        rk45,
        record_every: _,
        initial,
        plant,
        controller,
        reference,
        disturbance,
        noise,
        sensors,
        mixer,
        limits,
    } = a;
    let sosmc::scenario::ControllerConfig {
        kind: _,
        pid: _,
        super_twisting: _,
        model,
        gains,
        placement,
    } = controller;
    let sosmc::Placement {
        x_theta: _,
        y_phi: _,
        drag_aware,
        yaw_frame,
        schedule,
    } = placement;
    let (bc, bp) = (&b.controller, &b.controller.placement);
    *name == b.name
        && *duration == b.duration
        && *dt == b.dt
        && *integrator == b.integrator
        && *control_update == b.control_update
        && *rk45 == b.rk45
        && *initial == b.initial
        && *plant == b.plant
        && *model == bc.model
        && *gains == bc.gains
        && *drag_aware == bp.drag_aware
        && *yaw_frame == bp.yaw_frame
        && *schedule == bp.schedule
        && *reference == b.reference
        && *disturbance == b.disturbance
        && *noise == b.noise
        && *sensors == b.sensors
        && *mixer == b.mixer
        && *limits == b.limits
}

/// [`same_context`] for a loop sweep: B may differ from the base in the
/// loop fields the sweep sets (a picked cell's), not in anything else; B's
/// design must be the base's, which every cell flies.
pub fn same_loop_context(sw: &Sweep, b: &Scenario) -> bool {
    use sosmc::actuation::MotorConfig;
    let mut a = sw.base.clone();
    // The base with B's swept fields copied over (not through their values,
    // which 1/(1/T) need not give back to the bit): equal to B unless B
    // differs elsewhere.
    for p in sw
        .hold
        .iter()
        .map(|(p, _)| *p)
        .chain([sw.x.param, sw.y.param])
    {
        let (am, bm) = (&mut a.mixer, &b.mixer);
        match p {
            Param::ControlRate => am.control_period = bm.control_period,
            Param::Delay => am.delay = bm.delay,
            Param::MotorTau => match (&mut am.motor, bm.motor) {
                (Some(m), Some(o)) => m.tau = o.tau,
                // The axis gave motors to a base without: a bare lag.
                (None, Some(o))
                    if o == MotorConfig {
                        tau: o.tau,
                        ..MotorConfig::lag(1.0)
                    } =>
                {
                    am.motor = Some(o)
                }
                _ => {}
            },
            // The sensor axes: B's sensors, when the base's (or the default
            // sensors an axis gives a base without) differ from them only there.
            Param::FixLatency | Param::ImuNoise => {
                if let Some(bs) = b.sensors {
                    let mut s = a.sensors.unwrap_or_default();
                    if p == Param::FixLatency {
                        s.position.latency = bs.position.latency;
                    } else {
                        s.imu.gyro_noise = bs.imu.gyro_noise;
                        s.imu.accel_noise = bs.imu.accel_noise;
                    }
                    a.sensors = Some(s);
                }
            }
            _ => {}
        }
    }
    a.controller.placement.x_theta == b.controller.placement.x_theta
        && a.controller.placement.y_phi == b.controller.placement.y_phi
        && same_context(&a, b)
}

/// B's x–θ design.
pub fn b_design(lab: &Lab) -> sosmc::Design {
    lab.scenario(Side::B).controller.placement.x_theta
}

/// What a cell of the grid shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CellState {
    /// Not run yet.
    Pending,
    /// Flew the whole duration: the measure's value.
    Value(f64),
    /// Flew, but the measure has no finite value (a step that never settled).
    Never,
    /// Flew, but the measure has nothing to measure there.
    Absent,
    /// The cell's polynomial is not Hurwitz (not flown).
    Unstable,
    /// The run diverged (stopped early).
    Diverged,
    /// Its numbers name no pole pair (e.g. ζ ≥ 1 with im given).
    NoPair,
}

impl CellState {
    pub fn of(row: &Row, measure: &Measure, cost: Option<&Cost>, col: Option<usize>) -> Self {
        match row.status {
            Status::Ok => {}
            Status::Unstable => return CellState::Unstable,
            Status::Diverged => return CellState::Diverged,
            Status::Invalid => return CellState::NoPair,
        }
        let cell = match (measure, cost) {
            (Measure::Cost, Some(c)) => Cell::Value(c.of_row(row)),
            (Measure::Metric(_), _) => col
                .and_then(|c| row.metrics.get(c).copied())
                .unwrap_or(Cell::Absent),
            (Measure::Cost, None) => Cell::Absent,
        };
        match cell {
            Cell::Value(v) if v.is_finite() => CellState::Value(v),
            Cell::Value(_) | Cell::Never => CellState::Never,
            Cell::Absent => CellState::Absent,
        }
    }

    /// The hook's name of the state.
    pub fn key(self) -> &'static str {
        match self {
            CellState::Pending => "pending",
            CellState::Value(_) => "ok",
            CellState::Never => "never",
            CellState::Absent => "absent",
            CellState::Unstable => "unstable",
            CellState::Diverged => "diverged",
            CellState::NoPair => "no_pair",
        }
    }
}

/// The sweep that ran (or runs).
#[derive(Clone, Debug)]
pub struct SweepRan {
    pub sweep: Sweep,
    pub measure: Measure,
    pub cost: Option<Cost>,
    pub spec: Arc<Spec>,
}

/// Counts of the grid's cells by state, and the best cell.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridSummary {
    /// Flew the whole duration (whatever the measure shows there).
    pub ok: usize,
    pub unstable: usize,
    pub diverged: usize,
    pub no_pair: usize,
    pub pending: usize,
    /// (cell index, value) of the lowest finite value.
    pub best: Option<(usize, f64)>,
    /// The finite values' range (for the colour bar).
    pub range: Option<(f64, f64)>,
}

/// The Sweep tab's state.
#[derive(Default)]
pub struct SweepStudy {
    pub settings: SweepSettings,
    pub runner: Runner,
    pub ran: Option<SweepRan>,
    /// Each cell's state, in run order (x fastest).
    pub cells: Vec<CellState>,
    pub summary: GridSummary,
    /// Rows the cells were last computed from.
    cells_from: usize,
    /// The cell last clicked (its design is B's since).
    pub picked: Option<usize>,
}

impl SweepStudy {
    /// Starts the sweep of the current settings; the core's refusal otherwise
    /// (then nothing changes). Returns the number of cells.
    pub fn start(&mut self, lab: &Lab) -> Result<usize, String> {
        self.start_on(lab, false)
    }

    /// As [`SweepStudy::start`], on the runner's frame backend when `frames`.
    pub fn start_on(&mut self, lab: &Lab, frames: bool) -> Result<usize, String> {
        let (sweep, cost) = self.settings.build(lab.scenario(Side::B))?;
        let spec = Arc::new(Spec::Sweep(Box::new(sweep.clone())));
        let n = spec.len();
        if frames {
            self.runner.start_frames(spec.clone(), (0..n).collect());
        } else {
            self.runner.start(spec.clone(), (0..n).collect());
        }
        self.ran = Some(SweepRan {
            sweep,
            measure: self.settings.measure.clone(),
            cost,
            spec,
        });
        self.cells = vec![CellState::Pending; n];
        self.summary = GridSummary {
            pending: n,
            ..GridSummary::default()
        };
        self.cells_from = 0;
        self.picked = None;
        Ok(n)
    }

    pub fn cancel(&mut self) {
        self.runner.cancel();
    }

    pub fn running(&self) -> bool {
        !self.runner.finished()
    }

    /// Called once per frame whatever tab is shown: takes new rows and
    /// recolours the grid. Returns whether the sweep still runs.
    pub fn tick(&mut self) -> bool {
        self.runner.poll();
        if self.runner.rows().len() != self.cells_from {
            self.recompute();
        }
        self.running()
    }

    /// Recolours the grid from the rows (also after the measure changed).
    pub fn recompute(&mut self) {
        let Some(ran) = &self.ran else {
            return;
        };
        let col = match &ran.measure {
            Measure::Metric(k) => metric_keys().iter().position(|x| x == k),
            Measure::Cost => None,
        };
        let mut cells = vec![CellState::Pending; ran.spec.len()];
        for r in self.runner.rows() {
            if let Some(c) = cells.get_mut(r.run) {
                *c = CellState::of(r, &ran.measure, ran.cost.as_ref(), col);
            }
        }
        self.summary = summarise(&cells);
        self.cells = cells;
        self.cells_from = self.runner.rows().len();
    }

    /// The row of cell k, if it ran.
    pub fn row(&self, k: usize) -> Option<&Row> {
        let rows = self.runner.rows();
        rows.binary_search_by_key(&k, |r| r.run)
            .ok()
            .and_then(|i| rows.get(i))
    }

    /// Run would now fly another grid than the one shown, because of B: its
    /// scenario changed (other than its x–θ design), or B's design changed a
    /// number the grid took from it (a parameter neither on an axis nor held,
    /// or a hold at B's own value).
    pub fn stale(&self, lab: &Lab) -> bool {
        let Some(r) = &self.ran else {
            return false;
        };
        let b = lab.scenario(Side::B);
        let context = match r.sweep.family() {
            Family::Loop => same_loop_context(&r.sweep, b),
            _ => same_context(&r.sweep.base, b),
        };
        if !context {
            return true;
        }
        let mut now = r.sweep.clone();
        now.base = b.clone();
        if now.from_base() != r.sweep.from_base() {
            return true;
        }
        // A hold at B's value (the settings' `None`) follows B's design.
        match (self.settings.hold, r.sweep.hold.first()) {
            (Some((p, None)), Some(&(q, v))) if p == q && p.family() != Family::Loop => {
                Sweep::base_value(b, p) != v
            }
            _ => false,
        }
    }

    /// Refuses a pick of a cell that is not in the sweep shown or names no pair.
    pub fn check_pick(&self, k: usize) -> Result<sosmc::Design, String> {
        let ran = self.ran.as_ref().ok_or("no sweep has run yet")?;
        if k >= ran.sweep.len() {
            return Err(format!(
                "cell {k} is not in the sweep (it has cells 0…{})",
                ran.sweep.len().saturating_sub(1)
            ));
        }
        let cell = ran.sweep.cell(k);
        cell.design
            .ok_or_else(|| format!("cell {k} ({}, {}) names no pole pair", cell.ix, cell.iy))
    }

    /// Sets B's x–θ poles to cell k's design (y–φ linked), or for a loop
    /// sweep B's loop to the cell's (its holds and axis values), which re-runs B.
    pub fn pick(&mut self, lab: &mut Lab, k: usize) -> Result<(), String> {
        let d = self.check_pick(k)?;
        let sw = &self.ran.as_ref().ok_or("no sweep has run yet")?.sweep;
        let next = if sw.family() == Family::Loop {
            let c = sw.cell(k);
            let mut sc = lab.scenario(Side::B).clone();
            for (p, v) in sw.hold.iter().copied().chain([
                (sw.x.param, sw.x.value(c.ix)),
                (sw.y.param, sw.y.value(c.iy)),
            ]) {
                loop_axes::set(&mut sc, p, v);
            }
            sc
        } else {
            crate::model::lab::with_design(lab.scenario(Side::B), d)
        };
        lab.set(Side::B, next)?;
        self.picked = Some(k);
        Ok(())
    }
}

/// Counts and the best finite value of a grid's cells.
pub fn summarise(cells: &[CellState]) -> GridSummary {
    let mut s = GridSummary::default();
    for (k, c) in cells.iter().enumerate() {
        match *c {
            CellState::Pending => s.pending += 1,
            CellState::Unstable => s.unstable += 1,
            CellState::Diverged => s.diverged += 1,
            CellState::NoPair => s.no_pair += 1,
            CellState::Never | CellState::Absent => s.ok += 1,
            CellState::Value(v) => {
                s.ok += 1;
                if s.best.is_none_or(|(_, b)| v < b) {
                    s.best = Some((k, v));
                }
                s.range = Some(match s.range {
                    None => (v, v),
                    Some((lo, hi)) => (lo.min(v), hi.max(v)),
                });
            }
        }
    }
    s
}
