//! The verdicts follow from the report's own numbers: recomputed from the
//! study they are the report's, and changing one metric moves them.

use sosmc_report::findings::findings;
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

/// The equal-speed set, the margins and the pure-sign runs are what the
/// verdicts read: recomputed here from the core, and moved one at a time.
#[test]
fn the_fair_verdicts_rest_on_numbers_the_test_recomputes() {
    use sosmc::control::shape;
    use sosmc_report::fair::margin_values;
    use sosmc_report::study::{hover_pose, with_design};
    let s = small_study();
    let f = findings(&s);
    assert_eq!(f.omega0, 2.0);
    // s33 at the reference's speed, flown here: its RMSE is the set's.
    let re = shape::retime(&sosmc::Preset::S33.design(), 2.0).expect("re-timed");
    let sc = with_design(&sosmc::Scenario::default(), re);
    let flown = sosmc::run(&sc).expect("flies");
    let s33 = f
        .equal_speed
        .iter()
        .find(|x| x.name == "s33")
        .expect("s33 at ω0 = 2");
    assert_eq!(s33.values["rmse.x"], flown.metrics.rmse.x);
    // Its margins, computed here, are the scores the stability verdict reads.
    let m = sosmc::margins::margins(&sc, hover_pose(&sc)).map_err(|e| e.to_string());
    for (k, v) in margin_values(&m) {
        assert_eq!(s33.values[&k], v, "{k}");
    }
    assert!(s33.values["margin.delay.x"] > 0.05, "{:?}", s33.values);
    // The reference re-timed to its own speed is the reference, bit for bit.
    let own = f.nominal.iter().find(|x| x.name == REFERENCE).expect("ref");
    let eq = f
        .equal_speed
        .iter()
        .find(|x| x.name == REFERENCE)
        .expect("ref");
    assert_eq!(own.values["rmse.x"], eq.values["rmse.x"]);

    // Stability: higher margins are better. Give the reference margins larger
    // than every reading's and the claim does not hold, at either speed.
    let mut g = f.clone();
    for set in [&mut g.nominal, &mut g.equal_speed] {
        let r = set.iter_mut().find(|x| x.name == REFERENCE).expect("ref");
        for k in Claim::Stability.keys() {
            r.values.insert(k.to_string(), 1e3);
        }
    }
    let v = verdict(&g, Claim::Stability);
    assert_eq!(v.holds, Holds::No);
    assert_eq!(v.equal_speed.as_ref().map(|(h, _)| *h), Some(Holds::No));
    // … and smaller than every reading's: it holds.
    for set in [&mut g.nominal, &mut g.equal_speed] {
        let r = set.iter_mut().find(|x| x.name == REFERENCE).expect("ref");
        for k in Claim::Stability.keys() {
            r.values.insert(k.to_string(), 1e-6);
        }
    }
    let v = verdict(&g, Claim::Stability);
    assert_eq!(
        (v.holds, v.equal_speed.map(|(h, _)| h)),
        (Holds::Yes, Some(Holds::Yes))
    );

    // Equal speed moves on its own numbers: the reference's tracking at ω0 = 2
    // made worse than every reading's flips that verdict, not the own-speed one.
    let base = verdict(&f, Claim::Tracking);
    let mut g = f.clone();
    let r = g
        .equal_speed
        .iter_mut()
        .find(|x| x.name == REFERENCE)
        .expect("ref");
    r.values.insert("rmse.x".into(), 10.0);
    r.values.insert("rmse.y".into(), 10.0);
    let v = verdict(&g, Claim::Tracking);
    assert_eq!(v.holds, base.holds);
    assert_eq!(v.equal_speed.map(|(h, _)| h), Some(Holds::Yes));

    // Chattering: every design's saturation function beats its pure sign on
    // this plant; a pure-sign run of s33 that chatters less makes it "some".
    assert_eq!(verdict(&f, Claim::Chattering).holds, Holds::Yes);
    let mut g = f.clone();
    let p = g
        .pure_sign
        .iter_mut()
        .find(|x| x.name == "s33")
        .expect("s33");
    p.values.insert("chattering.u2".into(), 0.0);
    p.values.insert("chattering.u3".into(), 0.0);
    assert_eq!(verdict(&g, Claim::Chattering).holds, Holds::Some);
    assert!(verdict(&g, Claim::Chattering).equal_speed.is_none());
}

