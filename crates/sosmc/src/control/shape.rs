//! Speed and shape of a channel's characteristic polynomial, as two separate
//! axes.
//!
//! Any Hurwitz cubic λ³ + p2 λ² + p1 λ + p0 is a **speed**
//! ω0 = p0^(1/3) and a **shape**: the same polynomial in μ = λ/ω0, divided by
//! ω0³ so that it is monic with constant 1,
//!
//! ```text
//! μ³ + a2 μ² + a1 μ + 1,   a2 = p2/ω0,  a1 = p1/ω0²
//! ```
//!
//! Its poles are the shape's poles times ω0; its step response is the
//! shape's with time divided by ω0. Held steps and RMSE reward speed, so two
//! designs' shapes are compared at equal ω0.
//!
//! A scenario can name a design as `{"shape": NAME | {"a2": .., "a1": ..},
//! "omega0": W}` (see [`ShapedDesign`]). A preset's name is its own shape: the
//! preset re-timed by k = W/ω0_own, every pole times k (coefficients p2·k,
//! p1·k², p0·k³), in the preset's own form, so that re-timing it to its own ω0
//! (k = 1) changes nothing, bit for bit.

use super::linear_step::{Criterion, Loop};
use super::placement::{Cubic, Design, Preset};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};

/// A prototype shape, or a preset's own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeName {
    /// A preset's polynomial, re-timed.
    Preset(Preset),
    /// (μ+1)³: three equal real poles (the reference's shape).
    Binomial,
    /// Third-order Butterworth (μ+1)(μ²+μ+1): poles on the unit circle at 180°, ±120°.
    Butterworth,
    /// Third-order Bessel μ³ + 6μ² + 15μ + 15 made monic with constant 1
    /// (μ → μ·15^(1/3)): maximally flat group delay.
    Bessel,
    /// The standard ITAE form for a step into an all-pole loop: μ³ + 1.75μ² + 2.15μ + 1.
    Itae,
    /// This loop's ITAE-optimal shape for a held step ([`Loop::Held`]).
    ItaeOpt,
    /// This loop's IAE-optimal shape for a held step.
    IaeOpt,
    /// ITAE-optimal with the step's derivative fed forward ([`Loop::FedForward`]).
    /// (That loop has no IAE optimum at fixed ω0: its IAE falls towards 0 as
    /// a1 grows without bound, the zero −1/a1 cancelling ever more of the lag.)
    ItaeOptFf,
}

/// The loop-optimal shapes (a2, a1), found by [`super::linear_step::optimal_shape`]
/// (Nelder–Mead on the quadrature of the linear on-surface loop; docs/model.md).
/// The test `loop_optimal_shapes_are_local_optima` checks each is a local
/// minimum of its criterion (every neighbour 0.5 % away costs more).
/// `cargo run --release -p sosmc --example derive_shapes` prints them.
pub const ITAE_OPT: [f64; 2] = [1.782880, 2.171475];
pub const IAE_OPT: [f64; 2] = [1.479346, 2.090003];
pub const ITAE_OPT_FF: [f64; 2] = [1.802657, 4.076773];

impl ShapeName {
    /// The prototypes, then the presets' own shapes.
    pub fn all() -> Vec<ShapeName> {
        let mut v = vec![
            ShapeName::Binomial,
            ShapeName::Butterworth,
            ShapeName::Bessel,
            ShapeName::Itae,
            ShapeName::ItaeOpt,
            ShapeName::IaeOpt,
            ShapeName::ItaeOptFf,
        ];
        v.extend(Preset::ALL.map(ShapeName::Preset));
        v
    }

    /// The prototypes alone (no preset).
    pub fn prototypes() -> Vec<ShapeName> {
        Self::all()
            .into_iter()
            .filter(|s| !matches!(s, ShapeName::Preset(_)))
            .collect()
    }

