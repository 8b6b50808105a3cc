//! The report types and the pooling of slots into ASRs.

use super::config::SimConfig;
use super::estimators::{LsqStat, z_score};
use super::monitors::{MonitorSummary, MonitorValues, pool_scheme};
use crate::model::Point;
use serde::Serialize;

/// Per-slot results: analytic value, empirical estimate, its standard error and
/// the z-score of their difference. `_e_` is the baseline Eve, `_j_` the joint
/// Eve (ergodic over the G2G fading); None when that receiver is not simulated
/// or the alphabet has no bits (BER) / is Gaussian (MI), and the joint Eve's
/// empirical fields are None for QPSK / 16-QAM (no unbiased estimator there).
/// Serialised by the metric table (`sim::metrics`, which holds its `Serialize`), with its column names.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlotResult {
    pub slot: usize,
    pub symbols: u64,
    /// Bob's information coefficient sqrt(Pa h_ab alpha) is exactly 0: gamma_B is
    /// exactly 0, its estimate is set to exactly 0 and its z-score is not a test.
    pub silent_bob: bool,
    /// The same for both Eves (sqrt(Pa h_ae alpha) = 0).
    pub silent_eve: bool,
    /// Slot-pooled least-squares statistics of Bob and the baseline Eve (the exact test of `validate`).
    pub lsq_b: LsqStat,
    pub lsq_e: Option<LsqStat>,
    pub gamma_b_analytic: f64,
    pub gamma_b_empirical: f64,
    pub gamma_b_stderr: f64,
    pub gamma_b_z: f64,
    pub rate_b_analytic: f64,
    /// None under fading with QPSK / 16-QAM (the block estimator is biased there).
    pub rate_b_empirical: Option<f64>,
    pub rate_b_stderr: Option<f64>,
    /// Under fading (Gaussian symbols): z of the per-block rate estimate.
    pub rate_b_z: Option<f64>,
    pub gamma_e_analytic: f64,
    pub gamma_e_empirical: Option<f64>,
    pub gamma_e_stderr: Option<f64>,
    pub gamma_e_z: Option<f64>,
    pub rate_e_analytic: f64,
    pub rate_e_empirical: Option<f64>,
    pub rate_e_stderr: Option<f64>,
    pub rate_e_z: Option<f64>,
    /// 0.5 [log2(1+gamma_B) - log2(1+gamma_E)]^+ (eq. (11)). The empirical
    /// value clips a noisy estimate at 0: biased upward where the rate is near 0.
    pub rsec_analytic: f64,
    /// The paper's closed form at the designed position and receiver: what the
    /// design promised (equals rsec_analytic without impairments).
    pub rsec_ideal: f64,
    pub rsec_empirical: Option<f64>,
    /// Standard error of the signed (unclipped) estimate.
    pub rsec_stderr: Option<f64>,
    /// The signed rate 0.5 (log2(1+gamma_B) - log2(1+gamma_E)) before [.]^+, and its
    /// estimate (bias O(se^3), docs/statistics.md): the pair to compare.
    pub rsec_signed_analytic: f64,
    pub rsec_signed_empirical: Option<f64>,
    /// z of the signed difference.
    pub rsec_z: Option<f64>,
    /// Under fading with LS-estimated cancellation: E 1/(1 + gamma_LS) (eq. (I10)),
    /// Bob's mean LMMSE error on his cancelled samples, its stderr and z.
    pub mse_b_analytic: Option<f64>,
    pub mse_b_empirical: Option<f64>,
    pub mse_b_stderr: Option<f64>,
    pub mse_b_z: Option<f64>,
    /// Under Rician fading: P(block secrecy rate < target) (docs/impairments.md
    /// eq. (R6)), the symbol-weighted fraction of blocks in outage and its stderr.
    pub secrecy_outage_analytic: Option<f64>,
    pub secrecy_outage_empirical: Option<f64>,
    pub secrecy_outage_stderr: Option<f64>,
    /// Ergodic E gamma_J and E log2(1 + gamma_J).
    pub gamma_j_analytic: Option<f64>,
    pub gamma_j_empirical: Option<f64>,
    pub gamma_j_stderr: Option<f64>,
    pub gamma_j_z: Option<f64>,
    pub rate_j_analytic: Option<f64>,
    pub rate_j_empirical: Option<f64>,
    pub rate_j_stderr: Option<f64>,
    pub rate_j_z: Option<f64>,
    /// Mean of log2(1 + gamma_J(u_k)) over the drawn blocks (fading realised, noise averaged).
    pub rate_j_conditional: Option<f64>,
    pub rsec_joint_analytic: Option<f64>,
    pub rsec_joint_empirical: Option<f64>,
    pub rsec_joint_stderr: Option<f64>,
    pub rsec_joint_signed_analytic: Option<f64>,
    pub rsec_joint_signed_empirical: Option<f64>,
    pub rsec_joint_z: Option<f64>,
    pub ber_b_analytic: Option<f64>,
    pub ber_b_empirical: Option<f64>,
    pub ber_b_stderr: Option<f64>,
    pub ber_b_z: Option<f64>,
    pub ber_e_analytic: Option<f64>,
    pub ber_e_empirical: Option<f64>,
    pub ber_e_stderr: Option<f64>,
    pub ber_e_z: Option<f64>,
    /// Theory averaged over the drawn blocks' gamma_J(u_k).
    pub ber_j_analytic: Option<f64>,
    pub ber_j_empirical: Option<f64>,
    pub ber_j_stderr: Option<f64>,
    pub ber_j_z: Option<f64>,
    /// Finite-alphabet mutual information (bit/symbol) at Bob and the Eves.
    pub mi_b: Option<f64>,
    pub mi_b_stderr: Option<f64>,
    pub mi_e: Option<f64>,
    pub mi_e_stderr: Option<f64>,
    pub mi_j: Option<f64>,
    pub mi_j_stderr: Option<f64>,
    /// 0.5 [I_B - I_E]^+ and 0.5 [I_B - I_J]^+.
    pub rsec_mi: Option<f64>,
    pub rsec_mi_joint: Option<f64>,
    /// The monitors' values (`sim::monitors`): the registered ones, then the
    /// caller's, each beside its columns.
    pub monitors: Vec<MonitorValues>,
}

