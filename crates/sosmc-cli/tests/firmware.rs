//! `sosmc export` and `sosmc run --controller firmware`.

mod common;
use common::{scratch, sosmc};

#[test]
fn export_names_its_scenario_in_each_format() {
    let c = sosmc(&["export", "--preset", "s33", "--format", "c"]);
    assert_eq!(c.code, Some(0), "{}", c.all());
    assert!(
        c.stdout
            .contains("scenario `paper`, design from preset s33"),
        "{}",
        c.stdout
    );
    assert!(c.stdout.contains("#define SOSMC_DESIGN_FORCED 0"));
    assert!(
        c.stdout.contains(".x_theta = { 5.0f, 12.0f, 5.0f }"),
        "{}",
        c.stdout
    );
    let j = sosmc(&[
        "export",
        "--poles=-2.2+2.2j,-2.2-2.2j,-0.5",
        "--format",
        "json",
    ]);
    assert_eq!(j.code, Some(0), "{}", j.all());
    let v: serde_json::Value = serde_json::from_str(&j.stdout).expect("JSON");
    assert_eq!(v["scenario"], "paper");
    assert_eq!(v["forced"], false);
    assert!(v["source"].as_str().unwrap_or("").contains("poles"));
    let x = v["sosmc"]["x_theta"].as_array().expect("cubic");
    assert!((x[0].as_f64().unwrap_or(0.0) - 4.9).abs() < 1e-12);
    let r = sosmc(&["export", "--format", "rust"]);
    assert!(
        r.stdout.contains("pub const CONFIG: Config<f32>"),
        "{}",
        r.stdout
    );
}

#[test]
fn an_unstable_design_is_refused_unless_forced() {
    let e = sosmc(&["export", "--poles=-1,-2,0.5", "--format", "c"]);
    assert_eq!(e.code, Some(2));
    assert!(
        e.stderr.contains("not Hurwitz") && e.stderr.contains("--force"),
        "{}",
        e.stderr
    );
    assert!(e.stdout.is_empty());
    let f = sosmc(&["export", "--poles=-1,-2,0.5", "--format", "c", "--force"]);
    assert_eq!(f.code, Some(0), "{}", f.all());
    assert!(f.stdout.contains("#define SOSMC_DESIGN_FORCED 1"));
    assert!(
        f.stdout
            .contains("FORCED: a channel's characteristic polynomial is not Hurwitz")
    );
}

#[test]
fn export_writes_vectors_that_parse() {
    let p = scratch("fw-vectors.txt");
    let o = sosmc(&[
        "export",
        "--format",
        "json",
        "--vectors",
        p.to_str().expect("path"),
        "--rows",
        "20",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let text = std::fs::read_to_string(&p).expect("written");
    assert!(text.contains("# rows: 40"));
    assert!(text.contains("# scenario: paper"));
}

#[test]
fn the_firmware_run_matches_the_core_run() {
    let core = sosmc(&["run", "--json"]);
    let fw = sosmc(&["run", "--json", "--controller", "firmware"]);
    assert_eq!(fw.code, Some(0), "{}", fw.all());
    let a: serde_json::Value = serde_json::from_str(&core.stdout).expect("JSON");
    let b: serde_json::Value = serde_json::from_str(&fw.stdout).expect("JSON");
    assert_eq!(b["firmware"]["precision"], "f32");
    for axis in ["x", "y", "z", "psi"] {
        let (x, y) = (
            a["metrics"]["rmse"][axis].as_f64().expect("rmse"),
            b["metrics"]["rmse"][axis].as_f64().expect("rmse"),
        );
        assert!(
            x > 0.0 && ((x - y) / x).abs() < 1e-3,
            "rmse.{axis}: {x} vs {y}"
        );
    }
}

#[test]
fn the_firmware_at_its_own_rate() {
    let o = sosmc(&[
        "run",
        "--json",
        "--controller",
        "firmware",
        "--fw-rate",
        "500",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v: serde_json::Value = serde_json::from_str(&o.stdout).expect("JSON");
    assert_eq!(v["firmware"]["rate_hz"], 500.0);
    for bad in [["--fw-rate", "300"], ["--fw-rate", "0"]] {
        let o = sosmc(&["run", "--controller", "firmware", bad[0], bad[1]]);
        assert_eq!(o.code, Some(2), "{}", o.all());
        assert!(o.stderr.contains("--fw-rate"), "{}", o.stderr);
    }
    let o = sosmc(&["run", "--fw-rate", "500"]);
    assert_eq!(o.code, Some(2));
    assert!(
        o.stderr.contains("only with --controller firmware"),
        "{}",
        o.stderr
    );
}

#[test]
fn the_firmware_is_for_run_only() {
    for cmd in ["poles", "bench", "export"] {
        let mut args = vec![cmd, "--controller", "firmware"];
        if cmd == "export" {
            args.extend(["--format", "c"]);
        }
        let o = sosmc(&args);
        assert_eq!(o.code, Some(2), "{cmd}: {}", o.all());
        assert!(o.stderr.contains("only `sosmc run`"), "{}", o.stderr);
    }
    // Per-stage control is the lab's: a firmware computes once per period.
    let stage = common::scenario_file("fw-stage", r#"{"control_update": "stage"}"#);
    let o = sosmc(&["run", "--controller", "firmware", "--scenario", &stage]);
    assert_eq!(o.code, Some(2), "{}", o.all());
    assert!(o.stderr.contains("control_update"), "{}", o.stderr);
    // Laws the firmware does not have are refused by field, not flown as another.
    for (flags, field) in [
        (vec!["--sliding", "implicit"], "controller.gains.sliding"),
        (vec!["--controller", "super-twisting"], "controller.kind"),
    ] {
        let file = common::scenario_file(
            &format!("fw-lacks-{}", field.replace('.', "-")),
            &if field == "controller.kind" {
                r#"{"controller": {"kind": "super-twisting"}}"#.to_string()
            } else {
                r#"{"controller": {"gains": {"sliding": "implicit"}}}"#.to_string()
            },
        );
        let o = sosmc(&["run", "--controller", "firmware", "--scenario", &file]);
        assert_eq!(o.code, Some(2), "{flags:?}: {}", o.all());
        assert!(o.stderr.contains(field), "{flags:?}: {}", o.stderr);
        let mut export = vec!["export", "--format", "c"];
        export.extend(flags.iter().copied());
        let o = sosmc(&export);
        assert_ne!(o.code, Some(0), "{flags:?}: {}", o.all());
        assert!(o.stderr.contains(field), "{flags:?}: {}", o.stderr);
    }
    let bad = sosmc(&["run", "--controller", "fpga"]);
    assert_eq!(bad.code, Some(2));
    assert!(
        bad.stderr.contains("sosmc, pid, super-twisting, firmware"),
        "{}",
        bad.stderr
    );
}
