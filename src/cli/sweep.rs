//! `uavsec sweep`: a grid of solves (and simulations) streamed into HDF5.

use super::args::SweepArgs;
use super::montecarlo::{parse_trials, precision};
use super::{emit, progress_bar};
use crate::error::{Error, Result};
use crate::io::load_scenario;
use crate::io::sweep_file::{SweepWriter, read_done};
use crate::io::sweep_output::{create_sweep_output, reopen_sweep_output, sweep_header};
use crate::scenario::Scenario;
use crate::sim::SimConfig;
use crate::sim::config::DEFAULT_TRIALS;
use crate::sweep::{Axis, Grid, MAX_SHARDS, Outcome, parse_axis};
use crate::sweep::{DryRunEstimate, SweepPlan};
use std::path::Path;

/// The grid: the shorthands (in the order duration, P_ave, lambda), then every --axis.
fn grid(a: &SweepArgs, base: &Scenario) -> Result<Grid> {
    let mut axes = Vec::new();
    for (flag, field, v) in [
        ("--duration-s", "mobility.duration_s", &a.duration),
        ("--p-ave-dbm", "power.p_ave_dbm", &a.p_ave_dbm),
        ("--lambda", "power.lambda", &a.lambda),
    ] {
        if let Some(t) = v {
            axes.push(Axis {
                field: field.into(),
                flag: flag.into(),
                values: parse_axis(flag, t)?,
            });
        }
    }
    for spec in &a.axis {
        let Some((field, values)) = spec.split_once('=') else {
            return Err(Error::input(
                "--axis",
                format!("{spec:?}; allowed: FIELD=start:stop:step or FIELD=v1,v2,..."),
            ));
        };
        let field = field.trim();
        let flag = format!("--axis {field}");
        axes.push(Axis {
            field: field.into(),
            flag: "--axis".into(),
            values: parse_axis(&flag, values)?,
        });
    }
    if axes.is_empty() {
        axes.push(Axis {
            field: "mobility.duration_s".into(),
            flag: "--duration-s".into(),
            values: vec![base.mobility.duration_s],
        });
    }
    Ok(Grid {
        axes,
        schemes: a.scheme.schemes.clone(),
    })
}

/// `--shard K/N` as (K, N), 0 <= K < N <= 100000.
fn shard(a: &SweepArgs) -> Result<(u64, u64)> {
    let Some(s) = &a.shard else { return Ok((0, 1)) };
    let bad = || {
        Error::input(
            "--shard",
            format!("{s:?}; allowed: K/N with integers 0 <= K < N <= {MAX_SHARDS}"),
        )
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (u64, u64) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n || n > MAX_SHARDS {
        return Err(bad());
    }
    Ok((k, n))
}

/// The Monte Carlo of `--trials` (checked with the plan).
fn mc_config(a: &SweepArgs, base: &Scenario) -> Result<Option<SimConfig>> {
    let (target_stderr, max_trials) = precision(base, a.trials.as_deref(), &a.precision)?;
    let trials = match (&a.trials, target_stderr) {
        (Some(t), _) => parse_trials(t)?,
        (None, Some(_)) => DEFAULT_TRIALS,
        (None, None) => return Ok(None),
    };
    Ok(Some(SimConfig {
        trials,
        threads: a.threads,
        target_stderr,
        max_trials,
        ..SimConfig::from_scenario(base)
    }))
}

/// The checked plan of these arguments.
fn plan(a: &SweepArgs) -> Result<SweepPlan> {
    let base = a
        .fixed
        .overrides()
        .apply(load_scenario(a.scenario.as_deref())?)?;
    let base = a.impairments.apply(base)?;
    let base = a.monitors.apply(base)?;
    let grid = grid(a, &base)?;
    if grid
        .axes
        .iter()
        .any(|x| x.field == "simulation.target_stderr")
    {
        return Err(Error::input(
            "--axis simulation.target_stderr",
            "the precision target is one per sweep; allowed: --target-stderr X (or the base scenario's value)",
        ));
    }
    // Several Eves: every point's designs are for and against the worst Eve
    // (the solver's EveSpec); with the Monte Carlo the file adds the worst
    // Eve's arrays (sweep/eves.rs).
    let mc = mc_config(a, &base)?;
    // The file's scenario (its identity for --resume and merge) records the target.
    let mut base = base;
    base.simulation.target_stderr = mc.as_ref().and_then(|c| c.target_stderr);
    let shard = shard(a)?;
    SweepPlan::new(base, grid, mc, shard)
}

/// Run `sweep` (on the process's pool, sized by --threads).
pub(super) fn run(a: &SweepArgs) -> Result<i32> {
    let p = plan(a)?;
    if a.dry_run {
        return dry_run(&p);
    }
    let Some(path) = a.output.output.as_deref() else {
        return Err(Error::input("--output", "sweep needs --output FILE.h5"));
    };
    sweep(a, path, &p)
}

/// Print the size (grid and this shard, with its number of distinct designs,
/// each solved once) and a time estimate from a short calibration.
fn dry_run(p: &SweepPlan) -> Result<i32> {
    let e = DryRunEstimate::of(p)?;
    emit(&format!(
        "points {}\nsolves {}\nsimulated_symbols {:.6e}\nshard {}/{}\nshard_points {}\nshard_solves {}\nshard_designs {}\nshard_simulated_symbols {:.6e}\nthreads {}\ncalibration_solve_seconds {:.3}\ncalibration_simulate_seconds {:.3}\nestimated_seconds {:.1}\n",
        p.counts.points,
        p.counts.solves,
        p.counts.symbols,
        p.shard.0,
        p.shard.1,
        e.shard_points,
        e.shard_solves,
        e.shard_designs,
        e.shard_symbols,
        e.threads as f64,
        e.calibration_solve_seconds,
        e.calibration_simulate_seconds,
        e.estimated_seconds
    ))?;
    Ok(0)
}

fn sweep(a: &SweepArgs, path: &Path, p: &SweepPlan) -> Result<i32> {
    // With --force the replaced file's lock is held until the run ends.
    let (f, _replaced) = if a.resume {
        (reopen_sweep_output(path, p)?, None)
    } else {
        let t = create_sweep_output(path, a.output.force, p)?;
        (t.file, Some(t.replaced))
    };
    let done = read_done(
        &f.group("sweep")
            .map_err(|e| Error::internal(format!("HDF5 sweep: {e}")))?,
    )?;
    let mine = p.shard_points();
    let pending: Vec<usize> = mine.iter().copied().filter(|&k| done[k] == 0).collect();
    let bar = progress_bar(pending.len() as u64, "grid points", a.quiet);
    let h = sweep_header(p);
    let mut writer = SweepWriter::new(f, path, &h)?;
    let (mut finished, mut skipped) = (0usize, 0usize);
    let ran = p.run(&pending, |r| {
        writer.write_point(&r)?;
        finished += 1;
        skipped += usize::from(matches!(r.outcome, Outcome::Skipped(_)));
        bar.inc(1);
        Ok(())
    });
    bar.finish_and_clear();
    ran.and_then(|()| writer.finish()).map_err(|e| match e {
        Error::Environment(m) => Error::environment(format!(
            "{m}; the points marked done in {} are durable: free space and run the same \
             command with --resume to compute the others",
            path.display()
        )),
        other => other,
    })?;
    emit(&format!(
        "points {} (shard {}/{}: {} computed now, {} skipped as invalid, {} already done)\n",
        p.counts.points,
        p.shard.0,
        p.shard.1,
        finished,
        skipped,
        mine.len() - pending.len()
    ))?;
    eprintln!("wrote {}", path.display());
    Ok(0)
}
