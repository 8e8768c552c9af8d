//! "Reproduce the paper", natively: driven through the browser hook's
//! methods with the folder named (instead of the dialog) and through the
//! window's buttons by label. The report lands in the folder whole, names
//! every preset and states every verdict the window shows; a folder with
//! something in it is asked about first, and a cancel leaves it as it was.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::{Value, json};
use sosmc::Preset;
use sosmc_app::SosmcApp;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sosmc-app-repro-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn repro(h: &Harness<'_, SosmcApp>) -> Value {
    h.state().hook_state((0.0, 0.0))["study"]["reproduce"].clone()
}

/// Steps frames until the build ends (its frames keep asking for the next
/// one). Returns the state then and what was seen while it ran: the largest
/// fraction below 1, the stages, and whether the progress bar was drawn.
fn run_to_end(h: &mut Harness<'_, SosmcApp>) -> (Value, f64, Vec<String>, bool) {
    let t0 = Instant::now();
    let (mut top, mut stages, mut bar) = (0.0f64, Vec::<String>::new(), false);
    while repro(h)["running"] == json!(true) {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "the report did not end: {}",
            repro(h)
        );
        h.step();
        let r = repro(h);
        if r["running"] == json!(true) {
            let f = r["fraction"].as_f64().unwrap_or(0.0);
            if f < 1.0 {
                top = top.max(f);
            }
            let s = r["stage"].as_str().unwrap_or_default().to_string();
            if stages.last() != Some(&s) {
                stages.push(s);
            }
            bar |= h.state().hook_state((0.0, 0.0))["widgets"]
                .get("reproduce_progress")
                .is_some();
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    h.step();
    (repro(h), top, stages, bar)
}

/// Names beside `dir` that are its staging folders.
fn leftovers(dir: &Path) -> Vec<String> {
    let name = dir
        .file_name()
        .expect("name")
        .to_string_lossy()
        .into_owned();
    std::fs::read_dir(dir.parent().expect("parent"))
        .expect("parent")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&format!(".{name}.reproduce")))
        .collect()
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

