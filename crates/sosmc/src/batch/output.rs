//! A batch's results as files, and the merge of shard parts into the whole.
//!
//! Two forms, the same information:
//! - CSV: a plain table that pandas, R and spreadsheets read as it is: the
//!   column line, then one line per run in index order. Numbers are in Rust's
//!   shortest round-trip form. What names the batch (its [`Header`]: kind,
//!   version, fingerprint, runs, shard) is not in the file but in a sidecar,
//!   `PATH.json` beside `PATH` ([`Part::csv_sidecar`], `{"batch": header}`,
//!   the JSON form's own `batch` object). Why a sidecar rather than a column:
//!   a column would repeat five constants on every row, and a reader types a
//!   column by its content (a fingerprint of hex digits that happen to be all
//!   decimal would come back as a number in one file and as text in another).
//! - JSON: `{"batch": header, "rows": [...], "summary": [...]}`, the summary
//!   computed from the rows alone.
//!
//! Because every run's row depends only on the batch and its index, the parts
//! of `--shard 1/N … N/N` put back in index order are the whole batch; [`merge`]
//! checks that they are parts of one batch (same fingerprint and shard count,
//! every shard once, none short) and writes the same bytes the whole gives.

use super::summary::{GroupSummary, summarise};
use super::{Row, Shard};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// What a part says about the batch it belongs to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// `batch`, `montecarlo`, …
    pub kind: String,
    /// The crate version that ran it.
    pub version: String,
    /// [`super::Spec::fingerprint`].
    pub fingerprint: String,
    /// Runs in the whole batch.
    pub runs: usize,
    /// Which slice this part is; None for the whole batch.
    pub shard: Option<Shard>,
    pub params: Vec<String>,
    pub metrics: Vec<String>,
}

impl Header {
    /// The CSV column line (no newline): run, group, the parameters, status,
    /// stopped_at, the metrics, reason.
    pub fn columns(&self) -> String {
        let mut c = vec!["run".to_string(), "group".to_string()];
        c.extend(self.params.iter().cloned());
        c.extend(["status".to_string(), "stopped_at".to_string()]);
        c.extend(self.metrics.iter().cloned());
        c.push("reason".into());
        c.join(",")
    }

    /// Same batch, whatever the slice.
    fn same_batch(&self, o: &Header) -> bool {
        self.kind == o.kind
            && self.version == o.version
            && self.fingerprint == o.fingerprint
            && self.runs == o.runs
            && self.params == o.params
            && self.metrics == o.metrics
    }
}

/// A batch's rows (all of them, or one shard's) with its header.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Part {
    pub batch: Header,
    pub rows: Vec<Row>,
}

/// The JSON form: the part and its summary.
#[derive(Serialize)]
struct PartJson<'a> {
    batch: &'a Header,
    rows: &'a [Row],
    summary: Vec<GroupSummary>,
}

#[derive(Deserialize)]
struct PartIn {
    batch: Header,
    rows: Vec<Row>,
}

/// A CSV's sidecar: the JSON form without its rows.
#[derive(Serialize, Deserialize)]
struct Sidecar {
    batch: Header,
}

fn sidecar_text(h: &Header) -> String {
    let mut s = serde_json::to_string_pretty(&Sidecar { batch: h.clone() }).unwrap_or_default();
    s.push('\n');
    s
}

/// What a CSV's sidecar is named: `PATH.json` beside `PATH` (`mc.csv` →
/// `mc.csv.json`), so that `part*.csv` picks the tables and each one's
/// header is found from its own name.
pub fn sidecar_name(csv: &str) -> String {
    format!("{csv}.json")
}

