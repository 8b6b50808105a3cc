//! The Monte-Carlo metrics, declared once (docs/hdf5-layout.md, docs/extending-sim.md).
//!
//! Every per-slot column (name, unit, role, meaning, accessor) is one row of
//! [`SLOT_METRICS`]; every per-scheme summary one row of [`REPORT_METRICS`]. These
//! tables drive the JSON keys, the HDF5 dataset and attribute names and the tables
//! of `docs/hdf5-layout.md` (a test holds all four equal). These are the
//! built-in statistics of the receivers; every other metric is a monitor
//! (`sim::monitors`: one file and a registry line, or outside the crate a type
//! passed to `simulate_schedule_with`), whose declared columns join the same
//! outputs after these ([`slot_columns`], [`report_columns`]).

pub(crate) use super::monitors::Role;
use super::report::{SimReport, SlotResult};
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// One per-slot column.
#[derive(Clone, Copy)]
pub struct SlotMetric {
    pub name: &'static str,
    pub unit: &'static str,
    pub role: Role,
    pub meaning: &'static str,
    pub get: fn(&SlotResult) -> Option<f64>,
}

/// One per-scheme summary.
#[derive(Clone, Copy)]
pub struct ReportMetric {
    pub name: &'static str,
    pub unit: &'static str,
    pub meaning: &'static str,
    pub get: fn(&SimReport) -> Option<f64>,
}

const B: &str = "bit/s/Hz";

macro_rules! m {
    ($n:literal, $u:expr, $r:ident, $m:literal, $g:expr) => {
        SlotMetric {
            name: $n,
            unit: $u,
            role: Role::$r,
            meaning: $m,
            get: $g,
        }
    };
}