/// The stability boundary: at the spread the report says is inside every
/// plant of the set flies within the spec, and at the one it says is outside
/// one does not (recomputed here from the core's Monte Carlo draws).
#[test]
fn the_stability_boundary_is_inside_and_outside_where_the_report_says() {
    use sosmc_report::boundary::{DRAWS, SEED, TOLERANCE};
    let s = small_study();
    let b = s
        .robustness
        .boundary
        .iter()
        .find(|b| b.name == REFERENCE)
        .expect("the reference's boundary");
    let outside = b
        .outside
        .expect("the reference leaves the spec below ±90 %");
    assert!(b.inside < outside && b.inside > 10.0, "{b:?}");
    let mut base = sosmc::Scenario::default();
    base.noise = Default::default();
    let sc = sosmc_report::study::with_design(&base, sosmc::Preset::Reference.design());
    let fly = |spread: f64| -> bool {
        let mc = sosmc::montecarlo::MonteCarlo::new(
            DRAWS,
            spread,
            SEED,
            vec![sosmc::batch::Variant {
                name: "reference".into(),
                scenario: sc.clone(),
            }],
        );
        (0..mc.len()).all(|k| {
            let plant = mc.job(k).scenario.expect("a draw");
            match sosmc::run(&plant) {
                Ok(r) if !r.outcome.is_diverged() => {
                    r.metrics.rmse.x <= TOLERANCE * b.nominal[0]
                        && r.metrics.rmse.y <= TOLERANCE * b.nominal[1]
                }
                _ => false,
            }
        })
    };
    assert!(fly(b.inside), "inside at ±{} %", b.inside);
    assert!(!fly(outside), "outside at ±{outside} %");
    // The verdict reads it, higher being better.
    let f = findings(&s);
    let r = f.robust.iter().find(|x| x.name == REFERENCE).expect("ref");
    assert_eq!(r.values["boundary.spread"], b.inside);
}

/// "Where the claims stop holding": the ideal condition's verdicts are the
/// report's own, and a condition's runs are the core's runs of that loop.
#[test]
fn the_conditions_are_the_loops_they_name_and_the_ideal_one_is_the_nominal() {
    use sosmc_report::conditions_md::{CLAIMS, verdicts as condition_verdicts};
    let s = small_study();
    let vs = verdicts(&findings(&s));
    let judged = condition_verdicts(&s, &vs);
    let (name, ideal) = &judged[0];
    assert!(name.starts_with("ideal"), "{name}");
    for (claim, h) in CLAIMS.iter().zip(ideal) {
        let own = vs.iter().find(|v| v.claim == *claim).expect("a verdict");
        assert_eq!(own.holds, *h, "{claim:?}");
    }
    // 250 Hz: s33's RMSE x is the core's run with a 4 ms control period.
    let c = s
        .conditions
        .iter()
        .find(|c| c.name == "250 Hz")
        .expect("250 Hz");
    let mut sc =
        sosmc_report::study::with_design(&sosmc::Scenario::default(), sosmc::Preset::S33.design());
    sc.mixer.control_period = Some(0.004);
    let flown = sosmc::run(&sc).expect("flies");
    let row = c.runs.iter().find(|r| r.name == "s33").expect("s33");
    let rmse = row
        .rows
        .iter()
        .find(|m| m.key == "rmse.x")
        .and_then(|m| m.score())
        .expect("rmse.x");
    assert_eq!(rmse, flown.metrics.rmse.x);
    assert_ne!(rmse, s.preset("s33").expect("s33").result.metrics.rmse.x);
    let md = from_study(&s).markdown;
    assert!(md.contains("## Where the claims stop holding"));
    assert!(md.contains("| 250 Hz, delay 2 periods |"));
}

