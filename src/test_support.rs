//! The crate's internals that the test suite (tests/suite/) and the benches
//! (benches/) reach, and nothing else: not part of the API (docs/api.md),
//! hidden from the docs, no stability promise. Each re-export says why a test
//! needs it rather than the public API: an independent route to check a
//! result against, a piece of a stage tested on its own, or a stage timed on
//! its own. The paths mirror the crate's modules (`test_support::sim::rng` is
//! `crate::sim::rng`), so a test names where the item lives. The Python
//! bindings (python/) use the API only; tests/suite/api_surface.rs holds both.

/// The Monte-Carlo stages tested or timed one at a time.
pub mod sim {
    /// The analytic rates of the simulated world, the closed form each Monte-Carlo check compares with.
    pub mod analytic {
        pub use crate::sim::analytic::{
            asr_analytic, fading_rule, mean_sinrs, slot_analytic, slot_outage_analytic,
        };
    }

    /// One work item of the chain run by hand: the channel and source against their
    /// laws, the monitors against brute force, and the per-item cost in the benches.
    pub mod chain {
        pub use crate::sim::chain::{ItemPlan, run_item};

        /// The channel stage, checked against the signal model and timed alone.
        pub mod channel {
            pub use crate::sim::chain::channel::{Channel, LosChannel};
        }
        /// The faded channel, so a test redraws a work item's blocks (and a bench times them).
        pub mod fading {
            pub use crate::sim::chain::fading::FadedChannel;
        }
        /// The complex normal draw, so a test's channel draws as the chain's does.
        pub mod source {
            pub use crate::sim::chain::source::cn;
        }
    }

    /// The coded chain's pieces (one packet, the hard-decision tally, the Wilson interval).
    pub mod coded {
        /// The packet code, built by hand for one packet.
        pub mod code {
            pub use crate::sim::coded::code::PacketCode;
        }
        /// Hard decisions, checked against a brute-force nearest level.
        pub mod hard {
            pub use crate::sim::coded::hard::{HardTally, LevelTable, nearest_level};
        }
        /// One packet through encode, channel and decode.
        pub mod packet {
            pub use crate::sim::coded::packet::{PacketPlan, Workspace, run_packet};
        }
        /// The Wilson interval, checked at known counts.
        pub mod stats {
            pub use crate::sim::coded::stats::wilson_interval;
        }
    }

    /// The batch estimators and the z-score, so a test reduces its own draws as the report does.
    pub mod estimators {
        pub use crate::sim::estimators::{RegressionAcc, mean_se, z_score};
    }

    /// The per-Eve column tables, held against the report and the docs.
    pub mod eves {
        pub use crate::sim::eves::{EVE_COLUMNS, SUMMARY_COLUMNS, WORST_COLUMNS};
    }

    /// The finite-blocklength Monte Carlo of one slot, against its quadrature.
    pub mod fbl {
        pub use crate::sim::fbl::{FblMethod, FblRun, simulated_fbl};
        pub use crate::sim::fbl_mc::{SlotWorldRef, monte_carlo_slot};
    }

    /// The joint Eve's E1 expectation and combiner, against quadrature and brute force.
    pub mod joint_eve {
        pub use crate::sim::joint_eve::{exp_e1, lmmse_combiner};
    }

    /// LS-estimated AN cancellation: the block mean and the jackknife, against simulation.
    pub mod ls_estimate {
        pub use crate::sim::ls_estimate::{
            item_blocks, jackknife_pseudo_values, sinr_bob_ls_mean_block,
        };
    }

    /// The column tables, held equal to the docs and to the naming rule.
    pub mod metrics {
        pub use crate::sim::metrics::{report_columns, report_metrics_table, slot_metrics_table};
    }

    /// The block outage event and its probability, against the closed form.
    pub mod outage {
        pub use crate::sim::outage::{block_in_outage, block_sinrs, slot_outage_analytic};
    }

