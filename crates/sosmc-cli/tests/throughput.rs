//! `sosmc bench --throughput`: the figure is the arithmetic of what was run
//! and how long it took (no timing threshold: the machine's speed is not tested).

mod common;
use common::{json, sosmc};
use std::time::Instant;

#[test]
fn quad_steps_per_second_are_the_batches_steps_over_their_wall_time() {
    let t0 = Instant::now();
    let out = sosmc(&[
        "bench",
        "--throughput",
        "--runs",
        "4",
        "--threads",
        "2",
        "--lanes",
        "4",
        "--json",
    ]);
    let process_s = t0.elapsed().as_secs_f64();
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let ms = v["measures"].as_array().expect("measures");
    let got: Vec<(&str, u64, u64)> = ms
        .iter()
        .map(|m| {
            (
                m["workload"].as_str().expect("workload"),
                m["threads"].as_u64().expect("threads"),
                m["lanes"].as_u64().expect("lanes"),
            )
        })
        .collect();
    let mut want = Vec::new();
    for w in ["paper", "montecarlo", "sweep"] {
        for t in [1, 2] {
            for l in [1, 4] {
                want.push((w, t, l));
            }
        }
    }
    assert_eq!(got, want);
    let mut timed = 0.0;
    for m in ms {
        let steps = m["quad_steps"].as_u64().expect("quad_steps") as f64;
        let wall = m["wall_s"].as_f64().expect("wall_s");
        let per_s = m["quad_steps_per_s"].as_f64().expect("per s");
        let per_core = m["quad_steps_per_s_per_core"].as_f64().expect("per core");
        let threads = m["threads"].as_f64().expect("threads");
        assert!(wall > 0.0, "{m}");
        assert!((per_s - steps / wall).abs() <= 1e-12 * per_s, "{m}");
        assert!(
            (per_core - per_s / threads).abs() <= 1e-12 * per_core,
            "{m}"
        );
        // The sweep's grid is 2 × 2 cells for 4 runs.
        assert_eq!(m["runs"], 4, "{m}");
        timed += wall;
    }
    // Every batch's time lies inside the process's.
    assert!(
        timed < process_s,
        "{timed} s timed in a process of {process_s} s"
    );
    // The paper's four copies fly every one of their 50,000 steps.
    let of = |w: &'static str| ms.iter().filter(move |m| m["workload"] == w);
    for m in of("paper") {
        assert_eq!(m["quad_steps"], 200_000, "{m}");
    }

    // The mix's steps are those the same study's rows report: 50,000 for a
    // run that flew, its divergence step otherwise.
    let mc = sosmc(&[
        "montecarlo",
        "--runs",
        "2",
        "--spread",
        "20",
        "--seed",
        "1",
        "--preset",
        "reference",
        "--preset",
        "s33",
        "--json",
    ]);
    assert_eq!(mc.code, Some(0), "{}", mc.all());
    let rows = json(&mc)["rows"].as_array().expect("rows").clone();
    assert_eq!(rows.len(), 4);
    let want: u64 = rows
        .iter()
        .map(|r| match r["stopped_at"].as_f64() {
            Some(t) => (t / 1e-3).round() as u64,
            None => 50_000,
        })
        .sum();
    for m in of("montecarlo") {
        assert_eq!(m["quad_steps"].as_u64(), Some(want), "{m}");
    }
    // Scalar and lockstep batches integrate the same steps.
    let sweep: Vec<_> = of("sweep").map(|m| m["quad_steps"].clone()).collect();
    assert!(sweep.windows(2).all(|w| w[0] == w[1]), "{sweep:?}");
}

#[test]
fn one_lane_times_the_scalar_batches_only_and_bad_lanes_are_refused() {
    let out = sosmc(&[
        "bench",
        "--throughput",
        "--runs",
        "1",
        "--threads",
        "1",
        "--lanes",
        "1",
        "--dt",
        "0.01",
        "--json",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.all());
    let v = json(&out);
    let ms = v["measures"].as_array().expect("measures");
    assert_eq!(ms.len(), 3, "{v}");
    assert!(ms.iter().all(|m| m["lanes"] == 1), "{v}");
    for bad in ["0", "5", "x"] {
        let out = sosmc(&["bench", "--throughput", "--lanes", bad]);
        assert_eq!(out.code, Some(2), "--lanes {bad}: {}", out.all());
        assert!(out.stderr.contains("--lanes"), "{}", out.stderr);
    }
}

#[test]
fn threads_needs_throughput() {
    let out = sosmc(&["bench", "--threads", "2"]);
    assert_eq!(out.code, Some(2), "{}", out.all());
    assert!(out.stderr.contains("--throughput"), "{}", out.stderr);
}
