//! The report's section "Chattering, measured and predicted": the reference
//! (λ+2)³ and the paper's s33 flown with the pure sign (Φ = 0) and with the
//! boundary layer through loops where a limit cycle is expected, each run's
//! strongest line of u3 (the x–θ channel's torque) set against the cycle the
//! describing function predicts on the channel linearised at hover
//! (`sosmc::spectrum`: the same analysis as `sosmc run --json`'s
//! `metrics.chattering_spectrum`, and the lab's chattering tab).
//!
//! The runs record every step (the 500 Hz flip of the pure sign at 1 kHz
//! needs it) and are flown here one after another, not through the batch
//! runner: a batch row keeps metrics, not spectra. Eight 50 s runs.

use crate::fmt::{cell, num};
use crate::study::with_design;
use sosmc::actuation::MotorConfig;
use sosmc::spectrum::ChatteringSpectrum;
use sosmc::{Preset, Scenario};
use std::fmt::Write;

/// A loop the section flies: its name, what it sets, and the setting.
pub struct Case {
    pub name: &'static str,
    pub what: &'static str,
    pub apply: fn(&mut Scenario),
}

/// The designs the section flies.
pub const DESIGNS: [Preset; 2] = [Preset::Reference, Preset::S33];

/// The loops, the ideal one first.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "pure sign, 1 kHz",
            what: "Φ = 0 in the paper's loop",
            apply: |sc| sc.controller.gains.boundary_layer = 0.0,
        },
        Case {
            name: "pure sign, 250 Hz, τ = 30 ms",
            what: "Φ = 0, mixer.control_period = 4 ms, mixer.motor.tau = 0.03",
            apply: |sc| {
                sc.controller.gains.boundary_layer = 0.0;
                sc.mixer.control_period = Some(0.004);
                sc.mixer.motor = Some(MotorConfig::lag(0.03));
            },
        },
        Case {
            name: "pure sign, 250 Hz, τ = 20 ms, delay 1 period",
            what: "Φ = 0, 4 ms, τ = 0.02, mixer.delay = 4 ms",
            apply: |sc| {
                sc.controller.gains.boundary_layer = 0.0;
                sc.mixer.control_period = Some(0.004);
                sc.mixer.motor = Some(MotorConfig::lag(0.02));
                sc.mixer.delay = 0.004;
            },
        },
        Case {
            name: "boundary layer, 250 Hz, τ = 30 ms",
            what: "the scenario's Φ, 4 ms, τ = 0.03",
            apply: |sc| {
                sc.mixer.control_period = Some(0.004);
                sc.mixer.motor = Some(MotorConfig::lag(0.03));
            },
        },
    ]
}

/// One design through one case.
#[derive(Clone, Debug)]
pub struct ChatterRun {
    pub case: &'static str,
    pub what: &'static str,
    pub design: &'static str,
    /// The run's analysis, or why it could not be flown.
    pub spectrum: Result<ChatteringSpectrum, String>,
}

/// Flies every case with every design of [`DESIGNS`] on `base`.
pub fn gather(base: &Scenario) -> Vec<ChatterRun> {
    let mut out = Vec::new();
    for c in cases() {
        for p in DESIGNS {
            let mut sc = with_design(base, p.design());
            (c.apply)(&mut sc);
            let spectrum = sosmc::record::run_analysed(&sc, Default::default())
                .map(|(_, s)| s)
                .map_err(|e| e.to_string());
            out.push(ChatterRun {
                case: c.name,
                what: c.what,
                design: p.name(),
                spectrum,
            });
        }
    }
    out
}

/// `15.87 (2.79)`: a frequency in Hz and an amplitude, or `none`.
fn line(f: Option<(f64, f64)>) -> String {
    f.map_or("none".into(), |(f, a)| format!("{} ({})", num(f), num(a)))
}

