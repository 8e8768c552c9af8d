//! The core's batch runs, for a web worker.
//!
//! The lab's web workers (`web/batch-worker.js`) each load this small wasm
//! (the core and serde_json, no UI), parse a batch [`Spec`] once and run rows
//! by index with [`sosmc::batch::run_one`], one at a time, so a worker can
//! report every run and stop between two runs. The rows are exactly the
//! native ones: the core computes the same bits on wasm32, and the row text
//! ([`encode_row`]) keeps every `f64` as it is, including the non-finite
//! metrics that a row's own JSON writes as `null`.
//!
//! It also runs the lab's optimiser ([`optimise`]): argmin's executor blocks
//! until the search ends, which a worker may do without freezing the page;
//! each evaluation is handed to the worker script as it happens
//! ([`encode_eval`]), and the page stops the search by terminating the worker.
//!
//! And it builds the paper's report for the lab's "Reproduce the paper"
//! ([`ReportBuild`]: everything but the robustness set here, that batch on
//! the page's pool of workers, then the report here), telling the page each
//! stage and every few runs as it goes.
//!
//! Natively this is a plain library (the example `native_rows` prints the
//! native rows of a spec in the same text, which the browser test compares).

use serde_json::{Value, json};
use sosmc::batch::{self, Cell, Row, Spec};
use wasm_bindgen::prelude::*;

/// Parses a batch spec (the serde JSON of [`Spec`]) and checks that it can run.
pub fn parse_spec(spec_json: &str) -> Result<Spec, String> {
    let spec: Spec = serde_json::from_str(spec_json)
        .map_err(|e| format!("the batch spec does not parse: {e}"))?;
    if let Spec::MonteCarlo(mc) = &spec {
        mc.validate()
            .map_err(|(setting, problem)| format!("Monte Carlo {setting}: {problem}"))?;
    }
    Ok(spec)
}

/// The text of one row: `{"row": <the row's JSON>}`, with
/// `"nonfinite": [[i, "inf" | "-inf" | "nan"], …]` for the metrics `i` that
/// the row's JSON can only write as `null` (JSON has no ∞ or NaN).
pub fn encode_row(row: &Row) -> String {
    let nonfinite: Vec<Value> = row
        .metrics
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c {
            Cell::Value(v) if !v.is_finite() => Some(json!([i, nonfinite_name(*v)])),
            _ => None,
        })
        .collect();
    let mut v = json!({ "row": row });
    if !nonfinite.is_empty() {
        v["nonfinite"] = Value::Array(nonfinite);
    }
    v.to_string()
}

fn nonfinite_name(v: f64) -> &'static str {
    if v.is_nan() {
        "nan"
    } else if v > 0.0 {
        "inf"
    } else {
        "-inf"
    }
}

/// Reads [`encode_row`]'s text back into the row it was made from.
pub fn decode_row(text: &str) -> Result<Row, String> {
    let mut v: Value = serde_json::from_str(text).map_err(|e| format!("row text: {e}"))?;
    let mut row: Row = serde_json::from_value(v["row"].take()).map_err(|e| format!("row: {e}"))?;
    if let Some(list) = v["nonfinite"].as_array() {
        for item in list {
            let i = item[0].as_u64().and_then(|i| usize::try_from(i).ok());
            let value = match item[1].as_str() {
                Some("inf") => f64::INFINITY,
                Some("-inf") => f64::NEG_INFINITY,
                Some("nan") => f64::NAN,
                _ => return Err(format!("row: bad non-finite entry {item}")),
            };
            match i.and_then(|i| row.metrics.get_mut(i)) {
                Some(c) => *c = Cell::Value(value),
                None => return Err(format!("row: non-finite entry {item} out of range")),
            }
        }
    }
    Ok(row)
}

