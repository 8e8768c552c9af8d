//! The claims' further readings as the verdicts read them
//! ([`crate::verdict::Reading`]), and their sections of the report.

use crate::fmt::{cell, num, short};
use crate::readings::{FORCE, HOLD, Offset};
use crate::render::{row_of, scores_of};
use crate::study::Study;
use crate::verdict::{Claim, Reading, Scores};
use sosmc::batch::Status;
use sosmc::control::shape;
use std::fmt::Write;

/// The keys of the static offset's reading.
pub const OFFSET_KEYS: [&str; 2] = ["offset.x", "offset.y"];

/// A hold's scores: `offset.x`, `offset.y` = the mean |e| of the hold's last
/// 1 s (its one steady-state window), +∞ when it did not fly the whole hold.
pub fn offset_scores(o: &Offset) -> Scores {
    let sc = scores_of(&o.name, &o.run.rows, o.run.completed());
    let values = ["x", "y"]
        .iter()
        .zip(OFFSET_KEYS)
        .filter_map(|(a, k)| {
            let v = sc.values.get(&format!("steady_state_error.{a}"))?;
            Some((k.to_string(), *v))
        })
        .collect();
    Scores {
        name: o.name.clone(),
        values,
    }
}

/// The hold, in words (the reading's condition).
pub fn offset_condition(s: &Study) -> String {
    let w = s.base.reference.waypoints.last();
    let at = w.map_or(String::from("the last waypoint"), |w| {
        format!(
            "the last waypoint ({}, {}, {}, ψ = {})",
            short(w.x),
            short(w.y),
            short(w.z),
            short(w.psi)
        )
    });
    format!(
        "a {} s hold on {at} from rest on it, a constant {} N force along world x on the plant \
         (unmatched: it enters ẍ, not the torques), drag K = 1, no noise",
        short(HOLD),
        short(FORCE[0])
    )
}

/// Every further reading of the claims, from the study's runs.
pub fn readings(s: &Study) -> Vec<(Claim, Reading)> {
    let r = &s.readings;
    vec![(
        Claim::SteadyState,
        Reading {
            label: "static offset under a constant force".into(),
            what: format!(
                "The static offset under a constant unmatched force: the mean |e| of x and y over the \
                 hold's last 1 s (`offset.x`, `offset.y`), in {} (section \"Static offset under a constant force\")",
                offset_condition(s)
            ),
            keys: OFFSET_KEYS.iter().map(|k| k.to_string()).collect(),
            own: r.offset_own.iter().map(offset_scores).collect(),
            equal: r.offset_equal.iter().map(offset_scores).collect(),
            against: None,
        },
    )]
}

fn offset_rows(out: &mut String, set: &[Offset], label: &str) {
    for o in set {
        let c = o.design.cubic();
        let _ = write!(
            out,
            "| {} {label} | {} | {}, {}, {} |",
            o.name,
            num(shape::omega0(&c)),
            num(c.p2),
            num(c.p1),
            num(c.p0)
        );
        let _ = write!(
            out,
            " {}, {} |",
            num(o.predicted[0].abs()),
            num(o.predicted[1].abs())
        );
        if o.run.status != Status::Ok {
            let _ = writeln!(out, " {}: {} | |", o.run.status.name(), cell(&o.run.reason));
            continue;
        }
        let flown: Vec<String> = ["x", "y"]
            .iter()
            .map(|a| {
                row_of(&o.run.rows, &format!("steady_state_error.{a}"))
                    .and_then(|m| m.score())
                    .map_or("-".into(), num)
            })
            .collect();
        let _ = writeln!(
            out,
            " {} | {} |",
            flown.join(", "),
            row_of(&o.run.rows, "peak_tilt.theta").map_or(String::new(), |m| m.shown())
        );
    }
}

/// The section "Static offset".
pub fn offset_md(s: &Study) -> String {
    let mut out = format!(
        "## Static offset under a constant force\n\nThe steady-state claim read where a steady state has \
         a cause: {}. The error the flight rests at is derived in `sosmc::control::offset` (force \
         balance, the surface resting inside the boundary layer, the on-surface loop's static gain): \
         at yaw ψ, with k = ε/Φ + n = {} the surfaces' slope inside the layer,\n\n\
         e_x = −[p2·cψ·(Fx cψ + Fy sψ) + p1·Fx/k]/(m·p0), e_y = [p2·cψ·(Fx sψ − Fy cψ) − p1·Fy/k]/(m·p0),\n\n\
         so it grows with p2/p0: speed (p0 = ω0³) lowers it, and at one speed the shape's a2 sets it. \
         Measured: the mean |e| of the hold's last 1 s (the verdict reads it); derived: |e| of the formula \
         (a test holds the flight to it within 1 %).\n\n\
         | design | ω0 | p2, p1, p0 | derived \\|e_x\\|, \\|e_y\\| (m) | flown \\|e_x\\|, \\|e_y\\| (m) | peak θ (rad) |\n\
         |---|---:|---|---:|---:|---:|\n",
        offset_condition(s),
        s.readings
            .offset_own
            .first()
            .map(|_| {
                let k = sosmc::control::offset::layer_slopes(&s.base);
                short(k[0])
            })
            .unwrap_or_default()
    );
    offset_rows(&mut out, &s.readings.offset_own, "(own speed)");
    offset_rows(
        &mut out,
        &s.readings.offset_equal,
        &format!("at ω0 = {}", short(s.fair.omega0)),
    );
    out
}