/// The whole run. ASRs pool the slots: stderr = sqrt(sum of per-slot variances) / N.
/// `asr_empirical` averages the clipped per-slot estimates (biased upward near 0);
/// `asr_signed_*` are the unclipped means, and `asr_z` compares those.
/// Every field except `seconds`, `ns_per_symbol`, `threads` and `config.threads`
/// depends only on (system, schedule, config without threads): bit-identical for any
/// thread count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimReport {
    pub per_slot: Vec<SlotResult>,
    /// Mean of rsec_ideal: the designed ASR (the paper's model).
    pub asr_ideal: f64,
    /// Mean of rsec_analytic: the closed form in the simulated world.
    pub asr_analytic: f64,
    /// The schedule's worst-case ASR over Eve's uncertainty disk (closed form,
    /// docs/robust-eve.md (E2)); None when the radius is 0.
    pub asr_worst_case: Option<f64>,
    pub asr_empirical: Option<f64>,
    pub asr_empirical_stderr: Option<f64>,
    /// Mean over slots of the signed rate 0.5 (log2(1+gamma_B) - log2(1+gamma_E)).
    pub asr_signed_analytic: f64,
    pub asr_signed_empirical: Option<f64>,
    pub asr_z: Option<f64>,
    pub asr_joint_eve_analytic: Option<f64>,
    /// None for QPSK / 16-QAM (docs/statistics.md "Finite alphabets").
    pub asr_joint_eve_empirical: Option<f64>,
    pub asr_joint_eve_stderr: Option<f64>,
    pub asr_joint_eve_signed_analytic: Option<f64>,
    pub asr_joint_eve_signed_empirical: Option<f64>,
    pub asr_joint_eve_z: Option<f64>,
    /// Means over slots of the secrecy-outage columns (fading only).
    pub secrecy_outage_analytic: Option<f64>,
    pub secrecy_outage_empirical: Option<f64>,
    pub secrecy_outage_stderr: Option<f64>,
    /// Finite-alphabet ASRs (mean of rsec_mi / rsec_mi_joint).
    pub asr_mi: Option<f64>,
    pub asr_mi_joint: Option<f64>,
    /// Largest |z| over gamma_B, gamma_E, E gamma_J and E log2(1+gamma_J) of all slots.
    pub max_abs_z: f64,
    /// The monitors' per-scheme values (`sim::monitors`; JSON: one key per column).
    #[serde(flatten)]
    pub monitors: MonitorSummary,
    /// Symbols simulated in total.
    pub symbols: u64,
    pub seconds: f64,
    pub ns_per_symbol: f64,
    pub threads: usize,
    /// E|g_be|^2 used (after g2g_scale).
    pub g2g_mean_gain: f64,
    pub config: SimConfig,
    /// With a precision target: the rounds, symbols and stderr reached
    /// (`sim::precision`); the estimates above are the main sample's.
    pub precision: Option<Precision>,
    /// With extra Eves (`geometry.extra_eves_xy_m`): every Eve's per-slot
    /// results and the worst Eve's (`sim::eves`); None with one Eve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eves: Option<EvesReport>,
}

