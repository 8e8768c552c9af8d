//! The report's runner on every core (native only): what `sosmc reproduce`
//! and the lab's "Reproduce the paper" button build the report with.

use sosmc::batch::{Row, Spec, run_serial};

/// A runner for [`crate::build`] that flies each batch on `threads` threads
/// (0: one per core) with `sosmc-batch`, and a single run on the caller's
/// thread (the optimiser's evaluations: a pool per run would cost more than
/// the run).
///
/// Once `progress` is cancelled every batch comes back short (runs under way
/// finish, no new one starts), so the build ends within a run or two with an
/// error instead of a report (see [`crate::build_with`]).
pub fn runner(threads: usize, progress: &sosmc_batch::Progress) -> impl Fn(&Spec) -> Vec<Row> + '_ {
    move |spec: &Spec| -> Vec<Row> {
        if progress.is_cancelled() {
            Vec::new()
        } else if spec.len() == 1 {
            run_serial(spec, 0..1)
        } else {
            let all: Vec<usize> = (0..spec.len()).collect();
            sosmc_batch::run(spec, &all, threads, progress).rows
        }
    }
}
