//! The report's setup sections: the scenario and its assumptions (quoted from
//! `docs/model.md`), the designs and their designed against realised poles.
//!
//! Owns those sections' text; imports the study and `fmt`.

use crate::fmt::{cell, num, pole, polynomial, short};
use crate::options_md::region_text;
use crate::study::{Flown, Study, designed};
use std::fmt::Write;

/// A section of docs/model.md, its headings moved one level down, or a note
/// that it is missing.
pub fn model_section(heading: &str) -> String {
    const MODEL: &str = include_str!("../../../docs/model.md");
    let start = MODEL
        .lines()
        .position(|l| l.trim_start_matches('#').trim() == heading && l.starts_with("## "));
    let Some(start) = start else {
        return format!("(docs/model.md has no section \"{heading}\".)\n");
    };
    let mut out = String::new();
    for l in MODEL.lines().skip(start + 1) {
        if l.starts_with("## ") || l.starts_with("# ") {
            break;
        }
        if l.starts_with('#') {
            out.push('#');
        }
        out.push_str(l);
        out.push('\n');
    }
    out
}

pub(crate) fn setup_md(s: &Study) -> String {
    let sc = &s.base;
    let p = &sc.plant;
    let g = &sc.controller.gains;
    let mut out = String::from("## Setup\n\n");
    let _ = writeln!(
        out,
        "The paper's scenario (§4, Tables 1–3) as the lab reads it (`Scenario::default()`, \
         identical to `assets/scenarios/paper.json`).\n"
    );
    out.push_str("| plant (Table 3) | value |\n|---|---|\n");
    let _ = writeln!(out, "| m | {} kg |", short(p.m));
    let _ = writeln!(out, "| l | {} m |", short(p.l));
    let _ = writeln!(
        out,
        "| Jx, Jy, Jz | {}, {}, {} kg·m² |",
        short(p.jx),
        short(p.jy),
        short(p.jz)
    );
    let _ = writeln!(out, "| K1…K6 (drag) | {} |", p.drag.map(short).join(", "));
    let _ = writeln!(out, "| g | {} m/s² |", short(p.g));
    let _ = writeln!(out, "| b, k (rotor) | {}, {} |", short(p.b), short(p.k));
    let _ = writeln!(out, "| Ωr·Jr | {} |\n", short(p.omega_r_jr));
    out.push_str("| controller (Table 1) | value |\n|---|---|\n");
    let _ = writeln!(out, "| cz, cψ | {}, {} |", short(g.cz), short(g.cpsi));
    let _ = writeln!(out, "| ε1…ε4 | {} |", g.eps.map(short).join(", "));
    let _ = writeln!(out, "| n1…n4 | {} |", g.n.map(short).join(", "));
    let _ = writeln!(
        out,
        "| boundary layer Φ (the lab's choice) | {} |\n",
        short(g.boundary_layer)
    );
    let _ = writeln!(
        out,
        "Simulation: {} s, dt = {} s ({} steps), integrator {}, control {} over each step, \
         y–φ poles linked to x–θ's.\n",
        short(sc.duration),
        short(sc.dt),
        sc.steps(),
        format!("{:?}", sc.integrator).to_lowercase(),
        format!("{:?}", sc.control_update).to_lowercase()
    );
    out.push_str(
        "| setpoint from t (s) | x (m) | y (m) | z (m) | ψ (rad) |\n|---:|---:|---:|---:|---:|\n",
    );
    for w in &sc.reference.waypoints {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            short(w.t),
            short(w.x),
            short(w.y),
            short(w.z),
            short(w.psi)
        );
    }
    out.push_str(
        "\n### What the paper does not state, and what the lab assumes\n\nQuoted from `docs/model.md`:\n\n",
    );
    out.push_str(&model_section(
        "What the paper does not state, and what the lab assumes",
    ));
    out
}

pub(crate) fn designs_md(s: &Study) -> String {
    let mut out = String::from(
        "## The designs\n\nEach preset's characteristic polynomial of the x–θ channel (y–φ the same), its roots, \
         ζ and ωn of the complex pair, the 2 % settling estimate ln 50/|Re p| of the slowest root, and the \
         surface coefficients c1…c4 (x–θ) and c5…c8 (y–φ) the controller used at t = 50 s (hover at ψ = 0.5).\n\n\
         | preset | source | polynomial | roots | ζ | ωn (rad/s) | 2 % settling (s) | c1, c2, c3, c4 | c5, c6, c7, c8 |\n\
         |---|---|---|---|---:|---:|---:|---|---|\n",
    );
    let mut all: Vec<(&Flown, String)> = s
        .presets
        .iter()
        .map(|f| {
            let src = sosmc::Preset::from_name(&f.name)
                .map(|p| p.description().to_string())
                .unwrap_or_default();
            (f, src)
        })
        .collect();
    all.push((
        &s.optimised.flown,
        format!(
            "the lab's optimiser (cost {}, {})",
            s.optimised.cost,
            region_text(&s.optimised)
        ),
    ));
    for (f, src) in all {
        let d = designed(f);
        let c = f
            .result
            .samples
            .last()
            .map(|x| x.c)
            .unwrap_or([f64::NAN; 8]);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f.name,
            cell(&src),
            polynomial(&d.cubic),
            d.poles.map(pole).join(", "),
            d.zeta.map_or("-".into(), num),
            d.wn.map_or("-".into(), num),
            d.settling_estimate.map_or("unstable".into(), num),
            c[..4]
                .iter()
                .map(|v| num(*v))
                .collect::<Vec<_>>()
                .join(", "),
            c[4..]
                .iter()
                .map(|v| num(*v))
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    out
}

pub(crate) fn poles_md(s: &Study) -> String {
    let mut out = String::from(
        "## Designed against realised poles\n\nThe whole 12-state loop linearised at hover on the last waypoint \
         (x, y, z, ψ) = (0.6, 0.6, 0.5, 0.5), as `sosmc poles` prints it: the designed poles of the x–θ \
         channel, and the realised poles of the horizontal mode (x–θ and y–φ couple at ψ ≠ 0). The design \
         ignores drag (K = 1), so the slow pole is realised slower than designed.\n\n\
         | preset | designed x–θ | realised, horizontal mode | slowest realised | ζ, ωn of it |\n\
         |---|---|---|---|---|\n",
    );
    for f in s.presets.iter().chain([&s.optimised.flown]) {
        let d = designed(f);
        let (modes, slow) = match &f.realised {
            Some(r) => {
                let horiz: Vec<sosmc::Complex> = r
                    .modes
                    .iter()
                    .filter(|m| m.name.contains("x-theta") || m.name.contains("y-phi"))
                    .flat_map(|m| m.poles.iter().copied())
                    .collect();
                let slow = horiz.iter().copied().max_by(|a, b| a.re.total_cmp(&b.re));
                (
                    horiz
                        .iter()
                        .map(|p| pole(*p))
                        .collect::<Vec<_>>()
                        .join(", "),
                    slow,
                )
            }
            None => ("(not linearised)".into(), None),
        };
        let zw = slow.map_or("-".into(), |p| {
            let (z, w) = sosmc::control::placement::zeta_wn(p);
            format!("{}, {}", num(z), num(w))
        });
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            f.name,
            d.poles.map(pole).join(", "),
            modes,
            slow.map_or("-".into(), pole),
            zw
        );
    }
    out
}