/// Every per-slot Monte-Carlo column, in output order.
#[rustfmt::skip]
pub const SLOT_METRICS: &[SlotMetric] = &[
    m!("symbols", "symbols", Count, "symbols simulated in the slot", |s| Some(s.symbols as f64)),
    m!("silent_bob", "1", Flag, "1 where sqrt(Pa h_ab alpha) = 0: gamma_B and its estimate are exactly 0", |s| Some(f64::from(u8::from(s.silent_bob)))),
    m!("silent_eve", "1", Flag, "the same for both Eves (sqrt(Pa h_ae alpha) = 0)", |s| Some(f64::from(u8::from(s.silent_eve)))),
    m!("gamma_b_analytic", "1", Analytic, "Bob's SINR gamma_B (eq. 9; with an AN residual rho, eq. (I1) of docs/impairments.md; under Rician fading its mean E gamma_B, eq. (R2))", |s| Some(s.gamma_b_analytic)),
    m!("gamma_b_empirical", "1", Empirical, "unbiased regression estimate of gamma_B (per coherence block under fading), mean of the batches", |s| Some(s.gamma_b_empirical)),
    m!("gamma_b_stderr", "1", Stderr, "its batch-means standard error", |s| Some(s.gamma_b_stderr)),
    m!("gamma_b_z", "1", Z, "z-score of gamma_B", |s| Some(s.gamma_b_z)),
    m!("rate_b_analytic", B, Analytic, "log2(1 + gamma_B); under fading the ergodic E log2(1 + gamma_B) (eq. (R5))", |s| Some(s.rate_b_analytic)),
    m!("rate_b_empirical", B, Empirical, "second-order estimate of log2(1 + gamma_B); under fading the per-block LMMSE estimate of E log2(1 + gamma_B) (Gaussian symbols only)", |s| s.rate_b_empirical),
    m!("rate_b_stderr", B, Stderr, "standard error of the batch values of the rate estimate", |s| s.rate_b_stderr),
    m!("rate_b_z", "1", Z, "z-score of E log2(1 + gamma_B) (fading only)", |s| s.rate_b_z),
    m!("gamma_e_analytic", "1", Analytic, "the paper's Eve's SINR gamma_E (eq. 10, phase II only; under fading E gamma_E, eq. (R3))", |s| Some(s.gamma_e_analytic)),
    m!("gamma_e_empirical", "1", Empirical, "unbiased regression estimate of gamma_E", |s| s.gamma_e_empirical),
    m!("gamma_e_stderr", "1", Stderr, "its standard error", |s| s.gamma_e_stderr),
    m!("gamma_e_z", "1", Z, "z-score of gamma_E", |s| s.gamma_e_z),
    m!("rate_e_analytic", B, Analytic, "log2(1 + gamma_E); under fading E log2(1 + gamma_E)", |s| Some(s.rate_e_analytic)),
    m!("rate_e_empirical", B, Empirical, "second-order estimate of log2(1 + gamma_E); under fading the per-block LMMSE estimate", |s| s.rate_e_empirical),
    m!("rate_e_stderr", B, Stderr, "its standard error", |s| s.rate_e_stderr),
    m!("rate_e_z", "1", Z, "z-score of E log2(1 + gamma_E) (fading only)", |s| s.rate_e_z),
    m!("rsec_analytic", B, Analytic, "secrecy rate 0.5 [log2(1+gamma_B) - log2(1+gamma_E)]^+ (eq. 11) in the simulated world (under fading the ergodic rate, eq. (R5))", |s| Some(s.rsec_analytic)),
    m!("rsec_ideal", B, Analytic, "the paper's secrecy rate at the designed Eve position with perfect cancellation (what the design promised)", |s| Some(s.rsec_ideal)),
    m!("rsec_empirical", B, Empirical, "its estimate clipped at 0 (biased upward near 0)", |s| s.rsec_empirical),
    m!("rsec_stderr", B, Stderr, "standard error of the signed estimate", |s| s.rsec_stderr),
    m!("rsec_z", "1", Z, "z-score of the signed rate", |s| s.rsec_z),
    m!("rsec_signed_analytic", B, Analytic, "the secrecy rate before [.]^+", |s| Some(s.rsec_signed_analytic)),
    m!("rsec_signed_empirical", B, Empirical, "its estimate (bias O(se^3), exactly unbiased under fading; stderr: rsec_stderr)", |s| s.rsec_signed_empirical),
    m!("mse_b_analytic", "1", Analytic, "with LS-estimated cancellation under fading: E 1/(1 + gamma_LS), eq. (I10) of docs/impairments.md", |s| s.mse_b_analytic),
    m!("mse_b_empirical", "1", Empirical, "Bob's mean squared error of the block LMMSE combiner on his LS-cancelled samples (unbiased for it)", |s| s.mse_b_empirical),
    m!("mse_b_stderr", "1", Stderr, "its batch-means standard error", |s| s.mse_b_stderr),
    m!("mse_b_z", "1", Z, "z-score of Bob's MSE", |s| s.mse_b_z),
    m!("secrecy_outage_analytic", "1", Analytic, "P(block secrecy rate < target) under Rician fading (eq. (R6)); fading only", |s| s.secrecy_outage_analytic),
    m!("secrecy_outage_empirical", "1", Empirical, "the fraction of the slot's blocks in secrecy outage (symbol-weighted), mean of the batches", |s| s.secrecy_outage_empirical),
    m!("secrecy_outage_stderr", "1", Stderr, "its batch-means standard error", |s| s.secrecy_outage_stderr),
    m!("gamma_joint_analytic", "1", Analytic, "joint Eve (LMMSE over phases I and II): ergodic E gamma_J", |s| s.gamma_j_analytic),
    m!("gamma_joint_empirical", "1", Empirical, "per-block MSE estimate of E gamma_J (Gaussian symbols only)", |s| s.gamma_j_empirical),
    m!("gamma_joint_stderr", "1", Stderr, "its standard error", |s| s.gamma_j_stderr),
    m!("gamma_joint_z", "1", Z, "z-score of E gamma_J", |s| s.gamma_j_z),
    m!("rate_joint_analytic", B, Analytic, "ergodic E log2(1 + gamma_J)", |s| s.rate_j_analytic),
    m!("rate_joint_empirical", B, Empirical, "per-block MSE estimate of E log2(1 + gamma_J) (Gaussian only)", |s| s.rate_j_empirical),
    m!("rate_joint_stderr", B, Stderr, "its standard error", |s| s.rate_j_stderr),
    m!("rate_joint_z", "1", Z, "z-score of E log2(1 + gamma_J)", |s| s.rate_j_z),
    m!("rate_joint_conditional", B, Analytic, "mean of log2(1 + gamma_J(u_k)) over the drawn blocks", |s| s.rate_j_conditional),
    m!("rsec_joint_analytic", B, Analytic, "secrecy rate against the joint Eve, clipped", |s| s.rsec_joint_analytic),
    m!("rsec_joint_empirical", B, Empirical, "its estimate, clipped", |s| s.rsec_joint_empirical),
    m!("rsec_joint_stderr", B, Stderr, "standard error of the signed estimate", |s| s.rsec_joint_stderr),
    m!("rsec_joint_z", "1", Z, "z-score of the signed rate", |s| s.rsec_joint_z),
    m!("rsec_joint_signed_analytic", B, Analytic, "the joint-Eve secrecy rate before [.]^+", |s| s.rsec_joint_signed_analytic),
    m!("rsec_joint_signed_empirical", B, Empirical, "its estimate", |s| s.rsec_joint_signed_empirical),
    m!("ber_b_analytic", "1", Analytic, "Bob's bit error rate, theory (QPSK, 16-QAM)", |s| s.ber_b_analytic),
    m!("ber_b_empirical", "1", Empirical, "Bob's counted bit error rate", |s| s.ber_b_empirical),
    m!("ber_b_stderr", "1", Stderr, "its standard error", |s| s.ber_b_stderr),
    m!("ber_b_z", "1", Z, "z-score of Bob's BER", |s| s.ber_b_z),
    m!("ber_e_analytic", "1", Analytic, "the paper's Eve's BER, theory", |s| s.ber_e_analytic),
    m!("ber_e_empirical", "1", Empirical, "her counted BER", |s| s.ber_e_empirical),
    m!("ber_e_stderr", "1", Stderr, "its standard error", |s| s.ber_e_stderr),
    m!("ber_e_z", "1", Z, "z-score of her BER", |s| s.ber_e_z),
    m!("ber_joint_analytic", "1", Analytic, "the joint Eve's BER theory, averaged over the drawn blocks", |s| s.ber_j_analytic),
    m!("ber_joint_empirical", "1", Empirical, "her counted BER", |s| s.ber_j_empirical),
    m!("ber_joint_stderr", "1", Stderr, "its standard error", |s| s.ber_j_stderr),
    m!("ber_joint_z", "1", Z, "z-score of her BER", |s| s.ber_j_z),
    m!("mi_b", "bit/symbol", Empirical, "finite-alphabet mutual information at Bob (QPSK, 16-QAM)", |s| s.mi_b),
    m!("mi_b_stderr", "bit/symbol", Stderr, "its standard error", |s| s.mi_b_stderr),
    m!("mi_e", "bit/symbol", Empirical, "the same at the paper's Eve", |s| s.mi_e),
    m!("mi_e_stderr", "bit/symbol", Stderr, "its standard error", |s| s.mi_e_stderr),
    m!("mi_joint", "bit/symbol", Empirical, "the same at the joint Eve", |s| s.mi_j),
    m!("mi_joint_stderr", "bit/symbol", Stderr, "its standard error", |s| s.mi_j_stderr),
    m!("rsec_mi", B, Empirical, "0.5 [I_B - I_E]^+", |s| s.rsec_mi),
    m!("rsec_mi_joint", B, Empirical, "0.5 [I_B - I_J]^+", |s| s.rsec_mi_joint),
];

