//! Link-level Monte-Carlo simulator of the two-phase AN protocol.
//!
//! Structure (after AFF3CT's source -> channel -> receiver -> monitor chain,
//! and fastiron's self-seeded work items):
//! - [`analytic`]: the analytic secrecy rate in the simulated world (one definition);
//! - [`rng`]: the per-(seed, stream, slot, batch) Xoshiro256++ generators;
//! - [`normal_block`]: the chain's normals in blocks (vectorised ziggurat lanes);
//! - [`normal_zig`]: their 1024-box ziggurat (packed tables, slow path);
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

pub(crate) mod analytic;
pub(crate) mod chain;
pub mod coded;
pub mod config;
pub(crate) mod cost;
pub(crate) mod estimators;
pub(crate) mod eves;
pub(crate) mod fbl;
pub(crate) mod fbl_mc;
pub(crate) mod joint_eve;
pub(crate) mod ls_estimate;
pub(crate) mod metrics;
pub(crate) mod modulation;
pub mod monitors;
pub(crate) mod normal;
pub(crate) mod normal_block;
pub(crate) mod normal_zig;
pub(crate) mod outage;
pub(crate) mod precision;
pub(crate) mod qam;
pub(crate) mod reduce;
pub(crate) mod report;
pub(crate) mod rng;
pub(crate) mod runner;
pub(crate) mod simulate;
pub(crate) mod stats;
pub(crate) mod validate;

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
