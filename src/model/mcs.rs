//! The 5G NR MCS table for the PDSCH, TS 38.214 Table 5.1.3.1-2 (up to
//! 256-QAM), and the link-adaptation rule of the coded simulation
//! (docs/coded-sim.md section 1): per slot the highest MCS whose spectral
//! efficiency is <= the codeword rate R_B, its information bits at n channel
//! uses, and their split into coset (random) and secret bits.

/// One row of TS 38.214 Table 5.1.3.1-2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mcs {
    /// I_MCS, 0..=27.
    pub index: u8,
    /// Modulation order Q_m (bits per symbol): 2, 4, 6 or 8.
    pub qm: u8,
    /// Target code rate R x 1024, times 2 (integer: 682.5 and 916.5 are in the table).
    pub rate_x2048: u32,
}

impl Mcs {
    /// Target code rate R (the table's "R x 1024" / 1024).
    pub fn code_rate(&self) -> f64 {
        self.rate_x2048 as f64 / 2048.0
    }
    /// The table's "R x 1024" column.
    pub fn rate_x1024(&self) -> f64 {
        self.rate_x2048 as f64 / 2.0
    }
    /// Spectral efficiency Q_m R (bit per channel use), exact (the table prints
    /// it rounded to 4 decimals).
    pub fn efficiency(&self) -> f64 {
        self.qm as f64 * self.code_rate()
    }
    /// Information bits of one packet of `n` channel uses: K = floor(n Q_m R)
    /// (docs/coded-sim.md: one code block, no CRC, no TBS quantisation).
    pub fn info_bits(&self, n: u64) -> u64 {
        (n * self.qm as u64 * self.rate_x2048 as u64) / 2048
    }
    /// Coded bits of one packet of `n` channel uses: E = n Q_m.
    pub fn coded_bits(&self, n: u64) -> u64 {
        n * self.qm as u64
    }
}

const fn row(index: u8, qm: u8, rate_x2048: u32) -> Mcs {
    Mcs {
        index,
        qm,
        rate_x2048,
    }
}

/// TS 38.214 Table 5.1.3.1-2 (MCS index table 2 for PDSCH), indices 0..=27
/// (28..=31 are reserved). Code rates x 1024 times 2.
pub const MCS_TABLE_256QAM: [Mcs; 28] = [
    row(0, 2, 240),
    row(1, 2, 386),
    row(2, 2, 616),
    row(3, 2, 898),
    row(4, 2, 1204),
    row(5, 4, 756),
    row(6, 4, 868),
    row(7, 4, 980),
    row(8, 4, 1106),
    row(9, 4, 1232),
    row(10, 4, 1316),
    row(11, 6, 932),
    row(12, 6, 1034),
    row(13, 6, 1134),
    row(14, 6, 1232),
    row(15, 6, 1332),
    row(16, 6, 1438),
    row(17, 6, 1544),
    row(18, 6, 1644),
    row(19, 6, 1746),
    row(20, 8, 1365),
    row(21, 8, 1422),
    row(22, 8, 1508),
    row(23, 8, 1594),
    row(24, 8, 1682),
    row(25, 8, 1770),
    row(26, 8, 1833),
    row(27, 8, 1896),
];

/// The highest MCS with efficiency <= `rate` among the rows of modulation
/// order `qm` (`None`: every order); with a forced order the rate is capped at
/// that order's highest row. `None` when even the lowest allowed row is above
/// `rate` (the slot sends nothing).
pub fn select_mcs(rate: f64, qm: Option<u8>) -> Option<Mcs> {
    let mut rows = MCS_TABLE_256QAM
        .iter()
        .filter(|m| qm.is_none_or(|q| m.qm == q));
    rows.rfind(|m| m.efficiency() <= rate).copied()
}

/// The bits of one packet of a slot: K information bits, of which `random`
/// (= ceil(R_E n), the coset bits) are random and `secret` = K - random are the
/// secret message; E coded bits (docs/coded-sim.md section 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PacketBits {
    pub mcs: Mcs,
    pub info: u64,
    pub random: u64,
    pub secret: u64,
    pub coded: u64,
}

/// The packet of a slot with codeword rate `r_b` (already at the backed-off
/// SINR) and redundancy rate `r_e` over `n` channel uses; `None` when no MCS
/// fits or no secret bit is left (the slot sends nothing).
pub fn packet_bits(r_b: f64, r_e: f64, n: u64, qm: Option<u8>) -> Option<PacketBits> {
    let mcs = select_mcs(r_b, qm)?;
    let info = mcs.info_bits(n);
    let random = (r_e.max(0.0) * n as f64).ceil() as u64;
    (info > random).then(|| PacketBits {
        mcs,
        info,
        random,
        secret: info - random,
        coded: mcs.coded_bits(n),
    })
}
