//! `uavsec sweep`: the grid of solves, written to HDF5.

use super::args::SweepArgs;
use super::montecarlo::parse_trials;
use super::{emit, progress_bar};
use crate::error::{Error, Result};
use crate::io::hdf5_file::{check_output_path, write_atomic, write_provenance};
use crate::io::sweep_file::{SweepMonteCarlo, write_sweep};
use crate::io::{Provenance, load_scenario};
use crate::solver::parse_schemes;
use crate::sweep::{Grid, SweepMc, parse_axis, run_sweep, simulate_sweep};
use std::fmt::Write;

/// Run `sweep`.
pub fn run(a: &SweepArgs) -> Result<i32> {
    let base = a
        .fixed
        .overrides()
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
    let mc_cfg = match &a.trials {
        None => None,
        Some(t) => {
            let trials = parse_trials(t)?;
            let cfg = crate::sim::SimConfig {
                trials,
                ..crate::sim::SimConfig::from_scenario(&base)
            };
            if trials < 3 * cfg.batches as u64 {
                return Err(Error::input(
                    "--trials",
                    format!("{trials} is too few; allowed: >= {}", 3 * cfg.batches),
                ));
            }
            Some(cfg)
        }
    };
    let Some(path) = &a.output.output else {
        return Err(Error::input("--output", "sweep needs --output FILE.h5"));
    };
    check_output_path(path, a.output.force)?;
    grid.validate(&base)?;
    let bar = progress_bar(grid.points() as u64, "grid points", a.quiet);
    let results = run_sweep(&base, &grid, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let mc = match &mc_cfg {
        None => None,
        Some(cfg) => {
            let bar = progress_bar(grid.points() as u64, "grid points simulated", a.quiet);
            let m = simulate_sweep(&base, &grid, &results, cfg, &|| bar.inc(1))?;
            bar.finish_and_clear();
            let flat = |f: fn(&SweepMc) -> f64| {
                m.iter().flat_map(|r| r.iter().map(f)).collect::<Vec<f64>>()
            };
            Some(SweepMonteCarlo {
                arrays: vec![
                    ("asr_empirical", flat(|x| x.asr_empirical), "bit/s/Hz"),
                    (
                        "asr_empirical_stderr",
                        flat(|x| x.asr_empirical_stderr),
                        "bit/s/Hz",
                    ),
                    (
                        "asr_joint_eve_analytic",
                        flat(|x| x.asr_joint_eve_analytic),
                        "bit/s/Hz",
                    ),
                    (
                        "asr_joint_eve_empirical",
                        flat(|x| x.asr_joint_eve_empirical),
                        "bit/s/Hz",
                    ),
                    (
                        "asr_joint_eve_stderr",
                        flat(|x| x.asr_joint_eve_stderr),
                        "bit/s/Hz",
                    ),
                    ("max_abs_z", flat(|x| x.max_abs_z), "1"),
                ],
            })
        }
    };
    let trials = mc_cfg.as_ref().map(|c| c.trials).unwrap_or(0);
    let prov = Provenance::now(&base, trials, rayon::current_num_threads());
    write_atomic(path, a.output.force, |f| {
        write_provenance(f, &prov, "sweep")?;
        write_sweep(f, &grid, &results, mc.as_ref())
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
