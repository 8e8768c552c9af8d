//! `sosmc montecarlo` and `sosmc merge` through the built binary: shards
//! merge to the whole byte for byte, thread counts agree, bad input exits 2
//! with the flag or file named and nothing written, Ctrl-C keeps what finished.

mod common;
use common::{json, scenario_file, scratch, sosmc};

/// The paper's scenario cut to 6 s, written once per test name.
fn short(name: &str) -> String {
    let mut v: serde_json::Value =
        serde_json::from_str(sosmc::PAPER_SCENARIO_JSON).expect("the shipped file is JSON");
    v["duration"] = 6.0.into();
    scenario_file(name, &v.to_string())
}

fn read(p: &std::path::Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn mc(sc: &str, extra: &[&str]) -> common::Out {
    let mut a = vec![
        "montecarlo",
        "--scenario",
        sc,
        "--runs",
        "5",
        "--spread",
        "25",
        "--seed",
        "9",
        "--preset",
        "s33",
        "--preset",
        "reference",
    ];
    a.extend_from_slice(extra);
    sosmc(&a)
}

#[test]
fn shards_merge_to_the_whole_byte_for_byte() {
    let sc = short("mc-shards");
    let whole_csv = scratch("mc-whole.csv");
    let whole_json = scratch("mc-whole.json");
    let o = mc(
        &sc,
        &[
            "--csv",
            &whole_csv.to_string_lossy(),
            "--json",
            &whole_json.to_string_lossy(),
        ],
    );
    assert_eq!(o.code, Some(0), "{}", o.all());
    assert_eq!(read(&whole_csv).lines().count(), 1 + 10);
    let mut csv_parts = Vec::new();
    let mut json_parts = Vec::new();
    for i in 1..=3 {
        let c = scratch(&format!("mc-part{i}.csv"));
        let j = scratch(&format!("mc-part{i}.json"));
        let shard = format!("{i}/3");
        let o = mc(
            &sc,
            &[
                "--shard",
                &shard,
                "--csv",
                &c.to_string_lossy(),
                "--json",
                &j.to_string_lossy(),
            ],
        );
        assert_eq!(o.code, Some(0), "{}", o.all());
        csv_parts.push(c.to_string_lossy().into_owned());
        json_parts.push(j.to_string_lossy().into_owned());
    }
    for (parts, whole, ext) in [
        (&csv_parts, &whole_csv, "csv"),
        (&json_parts, &whole_json, "json"),
    ] {
        let out = scratch(&format!("mc-merged.{ext}"));
        let mut a = vec![
            "merge".to_string(),
            "-o".into(),
            out.to_string_lossy().into_owned(),
        ];
        // In any order.
        a.extend(parts.iter().rev().cloned());
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = sosmc(&a);
        assert_eq!(o.code, Some(0), "{}", o.all());
        assert_eq!(read(&out), read(whole), "{ext}");
        if ext == "csv" {
            // The merged table's sidecar is the whole batch's.
            let side = |p: &std::path::Path| read(&p.with_extension("csv.json"));
            assert_eq!(side(&out), side(whole));
        }
    }
}

#[test]
fn one_and_two_threads_write_the_same_file() {
    let sc = short("mc-threads");
    let one = scratch("mc-t1.csv");
    let two = scratch("mc-t2.csv");
    assert_eq!(
        mc(&sc, &["--threads", "1", "--csv", &one.to_string_lossy()]).code,
        Some(0)
    );
    assert_eq!(
        mc(&sc, &["--threads", "2", "--csv", &two.to_string_lossy()]).code,
        Some(0)
    );
    assert_eq!(read(&one), read(&two));
    let other = scratch("mc-seed.csv");
    let o = sosmc(&[
        "montecarlo",
        "--scenario",
        &sc,
        "--runs",
        "5",
        "--spread",
        "25",
        "--seed",
        "10",
        "--preset",
        "s33",
        "--preset",
        "reference",
        "--csv",
        &other.to_string_lossy(),
    ]);
    assert_eq!(o.code, Some(0));
    assert_ne!(read(&other), read(&one), "another seed draws other plants");
}

#[test]
fn json_on_stdout_holds_rows_and_distributions() {
    let sc = short("mc-json");
    let o = mc(&sc, &["--json"]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let v = json(&o);
    assert_eq!(v["batch"]["kind"], "montecarlo");
    assert_eq!(v["batch"]["runs"], 10);
    assert_eq!(v["rows"].as_array().map(Vec::len), Some(10));
    let s = v["summary"].as_array().expect("summary");
    assert_eq!(s.len(), 2);
    assert_eq!(s[0]["group"], "s33");
    assert_eq!(s[1]["group"], "reference");
    let rmse = s[0]["metrics"]
        .as_array()
        .and_then(|m| m.iter().find(|x| x["key"] == "rmse.x"))
        .expect("rmse.x");
    assert_eq!(rmse["n"], 5);
    for k in ["mean", "p5", "p50", "p95", "worst"] {
        assert!(
            rmse[k].as_f64().is_some_and(|x| x > 0.0 && x < 1.0),
            "{k}: {rmse}"
        );
    }
    // Both variants meet the same plants, draw by draw.
    let rows = v["rows"].as_array().expect("rows");
    for d in 0..5 {
        assert_eq!(rows[2 * d]["params"], rows[2 * d + 1]["params"]);
    }
}

#[test]
fn a_diverging_variant_is_counted_not_fatal() {
    let mut v: serde_json::Value = serde_json::from_str(sosmc::PAPER_SCENARIO_JSON).expect("JSON");
    v["duration"] = 6.0.into();
    v["limits"] = serde_json::json!({"max_translation": 0.1});
    let sc = scenario_file("mc-unstable", &v.to_string());
    let o = sosmc(&[
        "montecarlo",
        "--scenario",
        &sc,
        "--runs",
        "3",
        "--spread",
        "5",
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let j = json(&o);
    assert_eq!(j["summary"][0]["diverged"], 3);
    assert_eq!(j["rows"][0]["status"], "diverged");
}

#[test]
fn bad_input_exits_2_naming_the_flag_and_writes_nothing() {
    let sc = short("mc-bad");
    let out = scratch("mc-bad-never-written.csv");
    let _ = std::fs::remove_file(&out);
    let out_s = out.to_string_lossy().into_owned();
    for (args, needle) in [
        (vec!["--runs", "0"], "--runs"),
        (vec!["--spread", "-1"], "--spread"),
        (vec!["--spread", "90.5"], "--spread"),
        (vec!["--shard", "3/2"], "--shard"),
        (vec!["--shard", "0/2"], "--shard"),
        (vec!["--preset", "nope"], "--preset"),
    ] {
        let mut a = vec!["montecarlo", "--scenario", &sc, "--csv", &out_s];
        a.extend(args.iter().copied());
        let o = sosmc(&a);
        assert_eq!(o.code, Some(2), "{args:?}: {}", o.all());
        assert!(o.stderr.contains(needle), "{args:?}: {}", o.stderr);
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let o = sosmc(&["montecarlo", "--csv", "/no/such/folder/x.csv"]);
    assert_eq!(o.code, Some(2));
    assert!(o.stderr.contains("/no/such/folder"), "{}", o.stderr);
}

#[test]
fn bad_merges_exit_2_naming_the_file_and_write_nothing() {
    let sc = short("mc-badmerge");
    let part = |seed: &str, i: usize| {
        let p = scratch(&format!("mc-bm-{seed}-{i}.csv"));
        let shard = format!("{i}/2");
        let o = sosmc(&[
            "montecarlo",
            "--scenario",
            &sc,
            "--runs",
            "3",
            "--seed",
            seed,
            "--shard",
            &shard,
            "--csv",
            &p.to_string_lossy(),
        ]);
        assert_eq!(o.code, Some(0), "{}", o.all());
        p.to_string_lossy().into_owned()
    };
    let (a1, a2, b2) = (part("1", 1), part("1", 2), part("2", 2));
    let out = scratch("mc-bm-out.csv");
    let out_s = out.to_string_lossy().into_owned();
    for (parts, needle) in [
        (vec![a1.clone()], "missing part: shard 2/2".to_string()),
        (
            vec![a1.clone(), b2.clone()],
            format!("{b2}`: is a part of another batch"),
        ),
        (vec![a1.clone(), a1.clone()], "given twice".into()),
        (
            vec![a1.clone(), "/no/such/part.csv".into()],
            "/no/such/part.csv".into(),
        ),
    ] {
        let _ = std::fs::remove_file(&out);
        let mut a = vec!["merge", "-o", &out_s];
        a.extend(parts.iter().map(String::as_str));
        let o = sosmc(&a);
        assert_eq!(o.code, Some(2), "{parts:?}: {}", o.all());
        assert!(o.stderr.contains(&needle), "{parts:?}: {}", o.stderr);
        assert!(!out.exists());
    }
    // A CSV part whose sidecar is missing is refused, naming the sidecar.
    let bare = scratch("mc-bm-bare.csv");
    std::fs::copy(&a2, &bare).expect("copies");
    let _ = std::fs::remove_file(bare.with_extension("csv.json"));
    let _ = std::fs::remove_file(&out);
    let o = sosmc(&["merge", "-o", &out_s, &a1, &bare.to_string_lossy()]);
    assert_eq!(o.code, Some(2), "{}", o.all());
    assert!(o.stderr.contains("mc-bm-bare.csv.json"), "{}", o.stderr);
    assert!(!out.exists());
    let o = sosmc(&["merge", "-o", &out_s, &a2, &a1]);
    assert_eq!(o.code, Some(0), "{}", o.all());
}

#[test]
fn a_csv_is_a_plain_table_with_its_header_in_a_sidecar() {
    let sc = short("mc-sidecar");
    let csv = scratch("mc-sidecar.csv");
    let o = mc(&sc, &["--csv", &csv.to_string_lossy()]);
    assert_eq!(o.code, Some(0), "{}", o.all());
    let text = read(&csv);
    assert!(text.starts_with("run,group,draw,m,"), "{text}");
    let side: serde_json::Value =
        serde_json::from_str(&read(&csv.with_extension("csv.json"))).expect("JSON");
    assert_eq!(side["batch"]["kind"], "montecarlo");
    assert_eq!(side["batch"]["runs"], 10);
    assert!(
        side["batch"]["fingerprint"]
            .as_str()
            .is_some_and(|f| f.len() == 16)
    );
    // --json PATH cannot be the sidecar's own path.
    let clash = format!("{}.json", csv.to_string_lossy());
    let o = mc(&sc, &["--csv", &csv.to_string_lossy(), "--json", &clash]);
    assert_eq!(o.code, Some(2), "{}", o.all());
    assert!(o.stderr.contains("sidecar"), "{}", o.stderr);
}

/// A child process that is killed when the test ends, however it ends (a
/// failed assertion unwinds through the drop): a test ends what it starts.
#[cfg(unix)]
struct Reaped(std::process::Child);

#[cfg(unix)]
impl Drop for Reaped {
    fn drop(&mut self) {
        if let Ok(None) = self.0.try_wait() {
            let _ = self.0.kill();
        }
        let _ = self.0.wait();
    }
}

/// CPU seconds (user + system, all threads) process `pid` has used, from
/// /proc; None where there is none.
#[cfg(unix)]
fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // utime and stime are fields 14 and 15 of proc(5): the 12th and 13th after the ")".
    let f: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    // SAFETY: sysconf only reads a configuration value.
    let hz = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    (hz > 0).then(|| ticks / hz as f64)
}

/// CPU seconds of the children this process has waited for.
#[cfg(unix)]
fn children_cpu_seconds() -> f64 {
    // SAFETY: getrusage writes one plain struct we own.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut u) };
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(u.ru_utime) + s(u.ru_stime)
}

/// Ctrl-C in the middle of a long study exits 130 with the finished runs in
/// the file, in run order. The signal goes once the study has done work, told
/// by the CPU time it has used (which grows only while it runs, however busy
/// the machine), not after a fixed sleep; the wait for its exit is only a
/// guard against a hang; the child is killed whatever happens.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_cleanly_keeping_the_finished_runs() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let csv = scratch("mc-interrupted.csv");
    let _ = std::fs::remove_file(&csv);
    // What one run (the paper's, as each of the study's) costs here, CPU seconds.
    let before = children_cpu_seconds();
    let one = Command::new(env!("CARGO_BIN_EXE_sosmc"))
        .arg("run")
        .stdout(Stdio::null())
        .status()
        .expect("runs");
    assert!(one.success());
    let per_run = children_cpu_seconds() - before;
    // The full paper run, many draws: far more than the test waits for.
    let mut child = Reaped(
        Command::new(env!("CARGO_BIN_EXE_sosmc"))
            .args(["montecarlo", "--runs", "100000", "--threads", "2", "--csv"])
            .arg(&csv)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("starts"),
    );
    let pid = child.0.id();
    let guard = Instant::now() + Duration::from_secs(300);
    // Start-up (the scenario, the handler) plus twenty runs' worth: run 0 has finished.
    let enough = 0.3 + 20.0 * per_run;
    if cpu_seconds(pid).is_some() {
        while cpu_seconds(pid).unwrap_or(0.0) < enough {
            assert!(
                matches!(child.0.try_wait(), Ok(None)),
                "the study ended before it was interrupted"
            );
            assert!(Instant::now() < guard, "the study used no CPU for 300 s");
            std::thread::sleep(Duration::from_millis(20));
        }
    } else {
        std::thread::sleep(Duration::from_millis(1500)); // no /proc
    }
    // SAFETY: kill sends a signal to the child we started (it has not been reaped).
    assert_eq!(unsafe { libc::kill(pid as libc::pid_t, libc::SIGINT) }, 0);
    while matches!(child.0.try_wait(), Ok(None)) {
        assert!(Instant::now() < guard, "no exit 300 s after Ctrl-C");
        std::thread::sleep(Duration::from_millis(20));
    }
    let mut stderr = String::new();
    if let Some(mut e) = child.0.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut stderr);
    }
    let status = child.0.wait().expect("exited");
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted: stopped after"), "{stderr}");
    let text = read(&csv);
    let rows = text.lines().count() - 1;
    assert!(rows > 0 && rows < 100_000, "{rows} rows");
    // What is kept is in run order (the pool works on slices of the index
    // range, so a stop can leave gaps between them, never a disorder).
    let runs: Vec<usize> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .next()
                .and_then(|f| f.parse().ok())
                .expect("run index")
        })
        .collect();
    assert!(runs.windows(2).all(|w| w[0] < w[1]), "out of order");
    assert_eq!(runs[0], 0);
}

