//! Link-level Monte-Carlo simulator of the two-phase AN protocol.
//!
//! Structure (after AFF3CT's source -> channel -> receiver -> monitor chain,
//! and fastiron's self-seeded work items):
//! - [`analytic`]: the analytic secrecy rate in the simulated world (one definition);
//! - [`rng`]: the per-(seed, stream, slot, batch) Xoshiro256++ generators;
//! - [`modulation`]: the information source and hard decisions;
//! - [`chain`]: source -> channel -> receivers -> monitors of one work item
//!   (the two phases, Bob's AN removal, both Eves);
//! - [`estimators`]: the estimators with quantified bias, batch means;
//! - [`joint_eve`]: the analytic joint (phase I + II) Eve;
//! - [`ls_estimate`]: Bob's SINR with LS-estimated AN cancellation (analytic, jackknife);
//! - [`outage`]: the secrecy outage per block (analytic and the block event);
//! - [`runner`]: configuration, rayon over work items, index-ordered reduction;
//! - [`metrics`]: every Monte-Carlo column declared once (JSON, HDF5, docs);
//! - [`reduce`]: one slot's batches into its result (silent slots, signed rates);
//! - [`stats`]: Student-t tails and the family-wise (Bonferroni) rule;
//! - [`validate`]: the closed-form verdict with injectable formulas.
//!
//! - [`precision`]: the two-stage precision target (pilot, then a fresh main sample).
//!
//! Stop criterion: a fixed number of symbols per slot (`SimConfig::trials`), or
//! a precision target (`SimConfig::target_stderr`, docs/statistics.md).
//! Results are bit-identical for any thread count.

pub mod analytic;
pub mod chain;
pub mod coded;
pub mod config;
pub mod cost;
pub mod estimators;
pub mod eves;
pub mod fbl;
pub mod fbl_mc;
pub mod joint_eve;
pub mod ls_estimate;
pub mod metrics;
pub mod modulation;
pub mod monitors;
pub mod normal;
pub mod outage;
pub mod precision;
pub mod qam;
pub mod reduce;
pub mod report;
pub mod rng;
pub mod runner;
pub mod simulate;
pub mod stats;
pub mod validate;

pub use chain::channel::{Block, Received};
pub use chain::source::Emitted;
pub use config::{EveMode, SimConfig};
pub use estimators::LsqStat;
pub use fbl::{FblWorld, FblWorldSlot};
pub use joint_eve::{JointEve, joint_eve_asr};
pub use metrics::{REPORT_METRICS, ReportMetric, SLOT_METRICS, SlotMetric};
pub use modulation::Modulation;
pub use report::{EvesReport, Precision, WorstSlot};
pub use runner::{SimReport, SlotResult};
pub use simulate::{simulate_schedule, simulate_schedule_with};
pub use stats::FamilyRule;
pub use validate::{ClosedForms, Criteria, Validation, validate_closed_forms, validate_report};
