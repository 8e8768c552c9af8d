//! `sosmc compare`: the same scenario under several pole designs, side by side,
//! the better value of each metric marked.
//!
//! Lower is better for every scored row (errors, overshoot, settling, tilt,
//! effort, chattering, count of non-realisable commands). A run that diverged
//! is never marked: its metrics cover only part of the run.

use crate::args::CompareArgs;
use crate::exit::{BadInput, Status, emit, warn};
use crate::overrides;
use crate::report::{self, Row};
use crate::run::{finish, scenario_line};
use crate::table::Table;
use serde_json::{Map, Value, json};
use sosmc::{ControllerKind, RunOptions, Scenario, SimResult};

/// The mark after a better value.
pub const MARK: &str = " *";

/// One column of the comparison.
struct Entry {
    label: String,
    scenario: Scenario,
    result: SimResult,
}

pub fn compare(a: &CompareArgs) -> Result<Status, BadInput> {
    let base = overrides::apply_common(overrides::load(&a.scenario)?, &a.scenario)?;
    // Pole designs fly the SOSMC; a controller kind flies the base scenario's design.
    let designs: Vec<(String, Scenario)> = a
        .presets
        .iter()
        .map(|p| (p.name().to_string(), p.design()))
        .chain(a.poles.iter().map(|p| (p.text.clone(), p.design)))
        .map(|(label, d)| {
            let mut sc = overrides::with_design(base.clone(), d);
            sc.controller.kind = ControllerKind::Sosmc;
            (label, sc)
        })
        .chain(a.controllers.iter().map(|k| {
            let mut sc = base.clone();
            sc.controller.kind = *k;
            (k.name().to_string(), sc)
        }))
        .collect();
    if designs.len() < 2 {
        return Err(BadInput::new(format!(
            "compare needs at least two runs (--preset NAME, --poles P1,P2,P3 or --controller KIND), got {}",
            designs.len()
        )));
    }
    let opts = RunOptions {
        checksum: a.checksum,
    };
    let mut entries = Vec::with_capacity(designs.len());
    for (label, sc) in designs {
        let sc = overrides::checked(sc)?;
        let result = sosmc::run_with(&sc, opts).map_err(|e| BadInput::new(e.to_string()))?;
        for w in report::stability_warnings(&result, sc.controller.kind) {
            warn(&format!("{label}: {w}"));
        }
        entries.push(Entry {
            label,
            scenario: sc,
            result,
        });
    }
    let rows: Vec<Vec<Row>> = entries
        .iter()
        .map(|e| report::rows(&e.result, e.scenario.controller.kind))
        .collect();
    let completed: Vec<bool> = entries
        .iter()
        .map(|e| !e.result.outcome.is_diverged())
        .collect();
    let best = better(&rows, &completed);
    if a.json {
        emit(
            &(serde_json::to_string_pretty(&to_json(&entries, &rows, &best)).unwrap_or_default()
                + "\n"),
        );
    } else {
        emit(&side_by_side(&base, &entries, &rows, &best));
    }
    let mut status = Status::Ok;
    for e in &entries {
        if finish(&e.result) == Status::Diverged {
            status = Status::Diverged;
        }
    }
    Ok(status)
}

/// For each row index, which runs hold the better value (the core's rule,
/// [`sosmc::table::best`]); a diverged run's metrics cover part of the run and
/// take no part.
fn better(rows: &[Vec<Row>], completed: &[bool]) -> Vec<Vec<bool>> {
    let nrow = rows.first().map_or(0, Vec::len);
    (0..nrow)
        .map(|i| {
            let scores: Vec<Option<f64>> = rows
                .iter()
                .zip(completed)
                .map(|(r, ok)| r.get(i).and_then(|row| row.score).filter(|_| *ok))
                .collect();
            sosmc::table::best(&scores)
        })
        .collect()
}

fn side_by_side(
    base: &Scenario,
    entries: &[Entry],
    rows: &[Vec<Row>],
    best: &[Vec<bool>],
) -> String {
    let mut out = scenario_line(base);
    out.push('\n');
    let mut t = Table::with_header(
        std::iter::once("metric".to_string()).chain(entries.iter().map(|e| e.label.clone())),
    );
    for (i, marks) in best.iter().enumerate() {
        let label = rows[0][i].label.clone();
        let cells = rows.iter().zip(marks).map(|(r, m)| {
            let shown = r.get(i).map_or(String::new(), |row| row.shown.clone());
            let scored = r.get(i).is_some_and(|row| row.score.is_some());
            match (m, scored) {
                (true, _) => shown + MARK,
                // Pad unmarked scores so the digits stay in line with marked ones.
                (false, true) => shown + &" ".repeat(MARK.len()),
                (false, false) => shown,
            }
        });
        t.row(std::iter::once(label).chain(cells));
    }
    out.push_str(&t.render());
    out.push_str("\n* the better (lower) value among the runs that completed\n");
    for e in entries.iter().filter(|e| e.result.outcome.is_diverged()) {
        out.push_str(&format!(
            "{}: {}\n",
            e.label,
            report::outcome_text(&e.result.outcome)
        ));
    }
    out
}

fn to_json(entries: &[Entry], rows: &[Vec<Row>], best: &[Vec<bool>]) -> Value {
    let runs: Vec<Value> = entries
        .iter()
        .map(|e| report::json(&e.scenario, &e.result, Some(&e.label)))
        .collect();
    let mut b = Map::new();
    for (i, marks) in best.iter().enumerate() {
        let who: Vec<Value> = entries
            .iter()
            .zip(marks)
            .filter(|(_, m)| **m)
            .map(|(e, _)| Value::from(e.label.clone()))
            .collect();
        if !who.is_empty() {
            b.insert(rows[0][i].key.clone(), Value::Array(who));
        }
    }
    json!({ "runs": runs, "best": b })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(score: Option<f64>) -> Vec<Row> {
        vec![Row {
            key: "k".into(),
            label: "k".into(),
            shown: String::new(),
            score,
        }]
    }

    #[test]
    fn lowest_completed_value_is_marked() {
        let rows = [row(Some(2.0)), row(Some(1.0)), row(Some(0.5))];
        assert_eq!(better(&rows, &[true, true, true]), [[false, false, true]]);
        // The diverged third run is not a candidate.
        assert_eq!(better(&rows, &[true, true, false]), [[false, true, false]]);
    }

    #[test]
    fn ties_and_text_rows_are_not_marked() {
        let rows = [row(Some(1.0)), row(Some(1.0))];
        assert_eq!(better(&rows, &[true, true]), [[false, false]]);
        // Differences the table's 4 digits cannot show are ties too.
        let rows = [row(Some(0.057961)), row(Some(0.057960))];
        assert_eq!(better(&rows, &[true, true]), [[false, false]]);
        let rows = [row(None), row(None)];
        assert_eq!(better(&rows, &[true, true]), [[false, false]]);
    }

    #[test]
    fn never_settled_loses() {
        let rows = [row(Some(f64::INFINITY)), row(Some(7.0))];
        assert_eq!(better(&rows, &[true, true]), [[false, true]]);
    }
}
