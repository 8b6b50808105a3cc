//! The coded-packet study (docs/coded-sim.md): every design's packets through
//! the chain, and the smallest backoff on a 0.25 dB grid at which Bob's mean
//! block error rate meets fbl.epsilon.

use super::designs::Design;
use crate::error::Result;
use crate::model::System;
use crate::model::eve::EveSpec;
use crate::model::fbl::FblTargets;
use crate::sim::SimConfig;
use crate::sim::coded::{CodedConfig, CodedReport, MAX_BACKOFF_DB, simulate_coded};
use crate::sim::rng::scheme_stream;

/// Step of the backoff search (dB).
pub(crate) const BACKOFF_STEP_DB: f64 = 0.25;

/// Each design's coded packets, its streams keyed by its scheme's name (as the
/// symbol-level Monte Carlo), Eve's model that of the design (radius `r` m).
pub(crate) fn simulate_coded_designs(
    sys: &System,
    designs: &[Design],
    cfg: &SimConfig,
    coded: &CodedConfig,
    t: &FblTargets,
    r: f64,
) -> Result<Vec<CodedReport>> {
    coded.check()?;
    designs
        .iter()
        .map(|d| coded_design(sys, d, cfg, coded, t, r))
        .collect()
}

fn coded_design(
    sys: &System,
    d: &Design,
    cfg: &SimConfig,
    coded: &CodedConfig,
    t: &FblTargets,
    r: f64,
) -> Result<CodedReport> {
    let c = SimConfig {
        stream: scheme_stream(d.scheme.name()),
        ..cfg.clone()
    };
    let eve = d.scheme.eve_model(&EveSpec::single(sys, r));
    simulate_coded(&d.scheme.system(sys), &d.schedule, &*eve, &c, coded, t)
}

/// The smallest backoff b = 0, 0.25, 0.5, .. dB (up to the largest allowed)
/// with Bob's mean BLER over the sending slots <= eps, with its report; None
/// when no grid point meets it. A backoff silencing every slot meets it
/// vacuously and is reported as such (its `bler_bob` is None).
pub(crate) fn backoff_meeting_epsilon(
    sys: &System,
    d: &Design,
    cfg: &SimConfig,
    coded: &CodedConfig,
    t: &FblTargets,
    r: f64,
) -> Result<Option<CodedReport>> {
    let steps = (MAX_BACKOFF_DB / BACKOFF_STEP_DB).round() as u32;
    for i in 0..=steps {
        let c = CodedConfig {
            backoff_db: i as f64 * BACKOFF_STEP_DB,
            ..*coded
        };
        let rep = coded_design(sys, d, cfg, &c, t, r)?;
        if rep.bler_bob.is_none_or(|b| b <= t.epsilon) {
            return Ok(Some(rep));
        }
    }
    Ok(None)
}
