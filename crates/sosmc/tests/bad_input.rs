//! Every refusal of a bad scenario names the field and the problem; none panics.

use sosmc::{Design, Scenario, ScenarioError, run};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn invalid_field(r: Result<Scenario, ScenarioError>) -> (String, String) {
    match r {
        Err(ScenarioError::Invalid { field, problem }) => (field, problem),
        other => panic!("expected Invalid, got {other:?}"),
    }
}

fn refused(s: &Scenario) -> (String, String) {
    invalid_field(s.validate().map(|_| s.clone()))
}

#[test]
fn syntax_error_names_the_line() {
    let text = "{\n  \"dt\": 0.001,\n  \"duration\": 50,,\n}";
    match Scenario::from_json(text) {
        Err(ScenarioError::Parse { line, .. }) => assert_eq!(line, 3),
        other => panic!("{other:?}"),
    }
}

#[test]
fn wrong_type_names_the_field_path() {
    let text = "{\"plant\": {\"m\": \"heavy\"}}";
    match Scenario::from_json(text) {
        Err(e @ ScenarioError::Parse { .. }) => {
            let msg = e.to_string();
            assert!(msg.starts_with("plant.m:"), "{msg}");
            assert!(msg.contains("line 1"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_field_is_refused() {
    let text = "{\"controller\": {\"gains\": {\"boundary_layr\": 0.1}}}";
    let e = Scenario::from_json(text).expect_err("typo must be refused");
    let msg = e.to_string();
    assert!(msg.contains("controller.gains"), "{msg}");
    assert!(msg.contains("boundary_layr"), "{msg}");
}

#[test]
fn non_finite_numbers_are_refused() {
    // JSON has no NaN literal; an out-of-range number is the file's way to say infinity.
    assert!(Scenario::from_json("{\"dt\": NaN}").is_err());
    let e = Scenario::from_json("{\"dt\": 1e999}").expect_err("infinite dt");
    assert!(e.to_string().starts_with("dt:"), "{e}");
    // Built in code, NaN and infinities are caught by validation.
    let mut s = Scenario::default();
    s.controller.gains.eps[2] = f64::NAN;
    assert_eq!(refused(&s).0, "controller.gains.eps[2]");
    let mut s = Scenario::default();
    s.plant.jz = f64::INFINITY;
    assert_eq!(refused(&s).0, "plant.jz");
    let mut s = Scenario::default();
    s.controller.placement.x_theta = Design::RealPoles([-1.0, f64::NAN, -2.0]);
    assert_eq!(refused(&s).0, "controller.placement.x_theta");
}

#[test]
fn non_positive_dt_is_refused() {
    for dt in [0.0, -0.001] {
        let mut s = Scenario::default();
        s.dt = dt;
        let (f, p) = refused(&s);
        assert_eq!(f, "dt");
        assert!(p.contains("> 0"), "{p}");
        assert!(run(&s).is_err());
    }
}

#[test]
fn non_positive_mass_or_inertia_is_refused() {
    let text = "{\"plant\": {\"m\": -1}}";
    let (f, _) = invalid_field(Scenario::from_json(text));
    assert_eq!(f, "plant.m");
    let mut s = Scenario::default();
    s.controller.model.jx = 0.0;
    assert_eq!(refused(&s).0, "controller.model.jx");
}

#[test]
fn empty_waypoints_are_refused() {
    let (f, p) = invalid_field(Scenario::from_json("{\"reference\": {\"waypoints\": []}}"));
    assert_eq!(f, "reference.waypoints");
    assert!(p.contains("at least one"), "{p}");
}

#[test]
fn waypoint_times_out_of_order_are_refused() {
    let mut s = Scenario::default();
    s.reference.waypoints[3].t = 15.0;
    let (f, p) = refused(&s);
    assert_eq!(f, "reference.waypoints[3].t");
    assert!(p.contains("increase"), "{p}");
}

#[test]
fn non_hurwitz_poles_are_allowed_and_reported() {
    let mut s = Scenario::default();
    s.controller.placement.x_theta = Design::RealPoles([0.5, -2.0, -2.0]);
    let r = run(&s).expect("unstable poles are a valid experiment");
    assert!(!r.design_stable());
    assert!(!r.design[0].hurwitz);
}

#[test]
fn a_run_that_would_store_too_many_samples_is_refused() {
    let mut s = Scenario::default();
    s.dt = 1e-5;
    s.record_every = 1;
    let (f, p) = refused(&s);
    assert_eq!(f, "record_every");
    assert!(p.contains("raise record_every"), "{p}");
    s.record_every = 100;
    assert!(s.validate().is_ok());
}
