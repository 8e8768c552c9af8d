//! The runs behind the claims' further readings ([`crate::verdict::Reading`]):
//! each judged by the verdicts' rule, at each design's own speed and at the
//! reference's.
//!
//! **The static offset** (the steady-state claim): every preset holds the
//! last waypoint for [`HOLD`] s from rest on it while a constant horizontal
//! force [`FORCE`] pushes the plant along world x (unmatched: it enters ẍ, not
//! the torques). The error it rests at is [`sosmc::control::offset`]'s
//! derived offset, e = −(F/m)(p2 cψ² + p1/k)/p0 in x at yaw ψ (and a part in
//! y at ψ ≠ 0); the verdict reads the flight's, the mean |e| of the last 1 s.
//!
//! **The step response** (the step-response claim): the paper says its
//! equation's step response is better, a statement about the linear loop
//! before any flight. The on-surface loop's unit step,
//! T(s) = (p1 s + p0)/(s³ + p2 s² + p1 s + p0), is read for its overshoot and
//! 5 % settling ([`sosmc::control::linear_step::step_shape`]; the held
//! step p0/den, what a waypoint without its derivative flies on the surface,
//! beside it), and the flight is flown again without drag (K1…K6 = 0 in the
//! plant and the controller's model), where the designed poles are the
//! realised ones, beside the paper's K = 1.
//!
//! **§4's condition** (every claim read from the flight, and chattering):
//! the paper's §4 flies its comparison with "disturbance, air drag
//! coefficients" and "added noises", without magnitudes. The lab's reading:
//! drag K = 1 (Table 3, as always), the constant force [`FORCE`] along world
//! x, and the robustness set's measurement noise
//! ([`crate::study::Options::noise_config`]: σ = 0.002 rad, 0.01 rad/s,
//! 5 mm, 0.01 m/s, seed 7), every preset at its own speed and at the
//! reference's, and with the pure sign in the same condition for the
//! chattering claim.

use crate::study::{Summary, with_design};
use sosmc::batch::{Row, Spec, Variant};
use sosmc::control::linear_step::{Loop, StepShape, step_shape};
use sosmc::control::offset::{layer_slopes, static_offset};
use sosmc::control::shape;
use sosmc::{Preset, Scenario};

/// The constant force of the offset's hold, N, world frame (x, y).
pub const FORCE: [f64; 2] = [0.1, 0.0];
/// The hold's length, s: the slowest realised mode (−0.33 with drag, eq. 19
/// as printed) decays by e^−10 within it.
pub const HOLD: f64 = 30.0;

/// One design's hold under the force.
#[derive(Clone, Debug)]
pub struct Offset {
    pub name: String,
    /// The design flown (the preset, or re-timed).
    pub design: sosmc::Design,
    /// The derived offset (e_x, e_y), m, signed.
    pub predicted: [f64; 2],
    pub run: Summary,
}

/// One design's linear loop: the step of T(s) with its zero, and the held step.
#[derive(Clone, Debug)]
pub struct LinearStep {
    pub name: String,
    pub design: sosmc::Design,
    /// T(s) = (p1 s + p0)/den ([`Loop::FedForward`]).
    pub zero: Option<StepShape>,
    /// p0/den ([`Loop::Held`]).
    pub held: Option<StepShape>,
}

/// Every further reading's runs.
#[derive(Clone, Debug)]
pub struct Readings {
    /// The linear loop's step, every preset at its own speed.
    pub linear_own: Vec<LinearStep>,
    /// The same re-timed to the reference's ω0.
    pub linear_equal: Vec<LinearStep>,
    /// §4's condition, every preset at its own speed.
    pub section4_own: Vec<Summary>,
    /// The same re-timed to the reference's ω0.
    pub section4_equal: Vec<Summary>,
    /// §4's condition with the pure sign (Φ = 0), every preset at its own speed.
    pub section4_pure_sign: Vec<Summary>,
    /// The paper's scenario without drag, every preset at its own speed.
    pub no_drag_own: Vec<Summary>,
    /// The same re-timed to the reference's ω0.
    pub no_drag_equal: Vec<Summary>,
    /// The static offset, every preset at its own speed, in [`Preset::ALL`]'s order.
    pub offset_own: Vec<Offset>,
    /// The same re-timed to the reference's ω0.
    pub offset_equal: Vec<Offset>,
}

/// The hold of design `d` on `base` (the runs of [`Readings::offset_own`]).
pub fn offset_scenario(base: &Scenario, d: sosmc::Design) -> Scenario {
    let mut sc = with_design(base, d).held_under(FORCE, HOLD);
    sc.record_every = u32::MAX;
    sc
}

/// `base` flying `d` without drag: K1…K6 = 0 in the plant and in the
/// controller's model (the runs of [`Readings::no_drag_own`]).
pub fn no_drag_scenario(base: &Scenario, d: sosmc::Design) -> Scenario {
    let mut sc = with_design(base, d);
    sc.plant.drag = [0.0; 6];
    sc.controller.model.drag = [0.0; 6];
    sc.record_every = u32::MAX;
    sc
}

/// `base` flying `d` in §4's condition (drag as `base` has it: K = 1; the
/// force [`FORCE`] along world x; the robustness set's noise).
pub fn section4_scenario(base: &Scenario, d: sosmc::Design) -> Scenario {
    let mut sc = with_design(base, d);
    sc.disturbance.wind_force[0] += FORCE[0];
    sc.disturbance.wind_force[1] += FORCE[1];
    sc.noise = crate::study::Options::noise_config();
    sc.record_every = u32::MAX;
    sc
}

