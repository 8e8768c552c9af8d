//! One channel's poles (x–θ or y–φ): three real poles, or a real pole and a
//! complex pair Re ± Im·j, with the live design figures beside them.
//!
//! The channel's characteristic polynomial is λ³ + p2 λ² + p1 λ + p0
//! (see `sosmc::control::placement`); it is stable iff Hurwitz:
//! p2 > 0, p0 > 0 and p2·p1 > p0.

use super::field::NumRow;
use super::{fmt_num, good_color, warn_color};
use egui::{RichText, Ui};
use sosmc::{ChannelDesign, Design};

/// Slider range for a pole's real part: reaches into the right half-plane on purpose.
pub const RE_SLIDER: std::ops::RangeInclusive<f64> = -8.0..=1.0;
pub const RE_VALID: std::ops::RangeInclusive<f64> = -100.0..=100.0;
pub const IM_SLIDER: std::ops::RangeInclusive<f64> = 0.05..=8.0;
pub const IM_VALID: std::ops::RangeInclusive<f64> = 0.001..=100.0;

/// Which channel; names the widgets (`pole_xtheta_1` …) and accessible names ("x–θ pole 1" …).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    XTheta,
    YPhi,
}

impl Channel {
    pub fn title(self) -> &'static str {
        match self {
            Channel::XTheta => "x–θ",
            Channel::YPhi => "y–φ",
        }
    }
    pub fn widget(self, i: usize) -> &'static str {
        const XT: [&str; 3] = ["pole_xtheta_1", "pole_xtheta_2", "pole_xtheta_3"];
        const YP: [&str; 3] = ["pole_yphi_1", "pole_yphi_2", "pole_yphi_3"];
        match self {
            Channel::XTheta => XT[i.min(2)],
            Channel::YPhi => YP[i.min(2)],
        }
    }
    /// Accessible name of pole slider `i` (0-based).
    pub fn pole_name(self, i: usize) -> String {
        format!("{} pole {}", self.title(), i + 1)
    }
}

/// The design written as poles: coefficients are turned into their roots
/// (the real one first when there is a complex pair).
pub fn to_pole_form(d: Design) -> Design {
    match d {
        Design::Coefficients { .. } => {
            let r = d.cubic().roots();
            if r[1].im.abs() > 1e-9 {
                Design::RealAndPair {
                    real: r[0].re,
                    re: r[1].re,
                    im: r[1].im.abs(),
                }
            } else {
                Design::RealPoles([r[0].re, r[1].re, r[2].re])
            }
        }
        other => other,
    }
}

/// Moves pole `i` (0 = the real pole of a pair design; 1, 2 = the pair) to `re + im·j`.
/// A real pole stays on the real axis; the pair stays conjugate with Im > 0.
pub fn move_pole(d: Design, i: usize, re: f64, im: f64) -> Design {
    match to_pole_form(d) {
        Design::RealPoles(mut r) => {
            r[i.min(2)] = re;
            Design::RealPoles(r)
        }
        Design::RealAndPair { real, re: a, im: b } => {
            if i == 0 {
                Design::RealAndPair {
                    real: re,
                    re: a,
                    im: b,
                }
            } else {
                Design::RealAndPair {
                    real,
                    re,
                    im: im.abs().max(*IM_VALID.start()),
                }
            }
        }
        c @ Design::Coefficients { .. } => c,
    }
}

/// The design's speed and shape: ω0 = p0^(1/3) and the monic polynomial of
/// μ = λ/ω0 with constant 1, μ³ + a2 μ² + a1 μ + 1 (a2 = p2/ω0, a1 = p1/ω0²),
/// named when it is a prototype's or a preset's (`sosmc::control::shape`).
/// Held steps reward speed; the shape is what a comparison at equal ω0 judges.
pub fn speed_shape_text(c: &sosmc::Cubic) -> String {
    use sosmc::control::shape::{omega0, shape_text};
    match shape_text(c, |v| fmt_num(v, 3), " ") {
        Some(shape) => format!("ω0 {} rad/s · shape {shape}", fmt_num(omega0(c), 3)),
        None => "ω0: none (p0 ≤ 0)".into(),
    }
}

