//! The joint Eve's secrecy loss against the G2G path-loss exponent eta.

use super::designs::Design;
use crate::model::System;
use crate::sim::{SimReport, joint_eve_asr};

/// The joint Eve's analytic secrecy loss (baseline ASR - joint-Eve ASR) on an
/// eta grid, one column per scheme, and the Monte-Carlo loss at the scenario's eta.
#[derive(Debug, Clone, PartialEq)]
pub struct JointEveCurve {
    pub eta: Vec<f64>,
    pub schemes: Vec<&'static str>,
    /// Row-major [eta][scheme].
    pub loss: Vec<f64>,
    pub eta_mc: f64,
    /// Per scheme: (loss, stderr) from the Monte Carlo, when both Eves were simulated.
    pub loss_mc: Option<Vec<(f64, f64)>>,
}

/// The eta grid of the curve: 2.1 to 5.1 in steps of 0.1.
pub fn eta_grid() -> Vec<f64> {
    (0..=30).map(|k| 2.1 + 0.1 * k as f64).collect()
}

/// The curve of `designs` on [`eta_grid`]: the analytic loss clipped at 0
/// (docs/joint-eve.md), and the Monte-Carlo loss of `reports` at the
/// scenario's eta with the conservative standard error sqrt(se_b^2 + se_j^2)
/// (the two estimates share the symbols).
pub fn joint_eve_curve(sys: &System, designs: &[Design], reports: &[SimReport]) -> JointEveCurve {
    let eta = eta_grid();
    let mut loss = Vec::new();
    for &e in &eta {
        let s = System {
            eta: e,
            ..sys.clone()
        };
        for d in designs {
            let ss = d.scheme.system(&s);
            loss.push((d.schedule.asr(&ss) - joint_eve_asr(&ss, &d.schedule)).max(0.0));
        }
    }
    let loss_mc: Option<Vec<(f64, f64)>> = reports
        .iter()
        .map(|r| {
            let (b, j) = (r.asr_empirical?, r.asr_joint_eve_empirical?);
            let (sb, sj) = (r.asr_empirical_stderr?, r.asr_joint_eve_stderr?);
            Some((b - j, sb.hypot(sj)))
        })
        .collect();
    JointEveCurve {
        eta,
        schemes: designs.iter().map(|d| d.scheme.name()).collect(),
        loss,
        eta_mc: sys.eta,
        loss_mc,
    }
}
