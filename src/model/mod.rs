//! Pure functions of the physical model: units, geometry, gains, closed-form
//! SINRs and rates, schedules and their constraints, the baseline trajectory.

pub(crate) mod baseline;
pub mod eve;
pub mod eve_region;
pub mod fading;
pub mod fbl;
pub mod fbl_fading;
pub mod fbl_schedule;
pub mod impairments;
pub mod joint_eve_fading;
pub mod link;
pub mod mcs;
pub mod quadrature;
pub mod rician_ls;
pub mod rician_outage;
pub(crate) mod schedule;
pub(crate) mod stable_hash;
pub(crate) mod system;
mod system_spec;
pub mod units;

pub use baseline::{BaselineShape, baseline_shape, baseline_trajectory};
pub use eve::{EveModel, SharedEve, eve_model};
pub use link::SlotLink;
pub use schedule::{Constraint, Schedule, ScheduleParts, Tolerance, Violation, check_constraints};
pub use system::{
    Budget, Point, System, SystemSpec, distance, fits_minimum_duration, minimum_duration,
};
