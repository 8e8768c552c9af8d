//! `sosmc bench --throughput`: the field's unit, **quad-steps per second**
//! (one vehicle advanced by one step), on one core and on all of them.
//!
//! Two workloads, each a batch run through `sosmc-batch` exactly as
//! `sosmc batch` and `sosmc montecarlo` run theirs:
//!
//! - `paper`: `--runs` copies of the scenario (by default the paper's run);
//! - `montecarlo`: a Monte Carlo mix of the same size, `reference` and `s33`
//!   on plants within ±20 % (seed 1), where some runs may diverge and stop early;
//! - `sweep`: a pole sweep of about as many cells (the real pole and the pair's
//!   real part from −0.5 to −4, the pair's imaginary part 1), some diverging.
//!
//! Each batch is timed on one lane (every run on its own, the scalar path) and,
//! with `--lanes L` > 1 (4 by default), in lockstep groups of L runs
//! ([`sosmc::lockstep`]), one right after the other, so that the two figures
//! see the same machine.
//!
//! A run's quad-steps are the steps it integrated: every step of a run that
//! flew the whole duration, the steps up to its divergence otherwise
//! (`stopped_at`/dt), none for a refused one. The figure is the batch's
//! quad-steps over its wall time; per core, that over the threads used.
//! This is a measurement, not a test: the figures depend on the machine.

use crate::args::BenchArgs;
use crate::exit::{BadInput, Status, emit};
use crate::overrides;
use serde_json::{Value, json};
use sosmc::batch::{Row, Spec, Status as RowStatus, Variant};
use sosmc::sweep::{Axis, Param, Sweep};
use sosmc::{MonteCarlo, Preset, Scenario};
use std::time::Instant;

/// Spread of the Monte Carlo mix, % of nominal.
const MIX_SPREAD: f64 = 20.0;

/// One timed batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Measure {
    pub workload: &'static str,
    pub threads: usize,
    /// 1: the scalar path; more: lockstep groups of that many runs.
    pub lanes: usize,
    pub runs: usize,
    pub quad_steps: u64,
    pub wall_s: f64,
}

impl Measure {
    /// Quad-steps per second over the batch's wall time.
    pub fn per_s(&self) -> f64 {
        self.quad_steps as f64 / self.wall_s
    }

    /// [`Measure::per_s`] over the threads it ran on.
    pub fn per_core(&self) -> f64 {
        self.per_s() / self.threads as f64
    }

    fn json(&self) -> Value {
        json!({
            "workload": self.workload,
            "threads": self.threads,
            "lanes": self.lanes,
            "runs": self.runs,
            "quad_steps": self.quad_steps,
            "wall_s": self.wall_s,
            "quad_steps_per_s": self.per_s(),
            "quad_steps_per_s_per_core": self.per_core(),
        })
    }
}

/// The steps one row's run integrated (see the module's comment).
pub fn row_steps(row: &Row, sc: &Scenario) -> u64 {
    match (row.status, row.stopped_at) {
        (RowStatus::Invalid, _) => 0,
        (_, Some(t)) => (t / sc.dt).round() as u64,
        (_, None) => sc.steps(),
    }
}

/// The Monte Carlo mix: `runs` runs (half the draws for each of two presets,
/// rounded up).
fn mix(base: &Scenario, runs: usize) -> MonteCarlo {
    let variants = [Preset::Reference, Preset::S33]
        .map(|p| Variant {
            name: p.name().to_string(),
            scenario: base.clone().with_preset(p),
        })
        .to_vec();
    MonteCarlo::new(runs.div_ceil(2), MIX_SPREAD, 1, variants)
}

/// The sweep of about `runs` cells: n × m cells over the real pole and the
/// pair's real part, n = ⌈√runs⌉, m = ⌈runs/n⌉, the pair's imaginary part at 1.
fn grid(base: &Scenario, runs: usize) -> Sweep {
    let n = (runs as f64).sqrt().ceil().max(1.0) as usize;
    let m = runs.div_ceil(n).max(1);
    let axis = |param, count| Axis {
        param,
        from: -0.5,
        to: -4.0,
        count,
    };
    Sweep {
        base: base.clone(),
        x: axis(Param::Real, n),
        y: axis(Param::Re, m),
        hold: vec![(Param::Im, 1.0)],
    }
}

/// Runs every index of `spec` on `threads` threads and `lanes` lanes and
/// counts its quad-steps.
fn measure(workload: &'static str, spec: &Spec, threads: usize, lanes: usize) -> Measure {
    let indices: Vec<usize> = (0..spec.len()).collect();
    let progress = sosmc_batch::Progress::new();
    let t0 = Instant::now();
    let out = sosmc_batch::run_lanes(spec, &indices, threads, lanes, &progress);
    let wall_s = t0.elapsed().as_secs_f64();
    let quad_steps = out
        .rows
        .iter()
        .map(|row| match spec.job(row.run).map(|j| j.scenario) {
            Some(Ok(sc)) => row_steps(row, &sc),
            _ => 0,
        })
        .sum();
    Measure {
        workload,
        threads,
        lanes,
        runs: out.rows.len(),
        quad_steps,
        wall_s,
    }
}

