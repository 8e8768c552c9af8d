//! The two questions of "optimum" in the Sweep tab, clicked natively: each
//! button's answer is the core function's for the same inputs (flown here
//! serially), the answer applies to a side, a bound no design meets is shown
//! flagged with the least-violating design, the replay in frames gives the
//! thread's answer, and the hook's command refuses unknown fields.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::{Value, json};
use sosmc::Scenario;
use sosmc::batch::{Row, Spec, run_serial};
use sosmc::control::shape::{ShapeName, custom};
use sosmc::fastest::{Bounds, Constraints, Range, fastest, fastest_of};
use sosmc::shape_search::{ShapeSearch, optimum_shape};
use sosmc_app::study::sweep::Weights;
use sosmc_app::ui::panels::fmt_num;
use sosmc_app::{Side, SosmcApp};
use std::time::{Duration, Instant};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(900.0)
}

use crate::support::set;

/// Steps frames until the question is answered (a guard, not a measurement).
fn answered(h: &mut Harness<'_, SosmcApp>) -> Value {
    let t0 = Instant::now();
    while h.state().questions.running() {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "the question was not answered"
        );
        h.step();
    }
    h.run();
    h.state().hook_state((0.0, 0.0))["study"]["question"].clone()
}

/// B's scenario as the questions fly it.
fn base(h: &Harness<'_, SosmcApp>) -> Scenario {
    let mut b = h.state().lab.scenario(Side::B).clone();
    b.controller.kind = sosmc::ControllerKind::Sosmc;
    b.record_every = u32::MAX;
    b
}

fn serial(spec: &Spec) -> Vec<Row> {
    run_serial(spec, 0..spec.len())
}

fn short(h: &mut Harness<'_, SosmcApp>) {
    set(
        h,
        json!({"both": {"duration": 6}, "study": {"tab": "sweep", "question": {"omega0": 2.5, "max_evals": 16}}}),
    );
    h.run();
}

#[test]
fn the_optimum_shape_button_shows_the_core_answer_and_applies_to_a() {
    let mut h = harness();
    short(&mut h);
    h.get_by_label("Optimum shape at ω0 = 2.5").click();
    // One frame, not `run()`: the question then runs on a thread and asks for
    // frames until it ends, which `run()` would count as not settling.
    h.step();
    assert!(
        h.state().questions.running(),
        "the click starts the question"
    );
    let q = answered(&mut h);
    assert_eq!(q["question"], json!("at_speed"));
    assert_eq!(q["backend"], json!("threads"));
    // The core's search of the same inputs.
    let s = ShapeSearch {
        base: base(&h),
        omega0: 2.5,
        cost: Weights::default().cost().expect("the default cost"),
        max_evals: 16,
        constraints: Constraints::default(),
    };
    let found = optimum_shape(&s, &serial).expect("searched");
    let o = &q["optimum"];
    assert_eq!(o["a2"].as_f64(), Some(found.best.a2), "{q}");
    assert_eq!(o["a1"].as_f64(), Some(found.best.a1), "{q}");
    assert_eq!(o["value"].as_f64(), Some(found.best.cost), "{q}");
    assert_eq!(o["infeasible"], json!(false));
    assert_eq!(
        q["lines"].as_array().map(Vec::len),
        Some(ShapeName::all().len())
    );
    // What is shown says the same.
    let shown = format!(
        "optimum shape at ω0 = 2.5: {} (a2 {}, a1 {}), cost {}",
        found.best.name,
        fmt_num(found.best.a2, 4),
        fmt_num(found.best.a1, 4),
        sosmc::table::number(found.best.cost)
    );
    assert!(h.query_by_label(&shown).is_some(), "not shown: {shown}");
    // Apply to A: A flies it (y–φ linked), B is left as it was.
    let a_before = h.state().lab.scenario(Side::A).controller.placement;
    let b_before = h.state().lab.scenario(Side::B).controller.placement;
    h.get_by_label("Apply to A").click();
    h.run();
    let want = custom(found.best.a2, found.best.a1, 2.5).expect("Hurwitz");
    let a = h.state().lab.scenario(Side::A).controller.placement;
    assert_ne!(a.x_theta, a_before.x_theta);
    assert_eq!(a.x_theta, want);
    assert_eq!(a.y_phi, None);
    assert_eq!(
        h.state().lab.scenario(Side::B).controller.placement,
        b_before
    );
    h.run();
    assert!(h.query_by_label("A flies it").is_some());
}

