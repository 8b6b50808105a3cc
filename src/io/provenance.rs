//! Provenance recorded in every output file: version, commit, command line,
//! seed, trials, threads, time, and the scenario.

use crate::scenario::Scenario;
use std::time::{SystemTime, UNIX_EPOCH};

/// Who made a file, how, and from what.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    pub version: String,
    /// Git commit of the build, empty when unknown.
    pub git_commit: String,
    pub command_line: String,
    pub seed: u64,
    /// Monte-Carlo symbols per slot, 0 when nothing was simulated.
    pub trials: u64,
    pub threads: usize,
    /// UTC time, RFC 3339.
    pub created_utc: String,
    pub scenario: Scenario,
}

impl Provenance {
    /// Provenance of the current process.
    pub fn now(scenario: &Scenario, trials: u64, threads: usize) -> Self {
        Provenance {
            version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: env!("UAVSEC_GIT_COMMIT").to_string(),
            command_line: std::env::args().collect::<Vec<_>>().join(" "),
            seed: scenario.simulation.seed,
            trials,
            threads,
            created_utc: utc_now_rfc3339(),
            scenario: scenario.clone(),
        }
    }
}

/// The current UTC time as `YYYY-MM-DDTHH:MM:SSZ`.
pub(crate) fn utc_now_rfc3339() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    rfc3339_from_unix(secs)
}

/// Format Unix seconds as RFC 3339 UTC (proleptic Gregorian, days-from-civil inverse).
pub(crate) fn rfc3339_from_unix(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::rfc3339_from_unix;

    #[test]
    fn known_dates() {
        assert_eq!(rfc3339_from_unix(0), "1970-01-01T00:00:00Z");
        assert_eq!(rfc3339_from_unix(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339_from_unix(1_797_000_000), "2026-12-11T14:40:00Z");
    }
}
