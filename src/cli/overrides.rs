//! Command-line overrides of scenario fields, applied and validated with the
//! flag named in any error.

use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// Command-line overrides of the fields users sweep most.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Overrides {
    pub duration_s: Option<f64>,
    pub slots: Option<u64>,
    pub p_ave_dbm: Option<f64>,
    pub lambda: Option<f64>,
    pub eta: Option<f64>,
    pub seed: Option<u64>,
    pub eve_uncertainty_m: Option<f64>,
    pub blocklength: Option<u64>,
    pub fbl_epsilon: Option<f64>,
    pub fbl_delta: Option<f64>,
    pub code: Option<crate::scenario::coding::CodeName>,
    pub code_backoff_db: Option<f64>,
}

impl Overrides {
    /// Apply the overrides, validate, and name the CLI flag in any error about
    /// a field it set.
    pub(crate) fn apply(&self, mut s: Scenario) -> Result<Scenario> {
        let mut set: Vec<(&str, &str)> = Vec::new();
        if let Some(v) = self.duration_s {
            s.mobility.duration_s = v;
            set.push(("mobility.duration_s", "--duration-s"));
        }
        if let Some(v) = self.slots {
            s.mobility.slots = v;
            set.push(("mobility.slots", "--slots"));
        }
        if let Some(v) = self.p_ave_dbm {
            s.power.p_ave_dbm = v;
            set.push(("power.p_ave_dbm", "--p-ave-dbm"));
        }
        if let Some(v) = self.lambda {
            s.power.lambda = v;
            set.push(("power.lambda", "--lambda"));
        }
        if let Some(v) = self.eta {
            s.channel.eta = v;
            set.push(("channel.eta", "--eta"));
        }
        if let Some(v) = self.seed {
            s.simulation.seed = v;
        }
        if let Some(v) = self.eve_uncertainty_m {
            s.geometry.eve_uncertainty_m = v;
            set.push(("geometry.eve_uncertainty_m", "--eve-uncertainty-m"));
        }
        if let Some(v) = self.blocklength {
            s.fbl.blocklength = Some(v);
            set.push(("fbl.blocklength", "--blocklength"));
        }
        if let Some(v) = self.fbl_epsilon {
            s.fbl.epsilon = v;
            set.push(("fbl.epsilon", "--fbl-epsilon"));
        }
        if let Some(v) = self.fbl_delta {
            s.fbl.delta = v;
            set.push(("fbl.delta", "--fbl-delta"));
        }
        if let Some(v) = self.code {
            s.coding.code = v;
            set.push(("coding.code", "--code"));
        }
        if let Some(v) = self.code_backoff_db {
            s.coding.backoff_db = v;
            set.push(("coding.backoff_db", "--code-backoff-db"));
        }
        match s.validate() {
            Ok(()) => Ok(s),
            Err(Error::Input { field, message }) => {
                // `field` may list several fields (a derived check): name the
                // flag of each one that was overridden.
                let field = field
                    .split(", ")
                    .map(|part| match set.iter().find(|(f, _)| *f == part) {
                        Some((f, flag)) => format!("{flag} ({f})"),
                        None => part.to_string(),
                    })
                    .collect::<Vec<_>>()
                    .join(", ");
                Err(Error::Input { field, message })
            }
            Err(e) => Err(e),
        }
    }
}
