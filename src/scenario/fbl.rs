//! The scenario's `[fbl]` section: short packets (docs/fbl.md). Absent
//! `fbl.blocklength`, nothing anywhere changes.

use super::limits::{self, count, finite};
use crate::error::{Error, Result};
use crate::model::fbl::FblTargets;
use serde::{Deserialize, Serialize};

/// Largest blocklength n (channel uses per packet).
pub const MAX_BLOCKLENGTH: u64 = 1_000_000_000;
/// Default block-error target eps at Bob.
pub const DEFAULT_EPSILON: f64 = 1e-3;
/// Default leakage target delta at Eve.
pub const DEFAULT_DELTA: f64 = 1e-3;

/// Finite-blocklength settings (`[fbl]` in a scenario file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FblSettings {
    /// Channel uses n per packet in phase II, 1..=1e9; absent = infinitely
    /// long codewords (the ASR only). Flag `--blocklength`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blocklength: Option<u64>,
    /// Bob's block-error target eps, in (0, 0.5). Default 1e-3. Flag `--fbl-epsilon`.
    pub epsilon: f64,
    /// Eve's information-leakage target delta, in (0, 0.5). Default 1e-3. Flag `--fbl-delta`.
    pub delta: f64,
}

impl Default for FblSettings {
    fn default() -> Self {
        FblSettings {
            blocklength: None,
            epsilon: DEFAULT_EPSILON,
            delta: DEFAULT_DELTA,
        }
    }
}

impl FblSettings {
    /// True when the section is absent or all defaults (then it is not written out).
    pub fn is_default(&self) -> bool {
        *self == FblSettings::default()
    }

    /// Check every field; the error names it and the allowed range.
    pub fn check(&self) -> Result<()> {
        if let Some(n) = self.blocklength {
            count("fbl.blocklength", n, 1, MAX_BLOCKLENGTH)?;
        }
        open_half("fbl.epsilon", self.epsilon)?;
        open_half("fbl.delta", self.delta)
    }

    /// The targets of a short-packet evaluation, or `None` without `fbl.blocklength`.
    pub fn targets(&self) -> Option<FblTargets> {
        self.blocklength.map(|n| FblTargets {
            blocklength: n as f64,
            epsilon: self.epsilon,
            delta: self.delta,
        })
    }
}

/// `v` in the open range (0, 0.5).
fn open_half(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v > 0.0 && v < 0.5 {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!("{} is out of range; allowed: (0, 0.5)", limits::num(v)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bad_field_is_named() {
        let bad = [
            FblSettings {
                blocklength: Some(0),
                ..Default::default()
            },
            FblSettings {
                blocklength: Some(MAX_BLOCKLENGTH + 1),
                ..Default::default()
            },
            FblSettings {
                epsilon: 0.5,
                ..Default::default()
            },
            FblSettings {
                epsilon: f64::NAN,
                ..Default::default()
            },
            FblSettings {
                delta: 0.0,
                ..Default::default()
            },
        ];
        let fields = [
            "fbl.blocklength",
            "fbl.blocklength",
            "fbl.epsilon",
            "fbl.epsilon",
            "fbl.delta",
        ];
        for (s, f) in bad.iter().zip(fields) {
            let msg = s.check().unwrap_err().to_string();
            assert!(msg.contains(f), "{msg}");
        }
        assert!(FblSettings::default().check().is_ok());
        assert!(FblSettings::default().targets().is_none());
    }
}