/// Runs `indices` of `spec` in the order given: the JSON array of their
/// [`encode_row`] objects. An index past the end is an error.
pub fn rows_text(spec: &Spec, indices: impl IntoIterator<Item = usize>) -> Result<String, String> {
    let mut out = String::from("[");
    for (n, k) in indices.into_iter().enumerate() {
        let row = batch::run_one(spec, k)
            .ok_or_else(|| format!("run {k} is past the end of the batch ({} runs)", spec.len()))?;
        if n > 0 {
            out.push(',');
        }
        out.push_str(&encode_row(&row));
    }
    out.push(']');
    Ok(out)
}

/// A parsed batch in a worker: `new BatchRunner(specJson)` once, then
/// `run(k)` per run.
#[wasm_bindgen]
pub struct BatchRunner {
    spec: Spec,
}

#[wasm_bindgen]
impl BatchRunner {
    /// Parses the spec (the serde JSON of `sosmc::batch::Spec`); throws when
    /// it does not parse or cannot run.
    #[wasm_bindgen(constructor)]
    pub fn new(spec_json: &str) -> Result<BatchRunner, JsError> {
        parse_spec(spec_json)
            .map(|spec| BatchRunner { spec })
            .map_err(|e| JsError::new(&e))
    }

    /// Runs in the whole batch.
    pub fn len(&self) -> usize {
        self.spec.len()
    }

    pub fn is_empty(&self) -> bool {
        self.spec.is_empty()
    }

    /// Simulates run `index`: its row's text ([`encode_row`]).
    pub fn run(&self, index: u32) -> Result<String, JsError> {
        rows_text_one(&self.spec, index as usize).map_err(|e| JsError::new(&e))
    }

    /// Simulates the runs `indices` together, each row's text
    /// ([`encode_row`]) in the order given: the runs the lockstep step covers
    /// fly `lanes` at a time (0: this build's [`LANES`]; 1: one at a time),
    /// the same rows bit for bit as [`BatchRunner::run`] gives one by one.
    pub fn run_many(&self, indices: &[u32], lanes: usize) -> Result<Vec<String>, JsError> {
        rows_texts(&self.spec, indices, lanes).map_err(|e| JsError::new(&e))
    }
}

/// Lanes this build flies a batch on by default: [`sosmc::lockstep::DEFAULT_LANES`],
/// two in the `simd128` build (one f64x2 register per lane vector), one in the
/// baseline build, where lanes were measured slower (README, "Speed").
pub const LANES: usize = sosmc::lockstep::DEFAULT_LANES;

/// [`LANES`], for the worker script.
#[wasm_bindgen]
pub fn lanes() -> usize {
    LANES
}

/// True in the build compiled with wasm `simd128` (the worker script loads
/// it only where the browser validates a `simd128` module).
#[wasm_bindgen]
pub fn simd128() -> bool {
    cfg!(target_feature = "simd128")
}

/// [`BatchRunner::run_many`]'s rows; an index past the end is an error.
pub fn rows_texts(spec: &Spec, indices: &[u32], lanes: usize) -> Result<Vec<String>, String> {
    if let Some(&k) = indices.iter().find(|&&k| k as usize >= spec.len()) {
        return Err(format!(
            "run {k} is past the end of the batch ({} runs)",
            spec.len()
        ));
    }
    let lanes = if lanes == 0 { LANES } else { lanes };
    let rows = batch::run_serial_lanes(spec, indices.iter().map(|&k| k as usize), lanes);
    Ok(rows.iter().map(encode_row).collect())
}

fn rows_text_one(spec: &Spec, k: usize) -> Result<String, String> {
    batch::run_one(spec, k)
        .map(|row| encode_row(&row))
        .ok_or_else(|| format!("run {k} is past the end of the batch ({} runs)", spec.len()))
}

/// Runs `indices` of the batch `spec_json` one after another: a JSON array of
/// the rows' texts (the reference the browser test compares the workers with).
#[wasm_bindgen]
pub fn run_rows(spec_json: &str, indices: &[u32]) -> Result<String, JsError> {
    parse_spec(spec_json)
        .and_then(|spec| rows_text(&spec, indices.iter().map(|&k| k as usize)))
        .map_err(|e| JsError::new(&e))
}

