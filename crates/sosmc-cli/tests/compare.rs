//! `sosmc compare`: runs side by side, the better value marked.

mod common;
use common::{json, sosmc};

#[test]
fn the_lower_rmse_is_marked() {
    let out = sosmc(&["compare", "--preset", "reference", "--preset", "s33"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let line = out
        .stdout
        .lines()
        .find(|l| l.starts_with("RMSE x"))
        .expect("an RMSE x row");
    // "RMSE x (m)  0.1253 *  0.1446": two numbers, the lower one followed by the mark.
    let cells: Vec<&str> = line["RMSE x (m)".len()..].split_whitespace().collect();
    let nums: Vec<(usize, f64)> = cells
        .iter()
        .enumerate()
        .filter_map(|(i, c)| c.parse().ok().map(|v| (i, v)))
        .collect();
    assert_eq!(nums.len(), 2, "{line}");
    let (lo, hi) = if nums[0].1 < nums[1].1 {
        (nums[0], nums[1])
    } else {
        (nums[1], nums[0])
    };
    assert_eq!(
        cells.get(lo.0 + 1),
        Some(&"*"),
        "lower value marked: {line}"
    );
    assert_ne!(
        cells.get(hi.0 + 1),
        Some(&"*"),
        "higher value unmarked: {line}"
    );
    // The header names both runs.
    assert!(
        out.stdout
            .lines()
            .any(|l| l.contains("reference") && l.contains("s33"))
    );
}

#[test]
fn json_lists_runs_and_the_better_one() {
    let out = sosmc(&[
        "compare",
        "--preset",
        "reference",
        "--poles",
        "-1,-1,-1",
        "--dt",
        "0.002",
        "--json",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let runs = v["runs"].as_array().expect("a runs array");
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["label"], "reference");
    assert_eq!(runs[1]["label"], "-1,-1,-1");
    for key in ["x", "y"] {
        let a = runs[0]["rmse"][key].as_f64().expect("rmse number");
        let b = runs[1]["rmse"][key].as_f64().expect("rmse number");
        let winner = if a < b { "reference" } else { "-1,-1,-1" };
        assert_eq!(
            v["best"][format!("rmse.{key}")][0],
            winner,
            "a = {a}, b = {b}"
        );
    }
}

#[test]
fn a_diverged_run_makes_compare_fail_but_still_prints() {
    let out = sosmc(&["compare", "--preset", "s33", "--poles=0.5,-2,-2"]);
    assert_eq!(out.code, Some(3), "{}", out.all());
    assert!(out.stdout.contains("DIVERGED"), "{}", out.stdout);
    assert!(out.stderr.contains("not Hurwitz"), "{}", out.stderr);
}

#[test]
fn one_design_is_not_a_comparison() {
    let out = sosmc(&["compare", "--preset", "s33"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(out.stderr.contains("at least two"), "{}", out.stderr);
}

#[test]
fn compare_a_pid_baseline_with_the_sosmc() {
    let out = sosmc(&[
        "compare",
        "--controller",
        "sosmc",
        "--controller",
        "pid",
        "--json",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let runs = v["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    let rmse = |i: usize| runs[i]["rmse"]["x"].as_f64().expect("a number");
    // The two laws fly differently: SOSMC (reference poles) 0.1253 m, PID 0.1089 m.
    assert!((rmse(0) - 0.1253).abs() < 1e-3, "{}", rmse(0));
    assert!((rmse(1) - 0.1089).abs() < 5e-3, "{}", rmse(1));
    let bad = sosmc(&["run", "--controller", "lqr"]);
    assert_ne!(bad.code, Some(0));
    assert!(
        bad.all().contains("unknown controller kind"),
        "{}",
        bad.all()
    );
}

/// The PID baseline has no sliding surface: its column reads "— (PID)" where
/// the SOSMC's shows its polynomial, and `run` names the controller it flew
/// (not a boundary layer it does not use) and warns about no design.
#[test]
fn the_pid_column_has_no_surface_polynomial() {
    let out = sosmc(&["compare", "--controller", "sosmc", "--controller", "pid"]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let row = out
        .stdout
        .lines()
        .find(|l| l.starts_with("x–θ polynomial"))
        .expect("a polynomial row");
    assert!(row.contains("λ³ + 6λ² + 12λ + 8"), "{row}");
    assert!(row.trim_end().ends_with("— (PID)"), "{row}");

    let run = sosmc(&["run", "--controller", "pid", "--poles", "1,-2,-3"]);
    assert_eq!(run.code, Some(0), "{}", run.all());
    assert!(
        run.stdout.contains("cascaded PID baseline"),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains("boundary layer"), "{}", run.stdout);
    assert!(!run.stdout.contains('λ'), "{}", run.stdout);
    assert!(!run.stderr.contains("not Hurwitz"), "{}", run.stderr);
    let sosmc_run = sosmc(&["run", "--poles", "1,-2,-3"]);
    assert!(
        sosmc_run.stderr.contains("not Hurwitz"),
        "{}",
        sosmc_run.all()
    );
}