#[test]
fn the_fastest_button_flags_a_bound_no_shape_meets_and_a_loose_one_answers() {
    let mut h = harness();
    short(&mut h);
    for (tilt, infeasible) in [(1e-5, true), (0.1, false)] {
        set(
            &mut h,
            json!({"study": {"question": {"max_tilt": tilt, "realisable": false}}}),
        );
        h.run();
        h.get_by_label("Fastest within bounds").click();
        h.step();
        assert!(
            h.state().questions.running(),
            "the click starts the question"
        );
        let q = answered(&mut h);
        assert_eq!(q["question"], json!("fastest"));
        let shapes: Vec<(String, [f64; 2])> = ShapeName::all()
            .into_iter()
            .map(|n| (n.name().to_string(), n.coefficients()))
            .collect();
        let b = Bounds {
            max_tilt: tilt,
            ..Bounds::default()
        };
        let found = fastest(&base(&h), &shapes, &b, &Range::default(), &serial).expect("searched");
        let (i, inf) = fastest_of(&found).expect("an answer");
        assert_eq!(inf, infeasible);
        let o = &q["optimum"];
        assert_eq!(o["name"], json!(found[i].name), "{q}");
        assert_eq!(o["infeasible"], json!(infeasible), "{q}");
        assert_eq!(
            o["omega0"].as_f64(),
            Some(found[i].omega0.unwrap_or(Range::default().lo))
        );
        h.run();
        assert_eq!(
            h.query_by_label_contains("INFEASIBLE").is_some(),
            infeasible,
            "the flag shown"
        );
    }
}

#[test]
fn in_frames_a_question_gets_the_threads_answer_and_bad_commands_are_refused() {
    let mut h = harness();
    short(&mut h);
    let go = |h: &mut Harness<'_, SosmcApp>, frames: bool| {
        set(
            h,
            json!({"study": {"question": {"ask": "at_speed", "tilt_bound": true, "max_tilt": 0.06, "frames": frames}}}),
        );
        let q = answered(h);
        assert_eq!(
            q["backend"],
            json!(if frames { "frames" } else { "threads" })
        );
        q["optimum"].clone()
    };
    let thread = go(&mut h, false);
    let frames = go(&mut h, true);
    assert_eq!(thread, frames);
    // Through the hook: apply to B, which then flies the answer.
    let reply = set(&mut h, json!({"study": {"question": {"apply": "b"}}}));
    assert_eq!(reply["rerun"], json!([]));
    let want = custom(
        thread["a2"].as_f64().expect("a2"),
        thread["a1"].as_f64().expect("a1"),
        2.5,
    )
    .expect("Hurwitz");
    assert_eq!(
        h.state().lab.scenario(Side::B).controller.placement.x_theta,
        want
    );
    for (change, needle) in [
        (json!({"question": {"bogus": 1}}), "study.question.bogus"),
        (json!({"question": {"apply": "c"}}), "study.question.apply"),
        (
            json!({"question": {"ask": "fastest", "apply": "a"}}),
            "apply once",
        ),
        (json!({"question": {"ask": "slowest"}}), "study.question"),
        (
            json!({"question": {"ask": "fastest", "max_tilt": -1}}),
            "max-tilt",
        ),
        (
            json!({"question": {"ask": "at_speed", "omega0": 0}}),
            "omega0",
        ),
    ] {
        let reply = h
            .state_mut()
            .hook_set(&json!({"study": change}).to_string());
        assert_eq!(reply["ok"], json!(false), "{change} → {reply}");
        let e = reply["error"].as_str().unwrap_or_default();
        assert!(e.contains(needle), "{e}");
    }
}