/// The text of one optimiser evaluation: `{"design", "cost", "start"}`, a
/// cost of `null` standing for +∞ (a design that did not fly; costs are
/// never NaN or negative).
pub fn encode_eval(e: &sosmc::optimize::Eval) -> String {
    let cost = if e.cost.is_finite() {
        json!(e.cost)
    } else {
        Value::Null
    };
    json!({"design": e.design, "cost": cost, "start": e.start}).to_string()
}

/// Runs the optimiser on the problem `problem_json` (the serde JSON of
/// `sosmc::optimize::Problem`), one run after another, calling `on_eval`
/// with each evaluation's [`encode_eval`] text as it happens. Returns
/// `{"runs": N, "stopped": false}` when the search ends; throws when the
/// problem does not parse or cannot run.
#[wasm_bindgen]
pub fn optimise(problem_json: &str, on_eval: &js_sys::Function) -> Result<String, JsError> {
    let problem: sosmc::optimize::Problem = serde_json::from_str(problem_json)
        .map_err(|e| JsError::new(&format!("the problem does not parse: {e}")))?;
    problem
        .validate()
        .map_err(|(what, why)| JsError::new(&format!("{what}: {why}")))?;
    let runner = |spec: &Spec| batch::run_serial(spec, 0..spec.len());
    let found = sosmc::optimize::optimize(&problem, &runner, &mut |e| {
        // A callback that throws stops nothing: the page terminates the worker to stop.
        let _ = on_eval.call1(&JsValue::NULL, &JsValue::from_str(&encode_eval(e)));
        true
    });
    Ok(json!({"runs": found.runs, "stopped": found.stopped}).to_string())
}

/// How often [`ReportBuild::new`] tells the page the runs flown so far.
const REPORT_PROGRESS_EVERY: usize = 16;

/// A runner of a batch's runs in slices of `REPORT_PROGRESS_EVERY`, each
/// slice on this build's [`LANES`] (the same rows as one run after another),
/// that counts the runs into `runs` and after every whole slice of a batch
/// calls `tell(runs_in_batch, batch_len)`.
fn counting_runner<'a>(
    runs: &'a std::cell::Cell<usize>,
    tell: &'a dyn Fn(usize, usize),
) -> impl Fn(&Spec) -> Vec<Row> + 'a {
    move |spec: &Spec| {
        let n = spec.len();
        let mut rows = Vec::with_capacity(n);
        for first in (0..n).step_by(REPORT_PROGRESS_EVERY) {
            let end = (first + REPORT_PROGRESS_EVERY).min(n);
            rows.extend(batch::run_serial_lanes(spec, first..end, LANES));
            runs.set(runs.get() + (end - first));
            if n > 1 && end.is_multiple_of(REPORT_PROGRESS_EVERY) {
                tell(end, n);
            }
        }
        rows
    }
}

/// Calls the page's `on_progress(fraction, what, runs)`.
fn tell_page(on_progress: &js_sys::Function, fraction: f64, what: &str, runs: usize) {
    // A callback that throws stops nothing: the page terminates the worker to stop.
    let _ = on_progress.call3(
        &JsValue::NULL,
        &JsValue::from_f64(fraction),
        &JsValue::from_str(what),
        &JsValue::from_f64(runs as f64),
    );
}

/// The report in two steps, for the lab's "Reproduce the paper": `new
/// ReportBuild(onProgress)` flies everything but the robustness set (the
/// presets, the options, the PID baseline, the optimiser) here; the page runs
/// [`ReportBuild::spec`]'s batch on its pool of web workers, every core; then
/// [`ReportBuild::finish`] takes its rows and writes the report. The result
/// is `sosmc_report::build`'s: every row depends only on the batch and its
/// index (`sosmc-report` tests the two steps against the one; the browser
/// test compares the page's download with `sosmc reproduce`, byte for byte).
#[wasm_bindgen]
pub struct ReportBuild {
    pending: Option<sosmc_report::study::Pending>,
    runs: usize,
}

