//! clap definitions of the subcommands and the shared scenario options.

pub(super) use super::impairment_args::ImpairmentArgs;
use super::monitor_args::MonitorArgs;
pub(super) use super::scenario_args::{FixedOverrides, ScenarioArgs};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "uavsec",
    version,
    about = "Physical-layer security of AN-aided UAV links: JTDORA solver, link-level Monte Carlo, HDF5 export",
    after_help = "Exit status: 0 success, 1 internal error, 2 bad input or usage, 3 validation failed."
)]
pub(super) struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub(super) enum Command {
    /// ASR of the ANERA point (baseline trajectory, average powers, alpha_bar).
    Asr(AsrArgs),
    /// Solve JTDORA and/or the benchmark schemes (BCD / SCA).
    Solve(SolveArgs),
    /// Solve (and optionally simulate) over a grid of any numeric scenario fields.
    Sweep(SweepArgs),
    /// Solve, then simulate the two-phase protocol symbol by symbol (Monte Carlo).
    Simulate(SimulateArgs),
    /// Check the closed forms of gamma_B and gamma_E against the Monte Carlo, slot by slot.
    Validate(ValidateArgs),
    /// BLER and secret-bit BER of one packet code against SINR (AWGN test channel): the security gap.
    SecurityGap(SecurityGapArgs),
    /// Merge the shard files of one sweep (`sweep --shard K/N`) into one file.
    Merge(MergeArgs),
    /// Compare the data arrays of two sweep files bit for bit (exit 0 same, 3 different).
    Compare(CompareArgs),
    /// Internal: read and check an untrusted file (run as a child process, io::untrusted).
    #[command(hide = true)]
    CheckFile(CheckFileArgs),
}

#[derive(Debug, Args)]
pub(super) struct CheckFileArgs {
    /// `sweep` or `schedule`.
    #[arg(long)]
    pub kind: String,
    pub path: PathBuf,
}

#[derive(Debug, Args)]
pub(super) struct AsrArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Also print R_sec per slot.
    #[arg(long)]
    pub per_slot: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub(super) struct SolveArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Scheme: JTDORA, ANOPC, ANTD, ANERA, TDPC, RJTDORA, RTDPC, a comma list,
    /// or all (the paper's five).
    #[arg(long, default_value = "all", value_name = "NAME|all", value_parser = scheme_list)]
    pub scheme: SchemeList,
    /// Also print the per-slot schedules (JSON: the `schedule` objects).
    #[arg(long)]
    pub per_slot: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// HDF5 output.