/// "Optimum": judged at an equal tilt budget on each shape's fastest flight
/// (recomputed here with the core's search), and at the reference's speed
/// against the best shape found; each moves with its own numbers.
#[test]
fn the_optimum_verdict_reads_both_questions() {
    let s = small_study();
    let f = findings(&s);
    let v = verdict(&f, Claim::Optimum);
    // The fastest s33 within the tilt bound, found again here.
    let runner = |spec: &sosmc::batch::Spec| sosmc::batch::run_serial(spec, 0..spec.len());
    let mut base = sosmc::Scenario::default();
    base.record_every = u32::MAX;
    let shape = sosmc::control::shape::ShapeName::Preset(sosmc::Preset::S33).coefficients();
    let again = sosmc::fastest::fastest(
        &base,
        &[("s33".into(), shape)],
        &sosmc::fastest::Bounds {
            max_tilt: sosmc_report::optimum::MAX_TILT,
            realisable: false,
            settled: false,
        },
        &sosmc::fastest::Range::default(),
        &runner,
    )
    .expect("searched");
    let s33 = f.fastest.iter().find(|x| x.name == "s33").expect("s33");
    assert_eq!(Some(s33.values["omega0"]), again[0].omega0);
    assert_eq!(Some(s33.values["rmse.x"]), again[0].rmse.map(|r| r[0]));
    // Worse tracking for the reference at its fastest: the claim holds.
    let mut g = f.clone();
    let r = g
        .fastest
        .iter_mut()
        .find(|x| x.name == REFERENCE)
        .expect("ref");
    r.values.insert("rmse.x".into(), 1.0);
    r.values.insert("rmse.y".into(), 1.0);
    assert_eq!(verdict(&g, Claim::Optimum).holds, Holds::Yes);
    assert_ne!(
        v.holds,
        Holds::Yes,
        "on this plant the binomial tracks best at its fastest"
    );
    // At the reference's speed the search's best costs no more than any shape;
    // a reading priced at the optimum's cost is the optimum.
    let best = f
        .at_speed
        .iter()
        .find(|x| x.name == "optimum")
        .expect("optimum")
        .values["cost"];
    assert!(f.at_speed.iter().all(|x| x.values["cost"] >= best));
    let mut g = f.clone();
    let e = g
        .at_speed
        .iter_mut()
        .find(|x| x.name == "eq19")
        .expect("eq19");
    e.values.insert("cost".into(), best);
    let (h, _) = verdict(&g, Claim::Optimum).equal_speed.expect("at speed");
    assert_eq!(h, Holds::Some);
}