    pub fn name(self) -> &'static str {
        match self {
            ShapeName::Preset(p) => p.name(),
            ShapeName::Binomial => "binomial",
            ShapeName::Butterworth => "butterworth",
            ShapeName::Bessel => "bessel",
            ShapeName::Itae => "itae",
            ShapeName::ItaeOpt => "itae-opt",
            ShapeName::IaeOpt => "iae-opt",
            ShapeName::ItaeOptFf => "itae-opt-ff",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            ShapeName::Preset(p) => p.description(),
            ShapeName::Binomial => "binomial (mu+1)^3, three equal real poles",
            ShapeName::Butterworth => "Butterworth, poles on the unit circle",
            ShapeName::Bessel => "Bessel, maximally flat group delay",
            ShapeName::Itae => "standard ITAE form for a step (1.75, 2.15)",
            ShapeName::ItaeOpt => "this loop's ITAE optimum, held step",
            ShapeName::IaeOpt => "this loop's IAE optimum, held step",
            ShapeName::ItaeOptFf => "this loop's ITAE optimum, step derivative fed forward",
        }
    }

    pub fn from_name(s: &str) -> Result<ShapeName, String> {
        Self::all()
            .into_iter()
            .find(|n| n.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::all().iter().map(|n| n.name()).collect();
                format!("unknown shape `{s}` (one of: {})", names.join(", "))
            })
    }

    /// The loop and criterion a loop-optimal shape minimises.
    pub fn optimum_of(self) -> Option<(Loop, Criterion)> {
        match self {
            ShapeName::ItaeOpt => Some((Loop::Held, Criterion::Itae)),
            ShapeName::IaeOpt => Some((Loop::Held, Criterion::Iae)),
            ShapeName::ItaeOptFf => Some((Loop::FedForward, Criterion::Itae)),
            _ => None,
        }
    }

    /// (a2, a1) of the shape.
    pub fn coefficients(self) -> [f64; 2] {
        match self {
            ShapeName::Preset(p) => shape_of(&p.design().cubic()),
            ShapeName::Binomial => [3.0, 3.0],
            ShapeName::Butterworth => [2.0, 2.0],
            ShapeName::Bessel => {
                let w = libm::cbrt(15.0);
                [6.0 / w, 15.0 / (w * w)]
            }
            ShapeName::Itae => [1.75, 2.15],
            ShapeName::ItaeOpt => ITAE_OPT,
            ShapeName::IaeOpt => IAE_OPT,
            ShapeName::ItaeOptFf => ITAE_OPT_FF,
        }
    }

    /// The design of this shape at speed `omega0`.
    pub fn at(self, omega0: f64) -> Result<Design, String> {
        check_omega0(omega0)?;
        match self {
            ShapeName::Preset(p) => retime(&p.design(), omega0),
            s => {
                let [a2, a1] = s.coefficients();
                custom(a2, a1, omega0)
            }
        }
    }
}

/// ω0 = p0^(1/3) of a cubic (NaN when p0 ≤ 0: such a cubic is not Hurwitz).
pub fn omega0(c: &Cubic) -> f64 {
    if c.p0 > 0.0 {
        libm::cbrt(c.p0)
    } else {
        f64::NAN
    }
}

/// The normalised shape (a2, a1) = (p2/ω0, p1/ω0²) of a cubic.
pub fn shape_of(c: &Cubic) -> [f64; 2] {
    let w = omega0(c);
    [c.p2 / w, c.p1 / (w * w)]
}

/// The names of the known shapes that `c`'s shape matches (within 1e-9 relative).
pub fn names_of(c: &Cubic) -> Vec<&'static str> {
    let [a2, a1] = shape_of(c);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + y.abs());
    ShapeName::all()
        .into_iter()
        .filter(|n| {
            let [b2, b1] = n.coefficients();
            close(a2, b2) && close(a1, b1)
        })
        .map(ShapeName::name)
        .collect()
}

/// The shape of `c` as text, μ³ + a2μ² + a1μ + 1 (a2 = p2/ω0, a1 = p1/ω0²),
/// the coefficients written by `num` with `gap` between each and its power of
/// μ, then the names of the known shapes it matches in brackets
/// ("(binomial = reference)"). None when p0 ≤ 0: ω0 = p0^(1/3), and with it
/// the shape, does not exist. The command line and the lab both print it, each
/// with its own number format.
pub fn shape_text(c: &Cubic, num: impl Fn(f64) -> String, gap: &str) -> Option<String> {
    if !omega0(c).is_finite() {
        return None;
    }
    let [a2, a1] = shape_of(c);
    let mut t = format!("μ³ + {}{gap}μ² + {}{gap}μ + 1", num(a2), num(a1));
    let names = names_of(c);
    if !names.is_empty() {
        t.push_str(&format!(" ({})", names.join(" = ")));
    }
    Some(t)
}

