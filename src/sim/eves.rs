//! Several non-colluding Eves in `simulate` (`geometry.extra_eves_xy_m`;
//! docs/statistics.md "Several Eves"): each extra Eve's world (her position per
//! slot, her links, her closed forms), her per-slot results by the same
//! reduction as the scenario's Eve, and the worst Eve of each slot.
//!
//! The worst Eve of slot n is the analytically worst one, `argmax_k` of her
//! gain h_ae,k (what the design reports, `WorstOfSeveral`; every analytic
//! rate of hers increases with it): chosen without the data, so her estimate stays unbiased beside her closed form. The max
//! over the Eves' estimates would be biased upward and is not reported.

use super::chain::eves::{EveLink, EveOut};
use super::chain::monitor::ItemOut;
use super::config::SimConfig;
use super::estimators::z_score;
use super::reduce::{SlotContext, reduce_slot};
use super::report::SlotResult;
pub(crate) use super::report::{EvesReport, WorstSlot};
use crate::model::fading::GainRule;
use crate::model::link::g2g_mean_gain;
use crate::model::{Point, Schedule, SlotLink, System, distance};
use crate::scenario::Impairments;

/// The extra Eves' simulated worlds, per Eve (global index k >= 1) and slot.
pub(crate) struct ExtraWorlds {
    /// [k - 1][n]: the system of slot n with Eve k in place of the scenario's Eve.
    pub systems: Vec<Vec<System>>,
    /// [k - 1][n]: her slot link in the simulated world.
    pub links: Vec<Vec<SlotLink>>,
    /// [k - 1][n]: the design's secrecy rate against her (the paper's model).
    pub ideal: Vec<Vec<f64>>,
}

/// The system of a slot with the UAV at `w` against an Eve designed at `e`:
/// her position, or with `eve_at_worst_point` her disk's point nearest to `w`
/// (`geometry.eve_true_xy_m` moves the scenario's Eve only).
pub(crate) fn eve_system(design: &System, imp: &Impairments, e: Point, w: Point) -> System {
    let d = System {
        eve: e,
        ..design.clone()
    };
    let imp = Impairments {
        eve_true_xy_m: None,
        ..*imp
    };
    imp.simulated_system_at(&d, w)
}

impl ExtraWorlds {
    /// The worlds of the Eves `extra` (m, `geometry.extra_eves_xy_m`).
    pub(crate) fn new(design: &System, sched: &Schedule, cfg: &SimConfig) -> Self {
        let imp = &cfg.impairments;
        let mut w = ExtraWorlds {
            systems: Vec::new(),
            links: Vec::new(),
            ideal: Vec::new(),
        };
        for &e in &cfg.extra_eves_xy_m {
            let d = System {
                eve: e,
                ..design.clone()
            };
            let systems: Vec<System> = (0..sched.len())
                .map(|n| eve_system(design, imp, e, sched.position(n)))
                .collect();
            // As `simulated_link`: the schedule's slot n in her simulated system.
            w.links.push(
                (0..sched.len())
                    .map(|n| sched.link(&systems[n], n))
                    .collect(),
            );
            w.ideal.push(
                (0..sched.len())
                    .map(|n| sched.link(&d, n).secrecy_rate())
                    .collect(),
            );
            w.systems.push(systems);
        }
        w
    }

    /// Per slot, every extra Eve's chain links (empty vectors without extra Eves).
    pub(crate) fn eve_links(&self, sched: &Schedule, cfg: &SimConfig) -> Vec<Vec<EveLink>> {
        (0..sched.len())
            .map(|n| {
                self.systems
                    .iter()
                    .enumerate()
                    .map(|(j, s)| {
                        EveLink::new(&s[n], sched, n, cfg.carrier_hz, cfg.g2g_scale, j as u64 + 1)
                    })
                    .collect()
            })
            .collect()
    }

    /// E|g_be,k|^2 of Eve k = j + 1 in slot n (after `g2g_scale`).
    fn mean_g(&self, j: usize, n: usize, cfg: &SimConfig) -> f64 {
        let s = &self.systems[j][n];
        cfg.g2g_scale * g2g_mean_gain(s.gamma0, distance(s.bob, s.eve), s.eta)
    }