#[wasm_bindgen]
impl ReportBuild {
    /// Runs the study up to the robustness set, calling `on_progress(fraction,
    /// what, runs)` as each stage starts and every `REPORT_PROGRESS_EVERY`
    /// (16) runs of a batch (`runs`: simulations flown so far); throws when
    /// it cannot run.
    #[wasm_bindgen(constructor)]
    pub fn new(on_progress: &js_sys::Function) -> Result<ReportBuild, JsError> {
        let runs = std::cell::Cell::new(0usize);
        let stage = std::cell::RefCell::new((0.0f64, String::new()));
        let tell = |k: usize, n: usize| {
            let (f, what) = &*stage.borrow();
            tell_page(
                on_progress,
                *f,
                &format!("{what} ({k} of {n} runs)"),
                runs.get(),
            );
        };
        let runner = counting_runner(&runs, &tell);
        let pending = sosmc_report::study::gather_until_robustness(
            &sosmc_report::Options::default(),
            &runner,
            &mut |f, what| {
                *stage.borrow_mut() = (f, what.to_string());
                tell_page(on_progress, f, what, runs.get());
            },
        )
        .map_err(|e| JsError::new(&e))?;
        Ok(ReportBuild {
            pending: Some(pending),
            runs: runs.get(),
        })
    }

    /// The robustness set's batch: the serde JSON of `sosmc::batch::Spec`.
    pub fn spec(&self) -> Result<String, JsError> {
        let p = self
            .pending
            .as_ref()
            .ok_or_else(|| JsError::new("the report was finished already"))?;
        serde_json::to_string(&p.spec()).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Simulations flown here so far.
    pub fn runs(&self) -> usize {
        self.runs
    }

    /// Takes the batch's rows (a JSON array of [`encode_row`] objects, any
    /// order) and writes the report: [`report_text`]. Throws on rows that do
    /// not parse, or that are not exactly the batch's.
    pub fn finish(&mut self, rows_json: &str) -> Result<String, JsError> {
        let pending = self
            .pending
            .take()
            .ok_or_else(|| JsError::new("the report was finished already"))?;
        let rows = rows_of(rows_json, pending.spec().len()).map_err(|e| JsError::new(&e))?;
        let runs = self.runs + rows.len();
        let study = pending.finish(&rows);
        Ok(report_text(&sosmc_report::from_study(&study), runs))
    }
}

/// The rows of a JSON array of [`encode_row`] objects, in index order;
/// refuses a set that is not runs `0..len` once each.
pub fn rows_of(rows_json: &str, len: usize) -> Result<Vec<Row>, String> {
    let items: Vec<Value> =
        serde_json::from_str(rows_json).map_err(|e| format!("the rows do not parse: {e}"))?;
    let mut rows = items
        .iter()
        .map(|v| decode_row(&v.to_string()))
        .collect::<Result<Vec<Row>, String>>()?;
    rows.sort_by_key(|r| r.run);
    let complete = rows.len() == len && rows.iter().enumerate().all(|(i, r)| r.run == i);
    if !complete {
        return Err(format!(
            "{} rows for a batch of {len} runs (each run once is needed)",
            rows.len()
        ));
    }
    Ok(rows)
}

/// The answer for a built report: `{"html", "verdicts": "<one line>",
/// "claims": ["claim: holds", …], "figures": N, "runs": N}`; `html` is the
/// self-contained page (figures inline).
pub fn report_text(r: &sosmc_report::Report, runs: usize) -> String {
    let claims: Vec<String> = r.verdicts.iter().map(sosmc_report::Verdict::line).collect();
    json!({
        "html": r.html,
        "verdicts": r.verdict_line(),
        "claims": claims,
        "figures": r.figures.len(),
        "runs": runs,
    })
    .to_string()
}

/// The core's version, which the worker reports when it starts.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sosmc::batch::Status;