macro_rules! r {
    ($n:literal, $u:expr, $m:literal, $g:expr) => {
        ReportMetric {
            name: $n,
            unit: $u,
            meaning: $m,
            get: $g,
        }
    };
}

/// Every per-scheme summary (JSON keys, HDF5 attributes of `montecarlo`).
#[rustfmt::skip]
pub const REPORT_METRICS: &[ReportMetric] = &[
    r!("asr_ideal", B, "mean of rsec_ideal: the designed ASR (eq. 12 on the ideal model)", |r| Some(r.asr_ideal)),
    r!("asr_worst_case", B, "the schedule's worst-case ASR over the geometry.eve_uncertainty_m disk (docs/robust-eve.md (E2)); absent when r = 0", |r| r.asr_worst_case),
    r!("asr_analytic", B, "mean over slots of rsec_analytic (eq. 12 in the simulated world)", |r| Some(r.asr_analytic)),
    r!("asr_empirical", B, "mean of the clipped per-slot estimates (biased upward near 0)", |r| r.asr_empirical),
    r!("asr_empirical_stderr", B, "sqrt(sum of per-slot variances) / N", |r| r.asr_empirical_stderr),
    r!("asr_signed_analytic", B, "mean of rsec_signed_analytic", |r| Some(r.asr_signed_analytic)),
    r!("asr_signed_empirical", B, "mean of rsec_signed_empirical", |r| r.asr_signed_empirical),
    r!("asr_z", "1", "z-score of the signed ASR", |r| r.asr_z),
    r!("asr_joint_eve_analytic", B, "mean of rsec_joint_analytic (absent under fading until its closed form exists)", |r| r.asr_joint_eve_analytic),
    r!("asr_joint_eve_empirical", B, "mean of rsec_joint_empirical", |r| r.asr_joint_eve_empirical),
    r!("asr_joint_eve_stderr", B, "its standard error", |r| r.asr_joint_eve_stderr),
    r!("asr_joint_eve_signed_analytic", B, "mean of rsec_joint_signed_analytic", |r| r.asr_joint_eve_signed_analytic),
    r!("asr_joint_eve_signed_empirical", B, "mean of rsec_joint_signed_empirical", |r| r.asr_joint_eve_signed_empirical),
    r!("asr_joint_eve_z", "1", "z-score of the signed joint-Eve ASR", |r| r.asr_joint_eve_z),
    r!("secrecy_outage_analytic", "1", "mean over slots of secrecy_outage_analytic (fading only)", |r| r.secrecy_outage_analytic),
    r!("secrecy_outage_empirical", "1", "mean over slots of secrecy_outage_empirical", |r| r.secrecy_outage_empirical),
    r!("secrecy_outage_stderr", "1", "its standard error sqrt(sum of per-slot variances) / N", |r| r.secrecy_outage_stderr),
    r!("asr_mi", B, "mean of rsec_mi (QPSK, 16-QAM)", |r| r.asr_mi),
    r!("asr_mi_joint", B, "mean of rsec_mi_joint", |r| r.asr_mi_joint),
    r!("max_abs_z", "1", "largest |z| over gamma_b, gamma_e, gamma_joint, rate_joint of all slots", |r| Some(r.max_abs_z)),
    r!("symbols", "symbols", "symbols simulated in total", |r| Some(r.symbols as f64)),
];