    /// Slot n's results against every extra Eve, from the slot's items `it`
    /// and their extra-Eve sums `eo` (same order), by [`reduce_slot`].
    pub(crate) fn reduce_slot(
        &self,
        n: usize,
        cfg: &SimConfig,
        rule: Option<&GainRule>,
        target_rate: f64,
        it: &[ItemOut],
        eo: &[Vec<EveOut>],
    ) -> Vec<SlotResult> {
        (0..self.systems.len())
            .map(|j| {
                let items: Vec<ItemOut> = it.iter().zip(eo).map(|(o, e)| e[j].item(o)).collect();
                let ctx = SlotContext {
                    link: &self.links[j][n],
                    mean_g: self.mean_g(j, n, cfg),
                    rule,
                    target_rate,
                };
                let mut r = reduce_slot(n, &ctx, cfg, &items);
                r.rsec_ideal = self.ideal[j][n];
                r
            })
            .collect()
    }
}

/// The lowest index of the largest value (None if any is None).
fn argmax(v: impl Iterator<Item = Option<f64>>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, x) in v.enumerate() {
        let x = x?;
        if best.is_none_or(|b| x > b.1) {
            best = Some((k, x));
        }
    }
    best.map(|b| b.0)
}

/// The worst Eve of slot n over `per_eve` ([k][n]): the paper's Eve `k`
/// (the design's rule), the joint Eve by her analytic rate.
fn worst_slot(per_eve: &[Vec<SlotResult>], n: usize, k: usize) -> WorstSlot {
    let rows: Vec<&SlotResult> = per_eve.iter().map(|r| &r[n]).collect();
    let kj = argmax(rows.iter().map(|r| r.rate_j_analytic));
    let (w, j) = (rows[k], kj.map(|kj| rows[kj]));
    WorstSlot {
        eve: k,
        rsec_ideal: rows
            .iter()
            .map(|r| r.rsec_ideal)
            .fold(f64::INFINITY, f64::min),
        rsec_analytic: w.rsec_analytic,
        rsec_empirical: w.rsec_empirical,
        rsec_stderr: w.rsec_stderr,
        rsec_signed_analytic: w.rsec_signed_analytic,
        rsec_signed_empirical: w.rsec_signed_empirical,
        rsec_z: w.rsec_z,
        eve_joint: kj,
        rsec_joint_analytic: j.and_then(|r| r.rsec_joint_analytic),
        rsec_joint_empirical: j.and_then(|r| r.rsec_joint_empirical),
        rsec_joint_stderr: j.and_then(|r| r.rsec_joint_stderr),
        rsec_joint_signed_analytic: j.and_then(|r| r.rsec_joint_signed_analytic),
        rsec_joint_signed_empirical: j.and_then(|r| r.rsec_joint_signed_empirical),
        rsec_joint_z: j.and_then(|r| r.rsec_joint_z),
    }
}

/// Mean over slots of `v` and sqrt(sum of variances) / N (None if a slot has none).
fn pooled(w: &[WorstSlot], v: impl Fn(&WorstSlot) -> Option<(f64, f64)>) -> Option<(f64, f64)> {
    let n = w.len().max(1) as f64;
    let (mut m, mut var) = (0.0, 0.0);
    for s in w {
        let (x, se) = v(s)?;
        m += x;
        var += se * se;
    }
    Some((m / n, var.sqrt() / n))
}

/// The index of the worst Eve of slot n: the largest gain h_ae,k in the
/// simulated world (`eve0` the scenario's Eve's links), ties to the lowest
/// index: `WorstOfSeveral::worst_index`'s rule (her SINR and every rate of
/// hers increase with h_ae whatever the powers).
pub(crate) fn worst_by_gain(eve0: &[SlotLink], w: &ExtraWorlds, n: usize) -> usize {
    let gains = std::iter::once(eve0[n].h_ae()).chain(w.links.iter().map(|l| l[n].h_ae()));
    argmax(gains.map(Some)).unwrap_or(0)
}

