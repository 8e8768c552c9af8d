//! `sosmc optimize` through the binary: the JSON the issue asks for, a result
//! no worse than the presets, the same answer twice, bad input refused.

mod common;
use common::{json, scenario_file, sosmc};

fn short(name: &str) -> String {
    let mut v: serde_json::Value =
        serde_json::from_str(sosmc::PAPER_SCENARIO_JSON).expect("the shipped file is JSON");
    v["duration"] = 8.0.into();
    scenario_file(name, &v.to_string())
}

#[test]
fn json_holds_the_best_design_its_metrics_and_each_preset() {
    let sc = short("opt-json");
    let args = [
        "optimize",
        "--scenario",
        &sc,
        "--max-evals",
        "25",
        "--weights",
        "chattering=0.002",
        "--json",
    ];
    let o = sosmc(&args);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    let best = &v["best"];
    let d = &best["design"]["real_and_pair"];
    for k in ["real", "re", "im"] {
        assert!(d[k].as_f64().is_some(), "{best}");
    }
    assert!(
        d["real"].as_f64().is_some_and(|x| x < 0.0) && d["re"].as_f64().is_some_and(|x| x < 0.0)
    );
    let cost = best["cost"].as_f64().expect("cost");
    assert!(
        best["metrics"]["rmse"]["x"].as_f64().is_some(),
        "metrics as run --json"
    );
    let presets = v["presets"].as_object().expect("presets");
    assert_eq!(presets.len(), 5);
    for (name, p) in presets {
        let c = p["cost"].as_f64().unwrap_or(f64::INFINITY);
        assert!(cost <= c, "{name}: {c} < best {cost}");
    }
    assert!(
        v["evals"].as_u64().is_some_and(|n| (9..=25).contains(&n)),
        "{}",
        v["evals"]
    );
    assert!(v["seconds"].as_f64().is_some());
    // --weights sets the default cost's chattering weight; its tilt stays.
    assert_eq!(
        v["cost"],
        "rmse.x + rmse.y + 0.002*chattering.u2 + 0.002*chattering.u3 \
         + peak_tilt.phi + peak_tilt.theta"
    );
    // The region, and the best design inside it.
    let region = &v["region"];
    let (zmin, amin) = (
        region["min_zeta"].as_f64().expect("min_zeta"),
        region["min_decay"].as_f64().expect("min_decay"),
    );
    assert_eq!((zmin, amin), (0.7, 0.4));
    let (real, re, im) = (
        d["real"].as_f64().unwrap_or(0.0),
        d["re"].as_f64().unwrap_or(0.0),
        d["im"].as_f64().unwrap_or(0.0),
    );
    assert!(real <= -amin && re <= -amin, "{d}");
    assert!(-re / re.hypot(im) >= zmin - 1e-12, "{d}");
    assert!(best["limits"].is_array(), "{best}");
    // The same inputs, the same optimum.
    let again = json(&sosmc(&args));
    assert_eq!(again["best"]["design"], v["best"]["design"]);
}

#[test]
fn bad_optimisations_exit_2_naming_the_flag() {
    for (args, needle) in [
        (vec!["--cost", "rmse.x + -1*rmse.y"], "--cost"),
        (vec!["--cost", "rmse.q"], "`rmse.q` is not a metric"),
        (vec!["--weights", "chattering=-1"], "--weights"),
        (vec!["--weights", "foo=1"], "`foo`"),
        (vec!["--max-evals", "3"], "--max-evals"),
        (vec!["--robust", "0"], "--robust"),
        (vec!["--spread", "95", "--robust", "3"], "--spread"),
        (vec!["--form", "triangle"], "--form"),
        (vec!["--start", "nope"], "--start"),
        (vec!["--min-zeta", "1"], "--min-zeta"),
        (vec!["--min-zeta", "-0.2"], "--min-zeta"),
        (vec!["--min-decay", "10"], "leaves no poles"),
        (
            vec!["--weights", "rmse.x=0,rmse.y=0,chattering=0,tilt=0"],
            "every term's weight is 0",
        ),
    ] {
        let mut a = vec!["optimize"];
        a.extend(args.iter().copied());
        let o = sosmc(&a);
        assert_eq!(o.code, Some(2), "{args:?}: {}", o.all());
        assert!(o.stderr.contains(needle), "{args:?}: {}", o.stderr);
    }
}

#[test]
fn a_constraint_no_shape_at_the_speed_meets_is_a_flagged_result_not_a_refusal() {
    let sc = short("opt-infeasible");
    let base = [
        "optimize",
        "--scenario",
        &sc,
        "--omega0",
        "2",
        "--max-evals",
        "20",
    ];
    let mut args = base.to_vec();
    args.extend(["--max-tilt", "1e-6", "--json"]);
    let o = sosmc(&args);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    assert_eq!(v["infeasible"], true, "{v}");
    assert_eq!(v["constraints"]["max_tilt"].as_f64(), Some(1e-6));
    let b = &v["best"]["breaches"][0];
    assert_eq!(b["constraint"], "max_tilt", "{v}");
    assert!(b["by"].as_f64().is_some_and(|x| x > 0.0), "{v}");
    // The text says so.
    let mut args = base.to_vec();
    args.extend(["--max-tilt", "1e-6"]);
    let o = sosmc(&args);
    assert_eq!(o.code, Some(0), "{}", o.all());
    assert!(o.stdout.contains("INFEASIBLE"), "{}", o.stdout);
    // A loose bound: the unconstrained answer, feasible.
    let mut args = base.to_vec();
    args.push("--json");
    let free = json(&sosmc(&args));
    args.extend(["--max-tilt", "10"]);
    let loose = json(&sosmc(&args));
    assert_eq!(loose["infeasible"], false);
    assert_eq!(free["best"], loose["best"]);
    assert_eq!(free["infeasible"], false);
    // A bound no flight can meet by its value is refused, exit 2, by name.
    for bad in ["0", "-0.1", "nan"] {
        let mut args = base.to_vec();
        args.extend(["--max-tilt", bad]);
        let o = sosmc(&args);
        assert_eq!(o.code, Some(2), "{}", o.all());
        assert!(o.stderr.contains("--max-tilt"), "{}", o.stderr);
    }
}