/// The static offset under a constant force: each reading's score is the
/// core's hold of that design (flown here again), within 1 % of the derived
/// offset, and the steady-state verdict's reading moves with its numbers.
#[test]
fn the_static_offset_is_the_flown_hold_and_the_derived_one() {
    use sosmc::control::offset::{layer_slopes, static_offset};
    use sosmc_report::readings::{FORCE, offset_scenario};
    use sosmc_report::readings_md::OFFSET_KEYS;
    let s = small_study();
    let f = findings(&s);
    let v = verdict(&f, Claim::SteadyState);
    let also = v
        .also
        .iter()
        .find(|a| a.label.starts_with("static offset"))
        .expect("the offset's reading");
    assert!(
        also.what.contains("0.1 N force along world x"),
        "{}",
        also.what
    );
    let (_, reading) = f
        .readings
        .iter()
        .find(|(c, r)| *c == Claim::SteadyState && r.label == also.label)
        .expect("reading");
    let base = sosmc::Scenario::default();
    for (set, retime) in [(&reading.own, false), (&reading.equal, true)] {
        for p in [
            sosmc::Preset::Reference,
            sosmc::Preset::S33,
            sosmc::Preset::Eq19,
        ] {
            let d = if retime {
                sosmc::control::shape::retime(&p.design(), 2.0).expect("re-timed")
            } else {
                p.design()
            };
            let sc = offset_scenario(&base, d);
            let r = sosmc::run(&sc).expect("flies");
            let got = set.iter().find(|x| x.name == p.name()).expect("a design");
            assert_eq!(got.values[OFFSET_KEYS[0]], r.metrics.steady_state_error.x);
            assert_eq!(got.values[OFFSET_KEYS[1]], r.metrics.steady_state_error.y);
            let want = static_offset(
                &d.cubic(),
                FORCE,
                sc.plant.m,
                0.5,
                layer_slopes(&sc.controller.gains),
            );
            for (k, w) in OFFSET_KEYS.iter().zip(want) {
                let g = got.values[*k];
                assert!(
                    (g - w.abs()).abs() < 0.01 * w.abs(),
                    "{p:?} {k}: {g} against {w}"
                );
            }
        }
    }
    // The derived offsets give the same verdict as the flown ones (the
    // formula, not the flight's details, decides it): p2/p0 and p1/(k·p0).
    let derived = |retime: bool| -> Vec<sosmc_report::verdict::Scores> {
        sosmc::Preset::ALL
            .iter()
            .map(|p| {
                let d = if retime {
                    sosmc::control::shape::retime(&p.design(), 2.0).expect("re-timed")
                } else {
                    p.design()
                };
                let sc = offset_scenario(&base, d);
                let w = static_offset(
                    &d.cubic(),
                    FORCE,
                    sc.plant.m,
                    0.5,
                    layer_slopes(&sc.controller.gains),
                );
                sosmc_report::verdict::Scores {
                    name: p.name().into(),
                    values: OFFSET_KEYS
                        .iter()
                        .zip(w)
                        .map(|(k, v)| (k.to_string(), v.abs()))
                        .collect(),
                }
            })
            .collect()
    };
    let outcomes = |d: &[sosmc_report::verdict::DesignResult]| -> Vec<_> {
        d.iter().map(|x| (x.name.clone(), x.outcome)).collect()
    };
    let eq = also.equal_speed.as_ref().expect("at equal speed");
    assert_eq!(
        outcomes(&also.designs),
        outcomes(&sosmc_report::verdict::compare(
            &derived(false),
            &OFFSET_KEYS
        ))
    );
    assert_eq!(
        outcomes(&eq.1),
        outcomes(&sosmc_report::verdict::compare(
            &derived(true),
            &OFFSET_KEYS
        ))
    );
    // At its own speed the reference (p2/p0 = 6/8) rests closest.
    assert_eq!(also.holds, Holds::No);
    // The reading moves with its numbers: the reference resting far out makes it hold.
    let mut g = f.clone();
    for (c, r) in &mut g.readings {
        if *c == Claim::SteadyState {
            let x = r.own.iter_mut().find(|x| x.name == REFERENCE).expect("ref");
            for k in OFFSET_KEYS {
                x.values.insert(k.into(), 1.0);
            }
        }
    }
    let moved = verdict(&g, Claim::SteadyState);
    assert_eq!(moved.also[0].holds, Holds::Yes);
    assert_eq!(
        moved.holds, v.holds,
        "the headline verdict reads its own numbers"
    );
    let md = from_study(&s).markdown;
    assert!(md.contains("## Static offset under a constant force"));
    assert!(md.contains("- **Condition** of the verdict above: the paper's scenario"));
}