/// The report's several-Eves part: `eve0` the scenario's Eve's rows, `extra`
/// the extra Eves' ([k - 1][n]), `positions` every Eve's (the scenario's
/// first), `worst` each slot's worst Eve ([`worst_by_gain`]).
pub(crate) fn eves_report(
    eve0: &[SlotResult],
    extra: Vec<Vec<SlotResult>>,
    positions: Vec<Point>,
    worst: &[usize],
) -> EvesReport {
    let mut per_eve = vec![eve0.to_vec()];
    per_eve.extend(extra);
    let worst: Vec<WorstSlot> = (0..eve0.len())
        .map(|n| worst_slot(&per_eve, n, worst[n]))
        .collect();
    let mean =
        |f: fn(&WorstSlot) -> f64| pooled(&worst, |s| Some((f(s), 0.0))).map_or(0.0, |p| p.0);
    let signed_a = mean(|s| s.rsec_signed_analytic);
    let base = pooled(&worst, |s| Some((s.rsec_empirical?, s.rsec_stderr?)));
    let signed = pooled(&worst, |s| Some((s.rsec_signed_empirical?, s.rsec_stderr?)));
    let ja = pooled(&worst, |s| Some((s.rsec_joint_analytic?, 0.0)));
    let jsa = pooled(&worst, |s| Some((s.rsec_joint_signed_analytic?, 0.0)));
    let joint = pooled(&worst, |s| {
        Some((s.rsec_joint_empirical?, s.rsec_joint_stderr?))
    });
    let jsigned = pooled(&worst, |s| {
        Some((s.rsec_joint_signed_empirical?, s.rsec_joint_stderr?))
    });
    let max_abs_z = per_eve
        .iter()
        .flatten()
        .flat_map(|r| [r.gamma_e_z, r.rate_e_z, r.gamma_j_z, r.rate_j_z])
        .flatten()
        .fold(0.0f64, |a, z| a.max(z.abs()));
    EvesReport {
        positions,
        asr_worst_eve_ideal: mean(|s| s.rsec_ideal),
        asr_worst_eve_analytic: mean(|s| s.rsec_analytic),
        asr_worst_eve_empirical: base.map(|p| p.0),
        asr_worst_eve_stderr: base.map(|p| p.1),
        asr_worst_eve_signed_analytic: signed_a,
        asr_worst_eve_signed_empirical: signed.map(|p| p.0),
        asr_worst_eve_z: signed.map(|p| z_score(p.0, signed_a, p.1)),
        asr_worst_joint_eve_analytic: ja.map(|p| p.0),
        asr_worst_joint_eve_empirical: joint.map(|p| p.0),
        asr_worst_joint_eve_stderr: joint.map(|p| p.1),
        asr_worst_joint_eve_signed_analytic: jsa.map(|p| p.0),
        asr_worst_joint_eve_signed_empirical: jsigned.map(|p| p.0),
        asr_worst_joint_eve_z: jsigned.zip(jsa).map(|(p, a)| z_score(p.0, a.0, p.1)),
        max_abs_z,
        per_eve,
        worst,
    }
}

/// One per-Eve or worst-Eve per-slot column: name, unit, meaning, accessor.
pub(crate) type EveColumn<T> = (
    &'static str,
    &'static str,
    &'static str,
    fn(&T) -> Option<f64>,
);

const B: &str = "bit/s/Hz";