fn check_omega0(w: f64) -> Result<(), String> {
    if w.is_finite() && w > 0.0 {
        Ok(())
    } else {
        Err(format!("omega0 must be a finite number > 0, got {w}"))
    }
}

/// The shape μ³ + a2 μ² + a1 μ + 1 at speed ω0: λ³ + a2ω0 λ² + a1ω0² λ + ω0³.
pub fn custom(a2: f64, a1: f64, omega0: f64) -> Result<Design, String> {
    check_omega0(omega0)?;
    if !(a2.is_finite() && a1.is_finite()) {
        return Err(format!(
            "shape a2 and a1 must be finite numbers, got {a2} and {a1}"
        ));
    }
    if !(a2 > 0.0 && a1 > 0.0 && a2 * a1 > 1.0) {
        return Err(format!(
            "shape (a2 {a2}, a1 {a1}) is not Hurwitz: it needs a2 > 0, a1 > 0 and a2·a1 > 1"
        ));
    }
    Ok(Design::Coefficients {
        p2: a2 * omega0,
        p1: a1 * omega0 * omega0,
        p0: omega0 * omega0 * omega0,
    })
}

/// `d` re-timed to speed ω0: every pole times k = ω0/ω0(d), in `d`'s own form
/// (k = 1 returns `d` unchanged, bit for bit). Refused when `d` is not Hurwitz
/// (it has no speed) or ω0 is not a finite number > 0.
pub fn retime(d: &Design, omega0_new: f64) -> Result<Design, String> {
    check_omega0(omega0_new)?;
    let c = d.cubic();
    if !c.is_hurwitz() {
        return Err(format!(
            "the design (p2 {}, p1 {}, p0 {}) is not Hurwitz: it has no speed ω0 to re-time",
            c.p2, c.p1, c.p0
        ));
    }
    let k = omega0_new / omega0(&c);
    Ok(match *d {
        Design::RealPoles(r) => Design::RealPoles(r.map(|v| v * k)),
        Design::RealAndPair { real, re, im } => Design::RealAndPair {
            real: real * k,
            re: re * k,
            im: im * k,
        },
        Design::Coefficients { p2, p1, p0 } => Design::Coefficients {
            p2: p2 * k,
            p1: p1 * k * k,
            p0: p0 * k * k * k,
        },
    })
}

/// A shape as a scenario names it: a name, or its two coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Named(ShapeName),
    Custom { a2: f64, a1: f64 },
}

