//! One thread and two threads give the same rows, in the same order, as the
//! core's serial reference; a cancelled batch keeps what it finished.

use sosmc::batch::{self, Part, Spec, Variant};
use sosmc::montecarlo::MonteCarlo;
use sosmc::{Preset, Scenario};
use sosmc_batch::{Progress, run};

fn spec(draws: usize) -> Spec {
    let short = |p: Preset| {
        let mut sc = Scenario::default().with_preset(p);
        sc.duration = 8.0;
        sc
    };
    Spec::MonteCarlo(MonteCarlo::new(
        draws,
        30.0,
        42,
        vec![
            Variant {
                name: "S33".into(),
                scenario: short(Preset::S33),
            },
            Variant {
                name: "reference".into(),
                scenario: short(Preset::Reference),
            },
        ],
    ))
}

#[test]
fn one_and_two_threads_give_identical_output() {
    let s = spec(6);
    let all: Vec<usize> = (0..s.len()).collect();
    let serial = batch::run_serial(&s, all.iter().copied());
    let one = run(&s, &all, 1, &Progress::new());
    let two = run(&s, &all, 2, &Progress::new());
    let four = run(&s, &all, 4, &Progress::new());
    assert!(!one.cancelled && !two.cancelled);
    let csv = |rows: &[sosmc::batch::Row]| {
        Part {
            batch: s.header(None),
            rows: rows.to_vec(),
        }
        .to_csv()
    };
    assert_eq!(csv(&one.rows), csv(&serial));
    assert_eq!(csv(&two.rows), csv(&serial));
    assert_eq!(csv(&four.rows), csv(&serial));
    assert_eq!(two.rows.len(), 12);
}

#[test]
fn rows_follow_the_order_of_the_indices_given() {
    let s = spec(3);
    let idx = [5, 0, 3, 99];
    let out = run(&s, &idx, 2, &Progress::new());
    let runs: Vec<usize> = out.rows.iter().map(|r| r.run).collect();
    assert_eq!(runs, [5, 0, 3]);
    assert!(
        !out.cancelled,
        "an index past the end is skipped, not missing"
    );
}

/// The cancel comes from a thread that spins until 4 runs are done. With 80
/// runs (~0.15 s of work on two threads) a busy machine that kept that thread
/// off a core for as long would let the batch finish first; 100,000 runs (a
/// few minutes) are far longer than any such stall, so the batch is always
/// cancelled part-way, and only the runs under way then are flown after it.
#[test]
fn a_cancelled_batch_keeps_what_it_finished() {
    let s = spec(50_000);
    let all: Vec<usize> = (0..s.len()).collect();
    let p = Progress::new();
    std::thread::scope(|scope| {
        let h = scope.spawn(|| run(&s, &all, 2, &p));
        while p.done() < 4 {
            std::thread::yield_now();
        }
        p.cancel();
        let out = h.join().expect("no panic");
        assert!(out.cancelled);
        assert!(
            out.rows.len() >= 4 && out.rows.len() < s.len(),
            "{}",
            out.rows.len()
        );
        // Kept rows are exact: each equals its serial run.
        for r in &out.rows {
            assert_eq!(Some(r), batch::run_one(&s, r.run).as_ref());
        }
    });
}

/// One lane (every run on its own) and four (lockstep groups) give the same
/// rows, on one thread and on two.
#[test]
fn lanes_change_no_row() {
    let s = spec(9);
    let all: Vec<usize> = (0..s.len()).collect();
    let scalar = sosmc_batch::run_lanes(&s, &all, 1, 1, &Progress::new());
    for (threads, lanes) in [(1, 4), (2, 4), (2, 2)] {
        let out = sosmc_batch::run_lanes(&s, &all, threads, lanes, &Progress::new());
        assert_eq!(
            format!("{:?}", out.rows),
            format!("{:?}", scalar.rows),
            "{threads} threads, {lanes} lanes"
        );
    }
    assert_eq!(scalar.rows.len(), 18);
}
