//! The plots' chattering tab: opened, it shows each side's measured line and
//! the describing function's prediction, the same figures `sosmc run --json`
//! reports for that scenario (one analysis in the core); the lab's own runs
//! are not re-flown until the tab asks.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(900.0)
}

#[test]
fn the_chattering_tab_shows_the_cores_measured_and_predicted_cycle() {
    let mut h = harness();
    // The pure sign at 250 Hz and a 30 ms motor: the describing function
    // predicts a cycle.
    let mut sc = h.state().lab.scenario(Side::A).clone();
    sc.controller.gains.boundary_layer = 0.0;
    sc.mixer.control_period = Some(0.004);
    sc.mixer.motor = Some(sosmc::actuation::MotorConfig::lag(0.03));
    sc.duration = 12.0;
    h.state_mut().apply_edit(sosmc_app::ui::action::Edit::Set(
        Side::A,
        Box::new(sc.clone()),
    ));
    h.run();
    let run = h.state().lab.run(Side::A).expect("a run");
    assert!(
        run.chattering.get().is_none(),
        "not analysed before it is shown"
    );
    h.get_by_label("chattering").click();
    h.run();
    let sc = h.state().lab.scenario(Side::A).clone();
    let (_, want) = sosmc::record::run_analysed(&sc, Default::default()).expect("flies");
    let got = h
        .state()
        .lab
        .chattering(Side::A)
        .expect("a run")
        .as_ref()
        .expect("analysed");
    assert_eq!(got.spectrum, want, "the figures of sosmc run --json");
    let psd = got.psd.as_ref().expect("densities");
    assert_eq!(psd[1].segment, want.segment);
    let cycle = want
        .predicted
        .as_ref()
        .and_then(|p| p.x_theta.cycle)
        .expect("a cycle");
    let freq = sosmc::table::short(cycle.freq);
    assert!(
        h.query_by_label_contains(&format!("x–θ (u3) predicted {freq} Hz"))
            .is_some(),
        "the prediction in words"
    );
    let line = want
        .spectra
        .as_ref()
        .and_then(|s| s.u3.dominant)
        .expect("a line");
    assert!(
        h.query_by_label_contains(&format!("u3 peak {} Hz", sosmc::table::short(line.freq)))
            .is_some(),
        "the measured line in words"
    );
}
