//! `sosmc run`: one simulation, its metrics as a table or JSON, the trajectory as CSV.
//!
//! The run records every step (up to [`sosmc::record::EVERY_STEP_LIMIT`] steps; a longer
//! one is analysed at its `record_every`), whatever `record_every` says, so that the
//! chattering spectrum ([`sosmc::spectrum`]) sees the law's output at the
//! simulation's rate (the pure sign's flip is at half of it); the trajectory
//! is then thinned to `record_every` ([`sosmc::record`]) for the CSV and the
//! sample count, exactly the samples a run at that setting stores.

use crate::args::RunArgs;
use crate::exit::{BadInput, Status, emit, warn};
use crate::report::{self, outcome_text};
use crate::table::{Table, num};
use crate::{csv, overrides};
use sosmc::metrics::AXES;
use sosmc::spectrum::{ChatteringSpectrum, SignalSpectrum};
use sosmc::{ControllerKind, RunOptions, Scenario, SimResult};

pub fn run(a: &RunArgs) -> Result<Status, BadInput> {
    let sc = overrides::scenario(&a.scenario, &a.design, a.every)?;
    // Every step, up to a memory bound (a sample is ~330 bytes).
    let (r, chatter) = sosmc::record::run_analysed(
        &sc,
        RunOptions {
            checksum: a.checksum,
        },
    )
    .map_err(|e| BadInput::new(e.to_string()))?;
    for w in report::stability_warnings(&r, sc.controller.kind) {
        warn(&w);
    }
    if let Some(path) = &a.csv {
        csv::write_file(path, &r.samples).map_err(|e| {
            BadInput::new(format!("cannot write CSV file `{}`: {e}", path.display()))
        })?;
    }
    if a.json {
        let mut v = report::json(&sc, &r, None);
        if let Some(m) = v.get_mut("metrics").and_then(|m| m.as_object_mut()) {
            m.insert(
                "chattering_spectrum".into(),
                serde_json::to_value(&chatter).unwrap_or_default(),
            );
        }
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut text = summary(&sc, &r);
        text.push_str(&chattering_text(&chatter));
        if let Some(path) = &a.csv {
            text.push_str(&format!(
                "\ntrajectory: {} rows (every {} steps) written to {}\n",
                r.samples.len(),
                sc.record_every,
                path.display()
            ));
        }
        emit(&text);
    }
    Ok(finish(&r))
}

/// Says on stderr that a run diverged, and turns that into the exit status.
pub fn finish(r: &SimResult) -> Status {
    if r.outcome.is_diverged() {
        warn(&format!("sosmc: the run {}", outcome_text(&r.outcome)));
        Status::Diverged
    } else {
        Status::Ok
    }
}

/// One line naming what was run (and a second for a loop other than the ideal one).
pub fn scenario_line(sc: &Scenario) -> String {
    let mut line = format!(
        "scenario `{}`: {} s, dt {} s ({} steps), {}, {}\n",
        sc.name,
        sc.duration,
        sc.dt,
        sc.steps(),
        match sc.integrator {
            sosmc::integrate::Method::Rk4 => "RK4",
            sosmc::integrate::Method::Rk45 => "RK45",
        },
        match sc.controller.kind {
            ControllerKind::Sosmc => format!(
                "SOSMC, boundary layer Φ = {}",
                sc.controller.gains.boundary_layer
            ),
            ControllerKind::Pid => "cascaded PID baseline".to_string(),
            ControllerKind::SuperTwisting => "super-twisting on the SOSMC's surfaces".to_string(),
        }
    );
    if let Some(l) = sosmc::actuation::Loop::new(sc) {
        let m = &sc.mixer;
        line.push_str(&format!(
            "loop: law every {} step(s) ({} Hz), delay {} s ({} step(s)), {}\n",
            l.period,
            1.0 / (l.period as f64 * sc.dt),
            m.delay,
            l.delay,
            match &m.motor {
                Some(mo) => format!("rotor lag τ = {} s", mo.tau),
                None => "instant rotors".to_string(),
            }
        ));
    }
    if let Some(se) = &sc.sensors {
        line.push_str(&format!(
            "sensors: IMU {} Hz, position fixes {} Hz {} s late (σ {} m, yaw {} rad); the law sees the Mahony + Kalman estimate\n",
            se.imu.rate,
            se.position.rate,
            se.position.latency,
            se.position.sigma_position,
            se.position.sigma_yaw
        ));
    }
    line
}