    /// The precision target's main sample size, checked against its formula at planted pilots.
    pub mod precision {
        pub use crate::sim::precision::main_trials;
    }

    /// The NR QAM mapper and its LLRs, against brute force.
    pub mod qam {
        pub use crate::sim::qam::{NrQam, llrs_brute_force};
    }

    /// The keyed streams, so a test draws what one work item draws.
    pub mod rng {
        pub use crate::sim::rng::{fnv1a64, item_rng, item_seed, item_streams, splitmix64};
    }

    /// The 8-lane block normals, checked against scalar Xoshiro lanes and for
    /// bit identity across the instruction-set paths.
    pub mod normal_block {
        pub use crate::sim::normal_block::{BlockNormals, LANE_KEY, LANES};
    }

    /// The 1024-box ziggurat's tables and squeeze, checked against their equations.
    pub mod normal_zig {
        pub use crate::sim::normal_zig::{LAYERS, ZIG_R, bisect_r, build, tables, wedge_squeeze};
    }

    /// The fading run's batch-size check, called on the pilot's configuration.
    pub mod validate {
        pub use crate::sim::validate::check_fading_batches;
    }
}

/// The solver's blocks tested one at a time: each against brute force, and
/// each surrogate as a global minorant at random points.
pub mod solver {
    /// The closed-form alpha, against a dense search.
    pub mod alpha {
        pub use crate::solver::alpha::{optimal_alpha, rate_in_alpha};
    }
    /// The sparse assembly, against Clarabel's triplet assembly bit for bit.
    pub mod csc_assembly {
        pub use crate::solver::csc_assembly::csc_from_row_ordered_triplets;
    }
    /// The finite-blocklength trajectory surrogate, tested as a minorant.
    pub mod fbl_surrogate {
        pub use crate::solver::fbl_surrogate::{
            fbl_trajectory_surrogate, fbl_trajectory_surrogate_against,
        };
    }
    /// The average-power multiplier search, at its edges.
    pub mod multiplier {
        pub use crate::solver::multiplier::allocate_average_power;
    }
    /// Alice's power block: coefficients, surrogate (a global lower bound) and step, against Clarabel.
    pub mod power_alice {
        pub use crate::solver::power_alice::{
            alice_power_coefficients, alice_power_surrogate, eve_term_slope, optimize_alice_power,
        };
    }
    /// Bob's AN power block: coefficients, marginal rate and step, checked by the KKT conditions.
    pub mod power_bob {
        pub use crate::solver::power_bob::{
            bob_marginal_rate, bob_power_coefficients, optimize_bob_power,
        };
    }
    /// The trajectory block: its surrogate (a minorant) and one step, also timed in the benches.
    pub mod trajectory {
        pub use crate::solver::trajectory::{
            TrajectoryStatus, TrajectoryStep, optimize_trajectory, optimize_trajectory_fbl,
            trajectory_surrogate, trajectory_surrogate_against,
        };
    }
}

/// HDF5 writers, tested directly: the atomic exclusive write, its refusal of non-finite values.
pub mod io {
    /// The low-level HDF5 writes.
    pub mod hdf5_file {
        pub use crate::io::hdf5_file::{put_f64_attr, put_f64_dataset, write_atomic};
    }
    /// The Monte-Carlo file writer, called without the CLI to find a monitor's columns in the file.
    pub mod montecarlo_file {
        pub use crate::io::montecarlo_file::write_report;
    }
}

/// The LDPC base graphs' tables, against 38.212.
pub mod coding {
    /// The lifting sizes and column counts of the base graphs.
    pub mod base_graph {
        pub use crate::coding::base_graph::{kb_columns, lifting_sizes};
    }
}

/// The security-gap design's thresholds, read on planted curves.
pub mod study {
    /// The reliability and security thresholds.
    pub mod security_gap_design {
        pub use crate::study::security_gap_design::{reliability_threshold, security_threshold};
    }
}
