//! The security gap of a packet code (docs/security-gap.md; Klinc et al. 2011,
//! "LDPC codes for the Gaussian wiretap channel"): one 5G NR LDPC code of the
//! coded chain (its MCS, K, the coset and secret bits of docs/coded-sim.md
//! section 1, the chain's encoder, 38.211 QAM, exact LLRs and decoder) on a
//! constant-SINR AWGN test channel r = s + w, w ~ CN(0, 1/SINR), per SINR of
//! a grid: the block error rate and the bit error rate on the secret bits of a
//! receiver at that SINR. Bob's and Eve's curves are this one curve read at
//! their SINRs.

use crate::error::{Error, Result};
use crate::model::mcs::{MCS_TABLE_256QAM, Mcs};
use crate::sim::chain::source::cn;
use crate::sim::coded::BATCH_PACKETS;
use crate::sim::coded::code::PacketCode;
use crate::sim::coded::packet::draw_bits;
use crate::sim::coded::stats::{Z95, wilson_interval};
use crate::sim::qam::NrQam;
use crate::sim::rng::{fnv1a64, item_rng};
use rayon::prelude::*;
use serde::Serialize;

/// Largest grid of SINRs accepted.
pub(crate) const MAX_GRID_POINTS: usize = 1000;
/// Largest |SINR| (dB) of a grid point.
pub(crate) const MAX_SINR_DB: f64 = 60.0;
/// Default half-width delta_s of the security criterion BER >= 0.5 - delta_s.
pub(crate) const DEFAULT_DELTA_S: f64 = 0.05;

/// The code under test: an MCS at n channel uses, its K information bits of
/// which `random_bits` are coset bits and the first `secret_bits` the secret.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct GapCode {
    pub mcs_index: u8,
    pub qm: u8,
    pub code_rate_x1024: f64,
    pub blocklength: u64,
    pub info_bits: u64,
    pub random_bits: u64,
    pub secret_bits: u64,
    pub coded_bits: u64,
}

impl GapCode {
    /// The code of MCS `mcs` (TS 38.214 Table 5.1.3.1-2) at `n` channel uses
    /// with `random` coset bits (docs/coded-sim.md section 1: K = floor(n Q_m
    /// R), S = K - random >= 1). Errors name `mcs_field` / `random_field`.
    pub(crate) fn of_mcs(mcs: &Mcs, n: u64, random: u64, random_field: &str) -> Result<Self> {
        let info = mcs.info_bits(n);
        if random >= info {
            return Err(Error::input(
                random_field,
                format!(
                    "{random} coset bits leave no secret bit of K = {info}; allowed: 0..={}",
                    info.saturating_sub(1)
                ),
            ));
        }
        Ok(GapCode {
            mcs_index: mcs.index,
            qm: mcs.qm,
            code_rate_x1024: mcs.rate_x1024(),
            blocklength: n,
            info_bits: info,
            random_bits: random,
            secret_bits: info - random,
            coded_bits: mcs.coded_bits(n),
        })
    }
}

/// The MCS row of index `i`, an input error naming `field` otherwise.
pub(crate) fn mcs_row(i: i64, field: &str) -> Result<Mcs> {
    usize::try_from(i)
        .ok()
        .and_then(|k| MCS_TABLE_256QAM.get(k))
        .copied()
        .ok_or_else(|| {
            Error::input(
                field,
                format!("{i} is out of range; allowed: 0..=27 (TS 38.214 Table 5.1.3.1-2)"),
            )
        })
}

/// The settings of one security-gap measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct GapSettings {
    pub code: GapCode,
    /// SINRs (dB), strictly increasing.
    pub sinr_db: Vec<f64>,
    pub max_packets: u64,
    pub max_block_errors: u64,
    pub max_iterations: u32,
    pub seed: u64,
    /// Reliability target eps (fbl.epsilon): BLER <= eps.
    pub epsilon: f64,
    /// Security criterion: secret-bit BER >= 0.5 - delta_s.
    pub delta_s: f64,
}

/// One SINR of the curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct GapPoint {
    pub sinr_db: f64,
    pub packets: u64,
    /// "errors" (max_block_errors reached) or "packets" (max_packets sent).
    pub stop: &'static str,
    pub block_errors: u64,
    pub bler: f64,
    /// Wilson 95 % interval of the BLER (packets are independent).
    pub bler_ci95: [f64; 2],
    pub secret_bit_errors: u64,
    /// Errors over all secret bits sent.
    pub ber: f64,
    /// Normal 95 % interval over packets of the per-packet secret-bit error
    /// fraction (the bits of one codeword are dependent; packets are not).
    pub ber_ci95: [f64; 2],
    pub mean_iterations: f64,
}

