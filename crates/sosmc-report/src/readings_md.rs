//! The claims' further readings as the verdicts read them
//! ([`crate::verdict::Reading`]), and their sections of the report.

use crate::findings::scores_of;
use crate::fmt::{cell, num, short};
use crate::readings::{FORCE, HOLD, LinearStep, Offset};
use crate::study::Study;
use crate::tables::row_of;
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

/// The keys of the linear loop's reading.
pub const LINEAR_KEYS: [&str; 2] = ["linear.overshoot_pct", "linear.settling_5pct"];

/// A linear step's scores: the overshoot (%) and 5 % settling (s) of
/// T(s) = (p1 s + p0)/den; +∞ for a polynomial that is not Hurwitz.
pub fn linear_scores(l: &LinearStep) -> Scores {
    let (o, t) = l.zero.map_or((f64::INFINITY, f64::INFINITY), |z| {
        (z.overshoot_pct, z.settling_5pct)
    });
    Scores {
        name: l.name.clone(),
        values: [
            (LINEAR_KEYS[0].to_string(), o),
            (LINEAR_KEYS[1].to_string(), t),
        ]
        .into_iter()
        .collect(),
    }
}

fn summary_scores(r: &crate::study::Summary) -> Scores {
    scores_of(&r.name, &r.rows, r.completed())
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
    let step_keys: Vec<String> = Claim::StepResponse
        .keys()
        .iter()
        .map(|k| k.to_string())
        .collect();
    let mut out = vec![
        (
            Claim::StepResponse,
            Reading {
                label: "the linear loop's step".into(),
                what: "The step response of the characteristic equation itself: the unit step of the linear \
                       on-surface loop T(s) = (p1 s + p0)/(s³ + p2 s² + p1 s + p0), its overshoot (%) and \
                       the time to stay within 5 % (`linear.overshoot_pct`, `linear.settling_5pct`), no \
                       flight, no drag, no reaching phase (section \"Step response: the linear loop and the flight\")"
                    .into(),
                keys: LINEAR_KEYS.iter().map(|k| k.to_string()).collect(),
                own: r.linear_own.iter().map(linear_scores).collect(),
                equal: r.linear_equal.iter().map(linear_scores).collect(),
                against: None,
            },
        ),
        (
            Claim::StepResponse,
            Reading {
                label: "the flight without drag".into(),
                what: "The flight's steps as above, on the paper's scenario with the drag taken out (K1…K6 = 0 \
                       in the plant and in the controller's model), where the designed poles are the \
                       realised ones"
                    .into(),
                keys: step_keys,
                own: r.no_drag_own.iter().map(summary_scores).collect(),
                equal: r.no_drag_equal.iter().map(summary_scores).collect(),
                against: None,
            },
        ),
        (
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
        ),
    ];
    let s4 = |r: &crate::study::Summary| summary_scores(r);
    let what = format!(
        "The same metrics in {} (section \"§4's condition\")",
        crate::readings::section4_text()
    );
    for claim in [
        Claim::StepResponse,
        Claim::SteadyState,
        Claim::Oscillation,
        Claim::Tracking,
    ] {
        out.push((
            claim,
            Reading {
                label: SECTION4_LABEL.into(),
                what: what.clone(),
                keys: Vec::new(),
                own: r.section4_own.iter().map(s4).collect(),
                equal: r.section4_equal.iter().map(s4).collect(),
                against: None,
            },
        ));
    }
    out.push((
        Claim::Chattering,
        Reading {
            label: SECTION4_LABEL.into(),
            what: format!(
                "Each design with Φ = 0.05 against the same design with the pure sign, both in {} \
                 (section \"§4's condition\")",
                crate::readings::section4_text()
            ),
            keys: Vec::new(),
            own: r.section4_own.iter().map(s4).collect(),
            equal: Vec::new(),
            against: Some((
                "its pure-sign run in §4's condition".into(),
                r.section4_pure_sign.iter().map(s4).collect(),
            )),
        },
    ));
    out
}

/// The label of the readings in §4's condition.
pub const SECTION4_LABEL: &str = "in §4's condition (drag, force, noise)";

