//! The stability boundary: the largest spread of the plant's mass, inertias
//! and drag at which every draw of a fixed set still flies the whole run
//! within a stated spec, found by bisection per design.
//!
//! For spread s the draws are those of [`sosmc::montecarlo`] with seed
//! [`SEED`]: each factor is 1 + s·uᵢ with the same uᵢ ∈ [−1, 1] at every s,
//! so the set grows along one line as s grows and "inside" is a question a
//! bisection can answer. The spec: every one of the [`DRAWS`] runs flies the
//! whole duration (no divergence) with RMSE of x and y at most
//! [`TOLERANCE`] times the design's own on the nominal plant. No wind and no
//! noise: the boundary is about the plant error alone.

use crate::study::with_design;
use sosmc::batch::{Row, Spec, Status, Variant};
use sosmc::fastest::rmse_of;
use sosmc::montecarlo::{MAX_SPREAD_PCT, MonteCarlo};
use sosmc::{Design, Scenario};

/// Plants per spread.
pub const DRAWS: usize = 12;
/// Their seed.
pub const SEED: u64 = 11;
/// Bisection steps after the first test at the largest spread.
pub const STEPS: usize = 5;
/// Largest RMSE, as a multiple of the nominal plant's.
pub const TOLERANCE: f64 = 1.25;

/// One design's boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundary {
    pub name: String,
    /// RMSE x, y on the nominal plant.
    pub nominal: [f64; 2],
    /// The largest spread, %, found inside the spec (0 when even the
    /// smallest tested is outside).
    pub inside: f64,
    /// The smallest spread, % found outside (None: inside at the largest
    /// spread the Monte Carlo allows, [`MAX_SPREAD_PCT`]).
    pub outside: Option<f64>,
    /// What broke the spec at `outside`.
    pub why: String,
}

/// Why the runs of one spread break the spec (None: they meet it).
fn breach(rows: &[Row], nominal: [f64; 2]) -> Option<String> {
    for r in rows {
        if r.status != Status::Ok {
            return Some(format!("a plant {}: {}", r.status.name(), r.reason));
        }
        let Some([x, y]) = rmse_of(r) else {
            return Some("a plant's RMSE is not a number".into());
        };
        for (axis, v, n) in [("x", x, nominal[0]), ("y", y, nominal[1])] {
            if v > TOLERANCE * n {
                return Some(format!(
                    "a plant's RMSE {axis} {} m above {} × the nominal {} m",
                    sosmc::table::number(v),
                    TOLERANCE,
                    sosmc::table::number(n)
                ));
            }
        }
    }
    None
}

/// The boundary of each (name, design) on `base` (its noise and wind off).
pub fn gather(
    base: &Scenario,
    designs: &[(String, Design)],
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<Vec<Boundary>, String> {
    let mut quiet = base.clone();
    quiet.noise = Default::default();
    quiet.record_every = u32::MAX;
    let scenarios: Vec<Scenario> = designs
        .iter()
        .map(|(_, d)| with_design(&quiet, *d))
        .collect();
    let mut out = nominal(designs, &scenarios, runner)?;
    // Test MAX first, then bisect [inside, outside] for the designs outside it.
    let mut probe: Vec<f64> = vec![MAX_SPREAD_PCT; designs.len()];
    for step in 0..=STEPS {
        let variants = draws(designs, &scenarios, &out, &probe, step)?;
        if variants.is_empty() {
            break;
        }
        let spec = Spec::List(variants.iter().map(|(_, v)| v.clone()).collect());
        let rows = runner(&spec);
        if rows.len() != spec.len() {
            return Err(format!(
                "the boundary's batch returned {} of {} runs",
                rows.len(),
                spec.len()
            ));
        }
        for (i, b) in out.iter_mut().enumerate() {
            let mine: Vec<Row> = variants
                .iter()
                .zip(&rows)
                .filter(|((j, _), _)| *j == i)
                .map(|(_, r)| r.clone())
                .collect();
            if mine.is_empty() {
                continue;
            }
            match breach(&mine, b.nominal) {
                None => b.inside = probe[i],
                Some(why) => {
                    b.outside = Some(probe[i]);
                    b.why = why;
                }
            }
            probe[i] = 0.5 * (b.inside + b.outside.unwrap_or(MAX_SPREAD_PCT));
        }
    }
    Ok(out)
}

/// Each design's boundary before the search: its nominal plant's RMSE flown
/// (an error if it does not fly), nothing found inside or outside yet.
fn nominal(
    designs: &[(String, Design)],
    scenarios: &[Scenario],
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<Vec<Boundary>, String> {
    let rows = runner(&Spec::List(
        designs
            .iter()
            .zip(scenarios)
            .map(|((n, _), sc)| Variant {
                name: n.clone(),
                scenario: sc.clone(),
            })
            .collect(),
    ));
    let mut out: Vec<Boundary> = Vec::new();
    for ((name, _), r) in designs.iter().zip(&rows) {
        let n = rmse_of(r)
            .filter(|_| r.status == Status::Ok)
            .ok_or_else(|| format!("{name}: the nominal run did not fly"))?;
        out.push(Boundary {
            name: name.clone(),
            nominal: n,
            inside: 0.0,
            outside: None,
            why: String::new(),
        });
    }
    Ok(out)
}

/// The plants of search step `step`, each with the index of its design: the
/// same draws at each design's probed spread, for every design at the first
/// step and after it only for those with a breach still to narrow.
fn draws(
    designs: &[(String, Design)],
    scenarios: &[Scenario],
    out: &[Boundary],
    probe: &[f64],
    step: usize,
) -> Result<Vec<(usize, Variant)>, String> {
    let mut variants = Vec::new();
    for (i, sc) in scenarios.iter().enumerate() {
        if step > 0 && out[i].outside.is_none() {
            continue;
        }
        let mc = MonteCarlo::new(
            DRAWS,
            probe[i],
            SEED,
            vec![Variant {
                name: designs[i].0.clone(),
                scenario: sc.clone(),
            }],
        );
        for k in 0..mc.len() {
            let job = mc.job(k);
            let scenario = job.scenario.map_err(|e| format!("{}: {e}", designs[i].0))?;
            variants.push((
                i,
                Variant {
                    name: designs[i].0.clone(),
                    scenario,
                },
            ));
        }
    }
    Ok(variants)
}