/// `u3 peak 15.87 Hz (amplitude 2.788), 94.54 % of its variance above`, or `u3 no peak`.
fn line_text(name: &str, sp: &SignalSpectrum) -> String {
    match sp.dominant {
        Some(l) => format!(
            "{name} peak {} Hz (amplitude {}), {} % of its variance above",
            num(l.freq),
            num(l.amplitude),
            num(100.0 * sp.fraction_above_bandwidth)
        ),
        None => format!("{name} no peak"),
    }
}

/// Lines on the measured chattering: the index of u2, u3, and each
/// one's strongest line above the floor with the share of its variance
/// above the bandwidth; a third with the x–θ limit cycle the describing
/// function predicts (both channels' in `--json`).
pub fn chattering_text(c: &ChatteringSpectrum) -> String {
    let mut out = format!(
        "\nchattering: Σ|Δu|/s u2 {} N·m/s, u3 {} N·m/s (commanded; applied {}, {})\n",
        num(c.index.commanded[1]),
        num(c.index.commanded[2]),
        num(c.index.applied[1]),
        num(c.index.applied[2])
    );
    match &c.spectra {
        Some(s) => out.push_str(&format!(
            "spectrum ({} Hz, {}-sample Hann segments, peaks above {} Hz, bandwidth {} Hz ({})): {}; {}\n",
            num(c.sample_rate),
            c.segment,
            num(c.floor),
            num(c.bandwidth),
            c.bandwidth_from,
            line_text("u2", &s.u2),
            line_text("u3", &s.u3)
        )),
        None => out.push_str("spectrum: the run is shorter than one segment\n"),
    }
    if let Some(p) = &c.predicted {
        let x = &p.x_theta;
        out.push_str(&match (&x.cycle, &x.exact) {
            (Some(cy), exact) => format!(
                "predicted x–θ limit cycle ({}, hover on the last waypoint): {} Hz, u3 amplitude {}{}\n",
                x.nonlinearity,
                num(cy.freq),
                num(cy.amplitude_u),
                exact.map_or(String::new(), |e| format!(
                    "; all harmonics {} Hz",
                    num(e.freq)
                ))
            ),
            (None, _) => format!(
                "predicted x–θ limit cycle ({}, hover on the last waypoint): none\n",
                x.nonlinearity
            ),
        });
    }
    out
}

/// The table of one run: every metric row, then the steady-state error per switch.
pub fn summary(sc: &Scenario, r: &SimResult) -> String {
    let mut out = scenario_line(sc);
    out.push_str(&format!("outcome: {}\n\n", outcome_text(&r.outcome)));
    let mut t = Table::with_header(["metric", "value"]);
    for row in report::rows(r, sc.controller.kind)
        .into_iter()
        .filter(|row| row.key != "outcome")
    {
        t.row([row.label, row.shown]);
    }
    out.push_str(&t.render());
    let per = &r.metrics.steady_state_per_switch;
    if !per.is_empty() {
        out.push_str("\nsteady-state error per switch (mean |e| over the 1 s before it)\n");
        let mut t = Table::with_header(
            std::iter::once("switch t (s)".to_string()).chain(
                AXES.iter()
                    .map(|a| format!("{a} ({})", if *a == "psi" { "rad" } else { "m" })),
            ),
        );
        for w in per {
            t.row(std::iter::once(num(w.t)).chain(w.error.to_array().map(num)));
        }
        out.push_str(&t.render());
    }
    if let Some(e) = &r.estimation {
        out.push_str(&format!(
            "\nestimation error (RMS over every step): position {} m, velocity {} m/s, tilt {} rad (worst {}), yaw {} rad\n",
            num(e.rmse_position),
            num(e.rmse_velocity),
            num(e.rmse_tilt),
            num(e.max_tilt),
            num(e.rmse_yaw)
        ));
    }
    out
}
