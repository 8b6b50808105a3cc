//! A-priori wall-time estimate of a `simulate` / `validate` run, printed as a
//! note before long work (issue 17 item 9). The constants are measured on the
//! project's 2-core machine (release build, one thread, Table 1 with N up to
//! 16000 slots): JTDORA's BCD costs 135-185 us per slot and iteration over
//! 14-22 iterations, i.e. about 3 ms per slot and solved scheme, linear in N;
//! the simulator about 25 ns per symbol and 0.5 ms per slot and scheme, plus
//! about 3 ms per slot and scheme of quadrature under fading
//! (docs/impairments.md "Cost"). An order of magnitude, not a promise.

/// Seconds per slot and solved scheme (BCD, all iterations).
pub(crate) const SOLVE_SECONDS_PER_SLOT: f64 = 3e-3;
/// Seconds per simulated symbol on one thread.
pub(crate) const SIMULATE_SECONDS_PER_SYMBOL: f64 = 2.5e-8;
/// Seconds per simulated slot and scheme besides the symbols (reduction, closed forms).
pub(crate) const SIMULATE_SECONDS_PER_SLOT: f64 = 5e-4;
/// Extra seconds per slot and scheme under Rician fading (the quadrature).
pub(crate) const FADING_SECONDS_PER_SLOT: f64 = 3e-3;
/// Runs estimated above this many seconds get a note on stderr before they start.
pub(crate) const LONG_RUN_SECONDS: f64 = 60.0;

/// The estimate of one run: solving and simulating, in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RunEstimate {
    pub solve_s: f64,
    pub simulate_s: f64,
}

impl RunEstimate {
    /// `slots` slots, `solved` schemes solved now (0 with `--schedule`),
    /// `schemes` simulated with `trials` symbols per slot on `threads` threads.
    pub(crate) fn of(
        slots: usize,
        solved: usize,
        schemes: usize,
        trials: u64,
        threads: usize,
        fading: bool,
    ) -> RunEstimate {
        let (n, s) = (slots as f64, schemes as f64);
        let t = threads.max(1) as f64;
        let per_slot =
            SIMULATE_SECONDS_PER_SLOT + if fading { FADING_SECONDS_PER_SLOT } else { 0.0 };
        RunEstimate {
            // The schemes are solved in parallel, one per thread at most.
            solve_s: SOLVE_SECONDS_PER_SLOT * n * solved as f64 / t.min(solved.max(1) as f64),
            simulate_s: (SIMULATE_SECONDS_PER_SYMBOL * trials as f64 * n * s + per_slot * n * s)
                / t,
        }
    }

    /// The note to print before a run estimated above [`LONG_RUN_SECONDS`], else None.
    pub(crate) fn long_run_note(&self) -> Option<String> {
        let total = self.solve_s + self.simulate_s;
        (total > LONG_RUN_SECONDS).then(|| {
            format!(
                "this run is estimated at about {:.0} s ({:.0} s solving, {:.0} s simulating; an order of magnitude measured on 2 cores, src/sim/cost.rs); fewer mobility.slots, schemes or --trials make it shorter",
                total, self.solve_s, self.simulate_s
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_one_is_short_and_a_long_mission_is_noted() {
        let t1 = RunEstimate::of(100, 1, 1, 100_000, 2, false);
        assert!(t1.long_run_note().is_none(), "{t1:?}");
        let long = RunEstimate::of(20_000, 1, 1, 1000, 2, false);
        assert!(long.solve_s >= 59.0, "{long:?}");
        assert!(long.long_run_note().unwrap().contains("estimated"));
        let sched = RunEstimate::of(20_000, 0, 1, 1000, 2, false);
        assert_eq!(sched.solve_s, 0.0);
    }
}
