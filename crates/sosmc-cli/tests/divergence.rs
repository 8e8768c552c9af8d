//! A run that diverges prints when and why and exits non-zero; unstable
//! (non-Hurwitz) designs are run but warned about.

mod common;
use common::{json, scenario_file, sosmc};

#[test]
fn unstable_poles_diverge_with_a_warning() {
    let out = sosmc(&["run", "--poles", "0.5,-2,-2"]);
    assert_eq!(out.code, Some(3), "{}", out.all());
    assert!(out.stderr.contains("not Hurwitz"), "{}", out.stderr);
    assert!(out.stdout.contains("diverged at t ="), "{}", out.stdout);
    assert!(out.stderr.contains("diverged"), "{}", out.stderr);
    assert!(out.stdout.contains("NO (unstable)"), "{}", out.stdout);
}

#[test]
fn diverged_json_says_when_and_why() {
    let out = sosmc(&["run", "--poles=0.5,-2,-2", "--json"]);
    assert_eq!(out.code, Some(3), "{}", out.all());
    let v = json(&out);
    assert_eq!(v["outcome"]["status"], "diverged");
    let t = v["outcome"]["t"].as_f64().expect("a divergence time");
    assert!(t > 0.0 && t < 50.0, "t = {t}");
    assert!(
        v["outcome"]["reason"]
            .as_str()
            .is_some_and(|r| !r.is_empty())
    );
    assert_eq!(v["design"]["x_theta"]["hurwitz"], false);
}

#[test]
fn a_badly_mistuned_model_diverges() {
    // The controller believes the 1.1 kg quadrotor weighs 20 kg.
    let sc = scenario_file("diverge-mass", r#"{"controller": {"model": {"m": 20}}}"#);
    let out = sosmc(&["run", "--scenario", &sc]);
    assert_eq!(out.code, Some(3), "{}", out.all());
    assert!(out.all().contains("diverged"), "{}", out.all());
}

#[test]
fn stable_but_unusual_poles_complete() {
    let out = sosmc(&["run", "--poles", "-1,-1.5,-3", "--dt", "0.002"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    assert!(!out.stderr.contains("warning"), "{}", out.stderr);
}
