//! The report's sections on the lab's options (each option on every preset,
//! the PID baseline) and on the optimiser's design.
//!
//! Owns those sections' text; imports the study, `tables` and `fmt`.

use crate::fmt::{capitalise, num, pole, polynomial, short};
use crate::study::{Study, Summary, designed};
use crate::tables::{key_table, nominal_summary};
use std::fmt::Write;

pub(crate) fn options_md(s: &Study) -> String {
    let mut out = String::from(
        "## The lab's options\n\nThe same scenario with one option of the lab switched on for every preset, \
         and the cascaded PID baseline (its default gains); the nominal runs first for comparison.\n\n### Nominal (no option)\n\n",
    );
    let nominal: Vec<Summary> = s.presets.iter().map(nominal_summary).collect();
    out.push_str(&key_table(&nominal.iter().collect::<Vec<_>>()));
    for o in &s.option_sets {
        let _ = write!(
            out,
            "\n### {} (`{}`)\n\n{}.\n\n",
            o.name,
            o.field,
            capitalise(o.what)
        );
        out.push_str(&key_table(&o.runs.iter().collect::<Vec<_>>()));
    }
    out.push_str("\n### The PID baseline (`controller.kind = pid`)\n\n");
    out.push_str(&key_table(&[&nominal[0], &s.pid]));
    out
}

/// `|p| ≤ 10, Re p ≤ −0.4, ζ ≥ 0.7`.
pub(crate) fn region_text(o: &crate::study::Optimised) -> String {
    format!(
        "poles in |p| ≤ {}, Re p ≤ −{}, ζ ≥ {}",
        short(o.max_pole),
        short(o.min_decay),
        short(o.min_zeta)
    )
}

pub(crate) fn optimiser_md(s: &Study) -> String {
    let o = &s.optimised;
    let d = designed(&o.flown);
    let mut out = format!(
        "## The optimiser\n\n`sosmc::optimize` (Nelder–Mead from the presets, {} evaluations, {} simulations) \
         minimising `{}` over the x–θ poles (a real pole and a complex pair, {}), y–φ linked, on the \
         nominal plant. A modest budget: this is the lab's optimum in that sense, not the paper's.\n\n\
         Best: {} (poles {}), cost {}.\n\n",
        o.found.path.len(),
        o.found.runs,
        o.cost,
        region_text(o),
        polynomial(&d.cubic),
        d.poles.map(pole).join(", "),
        num(o.found.best.cost)
    );
    for l in &o.limits {
        let _ = writeln!(
            out,
            "It sits on a limit of the region: {}. The region, not the cost alone, sets this design.\n",
            l.text()
        );
    }
    out.push_str("| design | cost |\n|---|---:|\n");
    for (p, c) in &o.found.presets {
        let _ = writeln!(out, "| {} | {} |", p.name(), num(*c));
    }
    let _ = writeln!(out, "| optimised | {} |\n", num(o.found.best.cost));
    out.push_str(&key_table(&[&nominal_summary(&o.flown)]));
    out
}
