//! `sosmc presets`: the five presets, their polynomials and roots.

mod common;
use common::{json, sosmc};

const NAMES: [&str; 5] = ["reference", "table1", "s33", "eq19", "eq19-complex"];

#[test]
fn lists_all_five_by_exact_name() {
    let out = sosmc(&["presets"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let firsts: Vec<&str> = out
        .stdout
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    for n in NAMES {
        assert!(firsts.contains(&n), "`{n}` missing from\n{}", out.stdout);
    }
    assert!(
        out.stdout.contains("λ³ + 4.9λ² + 11.88λ + 4.84"),
        "{}",
        out.stdout
    );
    assert!(out.stdout.contains("-2.2+2.2j"), "{}", out.stdout);
}

#[test]
fn json_has_roots_damping_and_settling() {
    let v = json(&sosmc(&["presets", "--json"]));
    let all = v.as_array().expect("an array");
    let names: Vec<&str> = all.iter().filter_map(|p| p["name"].as_str()).collect();
    assert_eq!(names, NAMES);
    for p in all {
        assert_eq!(p["hurwitz"], true, "{}", p["name"]);
        // 2 % settling from the slowest pole: ln 50 / |Re p| > 0.
        assert!(p["settling_estimate"].as_f64().is_some_and(|t| t > 0.0));
    }
    let cx = &all[4];
    assert!((cx["zeta"].as_f64().expect("ζ of the pair") - 0.5f64.sqrt()).abs() < 1e-9);
    assert!((cx["wn"].as_f64().expect("ωn of the pair") - 2.2 * 2f64.sqrt()).abs() < 1e-9);
    assert!(all[0]["zeta"].is_null(), "three real poles have no pair");
    // The reference's 2 % estimate is ln(50)/2.
    let t = all[0]["settling_estimate"].as_f64().expect("a number");
    assert!((t - 50f64.ln() / 2.0).abs() < 1e-9);
}
