//! The stability margins under the s-plane: collapsed (and not computed)
//! until opened, then A's and B's x–θ and y–φ margins as `sosmc margins`
//! gives them, recomputed after an edit.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc::margins::Margins;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn delay_ms(lab: &sosmc_app::model::lab::Lab, side: Side) -> f64 {
    let sc = lab.scenario(side);
    let pose = sc.reference.waypoints.last().map_or([0.0; 4], |w| w.pose());
    match sosmc::margins::margins(sc, pose).expect("margins") {
        Margins::Stable { channels } => {
            1e3 * channels
                .iter()
                .find(|c| c.channel == "x-theta")
                .and_then(|c| c.delay)
                .expect("a delay margin")
        }
        Margins::Unstable { .. } => panic!("the paper's designs are stable"),
    }
}

#[test]
fn the_margins_open_under_the_s_plane_and_follow_an_edit() {
    let mut h = harness();
    let cached = |h: &Harness<'_, SosmcApp>, side: Side| {
        h.state()
            .lab
            .run(side)
            .is_some_and(|r| r.margins.get().is_some())
    };
    assert!(!cached(&h, Side::A), "closed: not computed");
    assert!(h.query_all_by_label_contains("64.08 ms").next().is_none());
    h.get_by_label_contains("Stability margins").click();
    h.run();
    h.run();
    assert!(cached(&h, Side::A) && cached(&h, Side::B));
    // A flies (λ+2)³, B s33: their x–θ delay margins, as the core computes them.
    let (a, b) = (
        delay_ms(&h.state().lab, Side::A),
        delay_ms(&h.state().lab, Side::B),
    );
    for v in [a, b] {
        let shown = format!("{} ms", sosmc::table::number(v));
        assert!(
            h.query_all_by_label_contains(&shown).next().is_some(),
            "{shown}"
        );
    }
    assert!(
        (a - 64.08).abs() < 0.01 && (b - 68.28).abs() < 0.01,
        "{a} {b}"
    );
    assert!(h.query_by_label_contains("A x-theta").is_some());
    assert!(h.query_by_label_contains("B y-phi").is_some());
    // B re-timed to the reference's speed: a new run, its margins again.
    let mut sc = h.state().lab.scenario(Side::B).clone();
    sc.controller.placement.x_theta =
        sosmc::control::shape::retime(&sc.controller.placement.x_theta, 2.0).expect("re-timed");
    h.state_mut()
        .apply_edit(sosmc_app::ui::action::Edit::Set(Side::B, Box::new(sc)));
    h.run();
    h.run();
    let b2 = delay_ms(&h.state().lab, Side::B);
    assert!((b2 - b).abs() > 1.0, "{b2} vs {b}");
    let shown = format!("{} ms", sosmc::table::number(b2));
    assert!(
        h.query_all_by_label_contains(&shown).next().is_some(),
        "{shown}"
    );
}
