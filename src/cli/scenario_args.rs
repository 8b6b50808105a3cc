//! The scenario file and the overrides every command takes (`ScenarioArgs`,
//! `FixedOverrides`), and the `--code` / `--blocklength` values.

use super::overrides::Overrides;
use crate::error::{Error, Result};
use crate::io::load_scenario;
use crate::io::results::read_stored_scenario;
use crate::scenario::Scenario;
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// The scenario file and the overrides every command takes.
#[derive(Debug, Args, Clone)]
pub(super) struct ScenarioArgs {
    /// Scenario file (TOML); the built-in Table-1 scenario when omitted.
    #[arg(value_name = "SCENARIO")]
    pub scenario: Option<PathBuf>,
    /// Mission time T (s); overrides mobility.duration_s. (`--duration`: a hidden alias for one release.)
    #[arg(
        long = "duration-s",
        alias = "duration",
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub duration: Option<f64>,
    /// Network average power P_ave (dBm); overrides power.p_ave_dbm.
    #[arg(long = "p-ave-dbm", value_name = "DBM", allow_negative_numbers = true)]
    pub p_ave_dbm: Option<f64>,
    /// Alice's share lambda of P_ave, in [0, 1]; overrides power.lambda.
    #[arg(long, value_name = "0..1", allow_negative_numbers = true)]
    pub lambda: Option<f64>,
    #[command(flatten)]
    pub fixed: FixedOverrides,
}

/// The overrides that `sweep` shares with every command (its duration, P_ave
/// and lambda take ranges instead).
#[derive(Debug, Args, Clone)]
pub(super) struct FixedOverrides {
    /// Number of slots N; overrides mobility.slots.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub slots: Option<u64>,
    /// G2G path-loss exponent eta (> 2); overrides channel.eta.
    #[arg(long, value_name = ">2", allow_negative_numbers = true)]
    pub eta: Option<f64>,
    /// Master random seed; overrides simulation.seed.
    #[arg(long, value_name = "U64", allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Radius (m) of the disk around Eve's position where she may be, >= 0;
    /// overrides geometry.eve_uncertainty_m.
    #[arg(
        long = "eve-uncertainty-m",
        value_name = "M",
        allow_negative_numbers = true
    )]
    pub eve_uncertainty_m: Option<f64>,
    /// Short packets of N channel uses (1..=1e9; 1e3 notation accepted):
    /// finite-blocklength metrics beside the ASR; overrides fbl.blocklength.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = blocklength)]
    pub blocklength: Option<u64>,
    /// Bob's block-error target eps in (0, 0.5); overrides fbl.epsilon.
    #[arg(
        long = "fbl-epsilon",
        value_name = "EPS",
        allow_negative_numbers = true
    )]
    pub fbl_epsilon: Option<f64>,
    /// Eve's leakage target delta in (0, 0.5); overrides fbl.delta.
    #[arg(
        long = "fbl-delta",
        value_name = "DELTA",
        allow_negative_numbers = true
    )]
    pub fbl_delta: Option<f64>,
    /// Channel code of the packets: none or nr-ldpc (5G NR LDPC, needs
    /// --blocklength); overrides coding.code.
    #[arg(long, value_name = "none|nr-ldpc")]
    pub code: Option<CodeArg>,
    /// Backoff (dB, in [0, 30]) of Bob's designed SINR before the MCS is
    /// chosen; overrides coding.backoff_db.
    #[arg(
        long = "code-backoff-db",
        value_name = "DB",
        allow_negative_numbers = true
    )]
    pub code_backoff_db: Option<f64>,
}

/// The `--code` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum CodeArg {
    None,
    #[value(name = "nr-ldpc")]
    NrLdpc,
}

/// clap value parser of `--blocklength`: a non-negative integer, also written
/// as 1e3 (the range 1..=1e9 is the scenario's check, which names the field).
pub(super) fn blocklength(text: &str) -> std::result::Result<u64, String> {
    let t = text.trim().replace('_', "");
    let bad = || {
        format!(
            "{text:?} is not an integer (fbl.blocklength); allowed: an integer in 1..=1e9 (e.g. 200, 1e4)"
        )
    };
    if let Ok(v) = t.parse::<u64>() {
        return Ok(v);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && !t.starts_with('+') => {
            Ok(v.min(u64::MAX as f64) as u64)
        }
        _ => Err(bad()),
    }
}

impl FixedOverrides {
    /// These overrides alone.
    pub(super) fn overrides(&self) -> Overrides {
        Overrides {
            slots: self.slots,
            eta: self.eta,
            seed: self.seed,
            eve_uncertainty_m: self.eve_uncertainty_m,
            blocklength: self.blocklength,
            fbl_epsilon: self.fbl_epsilon,
            fbl_delta: self.fbl_delta,
            code: self.code.map(|c| match c {
                CodeArg::None => crate::scenario::coding::CodeName::None,
                CodeArg::NrLdpc => crate::scenario::coding::CodeName::NrLdpc,
            }),
            code_backoff_db: self.code_backoff_db,
            ..Overrides::default()
        }
    }
}

impl ScenarioArgs {
    /// The overrides given on the command line.
    pub(super) fn overrides(&self) -> Overrides {
        Overrides {
            duration_s: self.duration,
            p_ave_dbm: self.p_ave_dbm,
            lambda: self.lambda,
            ..self.fixed.overrides()
        }
    }

    /// Load the scenario, apply the overrides and validate.
    pub(super) fn scenario(&self) -> Result<Scenario> {
        self.overrides()
            .apply(load_scenario(self.scenario.as_deref())?)
    }

    /// The scenario for a run on the schedules of `schedule` (when given): the
    /// file's stored scenario is the default (a SCENARIO file replaces it), the
    /// overrides apply, and the result must agree with the file on everything
    /// that fixes a schedule (geometry, speed, T, N), or the error names the field.
    pub(super) fn scenario_with_schedule(&self, schedule: Option<&Path>) -> Result<Scenario> {
        let Some(path) = schedule else {
            return self.scenario();
        };
        crate::io::untrusted::check_bounded(path, crate::io::untrusted::FileKind::Schedule)
            .map_err(|e| match e {
                Error::Input { field, message } if field != "--schedule" => {
                    Error::input("--schedule", format!("{field}: {message}"))
                }
                other => other,
            })?;
        let Some(stored) = read_stored_scenario(path)? else {
            return self.scenario();
        };
        let base = match &self.scenario {
            Some(p) => load_scenario(Some(p))?,
            None => stored.clone(),
        };
        let sc = self.overrides().apply(base)?;
        if let Some((field, ours, theirs)) = sc.mission_difference(&stored) {
            let flag = match field {
                "mobility.duration_s" if self.duration.is_some() => "--duration-s ",
                "mobility.slots" if self.fixed.slots.is_some() => "--slots ",
                _ => "",
            };
            return Err(Error::input(
                format!("{flag}({field})"),
                format!(
                    "is {ours} but the schedules of {} were solved with {theirs}; allowed: {theirs} \
                     (omit the override, or pass the scenario the file was solved with)",
                    path.display()
                ),
            ));
        }
        Ok(sc)
    }
}
