//! The runs that make the verdicts fair: every preset re-timed to the
//! reference's speed, the stability margins of every design at both speeds,
//! and every preset flown with the pure sign.
//!
//! **Equal speed.** A design's speed is ω0 = p0^(1/3) and its shape the
//! polynomial of μ = λ/ω0 ([`sosmc::control::shape`]). The reference (λ+2)³
//! has ω0 = 2, the paper's readings 1.34–1.71; held steps and RMSE reward
//! speed, so a verdict at each design's own ω0 is largely one about
//! bandwidth. Every preset is flown again re-timed to the reference's ω0
//! (every pole times ω0_ref/ω0, [`sosmc::control::shape::retime`]), so the
//! same rule then compares shapes alone.
//!
//! **Margins.** Gain, phase and delay margins of the linearised loop broken
//! at the actuator input ([`sosmc::margins`]), at hover on the last
//! waypoint; the verdict on "better flight stability" reads the x–θ and y–φ
//! channels' delay and phase margins (higher is better).
//!
//! **Prototypes.** The classical shapes and this loop's own optima
//! ([`sosmc::control::shape::ShapeName::prototypes`]) flown at the same
//! speed, so the report's speed-and-shape table sets the paper's shapes
//! beside them.
//!
//! **Pure sign.** The paper says the saturation function removes the
//! chattering of the torque inputs; each preset is flown with Φ = 0 (the
//! pure sign) so its chattering can be set against the nominal run's.

use crate::study::{Summary, hover_pose, with_design};
use sosmc::batch::{Row, Spec, Variant};
use sosmc::control::shape;
use sosmc::margins::Margins;
use sosmc::{Preset, Scenario};
use std::collections::BTreeMap;

/// One design's margins at its own speed and at the reference's.
#[derive(Clone, Debug)]
pub struct DesignMargins {
    pub name: String,
    /// The design's speed ω0 = p0^(1/3).
    pub omega0: f64,
    pub own: Result<Margins, String>,
    pub equal: Result<Margins, String>,
}

/// The fair comparison's runs.
#[derive(Clone, Debug)]
pub struct Fair {
    /// The reference's speed, every preset's speed in [`Fair::equal_speed`].
    pub omega0: f64,
    /// Every preset re-timed to [`Fair::omega0`], in [`Preset::ALL`]'s order.
    pub equal_speed: Vec<Summary>,
    /// Every preset with the pure sign (Φ = 0), in [`Preset::ALL`]'s order.
    pub pure_sign: Vec<Summary>,
    pub margins: Vec<DesignMargins>,
    /// The prototype shapes at [`Fair::omega0`] (the binomial is the
    /// reference itself), each with its margins.
    pub prototypes: Vec<(Summary, Result<Margins, String>)>,
}

/// The channels the verdicts read, and the axis suffix of their keys.
pub const CHANNELS: [(&str, &str); 2] = [("x-theta", "x"), ("y-phi", "y")];

/// The margin keys of the verdicts: `margin.delay.x` (s), `margin.phase.x`
/// (degrees), the same for y. Higher is better; a margin that no delay or
/// phase reaches is +∞, an unstable loop has 0.
pub fn margin_values(m: &Result<Margins, String>) -> BTreeMap<String, f64> {
    let mut v = BTreeMap::new();
    for (channel, axis) in CHANNELS {
        let (delay, phase) = match m {
            Ok(Margins::Stable { channels }) => {
                match channels.iter().find(|c| c.channel == channel) {
                    Some(c) => (
                        c.delay.unwrap_or(f64::INFINITY),
                        c.phase_deg.unwrap_or(f64::INFINITY),
                    ),
                    None => continue,
                }
            }
            Ok(Margins::Unstable { .. }) => (0.0, 0.0),
            Err(_) => continue,
        };
        v.insert(format!("margin.delay.{axis}"), delay);
        v.insert(format!("margin.phase.{axis}"), phase);
    }
    v
}

/// Whether a verdict key is better when higher (the margins).
pub fn higher_is_better(key: &str) -> bool {
    key.starts_with("margin.") || key == "boundary.spread"
}

fn margins_of(sc: &Scenario) -> Result<Margins, String> {
    sosmc::margins::tilt_margins(sc, hover_pose(sc)).map_err(|e| e.to_string())
}

/// Flies the fair comparison on `base` through `runner`.
pub fn gather(base: &Scenario, runner: &dyn Fn(&Spec) -> Vec<Row>) -> Result<Fair, String> {
    let omega0 = shape::omega0(&Preset::Reference.design().cubic());
    let quiet = |mut sc: Scenario| {
        sc.record_every = u32::MAX;
        sc
    };
    let mut variants = Vec::new();
    let mut margins = Vec::new();
    for p in Preset::ALL {
        let d = p.design();
        let re = shape::retime(&d, omega0).map_err(|e| format!("{}: {e}", p.name()))?;
        let own_sc = with_design(base, d);
        let equal_sc = with_design(base, re);
        margins.push(DesignMargins {
            name: p.name().into(),
            omega0: shape::omega0(&d.cubic()),
            own: margins_of(&own_sc),
            equal: margins_of(&equal_sc),
        });
        variants.push(Variant {
            name: format!("equal-speed/{}", p.name()),
            scenario: quiet(equal_sc),
        });
    }
    for p in Preset::ALL {
        let mut sc = with_design(base, p.design());
        sc.controller.gains.boundary_layer = 0.0;
        variants.push(Variant {
            name: format!("pure-sign/{}", p.name()),
            scenario: quiet(sc),
        });
    }
    let protos: Vec<shape::ShapeName> = shape::ShapeName::prototypes()
        .into_iter()
        .filter(|s| *s != shape::ShapeName::Binomial)
        .collect();
    let mut proto_margins = Vec::new();
    for s in &protos {
        let d = s.at(omega0).map_err(|e| format!("{}: {e}", s.name()))?;
        let sc = with_design(base, d);
        proto_margins.push(margins_of(&sc));
        variants.push(Variant {
            name: format!("prototype/{}", s.name()),
            scenario: quiet(sc),
        });
    }
    let spec = Spec::List(variants);
    let rows = runner(&spec);
    if rows.len() != spec.len() {
        return Err(format!(
            "the fair comparison's batch returned {} of {} runs",
            rows.len(),
            spec.len()
        ));
    }
    let n = Preset::ALL.len();
    let named = |rows: &[Row]| -> Vec<Summary> {
        rows.iter()
            .zip(Preset::ALL)
            .map(|(r, p)| Summary {
                name: p.name().into(),
                ..Summary::of(r)
            })
            .collect()
    };
    let prototypes = rows[2 * n..]
        .iter()
        .zip(&protos)
        .zip(proto_margins)
        .map(|((r, s), m)| {
            (
                Summary {
                    name: s.name().into(),
                    ..Summary::of(r)
                },
                m,
            )
        })
        .collect();
    Ok(Fair {
        omega0,
        equal_speed: named(&rows[..n]),
        pure_sign: named(&rows[n..2 * n]),
        margins,
        prototypes,
    })
}
