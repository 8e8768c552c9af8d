//! The report's runner on every core (native only): what `sosmc reproduce`
//! and the lab's "Reproduce the paper" button build the report with.
//!
//! It is [`sosmc_batch::runner`] (a single run on the caller's thread, a
//! batch on the pool; empty once `progress` is cancelled, so the build ends
//! within a run or two with an error instead of a report, see
//! [`crate::build_with`]), kept under this name for its callers.

pub use sosmc_batch::runner;
