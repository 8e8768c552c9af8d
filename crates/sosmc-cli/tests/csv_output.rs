//! `sosmc run --csv`: the header, one row every `--every` steps plus the last
//! state, and values that match the scenario.

mod common;
use common::{scenario_file, scratch, sosmc};

const HEADER: &str = "t,phi,dphi,theta,dtheta,psi,dpsi,x,dx,y,dy,z,dz,u1,u2,u3,u4,s1,s2,s3,s4,x_ref,y_ref,z_ref,psi_ref";

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("the CSV was written");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header line")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or_else(|_| panic!("`{v}` is a number")))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Rows for `n` steps kept every `every`: k = 0, every, 2·every, … ≤ n, plus k = n.
fn expected_rows(n: u64, every: u64) -> usize {
    (n / every + 1 + u64::from(!n.is_multiple_of(every))) as usize
}

#[test]
fn header_and_row_count_follow_every() {
    // 1.2 s at 1 ms = 1200 steps; 1200 % 7 != 0, so the last state adds a row.
    let sc = scenario_file("csv-short", r#"{"duration": 1.2, "record_every": 4}"#);
    let path = scratch("every7.csv");
    let out = sosmc(&[
        "run",
        "--scenario",
        &sc,
        "--every",
        "7",
        "--csv",
        path.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let (header, rows) = read_csv(&path);
    assert_eq!(
        header[..25].join(","),
        HEADER,
        "the fixed columns come first, in order"
    );
    // --every overrides the file's record_every = 4.
    assert_eq!(rows.len(), expected_rows(1200, 7));
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // t steps by every·dt, and the last row is the end of the run.
    assert!(
        (rows[1][0] - 0.007).abs() < 1e-12,
        "t of row 1: {}",
        rows[1][0]
    );
    assert!((rows[rows.len() - 1][0] - 1.2).abs() < 1e-9);
    // The reference columns hold the paper's first waypoint (0.6, 0.6, 0.5, 0.5).
    let r = &rows[10];
    assert_eq!(&r[21..25], &[0.6, 0.6, 0.5, 0.5]);
    // The quadrotor starts at rest at the origin.
    assert!(rows[0][1..13].iter().all(|v| *v == 0.0));
}

#[test]
fn file_record_every_applies_without_the_flag() {
    let sc = scenario_file("csv-file-every", r#"{"duration": 0.5, "record_every": 25}"#);
    let path = scratch("file-every.csv");
    let out = sosmc(&[
        "run",
        "--scenario",
        &sc,
        "--csv",
        path.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let (_, rows) = read_csv(&path);
    assert_eq!(rows.len(), expected_rows(500, 25));
}

#[test]
fn default_every_is_ten() {
    let sc = scenario_file("csv-default", r#"{"duration": 0.3}"#);
    let path = scratch("default.csv");
    let out = sosmc(&[
        "run",
        "--scenario",
        &sc,
        "--csv",
        path.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let (_, rows) = read_csv(&path);
    assert_eq!(rows.len(), expected_rows(300, 10));
}

#[test]
fn unwritable_csv_path_is_bad_input() {
    let out = sosmc(&["run", "--csv", "/nonexistent-dir/x.csv", "--dt", "0.01"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(out.stderr.contains("cannot write CSV"), "{}", out.stderr);
}
