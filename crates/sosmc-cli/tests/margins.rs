//! `sosmc margins`: per-channel margins of the linearised loop, or "unstable".

mod common;
use common::{json, sosmc};

#[test]
fn margins_of_a_stable_design_per_channel() {
    let out = sosmc(&["margins", "--preset", "s33", "--json"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    assert_eq!(v["margins"]["status"], "stable");
    let chans = v["margins"]["channels"].as_array().expect("channels");
    let names: Vec<&str> = chans.iter().filter_map(|c| c["channel"].as_str()).collect();
    assert_eq!(names, ["z", "y-phi", "x-theta", "psi"]);
    for c in chans {
        let pm = c["phase_deg"].as_f64().expect("a crossover");
        assert!(pm > 0.0 && pm < 180.0, "{c}");
        let d = c["delay"].as_f64().expect("a delay margin");
        assert!(d > 0.0, "{c}");
    }
    assert!((v["design"]["omega0"].as_f64().unwrap() - 5f64.cbrt()).abs() < 1e-12);
    let table = sosmc(&["margins", "--preset", "s33"]);
    assert_eq!(table.code, Some(0));
    assert!(table.stdout.contains("delay margin (ms)") && table.stdout.contains("x-theta"));
}

#[test]
fn an_unstable_design_reports_unstable_and_no_numbers() {
    let out = sosmc(&["margins", "--poles=0.5,-2,-2", "--json"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    assert_eq!(v["margins"]["status"], "unstable");
    assert!(v["margins"].get("channels").is_none());
    let t = sosmc(&["margins", "--poles=0.5,-2,-2"]);
    assert!(t.stdout.contains("unstable"), "{}", t.stdout);
    assert!(!t.stdout.contains("phase margin"), "{}", t.stdout);
}

#[test]
fn bad_flags_are_refused() {
    let out = sosmc(&["margins", "--omega0", "-2"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
}
