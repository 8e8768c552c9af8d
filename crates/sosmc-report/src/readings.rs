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

use crate::study::{Summary, with_design};
use sosmc::batch::{Row, Spec, Variant};
use sosmc::control::offset::{hold, layer_slopes, static_offset};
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

/// Every further reading's runs.
#[derive(Clone, Debug)]
pub struct Readings {
    /// The static offset, every preset at its own speed, in [`Preset::ALL`]'s order.
    pub offset_own: Vec<Offset>,
    /// The same re-timed to the reference's ω0.
    pub offset_equal: Vec<Offset>,
}

/// The hold of design `d` on `base` (the runs of [`Readings::offset_own`]).
pub fn offset_scenario(base: &Scenario, d: sosmc::Design) -> Scenario {
    let mut sc = hold(&with_design(base, d), FORCE, HOLD);
    sc.record_every = u32::MAX;
    sc
}

fn predicted(sc: &Scenario, d: &sosmc::Design) -> [f64; 2] {
    let psi = sc.reference.waypoints.last().map_or(0.0, |w| w.psi);
    static_offset(&d.cubic(), FORCE, sc.plant.m, psi, layer_slopes(sc))
}

/// Flies every reading on `base` through `runner`.
pub fn gather(base: &Scenario, runner: &dyn Fn(&Spec) -> Vec<Row>) -> Result<Readings, String> {
    let omega0 = shape::omega0(&Preset::Reference.design().cubic());
    let mut designs = Vec::new();
    for p in Preset::ALL {
        designs.push((p.name(), p.design()));
    }
    for p in Preset::ALL {
        let re = shape::retime(&p.design(), omega0).map_err(|e| format!("{}: {e}", p.name()))?;
        designs.push((p.name(), re));
    }
    let mut variants = Vec::new();
    let mut pred = Vec::new();
    for (i, (name, d)) in designs.iter().enumerate() {
        let sc = offset_scenario(base, *d);
        sc.validate()
            .map_err(|e| format!("static offset of {name}: {e}"))?;
        pred.push(predicted(&sc, d));
        let tag = if i < Preset::ALL.len() {
            "own"
        } else {
            "equal"
        };
        variants.push(Variant {
            name: format!("offset/{tag}/{name}"),
            scenario: sc,
        });
    }
    let spec = Spec::List(variants);
    let rows = runner(&spec);
    if rows.len() != spec.len() {
        return Err(format!(
            "the readings' batch returned {} of {} runs",
            rows.len(),
            spec.len()
        ));
    }
    let mut offsets: Vec<Offset> = designs
        .iter()
        .zip(&rows)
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
        .collect();
    let offset_equal = offsets.split_off(Preset::ALL.len());
    Ok(Readings {
        offset_own: offsets,
        offset_equal,
    })
}