#[derive(Debug, Args, Clone)]
pub(super) struct OutputArgs {
    /// Write the results to this HDF5 file (atomically; see docs/hdf5-layout.md).
    #[arg(long, value_name = "FILE.h5")]
    pub output: Option<PathBuf>,
    /// Overwrite an existing --output file.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub(super) struct SweepArgs {
    /// Scenario file (TOML); the built-in Table-1 scenario when omitted.
    #[arg(value_name = "SCENARIO")]
    pub scenario: Option<PathBuf>,
    /// An axis: FIELD=start:stop:step or FIELD=v1,v2,... for any numeric scenario
    /// field by dotted TOML name (e.g. geometry.eve_xy_m.x=-200:200:10); repeatable.
    #[arg(long = "axis", value_name = "FIELD=SPEC", allow_hyphen_values = true)]
    pub axis: Vec<String>,
    /// Mission times (s): start:stop:step or a comma list (axis mobility.duration_s). (`--duration`: a hidden alias for one release.)
    #[arg(
        long = "duration-s",
        alias = "duration",
        value_name = "RANGE",
        allow_hyphen_values = true
    )]
    pub duration: Option<String>,
    /// Average powers (dBm): start:stop:step or a comma list (axis power.p_ave_dbm).
    #[arg(long = "p-ave-dbm", value_name = "RANGE", allow_hyphen_values = true)]
    pub p_ave_dbm: Option<String>,
    /// Alice's shares lambda: start:stop:step or a comma list (axis power.lambda).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub lambda: Option<String>,
    #[command(flatten)]
    pub fixed: FixedOverrides,
    /// The impairment flags of `simulate` and `validate` (what the Monte Carlo at every point simulates).
    #[command(flatten)]
    pub impairments: ImpairmentArgs,
    #[command(flatten)]
    pub monitors: MonitorArgs,
    /// Scheme: JTDORA, ANOPC, ANTD, ANERA, TDPC, RJTDORA, RTDPC, a comma list,
    /// or all (the paper's five).
    #[arg(long, default_value = "all", value_name = "NAME|all", value_parser = scheme_list)]
    pub scheme: SchemeList,
    /// Also run the Monte Carlo with this many symbols per slot at every point.
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub trials: Option<String>,
    #[command(flatten)]
    pub precision: PrecisionArgs,
    /// Worker threads, 1..=1024 (default: all cores); results do not depend on it.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = thread_count)]
    pub threads: Option<usize>,
    /// Compute only the points k with k mod N = K (0 <= K < N), into its own file.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Continue a killed sweep in its --output file (same arguments).
    #[arg(long)]
    pub resume: bool,
    /// Print the number of points, solves and symbols and a time estimate; compute nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Silence the progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub(super) struct MergeArgs {
    /// The merged file (created; refused if it exists unless --force).
    #[arg(value_name = "OUT.h5")]
    pub output: PathBuf,
    /// The shard files (`sweep --shard K/N` outputs), every shard once.
    #[arg(value_name = "SHARD.h5", required = true)]
    pub shards: Vec<PathBuf>,
    /// Overwrite an existing OUT.h5.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub(super) struct CompareArgs {
    #[arg(value_name = "A.h5")]
    pub a: PathBuf,
    #[arg(value_name = "B.h5")]
    pub b: PathBuf,
}

/// Eavesdropper receivers to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum EveArg {
    Baseline,
    Joint,
    Both,
}

/// Information symbols.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum ModulationArg {
    Gaussian,
    Qpsk,
    #[value(name = "16qam")]
    Qam16,
    /// Coded packets only (--code nr-ldpc).
    #[value(name = "64qam")]
    Qam64,
    /// Coded packets only (--code nr-ldpc).
    #[value(name = "256qam")]
    Qam256,
}

/// The precision target of `simulate`, `validate` and `sweep` (docs/statistics.md
/// "A precision target").
#[derive(Debug, Args, Clone)]
pub(super) struct PrecisionArgs {
    /// Run until the standard error of the signed ASR is <= X (bit/s/Hz, in
    /// (0, 100]): a pilot round sizes a fresh main sample. Exclusive with --trials.
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub target_stderr: Option<String>,
    /// With --target-stderr: the most symbols per slot, pilot and main (default 1e7).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub max_trials: Option<String>,
}

/// Monte-Carlo options shared by `simulate` and `validate`.
#[derive(Debug, Args, Clone)]
pub(super) struct MonteCarloArgs {
    /// Symbols per slot: an integer >= 1 (1e5, 100000 and 1_000_000 are accepted;
    /// default 100000). Exclusive with --target-stderr.
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub trials: Option<String>,
    #[command(flatten)]
    pub precision: PrecisionArgs,
    /// Batches per slot for the batch-means standard errors (>= 2).
    #[arg(long, default_value_t = crate::sim::config::DEFAULT_BATCHES, value_name = "B")]
    pub batches: u32,
    /// Worker threads, 1..=1024 (default: all cores); results do not depend on it.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = thread_count)]
    pub threads: Option<usize>,
    /// Read the schedules from an earlier `solve` output instead of solving.
    #[arg(long, value_name = "FILE.h5")]
    pub schedule: Option<PathBuf>,
    /// Silence the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub impairments: ImpairmentArgs,
    #[command(flatten)]
    pub monitors: MonitorArgs,
}