/// The live figures of a design: polynomial, speed and shape, Hurwitz, ζ and
/// ωn, predicted settling.
pub fn design_info_ui(ui: &mut Ui, d: &Design) {
    let cd = ChannelDesign::of(d);
    let c = cd.cubic;
    ui.label(
        RichText::new(format!(
            "λ³ + {} λ² + {} λ + {}",
            fmt_num(c.p2, 3),
            fmt_num(c.p1, 3),
            fmt_num(c.p0, 3)
        ))
        .monospace(),
    );
    ui.label(RichText::new(speed_shape_text(&c)).small());
    ui.horizontal_wrapped(|ui| {
        if cd.hurwitz {
            ui.label(RichText::new("Hurwitz (stable)").color(good_color(ui)));
        } else {
            ui.label(
                RichText::new("not Hurwitz: unstable")
                    .strong()
                    .color(warn_color(ui)),
            );
        }
        if let (Some(z), Some(w)) = (cd.zeta, cd.wn) {
            ui.label(format!("ζ {}  ωn {} rad/s", fmt_num(z, 3), fmt_num(w, 3)));
        }
        match cd.settling_estimate {
            Some(ts) => ui.label(format!("2% settling ≈ {} s", fmt_num(ts, 2))),
            None => ui.label("2% settling: never"),
        };
    });
}

/// Editor for one channel's poles. Returns true when the design changed.
pub fn channel_ui(ui: &mut Ui, ch: Channel, design: &mut Design) -> bool {
    let mut changed = false;
    let shown = to_pole_form(*design);
    let is_pair = matches!(shown, Design::RealAndPair { .. });
    ui.horizontal(|ui| {
        ui.label(RichText::new(ch.title()).strong());
        if let Design::Coefficients { .. } = design {
            ui.label(RichText::new("(given as coefficients)").small().weak());
        }
        let mut pair = is_pair;
        ui.selectable_value(&mut pair, false, "3 real");
        ui.selectable_value(&mut pair, true, "real + pair");
        if pair != is_pair {
            *design = match shown {
                Design::RealPoles([p1, p2, p3]) => Design::RealAndPair {
                    real: p1,
                    re: 0.5 * (p2 + p3),
                    im: (0.5 * (p2 - p3).abs()).max(1.0),
                },
                Design::RealAndPair { real, re, .. } => Design::RealPoles([real, re, re]),
                c => c,
            };
            changed = true;
        }
    });
    let mut vals = match shown {
        Design::RealPoles(r) => r,
        Design::RealAndPair { real, re, im } => [real, re, im],
        Design::Coefficients { .. } => [0.0; 3],
    };
    let labels: [&str; 3] = if is_pair {
        ["real", "Re", "Im"]
    } else {
        ["pole 1", "pole 2", "pole 3"]
    };
    for (i, label) in labels.into_iter().enumerate() {
        let (range, valid, tip) = if is_pair && i == 2 {
            (
                IM_SLIDER,
                IM_VALID,
                "imaginary part of the pair Re ± Im·j (> 0)",
            )
        } else {
            (RE_SLIDER, RE_VALID, "real part (< 0 is stable)")
        };
        let name = ch.pole_name(i);
        let row = NumRow::new(&name, &mut vals[i])
            .label(label)
            .range(range)
            .accept(valid)
            .tip(tip)
            .record(ch.widget(i));
        if ui.add(row).changed() {
            *design = if is_pair {
                Design::RealAndPair {
                    real: vals[0],
                    re: vals[1],
                    im: vals[2],
                }
            } else {
                Design::RealPoles(vals)
            };
            changed = true;
        }
    }
    design_info_ui(ui, design);
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use sosmc::Preset;

    #[test]
    fn coefficient_presets_become_their_roots() {
        let d = Preset::S33.design();
        let p = to_pole_form(d);
        let (a, b) = (d.cubic(), p.cubic());
        assert!(
            (a.p2 - b.p2).abs() < 1e-9 && (a.p1 - b.p1).abs() < 1e-9 && (a.p0 - b.p0).abs() < 1e-9
        );
        assert!(matches!(p, Design::RealAndPair { .. }));
    }

    #[test]
    fn moving_keeps_the_form() {
        let d = move_pole(Preset::Reference.design(), 1, 0.5, 3.0);
        assert_eq!(d, Design::RealPoles([-2.0, 0.5, -2.0]));
        assert!(!d.cubic().is_hurwitz());
        let d = move_pole(Preset::Eq19Complex.design(), 2, -1.0, -0.0);
        assert_eq!(
            d,
            Design::RealAndPair {
                real: -0.5,
                re: -1.0,
                im: 0.001
            }
        );
    }
}