#[test]
fn the_report_is_written_to_the_named_folder_with_every_preset_and_the_verdicts() {
    let dir = scratch("ok");
    let mut h = harness();
    let t0 = Instant::now();
    let reply = h
        .state_mut()
        .hook_set(&json!({"study": {"reproduce": {"dir": dir}}}).to_string());
    assert_eq!(reply["ok"], json!(true), "{reply}");
    assert_eq!(repro(&h)["backend"], json!("threads"));
    let (end, top, stages, bar) = run_to_end(&mut h);
    let secs = t0.elapsed().as_secs_f64();
    let mut heads: Vec<&str> = stages
        .iter()
        .map(|s| s.split(" (").next().unwrap_or(s))
        .collect();
    heads.dedup();
    eprintln!("native report (debug test build): {secs:.1} s; stages {heads:?}");
    let out = &end["outcome"];
    assert_eq!(out["kind"], json!("built"), "{end}");
    assert_eq!(out["place"], json!(dir.display().to_string()));
    assert!(bar, "the progress bar was drawn while it ran");
    // The bar moves through the stages, and through the robustness set run by
    // run. The test samples the stage between frames: on a quiet machine the
    // short stages (the presets, the options) can pass between two samples, so
    // only the long robustness stage, seen at several run counts, is required.
    const ROBUST: &str = "the Monte Carlo robustness set";
    assert!(heads.len() >= 3, "stages {heads:?}");
    assert!(heads.contains(&ROBUST), "stages {heads:?}");
    let counts = stages.iter().filter(|s| s.starts_with(ROBUST)).count();
    assert!(
        counts >= 2,
        "the robustness stage at {counts} run counts: {stages:?}"
    );
    assert!(top > 0.5, "the bar reached {top}");
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert!(html.starts_with("<!doctype html>"));
    for p in Preset::ALL {
        assert!(
            md.contains(&format!("| {} |", p.name())),
            "{} in the table",
            p.name()
        );
        assert!(
            html.contains(&format!(">{}<", p.name())),
            "{} in the HTML",
            p.name()
        );
    }
    // Every verdict the window shows is the one the report states.
    let claims: Vec<&str> = out["claims"]
        .as_array()
        .expect("claims")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(claims.len(), sosmc_report::Claim::ALL.len(), "{claims:?}");
    for c in &claims {
        let (title, holds) = c.split_once(": ").expect("claim: holds");
        // `holds (at equal speed: holds)` for the claims judged at both speeds.
        let (own, equal) = match holds.split_once(" (at equal speed: ") {
            Some((own, rest)) => (own, rest.strip_suffix(')')),
            None => (holds, None),
        };
        let stated = format!("{}: <strong>{own}</strong>", capitalise(title));
        assert!(html.contains(&stated), "the HTML states {stated}");
        if let Some(e) = equal {
            assert!(html.contains(&format!("the claim {e}.")), "{c}");
        }
    }
    assert_eq!(out["verdicts"], json!(claims.join(" · ")));
    // Figures inline in the page and as files beside it.
    let svgs = std::fs::read_dir(&dir)
        .expect("dir")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "svg"))
        })
        .count();
    assert!(
        svgs >= 21 && out["figures"] == json!(svgs),
        "{svgs} figures: {out}"
    );
    assert_eq!(html.matches("<svg ").count(), svgs);
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // The window says where it went.
    h.get_by_label_contains("written to");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_busy_folder_is_asked_about_and_a_cancel_leaves_it_as_it_was() {
    let dir = scratch("busy");
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("keep.txt"), "mine").expect("file");
    let mut h = harness();
    let reply = h
        .state_mut()
        .hook_set(&json!({"study": {"reproduce": {"dir": dir}}}).to_string());
    assert_eq!(reply["ok"], json!(false), "{reply}");
    let e = reply["error"].as_str().unwrap_or_default();
    assert!(e.contains("not empty"), "{e}");
    h.run();
    let r = repro(&h);
    assert_eq!(r["running"], json!(false));
    assert_eq!(r["confirm"], json!(dir.display().to_string()));
    // Asked in the window; "Replace its contents" starts, Cancel stops it.
    h.get_by_label("Replace its contents").click();
    h.step();
    assert_eq!(repro(&h)["running"], json!(true), "{}", repro(&h));
    h.step();
    h.get_by_label("Cancel").click();
    let (end, ..) = run_to_end(&mut h);
    assert_eq!(end["outcome"]["kind"], json!("cancelled"), "{end}");
    assert_eq!(
        std::fs::read_to_string(dir.join("keep.txt"))
            .ok()
            .as_deref(),
        Some("mine")
    );
    assert!(!dir.join("report.html").exists());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // A refused folder: a file is not one.
    let file = dir.join("keep.txt");
    let reply = h
        .state_mut()
        .hook_set(&json!({"study": {"reproduce": {"dir": file, "force": true}}}).to_string());
    assert_eq!(reply["ok"], json!(false), "{reply}");
    assert!(
        reply["error"]
            .as_str()
            .unwrap_or_default()
            .contains("not a folder"),
        "{reply}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn closing_the_app_mid_build_leaves_no_staging_folder() {
    let dir = scratch("closed");
    let mut h = harness();
    let reply = h
        .state_mut()
        .hook_set(&json!({"study": {"reproduce": {"dir": dir}}}).to_string());
    assert_eq!(reply["ok"], json!(true), "{reply}");
    h.step();
    assert_eq!(repro(&h)["running"], json!(true), "{}", repro(&h));
    // The staging folder exists while the build runs.
    assert_eq!(leftovers(&dir).len(), 1, "{:?}", leftovers(&dir));
    eframe::App::on_exit(h.state_mut());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    assert!(!dir.exists(), "the target was created");
    // The build's thread ends on its own and writes nothing.
    let (end, ..) = run_to_end(&mut h);
    assert_eq!(end["outcome"]["kind"], json!("cancelled"), "{end}");
    assert!(leftovers(&dir).is_empty() && !dir.exists());
}
