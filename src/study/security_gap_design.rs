//! The security gap's thresholds and the design it is read against
//! (docs/security-gap.md): the reliability threshold (BLER <= eps), the
//! security threshold (secret-bit BER >= 0.5 - delta_s), the gap between them,
//! the designed slots' SINRs and the code of a typical designed slot.

use super::designs::Design;
use super::security_gap::{GapCode, GapPoint, GapSettings, measure_curve};
use crate::error::{Error, Result};
use crate::model::System;
use crate::model::eve::EveSpec;
use crate::model::fbl::{FblTargets, codeword_rate, redundancy_rate};
use crate::model::mcs::packet_bits;
use crate::sim::coded::check_coded_blocklength;
use serde::Serialize;

/// x (dB) where the piecewise-linear curve through (x0, y0), (x1, y1) meets y.
fn cross(x0: f64, y0: f64, x1: f64, y1: f64, y: f64) -> f64 {
    if y1 == y0 {
        return x0;
    }
    x0 + (y - y0) / (y1 - y0) * (x1 - x0)
}

/// The smallest SINR (dB) where the decreasing curve `bler` first falls to <=
/// `eps`, interpolated between the grid points around the crossing (in
/// log10 BLER when both are > 0, else linearly); None when no grid point meets
/// eps or the first one already does (the crossing is not bracketed).
pub fn reliability_threshold(x: &[f64], bler: &[f64], eps: f64) -> Option<f64> {
    let j = bler.iter().position(|&b| b <= eps)?;
    if j == 0 {
        return None;
    }
    let (b0, b1) = (bler[j - 1], bler[j]);
    Some(if b0 > 0.0 && b1 > 0.0 {
        cross(x[j - 1], b0.log10(), x[j], b1.log10(), eps.log10())
    } else {
        cross(x[j - 1], b0, x[j], b1, eps)
    })
}

/// The largest SINR (dB) where the secret-bit BER is still >= `target` = 0.5 -
/// delta_s: at the last grid point at or above the target followed by one
/// below it, interpolated linearly; None when the first point is already below
/// or every point is at or above it (not bracketed).
pub fn security_threshold(x: &[f64], ber: &[f64], target: f64) -> Option<f64> {
    let j = ber.iter().position(|&b| b < target)?;
    if j == 0 {
        return None;
    }
    Some(cross(x[j - 1], ber[j - 1], x[j], ber[j], target))
}

/// A designed slot of the schedule, where it sits on the curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct DesignedSlot {
    pub slot: usize,
    pub sinr_bob_db: f64,
    pub sinr_eve_db: f64,
    /// The slot's MCS at backoff 0 (None: silent).
    pub mcs_index: Option<u8>,
    pub secret_bits: u64,
    /// The slot uses exactly the code under test (same MCS and coset bits).
    pub same_code: bool,
}

/// Every slot of design `d` at blocklength `t.blocklength`: its designed
/// SINRs (the design's Eve model, radius `r`) and its packet at backoff 0.
pub(crate) fn designed_slots(
    sys: &System,
    d: &Design,
    t: &FblTargets,
    r: f64,
    qm: Option<u8>,
) -> Vec<(DesignedSlot, Option<GapCode>)> {
    let s = d.scheme.system(sys);
    let eve = d.scheme.eve_model(&EveSpec::single(sys, r));
    let n = t.blocklength as u64;
    (0..d.schedule.len())
        .map(|k| {
            let l = eve.slot_link(&d.schedule, &s, k);
            let (gb, ge) = (l.sinr_bob(), l.sinr_eve());
            let p = packet_bits(codeword_rate(gb, t), redundancy_rate(ge, t), n, qm);
            let code = p.map(|p| GapCode {
                mcs_index: p.mcs.index,
                qm: p.mcs.qm,
                code_rate_x1024: p.mcs.rate_x1024(),
                blocklength: n,
                info_bits: p.info,
                random_bits: p.random,
                secret_bits: p.secret,
                coded_bits: p.coded,
            });
            let db = |g: f64| 10.0 * g.max(1e-300).log10();
            let slot = DesignedSlot {
                slot: k,
                sinr_bob_db: db(gb),
                sinr_eve_db: db(ge),
                mcs_index: p.map(|p| p.mcs.index),
                secret_bits: p.map_or(0, |p| p.secret),
                same_code: false,
            };
            (slot, code)
        })
        .collect()
}

