//! The BCD stopping rule of a scenario (`[solver]`): its defaults (Table 1)
//! and its ranges, checked in one place.

use super::limits::{self, count, finite};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// BCD stopping rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Stop when the fractional increase of the true ASR is below epsilon, > 0. Table 1: 1e-4.
    pub epsilon: f64,
    /// Iteration cap of the BCD loop, 1..=10000. Default 100.
    pub max_iterations: u64,
    /// Passes of the cheap exact blocks (Alice's power, Bob's power, alpha)
    /// per BCD iteration before the trajectory step, while they still gain;
    /// 1..=1000, 1 = the paper's Algorithm 1 exactly. Default 20.
    pub inner_passes: u64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            epsilon: 1e-4,
            max_iterations: 100,
            inner_passes: 20,
        }
    }
}

impl SolverSettings {
    /// Check every field against its range (the one home of these checks:
    /// `Scenario::validate` and `solver::BcdSettings` both call it).
    pub fn check(&self) -> Result<()> {
        finite("solver.epsilon", self.epsilon)?;
        if !(self.epsilon > 0.0 && self.epsilon < 1.0) {
            return Err(Error::input(
                "solver.epsilon",
                format!("{} is out of range; allowed: (0, 1)", self.epsilon),
            ));
        }
        count(
            "solver.max_iterations",
            self.max_iterations,
            1,
            limits::MAX_ITERATIONS,
        )?;
        count(
            "solver.inner_passes",
            self.inner_passes,
            1,
            limits::MAX_INNER_PASSES,
        )
    }
}
