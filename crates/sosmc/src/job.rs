//! One run of a batch, ready to simulate, and a named scenario: the words
//! `batch` and the studies it runs (`montecarlo`, `sweep`) share. Below all
//! three, so a study builds its jobs without importing the batch that
//! numbers them (`batch` re-exports both types under its own name).
//!
//! Owns the two types; imports `scenario` only.

use crate::scenario::{Scenario, ScenarioError};
use serde::{Deserialize, Serialize};

/// A scenario with the name its rows carry in the `group` column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    pub name: String,
    pub scenario: Scenario,
}

/// One run of a batch, ready to simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub index: usize,
    pub group: String,
    /// Values of [`Spec::param_columns`](crate::batch::Spec::param_columns), in order.
    pub params: Vec<f64>,
    pub scenario: Result<Scenario, ScenarioError>,
}
