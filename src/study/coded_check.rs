//! `validate --code nr-ldpc`: the coded chain's independent check
//! (docs/coded-sim.md section 7). Every design's packets are sent with the
//! hard-decision tally on; each (scheme, slot, receiver) with counted bits is
//! one test, rejected when Bernstein's bound on its deviation is below
//! alpha / K (K tests): the family-wise false-alarm probability is <= alpha.

use super::coded::simulate_coded_designs;
use super::designs::Design;
use crate::error::Result;
use crate::model::System;
use crate::model::fbl::FblTargets;
use crate::sim::SimConfig;
use crate::sim::coded::{CodedConfig, CodedReport, MAX_PACKETS};
use serde::Serialize;

/// Family-wise false-alarm probability of the coded check.
pub(crate) const CODED_CHECK_ALPHA: f64 = 1e-3;

/// The receivers of a tally, in its order.
pub(crate) const RECEIVERS: [&str; 3] = ["bob", "eve", "joint_eve"];

/// One rejected (or the most extreme) test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct CodedCheckTest {
    pub scheme: String,
    pub slot: usize,
    pub receiver: &'static str,
    pub bits: u64,
    pub errors: u64,
    pub expected_errors: f64,
    pub z: f64,
    pub p_bound: f64,
}

/// The coded check's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct CodedCheck {
    pub pass: bool,
    pub alpha: f64,
    /// K: tests (scheme, slot, receiver with counted bits).
    pub tests: usize,
    /// Every test's rejection threshold on the bound: alpha / K.
    pub threshold: f64,
    pub max_abs_z: f64,
    /// The test with the smallest bound.
    pub most_extreme: Option<CodedCheckTest>,
    pub rejected: Vec<CodedCheckTest>,
    pub packets: u64,
}

/// Run every design's coded packets with the tally on and decide.
pub(crate) fn coded_check(
    sys: &System,
    designs: &[Design],
    cfg: &SimConfig,
    coded: &CodedConfig,
    t: &FblTargets,
    r: f64,
) -> Result<CodedCheck> {
    // Every slot runs to max_packets (no stop on errors): the number of terms
    // is then fixed, independent of the noises (docs/coded-sim.md (V2)).
    let c = CodedConfig {
        hard_check: true,
        max_block_errors: MAX_PACKETS,
        ..*coded
    };
    let reports = simulate_coded_designs(sys, designs, cfg, &c, t, r)?;
    let names: Vec<&str> = designs.iter().map(|d| d.scheme.name()).collect();
    Ok(decide(&names, &reports, CODED_CHECK_ALPHA))
}

/// The verdict over the tallies of `reports` at family-wise level `alpha`
/// (docs/coded-sim.md (V3)).
pub(crate) fn decide(names: &[&str], reports: &[CodedReport], alpha: f64) -> CodedCheck {
    let mut all = Vec::new();
    for (name, rep) in names.iter().zip(reports) {
        for (k, s) in rep.per_slot.iter().enumerate() {
            let (Some(tallies), Some(qm)) = (s.hard_check, s.qm) else {
                continue;
            };
            // One term: the bit errors of one dimension of one symbol, within Q_m / 2 of its mean.
            let range = f64::from(qm) / 2.0;
            for (rx, h) in RECEIVERS.iter().zip(tallies) {
                if h.bits == 0 {
                    continue;
                }
                all.push(CodedCheckTest {
                    scheme: name.to_string(),
                    slot: k,
                    receiver: rx,
                    bits: h.bits,
                    errors: h.errors,
                    expected_errors: h.mean,
                    z: h.z().clamp(-1e300, 1e300),
                    p_bound: h.p_bound(range),
                });
            }
        }
    }
    let tests = all.len();
    let threshold = alpha / tests.max(1) as f64;
    let max_abs_z = all.iter().map(|x| x.z.abs()).fold(0.0, f64::max);
    let most_extreme = all
        .iter()
        .min_by(|a, b| a.p_bound.total_cmp(&b.p_bound))
        .cloned();
    let rejected: Vec<CodedCheckTest> = all.into_iter().filter(|x| x.p_bound < threshold).collect();
    CodedCheck {
        pass: rejected.is_empty(),
        alpha,
        tests,
        threshold,
        max_abs_z,
        most_extreme,
        rejected,
        packets: reports.iter().map(|r| r.packets).sum(),
    }
}
