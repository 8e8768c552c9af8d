//! The verdicts written out: the summary table of every claim and each
//! claim's section (the paper's words, the designs, the condition, the
//! options).
//!
//! Owns the verdicts' text; imports `verdict` (which computes them) and `fmt`.

use crate::fmt::capitalise;
use crate::verdict::Verdict;
use std::fmt::Write;

/// The verdicts' section: a summary table of every claim at each design's own
/// speed and at equal speed, then each claim's own section.
pub(crate) fn verdicts_md(vs: &[Verdict]) -> String {
    let mut out = String::from(
        "## Verdicts\n\n| claim | at each design's own speed | at equal speed (ω0 = 2) | further readings (own speed / equal speed) |\n|---|---|---|---|\n",
    );
    for v in vs {
        let also: Vec<String> = v
            .also
            .iter()
            .map(|a| {
                format!(
                    "{}: {} / {}",
                    a.label,
                    a.holds.text(),
                    a.equal_speed.as_ref().map_or("-", |(h, _)| h.text())
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            v.claim.title(),
            v.holds.text(),
            v.equal_speed
                .as_ref()
                .map_or("(flown at its own speed only)", |(h, _)| h.text()),
            if also.is_empty() {
                "-".to_string()
            } else {
                also.join("; ")
            }
        );
    }
    out.push('\n');
    for v in vs {
        out.push_str(&verdict_md(v));
    }
    out
}

fn verdict_md(v: &Verdict) -> String {
    let mut out = format!(
        "### {}: **{}**\n\nThe paper: {}\n\n",
        capitalise(v.claim.title()),
        v.holds.text(),
        v.claim.quote()
    );
    for d in &v.designs {
        let _ = writeln!(out, "- {}", crate::verdict::design_line(d));
    }
    if let Some((h, designs)) = &v.equal_speed {
        let _ = writeln!(
            out,
            "- **At equal speed** (every design re-timed to ω0 = 2, the reference's): the claim {}.",
            h.text()
        );
        for d in designs {
            let _ = writeln!(out, "  - {}", crate::verdict::design_line(d));
        }
    }
    for a in &v.also {
        let _ = writeln!(
            out,
            "- **{}**: the claim {}{}. {}.",
            capitalise(&a.label),
            a.holds.text(),
            a.equal_speed
                .as_ref()
                .map_or(String::new(), |(h, _)| format!(
                    " (at equal speed, ω0 = 2: the claim {})",
                    h.text()
                )),
            a.what
        );
        for d in &a.designs {
            let _ = writeln!(out, "  - {}", crate::verdict::design_line(d));
        }
        if let Some((_, designs)) = &a.equal_speed {
            for d in designs {
                let _ = writeln!(out, "  - at ω0 = 2: {}", crate::verdict::design_line(d));
            }
        }
    }
    let _ = writeln!(
        out,
        "- **Condition** of the verdict above: {}.",
        v.condition
    );
    if !v.under_options.is_empty() {
        let parts: Vec<String> = v
            .under_options
            .iter()
            .map(|(n, h)| format!("{n}: {}", h.text()))
            .collect();
        let _ = writeln!(
            out,
            "- The same rule with each option of the lab on every design: {}.",
            parts.join("; ")
        );
    }
    out.push('\n');
    for n in &v.notes {
        let _ = writeln!(out, "{n}\n");
    }
    out
}