/// The section "§4's condition": a few metrics of every run in it.
pub fn section4_md(s: &Study) -> String {
    let r = &s.readings;
    let mut out = format!(
        "## §4's condition\n\n{}. Every preset at its own speed, re-timed to ω0 = {}, and with the pure \
         sign (Φ = 0) for the chattering claim; each verdict above states the claim in this condition \
         too, by the same rule.\n\n",
        crate::fmt::capitalise(&crate::readings::section4_text()),
        short(s.fair.omega0)
    );
    let mut runs: Vec<crate::study::Summary> = Vec::new();
    for (set, tag) in [
        (&r.section4_own, "own speed"),
        (&r.section4_equal, "ω0 = 2"),
        (&r.section4_pure_sign, "pure sign"),
    ] {
        runs.extend(set.iter().map(|x| crate::study::Summary {
            name: format!("{} ({tag})", x.name),
            ..x.clone()
        }));
    }
    out.push_str(&crate::tables::key_table(&runs.iter().collect::<Vec<_>>()));
    out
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
                let k = sosmc::control::offset::layer_slopes(&s.base.controller.gains);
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

fn flight_cells(out: &mut String, r: Option<&crate::study::Summary>) {
    let Some(r) = r else {
        out.push_str(" - | - |");
        return;
    };
    if r.status != Status::Ok {
        let _ = write!(out, " {} | |", r.status.name());
        return;
    }
    let get = |k: &str| row_of(&r.rows, k).map_or(String::from("-"), |m| m.shown());
    let _ = write!(
        out,
        " {}, {} | {}, {} |",
        get("overshoot_pct.x"),
        get("overshoot_pct.y"),
        get("settling_5pct.x"),
        get("settling_5pct.y")
    );
}

fn step_rows(
    out: &mut String,
    lin: &[LinearStep],
    no_drag: &[crate::study::Summary],
    drag: &[crate::study::Summary],
    label: &str,
) {
    let shown = |v: Option<sosmc::control::linear_step::StepShape>| {
        v.map_or("not Hurwitz | |".to_string(), |z| {
            format!("{} | {}", num(z.overshoot_pct), num(z.settling_5pct))
        })
    };
    for l in lin {
        let _ = write!(
            out,
            "| {} {label} | {} | {} | {} |",
            l.name,
            num(shape::omega0(&l.design.cubic())),
            shown(l.zero),
            shown(l.held)
        );
        flight_cells(out, no_drag.iter().find(|r| r.name == l.name));
        flight_cells(out, drag.iter().find(|r| r.name == l.name));
        out.push('\n');
    }
}

/// The section "Step response: the linear loop and the flight".
pub fn step_md(s: &Study) -> String {
    let r = &s.readings;
    let mut out = String::from(
        "## Step response: the linear loop and the flight\n\nThe paper argues from the characteristic \
         equation's step response. On the surface and for small angles the x–θ channel is the linear loop \
         T(s) = (p1 s + p0)/(s³ + p2 s² + p1 s + p0) from the reference to x; its zero at −p0/p1 is what \
         makes a step overshoot. A held waypoint whose derivative the controller is not given flies the \
         surface as p0/den instead (no zero), after a reaching phase the linear loop does not have. Both \
         are read here (`sosmc::control::linear_step::step_shape`, a test checks it against a fine \
         simulation of T(s)), beside the flight's own steps without drag (K1…K6 = 0, plant and model) and \
         with the paper's K = 1. Overshoot in % of the step; settling: the time to enter and stay within \
         5 % (the flight's capped at the step's length, 10 s). The verdict on the step response reads \
         T(s) and the two flights, each by the same rule.\n\n\
         | design | ω0 | T(s) overshoot (%) | T(s) 5 % settling (s) | held p0/den overshoot (%) | held 5 % settling (s) | \
         flight without drag: overshoot x, y (%) | 5 % settling x, y (s) | flight with K = 1: overshoot x, y (%) | 5 % settling x, y (s) |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let own: Vec<crate::study::Summary> = s
        .presets
        .iter()
        .map(crate::tables::nominal_summary)
        .collect();
    step_rows(&mut out, &r.linear_own, &r.no_drag_own, &own, "(own speed)");
    step_rows(
        &mut out,
        &r.linear_equal,
        &r.no_drag_equal,
        &s.fair.equal_speed,
        &format!("at ω0 = {}", short(s.fair.omega0)),
    );
    out
}
