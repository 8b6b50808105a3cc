//! `uavsec sweep`: the grid of solves, written to HDF5.

use super::args::SweepArgs;
use super::{emit, progress_bar};
use crate::error::{Error, Result};
use crate::io::hdf5_file::{check_output_path, write_atomic, write_provenance};
use crate::io::sweep_file::write_sweep;
use crate::io::{Overrides, Provenance, load_scenario};
use crate::solver::parse_schemes;
use crate::sweep::{Grid, parse_axis, run_sweep};
use std::fmt::Write;

/// Run `sweep`.
pub fn run(a: &SweepArgs) -> Result<i32> {
    let base = Overrides {
        slots: a.slots,
        eta: a.eta,
        seed: a.seed,
        ..Overrides::default()
    }
    .apply(load_scenario(a.scenario.as_deref())?)?;
    let axis = |flag: &str, v: &Option<String>, default: f64| -> Result<Vec<f64>> {
        match v {
            Some(t) => parse_axis(flag, t),
            None => Ok(vec![default]),
        }
    };
    let grid = Grid {
        duration_s: axis("--duration", &a.duration, base.mobility.duration_s)?,
        p_ave_dbm: axis("--p-ave-dbm", &a.p_ave_dbm, base.power.p_ave_dbm)?,
        lambda: axis("--lambda", &a.lambda, base.power.lambda)?,
        schemes: parse_schemes(&a.scheme)?,
    };
    if a.trials.is_some() {
        return Err(Error::input(
            "--trials",
            "the Monte Carlo in sweeps is not available in this build",
        ));
    }
    let Some(path) = &a.output.output else {
        return Err(Error::input("--output", "sweep needs --output FILE.h5"));
    };
    check_output_path(path, a.output.force)?;
    grid.validate(&base)?;
    let bar = progress_bar(grid.points() as u64, "grid points", a.quiet);
    let results = run_sweep(&base, &grid, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let prov = Provenance::now(&base, 0, rayon::current_num_threads());
    write_atomic(path, a.output.force, |f| {
        write_provenance(f, &prov, "sweep")?;
        write_sweep(f, &grid, &results, None)
    })?;
    let mut out = String::new();
    writeln!(
        out,
        "{:>10} {:>10} {:>7} {:<8} {:>12}",
        "T (s)", "P_ave(dBm)", "lambda", "scheme", "ASR"
    )
    .ok();
    for (k, row) in results.iter().enumerate() {
        let sc = grid.scenario(&base, k);
        for s in row {
            writeln!(
                out,
                "{:>10} {:>10} {:>7} {:<8} {:>12.6}",
                sc.mobility.duration_s,
                sc.power.p_ave_dbm,
                sc.power.lambda,
                s.scheme.name(),
                s.asr
            )
            .ok();
        }
    }
    writeln!(out, "wrote {}", path.display()).ok();
    emit(&out)?;
    Ok(0)
}
