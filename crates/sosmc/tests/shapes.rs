//! Designs given as a speed and a shape: `{"shape": NAME | {"a2", "a1"}, "omega0": W}`.

use sosmc::control::shape::{ShapeName, omega0, shape_of};
use sosmc::{Preset, RunOptions, Scenario, ScenarioError, run_with};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn with_x_theta(design: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_json(&format!(
        "{{\"controller\": {{\"placement\": {{\"x_theta\": {design}}}}}}}"
    ))
}

fn problem(r: Result<Scenario, ScenarioError>) -> String {
    match r {
        Err(ScenarioError::Parse { path, message, .. }) => format!("{path}: {message}"),
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn a_preset_retimed_to_its_own_speed_flies_bit_for_bit_the_same() {
    let p = Preset::S33;
    let w = omega0(&p.design().cubic());
    // Rust prints the shortest text that reads back to the same f64.
    let sc = with_x_theta(&format!("{{\"shape\": \"s33\", \"omega0\": {w}}}")).expect("valid");
    assert_eq!(sc.controller.placement.x_theta, p.design());
    let mut short = sc.clone();
    short.duration = 3.0;
    let base = Scenario::default().with_preset(p);
    let mut base_short = base.clone();
    base_short.duration = 3.0;
    let opts = RunOptions { checksum: true };
    let a = run_with(&short, opts).expect("runs").checksum;
    let b = run_with(&base_short, opts).expect("runs").checksum;
    assert_eq!(a, b);
    assert!(a.is_some());
}

#[test]
fn a_named_or_custom_shape_gives_its_speed_and_shape() {
    let sc = with_x_theta("{\"shape\": \"itae\", \"omega0\": 2}").expect("valid");
    let c = sc.controller.placement.x_theta.cubic();
    assert_eq!((c.p2, c.p1, c.p0), (3.5, 8.6, 8.0));
    let sc = with_x_theta("{\"shape\": {\"a2\": 2, \"a1\": 2}, \"omega0\": 1.5}").expect("valid");
    let c = sc.controller.placement.x_theta.cubic();
    assert!((omega0(&c) - 1.5).abs() < 1e-12);
    let [a2, a1] = shape_of(&c);
    assert!((a2 - 2.0).abs() < 1e-12 && (a1 - 2.0).abs() < 1e-12);
    let b = ShapeName::Butterworth.at(1.5).unwrap().cubic();
    assert_eq!(c, b);
}

#[test]
fn bad_speeds_and_shapes_are_named() {
    for (design, want) in [
        (
            "{\"shape\": \"itae\", \"omega0\": 0}",
            "omega0 must be a finite number > 0",
        ),
        (
            "{\"shape\": \"itae\", \"omega0\": -2}",
            "omega0 must be a finite number > 0",
        ),
        (
            "{\"shape\": \"itea\", \"omega0\": 2}",
            "unknown shape `itea`",
        ),
        (
            "{\"shape\": {\"a2\": 1, \"a1\": 0.5}, \"omega0\": 2}",
            "not Hurwitz",
        ),
        (
            "{\"shape\": {\"a2\": 1, \"a1\": 2, \"a0\": 1}, \"omega0\": 2}",
            "unknown field `a0`",
        ),
        ("{\"shape\": \"itae\"}", "needs its speed"),
        ("{\"omega0\": 2}", "needs a shape"),
        (
            "{\"shape\": \"itae\", \"omega0\": 2, \"speed\": 1}",
            "unknown field `speed`",
        ),
        (
            "{\"shape\": \"itae\", \"omega0\": 2, \"real_poles\": [-1, -1, -1]}",
            "got 2 of them",
        ),
    ] {
        let p = problem(with_x_theta(design));
        assert!(p.contains(want), "{design}: {p}");
        assert!(p.contains("x_theta"), "{design}: the field is named: {p}");
    }
}

#[test]
fn the_old_forms_still_read() {
    let sc = with_x_theta("{\"real_and_pair\": {\"real\": -0.5, \"re\": -2.2, \"im\": 2.2}}")
        .expect("valid");
    assert_eq!(
        sc.controller.placement.x_theta,
        Preset::Eq19Complex.design()
    );
    let sc = with_x_theta("{\"coefficients\": {\"p2\": 5, \"p1\": 12, \"p0\": 5}}").expect("valid");
    assert_eq!(sc.controller.placement.x_theta, Preset::S33.design());
    let p = problem(with_x_theta(
        "{\"coefficients\": {\"p2\": 5, \"p1\": 12, \"p0\": 5, \"p3\": 1}}",
    ));
    assert!(p.contains("unknown field `p3`"), "{p}");
}