    fn spec_json(draws: usize) -> String {
        let sc = sosmc::Scenario::default();
        json!({"monte_carlo": {
            "draws": draws, "spread_pct": 20.0, "seed": 7, "wind": 0.5, "vary_noise": false,
            "variants": [{"name": "paper", "scenario": sc}],
        }})
        .to_string()
    }

    #[test]
    fn rows_round_trip_through_their_text() {
        let spec = parse_spec(&spec_json(2)).unwrap();
        let text = rows_text(&spec, [1, 0]).unwrap();
        let items: Vec<Value> = serde_json::from_str(&text).unwrap();
        assert_eq!(items.len(), 2);
        for (item, k) in items.iter().zip([1, 0]) {
            let row = decode_row(&item.to_string()).unwrap();
            assert_eq!(row, batch::run_one(&spec, k).unwrap());
        }
    }

    #[test]
    fn non_finite_metrics_survive() {
        let spec = parse_spec(&spec_json(1)).unwrap();
        let mut row = batch::run_one(&spec, 0).unwrap();
        row.metrics[0] = Cell::Value(f64::INFINITY);
        row.metrics[1] = Cell::Value(f64::NEG_INFINITY);
        row.metrics[2] = Cell::Value(f64::NAN);
        let back = decode_row(&encode_row(&row)).unwrap();
        assert_eq!(back.metrics[0], Cell::Value(f64::INFINITY));
        assert_eq!(back.metrics[1], Cell::Value(f64::NEG_INFINITY));
        assert!(matches!(back.metrics[2], Cell::Value(v) if v.is_nan()));
        assert_eq!(back.metrics[3..], row.metrics[3..]);
        assert_eq!(back.status, Status::Ok);
    }

    #[test]
    fn a_report_batch_s_rows_come_back_whole_in_index_order() {
        let spec = parse_spec(&spec_json(2)).unwrap();
        let text = rows_text(&spec, [1, 0]).unwrap();
        let rows = rows_of(&text, 2).unwrap();
        assert_eq!(rows, batch::run_serial(&spec, 0..2));
        let e = rows_of(&rows_text(&spec, [1]).unwrap(), 2).unwrap_err();
        assert!(e.contains("1 rows for a batch of 2"), "{e}");
        let e = rows_of(&rows_text(&spec, [1, 1]).unwrap(), 2).unwrap_err();
        assert!(e.contains("each run once"), "{e}");
        assert!(rows_of("{", 2).unwrap_err().contains("do not parse"));
    }

    #[test]
    fn run_many_gives_the_rows_of_one_at_a_time_on_any_lanes() {
        let spec = parse_spec(&spec_json(5)).unwrap();
        let one: Vec<String> = [4, 0, 2, 1, 3]
            .iter()
            .map(|&k| rows_text_one(&spec, k).unwrap())
            .collect();
        for lanes in [0, 1, 2, 4] {
            assert_eq!(
                rows_texts(&spec, &[4, 0, 2, 1, 3], lanes).unwrap(),
                one,
                "{lanes} lanes"
            );
        }
        let e = rows_texts(&spec, &[0, 9], 4).unwrap_err();
        assert!(e.contains("run 9 is past the end"), "{e}");
    }

    #[test]
    fn refusals_name_the_problem() {
        assert!(parse_spec("{").unwrap_err().contains("does not parse"));
        let e = parse_spec(&spec_json(0)).unwrap_err();
        assert!(e.contains("runs"), "{e}");
        let spec = parse_spec(&spec_json(1)).unwrap();
        assert!(rows_text(&spec, [5]).unwrap_err().contains("past the end"));
    }
}
