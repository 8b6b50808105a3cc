//! The BCD's stopping rule, checked when it is made.

use crate::error::Result;
use crate::model::fbl::FblTargets;
use crate::scenario::SolverSettings;

/// Stopping rule (scenario `[solver]`). Made only through
/// [`BcdSettings::new`] or from a scenario's settings, both checked against
/// the ranges of `scenario::SolverSettings::check`, so a solve never starts
/// with a NaN tolerance or an unbounded loop. Default: Table 1's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BcdSettings {
    /// Stop when the estimated relative ASR still to gain (the geometric tail
    /// of the last gains, [`super::Bcd::terminate`]) is below epsilon.
    pub(crate) epsilon: f64,
    /// Iteration cap.
    pub(crate) max_iterations: usize,
    /// Passes of the exact, cheap blocks (P2, P3, P4) per iteration before the
    /// trajectory step, repeated while a pass raises the ASR by more than
    /// epsilon / 10 (relative); 1 is the paper's Algorithm 1 exactly.
    pub(crate) inner_passes: usize,
    /// The short-packet targets (scenario `[fbl]`), `None` without
    /// `fbl.blocklength`; only FJTDORA reads them (docs/fjtdora.md).
    pub(crate) fbl: Option<FblTargets>,
}

impl BcdSettings {
    /// The rule of `epsilon` in (0, 1), `max_iterations` in 1..=1e4 and
    /// `inner_passes` in 1..=1000; the error names the `solver.` field.
    pub fn new(epsilon: f64, max_iterations: u64, inner_passes: u64) -> Result<Self> {
        BcdSettings::try_from(&SolverSettings {
            epsilon,
            max_iterations,
            inner_passes,
        })
    }

    /// The tolerance epsilon.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The iteration cap.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// The passes of the cheap blocks per iteration.
    pub fn inner_passes(&self) -> usize {
        self.inner_passes
    }

    /// The rule of settings `s` that passed [`SolverSettings::check`].
    fn of_checked(s: &SolverSettings) -> Self {
        BcdSettings {
            epsilon: s.epsilon,
            max_iterations: s.max_iterations as usize,
            inner_passes: s.inner_passes as usize,
            fbl: None,
        }
    }

    /// The same rule with `n` inner passes, checked.
    pub fn with_inner_passes(self, n: u64) -> Result<Self> {
        let fbl = self.fbl;
        BcdSettings::new(self.epsilon, self.max_iterations as u64, n).map(|s| s.with_fbl(fbl))
    }

    /// The same rule with the short-packet targets `fbl` (from a checked
    /// `scenario::FblSettings::targets`), which FJTDORA maximises for.
    pub fn with_fbl(mut self, fbl: Option<FblTargets>) -> Self {
        self.fbl = fbl;
        self
    }

    /// The short-packet targets, if any.
    pub fn fbl(&self) -> Option<FblTargets> {
        self.fbl
    }

    /// The rule of a checked scenario: its `[solver]` section and the
    /// targets of its `[fbl]` section.
    pub fn of_scenario(sc: &crate::scenario::Scenario) -> Result<Self> {
        Ok(BcdSettings::try_from(&sc.solver)?.with_fbl(sc.fbl.targets()))
    }
}

impl TryFrom<&SolverSettings> for BcdSettings {
    type Error = crate::Error;

    fn try_from(s: &SolverSettings) -> Result<Self> {
        s.check()?;
        Ok(BcdSettings::of_checked(s))
    }
}

impl Default for BcdSettings {
    fn default() -> Self {
        BcdSettings::of_checked(&SolverSettings::default())
    }
}
