//! `sosmc sweep` through the binary: the example grid, its unstable
//! column, its shards, and bad axes, metrics and costs refused by name.

mod common;
use common::{json, scenario_file, scratch, sosmc};

fn short(name: &str) -> String {
    let mut v: serde_json::Value =
        serde_json::from_str(sosmc::PAPER_SCENARIO_JSON).expect("the shipped file is JSON");
    v["duration"] = 6.0.into();
    scenario_file(name, &v.to_string())
}

#[test]
fn the_example_grid_marks_its_non_hurwitz_column() {
    let sc = short("sweep-example");
    let o = sosmc(&[
        "sweep",
        "--scenario",
        &sc,
        "--x",
        "real=0.5:-3:8",
        "--y",
        "re=-2.2:-4.2:5",
        "--hold",
        "im=2.2",
        "--metric",
        "rmse.x",
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 40);
    for r in rows {
        let real = r["params"][2].as_f64().expect("real");
        let want = if real >= 0.0 { "unstable" } else { "ok" };
        assert_eq!(r["status"], want, "{r}");
    }
    assert_eq!(v["summary"][0]["unstable"], 10);
}

#[test]
fn the_terminal_grid_names_the_best_cell() {
    let sc = short("sweep-grid");
    let o = sosmc(&[
        "sweep",
        "--scenario",
        &sc,
        "--x",
        "real=-0.5:-2:3",
        "--y",
        "zeta=0.5:0.9:2",
        "--hold",
        "wn=3",
        "--metric",
        "cost",
        "--cost",
        "rmse.x + rmse.y + 0.001*chattering.u2",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    assert!(
        o.stdout
            .contains("cost = rmse.x + rmse.y + 0.001*chattering.u2"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("best: cost"), "{}", o.stdout);
    assert_eq!(
        o.stdout.lines().filter(|l| l.starts_with("0.")).count(),
        2,
        "{}",
        o.stdout
    );
}

#[test]
fn sweep_shards_merge_to_the_whole() {
    let sc = short("sweep-shards");
    let args = |extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "--scenario",
            &sc,
            "--x",
            "real=0.2:-1:3",
            "--y",
            "re=-2:-3:2",
            "--hold",
            "zeta=0.7",
        ];
        a.extend_from_slice(extra);
        sosmc(&a)
    };
    let whole = scratch("sweep-whole.csv");
    assert_eq!(args(&["--csv", &whole.to_string_lossy()]).code, Some(0));
    let p1 = scratch("sweep-p1.csv");
    let p2 = scratch("sweep-p2.csv");
    assert_eq!(
        args(&["--shard", "1/2", "--csv", &p1.to_string_lossy()]).code,
        Some(0)
    );
    assert_eq!(
        args(&["--shard", "2/2", "--csv", &p2.to_string_lossy()]).code,
        Some(0)
    );
    let m = scratch("sweep-merged.csv");
    let o = sosmc(&[
        "merge",
        "-o",
        &m.to_string_lossy(),
        &p2.to_string_lossy(),
        &p1.to_string_lossy(),
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    assert_eq!(
        std::fs::read(&m).expect("merged"),
        std::fs::read(&whole).expect("whole")
    );
}

#[test]
fn bad_sweeps_exit_2_naming_what_is_wrong() {
    for (args, needle) in [
        (vec!["--x", "re=-2:-2:5", "--y", "im=1:2:2"], "FROM = TO"),
        (vec!["--x", "re=-1:-2:0", "--y", "im=1:2:2"], "1..=200"),
        (vec!["--x", "re=-1:-2:201", "--y", "im=1:2:2"], "1..=200"),
        (
            vec!["--x", "foo=1:2:2", "--y", "im=1:2:2"],
            "unknown axis `foo`",
        ),
        (vec!["--x", "re=-1:-2:2", "--y", "re=1:2:2"], "both axes"),
        (
            vec!["--x", "re=-1:-2:2", "--y", "im=1:2:2", "--hold", "zeta=0.5"],
            "--hold",
        ),
        (
            vec!["--x", "re=-1:-2:2", "--y", "im=1:2:2", "--metric", "nope"],
            "unknown metric `nope`",
        ),
        (
            vec![
                "--x",
                "re=-1:-2:2",
                "--y",
                "im=1:2:2",
                "--metric",
                "cost",
                "--cost",
                "-1*rmse.x",
            ],
            "≥ 0",
        ),
        (
            vec![
                "--x",
                "re=-1:-2:2",
                "--y",
                "im=1:2:2",
                "--metric",
                "cost",
                "--cost",
                "rmse.x+foo",
            ],
            "`foo` is not a metric",
        ),
    ] {
        let mut a = vec!["sweep"];
        a.extend(args.iter().copied());
        let o = sosmc(&a);
        assert_eq!(o.code, Some(2), "{args:?}: {}", o.all());
        assert!(o.stderr.contains(needle), "{args:?}: {}", o.stderr);
    }
}

#[test]
fn one_shape_over_speed_needs_no_y_axis_and_the_families_do_not_mix() {
    let sc = short("sweep-omega0");
    let o = sosmc(&[
        "sweep",
        "--scenario",
        &sc,
        "--preset",
        "s33",
        "--x",
        "omega0=1.5:2.5:3",
        "--metric",
        "itae.x",
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 3);
    // ix, iy, real, re, im, zeta, wn, omega0, a2, a1.
    assert_eq!(rows[0]["params"].as_array().map(|p| p.len()), Some(10));
    let a2: Vec<f64> = rows
        .iter()
        .map(|r| r["params"][8].as_f64().unwrap_or(f64::NAN))
        .collect();
    assert!(
        a2.iter().all(|v| (v - a2[0]).abs() < 1e-9),
        "one shape: {a2:?}"
    );
    assert!((rows[2]["params"][7].as_f64().unwrap_or(0.0) - 2.5).abs() < 1e-9);
    let bad = sosmc(&[
        "sweep",
        "--scenario",
        &sc,
        "--x",
        "omega0=1:2:2",
        "--y",
        "zeta=0.5:0.7:2",
    ]);
    assert_eq!(bad.code, Some(2), "{}", bad.all());
    assert!(bad.stderr.contains("different families"), "{}", bad.stderr);
}

/// `--x delay=… --y control_rate=…`: one grid of the loop, each cell the run
/// `sosmc run --delay D --control-rate HZ` gives; a rate that is no whole
/// number of steps is refused by its axis.
#[test]
fn a_loop_grid_is_the_runs_with_those_flags() {
    let sc = short("sweep-loop");
    let o = sosmc(&[
        "sweep",
        "--scenario",
        &sc,
        "--motor-tau",
        "0.02",
        "--x",
        "delay=0:0.004:2",
        "--y",
        "control_rate=1000:250:2",
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 4);
    let keys = v["batch"]["metrics"].as_array().expect("metric keys");
    let col = keys.iter().position(|k| k == "rmse.x").expect("rmse.x");
    for r in rows {
        let p = r["params"].as_array().expect("params");
        let (rate, delay, tau) = (p[10].as_f64(), p[11].as_f64(), p[12].as_f64());
        assert_eq!(tau, Some(0.02));
        let (rate, delay) = (rate.expect("rate"), delay.expect("delay"));
        let one = sosmc(&[
            "run",
            "--scenario",
            &sc,
            "--motor-tau",
            "0.02",
            "--delay",
            &delay.to_string(),
            "--control-rate",
            &rate.to_string(),
            "--json",
        ]);
        assert_eq!(one.code, Some(0), "{}", one.all());
        assert_eq!(
            r["metrics"][col],
            json(&one)["metrics"]["rmse"]["x"],
            "rate {rate} delay {delay}"
        );
    }
    let o = sosmc(&[
        "sweep",
        "--scenario",
        &sc,
        "--x",
        "delay=0:0.004:2",
        "--y",
        "control_rate=1000:300:2",
    ]);
    assert_eq!(o.code, Some(2), "{}", o.all());
    assert!(
        o.all().contains("--y: control_rate = 300") && o.all().contains("whole number of steps"),
        "{}",
        o.all()
    );
}
