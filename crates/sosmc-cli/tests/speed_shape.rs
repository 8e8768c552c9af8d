//! `--omega0` and `--shape`: re-timing and re-shaping a design from the command line.

mod common;
use common::{json, sosmc};

fn checksum(args: &[&str]) -> String {
    let mut a = vec!["run", "--json", "--checksum"];
    a.extend_from_slice(args);
    let out = sosmc(&a);
    assert_eq!(out.code, Some(0), "{}", out.all());
    json(&out)["checksum"]
        .as_str()
        .expect("checksum")
        .to_string()
}

#[test]
fn a_preset_at_its_own_speed_is_the_preset_bit_for_bit() {
    let out = sosmc(&["presets", "--json"]);
    let presets = json(&out);
    let s33 = presets
        .as_array()
        .and_then(|a| a.iter().find(|p| p["name"] == "s33"))
        .expect("s33 listed");
    let w = s33["omega0"].as_f64().expect("omega0");
    assert_eq!(s33["shape"]["names"][0], "s33");
    let own = format!("{w}");
    let (short, dt) = ("--dt", "0.002");
    assert_eq!(
        checksum(&["--preset", "s33", short, dt]),
        checksum(&["--preset", "s33", "--omega0", &own, short, dt])
    );
    assert_ne!(
        checksum(&["--preset", "s33", short, dt]),
        checksum(&["--preset", "s33", "--omega0", "2", short, dt])
    );
}

#[test]
fn run_json_reports_speed_and_shape_beside_the_coefficients() {
    let out = sosmc(&[
        "run", "--json", "--shape", "itae", "--omega0", "2", "--dt", "0.002",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let d = &v["design"]["x_theta"];
    assert_eq!(d["omega0"].as_f64(), Some(2.0));
    assert!((d["shape"]["a2"].as_f64().unwrap() - 1.75).abs() < 1e-12);
    assert!((d["shape"]["a1"].as_f64().unwrap() - 2.15).abs() < 1e-12);
    assert_eq!(d["shape"]["names"][0], "itae");
    assert_eq!(d["cubic"]["p0"].as_f64(), Some(8.0));
    assert_eq!(v["design"]["y_phi"]["omega0"].as_f64(), Some(2.0));
}

#[test]
fn bad_speed_or_shape_is_refused_with_exit_2() {
    for (args, needle) in [
        (&["run", "--omega0", "0"][..], "--omega0"),
        (&["run", "--omega0", "nan"][..], "--omega0"),
        (&["run", "--shape", "itea"][..], "unknown shape `itea`"),
        (
            &["run", "--poles=1,-2,-3", "--omega0", "2"][..],
            "not Hurwitz",
        ),
    ] {
        let out = sosmc(args);
        assert_eq!(out.code, Some(2), "{args:?}: {}", out.all());
        assert!(out.stderr.contains(needle), "{args:?}: {}", out.stderr);
        assert!(!out.stderr.contains("panicked"));
    }
}

#[test]
fn optimize_at_a_fixed_speed_beats_every_shape_at_that_speed() {
    let out = sosmc(&[
        "optimize",
        "--omega0",
        "2",
        "--cost",
        "itae.x",
        "--max-evals",
        "20",
        "--json",
        "--dt",
        "0.004",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let best = v["best"]["cost"].as_f64().expect("a cost");
    let cands = v["candidates"].as_array().expect("candidates");
    assert_eq!(cands.len(), 12);
    for c in cands {
        assert!(best <= c["cost"].as_f64().expect("priced"), "{c}");
    }
    // The candidates' costs are the flights' own ITAE: check one by running it.
    let r = sosmc(&[
        "run", "--json", "--shape", "itae", "--omega0", "2", "--dt", "0.004",
    ]);
    let itae = json(&r)["metrics"]["itae"]["x"].as_f64().expect("itae");
    let c = cands
        .iter()
        .find(|c| c["name"] == "itae")
        .expect("itae priced");
    assert_eq!(c["cost"].as_f64(), Some(itae));
    let bad = sosmc(&["optimize", "--omega0", "0"]);
    assert_eq!(bad.code, Some(2), "{}", bad.all());
}