/// Every Eve's per-slot columns (HDF5 `montecarlo/eves/<name>` of shape
/// [eve, slot], JSON `eves.per_eve[k].<name>`; docs/hdf5-layout.md "Several Eves").
#[rustfmt::skip]
pub const EVE_COLUMNS: &[EveColumn<SlotResult>] = &[
    ("silent_eve", "1", "1 where sqrt(Pa h_ae,k alpha) = 0", |s| Some(f64::from(u8::from(s.silent_eve)))),
    ("gamma_e_analytic", "1", "her gamma_E,k (eq. 10 at her position; under fading E gamma_E,k)", |s| Some(s.gamma_e_analytic)),
    ("gamma_e_empirical", "1", "regression estimate of gamma_E,k", |s| s.gamma_e_empirical),
    ("gamma_e_stderr", "1", "its batch-means standard error", |s| s.gamma_e_stderr),
    ("gamma_e_z", "1", "its z-score", |s| s.gamma_e_z),
    ("rate_e_analytic", B, "log2(1 + gamma_E,k); under fading E log2(1 + gamma_E,k)", |s| Some(s.rate_e_analytic)),
    ("rate_e_empirical", B, "its estimate (as rate_e_empirical of the scenario's Eve)", |s| s.rate_e_empirical),
    ("rate_e_stderr", B, "its standard error", |s| s.rate_e_stderr),
    ("rate_e_z", "1", "its z-score (fading only)", |s| s.rate_e_z),
    ("rsec_ideal", B, "the design's secrecy rate against her (the paper's model)", |s| Some(s.rsec_ideal)),
    ("rsec_analytic", B, "0.5 [log2(1+gamma_B) - log2(1+gamma_E,k)]^+ in the simulated world", |s| Some(s.rsec_analytic)),
    ("rsec_empirical", B, "its estimate clipped at 0", |s| s.rsec_empirical),
    ("rsec_stderr", B, "standard error of the signed estimate", |s| s.rsec_stderr),
    ("rsec_signed_analytic", B, "the secrecy rate against her before [.]^+", |s| Some(s.rsec_signed_analytic)),
    ("rsec_signed_empirical", B, "its estimate", |s| s.rsec_signed_empirical),
    ("rsec_z", "1", "z-score of the signed rate", |s| s.rsec_z),
    ("gamma_joint_analytic", "1", "the joint Eve at her position: E gamma_J,k", |s| s.gamma_j_analytic),
    ("gamma_joint_empirical", "1", "its per-block MSE estimate (Gaussian symbols)", |s| s.gamma_j_empirical),
    ("gamma_joint_stderr", "1", "its standard error", |s| s.gamma_j_stderr),
    ("gamma_joint_z", "1", "its z-score", |s| s.gamma_j_z),
    ("rate_joint_analytic", B, "E log2(1 + gamma_J,k)", |s| s.rate_j_analytic),
    ("rate_joint_empirical", B, "its per-block estimate (Gaussian symbols)", |s| s.rate_j_empirical),
    ("rate_joint_stderr", B, "its standard error", |s| s.rate_j_stderr),
    ("rate_joint_z", "1", "its z-score", |s| s.rate_j_z),
    ("rsec_joint_analytic", B, "the secrecy rate against her joint Eve, clipped", |s| s.rsec_joint_analytic),
    ("rsec_joint_empirical", B, "its estimate clipped at 0", |s| s.rsec_joint_empirical),
    ("rsec_joint_stderr", B, "standard error of the signed estimate", |s| s.rsec_joint_stderr),
    ("rsec_joint_signed_analytic", B, "before [.]^+", |s| s.rsec_joint_signed_analytic),
    ("rsec_joint_signed_empirical", B, "its estimate", |s| s.rsec_joint_signed_empirical),
    ("rsec_joint_z", "1", "z-score of the signed rate", |s| s.rsec_joint_z),
    ("secrecy_outage_analytic", "1", "P(block secrecy rate against her < target) (fading only)", |s| s.secrecy_outage_analytic),
    ("secrecy_outage_empirical", "1", "the fraction of blocks in outage against her", |s| s.secrecy_outage_empirical),
    ("secrecy_outage_stderr", "1", "its standard error", |s| s.secrecy_outage_stderr),
];