/// A CSV field, quoted when it holds a comma, quote or line break (RFC 4180);
/// line breaks become spaces so that every run stays one line.
fn csv_field(s: &str) -> String {
    let s = s.replace(['\n', '\r'], " ");
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

impl Part {
    pub fn summary(&self) -> Vec<GroupSummary> {
        summarise(&self.rows, &self.batch.metrics)
    }

    /// Whether this part has every run its header promises.
    pub fn is_complete(&self) -> bool {
        let want = match self.batch.shard {
            Some(s) => s.len_of(self.batch.runs),
            None => self.batch.runs,
        };
        self.rows.len() == want
    }

    /// The CSV table (its header is [`Part::csv_sidecar`], written beside it).
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(256 + self.rows.len() * 600);
        out.push_str(&self.batch.columns());
        out.push('\n');
        for r in &self.rows {
            let _ = write!(out, "{},{}", r.run, csv_field(&r.group));
            for p in &r.params {
                let _ = write!(out, ",{p}");
            }
            let stopped = r.stopped_at.map(|t| t.to_string()).unwrap_or_default();
            let _ = write!(out, ",{},{stopped}", r.status.name());
            for c in &r.metrics {
                let _ = write!(out, ",{}", c.text());
            }
            let _ = writeln!(out, ",{}", csv_field(&r.reason));
        }
        out
    }

    /// The text of the CSV's sidecar `PATH.json`: `{"batch": header}`.
    pub fn csv_sidecar(&self) -> String {
        sidecar_text(&self.batch)
    }

    pub fn to_json(&self) -> String {
        let j = PartJson {
            batch: &self.batch,
            rows: &self.rows,
            summary: self.summary(),
        };
        let mut s = serde_json::to_string_pretty(&j).unwrap_or_default();
        s.push('\n');
        s
    }

    pub fn from_json(text: &str) -> Result<Part, String> {
        let p: PartIn = serde_json::from_str(text).map_err(|e| e.to_string())?;
        Ok(Part {
            batch: p.batch,
            rows: p.rows,
        })
    }
}

/// The form of a part file, told by how it starts: `{` for JSON, the column
/// line's `run,` for CSV.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Csv,
    Json,
}

impl Format {
    pub fn of(text: &str) -> Option<Format> {
        let t = text.trim_start();
        if t.starts_with('{') {
            Some(Format::Json)
        } else if t.starts_with("run,") {
            Some(Format::Csv)
        } else {
            None
        }
    }
}

/// A part file as read: its name (for messages), its text and, for a CSV,
/// the text of its sidecar (None when there was none beside it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PartFile {
    pub name: String,
    pub text: String,
    pub sidecar: Option<String>,
}

/// The whole batch joined from its parts: the file's text and, for CSV, its
/// sidecar's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Merged {
    pub text: String,
    pub sidecar: Option<String>,
}

/// Checks that `headers` (named) are the shards 1..N of one batch, each once.
fn check_shards(headers: &[(&str, &Header)]) -> Result<(), String> {
    let Some((first_name, first)) = headers.first() else {
        return Err("no parts to merge".into());
    };
    let Some(count) = first.shard.map(|s| s.count) else {
        return Err(format!(
            "{first_name}: is a whole batch, not a shard (it has no `shard I/N`)"
        ));
    };
    let mut seen: Vec<Option<&str>> = vec![None; count];
    for (name, h) in headers {
        if !h.same_batch(first) {
            return Err(format!(
                "{name}: is a part of another batch than {first_name} (fingerprint {} runs {} against {} runs {})",
                h.fingerprint, h.runs, first.fingerprint, first.runs
            ));
        }
        let Some(s) = h.shard else {
            return Err(format!("{name}: is a whole batch, not a shard"));
        };
        if s.count != count {
            return Err(format!(
                "{name}: is shard {s}, but {first_name} is one of {count} shards"
            ));
        }
        if let Some(other) = seen[s.index - 1] {
            return Err(format!("{name}: shard {s} is given twice (also {other})"));
        }
        seen[s.index - 1] = Some(name);
    }
    let missing: Vec<String> = seen
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| format!("{}/{count}", i + 1))
        .collect();
    if !missing.is_empty() {
        return Err(format!("missing part: shard {}", missing.join(", ")));
    }
    Ok(())
}

/// Checks that a part holds exactly its shard's runs, each once, ascending.
fn check_runs(name: &str, shard: Shard, runs: usize, got: &[usize]) -> Result<(), String> {
    let want = shard.len_of(runs);
    if got.len() != want {
        return Err(format!(
            "{name}: holds {} of shard {shard}'s {want} runs (was it stopped early?)",
            got.len()
        ));
    }
    for (k, (g, w)) in got.iter().zip(shard.indices(runs)).enumerate() {
        if *g != w {
            return Err(format!(
                "{name}: line {} is run {g}, expected run {w} of shard {shard}",
                k + 1
            ));
        }
    }
    Ok(())
}

/// Joins the parts of one batch, in memory, into the whole.
pub fn merge(parts: Vec<(String, Part)>) -> Result<Part, String> {
    let headers: Vec<(&str, &Header)> = parts.iter().map(|(n, p)| (n.as_str(), &p.batch)).collect();
    check_shards(&headers)?;
    let mut header = parts[0].1.batch.clone();
    header.shard = None;
    let mut rows = Vec::with_capacity(header.runs);
    for (name, p) in &parts {
        let runs: Vec<usize> = p.rows.iter().map(|r| r.run).collect();
        // check_shards has just checked that every part has a shard.
        if let Some(s) = p.batch.shard {
            check_runs(name, s, header.runs, &runs)?;
        }
        rows.extend(p.rows.iter().cloned());
    }
    rows.sort_by_key(|r| r.run);
    Ok(Part {
        batch: header,
        rows,
    })
}

