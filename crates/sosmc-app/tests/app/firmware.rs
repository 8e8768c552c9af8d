//! The firmware in the lab, driven headlessly: a side switched to "SOSMC
//! (firmware f32)" flies its SOSMC as `sosmc-fw` builds it (the run `sosmc-export`
//! gives, close to the f64 SOSMC's), the choice survives the link, per-stage
//! control is refused with a message; and "Export for firmware" writes what
//! `sosmc export` writes, refusing an unstable design.
// The export goes to a path here (natively); in the browser the same text is a download.
#![cfg(not(target_arch = "wasm32"))]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc::{ControlUpdate, ControllerKind, Design, RunOptions};
use sosmc_app::model::files::FileAction;
use sosmc_app::model::firmware::{self, FORMATS, Format};
use sosmc_app::ui::action::Edit;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn temp_path(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("sosmc-app-fw-test-{}-{name}", std::process::id()))
}

/// |a − b| / |b| (|a − b| when b is 0).
fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        (a - b).abs()
    } else {
        ((a - b) / b).abs()
    }
}

#[test]
fn the_firmware_switch_flies_the_paper_run_close_to_the_f64_sosmc() {
    let mut h = harness();
    let paper = sosmc::Scenario::default();
    assert_eq!(
        h.state().lab.scenario(Side::A),
        &paper,
        "A is the paper's run"
    );
    let b_before = h
        .state()
        .lab
        .result(Side::B)
        .expect("a run")
        .metrics
        .clone();
    let version = h.state().lab.version;
    h.get_by_label("controller A: SOSMC (firmware f32)").click();
    h.run();
    let lab = &h.state().lab;
    assert!(lab.firmware(Side::A) && !lab.firmware(Side::B));
    assert_eq!(lab.kind(Side::A), ControllerKind::Sosmc);
    assert_eq!(lab.scenario(Side::A), &paper, "the scenario is unchanged");
    assert_eq!(lab.version, version + 1, "one run: A's");
    assert_eq!(lab.result(Side::B).expect("a run").metrics, b_before);
    let fw = lab.result(Side::A).expect("a run");
    assert!(!fw.outcome.is_diverged(), "{:?}", fw.outcome);
    assert_eq!(
        lab.run(Side::A)
            .and_then(|r| r.firmware_status)
            .map(|s| s & 3),
        Some(0)
    );
    // It is the run sosmc-export's software in the loop gives (f32, no C ABI) ...
    let (sil, _) = sosmc_export::sil::run_firmware_rust(&paper, RunOptions::default())
        .expect("the paper's run flies");
    assert_eq!(fw.metrics, sil.metrics);
    // ... not the f64 core's, but within 0.1 % of it on every RMSE.
    let core = sosmc::run(&paper).expect("valid");
    assert_ne!(fw.metrics.rmse, core.metrics.rmse, "f32 is not f64");
    let (a, c) = (&fw.metrics.rmse, &core.metrics.rmse);
    for (name, f, d) in [
        ("x", a.x, c.x),
        ("y", a.y, c.y),
        ("z", a.z, c.z),
        ("psi", a.psi, c.psi),
    ] {
        assert!(rel(f, d) < 1e-3, "rmse {name}: firmware {f} vs core {d}");
    }
    // The panels say what flies A; its SOSMC editors stay (the firmware flies them).
    assert!(h.query_by_label("A SOSMC (firmware f32)").is_some());
    assert!(
        h.query_by_label_contains("A flies SOSMC (firmware f32) in f32")
            .is_some()
    );
    // Back to the core's SOSMC: the core's run again, only A re-runs.
    let version = h.state().lab.version;
    h.get_by_label("controller A: SOSMC").click();
    h.run();
    let lab = &h.state().lab;
    assert!(!lab.firmware(Side::A));
    assert_eq!(lab.version, version + 1);
    assert_eq!(lab.result(Side::A).expect("a run").metrics, core.metrics);
}

#[test]
fn the_firmware_choice_goes_through_the_link_and_a_pid_switch_leaves_it() {
    let mut h = harness();
    h.get_by_label("controller B: SOSMC (firmware f32)").click();
    h.run();
    let hash = sosmc_app::model::hash::encode(&h.state().lab);
    let metrics = h.state().lab.result(Side::B).expect("run").metrics.clone();
    let mut h2 = harness();
    h2.state_mut().restore_from_hash(&hash);
    h2.run();
    let lab = &h2.state().lab;
    assert!(h2.state().unread_link.is_none());
    assert!(lab.firmware(Side::B) && !lab.firmware(Side::A));
    assert_eq!(lab.result(Side::B).expect("run").metrics, metrics);
    // The PID switch leaves the firmware for the core's PID.
    h2.get_by_label("controller B: PID").click();
    h2.run();
    let lab = &h2.state().lab;
    assert!(!lab.firmware(Side::B));
    assert_eq!(lab.kind(Side::B), ControllerKind::Pid);
    let direct = sosmc::run(lab.scenario(Side::B)).expect("valid");
    assert_eq!(lab.result(Side::B).expect("run").metrics, direct.metrics);
}