#[derive(Debug, Args)]
pub(super) struct SimulateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub mc: MonteCarloArgs,
    /// Scheme: JTDORA, ANOPC, ANTD, ANERA, TDPC, RJTDORA, RTDPC, a comma list,
    /// or all (the paper's five).
    #[arg(long, default_value = "JTDORA", value_name = "NAME|all", value_parser = scheme_list)]
    pub scheme: SchemeList,
    /// Eavesdropper receivers: the paper's (baseline), phase I + II (joint), or both.
    #[arg(long, value_enum, default_value_t = EveArg::Both)]
    pub eve: EveArg,
    /// Information symbols (default gaussian); with --code, the coded
    /// packets' forced alphabet (qpsk, 16qam, 64qam, 256qam; overrides
    /// coding.modulation; gaussian cannot be coded).
    #[arg(long, value_enum)]
    pub modulation: Option<ModulationArg>,
    /// Also print the per-slot table.
    #[arg(long)]
    pub per_slot: bool,
    /// With --code: also find, per scheme, the smallest backoff on a 0.25 dB
    /// grid with Bob's mean BLER <= fbl.epsilon (one coded run per grid point).
    #[arg(long)]
    pub code_backoff_search: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub(super) struct ValidateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub mc: MonteCarloArgs,
    /// Scheme(s) whose schedules are checked: a name, a comma list, or all.
    #[arg(long, default_value = "JTDORA,ANERA", value_name = "NAME|all", value_parser = scheme_list)]
    pub scheme: SchemeList,
}

/// A parsed `--scheme` value: the schemes, each at most once.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SchemeList {
    pub schemes: Vec<crate::solver::Scheme>,
}

/// clap value parser of `--scheme` (names, a comma list, or `all`).
pub(super) fn scheme_list(text: &str) -> std::result::Result<SchemeList, String> {
    super::distinct_schemes(text)
        .map(|schemes| SchemeList { schemes })
        .map_err(|e| e.to_string())
}

/// clap value parser of `--threads`: an integer in 1..=MAX_THREADS.
pub(super) fn thread_count(text: &str) -> std::result::Result<usize, String> {
    use crate::sim::config::MAX_THREADS;
    let bad = || format!("{text:?} is out of range; allowed: an integer in 1..={MAX_THREADS}");
    match text.trim().parse::<i128>() {
        Ok(n) if n >= 1 && n <= MAX_THREADS as i128 => Ok(n as usize),
        _ => Err(bad()),
    }
}

#[derive(Debug, Args)]
pub(super) struct SecurityGapArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The code under test: MCS index 0..=27 of TS 38.214 Table 5.1.3.1-2 at
    /// fbl.blocklength channel uses. Exclusive with --from-slot.
    #[arg(long, value_name = "0..27", allow_negative_numbers = true)]
    pub mcs: Option<i64>,
    /// The code under test: that of JTDORA's typical designed slot on the
    /// scenario (the median by Bob's designed SINR of the sending slots), its
    /// MCS and coset bits.
    #[arg(long)]
    pub from_slot: bool,
    /// With --mcs: coset (random) bits of the K information bits (default 0).
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    pub random_bits: Option<i64>,
    /// SINR grid (dB): START:STOP:STEP or a comma list, strictly increasing.
    #[arg(
        long = "sinr-db",
        value_name = "GRID",
        allow_hyphen_values = true,
        default_value = "-10:20:0.5"
    )]
    pub sinr_db: String,
    /// Packets per SINR at most (1..=1e8); overrides coding.max_packets.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub max_packets: Option<i64>,
    /// Block errors that end a SINR point (1..=1e8); overrides coding.max_block_errors.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub max_block_errors: Option<i64>,
    /// Decoder iteration cap (1..=1000); overrides coding.max_iterations.
    #[arg(
        long = "coding-max-iterations",
        value_name = "N",
        allow_negative_numbers = true
    )]
    pub max_iterations: Option<i64>,
    /// Security criterion: secret-bit BER >= 0.5 - delta_s, delta_s in (0, 0.5).
    #[arg(long = "delta-s", value_name = "D", allow_negative_numbers = true, default_value_t = crate::study::security_gap::DEFAULT_DELTA_S)]
    pub delta_s: f64,
    /// Worker threads, 1..=1024 (default: all cores); results do not depend on it.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = thread_count)]
    pub threads: Option<usize>,
    /// Write the report to this file (.json or .h5), created exclusively.
    #[arg(long, alias = "out", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Overwrite an existing --output file.
    #[arg(long)]
    pub force: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}