/// The curve's grid must be finite, strictly increasing, within the bounds.
pub(crate) fn check_grid(g: &[f64], field: &str) -> Result<()> {
    if g.is_empty() || g.len() > MAX_GRID_POINTS {
        return Err(Error::input(
            field,
            format!("{} points; allowed: 1..={MAX_GRID_POINTS} SINRs", g.len()),
        ));
    }
    if let Some(x) = g
        .iter()
        .find(|x| !(x.is_finite() && x.abs() <= MAX_SINR_DB))
    {
        return Err(Error::input(
            field,
            format!(
                "{x} dB is out of range; allowed: finite SINRs in [-{MAX_SINR_DB}, {MAX_SINR_DB}] dB"
            ),
        ));
    }
    if g.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::input(
            field,
            "the SINRs are not strictly increasing; allowed: an increasing grid",
        ));
    }
    Ok(())
}

/// The stream of grid point `index` of the security-gap study: keyed by the
/// study's name and the code (MCS, n, coset bits), then (point, batch).
pub(crate) fn gap_stream(code: &GapCode) -> u64 {
    fnv1a64(&format!(
        "security-gap/mcs{}/n{}/r{}",
        code.mcs_index, code.blocklength, code.random_bits
    ))
}

/// Per-packet counts of one receiver.
#[derive(Default)]
struct Tally {
    packets: u64,
    blocks: u64,
    bits: u64,
    bits_sq: f64,
    iterations: u64,
}

/// The curve at grid point `index` (SINR `sinr_db`): batches of
/// [`BATCH_PACKETS`] packets in index order, batch j from the generator of
/// (seed, stream, index, j), until `max_block_errors` block errors or
/// `max_packets` packets (the decision at batch ends only).
pub(crate) fn measure_point(s: &GapSettings, index: usize) -> Result<GapPoint> {
    let c = &s.code;
    let mut code = PacketCode::new(c.info_bits as usize, c.coded_bits as usize, "--mcs")?;
    let qam = NrQam::new(c.qm as usize)
        .ok_or_else(|| Error::internal(format!("Q_m = {} is not a QAM order", c.qm)))?;
    let sinr_db = s.sinr_db[index];
    let sigma2 = 10f64.powf(-sinr_db / 10.0);
    let sd = sigma2.sqrt();
    let (qm, k, e, secret) = (
        c.qm as usize,
        c.info_bits as usize,
        c.coded_bits as usize,
        c.secret_bits as usize,
    );
    let stream = gap_stream(c);
    let (mut info, mut coded, mut llr) = (Vec::new(), Vec::new(), vec![0f32; e]);
    let mut t = Tally::default();
    let mut batch = 0u64;
    let stop = loop {
        if t.packets >= s.max_packets {
            break "packets";
        }
        let m = BATCH_PACKETS.min(s.max_packets - t.packets);
        let mut rng = item_rng(s.seed, stream, index as u64, batch);
        for _ in 0..m {
            draw_bits(k, &mut info, &mut rng);
            code.encode(&info, &mut coded);
            for u in 0..e / qm {
                let b = u * qm..(u + 1) * qm;
                let r = qam.map(&coded[b.clone()]) + cn(&mut rng) * sd;
                qam.llrs(r, sigma2, &mut llr[b]);
            }
            let d = code.decode(&llr, s.max_iterations);
            let errs = d.bits[..secret]
                .iter()
                .zip(&info[..secret])
                .filter(|(a, b)| a != b)
                .count() as u64;
            t.blocks += u64::from(d.bits != info);
            t.bits += errs;
            let f = errs as f64 / secret as f64;
            t.bits_sq += f * f;
            t.iterations += u64::from(d.iterations);
        }
        t.packets += m;
        batch += 1;
        if t.blocks >= s.max_block_errors {
            break "errors";
        }
    };
    Ok(point_of(sinr_db, stop, &t, secret))
}

fn point_of(sinr_db: f64, stop: &'static str, t: &Tally, secret: usize) -> GapPoint {
    let m = t.packets as f64;
    let (lo, hi) = wilson_interval(t.blocks, t.packets);
    let ber = t.bits as f64 / (m * secret as f64);
    // Sample variance of the per-packet fractions (0 with one packet).
    let var = if t.packets > 1 {
        ((t.bits_sq - m * ber * ber) / (m - 1.0)).max(0.0)
    } else {
        0.0
    };
    let half = Z95 * (var / m).sqrt();
    GapPoint {
        sinr_db,
        packets: t.packets,
        stop,
        block_errors: t.blocks,
        bler: t.blocks as f64 / m,
        bler_ci95: [lo, hi],
        secret_bit_errors: t.bits,
        ber,
        ber_ci95: [(ber - half).max(0.0), (ber + half).min(1.0)],
        mean_iterations: t.iterations as f64 / m,
    }
}

/// Every grid point of `s` (in parallel on the current pool; each point is a
/// function of (seed, code, index) alone, collected in index order).
pub(crate) fn measure_curve(s: &GapSettings) -> Result<Vec<GapPoint>> {
    (0..s.sinr_db.len())
        .into_par_iter()
        .map(|i| measure_point(s, i))
        .collect()
}