/// `--motor-tau-spread` draws each rotor's τ (columns tau1..tau4 within the
/// spread), leaves a study without it as it was, and needs motors.
#[test]
fn the_motor_tau_spread_draws_each_rotors_lag() {
    let sc = short("mc-tau");
    let plain = scratch("mc-tau-plain.csv");
    let drawn = scratch("mc-tau-drawn.csv");
    let base = ["--motor-tau", "0.03", "--csv"];
    let o = mc(
        &sc,
        &[&base[..], &[plain.to_str().expect("utf-8")]].concat(),
    );
    assert_eq!(o.code, Some(0), "{}", o.all());
    let o = mc(
        &sc,
        &[
            &base[..],
            &[drawn.to_str().expect("utf-8"), "--motor-tau-spread", "40"],
        ]
        .concat(),
    );
    assert_eq!(o.code, Some(0), "{}", o.all());
    let (plain, drawn) = (read(&plain), read(&drawn));
    let header: Vec<&str> = drawn.lines().next().expect("header").split(',').collect();
    let at = header.iter().position(|c| *c == "tau1").expect("tau1");
    assert_eq!(header[at..at + 4], ["tau1", "tau2", "tau3", "tau4"]);
    assert!(!plain.lines().next().expect("header").contains("tau1"));
    for line in drawn.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        for c in &cells[at..at + 4] {
            let t: f64 = c.parse().expect("a number");
            assert!((0.018..=0.042).contains(&t), "{t} in {line}");
        }
        // The plant's columns before them are the study's without the draw.
        let run = cells[0];
        let twin = plain
            .lines()
            .find(|l| l.split(',').next() == Some(run))
            .expect("same run");
        assert_eq!(twin.split(',').take(at).collect::<Vec<_>>(), cells[..at]);
    }
    let o = mc(&sc, &["--motor-tau-spread", "10"]);
    assert_eq!(o.code, Some(2), "{}", o.all());
    assert!(o.all().contains("--motor-tau-spread"), "{}", o.all());
}

/// `--delay-spread` and `--sensor-noise-spread` add their columns, each
/// within its range; the noise spread needs sensors.
#[test]
fn the_delay_and_sensor_noise_spreads_add_their_columns() {
    let sc = short("mc-loop-spreads");
    let out = scratch("mc-loop-spreads.csv");
    let o = mc(
        &sc,
        &[
            "--estimator",
            "kalman",
            "--delay-spread",
            "0.01",
            "--sensor-noise-spread",
            "30",
            "--csv",
            out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(o.code, Some(0), "{}", o.all());
    let text = read(&out);
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let at = header.iter().position(|c| *c == "delay").expect("delay");
    assert_eq!(header[at + 1], "sensor_noise");
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let d: f64 = cells[at].parse().expect("a number");
        let f: f64 = cells[at + 1].parse().expect("a number");
        assert!(
            (0.0..0.01).contains(&d) && (0.7..=1.3).contains(&f),
            "{line}"
        );
    }
    let o = mc(&sc, &["--sensor-noise-spread", "10"]);
    assert_eq!(o.code, Some(2), "{}", o.all());
    assert!(o.all().contains("--sensor-noise-spread"), "{}", o.all());
}
