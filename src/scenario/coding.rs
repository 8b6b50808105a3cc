//! The scenario's `[coding]` section: coded packets through the chain
//! (issue 20, docs/coded-sim.md). Absent or `code = "none"`, nothing changes.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Default Bob block errors that end a slot (`coding.max_block_errors`).
pub const DEFAULT_MAX_BLOCK_ERRORS: u64 = 100;
/// Default packets that end a slot (`coding.max_packets`; docs/coded-sim.md
/// section 4 on the 2-minute target and the precision).
pub const DEFAULT_MAX_PACKETS: u64 = 2000;
/// Default decoder iteration cap (`coding.max_iterations`).
pub const DEFAULT_MAX_ITERATIONS: u32 = 20;
/// Largest accepted `coding.max_packets`.
pub const MAX_PACKETS: u64 = 100_000_000;
/// Largest accepted `coding.max_iterations`.
pub const MAX_ITERATIONS: u32 = 1000;
/// Largest accepted `coding.backoff_db`.
pub const MAX_BACKOFF_DB: f64 = 30.0;

/// The coded simulation's settings (checked by [`CodedConfig::check`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CodedConfig {
    /// dB subtracted from Bob's designed SINR before the rate is chosen, >= 0.
    pub backoff_db: f64,
    pub max_block_errors: u64,
    pub max_packets: u64,
    pub max_iterations: u32,
    /// A forced modulation order Q_m (None: the MCS table's choice).
    pub qm: Option<u8>,
    /// Also tally the receivers' hard decisions before decoding for
    /// `validate` (docs/coded-sim.md section 7); not a scenario field.
    pub hard_check: bool,
}

impl Default for CodedConfig {
    fn default() -> Self {
        CodedConfig {
            backoff_db: 0.0,
            max_block_errors: DEFAULT_MAX_BLOCK_ERRORS,
            max_packets: DEFAULT_MAX_PACKETS,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            qm: None,
            hard_check: false,
        }
    }
}

impl CodedConfig {
    /// Every field in range; the error names the scenario field and its range.
    pub fn check(&self) -> Result<()> {
        let b = self.backoff_db;
        if !(b.is_finite() && (0.0..=MAX_BACKOFF_DB).contains(&b)) {
            return Err(Error::input(
                "coding.backoff_db",
                format!("{b} is out of range; allowed: [0, {MAX_BACKOFF_DB}] dB"),
            ));
        }
        if !(1..=MAX_PACKETS).contains(&self.max_block_errors) {
            return Err(Error::input(
                "coding.max_block_errors",
                format!(
                    "{} is out of range; allowed: 1..={MAX_PACKETS}",
                    self.max_block_errors
                ),
            ));
        }
        if !(1..=MAX_PACKETS).contains(&self.max_packets) {
            return Err(Error::input(
                "coding.max_packets",
                format!(
                    "{} is out of range; allowed: 1..={MAX_PACKETS}",
                    self.max_packets
                ),
            ));
        }
        if !(1..=MAX_ITERATIONS).contains(&self.max_iterations) {
            return Err(Error::input(
                "coding.max_iterations",
                format!(
                    "{} is out of range; allowed: 1..={MAX_ITERATIONS}",
                    self.max_iterations
                ),
            ));
        }
        self.check_qm()
    }

    /// The forced Q_m, if any, is a 38.211 QAM order.
    fn check_qm(&self) -> Result<()> {
        if let Some(q) = self.qm
            && !matches!(q, 2 | 4 | 6 | 8)
        {
            return Err(Error::input(
                "coding.modulation",
                format!("Q_m = {q}; allowed: qpsk, 16qam, 64qam, 256qam"),
            ));
        }
        Ok(())
    }
}

/// The channel code of the packets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum CodeName {
    /// No coded packets (default).
    #[default]
    #[serde(rename = "none")]
    None,
    /// 5G NR LDPC (TS 38.212), one codeword per packet of fbl.blocklength channel uses.
    #[serde(rename = "nr-ldpc")]
    NrLdpc,
}

/// `[coding]` in a scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CodingSettings {
    /// "none" (default) or "nr-ldpc" (needs fbl.blocklength). Flag `--code`.
    pub code: CodeName,
    /// Backoff (dB) of Bob's designed SINR before the rate is chosen, in
    /// [0, 30]. Default 0. Flag `--code-backoff-db`.
    pub backoff_db: f64,
    /// Bob's block errors that end a slot, 1..=1e8. Default 100.
    pub max_block_errors: u64,
    /// Packets that end a slot, 1..=1e8. Default 2000.
    pub max_packets: u64,
    /// Decoder iteration cap, 1..=1000. Default 20.
    pub max_iterations: u32,
    /// Force one alphabet: "qpsk", "16qam", "64qam" or "256qam" (absent: the
    /// MCS table's choice). Flag `--modulation`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modulation: Option<String>,
}

impl Default for CodingSettings {
    fn default() -> Self {
        CodingSettings {
            code: CodeName::None,
            backoff_db: 0.0,
            max_block_errors: DEFAULT_MAX_BLOCK_ERRORS,
            max_packets: DEFAULT_MAX_PACKETS,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            modulation: None,
        }
    }
}

/// Q_m of a coded alphabet's name (None: not one).
pub fn coded_qm(name: &str) -> Option<u8> {
    match name {
        "qpsk" => Some(2),
        "16qam" => Some(4),
        "64qam" => Some(6),
        "256qam" => Some(8),
        _ => None,
    }
}

impl CodingSettings {
    /// True when the section is absent or all defaults (then it is not written out).
    pub fn is_default(&self) -> bool {
        *self == CodingSettings::default()
    }

    /// Whether packets are coded.
    pub fn enabled(&self) -> bool {
        self.code != CodeName::None
    }

    /// The coded simulation's settings; errors name the field and its range.
    pub fn config(&self) -> Result<CodedConfig> {
        let qm = match &self.modulation {
            None => None,
            Some(m) => Some(coded_qm(m).ok_or_else(|| {
                Error::input(
                    "coding.modulation",
                    format!("{m:?}; allowed: \"qpsk\", \"16qam\", \"64qam\", \"256qam\" (Gaussian symbols cannot be coded)"),
                )
            })?),
        };
        let c = CodedConfig {
            backoff_db: self.backoff_db,
            max_block_errors: self.max_block_errors,
            max_packets: self.max_packets,
            max_iterations: self.max_iterations,
            qm,
            hard_check: false,
        };
        c.check()?;
        Ok(c)
    }

    /// Check every field, and that a code has packets (fbl.blocklength given).
    pub fn check(&self, blocklength: Option<u64>) -> Result<()> {
        self.config()?;
        if self.enabled() && blocklength.is_none() {
            return Err(Error::input(
                "coding.code, fbl.blocklength",
                "coded packets need a blocklength: give fbl.blocklength (--blocklength N)",
            ));
        }
        Ok(())
    }
}
