//! Studies: what a command does, as library calls. Each study takes checked
//! inputs (a scenario, typed schemes, a simulator configuration, schedules
//! already read from a file), runs on the caller's rayon pool and returns
//! values; it prints nothing and touches no file. `cli` parses, calls a study,
//! prints, and hands the values to `io` to write (docs/extending.md, "A new
//! study").
//!
//! The sweep study is [`crate::sweep`] (grids, points, the solve cache, and its
//! plan, `sweep/plan.rs`).

pub(crate) mod coded;
pub(crate) mod coded_check;
pub(crate) mod designs;
pub(crate) mod eta_curve;
pub(crate) mod pool;
pub(crate) mod security_gap;
pub(crate) mod security_gap_design;
pub(crate) mod simulate;
pub(crate) mod validate;

pub use designs::{
    Design, GivenSchedules, budget_notes, designs_from_schedules, solve_all, solve_all_observed,
    solve_designs,
};
pub use eta_curve::{JointEveCurve, eta_grid, joint_eve_curve};
pub use pool::with_pool;
pub use simulate::{SlotAveragedBer, simulate_designs, slot_averaged_ber};
pub use validate::{PerSlotTest, ValidateStudy, validate_designs, validation_config};
