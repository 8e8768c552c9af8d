//! `sosmc bench`: wall-clock time of whole runs, in-process, after warm-up.
//!
//! This is a measurement, not a test: the figures depend on the machine.
//! Release builds only give meaningful numbers (`cargo run --release -p sosmc-cli -- bench`).

use crate::args::BenchArgs;
use crate::exit::{BadInput, Status, emit};
use crate::overrides;
use crate::run::{finish, scenario_line};
use serde_json::json;
use std::time::Instant;

/// Untimed runs before the timed ones (caches, branch predictors, page faults).
pub const WARM_UP: u32 = 3;

/// Median, min and max of the run times, ms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

/// Summary of a non-empty list of times (the median of an even count is the mean of the middle two).
pub fn summarise(times: &mut [f64]) -> Option<Summary> {
    if times.is_empty() {
        return None;
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 {
        times[n / 2]
    } else {
        0.5 * (times[n / 2 - 1] + times[n / 2])
    };
    Some(Summary {
        median,
        min: times[0],
        max: times[n - 1],
    })
}

pub fn bench(a: &BenchArgs) -> Result<Status, BadInput> {
    if a.throughput {
        return crate::throughput::throughput(a);
    }
    let sc = overrides::scenario(&a.scenario, &a.design, None)?;
    let err = |e: sosmc::ScenarioError| BadInput::new(e.to_string());
    let mut last = None;
    for _ in 0..WARM_UP {
        last = Some(std::hint::black_box(sosmc::run(&sc).map_err(err)?));
    }
    let mut times = Vec::with_capacity(a.runs as usize);
    for _ in 0..a.runs {
        let t0 = Instant::now();
        let r = sosmc::run(std::hint::black_box(&sc)).map_err(err)?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
        last = Some(std::hint::black_box(r));
    }
    let Some((s, r)) = summarise(&mut times).zip(last) else {
        return Err(BadInput::new("--runs must be at least 1"));
    };
    let steps = r.steps as f64;
    let steps_per_s = steps / (s.median * 1e-3);
    if a.json {
        let v = json!({
            "scenario": sc.name,
            "runs": a.runs,
            "warm_up": WARM_UP,
            "steps": r.steps,
            "median_ms": s.median,
            "min_ms": s.min,
            "max_ms": s.max,
            "steps_per_s": steps_per_s,
            "build": if cfg!(debug_assertions) { "debug" } else { "release" },
        });
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut out = scenario_line(&sc);
        if cfg!(debug_assertions) {
            out.push_str("note: this is a debug build of the CLI; time a --release build\n");
        }
        out.push_str(&format!(
            "{} runs after {WARM_UP} warm-up: median {:.3} ms, min {:.3} ms, max {:.3} ms \
             ({:.2} M steps/s at the median)\n",
            a.runs,
            s.median,
            s.min,
            s.max,
            steps_per_s / 1e6
        ));
        emit(&out);
    }
    Ok(finish(&r))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_min_max() {
        let s = summarise(&mut [3.0, 1.0, 2.0]).expect("non-empty");
        assert_eq!((s.median, s.min, s.max), (2.0, 1.0, 3.0));
        let s = summarise(&mut [4.0, 1.0, 2.0, 3.0]).expect("non-empty");
        assert_eq!(s.median, 2.5);
        assert!(summarise(&mut []).is_none());
    }
}