/// The section.
pub fn chattering_md(runs: &[ChatterRun]) -> String {
    let mut out = String::from(
        "## Chattering, measured and predicted\n\nThe x–θ channel (torque u3, sliding variable s3) of \
         the reference (λ+2)³ and of s33, flown for the whole scenario with every step recorded. \
         *Measured*: the strongest line of u3 above 1 Hz in its Welch spectrum (2 s Hann segments), \
         frequency in Hz and first-harmonic amplitude in N·m. *Predicted*: the limit cycle where the \
         channel's linear part, linearised at hover on the last waypoint with the sample-and-hold, the \
         delay and the motor lag, meets −1/N(A) of the relay (Φ = 0) or the saturation \
         (describing function); *all harmonics*: the relay's cycle with every odd harmonic kept. \
         The describing function assumes the linear part filters the harmonics out; where the \
         control rate is the integration rate and nothing lags, the pure sign flips at half the \
         sample rate, the half-rate cycle the prediction names there (near 500 Hz). With the \
         boundary layer no cycle is predicted (the loop's gain at the phase crossover is below \
         1/slope), and the strongest line is the moves' own. Σ|Δu3|/s is the chattering index \
         (total variation per second).\n\n\
         | loop | what it sets | design | Σ\\|Δu3\\|/s (N·m/s) | measured u3 Hz (amplitude) | predicted Hz (amplitude) | all harmonics Hz | predicted / measured |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in runs {
        let _ = write!(
            out,
            "| {} | {} | `{}` |",
            cell(r.case),
            cell(r.what),
            r.design
        );
        match &r.spectrum {
            Err(e) => {
                let _ = writeln!(out, " could not be flown: {} | | | | |", cell(e));
            }
            Ok(c) => {
                let meas = c
                    .measured
                    .and_then(|m| m.x_theta)
                    .map(|m| (m.freq, m.amplitude_u));
                let pred = c.predicted.as_ref().map(|p| &p.x_theta);
                let cyc = pred.and_then(|p| p.cycle);
                let exact = pred.and_then(|p| p.exact);
                let ratio = match (cyc, meas) {
                    (Some(p), Some((m, _))) if m > 0.0 => num(p.freq / m),
                    _ => "–".into(),
                };
                let _ = writeln!(
                    out,
                    " {} | {} | {} | {} | {} |",
                    num(c.index.commanded[2]),
                    line(meas),
                    line(cyc.map(|c| (c.freq, c.amplitude_u))),
                    exact.map_or("–".into(), |e| num(e.freq)),
                    ratio
                );
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each row is the core's analysis of that loop, recomputed here, and
    /// the table prints its figures.
    #[test]
    fn each_row_is_the_cores_analysis_of_its_loop() {
        let base = Scenario {
            duration: 8.0,
            ..Scenario::default()
        };
        let runs = gather(&base);
        assert_eq!(runs.len(), cases().len() * DESIGNS.len());
        let md = chattering_md(&runs);
        for (i, r) in runs.iter().enumerate() {
            let c = &cases()[i / DESIGNS.len()];
            assert_eq!(r.case, c.name);
            let mut sc = with_design(&base, DESIGNS[i % DESIGNS.len()].design());
            (c.apply)(&mut sc);
            let (_, want) = sosmc::record::run_analysed(&sc, Default::default()).expect("flies");
            let got = r.spectrum.as_ref().expect("flown");
            assert_eq!(got, &want, "{} / {}", r.case, r.design);
            assert!(md.contains(&num(want.index.commanded[2])), "{}", r.case);
        }
        // At 250 Hz with a 30 ms motor and the pure sign, both designs have
        // a predicted cycle and a measured line within a factor of 1.5.
        for r in runs
            .iter()
            .filter(|r| r.case == "pure sign, 250 Hz, τ = 30 ms")
        {
            let c = r.spectrum.as_ref().expect("flown");
            let p = c
                .predicted
                .as_ref()
                .and_then(|p| p.x_theta.cycle)
                .expect("a cycle");
            let m = c.measured.and_then(|m| m.x_theta).expect("a line");
            let ratio = p.freq / m.freq;
            assert!((1.0 / 1.5..1.5).contains(&ratio), "{}: {ratio}", r.design);
        }
    }
}
