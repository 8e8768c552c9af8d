//! `sosmc run`: one simulation, its metrics as a table or JSON, the trajectory as CSV.

use crate::args::RunArgs;
use crate::exit::{BadInput, Status, emit, warn};
use crate::report::{self, outcome_text};
use crate::table::{Table, num};
use crate::{csv, overrides};
use sosmc::metrics::AXES;
use sosmc::{ControllerKind, RunOptions, Scenario, SimResult};

pub fn run(a: &RunArgs) -> Result<Status, BadInput> {
    let sc = overrides::scenario(&a.scenario, &a.design, a.every)?;
    let r = sosmc::run_with(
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
        let v = report::json(&sc, &r, None);
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut text = summary(&sc, &r);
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
    line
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
    out
}
