//! The verdicts follow from the report's own numbers: recomputed from the
//! study they are the report's, and changing one metric moves them.

use sosmc_report::render::findings;
use sosmc_report::verdict::{Claim, Holds, REFERENCE, verdict, verdicts};
use sosmc_report::{Options, from_study, study};

fn small_study() -> sosmc_report::Study {
    let opts = Options {
        draws: 2,
        optimize_evals: 9,
        ..Default::default()
    };
    let runner = |spec: &sosmc::batch::Spec| sosmc::batch::run_serial(spec, 0..spec.len());
    study::gather(&opts, &runner, &mut |_, _| {}).expect("the paper's study runs")
}

#[test]
fn verdicts_are_computed_from_the_reports_numbers_and_flip_with_them() {
    let s = small_study();
    let report = from_study(&s);
    let f = findings(&s);
    assert_eq!(
        report.verdicts,
        verdicts(&f),
        "the report states the verdicts of its numbers"
    );
    for v in &report.verdicts {
        let head = format!(
            "{}: **{}**",
            {
                let t = v.claim.title();
                t[..1].to_uppercase() + &t[1..]
            },
            v.holds.text()
        );
        assert!(report.markdown.contains(&head), "{head}");
    }
    // The simulation's finding: the reference's steady-state error is the smallest.
    let sse = verdict(&f, Claim::SteadyState);
    assert_eq!(sse.holds, Holds::No);
    // Give the reference a larger steady-state error than every paper reading: the claim holds.
    let mut g = f.clone();
    let r = g
        .nominal
        .iter_mut()
        .find(|s| s.name == REFERENCE)
        .expect("reference");
    for k in ["steady_state_error.x", "steady_state_error.y"] {
        r.values.insert(k.into(), 1.0);
    }
    assert_eq!(verdict(&g, Claim::SteadyState).holds, Holds::Yes);
    // Less oscillation holds for some readings (eq. 19 as printed strays furthest at t = 10 s);
    // make eq19's excursion the smallest and the claim holds for every reading.
    let osc = verdict(&f, Claim::Oscillation);
    assert_eq!(osc.holds, Holds::Some);
    let mut g = f.clone();
    let e = g
        .nominal
        .iter_mut()
        .find(|s| s.name == "eq19")
        .expect("eq19");
    for k in ["off_axis_excursion.x", "off_axis_excursion.y"] {
        e.values.insert(k.into(), 1e-3);
    }
    assert_eq!(verdict(&g, Claim::Oscillation).holds, Holds::Yes);
    // Robustness: one diverged run more for the reference changes nothing when the
    // paper's readings still lose on every percentile; all of them better flips it.
    let rob = verdict(&f, Claim::Robustness);
    assert_eq!(rob.holds, Holds::No);
    let mut g = f.clone();
    let r = g
        .robust
        .iter_mut()
        .find(|s| s.name == REFERENCE)
        .expect("reference");
    for v in r.values.values_mut() {
        *v = 10.0;
    }
    assert_eq!(verdict(&g, Claim::Robustness).holds, Holds::Yes);
}
