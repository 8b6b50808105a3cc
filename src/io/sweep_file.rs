//! A sweep in HDF5: `/sweep` with the axis datasets (duration_s, p_ave_dbm,
//! lambda, scheme) and arrays indexed by them.

use super::hdf5_file::{group, put_f64_array, put_f64_dataset, put_str_attr, put_str_dataset};
use crate::error::Result;
use crate::solver::Solution;
use crate::sweep::Grid;
use hdf5::File;

/// Extra per-(point, scheme) arrays from the Monte Carlo, row-major like `asr`.
pub struct SweepMonteCarlo<'a> {
    pub arrays: Vec<(&'a str, Vec<f64>, &'a str)>,
}

/// Write the sweep results under `/sweep`.
pub fn write_sweep(
    f: &File,
    grid: &Grid,
    results: &[Vec<Solution>],
    mc: Option<&SweepMonteCarlo>,
) -> Result<()> {
    let g = group(f, "sweep")?;
    put_f64_dataset(&g, "duration_s", &grid.duration_s, "s")?;
    put_f64_dataset(&g, "p_ave_dbm", &grid.p_ave_dbm, "dBm")?;
    put_f64_dataset(&g, "lambda", &grid.lambda, "1")?;
    let names: Vec<&str> = grid.schemes.iter().map(|s| s.name()).collect();
    put_str_dataset(&g, "scheme", &names)?;
    put_str_attr(&g, "axes", "duration_s,p_ave_dbm,lambda,scheme")?;
    let shape = [
        grid.duration_s.len(),
        grid.p_ave_dbm.len(),
        grid.lambda.len(),
        grid.schemes.len(),
    ];
    let axes = ["duration_s", "p_ave_dbm", "lambda", "scheme"];
    let flat = |f: &dyn Fn(&Solution) -> f64| -> Vec<f64> {
        results.iter().flat_map(|row| row.iter().map(f)).collect()
    };
    put_f64_array(&g, "asr", &flat(&|s| s.asr), &shape, "bit/s/Hz", &axes)?;
    put_f64_array(
        &g,
        "iterations",
        &flat(&|s| s.iterations as f64),
        &shape,
        "1",
        &axes,
    )?;
    put_f64_array(&g, "seconds", &flat(&|s| s.seconds), &shape, "s", &axes)?;
    let almost = flat(&|s| s.stats.almost_solved as f64);
    put_f64_array(&g, "trajectory_almost_solved", &almost, &shape, "1", &axes)?;
    let failed = flat(&|s| s.stats.trajectory_failures as f64);
    put_f64_array(&g, "trajectory_failures", &failed, &shape, "1", &axes)?;
    let rejected = flat(&|s| s.stats.rejected_steps as f64);
    put_f64_array(&g, "rejected_steps", &rejected, &shape, "1", &axes)?;
    let stops: Vec<String> = results
        .iter()
        .flat_map(|r| r.iter().map(|s| s.stop.label()))
        .collect();
    let stops: Vec<&str> = stops.iter().map(|s| s.as_str()).collect();
    put_str_dataset(&g, "stop_reason", &stops)?;
    put_str_attr(
        &g,
        "stop_reason_layout",
        "flattened row-major over duration_s,p_ave_dbm,lambda,scheme",
    )?;
    // Schedules: one more axis, the slot.
    let n = results
        .first()
        .and_then(|r| r.first())
        .map(|s| s.schedule.len())
        .unwrap_or(0);
    let mut shape5 = shape.to_vec();
    shape5.push(n);
    let axes5 = ["duration_s", "p_ave_dbm", "lambda", "scheme", "slot"];
    type Field = (&'static str, fn(&Solution) -> &Vec<f64>, &'static str);
    let fields: [Field; 5] = [
        ("x", |s| &s.schedule.x, "m"),
        ("y", |s| &s.schedule.y, "m"),
        ("pa", |s| &s.schedule.pa, "W"),
        ("pb", |s| &s.schedule.pb, "W"),
        ("alpha", |s| &s.schedule.alpha, "1"),
    ];
    for (name, get, units) in fields {
        let data: Vec<f64> = results
            .iter()
            .flatten()
            .flat_map(|s| get(s).iter().copied())
            .collect();
        put_f64_array(&g, name, &data, &shape5, units, &axes5)?;
    }
    // Convergence: true ASR per iteration, padded with the final value to the
    // longest run (the `iterations` array says where each run stopped).
    let longest = results
        .iter()
        .flatten()
        .map(|s| s.history.len())
        .max()
        .unwrap_or(1);
    let history: Vec<f64> = results
        .iter()
        .flatten()
        .flat_map(|s| (0..longest).map(move |k| s.history[k.min(s.history.len() - 1)]))
        .collect();
    let mut shape_h = shape.to_vec();
    shape_h.push(longest);
    let axes_h = ["duration_s", "p_ave_dbm", "lambda", "scheme", "iteration"];
    put_f64_array(&g, "history", &history, &shape_h, "bit/s/Hz", &axes_h)?;
    if let Some(mc) = mc {
        for (name, data, units) in &mc.arrays {
            put_f64_array(&g, name, data, &shape, units, &axes)?;
        }
    }
    Ok(())
}