pub fn throughput(a: &BenchArgs) -> Result<Status, BadInput> {
    let sc = overrides::scenario(&a.scenario, &a.design, None)?;
    let runs = a.runs as usize;
    let all = match a.threads {
        0 => sosmc_batch::default_threads(),
        n => n,
    };
    let copies = |n: usize| {
        Spec::List(vec![
            Variant {
                name: sc.name.clone(),
                scenario: sc.clone(),
            };
            n
        ])
    };
    let paper = copies(runs);
    let mc = mix(&sc, runs);
    mc.validate()
        .map_err(|(flag, msg)| BadInput::new(format!("the Monte Carlo mix's {flag}: {msg}")))?;
    let mc = Spec::MonteCarlo(mc);
    let sw = grid(&sc, runs);
    sw.validate()
        .map_err(|(flag, msg)| BadInput::new(format!("the sweep's {flag}: {msg}")))?;
    let sw = Spec::Sweep(Box::new(sw));
    let lanes: Vec<usize> = match usize::from(a.lanes) {
        1 => vec![1],
        l => vec![1, l],
    };
    // Untimed: caches, page faults, the pool's threads.
    for &l in &lanes {
        measure("warm-up", &copies(2 * all * l), all, l);
    }
    let mut results = Vec::new();
    for (name, spec) in [("paper", &paper), ("montecarlo", &mc), ("sweep", &sw)] {
        let threads = if all > 1 { vec![1, all] } else { vec![1] };
        for t in threads {
            for &l in &lanes {
                results.push(measure(name, spec, t, l));
            }
        }
    }
    if a.json {
        let v = json!({
            "scenario": sc.name,
            "unit": "quad-steps per second (one vehicle advanced one step)",
            "dt": sc.dt,
            "mix": {"presets": ["reference", "s33"], "spread_pct": MIX_SPREAD, "seed": 1},
            "sweep": {"x": "real", "y": "re", "from": -0.5, "to": -4.0, "im": 1.0},
            "build": if cfg!(debug_assertions) { "debug" } else { "release" },
            "measures": results.iter().map(Measure::json).collect::<Vec<_>>(),
        });
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut out = crate::run::scenario_line(&sc);
        if cfg!(debug_assertions) {
            out.push_str("note: this is a debug build of the CLI; time a --release build\n");
        }
        out.push_str(&format!(
            "quad-steps per second (one vehicle, one step of {} s); montecarlo: reference and s33, ±{MIX_SPREAD} %, seed 1; sweep: real × re over −0.5…−4, im 1; lanes 1: scalar\n",
            sosmc::scenario::readable(sc.dt)
        ));
        out.push_str(&format!(
            "{:<11} {:>7} {:>5} {:>6} {:>12} {:>9} {:>14} {:>14}\n",
            "workload",
            "threads",
            "lanes",
            "runs",
            "quad-steps",
            "wall s",
            "per s",
            "per s per core"
        ));
        for m in &results {
            out.push_str(&format!(
                "{:<11} {:>7} {:>5} {:>6} {:>12} {:>9.3} {:>14.4e} {:>14.4e}\n",
                m.workload,
                m.threads,
                m.lanes,
                m.runs,
                m.quad_steps,
                m.wall_s,
                m.per_s(),
                m.per_core()
            ));
        }
        emit(&out);
    }
    Ok(Status::Code(0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rows_steps_are_those_it_integrated() {
        let sc = Scenario::default();
        let mut row = Row {
            run: 0,
            group: String::new(),
            params: Vec::new(),
            status: RowStatus::Ok,
            stopped_at: None,
            reason: String::new(),
            metrics: Vec::new(),
        };
        assert_eq!(row_steps(&row, &sc), 50_000);
        row.status = RowStatus::Diverged;
        row.stopped_at = Some(1234.0 * sc.dt);
        assert_eq!(row_steps(&row, &sc), 1234);
        row.status = RowStatus::Invalid;
        row.stopped_at = None;
        assert_eq!(row_steps(&row, &sc), 0);
    }

    #[test]
    fn per_s_and_per_core_are_the_counts_over_the_time() {
        let m = Measure {
            workload: "paper",
            threads: 2,
            lanes: 1,
            runs: 4,
            quad_steps: 200_000,
            wall_s: 0.5,
        };
        assert_eq!(m.per_s(), 400_000.0);
        assert_eq!(m.per_core(), 200_000.0);
    }
}
