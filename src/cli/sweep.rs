//! `uavsec sweep`: a grid of solves (and simulations) streamed into HDF5.

use super::args::SweepArgs;
use super::montecarlo::parse_trials;
use super::{emit, progress_bar};
use crate::error::{Error, Result};
use crate::io::hdf5_file::{check_output_path, write_provenance};
use crate::io::sweep_file::{SweepHeader, create_sweep, read_done, write_point};
use crate::io::sweep_merge::{attr_text, open_sweep};
use crate::io::{Provenance, load_scenario};
use crate::scenario::Scenario;
use crate::sim::SimConfig;
use crate::sim::runner::MAX_THREADS;
use crate::solver::parse_schemes;
use crate::sweep::{
    Axis, Counts, Grid, Outcome, compute_point, design_groups, parse_axis, run_points,
    scenario_table,
};
use std::path::Path;
use std::time::Instant;

/// The grid: the shorthands (in the order duration, P_ave, lambda), then every --axis.
fn grid(a: &SweepArgs, base: &Scenario) -> Result<Grid> {
    let mut axes = Vec::new();
    for (flag, field, v) in [
        ("--duration", "mobility.duration_s", &a.duration),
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
            flag: "--duration".into(),
            values: vec![base.mobility.duration_s],
        });
    }
    Ok(Grid {
        axes,
        schemes: parse_schemes(&a.scheme)?,
    })
}

