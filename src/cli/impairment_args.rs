//! The flags of what the simulated world relaxes of the designed one
//! (`simulate`, `validate` and `sweep`), each overriding
//! its scenario field.

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::scenario::impairments::AnCancellation;
use clap::{Args, ValueEnum};

/// Bob's AN cancellation (`--an-cancellation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum AnCancellationArg {
    Perfect,
    Estimated,
}

/// What the simulated world relaxes of the designed one (the solver
/// designs on the ideal model; these change only what is simulated and evaluated).
#[derive(Debug, Args, Clone, Default)]
pub(super) struct ImpairmentArgs {
    /// Fraction of the forwarded AN power Bob's cancellation leaves (dB, <= 0); overrides bob.an_residual_db.
    #[arg(long = "an-residual-db", value_name = "DB", allow_hyphen_values = true)]
    pub an_residual_db: Option<f64>,
    /// Bob's AN cancellation: perfect (the paper) or estimated (least squares per
    /// coherence block of simulation.coherence_symbols). Overrides bob.an_cancellation.
    #[arg(long = "an-cancellation", value_enum, value_name = "MODE")]
    pub an_cancellation: Option<AnCancellationArg>,
    /// Where Eve really is, "X,Y" (m); the design keeps geometry.eve_xy_m. Overrides geometry.eve_true_xy_m. (`--eve-true-xy`: a hidden alias for one release.)
    #[arg(
        long = "eve-true-xy-m",
        alias = "eve-true-xy",
        value_name = "X,Y",
        allow_hyphen_values = true
    )]
    pub eve_true_xy: Option<String>,
    /// Rician K-factor (dB, >= -20, or inf = pure LoS) of the simulated air-to-ground links; overrides channel.rician_k_db.
    #[arg(long = "rician-k-db", value_name = "DB", allow_hyphen_values = true)]
    pub rician_k_db: Option<f64>,
    /// Nakagami-m shape (0.5..=1e4; 1 = Rayleigh) of the simulated air-to-ground links; overrides channel.nakagami_m (not together with a Rician K-factor).
    #[arg(long = "nakagami-m", value_name = "M", allow_hyphen_values = true)]
    pub nakagami_m: Option<f64>,
    /// Secrecy-outage target rate (bit/s/Hz, >= 0; default: each slot's designed rate); overrides simulation.target_rate.
    #[arg(long = "target-rate", value_name = "R", allow_hyphen_values = true)]
    pub target_rate: Option<f64>,
    /// Simulate Eve, per slot, at that slot's worst point of the geometry.eve_uncertainty_m disk (the point nearest to the UAV). Sets geometry.eve_at_worst_point.
    #[arg(long = "eve-at-worst-point")]
    pub eve_at_worst_point: bool,
}

impl ImpairmentArgs {
    /// `sc` with these flags applied and validated (errors name the flag).
    pub(super) fn apply(&self, mut sc: Scenario) -> Result<Scenario> {
        if let Some(r) = self.an_residual_db {
            sc.bob.an_residual_db = Some(r);
            sc.validate()
                .map_err(|e| Error::input("--an-residual-db", e.to_string()))?;
        }
        if let Some(m) = self.an_cancellation {
            sc.bob.an_cancellation = match m {
                AnCancellationArg::Perfect => AnCancellation::Perfect,
                AnCancellationArg::Estimated => AnCancellation::Estimated,
            };
            sc.validate()
                .map_err(|e| Error::input("--an-cancellation", e.to_string()))?;
        }
        if let Some(t) = &self.eve_true_xy {
            let bad = || {
                Error::input(
                    "--eve-true-xy-m",
                    format!("{t:?} is not X,Y; allowed: two finite numbers (m), e.g. 80,20"),
                )
            };
            let v: Vec<f64> = t
                .split(',')
                .map(|x| x.trim().parse::<f64>().map_err(|_| bad()))
                .collect::<Result<_>>()?;
            let [x, y] = v[..] else { return Err(bad()) };
            sc.geometry.eve_true_xy_m = Some([x, y]);
            sc.validate()
                .map_err(|e| Error::input("--eve-true-xy-m", e.to_string()))?;
        }
        if let Some(k) = self.rician_k_db {
            sc.channel.rician_k_db = Some(k);
            sc.validate()
                .map_err(|e| Error::input("--rician-k-db", e.to_string()))?;
        }
        if let Some(m) = self.nakagami_m {
            sc.channel.nakagami_m = Some(m);
            sc.validate()
                .map_err(|e| Error::input("--nakagami-m", e.to_string()))?;
        }
        if let Some(t) = self.target_rate {
            sc.simulation.target_rate = Some(t);
            sc.validate()
                .map_err(|e| Error::input("--target-rate", e.to_string()))?;
        }
        if self.eve_at_worst_point {
            sc.geometry.eve_at_worst_point = true;
            sc.validate()
                .map_err(|e| Error::input("--eve-at-worst-point", e.to_string()))?;
        }
        Ok(sc)
    }
}
