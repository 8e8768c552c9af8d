//! `sosmc batch`: patches onto one scenario, or a list of files; a refused
//! patch is an `invalid` row, not an error of the batch; its shards merge.

mod common;
use common::{json, scenario_file, scratch, sosmc};

fn short(name: &str, dt: f64) -> String {
    let mut v: serde_json::Value =
        serde_json::from_str(sosmc::PAPER_SCENARIO_JSON).expect("the shipped file is JSON");
    v["duration"] = 4.0.into();
    v["dt"] = dt.into();
    scenario_file(name, &v.to_string())
}

#[test]
fn patches_run_in_order_and_a_refused_one_is_a_row() {
    let base = short("batch-base", 0.001);
    let patches = scratch("batch-patches.json");
    std::fs::write(
        &patches,
        r#"[{"name": "pid", "patch": {"controller": {"kind": "pid"}}}, {"dt": 0.002}, {"dt": -1}]"#,
    )
    .expect("writable");
    let o = sosmc(&[
        "batch",
        "--scenario",
        &base,
        "--patches",
        &patches.to_string_lossy(),
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    let rows = v["rows"].as_array().expect("rows");
    let groups: Vec<&str> = rows.iter().filter_map(|r| r["group"].as_str()).collect();
    assert_eq!(groups, ["pid", "patch 2", "patch 3"]);
    let status: Vec<&str> = rows.iter().filter_map(|r| r["status"].as_str()).collect();
    assert_eq!(status, ["ok", "ok", "invalid"]);
    assert!(
        rows[2]["reason"].as_str().is_some_and(|r| r.contains("dt")),
        "{}",
        rows[2]
    );
}

#[test]
fn a_list_of_files_runs_each_and_its_shards_merge() {
    let files = [
        short("batch-f1", 0.001),
        short("batch-f2", 0.002),
        short("batch-f3", 0.0025),
    ];
    let whole = scratch("batch-whole.csv");
    let mut a = vec!["batch".to_string()];
    a.extend(files.iter().cloned());
    let run = |extra: &[String]| {
        let mut args = a.clone();
        args.extend(extra.iter().cloned());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        sosmc(&args)
    };
    let o = run(&["--csv".into(), whole.to_string_lossy().into_owned()]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let mut parts = Vec::new();
    for i in 1..=2 {
        let p = scratch(&format!("batch-part{i}.csv"));
        let o = run(&[
            "--shard".into(),
            format!("{i}/2"),
            "--csv".into(),
            p.to_string_lossy().into_owned(),
        ]);
        assert_eq!(o.code, Some(0), "{}", o.all());
        parts.push(p.to_string_lossy().into_owned());
    }
    let merged = scratch("batch-merged.csv");
    let m = merged.to_string_lossy().into_owned();
    let o = sosmc(&["merge", "-o", &m, &parts[0], &parts[1]]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let read = |p: &std::path::Path| std::fs::read_to_string(p).expect("written");
    assert_eq!(read(&merged), read(&whole));
    assert_eq!(read(&whole).lines().count(), 1 + 3);
}

#[test]
fn bad_batches_exit_2_naming_the_file() {
    let bad = scratch("batch-bad.json");
    std::fs::write(&bad, r#"{"dt": 1}"#).expect("writable");
    let b = bad.to_string_lossy().into_owned();
    for (args, needle) in [
        (vec!["batch"], "nothing to run"),
        (vec!["batch", "--patches", &b], "must be a JSON array"),
        (vec!["batch", "--patches", "/no/such.json"], "/no/such.json"),
        (
            vec!["batch", "/no/such-scenario.json"],
            "/no/such-scenario.json",
        ),
    ] {
        let o = sosmc(&args);
        assert_eq!(o.code, Some(2), "{args:?}: {}", o.all());
        assert!(o.stderr.contains(needle), "{args:?}: {}", o.stderr);
    }
}
