//! `sosmc batch`: any list of scenarios, or one base scenario and a list of
//! patches, on all cores; one row per run (shardable, mergeable like every batch).

use crate::args::BatchArgs;
use crate::exit::{BadInput, emit};
use crate::overrides;
use crate::study::{self, Outputs};
use crate::table::Table;
use serde_json::Value;
use sosmc::Scenario;
use sosmc::batch::{Part, Spec, Variant};

/// Reads `--patches FILE`: a JSON array whose items are merge patches, or
/// `{"name": …, "patch": {…}}` to name a run.
pub fn read_patches(path: &std::path::Path) -> Result<Vec<(String, Value)>, BadInput> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput::new(format!("cannot read `{}`: {e}", path.display())))?;
    let v: Value = serde_json::from_str(&text)
        .map_err(|e| BadInput::new(format!("`{}`: {e}", path.display())))?;
    let Value::Array(items) = v else {
        return Err(BadInput::new(format!(
            "`{}`: must be a JSON array of patches",
            path.display()
        )));
    };
    if items.is_empty() {
        return Err(BadInput::new(format!(
            "`{}`: holds no patches",
            path.display()
        )));
    }
    items
        .into_iter()
        .enumerate()
        .map(|(i, item)| match item {
            Value::Object(mut m) if m.contains_key("patch") => {
                let name = match m.remove("name") {
                    Some(Value::String(s)) => s,
                    None => format!("patch {}", i + 1),
                    Some(other) => {
                        return Err(BadInput::new(format!(
                            "`{}`: item {}: `name` must be text, not {other}",
                            path.display(),
                            i + 1
                        )));
                    }
                };
                let patch = m.remove("patch").unwrap_or(Value::Null);
                if let Some(k) = m.keys().next() {
                    return Err(BadInput::new(format!(
                        "`{}`: item {}: unknown key `{k}` (expected `name` and `patch`)",
                        path.display(),
                        i + 1
                    )));
                }
                Ok((name, patch))
            }
            Value::Object(m) => Ok((format!("patch {}", i + 1), Value::Object(m))),
            other => Err(BadInput::new(format!(
                "`{}`: item {}: a patch is a JSON object, not {other}",
                path.display(),
                i + 1
            ))),
        })
        .collect()
}

pub fn batch(a: &BatchArgs) -> Result<u8, BadInput> {
    let spec = match (&a.patches, a.files.is_empty()) {
        (Some(p), true) => {
            let base = overrides::checked(overrides::apply_common(
                overrides::load(&a.scenario)?,
                &a.scenario,
            )?)?;
            Spec::Patches {
                base: Box::new(base),
                patches: read_patches(p)?,
            }
        }
        (None, false) => {
            let mut v = Vec::with_capacity(a.files.len());
            for f in &a.files {
                let text = std::fs::read_to_string(f)
                    .map_err(|e| BadInput::new(format!("cannot read `{}`: {e}", f.display())))?;
                let sc = Scenario::from_json(&text)
                    .map_err(|e| BadInput::new(format!("scenario file `{}`: {e}", f.display())))?;
                let sc = overrides::apply_common(sc, &a.scenario)?;
                v.push(Variant {
                    name: f.display().to_string(),
                    scenario: sc,
                });
            }
            Spec::List(v)
        }
        (Some(_), false) => {
            return Err(BadInput::new("give scenario files or --patches, not both"));
        }
        (None, true) => {
            return Err(BadInput::new(
                "nothing to run: give scenario files, or --patches FILE (with --scenario BASE or the paper's)",
            ));
        }
    };
    let out = Outputs::from(&a.out);
    out.check()?;
    let ran = study::run(&spec, &out);
    let code = study::finish_files(&ran, &out)?;
    if !matches!(out.json, Some(None)) {
        emit(&runs_table(&ran.part));
    }
    study::report_rate(&ran, &out);
    Ok(code)
}

/// The metrics a per-run line shows (the CSV and JSON hold them all).
const SHOWN: [&str; 6] = [
    "rmse.x",
    "rmse.y",
    "steady_state_error.x",
    "peak_tilt.theta",
    "chattering.u2",
    "settling_time.x",
];

/// One line per run: its name, status and a few metrics.
pub fn runs_table(part: &Part) -> String {
    let keys = sosmc::batch::metric_keys();
    let mut head = vec!["run".to_string(), "group".into(), "status".into()];
    head.extend(SHOWN.iter().map(|s| s.to_string()));
    let mut t = Table::with_header(head);
    for r in &part.rows {
        let mut cells = vec![
            r.run.to_string(),
            r.group.clone(),
            r.status.name().to_string(),
        ];
        for k in SHOWN {
            let c = keys
                .iter()
                .position(|x| x == k)
                .and_then(|i| r.metrics.get(i));
            cells.push(match c {
                Some(sosmc::batch::Cell::Value(v)) => sosmc::table::number(*v),
                Some(sosmc::batch::Cell::Never) => "never".into(),
                _ => "-".into(),
            });
        }
        t.row(cells);
    }
    let mut s = t.render();
    for r in part.rows.iter().filter(|r| !r.reason.is_empty()) {
        s.push_str(&format!("run {} ({}): {}\n", r.run, r.group, r.reason));
    }
    s
}
