//! The plots' chattering tab: each side's Welch spectra of the commanded
//! torques u2 (y–φ) and u3 (x–θ), with the dominant line measured on them
//! (solid) and the limit cycle the describing function predicts (dashed),
//! and above them the same figures in words (what `sosmc run` prints).
//!
//! The densities are drawn as log₁₀ P: the chattering's lines sit decades
//! above and below one another. Computed the first time the tab is shown
//! for a run ([`Lab::chattering`]), not on every re-run.

use super::{side_color, side_title, warn_color};
use crate::model::chattering::Chatter;
use crate::model::lab::{Lab, Side};
use egui::{RichText, Ui};
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, VLine};
use sosmc::spectrum::{ChatteringSpectrum, Prediction, SignalSpectrum};
use sosmc::table::short;

/// `u3: peak 15.9 Hz (amplitude 2.79)` or `u3: no peak`.
fn measured(name: &str, s: Option<&SignalSpectrum>) -> String {
    match s.and_then(|s| s.dominant) {
        Some(l) => format!(
            "{name} peak {} Hz (amplitude {})",
            short(l.freq),
            short(l.amplitude)
        ),
        None => format!("{name} no peak"),
    }
}

/// `predicted 18.4 Hz (amplitude 2.1, relay; all harmonics 17.3 Hz)`.
fn predicted(p: Option<&Prediction>) -> String {
    let Some(p) = p else {
        return "no prediction (no switching term, or no hover to linearise at)".into();
    };
    match p.cycle {
        Some(c) => format!(
            "predicted {} Hz (amplitude {}, {}{}{})",
            short(c.freq),
            short(c.amplitude_u),
            p.nonlinearity,
            if c.half_rate {
                ", half the control rate"
            } else {
                ""
            },
            p.exact.map_or(String::new(), |e| format!(
                "; all harmonics {} Hz",
                short(e.freq)
            ))
        ),
        None => format!("predicted: no limit cycle ({})", p.nonlinearity),
    }
}

/// The two lines of words for one side.
fn words(ui: &mut Ui, title: &str, c: &ChatteringSpectrum) {
    let sp = c.spectra.as_ref();
    let pr = c.predicted.as_ref();
    ui.label(
        RichText::new(format!(
            "{title}: Σ|Δu|/s u2 {}, u3 {} N·m/s · {} · {}",
            short(c.index.commanded[1]),
            short(c.index.commanded[2]),
            measured("u2", sp.map(|s| &s.u2)),
            measured("u3", sp.map(|s| &s.u3)),
        ))
        .small(),
    );
    ui.label(
        RichText::new(format!(
            "    x–θ (u3) {} · y–φ (u2) {}",
            predicted(pr.map(|p| &p.x_theta)),
            predicted(pr.map(|p| &p.y_phi)),
        ))
        .small()
        .weak(),
    );
}

/// The highest frequency drawn, Hz: three times the highest line measured or
/// predicted on either side (at least 20 Hz, at most the Nyquist frequency),
/// so that a cycle at 16 Hz is not a sliver at the left of a 500 Hz axis
/// while the half-rate flip of the pure sign at 1 kHz still shows. The plot
/// zooms as every plot does.
fn shown_up_to(got: &[(Side, String, &Chatter)]) -> f64 {
    let mut hi: f64 = 0.0;
    let mut nyquist: f64 = 0.0;
    for (_, _, c) in got {
        let s = &c.spectrum;
        nyquist = nyquist.max(s.sample_rate / 2.0);
        if let Some(sp) = &s.spectra {
            for l in [sp.u2.dominant, sp.u3.dominant].into_iter().flatten() {
                hi = hi.max(l.freq);
            }
        }
        if let Some(p) = &s.predicted {
            for cy in [p.x_theta.cycle, p.y_phi.cycle].into_iter().flatten() {
                hi = hi.max(cy.freq);
            }
        }
    }
    (3.0 * hi).max(20.0).min(nyquist.max(20.0))
}

/// The tab: words, then the u2 and u3 spectra side by side.
pub fn chattering_ui(ui: &mut Ui, lab: &Lab) -> egui::Response {
    ui.label(
        RichText::new(
            "Welch spectra of the commanded torques, every step recorded (2 s Hann segments); \
             solid: the strongest line above 1 Hz, dashed: the describing function's limit cycle \
             at hover on the last waypoint",
        )
        .small()
        .weak(),
    );
    let mut got = Vec::new();
    for side in Side::BOTH {
        let title = side_title(lab, side);
        match lab.chattering(side) {
            None => {
                ui.label(RichText::new(format!("{title}: no run")).small());
            }
            Some(Err(e)) => {
                ui.label(
                    RichText::new(format!("{title}: no spectrum: {e}"))
                        .small()
                        .color(warn_color(ui)),
                );
            }
            Some(Ok(c)) => {
                words(ui, &title, &c.spectrum);
                got.push((side, title, c));
            }
        }
    }
    let top = shown_up_to(&got);
    let avail = ui.available_size();
    let gap = ui.spacing().item_spacing.x;
    let w = ((avail.x - gap) / 2.0).max(120.0);
    let h = (avail.y - 4.0).max(90.0);
    let resp = ui.horizontal(|ui| {
        // (title, the density's index in `Chatter::psd`, the prediction's channel)
        for (name, k) in [("u2 (y–φ)", 0usize), ("u3 (x–θ)", 1usize)] {
            Plot::new(("sosmc_spectrum", name))
                .width(w)
                .height(h)
                .x_axis_label("Hz")
                .y_axis_label(format!("log₁₀ P {name}"))
                .y_axis_min_width(36.0)
                .legend(Legend::default())
                .show(ui, |pui| {
                    for (side, title, c) in &got {
                        let color = side_color(*side);
                        let Some(psd) = &c.psd else { continue };
                        let p = &psd[k];
                        let pts: Vec<[f64; 2]> = p
                            .density
                            .iter()
                            .enumerate()
                            .skip(1)
                            .take_while(|(i, _)| p.freq(*i) <= top)
                            .filter(|(_, d)| **d > 0.0)
                            .map(|(i, d)| [p.freq(i), d.log10()])
                            .collect();
                        pui.line(
                            Line::new(title.clone(), PlotPoints::new(pts))
                                .color(color)
                                .width(1.2),
                        );
                        let sp = c.spectrum.spectra.as_ref();
                        let line =
                            sp.and_then(|s| if k == 0 { s.u2.dominant } else { s.u3.dominant });
                        if let Some(l) = line {
                            pui.vline(VLine::new("", l.freq).color(color).width(1.0));
                        }
                        let pr = c.spectrum.predicted.as_ref();
                        let cycle = pr.and_then(|p| {
                            if k == 0 {
                                p.y_phi.cycle
                            } else {
                                p.x_theta.cycle
                            }
                        });
                        if let Some(cy) = cycle {
                            pui.vline(
                                VLine::new("predicted (dashed)", cy.freq)
                                    .color(color.gamma_multiply(0.7))
                                    .style(LineStyle::dashed_loose())
                                    .width(1.0),
                            );
                        }
                    }
                });
        }
    });
    resp.response
}
