//! Each kind of bad input is refused with exit code 2 and a message naming the problem.

mod common;
use common::{Out, scenario_file, sosmc};

fn refused(out: &Out, needles: &[&str]) {
    assert_eq!(out.code, Some(2), "exit code 2 expected:\n{}", out.all());
    assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
    for n in needles {
        assert!(
            out.stderr.contains(n),
            "`{n}` not in stderr:\n{}",
            out.stderr
        );
    }
}

fn with_file(name: &str, json: &str, needles: &[&str]) {
    let sc = scenario_file(name, json);
    refused(&sosmc(&["run", "--scenario", &sc]), needles);
}

#[test]
fn negative_mass_names_the_field() {
    with_file("bad-mass", r#"{"plant": {"m": -1}}"#, &["plant.m", "> 0"]);
    with_file(
        "bad-inertia",
        r#"{"controller": {"model": {"jx": 0}}}"#,
        &["controller.model.jx"],
    );
}

#[test]
fn syntax_error_names_the_line() {
    with_file(
        "bad-syntax",
        "{\n  \"dt\": 0.001,\n  \"plant\": {\"m\": 1.1,,}\n}",
        &["line 3"],
    );
}

#[test]
fn unknown_field_is_named() {
    with_file(
        "bad-field",
        r#"{"plant": {"mass": 1.1}}"#,
        &["unknown field `mass`", "line 1"],
    );
}

#[test]
fn empty_waypoints() {
    with_file(
        "bad-empty",
        r#"{"reference": {"waypoints": []}}"#,
        &["reference.waypoints", "at least one"],
    );
}

#[test]
fn times_out_of_order() {
    with_file(
        "bad-order",
        r#"{"reference": {"waypoints": [
            {"t": 0, "x": 0, "y": 0, "z": 1, "psi": 0},
            {"t": 5, "x": 1, "y": 0, "z": 1, "psi": 0},
            {"t": 5, "x": 1, "y": 1, "z": 1, "psi": 0}]}}"#,
        &["reference.waypoints[2].t", "increase"],
    );
}

#[test]
fn wrong_type_names_field_and_line() {
    with_file("bad-type", "{\n\"dt\": \"fast\"\n}", &["dt", "line 2"]);
}

#[test]
fn missing_file() {
    refused(
        &sosmc(&["run", "--scenario", "/nonexistent/scenario.json"]),
        &["cannot read", "/nonexistent/scenario.json"],
    );
}

#[test]
fn bad_flag_values() {
    refused(&sosmc(&["run", "--dt", "0"]), &["--dt", "> 0"]);
    refused(&sosmc(&["run", "--dt", "-1"]), &["--dt", "> 0"]);
    refused(&sosmc(&["run", "--dt", "abc"]), &["--dt", "not a number"]);
    refused(&sosmc(&["run", "--phi", "nan"]), &["--phi", "finite"]);
    refused(&sosmc(&["run", "--phi", "-0.1"]), &["--phi", ">= 0"]);
    refused(&sosmc(&["run", "--every", "0"]), &["--every"]);
    refused(&sosmc(&["bench", "--runs", "0"]), &["--runs"]);
    refused(&sosmc(&["run", "--dt", "1e-9"]), &["dt", "50 million"]);
}

#[test]
fn bad_presets_and_poles() {
    refused(
        &sosmc(&["run", "--preset", "fast"]),
        &["unknown preset `fast`", "eq19-complex"],
    );
    refused(
        &sosmc(&["compare", "--preset", "s33", "--preset", "nope"]),
        &["unknown preset `nope`"],
    );
    refused(
        &sosmc(&["run", "--poles", "1,2"]),
        &["--poles", "expected 3 poles, got 2"],
    );
    refused(
        &sosmc(&["run", "--poles", "-1,-2,abc"]),
        &["--poles", "`abc` is not a pole"],
    );
    refused(
        &sosmc(&["run", "--poles", "-1+1j,-1+1j,-2"]),
        &["--poles", "conjugate"],
    );
    refused(
        &sosmc(&["run", "--preset", "s33", "--poles", "-1,-1,-1"]),
        &["cannot be used with"],
    );
}

#[test]
fn a_reference_csv_is_flown_and_a_bad_row_is_named() {
    let good = common::scratch("ref_ok.csv");
    let mut text = String::from("t,x,y,z,psi\n");
    for i in 0..=100 {
        let t = i as f64 * 0.1;
        text.push_str(&format!("{t},{},{},0.5,0\n", 0.1 * t.min(5.0), 0.0));
    }
    std::fs::write(&good, text).expect("scratch file");
    let out = common::sosmc(&[
        "run",
        "--reference",
        good.to_str().expect("utf-8"),
        "--json",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = common::json(&out);
    assert!(v["rmse"]["x"].as_f64().expect("a number") < 0.1);
    let bad = common::scratch("ref_bad.csv");
    std::fs::write(&bad, "t,x,y,z,psi\n0,0,0,0.5,0\n1,0,zero,0.5,0\n").expect("scratch file");
    let out = common::sosmc(&["run", "--reference", bad.to_str().expect("utf-8")]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(
        out.stderr.contains("line 3") && out.stderr.contains("`zero`"),
        "{}",
        out.all()
    );
}

#[test]
fn loop_fields_and_flags_are_refused_by_name() {
    with_file(
        "bad-period",
        r#"{"mixer": {"control_period": 0.0025}}"#,
        &["mixer.control_period", "whole number of steps"],
    );
    with_file(
        "bad-tau",
        r#"{"mixer": {"motor": {"tau": 0}}}"#,
        &["mixer.motor.tau", "> 0"],
    );
    with_file(
        "bad-limits",
        r#"{"mixer": {"motor": {"tau": 0.02, "omega_min": 4, "omega_max": 2}}}"#,
        &["mixer.motor.omega_min", "above omega_max"],
    );
    refused(
        &sosmc(&["run", "--control-rate", "300"]),
        &["--control-rate 300", "whole number"],
    );
    refused(&sosmc(&["run", "--delay", "-0.002"]), &["--delay", ">= 0"]);
    refused(
        &sosmc(&["run", "--delay", "80"]),
        &["mixer.delay", "longer than the run"],
    );
    refused(
        &sosmc(&["run", "--motor-tau", "0"]),
        &["--motor-tau", "> 0"],
    );
    refused(
        &sosmc(&["run", "--motor-omega-max", "3"]),
        &["--motor-omega-max", "--motor-tau"],
    );
}