/// Joins part files into the text of the whole batch, in the parts' form:
/// the bytes `sosmc` writes for the whole batch (and, for CSV, its sidecar's).
pub fn merge_files(parts: &[PartFile]) -> Result<Merged, String> {
    let Some(first) = parts.first() else {
        return Err("no parts to merge".into());
    };
    let format = format_of(first)?;
    for p in parts {
        if format_of(p)? != format {
            return Err(format!(
                "{}: is not {} like {}: parts must be all CSV or all JSON",
                p.name,
                match format {
                    Format::Csv => "CSV",
                    Format::Json => "JSON",
                },
                first.name
            ));
        }
    }
    match format {
        Format::Json => {
            let parsed = parts
                .iter()
                .map(|p| {
                    Part::from_json(&p.text)
                        .map(|part| (p.name.clone(), part))
                        .map_err(|e| format!("{}: {e}", p.name))
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Merged {
                text: merge(parsed)?.to_json(),
                sidecar: None,
            })
        }
        Format::Csv => merge_csv(parts),
    }
}

fn format_of(p: &PartFile) -> Result<Format, String> {
    if p.text.trim_start().starts_with("# sosmc") {
        return Err(format!(
            "{}: starts with a `# sosmc` line, a part written before the batch's header moved into its sidecar `….json`: run that shard again",
            p.name
        ));
    }
    Format::of(&p.text).ok_or_else(|| {
        format!(
            "{}: is neither a batch CSV (starting with its `run,…` column line) nor a batch JSON",
            p.name
        )
    })
}

/// A parsed CSV part: its header (from its sidecar), its column line and its
/// run lines by index.
struct CsvPart<'a> {
    header: Header,
    lines: Vec<(usize, &'a str)>,
}

fn parse_csv_part(p: &PartFile) -> Result<CsvPart<'_>, String> {
    let name = &p.name;
    let side = p.sidecar.as_deref().ok_or_else(|| {
        format!("{name}: has no sidecar beside it (the `….json` that names its batch)")
    })?;
    let header = serde_json::from_str::<Sidecar>(side)
        .map_err(|e| format!("{name}: its sidecar is not a batch header: {e}"))?
        .batch;
    let mut lines = p.text.lines();
    let columns = lines.next().unwrap_or_default();
    if columns != header.columns() {
        return Err(format!(
            "{name}: its column line (line 1) differs from its sidecar's columns"
        ));
    }
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        if line.is_empty() {
            continue;
        }
        let run = line
            .split(',')
            .next()
            .and_then(|f| f.parse::<usize>().ok())
            .ok_or_else(|| format!("{name}: line {}: does not start with a run index", k + 2))?;
        rows.push((run, line));
    }
    Ok(CsvPart {
        header,
        lines: rows,
    })
}

fn merge_csv(parts: &[PartFile]) -> Result<Merged, String> {
    let parsed = parts
        .iter()
        .map(parse_csv_part)
        .collect::<Result<Vec<_>, _>>()?;
    let headers: Vec<(&str, &Header)> = parts
        .iter()
        .zip(&parsed)
        .map(|(f, p)| (f.name.as_str(), &p.header))
        .collect();
    check_shards(&headers)?;
    let first = &parsed[0];
    for (f, p) in parts.iter().zip(&parsed) {
        let runs: Vec<usize> = p.lines.iter().map(|(r, _)| *r).collect();
        if let Some(s) = p.header.shard {
            check_runs(&f.name, s, first.header.runs, &runs)?;
        }
    }
    let mut lines: Vec<(usize, &str)> = parsed
        .iter()
        .flat_map(|p| p.lines.iter().copied())
        .collect();
    lines.sort_by_key(|(r, _)| *r);
    let mut whole = first.header.clone();
    whole.shard = None;
    let mut out = String::with_capacity(parts.iter().map(|p| p.text.len()).sum());
    out.push_str(&whole.columns());
    out.push('\n');
    for (_, l) in lines {
        out.push_str(l);
        out.push('\n');
    }
    Ok(Merged {
        text: out,
        sidecar: Some(sidecar_text(&whole)),
    })
}
