//! The Loop section, driven by label: a control rate, motors and the
//! implicit reaching law change both sides' scenario as the core's fields
//! say, and a combination the core refuses (motors with RK45) changes
//! nothing and says why.

use crate::support::type_into;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc::integrate::Method;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(1600.0)
}

#[test]
fn the_loop_section_samples_the_law_adds_motors_and_refuses_what_the_core_refuses() {
    let mut h = harness();
    let rmse =
        |h: &Harness<'_, SosmcApp>| h.state().lab.result(Side::A).expect("a run").metrics.rmse.x;
    let ideal = rmse(&h);
    h.get_by_label("control rate").click();
    h.run();
    h.get_by_label("250 Hz (every 4 steps)").click();
    h.run();
    for side in [Side::A, Side::B] {
        let m = &h.state().lab.scenario(side).mixer;
        assert_eq!(m.control_period, Some(0.004), "{side:?}");
    }
    let sampled = rmse(&h);
    assert_ne!(sampled, ideal, "a new run");
    let mut sc = h.state().lab.scenario(Side::A).clone();
    let want = sosmc::run(&sc).expect("flies").metrics.rmse.x;
    assert_eq!(sampled, want, "the core's run of that loop");
    h.get_by_label("motors with a lag").click();
    h.run();
    let m = h.state().lab.scenario(Side::B).mixer.motor.expect("motors");
    assert_eq!(m.tau, sosmc::actuation::Tau::uniform(0.02));
    // Back to every step and no motors: the paper's run again, bit for bit.
    h.get_by_label("motors with a lag").click();
    h.run();
    h.get_by_label("control rate").click();
    h.run();
    h.get_by_label("1000 Hz (every step)").click();
    h.run();
    assert_eq!(h.state().lab.scenario(Side::A), &sosmc::Scenario::default());
    assert_eq!(rmse(&h), ideal);
    // RK45 then motors: the core refuses motors with RK45; nothing changes.
    sc = h.state().lab.scenario(Side::A).clone();
    sc.integrator = Method::Rk45;
    h.state_mut().apply_edit(sosmc_app::ui::action::Edit::Set(
        Side::A,
        Box::new(sc.clone()),
    ));
    h.run();
    h.get_by_label("motors with a lag").click();
    h.run();
    assert!(h.state().lab.scenario(Side::A).mixer.motor.is_none());
    assert!(h.query_by_label_contains("refused: mixer.motor").is_some());
}

#[test]
fn the_implicit_reaching_law_is_a_gains_switch() {
    let mut h = harness();
    let side = h.state().editing;
    h.get_by_label("implicit reaching law").click();
    h.run();
    assert_eq!(
        h.state().lab.scenario(side).controller.gains.sliding,
        sosmc::Sliding::Implicit
    );
}

#[test]
fn the_motors_limits_are_rows_of_the_loop_and_a_range_upside_down_is_refused() {
    let mut h = harness();
    h.get_by_label("motors with a lag").click();
    h.run();
    h.get_by_label("rotor speed limits").click();
    h.run();
    let hover = sosmc::Scenario::default().plant.hover_omega_sq().sqrt();
    let m = h.state().lab.scenario(Side::A).mixer.motor.expect("motors");
    assert_eq!(m.omega_min, Some(0.0));
    let top = m.omega_max.expect("a top speed");
    assert!(
        (top / (2.0 * hover) - 1.0).abs() < 5e-3,
        "{top} against 2·{hover}"
    );
    // A top speed at hover binds: the run is the core's run of that loop.
    type_into(&mut h, "rotor ω max value", "0.8");
    let sc = h.state().lab.scenario(Side::B).clone();
    assert_eq!(sc.mixer.motor.and_then(|m| m.omega_max), Some(0.8));
    let want = sosmc::run(&sc).expect("flies").metrics.rmse.x;
    let got = h.state().lab.result(Side::B).expect("a run").metrics.rmse.x;
    assert_eq!(got, want);
    // ω min above ω max: the core refuses it, nothing changes, and it says why.
    type_into(&mut h, "rotor ω min value", "1.5");
    assert_eq!(h.state().lab.scenario(Side::B), &sc);
    assert!(
        h.query_by_label_contains("refused: mixer.motor.omega_min")
            .is_some()
    );
    h.get_by_label("rotor slew limit").click();
    h.run();
    let r = h
        .state()
        .lab
        .scenario(Side::A)
        .mixer
        .motor
        .and_then(|m| m.slew);
    assert!(
        r.is_some_and(|r| (r / (10.0 * hover) - 1.0).abs() < 5e-3),
        "{r:?}"
    );
    h.get_by_label("rotor speed limits").click();
    h.run();
    let m = h.state().lab.scenario(Side::A).mixer.motor.expect("motors");
    assert_eq!((m.omega_min, m.omega_max), (None, None));
    assert_eq!(m.slew, r, "the slew limit stays");
}