#[test]
fn per_stage_control_is_refused_with_a_message_not_a_panic() {
    let mut h = harness();
    // Asked for with per-stage control: refused, nothing changes.
    let mut sc = h.state().lab.scenario(Side::A).clone();
    sc.control_update = ControlUpdate::Stage;
    h.state_mut()
        .apply_edit(Edit::Set(Side::A, Box::new(sc.clone())));
    h.run();
    let version = h.state().lab.version;
    h.get_by_label("controller B: SOSMC (firmware f32)").click();
    h.run();
    assert!(!h.state().lab.firmware(Side::B));
    assert_eq!(h.state().lab.version, version);
    let (text, is_error) = h.state().notice.clone().expect("a notice");
    assert!(is_error && text.contains("control_update"), "{text}");
    assert!(
        h.query_by_label_contains("the firmware cannot fly B")
            .is_some()
    );

    // Flying the firmware, then per-stage control: B's run is refused, said in the banner.
    sc.control_update = ControlUpdate::Held;
    h.state_mut()
        .apply_edit(Edit::Set(Side::A, Box::new(sc.clone())));
    h.state_mut().apply_edit(Edit::FirmwareSosmc(Side::B));
    h.run();
    assert!(h.state().lab.firmware(Side::B));
    assert!(h.state().lab.result(Side::B).is_some());
    sc.control_update = ControlUpdate::Stage;
    h.state_mut().apply_edit(Edit::Set(Side::A, Box::new(sc)));
    h.run();
    let lab = &h.state().lab;
    assert!(lab.result(Side::B).is_none());
    assert!(
        lab.error(Side::B)
            .is_some_and(|e| e.contains("control_update"))
    );
    assert!(
        lab.result(Side::A).is_some(),
        "A's core SOSMC runs per stage"
    );
    assert!(
        h.query_by_label_contains("Controller B (SOSMC, firmware f32) could not run")
            .is_some()
    );
}

#[test]
fn export_for_firmware_writes_what_sosmc_export_writes() {
    let mut h = harness();
    for side in Side::BOTH {
        let sc = h.state().lab.scenario(side).clone();
        for f in FORMATS {
            let want = sosmc_export::export(&sc, &firmware::source(side), false)
                .expect("a stable design")
                .render(f);
            let path = temp_path(&format!("{}.{}", side.key(), firmware::extension(f)));
            h.state_mut()
                .file_action_at(FileAction::ExportFirmware(side, f), &path);
            let got = std::fs::read_to_string(&path).expect("written");
            let _ = std::fs::remove_file(&path);
            assert_eq!(got, want, "{side:?} {f:?}");
            let (text, is_error) = h.state().notice.clone().expect("a notice");
            assert!(!is_error && text.starts_with("Wrote"), "{text}");
        }
    }
    // The C header names the scenario, and the lab as its source; the JSON reads back.
    let json = h
        .state()
        .export_text(FileAction::ExportFirmware(Side::B, Format::Json))
        .expect("exports");
    let cfg = sosmc_export::config_from_json(&json).expect("reads back");
    assert_eq!(
        cfg,
        sosmc_export::fw_config::<f64>(h.state().lab.scenario(Side::B))
    );
    let c = h
        .state()
        .export_text(FileAction::ExportFirmware(Side::B, Format::C))
        .expect("exports");
    assert!(c.contains("the lab's controller B") && c.contains("SOSMC_DESIGN_FORCED 0"));
    // The menu offers it.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Export for firmware").click();
    h.run();
    for side in Side::BOTH {
        for f in FORMATS {
            let title = FileAction::ExportFirmware(side, f).title() + "…";
            assert!(h.query_by_label(&title).is_some(), "{title}");
        }
    }
}

#[test]
fn an_unstable_design_is_refused_and_nothing_is_written() {
    let mut h = harness();
    let mut sc = h.state().lab.scenario(Side::B).clone();
    sc.controller.placement.x_theta = Design::RealPoles([-1.0, -2.0, 0.5]);
    h.state_mut()
        .lab
        .set(Side::B, sc.clone())
        .expect("the lab shows it");
    // What `sosmc export` refuses without --force.
    assert!(sosmc_export::export(&sc, &firmware::source(Side::B), false).is_err());
    for f in FORMATS {
        let path = temp_path(&format!("unstable.{}", firmware::extension(f)));
        let _ = std::fs::remove_file(&path);
        h.state_mut()
            .file_action_at(FileAction::ExportFirmware(Side::B, f), &path);
        h.run();
        assert!(!path.exists(), "{f:?}: nothing written");
        let (text, is_error) = h.state().notice.clone().expect("a notice");
        assert!(is_error, "{text}");
        assert!(
            text.contains("Export for firmware refused") && text.contains("not Hurwitz"),
            "{text}"
        );
    }
    assert!(
        h.query_by_label_contains("Export for firmware refused")
            .is_some()
    );
    // A's stable design still exports.
    assert!(
        h.state()
            .export_text(FileAction::ExportFirmware(Side::A, Format::Rust))
            .is_ok()
    );
}