/// The worst Eve's per-slot columns (HDF5 `montecarlo/eves/worst_<name>`,
/// JSON `eves.worst[n].<name>`).
#[rustfmt::skip]
pub const WORST_COLUMNS: &[EveColumn<WorstSlot>] = &[
    ("eve", "1", "index of the analytically worst Eve (argmax_k h_ae,k, the design's rule; 0 = the scenario's)", |s| Some(s.eve as f64)),
    ("rsec_ideal", B, "the design's promise min_k rsec_ideal_k = (C_B - max_k C_Ek)^+", |s| Some(s.rsec_ideal)),
    ("rsec_analytic", B, "the worst Eve's rsec_analytic", |s| Some(s.rsec_analytic)),
    ("rsec_empirical", B, "her rsec_empirical (clipped)", |s| s.rsec_empirical),
    ("rsec_stderr", B, "her rsec_stderr", |s| s.rsec_stderr),
    ("rsec_signed_analytic", B, "her signed rate", |s| Some(s.rsec_signed_analytic)),
    ("rsec_signed_empirical", B, "its estimate (unbiased beside it: the Eve is chosen analytically)", |s| s.rsec_signed_empirical),
    ("rsec_z", "1", "its z-score", |s| s.rsec_z),
    ("eve_joint", "1", "index of the analytically worst joint Eve (argmax_k rate_joint_analytic)", |s| s.eve_joint.map(|k| k as f64)),
    ("rsec_joint_analytic", B, "the worst joint Eve's rsec_joint_analytic", |s| s.rsec_joint_analytic),
    ("rsec_joint_empirical", B, "its estimate (clipped)", |s| s.rsec_joint_empirical),
    ("rsec_joint_stderr", B, "its standard error", |s| s.rsec_joint_stderr),
    ("rsec_joint_signed_analytic", B, "her signed rate", |s| s.rsec_joint_signed_analytic),
    ("rsec_joint_signed_empirical", B, "its estimate", |s| s.rsec_joint_signed_empirical),
    ("rsec_joint_z", "1", "its z-score", |s| s.rsec_joint_z),
];

/// The run's worst-Eve summaries (HDF5 attributes of `montecarlo/eves`, JSON `eves.<name>`).
#[rustfmt::skip]
pub const SUMMARY_COLUMNS: &[EveColumn<EvesReport>] = &[
    ("asr_worst_eve_ideal", B, "mean over slots of worst rsec_ideal: the design's ASR against the worst Eve (WorstOfSeveral)", |r| Some(r.asr_worst_eve_ideal)),
    ("asr_worst_eve_analytic", B, "mean of the worst Eve's rsec_analytic (simulated world)", |r| Some(r.asr_worst_eve_analytic)),
    ("asr_worst_eve_empirical", B, "mean of her clipped estimates (biased upward near 0)", |r| r.asr_worst_eve_empirical),
    ("asr_worst_eve_stderr", B, "sqrt(sum of per-slot variances) / N", |r| r.asr_worst_eve_stderr),
    ("asr_worst_eve_signed_analytic", B, "mean of her signed rates", |r| Some(r.asr_worst_eve_signed_analytic)),
    ("asr_worst_eve_signed_empirical", B, "its estimate", |r| r.asr_worst_eve_signed_empirical),
    ("asr_worst_eve_z", "1", "z of the signed means", |r| r.asr_worst_eve_z),
    ("asr_worst_joint_eve_analytic", B, "the same against the worst joint Eve", |r| r.asr_worst_joint_eve_analytic),
    ("asr_worst_joint_eve_empirical", B, "its clipped estimate", |r| r.asr_worst_joint_eve_empirical),
    ("asr_worst_joint_eve_stderr", B, "its standard error", |r| r.asr_worst_joint_eve_stderr),
    ("asr_worst_joint_eve_signed_analytic", B, "signed", |r| r.asr_worst_joint_eve_signed_analytic),
    ("asr_worst_joint_eve_signed_empirical", B, "its estimate", |r| r.asr_worst_joint_eve_signed_empirical),
    ("asr_worst_joint_eve_z", "1", "z of the signed means", |r| r.asr_worst_joint_eve_z),
    ("max_abs_z", "1", "largest |z| over every Eve's gamma_E, rate_E, gamma_J, rate_J", |r| Some(r.max_abs_z)),
];