/// §4's condition in words.
pub fn section4_text() -> String {
    let n = crate::study::Options::noise_config();
    format!(
        "§4's condition as the lab reads it (the paper gives no magnitudes): the paper's scenario with drag \
         K = 1, a constant {} N force along world x on the plant and measurement noise σ = {} rad, {} rad/s, \
         {} m, {} m/s (seed {})",
        crate::fmt::short(FORCE[0]),
        crate::fmt::short(n.sigma_angle),
        crate::fmt::short(n.sigma_rate),
        crate::fmt::short(n.sigma_position),
        crate::fmt::short(n.sigma_velocity),
        n.seed
    )
}

fn linear(name: &str, d: sosmc::Design) -> LinearStep {
    let c = d.cubic();
    LinearStep {
        name: name.to_string(),
        design: d,
        zero: step_shape(&c, Loop::FedForward),
        held: step_shape(&c, Loop::Held),
    }
}

fn predicted(sc: &Scenario, d: &sosmc::Design) -> [f64; 2] {
    let psi = sc.reference.waypoints.last().map_or(0.0, |w| w.psi);
    static_offset(
        &d.cubic(),
        FORCE,
        sc.plant.m,
        psi,
        layer_slopes(&sc.controller.gains),
    )
}

/// Flies every reading on `base` through `runner`.
pub fn gather(base: &Scenario, runner: &dyn Fn(&Spec) -> Vec<Row>) -> Result<Readings, String> {
    let designs = own_and_equal()?;
    let n = Preset::ALL.len();
    let (variants, pred) = variants(base, &designs)?;
    let spec = Spec::List(variants);
    let rows = runner(&spec);
    if rows.len() != spec.len() {
        return Err(format!(
            "the readings' batch returned {} of {} runs",
            rows.len(),
            spec.len()
        ));
    }
    let named = |rows: &[Row]| -> Vec<Summary> {
        rows.iter()
            .zip(&designs)
            .map(|(r, (name, _))| Summary {
                name: name.to_string(),
                ..Summary::of(r)
            })
            .collect()
    };
    let mut no_drag = named(&rows[..2 * n]);
    let no_drag_equal = no_drag.split_off(n);
    let mut section4 = named(&rows[2 * n..4 * n]);
    let section4_equal = section4.split_off(n);
    let section4_pure_sign = named(&rows[4 * n..5 * n]);
    let mut lin: Vec<LinearStep> = designs.iter().map(|(name, d)| linear(name, *d)).collect();
    let linear_equal = lin.split_off(n);
    let mut offsets = offsets(&designs, &rows[5 * n..], pred);
    let offset_equal = offsets.split_off(n);
    Ok(Readings {
        linear_own: lin,
        linear_equal,
        section4_own: section4,
        section4_equal,
        section4_pure_sign,
        no_drag_own: no_drag,
        no_drag_equal,
        offset_own: offsets,
        offset_equal,
    })
}

/// Every preset's design as published, then each retimed to the
/// reference's ω₀ (equal speed).
fn own_and_equal() -> Result<Vec<(&'static str, sosmc::Design)>, String> {
    let omega0 = shape::omega0(&Preset::Reference.design().cubic());
    let mut designs = Vec::new();
    for p in Preset::ALL {
        designs.push((p.name(), p.design()));
    }
    for p in Preset::ALL {
        let re = shape::retime(&p.design(), omega0).map_err(|e| format!("{}: {e}", p.name()))?;
        designs.push((p.name(), re));
    }
    Ok(designs)
}

/// The readings' runs, in the order `gather` reads their rows: without drag,
/// §4's scenario, §4's with the pure sign (own designs only), and the
/// static-offset holds; with each hold's predicted offset.
#[allow(clippy::type_complexity)]
fn variants(
    base: &Scenario,
    designs: &[(&'static str, sosmc::Design)],
) -> Result<(Vec<Variant>, Vec<[f64; 2]>), String> {
    let n = Preset::ALL.len();
    let mut variants = Vec::new();
    let mut pred = Vec::new();
    for (i, (name, d)) in designs.iter().enumerate() {
        let tag = if i < n { "own" } else { "equal" };
        variants.push(Variant {
            name: format!("no-drag/{tag}/{name}"),
            scenario: no_drag_scenario(base, *d),
        });
    }
    for (i, (name, d)) in designs.iter().enumerate() {
        let tag = if i < n { "own" } else { "equal" };
        variants.push(Variant {
            name: format!("section4/{tag}/{name}"),
            scenario: section4_scenario(base, *d),
        });
    }
    for (name, d) in designs.iter().take(n) {
        let mut sc = section4_scenario(base, *d);
        sc.controller.gains.boundary_layer = 0.0;
        variants.push(Variant {
            name: format!("section4/pure-sign/{name}"),
            scenario: sc,
        });
    }
    for (i, (name, d)) in designs.iter().enumerate() {
        let sc = offset_scenario(base, *d);
        sc.validate()
            .map_err(|e| format!("static offset of {name}: {e}"))?;
        pred.push(predicted(&sc, d));
        let tag = if i < n { "own" } else { "equal" };
        variants.push(Variant {
            name: format!("offset/{tag}/{name}"),
            scenario: sc,
        });
    }
    Ok((variants, pred))
}

/// Each design's static offset: the predicted one beside the flown hold's run.
fn offsets(
    designs: &[(&'static str, sosmc::Design)],
    rows: &[Row],
    pred: Vec<[f64; 2]>,
) -> Vec<Offset> {
    designs
        .iter()
        .zip(rows)
        .zip(pred)
        .map(|(((name, d), r), predicted)| Offset {
            name: name.to_string(),
            design: *d,
            predicted,
            run: Summary {
                name: name.to_string(),
                ..Summary::of(r)
            },
        })
        .collect()
}
