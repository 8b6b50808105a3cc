//! How a BCD run ended ([`StopReason`]) and what it cost ([`BcdStats`]:
//! counters by phase, docs/solver.md "Counts").

use serde::Serialize;

/// Why the BCD loop stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum StopReason {
    /// The fractional increase of the true ASR fell below epsilon.
    Converged,
    /// The iteration cap was reached.
    MaxIterations,
    /// The scheme optimises nothing (ANERA).
    NothingToOptimise,
    /// No block can raise the ASR from zero (e.g. Alice has no power).
    Degenerate(String),
    /// The trajectory step of the last iteration failed even after every
    /// fallback: the returned schedule is feasible but NOT a converged point.
    TrajectoryFailed { iteration: usize, reason: String },
    /// A power block's multiplier search failed (non-finite gains): the
    /// returned schedule is feasible but NOT a converged point.
    PowerFailed { iteration: usize, reason: String },
}

impl StopReason {
    /// Short text for tables and JSON.
    pub fn label(&self) -> String {
        match self {
            StopReason::Converged => "converged".into(),
            StopReason::MaxIterations => "max-iterations".into(),
            StopReason::NothingToOptimise => "fixed".into(),
            StopReason::Degenerate(why) => format!("degenerate: {why}"),
            StopReason::TrajectoryFailed { iteration, reason } => {
                format!("trajectory-failed at iteration {iteration}: {reason}")
            }
            StopReason::PowerFailed { iteration, reason } => {
                format!("power-failed at iteration {iteration}: {reason}")
            }
        }
    }

    /// Whether the loop ended at a point it can vouch for (converged, or
    /// nothing to optimise); false for a cap or a failed step.
    pub fn is_converged(&self) -> bool {
        matches!(self, StopReason::Converged | StopReason::NothingToOptimise)
    }
}

/// Counters of what happened inside the loop.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct BcdStats {
    /// Block updates rejected because they would have lowered the true ASR.
    pub rejected_steps: usize,
    /// Trajectory steps that clarabel solved only to reduced accuracy.
    pub almost_solved: usize,
    /// Trajectory steps that failed after every fallback (trajectory kept); the last reason.
    pub trajectory_failures: usize,
    /// Trajectory steps that needed a fallback solve (and then succeeded).
    pub trajectory_fallbacks: usize,
    /// Power-block updates whose multiplier search failed (powers kept).
    pub power_failures: usize,
    /// Iterations whose power/split change was extended (`extrapolate`).
    pub extrapolations: usize,
    pub last_failure: Option<String>,
    /// Time spent inside clarabel (s).
    pub clarabel_seconds: f64,
    /// clarabel solves of the trajectory steps (every attempt, fallbacks
    /// included) by phase: main BCD, tight phase, JTDORA's corner-escape run.
    pub clarabel_solves: [usize; 3],
    /// clarabel's interior-point iterations in those solves, by phase.
    pub ipm_iterations: [usize; 3],
}
