//! `sosmc reproduce`: the report holds every preset's metrics exactly as
//! `sosmc compare` prints them, its figures are valid SVG with one series per
//! preset, and bad output folders are refused without writing anything.

mod common;
mod reproduce_support;

use reproduce_support::{PRESETS, compare_rows, md_rows};

use common::{scratch, sosmc};
use std::path::Path;

fn reproduce(dir: &Path, extra: &[&str]) -> common::Out {
    let d = dir.to_string_lossy().into_owned();
    let mut args = vec!["reproduce", "--out", d.as_str(), "--runs", "2"];
    args.extend_from_slice(extra);
    sosmc(&args)
}

fn fresh(name: &str) -> std::path::PathBuf {
    let d = scratch(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every element with class="series": its data-series name. Fails on XML that does not parse.
fn series_of(svg: &str) -> Vec<String> {
    use quick_xml::events::Event;
    let mut r = quick_xml::Reader::from_str(svg);
    let mut names = Vec::new();
    let mut depth = 0i64;
    let mut roots = 0;
    loop {
        match r.read_event() {
            Ok(Event::Eof) => break,
            Ok(ev @ (Event::Start(_) | Event::Empty(_))) => {
                let (e, start) = match &ev {
                    Event::Start(e) => (e.clone(), true),
                    Event::Empty(e) => (e.clone(), false),
                    _ => unreachable!(),
                };
                if depth == 0 {
                    roots += 1;
                    assert_eq!(e.name().as_ref(), b"svg", "the root is <svg>");
                }
                let mut class = None;
                let mut name = None;
                for a in e.attributes() {
                    let a = a.expect("well-formed attribute");
                    let v = a
                        .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                        .expect("escaped value")
                        .into_owned();
                    match a.key.as_ref() {
                        b"class" => class = Some(v),
                        b"data-series" => name = Some(v),
                        _ => {}
                    }
                }
                if class.as_deref() == Some("series") {
                    names.push(name.expect("a series is named"));
                }
                if start {
                    depth += 1;
                }
            }
            Ok(Event::End(_)) => depth -= 1,
            Ok(_) => {}
            Err(e) => panic!("not XML at {}: {e}", r.buffer_position()),
        }
    }
    assert_eq!(depth, 0, "every element closed");
    assert_eq!(roots, 1, "one root element");
    names
}

#[test]
fn the_report_holds_every_presets_metrics_as_compare_prints_them() {
    let dir = fresh("reproduce-ok");
    let out = reproduce(&dir, &[]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    for p in PRESETS {
        assert!(md.contains(&format!("| {p} |")), "{p} in the Markdown");
        assert!(html.contains(p), "{p} in the HTML");
    }
    // The metrics table is the one whose header names the five presets and which has an outcome row.
    let section = &md[md.find("## Metrics").expect("metrics section")..];
    let table = md_rows(section);
    let compare = compare_rows();
    let mut checked = 0;
    for (label, cells) in &compare {
        if !label.contains('(')
            && !label.starts_with("zero crossings")
            && !label.starts_with("decay")
            && !label.starts_with("effort")
            && !label.starts_with("chattering")
            && !label.starts_with("applied")
            && !label.starts_with("steps needing")
        {
            continue;
        }
        let Some((_, md_cells)) = table.iter().find(|(l, _)| l == label) else {
            panic!("the report has no row `{label}`");
        };
        assert_eq!(md_cells, cells, "row `{label}`: report against compare");
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} rows compared");
    // And the numbers are really there: one known figure of the paper run.
    assert!(
        md.contains("| RMSE x (m) | 0.1253 * |"),
        "reference's RMSE x, marked"
    );
    // Every figure inline in the HTML.
    let n_svg = std::fs::read_dir(&dir)
        .expect("dir")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "svg"))
        })
        .count();
    assert_eq!(html.matches("<svg ").count(), n_svg);
    assert!(n_svg >= 21, "{n_svg} figures");
    // Each verdict is stated.
    for claim in [
        "A better step response",
        "Smaller steady-state error",
        "Less oscillation",
        "More precise tracking",
        "Better flight stability",
        "Robustness",
        "Chattering removed by the saturation function",
        "An optimum characteristic equation",
    ] {
        assert!(md.contains(&format!("### {claim}: **")), "{claim}");
    }
    // Figures: valid SVG, one series per preset (the trajectory figures) or per variant (robustness).
    for e in std::fs::read_dir(&dir).expect("dir") {
        let path = e.expect("entry").path();
        if path.extension().is_none_or(|x| x != "svg") {
            continue;
        }
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let svg = std::fs::read_to_string(&path).expect("svg");
        let series = series_of(&svg);
        for p in PRESETS {
            assert_eq!(
                series.iter().filter(|s| s.as_str() == p).count(),
                1,
                "{name}: one series of {p} in {series:?}"
            );
        }
        if name.starts_with("fig-robust") {
            assert!(
                series.contains(&"pid".to_string()) && series.contains(&"optimised".to_string()),
                "{name}"
            );
        }
        assert!(md.contains(&format!("]({name})")), "report.md shows {name}");
    }
}

#[test]
fn a_non_empty_folder_is_refused_unless_forced() {
    let dir = fresh("reproduce-busy");
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("keep.txt"), "mine").expect("file");
    let out = reproduce(&dir, &[]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(
        out.stderr.contains("not empty") && out.stderr.contains("--force"),
        "{}",
        out.stderr
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("keep.txt"))
            .ok()
            .as_deref(),
        Some("mine")
    );
    assert!(!dir.join("report.html").exists());
    let out = reproduce(&dir, &["--force"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    assert!(dir.join("report.html").exists() && !dir.join("keep.txt").exists());
    // No temporary folder is left beside it.
    let parent = dir.parent().expect("parent");
    let left: Vec<String> = std::fs::read_dir(parent)
        .expect("parent")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("reproduce-busy.reproduce"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn an_unwritable_place_or_a_file_is_refused_and_nothing_is_written() {
    // The parent is a file: no folder can be made there (root bypasses permission bits).
    let file = scratch("reproduce-a-file");
    std::fs::write(&file, "x").expect("file");
    let inside = file.join("report");
    let out = reproduce(&inside, &[]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(out.stderr.contains("cannot write"), "{}", out.stderr);
    assert!(
        !out.stderr.contains("[ 10 %]"),
        "refused before running: {}",
        out.stderr
    );
    assert_eq!(std::fs::read_to_string(&file).ok().as_deref(), Some("x"));
    // --out naming a file.
    let out = reproduce(&file, &["--force"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(out.stderr.contains("not a folder"), "{}", out.stderr);
    // Bad --runs.
    let out = reproduce(&fresh("reproduce-zero"), &["--runs", "0"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(!fresh("reproduce-zero").exists());
    let out = sosmc(&["reproduce"]);
    assert_eq!(out.code, Some(2), "--out is required: {}", out.all());
}
