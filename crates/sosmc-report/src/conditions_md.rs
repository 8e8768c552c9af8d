//! The report's section "Where the claims stop holding": each claim read
//! from the flight, judged under each condition of [`crate::conditions`].

use crate::findings::scores_of;
use crate::fmt::{cell, num};
use crate::study::Study;
use crate::tables::row_of;
use crate::verdict::{Claim, Holds, Verdict, compare, holds};
use sosmc::batch::Status;
use std::fmt::Write;

/// The claims the conditions judge (those read from the flight's metrics).
pub const CLAIMS: [Claim; 4] = [
    Claim::StepResponse,
    Claim::SteadyState,
    Claim::Oscillation,
    Claim::Tracking,
];

fn short(h: Holds) -> &'static str {
    match h {
        Holds::Yes => "**holds**",
        Holds::Some => "some readings",
        Holds::No => "does not hold",
        Holds::Undecided => "undecided",
    }
}

/// The keys the nominal verdict on `claim` used (the oscillation claim drops
/// the crossings when they are level), else the claim's own.
fn keys_of(vs: &[Verdict], claim: Claim) -> Vec<String> {
    vs.iter()
        .find(|v| v.claim == claim)
        .and_then(|v| v.designs.first())
        .map(|d| d.keys.iter().map(|k| k.key.clone()).collect())
        .unwrap_or_else(|| claim.keys().iter().map(|k| k.to_string()).collect())
}

/// Each condition's verdict on each of [`CLAIMS`], by the rule of
/// [`crate::verdict`] (what the section's table shows; a test reads it).
pub fn verdicts(s: &Study, vs: &[Verdict]) -> Vec<(&'static str, Vec<Holds>)> {
    s.conditions
        .iter()
        .map(|c| {
            let scores: Vec<_> = c
                .runs
                .iter()
                .map(|r| scores_of(&r.name, &r.rows, r.completed()))
                .collect();
            let hs = CLAIMS
                .iter()
                .map(|claim| {
                    let keys = keys_of(vs, *claim);
                    let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
                    holds(&compare(&scores, &keys))
                })
                .collect();
            (c.name, hs)
        })
        .collect()
}

/// The section's Markdown.
pub fn conditions_md(s: &Study, vs: &[Verdict]) -> String {
    let mut out = String::from(
        "## Where the claims stop holding\n\nThe paper's loop is ideal: the control at the 1 kHz integration \
         rate, no delay, rotors that deliver any ω² at once. Each preset is flown again through each \
         condition below, and each claim read from the flight is judged by the same rule as above (a \
         diverged run loses every metric). The margins and the pure-sign comparison are of the ideal loop \
         and are not repeated.\n\n| condition | what it sets |",
    );
    for c in CLAIMS {
        let _ = write!(out, " {} |", c.title());
    }
    out.push_str(" diverged | chattering Σ\\|Δu2\\| reference / s33 | RMSE x reference / s33 (m) |\n|---|---|");
    out.push_str(&"---|".repeat(CLAIMS.len() + 3));
    out.push('\n');
    let judged = verdicts(s, vs);
    for (c, (_, hs)) in s.conditions.iter().zip(&judged) {
        let _ = write!(out, "| {} | {} |", cell(c.name), cell(c.what));
        for h in hs {
            let _ = write!(out, " {} |", short(*h));
        }
        let diverged: Vec<&str> = c
            .runs
            .iter()
            .filter(|r| r.status != Status::Ok)
            .map(|r| r.name.as_str())
            .collect();
        let pick = |name: &str, key: &str| {
            c.runs
                .iter()
                .find(|r| r.name == name)
                .and_then(|r| {
                    if r.status != Status::Ok {
                        return Some("diverged".to_string());
                    }
                    row_of(&r.rows, key).and_then(|m| m.score()).map(num)
                })
                .unwrap_or_else(|| "-".into())
        };
        let _ = writeln!(
            out,
            " {} | {} / {} | {} / {} |",
            if diverged.is_empty() {
                "none".to_string()
            } else {
                diverged.join(", ")
            },
            pick("reference", "chattering.u2"),
            pick("s33", "chattering.u2"),
            pick("reference", "rmse.x"),
            pick("s33", "rmse.x"),
        );
    }
    out
}
