//! Command-line interface: argument parsing and the subcommands.

mod args;
mod asr;
mod compare;
mod impairment_args;
mod merge;
mod monitor_args;
mod montecarlo;
mod overrides;
mod scenario_args;
mod security_gap;
mod simulate;
mod simulate_coded;
mod simulate_table;
mod solution_json;
mod solve;
mod sweep;
mod validate;
mod validate_coded;

use crate::error::Error;
use args::{Cli, Command};
use clap::Parser;
use std::ffi::OsString;

/// The objects `simulate --json` and `validate --json` print, for another
/// front (the Python bindings, python/) to give the same bits.
pub use simulate::{Done as SimulateRun, fbl_settings, fbl_worlds, json_report as simulate_json};
pub use solution_json::{evaluated_asr, solution_json};
pub use solve::solve_json;
pub use validate::json_report as validate_json;

/// The clap command tree of the tool (for tests and docs: every subcommand and flag).
pub fn command() -> clap::Command {
    <Cli as clap::CommandFactory>::command()
}

/// Exit status of a run whose verdict is "fail" (e.g. `validate`).
pub const EXIT_FAIL: i32 = 3;

/// Run the tool with `argv`; return the process exit status
/// (0 success, 1 internal error, 2 bad input or usage, 3 validation failed).
pub fn run<I, T>(argv: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(argv) {
        Ok(c) => c,
        Err(e) => {
            let code = e.exit_code();
            let _ = e.print();
            return code;
        }
    };
    // The process's one rayon pool, sized by --threads: every parallel loop of
    // the command (solves, simulation work items, sweep points) runs on it.
    let threads = match &cli.command {
        Command::Sweep(a) => a.threads,
        Command::Simulate(a) => a.mc.threads,
        Command::Validate(a) => a.mc.threads,
        Command::SecurityGap(a) => a.threads,
        _ => None,
    };
    let dispatch = || match &cli.command {
        Command::Asr(a) => asr::run(a),
        Command::Solve(a) => solve::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Validate(a) => validate::run(a),
        Command::SecurityGap(a) => security_gap::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Compare(a) => compare::run(a),
        Command::CheckFile(a) => check_file(a),
    };
    let result = crate::study::with_pool(threads, dispatch).and_then(|r| r);
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("uavsec: {e}");
            e.exit_code()
        }
    }
}

/// `check-file`, the child of io::untrusted: check the file; a refusal's
/// field and message go to stdout on two lines, exit 2.
fn check_file(a: &args::CheckFileArgs) -> Result<i32, Error> {
    use crate::io::untrusted::{FileKind, check_here};
    let kind = match a.kind.as_str() {
        "sweep" => FileKind::Sweep,
        "schedule" => FileKind::Schedule,
        other => {
            return Err(Error::input(
                "--kind",
                format!("{other:?}; allowed: sweep, schedule"),
            ));
        }
    };
    match check_here(&a.path, kind) {
        Ok(()) => Ok(0),
        Err(Error::Input { field, message }) => {
            emit(&format!("{field}\n{message}\n"))?;
            Ok(2)
        }
        Err(e) => Err(e),
    }
}

/// Write `text` to stdout; a closed pipe (e.g. `| head`) is not an error.
fn emit(text: &str) -> Result<(), Error> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Error::internal(format!("cannot write to stdout: {e}"))),
    }
}

/// The schemes of `--scheme`, each at most once (checked before any computation:
/// a repeated scheme would collide in the output file).
fn distinct_schemes(text: &str) -> Result<Vec<crate::solver::Scheme>, Error> {
    let schemes = crate::solver::parse_schemes(text)?;
    for (k, s) in schemes.iter().enumerate() {
        if schemes[..k].contains(s) {
            return Err(Error::input(
                "--scheme",
                format!("{s} is listed twice in {text:?}; allowed: each scheme at most once"),
            ));
        }
    }
    Ok(schemes)
}

/// Print a JSON value on stdout.
fn print_json(v: &serde_json::Value) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(v).map_err(|e| Error::internal(e.to_string()))?;
    emit(&(text + "\n"))
}

/// A progress bar on stderr, hidden with `quiet` or when stderr is not a terminal.
fn progress_bar(len: u64, unit: &str, quiet: bool) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template(&format!(
        "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {unit} (eta {{eta}})"
    ))
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}