fn pooled(
    rows: &[SlotResult],
    v: impl Fn(&SlotResult) -> Option<(f64, f64)>,
) -> Option<(f64, f64)> {
    let n = rows.len() as f64;
    let mut m = 0.0;
    let mut var = 0.0;
    for r in rows {
        let (x, se) = v(r)?;
        m += x;
        var += se * se;
    }
    Some((m / n, var.sqrt() / n))
}

/// Each monitor's per-scheme values from its per-slot values.
fn pool_monitors(per_slot: &[SlotResult]) -> MonitorSummary {
    let n = per_slot.first().map_or(0, |r| r.monitors.len());
    MonitorSummary(
        (0..n)
            .map(|k| {
                let slots: Vec<&MonitorValues> =
                    per_slot.iter().filter_map(|r| r.monitors.get(k)).collect();
                pool_scheme(&slots)
            })
            .collect(),
    )
}

pub(crate) fn assemble(
    per_slot: Vec<SlotResult>,
    cfg: &SimConfig,
    threads: usize,
    mean_g: f64,
    seconds: f64,
) -> SimReport {
    let n = per_slot.len() as f64;
    let asr_analytic = per_slot.iter().map(|r| r.rsec_analytic).sum::<f64>() / n;
    let asr_ideal = per_slot.iter().map(|r| r.rsec_ideal).sum::<f64>() / n;
    let signed_a = per_slot.iter().map(|r| r.rsec_signed_analytic).sum::<f64>() / n;
    let base = pooled(&per_slot, |r| Some((r.rsec_empirical?, r.rsec_stderr?)));
    let signed = pooled(&per_slot, |r| {
        Some((r.rsec_signed_empirical?, r.rsec_stderr?))
    });
    let joint = pooled(&per_slot, |r| {
        Some((r.rsec_joint_empirical?, r.rsec_joint_stderr?))
    });
    let joint_signed = pooled(&per_slot, |r| {
        Some((r.rsec_joint_signed_empirical?, r.rsec_joint_stderr?))
    });
    let joint_signed_a = pooled(&per_slot, |r| Some((r.rsec_joint_signed_analytic?, 0.0)));
    let asr_joint_a = pooled(&per_slot, |r| Some((r.rsec_joint_analytic?, 0.0))).map(|p| p.0);
    let outage_a = pooled(&per_slot, |r| Some((r.secrecy_outage_analytic?, 0.0))).map(|p| p.0);
    let outage = pooled(&per_slot, |r| {
        Some((r.secrecy_outage_empirical?, r.secrecy_outage_stderr?))
    });
    let asr_mi = pooled(&per_slot, |r| Some((r.rsec_mi?, 0.0))).map(|p| p.0);
    let asr_mi_joint = pooled(&per_slot, |r| Some((r.rsec_mi_joint?, 0.0))).map(|p| p.0);
    let max_abs_z = per_slot
        .iter()
        .flat_map(|r| {
            [
                Some(r.gamma_b_z),
                r.gamma_e_z,
                r.gamma_j_z,
                r.rate_j_z,
                r.rate_b_z,
                r.rate_e_z,
                r.mse_b_z,
            ]
        })
        .flatten()
        .fold(0.0f64, |a, z| a.max(z.abs()));
    let symbols: u64 = per_slot.iter().map(|r| r.symbols).sum();
    SimReport {
        asr_ideal,
        asr_analytic,
        asr_worst_case: None,
        asr_empirical: base.map(|p| p.0),
        asr_empirical_stderr: base.map(|p| p.1),
        asr_signed_analytic: signed_a,
        asr_signed_empirical: signed.map(|p| p.0),
        asr_z: signed.map(|p| z_score(p.0, signed_a, p.1)),
        asr_joint_eve_analytic: asr_joint_a,
        asr_joint_eve_empirical: joint.map(|p| p.0),
        asr_joint_eve_stderr: joint.map(|p| p.1),
        asr_joint_eve_signed_analytic: joint_signed_a.map(|p| p.0),
        asr_joint_eve_signed_empirical: joint_signed.map(|p| p.0),
        asr_joint_eve_z: joint_signed
            .zip(joint_signed_a)
            .map(|(p, a)| z_score(p.0, a.0, p.1)),
        secrecy_outage_analytic: outage_a,
        secrecy_outage_empirical: outage.map(|p| p.0),
        secrecy_outage_stderr: outage.map(|p| p.1),
        asr_mi,
        asr_mi_joint,
        max_abs_z,
        monitors: pool_monitors(&per_slot),
        symbols,
        seconds,
        ns_per_symbol: if symbols > 0 {
            seconds * 1e9 / symbols as f64
        } else {
            0.0
        },
        threads,
        g2g_mean_gain: mean_g,
        config: cfg.clone(),
        precision: None,
        eves: None,
        per_slot,
    }
}

