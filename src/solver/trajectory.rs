//! Placeholder until the conic trajectory step lands (branch `traj`).

use crate::model::{Point, Schedule, System};

/// Outcome of one trajectory step.
#[derive(Debug, Clone, PartialEq)]
pub enum TrajectoryStatus {
    Solved,
    AlmostSolved,
    Failed(String),
}

/// One trajectory step.
#[derive(Debug, Clone)]
pub struct TrajectoryStep {
    pub trajectory: Vec<Point>,
    pub status: TrajectoryStatus,
    pub surrogate_value: f64,
    pub clarabel_seconds: f64,
    pub clarabel_iterations: u32,
}

/// Placeholder: keeps the trajectory.
pub fn optimize_trajectory(_sys: &System, sched: &Schedule) -> TrajectoryStep {
    TrajectoryStep {
        trajectory: sched.trajectory(),
        status: TrajectoryStatus::Failed("not implemented".into()),
        surrogate_value: f64::NAN,
        clarabel_seconds: 0.0,
        clarabel_iterations: 0,
    }
}
