//! `--monitor NAME` of `simulate`, `validate` and `sweep`: the Monte-Carlo
//! monitors to run (`sim::monitors::REGISTRY`), replacing the scenario's
//! `simulation.monitors` when given.

use crate::error::Result;
use crate::scenario::Scenario;
use crate::sim::monitors::select;
use clap::Args;

/// The monitors to run.
#[derive(Debug, Args, Clone, Default)]
pub(crate) struct MonitorArgs {
    /// A Monte-Carlo monitor to run, e.g. zero_rate_blocks (repeatable, each name once; default: none); the flags given replace the scenario's list: overrides simulation.monitors.
    #[arg(long = "monitor", value_name = "NAME")]
    pub monitor: Vec<String>,
}

impl MonitorArgs {
    /// `sc` with the selection of these flags (or its own), checked: an unknown
    /// or repeated name is exit 2 naming `--monitor` or `simulation.monitors`.
    pub(crate) fn apply(&self, mut sc: Scenario) -> Result<Scenario> {
        if self.monitor.is_empty() {
            select("simulation.monitors", &sc.simulation.monitors)?;
        } else {
            select("--monitor", &self.monitor)?;
            sc.simulation.monitors = self.monitor.clone();
        }
        Ok(sc)
    }
}