/// What a precision-target run did, per scheme (reported beside the estimates).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Precision {
    /// The requested standard error of the signed ASR.
    pub target_stderr: f64,
    /// The most symbols per slot allowed (pilot and main).
    pub max_trials: u64,
    /// Rounds run: the pilot and the main sample.
    pub rounds: u32,
    /// Symbols per slot of the pilot (round 1, batches [0, B)).
    pub pilot_trials: u64,
    /// The pilot's standard error of the signed ASR (sizes the main sample only).
    pub pilot_stderr: f64,
    /// Its degrees of freedom ([`effective_dof`](super::precision::effective_dof); the margin's).
    pub pilot_dof: f64,
    /// Symbols per slot of the main sample (round 2, batches [B, 2B)).
    pub main_trials: u64,
    /// Symbols simulated in total over the slots, pilot and main.
    pub symbols: u64,
    /// The standard error reached: the main sample's, that of the reported estimate.
    pub stderr: f64,
    /// The main sample's size was cut to `max_trials` - `pilot_trials`.
    pub capped: bool,
    /// `stderr` <= `target_stderr`.
    pub reached: bool,
}

impl Precision {
    /// "reached" or "target not reached" (with the reason), for the text reports.
    pub fn verdict(&self) -> String {
        match (self.reached, self.capped) {
            (true, _) => "reached".into(),
            (false, true) => "target not reached (--max-trials)".into(),
            (false, false) => "target not reached (pilot underestimated the variance)".into(),
        }
    }
}

/// The worst Eve of one slot (the analytically worst: module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstSlot {
    /// The paper's Eve: index of the worst Eve (argmax_k of h_ae,k).
    pub eve: usize,
    /// The design's promise against the worst Eve, min_k rsec_ideal_k.
    pub rsec_ideal: f64,
    pub rsec_analytic: f64,
    pub rsec_empirical: Option<f64>,
    pub rsec_stderr: Option<f64>,
    pub rsec_signed_analytic: f64,
    pub rsec_signed_empirical: Option<f64>,
    pub rsec_z: Option<f64>,
    /// The joint Eve: index of the worst (argmax_k of E log2(1 + gamma_J,k))
    /// and her secrecy rate (None without the joint Eve).
    pub eve_joint: Option<usize>,
    pub rsec_joint_analytic: Option<f64>,
    pub rsec_joint_empirical: Option<f64>,
    pub rsec_joint_stderr: Option<f64>,
    pub rsec_joint_signed_analytic: Option<f64>,
    pub rsec_joint_signed_empirical: Option<f64>,
    pub rsec_joint_z: Option<f64>,
}

/// Several Eves' part of a report: every Eve's per-slot results and the worst.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvesReport {
    /// Every Eve's designed position (m), the scenario's Eve first: the list
    /// index is the Eve's global index (her random stream's key).
    pub positions: Vec<Point>,
    /// [k][n]: slot n against Eve k (Eve 0: the report's `per_slot`); her
    /// columns are the `gamma_e`, `rate_e`, `rsec`, joint and outage ones.
    #[serde(skip)]
    pub per_eve: Vec<Vec<SlotResult>>,
    /// Per slot, the worst Eve.
    pub worst: Vec<WorstSlot>,
    /// Means over slots of the worst Eve's secrecy rates; stderr = sqrt(sum of
    /// per-slot variances) / N, z of the signed means.
    pub asr_worst_eve_ideal: f64,
    pub asr_worst_eve_analytic: f64,
    pub asr_worst_eve_empirical: Option<f64>,
    pub asr_worst_eve_stderr: Option<f64>,
    pub asr_worst_eve_signed_analytic: f64,
    pub asr_worst_eve_signed_empirical: Option<f64>,
    pub asr_worst_eve_z: Option<f64>,
    pub asr_worst_joint_eve_analytic: Option<f64>,
    pub asr_worst_joint_eve_empirical: Option<f64>,
    pub asr_worst_joint_eve_stderr: Option<f64>,
    pub asr_worst_joint_eve_signed_analytic: Option<f64>,
    pub asr_worst_joint_eve_signed_empirical: Option<f64>,
    pub asr_worst_joint_eve_z: Option<f64>,
    /// Largest |z| over every Eve's gamma_E, E log2(1 + gamma_E), E gamma_J and
    /// E log2(1 + gamma_J) of all slots (Eve 0's are also the report's).
    pub max_abs_z: f64,
}
