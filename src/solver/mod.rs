//! The BCD / SCA solver (paper Algorithm 1) and the schemes.
//!
//! One file per sub-problem: [`power_alice`] (P2), [`power_bob`] (P3),
//! [`alpha`] (P4), [`trajectory`] (P5/P6 as a conic program, its surrogate in
//! `trajectory_surrogate`); the driver is [`bcd`], the schemes are in [`schemes`].

pub(crate) mod alpha;
pub(crate) mod bcd;
mod clarabel_reuse;
pub(crate) mod csc_assembly;
mod extrapolate;
mod fbl_blocks;
pub(crate) mod fbl_surrogate;
pub(crate) mod multiplier;
pub(crate) mod objective;
pub(crate) mod observer;
pub(crate) mod power_alice;
pub(crate) mod power_bob;
pub(crate) mod schemes;
mod settings;
pub(crate) mod solve;
pub(crate) mod stop;
pub(crate) mod trajectory;
mod trajectory_program;
mod trajectory_surrogate;

pub use bcd::BcdStats;
pub use bcd::{Bcd, BcdSettings, StopReason};
pub use objective::{schedule_design_ast, silent_slots};
pub use observer::{BlockOutcome, BlockResult, IterationState, NoObserver, Observer};
pub use schemes::PowerRule;
pub use schemes::{
    Block, Goal, Scheme, SchemeDef, check_schemes_runnable, parse_schemes, scheme_names,
};
pub use solve::{
    Solution, solve_scheme, solve_scheme_against, solve_scheme_against_observed, solve_scheme_at,
    solve_scheme_for, solve_scheme_observed,
};