/// The typical sending slot: the median by Bob's designed SINR (equivalently
/// by C_B) of the slots that send, the lower one of the two middle slots when
/// their number is even; None when no slot sends.
pub(crate) fn typical_slot(slots: &[(DesignedSlot, Option<GapCode>)]) -> Option<usize> {
    let mut sending: Vec<&DesignedSlot> = slots
        .iter()
        .filter(|(_, c)| c.is_some())
        .map(|(s, _)| s)
        .collect();
    if sending.is_empty() {
        return None;
    }
    sending.sort_by(|a, b| {
        a.sinr_bob_db
            .total_cmp(&b.sinr_bob_db)
            .then(a.slot.cmp(&b.slot))
    });
    Some(sending[(sending.len() - 1) / 2].slot)
}

/// The code of design `d`'s typical slot (an input error naming `field` when
/// no slot sends).
pub(crate) fn typical_code(
    slots: &[(DesignedSlot, Option<GapCode>)],
    field: &str,
) -> Result<(usize, GapCode)> {
    let k = typical_slot(slots).ok_or_else(|| {
        Error::input(
            field,
            "no slot of the design sends a packet at this blocklength; allowed: a design with a sending slot (or give --mcs)",
        )
    })?;
    let code = slots[k]
        .1
        .ok_or_else(|| Error::internal("the typical slot has no code"))?;
    check_coded_blocklength(code.blocklength, None)?;
    Ok((k, code))
}

/// The result of a security-gap study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct GapReport {
    pub settings: GapSettings,
    /// The design slot whose code is measured (None: --mcs given).
    pub typical_slot: Option<usize>,
    pub points: Vec<GapPoint>,
    pub reliability_threshold_db: Option<f64>,
    /// The reliability threshold read on the pointwise 95 % bounds of the BLER
    /// (lower bound curve, upper bound curve).
    pub reliability_threshold_bounds_db: [Option<f64>; 2],
    pub security_threshold_db: Option<f64>,
    /// The security threshold on the pointwise 95 % bounds of the BER.
    pub security_threshold_bounds_db: [Option<f64>; 2],
    /// Reliability minus security threshold (dB).
    pub security_gap_db: Option<f64>,
    pub designed_slots: Vec<DesignedSlot>,
}

/// Measure the curve of `s` and read its thresholds; `slots` are the design's
/// (marked `same_code` where the slot's code is `s.code`).
pub(crate) fn security_gap(
    s: &GapSettings,
    typical: Option<usize>,
    mut slots: Vec<DesignedSlot>,
    codes: &[Option<GapCode>],
) -> Result<GapReport> {
    let points = measure_curve(s)?;
    let x: Vec<f64> = points.iter().map(|p| p.sinr_db).collect();
    let col = |f: &dyn Fn(&GapPoint) -> f64| points.iter().map(f).collect::<Vec<f64>>();
    let eps = s.epsilon;
    let target = 0.5 - s.delta_s;
    let rel = reliability_threshold(&x, &col(&|p| p.bler), eps);
    let sec = security_threshold(&x, &col(&|p| p.ber), target);
    for (sl, c) in slots.iter_mut().zip(codes) {
        sl.same_code = c.is_some_and(|c| c == s.code);
    }
    Ok(GapReport {
        settings: s.clone(),
        typical_slot: typical,
        reliability_threshold_db: rel,
        reliability_threshold_bounds_db: [
            reliability_threshold(&x, &col(&|p| p.bler_ci95[0]), eps),
            reliability_threshold(&x, &col(&|p| p.bler_ci95[1]), eps),
        ],
        security_threshold_db: sec,
        security_threshold_bounds_db: [
            security_threshold(&x, &col(&|p| p.ber_ci95[0]), target),
            security_threshold(&x, &col(&|p| p.ber_ci95[1]), target),
        ],
        security_gap_db: rel.zip(sec).map(|(a, b)| a - b),
        points,
        designed_slots: slots,
    })
}