/// Every column of slot `s`: the declared ones, then the monitors'.
pub(crate) fn slot_columns(s: &SlotResult) -> Vec<(&'static str, &'static str, Role, Option<f64>)> {
    let mut v: Vec<_> = SLOT_METRICS
        .iter()
        .map(|m| (m.name, m.unit, m.role, (m.get)(s)))
        .collect();
    for mv in &s.monitors {
        for (c, x) in mv.columns.iter().zip(&mv.values) {
            v.push((c.name, c.unit, c.role, *x));
        }
    }
    v
}

/// Every per-scheme value of `r` (name, unit, value): [`REPORT_METRICS`], then
/// the monitors' columns with a per-scheme value (JSON keys, HDF5 attributes).
pub fn report_columns(r: &SimReport) -> Vec<(&'static str, &'static str, Option<f64>)> {
    let mut v: Vec<_> = REPORT_METRICS
        .iter()
        .map(|m| (m.name, m.unit, (m.get)(r)))
        .collect();
    v.extend(r.monitors.entries().map(|(c, x)| (c.name, c.unit, x)));
    v
}

/// The Markdown table of [`SLOT_METRICS`] (as in docs/hdf5-layout.md).
pub fn slot_metrics_table() -> String {
    let mut o =
        String::from("| dataset / JSON key | units | role | meaning |\n|---|---|---|---|\n");
    for m in SLOT_METRICS {
        o.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            m.name,
            m.unit,
            m.role.name(),
            m.meaning
        ));
    }
    o
}

/// The Markdown table of [`REPORT_METRICS`] (as in docs/hdf5-layout.md).
pub fn report_metrics_table() -> String {
    let mut o = String::from("| attribute / JSON key | units | meaning |\n|---|---|---|\n");
    for m in REPORT_METRICS {
        o.push_str(&format!("| `{}` | {} | {} |\n", m.name, m.unit, m.meaning));
    }
    o
}

impl Serialize for SlotResult {
    /// `slot`, `lsq_b`, `lsq_e`, then every column of [`slot_columns`].
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let cols = slot_columns(self);
        let mut m = ser.serialize_map(Some(cols.len() + 3))?;
        m.serialize_entry("slot", &self.slot)?;
        m.serialize_entry("lsq_b", &self.lsq_b)?;
        m.serialize_entry("lsq_e", &self.lsq_e)?;
        for (name, _, role, v) in cols {
            match (role, v) {
                (Role::Flag, Some(x)) => m.serialize_entry(name, &(x != 0.0))?,
                (Role::Count, Some(x)) => m.serialize_entry(name, &(x as u64))?,
                _ => m.serialize_entry(name, &v)?,
            }
        }
        m.end()
    }
}
