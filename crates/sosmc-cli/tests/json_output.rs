//! `sosmc run --json`: the shape of the object and the paper run's values.

mod common;
use common::{json, scenario_file, sosmc};

const AXES: [&str; 4] = ["x", "y", "z", "psi"];

#[test]
fn paper_run_json_has_small_positive_errors() {
    let out = sosmc(&["run", "--json"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    for a in AXES {
        let rmse = v["rmse"][a]
            .as_f64()
            .unwrap_or_else(|| panic!("rmse.{a} is a number"));
        assert!(rmse > 0.0 && rmse < 0.3, "rmse.{a} = {rmse}");
        let sse = v["steady_state_error"][a]
            .as_f64()
            .unwrap_or_else(|| panic!("steady_state_error.{a} is a number"));
        // The reference design ends within a few mm of each setpoint.
        assert!((0.0..0.01).contains(&sse), "steady_state_error.{a} = {sse}");
        assert_eq!(v["metrics"]["rmse"][a], v["rmse"][a]);
    }
    assert_eq!(v["outcome"]["status"], "completed");
    assert_eq!(v["diverged"], false);
    assert_eq!(v["steps"], 50_000);
    assert_eq!(v["design"]["x_theta"]["hurwitz"], true);
    assert_eq!(v["design"]["x_theta"]["poles"][0], "-2");
    assert!(
        v["metrics"]["peak_tilt"]["theta"]
            .as_f64()
            .is_some_and(|t| t > 0.0 && t < 0.1)
    );
    assert!(
        v["metrics"]["steady_state_per_switch"]
            .as_array()
            .is_some_and(|a| a.len() == 5)
    );
    assert!(v.get("checksum").is_none(), "no checksum unless asked");
}

#[test]
fn checksum_is_sixteen_hex_digits_and_repeatable() {
    let sc = scenario_file("json-checksum", r#"{"duration": 2.0}"#);
    let a = json(&sosmc(&["run", "--scenario", &sc, "--json", "--checksum"]));
    let b = json(&sosmc(&["run", "--scenario", &sc, "--json", "--checksum"]));
    let c = a["checksum"].as_str().expect("a checksum string");
    assert_eq!(c.len(), 16);
    assert!(
        c.chars()
            .all(|ch| ch.is_ascii_hexdigit() && !ch.is_ascii_uppercase()),
        "{c}"
    );
    assert_eq!(a["checksum"], b["checksum"]);
    let other = json(&sosmc(&[
        "run",
        "--scenario",
        &sc,
        "--json",
        "--checksum",
        "--phi",
        "0.1",
    ]));
    assert_ne!(
        other["checksum"], a["checksum"],
        "a different run hashes differently"
    );
}

#[test]
fn flags_override_the_file() {
    let sc = scenario_file(
        "json-override",
        r#"{"duration": 2.0, "dt": 0.002,
            "controller": {"gains": {"boundary_layer": 0.2}}}"#,
    );
    let from_file = json(&sosmc(&["run", "--scenario", &sc, "--json"]));
    assert_eq!(from_file["dt"], 0.002);
    assert_eq!(from_file["boundary_layer"], 0.2);
    assert_eq!(from_file["steps"], 1000);
    let flags = json(&sosmc(&[
        "run",
        "--scenario",
        &sc,
        "--json",
        "--dt",
        "0.001",
        "--phi",
        "0",
        "--preset",
        "s33",
    ]));
    assert_eq!(flags["dt"], 0.001);
    assert_eq!(flags["boundary_layer"], 0.0);
    assert_eq!(flags["steps"], 2000);
    assert_eq!(flags["design"]["x_theta"]["cubic"]["p2"], 5.0);
    assert_eq!(flags["design"]["y_phi"]["cubic"]["p2"], 5.0);
}

#[test]
fn complex_poles_and_a_separate_y_channel() {
    let out = sosmc(&[
        "run",
        "--json",
        "--dt",
        "0.01",
        "--poles",
        "-2.2+2.2j,-2.2-2.2j,-0.5",
        "--poles-y",
        "-3,-3,-3",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let x = &v["design"]["x_theta"];
    assert!((x["zeta"].as_f64().expect("a pair has ζ") - 0.5f64.sqrt()).abs() < 1e-9);
    assert!(
        x["poles"]
            .as_array()
            .is_some_and(|p| p.iter().any(|s| s == "-2.2+2.2j"))
    );
    assert_eq!(v["design"]["y_phi"]["cubic"]["p0"], 27.0);
}

#[test]
fn table_names_every_section() {
    let out = sosmc(&["run", "--dt", "0.005"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    for needle in [
        "outcome: completed",
        "RMSE x (m)",
        "steady-state error psi (rad)",
        "overshoot",
        "2 % settling",
        "peak |theta|",
        "effort",
        "chattering",
        "ω² < 0",
        "x–θ polynomial",
        "Hurwitz",
        "per switch",
    ] {
        assert!(
            out.stdout.contains(needle),
            "missing `{needle}` in\n{}",
            out.stdout
        );
    }
}

#[test]
fn default_run_is_the_shipped_paper_file() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scenarios/paper.json"
    );
    let a = json(&sosmc(&["run", "--json", "--checksum"]));
    let b = json(&sosmc(&["run", "--scenario", file, "--json", "--checksum"]));
    assert!(a["checksum"].is_string());
    assert_eq!(a["checksum"], b["checksum"]);
    assert_eq!(a["metrics"], b["metrics"]);
}

/// `metrics.chattering_spectrum`: measured on every step whatever `--every`
/// (the pure sign's 500 Hz flip), with the describing function's prediction
/// beside it; the sample count still follows `--every`.
#[test]
fn the_chattering_spectrum_sits_in_the_metrics() {
    let sc = scenario_file("json-chatter", r#"{"duration": 6.0}"#);
    let v = json(&sosmc(&[
        "run",
        "--scenario",
        &sc,
        "--json",
        "--phi",
        "0",
        "--every",
        "10",
    ]));
    assert_eq!(v["samples"], 601);
    let c = &v["metrics"]["chattering_spectrum"];
    assert_eq!(c["sample_rate"], 1000.0);
    assert_eq!(c["segment"], 2048);
    assert_eq!(c["bandwidth_from"], "default");
    let f = c["spectra"]["u3"]["dominant"]["freq"]
        .as_f64()
        .expect("a line");
    assert!((f - 500.0).abs() < 10.0, "{f}");
    let tv = c["index"]["commanded"][2].as_f64().expect("an index");
    let total = v["metrics"]["chattering"]["u3"].as_f64().expect("a number");
    assert!((tv * 6.0 - total).abs() < 1e-9 * total, "{tv} vs {total}");
    let p = &c["predicted"]["x_theta"];
    assert_eq!(p["nonlinearity"], "relay");
    let pf = p["cycle"]["freq"].as_f64().expect("a cycle");
    assert!((pf - 500.0).abs() < 5.0, "{pf}");
    for key in [
        "u2",
        "u3",
        "u2_applied",
        "u3_applied",
        "s1",
        "s2",
        "s3",
        "s4",
    ] {
        assert!(c["spectra"][key]["power_above_bandwidth"].is_f64(), "{key}");
    }
}

/// `--estimator kalman` flies on the estimate and reports its errors;
/// `--estimator ideal` removes a file's sensors; a bad sensor field is named.
#[test]
fn the_estimator_flag_sets_the_sensors() {
    let ideal = json(&sosmc(&["run", "--json", "--checksum"]));
    assert!(ideal.get("estimation").is_none());
    let out = sosmc(&["run", "--json", "--checksum", "--estimator", "kalman"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let pos = v["estimation"]["rmse_position"].as_f64().expect("a number");
    assert!(pos > 0.0 && pos < 5e-3, "{pos}");
    assert_ne!(v["checksum"], ideal["checksum"]);
    let text = sosmc(&["run", "--estimator", "kalman"]);
    assert!(
        text.stdout.contains("sensors: IMU 1000 Hz"),
        "{}",
        text.all()
    );
    assert!(text.stdout.contains("estimation error"), "{}", text.all());
    let path = scenario_file(
        "sensors_latency",
        r#"{"sensors": {"position": {"latency": 0.02}}}"#,
    );
    let back = json(&sosmc(&[
        "run",
        "--json",
        "--checksum",
        "--scenario",
        &path,
        "--estimator",
        "ideal",
    ]));
    assert_eq!(back["checksum"], ideal["checksum"]);
    let bad = scenario_file("sensors_bad_rate", r#"{"sensors": {"imu": {"rate": 300}}}"#);
    let out = sosmc(&["run", "--scenario", &bad]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(out.stderr.contains("sensors.imu.rate"), "{}", out.all());
    let out = sosmc(&["run", "--estimator", "ekf"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
}