impl Shape {
    pub fn at(self, omega0: f64) -> Result<Design, String> {
        match self {
            Shape::Named(n) => n.at(omega0),
            Shape::Custom { a2, a1 } => custom(a2, a1, omega0),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CustomShape {
    a2: f64,
    a1: f64,
}

impl<'de> Deserialize<'de> for Shape {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Shape;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a shape name (e.g. \"itae\") or {\"a2\": .., \"a1\": ..}")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Shape, E> {
                ShapeName::from_name(s).map(Shape::Named).map_err(E::custom)
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<Shape, A::Error> {
                let c = CustomShape::deserialize(de::value::MapAccessDeserializer::new(m))?;
                Ok(Shape::Custom { a2: c.a2, a1: c.a1 })
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for Shape {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Shape::Named(n) => s.serialize_str(n.name()),
            Shape::Custom { a2, a1 } => {
                use serde::ser::SerializeStruct;
                let mut st = s.serialize_struct("Shape", 2)?;
                st.serialize_field("a2", a2)?;
                st.serialize_field("a1", a1)?;
                st.end()
            }
        }
    }
}

/// The scenario's `{"shape": .., "omega0": W}` form of a design; it is
/// resolved to a [`Design`] when read (a preset's shape keeps its form).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapedDesign {
    pub shape: Shape,
    pub omega0: f64,
}

impl ShapedDesign {
    pub fn design(&self) -> Result<Design, String> {
        self.shape.at(self.omega0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_shape_text_names_the_shape_and_refuses_a_cubic_without_speed() {
        let reference = Preset::Reference.design().cubic();
        let num = |v: f64| format!("{v}");
        assert_eq!(
            shape_text(&reference, num, "").as_deref(),
            Some("μ³ + 3μ² + 3μ + 1 (binomial = reference)")
        );
        assert_eq!(
            shape_text(&reference, num, " ").as_deref(),
            Some("μ³ + 3 μ² + 3 μ + 1 (binomial = reference)")
        );
        let unnamed = Cubic {
            p2: 2.0,
            p1: 1.0,
            p0: 1.0,
        };
        assert_eq!(
            shape_text(&unnamed, num, "").as_deref(),
            Some("μ³ + 2μ² + 1μ + 1")
        );
        let no_speed = Cubic {
            p0: 0.0,
            ..reference
        };
        assert_eq!(shape_text(&no_speed, num, ""), None);
    }

    #[test]
    fn retiming_a_preset_to_its_own_speed_changes_nothing_bit_for_bit() {
        for p in Preset::ALL {
            let d = p.design();
            let w = omega0(&d.cubic());
            let again = ShapeName::Preset(p).at(w).expect("valid");
            assert_eq!(again, d, "{}", p.name());
            let c0 = d.cubic();
            let c1 = again.cubic();
            assert_eq!(
                (c0.p2.to_bits(), c0.p1.to_bits(), c0.p0.to_bits()),
                (c1.p2.to_bits(), c1.p1.to_bits(), c1.p0.to_bits())
            );
        }
    }

    #[test]
    fn a_shape_at_a_speed_has_that_speed_and_shape() {
        for n in ShapeName::all() {
            let d = n.at(2.0).expect("valid");
            let c = d.cubic();
            assert!((omega0(&c) - 2.0).abs() < 1e-12, "{}", n.name());
            let [a2, a1] = shape_of(&c);
            let [b2, b1] = n.coefficients();
            assert!(
                (a2 - b2).abs() < 1e-12 && (a1 - b1).abs() < 1e-12,
                "{}",
                n.name()
            );
            assert!(c.is_hurwitz(), "{}", n.name());
            assert!(names_of(&c).contains(&n.name()), "{}", n.name());
        }
        // The reference is the binomial shape at ω0 = 2.
        assert_eq!(
            ShapeName::Binomial.at(2.0).unwrap().cubic(),
            Preset::Reference.design().cubic()
        );
        // Butterworth's poles lie on the circle |λ| = ω0.
        for r in ShapeName::Butterworth.at(1.5).unwrap().poles() {
            assert!((r.abs() - 1.5).abs() < 1e-9, "{r}");
        }
    }

    #[test]
    fn loop_optimal_shapes_are_local_optima() {
        use super::super::linear_step::shape_cost;
        for n in ShapeName::prototypes() {
            let Some((l, crit)) = n.optimum_of() else {
                continue;
            };
            let [a2, a1] = n.coefficients();
            let here = shape_cost(a2, a1, l, crit);
            for (d2, d1) in [
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
            ] {
                let there = shape_cost(a2 * (1.0 + 0.005 * d2), a1 * (1.0 + 0.005 * d1), l, crit);
                assert!(
                    there > here,
                    "{}: {there} at ({d2}, {d1}) is not above {here}",
                    n.name()
                );
            }
            // And it beats the textbook forms on its own criterion.
            for other in [
                ShapeName::Binomial,
                ShapeName::Butterworth,
                ShapeName::Bessel,
                ShapeName::Itae,
            ] {
                let [b2, b1] = other.coefficients();
                assert!(
                    shape_cost(b2, b1, l, crit) > here,
                    "{} vs {}",
                    n.name(),
                    other.name()
                );
            }
        }
    }

    #[test]
    fn bad_speeds_and_shapes_are_refused_by_name() {
        for w in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = ShapeName::Itae.at(w).unwrap_err();
            assert!(e.contains("omega0"), "{e}");
        }
        let e = custom(1.0, 0.5, 2.0).unwrap_err();
        assert!(e.contains("not Hurwitz"), "{e}");
        let e = ShapeName::from_name("itea").unwrap_err();
        assert!(
            e.contains("unknown shape `itea`") && e.contains("itae-opt"),
            "{e}"
        );
        assert!(retime(&Design::RealPoles([-1.0, -2.0, 0.5]), 2.0).is_err());
    }
}