/// The step response's further readings: the linear loop's overshoot and
/// settling are those of T(s) simulated here on its own (controllable
/// canonical form, midpoint rule), the flight without drag is the core's run
/// of that plant, and each reading moves with its numbers.
#[test]
fn the_linear_loops_step_and_the_flight_without_drag_are_recomputed() {
    use sosmc_report::readings::no_drag_scenario;
    use sosmc_report::readings_md::LINEAR_KEYS;
    let s = small_study();
    let f = findings(&s);
    let v = verdict(&f, Claim::StepResponse);
    let reading = |label: &str| {
        f.readings
            .iter()
            .find(|(c, r)| *c == Claim::StepResponse && r.label == label)
            .map(|(_, r)| r.clone())
            .expect("a reading")
    };
    let lin = reading("the linear loop's step");
    // T(s) = (p1 s + p0)/den by the midpoint rule at h = 1e-4: overshoot and 5 % exit.
    let simulate = |c: sosmc::Cubic| -> (f64, f64) {
        let h = 1e-4;
        let mut z = [0.0f64; 3];
        let d = |z: &[f64; 3]| [z[1], z[2], 1.0 - c.p2 * z[2] - c.p1 * z[1] - c.p0 * z[0]];
        let (mut peak, mut settle, mut t) = (0.0f64, 0.0, 0.0);
        while t < 40.0 {
            let k1 = d(&z);
            let mid: [f64; 3] = std::array::from_fn(|i| z[i] + 0.5 * h * k1[i]);
            let k2 = d(&mid);
            for i in 0..3 {
                z[i] += h * k2[i];
            }
            t += h;
            let y = c.p0 * z[0] + c.p1 * z[1];
            peak = peak.max(100.0 * (y - 1.0));
            if (1.0 - y).abs() > 0.05 {
                settle = t;
            }
        }
        (peak, settle)
    };
    for (set, retime) in [(&lin.own, false), (&lin.equal, true)] {
        for p in sosmc::Preset::ALL {
            let d = if retime {
                sosmc::control::shape::retime(&p.design(), 2.0).expect("re-timed")
            } else {
                p.design()
            };
            let (peak, settle) = simulate(d.cubic());
            let got = set.iter().find(|x| x.name == p.name()).expect("design");
            assert!(
                (got.values[LINEAR_KEYS[0]] - peak).abs() < 1e-2,
                "{p:?}: {:?} against {peak}",
                got.values
            );
            assert!(
                (got.values[LINEAR_KEYS[1]] - settle).abs() < 1e-3,
                "{p:?}: {:?} against {settle}",
                got.values
            );
        }
    }
    // The flight without drag: s33 re-timed, flown here.
    let nd = reading("the flight without drag");
    let re = sosmc::control::shape::retime(&sosmc::Preset::S33.design(), 2.0).expect("re-timed");
    let r = sosmc::run(&no_drag_scenario(&sosmc::Scenario::default(), re)).expect("flies");
    let s33 = nd.equal.iter().find(|x| x.name == "s33").expect("s33");
    assert_eq!(s33.values["overshoot_pct.x"], r.metrics.overshoot_pct.x);
    assert_ne!(
        s33.values["settling_5pct.x"],
        f.equal_speed
            .iter()
            .find(|x| x.name == "s33")
            .expect("s33")
            .values["settling_5pct.x"],
        "drag changes the flight"
    );
    // The verdict states both, and the linear one moves with its numbers:
    // at ω0 = 2 s33's T(s) overshoots less and settles sooner than (λ + 2)³'s.
    let also = v
        .also
        .iter()
        .find(|a| a.label == lin.label)
        .expect("judged");
    let eq = also.equal_speed.as_ref().expect("equal");
    assert_eq!(
        eq.1.iter().find(|d| d.name == "s33").map(|d| d.outcome),
        Some(sosmc_report::verdict::Outcome::Beats)
    );
    let mut g = f.clone();
    for (c, r) in &mut g.readings {
        if *c == Claim::StepResponse && r.label == lin.label {
            let x = r.own.iter_mut().find(|x| x.name == REFERENCE).expect("ref");
            x.values.insert(LINEAR_KEYS[1].into(), 100.0);
        }
    }
    let moved = verdict(&g, Claim::StepResponse);
    assert_eq!(
        moved
            .also
            .iter()
            .find(|a| a.label == lin.label)
            .map(|a| a.holds),
        Some(Holds::Yes)
    );
    assert_ne!(also.holds, Holds::Yes);
    assert!(v.also.iter().any(|a| a.label == nd.label));
}