/// `--shard K/N` as (K, N), 0 <= K < N <= 100000.
fn shard(a: &SweepArgs) -> Result<(u64, u64)> {
    let Some(s) = &a.shard else { return Ok((0, 1)) };
    let bad = || {
        Error::input(
            "--shard",
            format!("{s:?}; allowed: K/N with integers 0 <= K < N <= 100000"),
        )
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (u64, u64) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n || n > 100_000 {
        return Err(bad());
    }
    Ok((k, n))
}

fn mc_config(a: &SweepArgs, base: &Scenario) -> Result<Option<SimConfig>> {
    let Some(t) = &a.trials else { return Ok(None) };
    let trials = parse_trials(t)?;
    let cfg = SimConfig {
        trials,
        ..SimConfig::from_scenario(base)
    };
    if trials < 3 * cfg.batches as u64 {
        return Err(Error::input(
            "--trials",
            format!("{trials} is too few; allowed: >= {}", 3 * cfg.batches),
        ));
    }
    Ok(Some(cfg))
}

fn threads(a: &SweepArgs) -> Result<Option<usize>> {
    match a.threads {
        None => Ok(None),
        Some(n) if n >= 1 && n as u64 <= MAX_THREADS as u64 => Ok(Some(n as usize)),
        Some(n) => Err(Error::input(
            "--threads",
            format!("{n} is out of range; allowed: 1..={MAX_THREADS}"),
        )),
    }
}

/// Everything `sweep` needs, checked before any work.
struct Plan {
    base: Scenario,
    grid: Grid,
    mc: Option<SimConfig>,
    shard: (u64, u64),
    counts: Counts,
    /// max_iterations + 1 over the base and any solver.max_iterations axis.
    history_length: usize,
}

fn plan(a: &SweepArgs) -> Result<Plan> {
    let base = a
        .fixed
        .overrides()
        .apply(load_scenario(a.scenario.as_deref())?)?;
    let grid = grid(a, &base)?;
    let mc = mc_config(a, &base)?;
    let shard = shard(a)?;
    let history_length = grid
        .axes
        .iter()
        .filter(|a| a.field == "solver.max_iterations")
        .flat_map(|a| a.values.iter().copied())
        .fold(base.solver.max_iterations as f64, f64::max)
        .min(1e6) as usize
        + 1;
    let trials = mc.as_ref().map_or(0, |c| c.trials);
    let counts = grid.check_size(base.mobility.slots, history_length as u64, trials)?;
    grid.check_axes(&base)?;
    Ok(Plan {
        base,
        grid,
        mc,
        shard,
        counts,
        history_length,
    })
}

/// Run `sweep`.
pub fn run(a: &SweepArgs) -> Result<i32> {
    let p = plan(a)?;
    let n = threads(a)?;
    if !a.dry_run && a.output.output.is_none() {
        return Err(Error::input("--output", "sweep needs --output FILE.h5"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n.unwrap_or(0))
        .build()
        .map_err(|e| Error::internal(format!("thread pool: {e}")))?;
    pool.install(|| if a.dry_run { dry_run(&p) } else { sweep(a, &p) })
}

fn shard_points(p: &Plan) -> Vec<usize> {
    let (k, n) = p.shard;
    (k as usize..p.grid.points()).step_by(n as usize).collect()
}

/// Seconds to solve, and to simulate with `cal` trials, one point that is not
/// skipped (the first of up to five of the shard's points).
fn calibrate(p: &Plan, pts: &[usize], cal: Option<&SimConfig>) -> Result<(f64, f64)> {
    let table = scenario_table(&p.base)?;
    for &k in pts.iter().take(5) {
        let t0 = Instant::now();
        if let Outcome::Skipped(_) = compute_point(&table, &p.grid, k, None)?.outcome {
            continue;
        }
        let solve = t0.elapsed().as_secs_f64();
        let Some(cal) = cal else {
            return Ok((solve, 0.0));
        };
        let t1 = Instant::now();
        compute_point(&table, &p.grid, k, Some(cal))?;
        return Ok((solve, (t1.elapsed().as_secs_f64() - solve).max(0.0)));
    }
    Ok((0.0, 0.0))
}

/// Print the size (grid and this shard, with its number of distinct designs,
/// each solved once) and a time estimate from a short calibration: one point
/// solved, and simulated with at most 2e4 trials.
fn dry_run(p: &Plan) -> Result<i32> {
    let pts = shard_points(p);
    let cal = p.mc.as_ref().map(|c| SimConfig {
        trials: c.trials.min(20_000),
        ..c.clone()
    });
    let (solve, mc) = calibrate(p, &pts, cal.as_ref())?;
    let scale =
        p.mc.as_ref()
            .zip(cal.as_ref())
            .map_or(0.0, |(c, k)| c.trials as f64 / k.trials as f64);
    let cores = rayon::current_num_threads() as f64;
    let share = pts.len() as f64 / p.counts.points.max(1) as f64;
    // The solve cache: one solve per distinct design of the shard.
    let designs = design_groups(&p.grid, &pts, true).len();
    let est = (solve * designs as f64 + mc * scale * pts.len() as f64) / cores;
    emit(&format!(
        "points {}\nsolves {}\nsimulated_symbols {:.6e}\nshard {}/{}\nshard_points {}\nshard_solves {}\nshard_designs {}\nshard_simulated_symbols {:.6e}\nthreads {}\ncalibration_solve_seconds {:.3}\ncalibration_simulate_seconds {:.3}\nestimated_seconds {:.1}\n",
        p.counts.points,
        p.counts.solves,
        p.counts.symbols,
        p.shard.0,
        p.shard.1,
        pts.len(),
        pts.len() * p.grid.schemes.len(),
        designs,
        p.counts.symbols * share,
        cores,
        solve,
        mc * scale,
        est
    ))?;
    Ok(0)
}

fn header<'a>(p: &'a Plan) -> SweepHeader<'a> {
    SweepHeader {
        grid: &p.grid,
        slots: p.base.mobility.slots as usize,
        history_length: p.history_length,
        trials: p.mc.as_ref().map_or(0, |c| c.trials),
        batches: p.mc.as_ref().map_or(0, |c| c.batches),
        scenario_toml: p.base.to_toml(),
        seed: p.base.simulation.seed,
        shard: p.shard,
    }
}

/// Create the output exclusively (replacing a regular file only with --force).
fn create_output(path: &Path, force: bool, p: &Plan) -> Result<hdf5::File> {
    check_output_path(path, force)?;
    if force && path.is_file() {
        std::fs::remove_file(path).map_err(|e| {
            Error::input(
                "--output",
                format!("cannot replace {}: {e}", path.display()),
            )
        })?;
    }
    let f = hdf5::File::create_excl(path).map_err(|e| {
        Error::input(
            "--output",
            format!("cannot create {} exclusively: {e}", path.display()),
        )
    })?;
    let prov = Provenance::now(&p.base, header(p).trials, rayon::current_num_threads());
    let made =
        write_provenance(&f, &prov, "sweep").and_then(|_| create_sweep(&f, &header(p)).map(|_| ()));
    if let Err(e) = made {
        drop(f);
        let _ = std::fs::remove_file(path);
        return Err(e);
    }
    f.flush()
        .map_err(|e| Error::internal(format!("HDF5 flush: {e}")))?;
    Ok(f)
}

/// Reopen a killed sweep's file; it must be the same sweep and shard.
fn reopen_output(path: &Path, p: &Plan) -> Result<hdf5::File> {
    let field = format!("--resume {}", path.display());
    {
        let (_f, g) = open_sweep(path)?;
        let probe = tempfile_header(p)?;
        let (_pf, pg) = open_sweep(probe.path())?;
        let mut names: Vec<&str> = crate::io::sweep_file::IDENTITY_ATTRS.to_vec();
        names.extend(["seed", "shard"]);
        for n in names {
            if attr_text(&g, n)? != attr_text(&pg, n)? {
                return Err(Error::input(
                    field,
                    format!("the file is a different sweep: `{n}` differs from these arguments"),
                ));
            }
        }
        if let Some(d) = crate::io::sweep_merge::identity_difference(&g, &pg)? {
            return Err(Error::input(
                field,
                format!("the file is a different sweep: {d} differ"),
            ));
        }
    }
    hdf5::File::open_rw(path).map_err(|e| Error::input(field, format!("cannot reopen: {e}")))
}

/// A throw-away file with this sweep's header, to compare against on --resume.
fn tempfile_header(p: &Plan) -> Result<TempFile> {
    let path = std::env::temp_dir().join(format!("uavsec-resume-probe-{}.h5", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let f =
        hdf5::File::create_excl(&path).map_err(|e| Error::internal(format!("probe file: {e}")))?;
    let t = TempFile(path);
    create_sweep(
        &f,
        &SweepHeader {
            grid: &Grid {
                axes: p
                    .grid
                    .axes
                    .iter()
                    .map(|a| Axis {
                        values: a.values.clone(),
                        ..a.clone()
                    })
                    .collect(),
                schemes: p.grid.schemes.clone(),
            },
            ..header(p)
        },
    )?;
    Ok(t)
}

struct TempFile(std::path::PathBuf);
impl TempFile {
    fn path(&self) -> &Path {
        &self.0
    }
}
impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn sweep(a: &SweepArgs, p: &Plan) -> Result<i32> {
    let path = a.output.output.as_deref().unwrap_or(Path::new(""));
    let f = if a.resume {
        reopen_output(path, p)?
    } else {
        create_output(path, a.output.force, p)?
    };
    let done = read_done(
        &f.group("sweep")
            .map_err(|e| Error::internal(format!("HDF5 sweep: {e}")))?,
    )?;
    let pending: Vec<usize> = shard_points(p)
        .into_iter()
        .filter(|&k| done[k] == 0)
        .collect();
    let table = scenario_table(&p.base)?;
    let bar = progress_bar(pending.len() as u64, "grid points", a.quiet);
    let h = header(p);
    let (mut finished, mut skipped) = (0usize, 0usize);
    // The solve cache: one solve per distinct design among this shard's points.
    let groups = design_groups(&p.grid, &pending, true);
    run_points(&table, &p.grid, &groups, p.mc.as_ref(), |r| {
        write_point(&f, &h, &r)?;
        finished += 1;
        skipped += usize::from(matches!(r.outcome, Outcome::Skipped(_)));
        bar.inc(1);
        Ok(())
    })?;
    bar.finish_and_clear();
    f.close()
        .map_err(|e| Error::internal(format!("HDF5 close: {e}")))?;
    emit(&format!(
        "points {} (shard {}/{}: {} computed now, {} skipped as invalid, {} already done)\n",
        p.counts.points,
        p.shard.0,
        p.shard.1,
        finished,
        skipped,
        shard_points(p).len() - pending.len()
    ))?;
    eprintln!("wrote {}", path.display());
    Ok(0)
}
