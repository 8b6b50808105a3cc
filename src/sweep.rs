//! Parameter sweeps: a grid over (duration, P_ave, lambda), every scheme
//! solved at every grid point, in parallel and deterministically.

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::solver::{Scheme, Solution, solve_scheme};
use rayon::prelude::*;

/// Largest number of values one sweep axis may have.
pub const MAX_AXIS_POINTS: usize = 10_000;

/// Parse `start:stop:step` (inclusive of stop up to rounding) or a comma list.
pub fn parse_axis(field: &str, text: &str) -> Result<Vec<f64>> {
    let num = |s: &str| -> Result<f64> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| Error::input(field, format!("{s:?} is not a number")))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::input(field, format!("{s} is not a finite number")))
        }
    };
    let values = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(Error::input(
                field,
                format!("{text:?} is not a range; allowed: start:stop:step or a comma list"),
            ));
        }
        let (a, b, h) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if h <= 0.0 {
            return Err(Error::input(
                field,
                format!("step {h} of {text:?}; allowed: step > 0"),
            ));
        }
        if b < a {
            return Err(Error::input(
                field,
                format!("{text:?} has stop < start; allowed: start <= stop"),
            ));
        }
        let count = ((b - a) / h + 1e-9).floor() + 1.0;
        if count > MAX_AXIS_POINTS as f64 {
            return Err(Error::input(
                field,
                format!("{text:?} has {count} points; allowed: at most {MAX_AXIS_POINTS}"),
            ));
        }
        (0..count as usize).map(|k| a + k as f64 * h).collect()
    } else {
        text.split(',').map(num).collect::<Result<Vec<f64>>>()?
    };
    if values.is_empty() || values.len() > MAX_AXIS_POINTS {
        return Err(Error::input(
            field,
            format!("{} values; allowed: 1..={MAX_AXIS_POINTS}", values.len()),
        ));
    }
    Ok(values)
}

/// The axes of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub duration_s: Vec<f64>,
    pub p_ave_dbm: Vec<f64>,
    pub lambda: Vec<f64>,
    pub schemes: Vec<Scheme>,
}

impl Grid {
    /// Number of (duration, P_ave, lambda) points.
    pub fn points(&self) -> usize {
        self.duration_s.len() * self.p_ave_dbm.len() * self.lambda.len()
    }

    /// The scenario of grid point `k` (row-major over duration, P_ave, lambda).
    pub fn scenario(&self, base: &Scenario, k: usize) -> Scenario {
        let nl = self.lambda.len();
        let np = self.p_ave_dbm.len();
        let mut s = base.clone();
        s.mobility.duration_s = self.duration_s[k / (np * nl)];
        s.power.p_ave_dbm = self.p_ave_dbm[(k / nl) % np];
        s.power.lambda = self.lambda[k % nl];
        s
    }

    /// Validate every grid point's scenario; the error names the sweep flag.
    pub fn validate(&self, base: &Scenario) -> Result<()> {
        for k in 0..self.points() {
            let s = self.scenario(base, k);
            if let Err(Error::Input { field, message }) = s.validate() {
                let flag = match field.as_str() {
                    "mobility.duration_s" => "--duration",
                    "power.p_ave_dbm" => "--p-ave-dbm",
                    "power.lambda" => "--lambda",
                    _ => "",
                };
                let field = if flag.is_empty() {
                    field
                } else {
                    format!("{flag} ({field})")
                };
                return Err(Error::Input { field, message });
            }
        }
        Ok(())
    }
}

/// Solve every scheme at every grid point; `done` is called after each point.
/// Results are indexed [point][scheme] and do not depend on the thread count.
pub fn run_sweep(
    base: &Scenario,
    grid: &Grid,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<Solution>>> {
    grid.validate(base)?;
    (0..grid.points())
        .into_par_iter()
        .map(|k| {
            let sc = grid.scenario(base, k);
            let sys = sc.system()?;
            let sols = grid
                .schemes
                .iter()
                .map(|&s| solve_scheme(&sys, s, (&sc.solver).into()))
                .collect();
            done();
            Ok(sols)
        })
        .collect()
}

/// Monte-Carlo summary of one (grid point, scheme).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepMc {
    pub asr_empirical: f64,
    pub asr_empirical_stderr: f64,
    pub asr_joint_eve_analytic: f64,
    pub asr_joint_eve_empirical: f64,
    pub asr_joint_eve_stderr: f64,
    pub max_abs_z: f64,
}

/// Simulate every solved schedule of a sweep; work item (point k, scheme s)
/// uses random stream `k * 8 + s`, so results do not depend on the threads.
pub fn simulate_sweep(
    base: &Scenario,
    grid: &Grid,
    results: &[Vec<Solution>],
    cfg: &crate::sim::SimConfig,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<SweepMc>>> {
    results
        .par_iter()
        .enumerate()
        .map(|(k, row)| {
            let sys = grid.scenario(base, k).system()?;
            let out = row
                .iter()
                .map(|sol| {
                    let c = crate::sim::SimConfig {
                        stream: k as u64 * 8 + sol.scheme.index(),
                        eve: crate::sim::EveMode::Both,
                        ..cfg.clone()
                    };
                    let r = crate::sim::simulate_schedule(
                        &sol.scheme.system(&sys),
                        &sol.schedule,
                        &c,
                        None,
                    )?;
                    Ok(SweepMc {
                        asr_empirical: r.asr_empirical.unwrap_or(0.0),
                        asr_empirical_stderr: r.asr_empirical_stderr.unwrap_or(0.0),
                        asr_joint_eve_analytic: r.asr_joint_eve_analytic.unwrap_or(0.0),
                        asr_joint_eve_empirical: r.asr_joint_eve_empirical.unwrap_or(0.0),
                        asr_joint_eve_stderr: r.asr_joint_eve_stderr.unwrap_or(0.0),
                        max_abs_z: r.max_abs_z,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            done();
            Ok(out)
        })
        .collect()
}