/// §4's condition: its runs are the core's runs of the paper's scenario with
/// drag, the constant force and the noise; every claim read from the flight,
/// and chattering, states its verdict there, and that verdict moves with
/// the condition's numbers alone.
#[test]
fn every_flight_claim_is_judged_in_section_4s_condition_too() {
    use sosmc_report::readings::{FORCE, section4_scenario};
    use sosmc_report::readings_md::SECTION4_LABEL;
    let s = small_study();
    let f = findings(&s);
    // s33 at ω0 = 2 in §4's condition, flown here from its parts.
    let re = sosmc::control::shape::retime(&sosmc::Preset::S33.design(), 2.0).expect("re-timed");
    let sc = section4_scenario(&sosmc::Scenario::default(), re);
    assert_eq!(sc.disturbance.wind_force, [FORCE[0], FORCE[1], 0.0]);
    assert!(sc.noise.sigma_position > 0.0 && sc.plant.drag == [1.0; 6]);
    let r = sosmc::run(&sc).expect("flies");
    for claim in [
        Claim::StepResponse,
        Claim::SteadyState,
        Claim::Oscillation,
        Claim::Tracking,
        Claim::Chattering,
    ] {
        let v = verdict(&f, claim);
        let a = v
            .also
            .iter()
            .find(|a| a.label == SECTION4_LABEL)
            .unwrap_or_else(|| panic!("{claim:?} in §4"));
        assert!(
            a.what.contains("0.1 N force") && a.what.contains("noise"),
            "{}",
            a.what
        );
        let (_, reading) = f
            .readings
            .iter()
            .find(|(c, x)| *c == claim && x.label == SECTION4_LABEL)
            .expect("reading");
        if claim != Claim::Chattering {
            let s33 = reading.equal.iter().find(|x| x.name == "s33").expect("s33");
            assert_eq!(s33.values["rmse.x"], r.metrics.rmse.x);
            // The judged keys are the claim's own verdict's.
            let used: Vec<&str> = v.designs[0].keys.iter().map(|k| k.key.as_str()).collect();
            let here: Vec<&str> = a.designs[0].keys.iter().map(|k| k.key.as_str()).collect();
            assert_eq!(used, here, "{claim:?}");
        }
    }
    // Tracking: the reference's §4 RMSE made the worst flips that reading alone.
    let base = verdict(&f, Claim::Tracking);
    let mut g = f.clone();
    for (c, x) in &mut g.readings {
        if *c == Claim::Tracking && x.label == SECTION4_LABEL {
            let r = x.own.iter_mut().find(|x| x.name == REFERENCE).expect("ref");
            r.values.insert("rmse.x".into(), 10.0);
            r.values.insert("rmse.y".into(), 10.0);
        }
    }
    let v = verdict(&g, Claim::Tracking);
    let a = v
        .also
        .iter()
        .find(|a| a.label == SECTION4_LABEL)
        .expect("§4");
    assert_eq!(a.holds, Holds::Yes);
    assert_eq!(v.holds, base.holds);
    let b = base
        .also
        .iter()
        .find(|a| a.label == SECTION4_LABEL)
        .expect("§4");
    assert_eq!(b.holds, Holds::No, "the reference tracks best in §4 too");
    // Chattering in §4: each design against its own pure-sign run there.
    let c = verdict(&f, Claim::Chattering);
    let a = c
        .also
        .iter()
        .find(|a| a.label == SECTION4_LABEL)
        .expect("§4");
    assert!(a.designs.iter().all(|d| d.against.contains("pure-sign")));
    assert_eq!(a.designs.len(), 5, "the reference too");
    let md = from_study(&s).markdown;
    assert!(md.contains("## §4's condition"));
}
