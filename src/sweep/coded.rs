//! Coded packets in a sweep (docs/coded-sim.md section 6): with `coding.code =
//! "nr-ldpc"` every point's designs send coded packets through the point's
//! simulated world against both Eves, streams keyed by the global point and
//! the scheme's name (`sweep_stream`), so shards and thread counts give the
//! same numbers.

use super::Grid;
use crate::error::{Error, Result};
use crate::model::System;
use crate::scenario::Scenario;
use crate::sim::coded::check_coded_blocklength;
use crate::sim::coded::simulate_coded;
use crate::sim::rng::sweep_stream;
use crate::sim::{EveMode, SimConfig};
use crate::solver::Solution;

/// Coded summary of one (grid point, scheme); means over the sending slots
/// are 0 when no slot sends (then `packets` is 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepCoded {
    pub ast_coded: f64,
    pub bler_bob: f64,
    pub ber_eve: f64,
    pub ber_joint_eve: f64,
    pub packets: u64,
    pub silent_slots: u64,
}

/// Whether a sweep from `base` reports coded packets (`coding.code` is not
/// sweepable: the base decides).
pub(crate) fn sweep_has_coded(base: &Scenario, _grid: &Grid) -> bool {
    base.coding.enabled()
}

/// The coded summaries of `sols` at global point `k` of scenario `sc` (None
/// without a code); an input error (K or E out of the code's range at this
/// point) is the caller's skip.
pub(crate) fn point_coded(
    k: usize,
    sc: &Scenario,
    sys: &System,
    sols: &[Solution],
) -> Result<Option<Vec<SweepCoded>>> {
    if !sc.coding.enabled() {
        return Ok(None);
    }
    let coded = sc.coding.config()?;
    let Some(t) = sc.fbl.targets() else {
        return Err(Error::input(
            "coding.code, fbl.blocklength",
            "coded packets need a blocklength: give fbl.blocklength (--blocklength N)",
        ));
    };
    check_coded_blocklength(t.blocklength as u64, coded.qm)?;
    sols.iter()
        .map(|s| {
            let cfg = SimConfig {
                stream: sweep_stream(k as u64, s.scheme.name()),
                eve: EveMode::Both,
                threads: None,
                ..SimConfig::from_scenario(sc)
            };
            let r = simulate_coded(
                &s.scheme.system(sys),
                &s.schedule,
                &*s.eve,
                &cfg,
                &coded,
                &t,
            )?;
            Ok(SweepCoded {
                ast_coded: r.ast_coded,
                bler_bob: r.bler_bob.unwrap_or(0.0),
                ber_eve: r.ber_eve.unwrap_or(0.0),
                ber_joint_eve: r.ber_joint_eve.unwrap_or(0.0),
                packets: r.packets,
                silent_slots: r.silent_slots as u64,
            })
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// Before any work: with a code, every blocklength of the sweep (the base's
/// and each `fbl.blocklength` axis value) keeps K within one code block at the
/// highest MCS allowed (the error names `fbl.blocklength` or the axis).
pub(crate) fn check_sweep_coded(base: &Scenario, axes: &[super::Axis]) -> Result<()> {
    if !base.coding.enabled() {
        return Ok(());
    }
    let qm = base.coding.config()?.qm;
    if let Some(n) = base.fbl.blocklength {
        check_coded_blocklength(n, qm)?;
    }
    for a in axes.iter().filter(|a| a.field == "fbl.blocklength") {
        for &v in &a.values {
            check_coded_blocklength(v as u64, qm).map_err(|e| match e {
                Error::Input { message, .. } => {
                    Error::input(format!("{} (fbl.blocklength)", a.flag), message)
                }
                e => e,
            })?;
        }
    }
    Ok(())
}
