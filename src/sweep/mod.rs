//! Parameter sweeps: a grid over any numeric scenario fields (docs/hdf5-layout.md,
//! "Sweeps"), every scheme solved (and optionally simulated) at every point,
//! points keyed by their global row-major index so that shards, threads and
//! resumed runs give the same numbers.

pub(crate) mod coded;
mod eves;
mod field;
mod plan;
mod range;
mod run;

pub use eves::{SweepEveColumn, eves_columns, eves_columns_table, sweep_has_eves};
pub(crate) use field::check_field;
pub use field::{FieldValue, OPTIONAL_FIELDS, OptionalField, scenario_table, with_values};
pub use plan::{DryRunEstimate, SweepPlan};
pub use range::parse_axis;
pub use run::{Outcome, PointResult, compute_point, design_groups, run_points};
pub(crate) use run::{SweepFbl, SweepMc, sweep_has_fbl};

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::solver::Scheme;

/// Largest number of shards N of `--shard K/N`.
pub const MAX_SHARDS: u64 = 100_000;
/// Largest number of grid points of one sweep.
pub const MAX_POINTS: u64 = 1_000_000;
/// Largest number of solves (points x schemes) of one sweep.
pub const MAX_SOLVES: u64 = 2_000_000;
/// Largest number of per-slot values (solves x slots) of one sweep's arrays.
pub const MAX_SLOT_VALUES: u64 = 50_000_000;
/// Largest number of simulated symbols (solves x slots x trials) of one sweep.
pub const MAX_SYMBOLS: f64 = 1e14;

/// Points checked per axis value to tell an out-of-range value from a bad combination.
const MAX_VALUE_CHECKS: usize = 10_000;

/// One axis: a scenario field by dotted TOML name and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub field: String,
    /// The flag that set it (`--duration-s` or `--axis`), for error messages.
    pub flag: String,
    pub values: Vec<f64>,
}

/// The axes of a sweep (row-major: the last axis varies fastest) and its schemes.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub axes: Vec<Axis>,
    pub schemes: Vec<Scheme>,
}

/// Size of a sweep, checked against the bounds above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Counts {
    pub points: u64,
    pub solves: u64,
    pub slot_values: u64,
    pub symbols: f64,
}

const GRID_FIELDS: &str = "--duration-s, --p-ave-dbm, --lambda, --axis, --scheme";

fn too_big(what: &str, n: f64, max: f64) -> Error {
    Error::input(
        format!("sweep grid ({GRID_FIELDS})"),
        format!("{n:.3e} {what}; allowed: at most {max:.0e} {what}"),
    )
}

impl Grid {
    /// Number of values per axis.
    pub fn shape(&self) -> Vec<usize> {
        self.axes.iter().map(|a| a.values.len()).collect()
    }

    /// Number of grid points (1 for a grid without axes).
    pub fn points(&self) -> usize {
        self.shape().iter().product()
    }

    /// The per-axis indices of point `k`.
    pub fn multi_index(&self, mut k: usize) -> Vec<usize> {
        let mut idx = vec![0; self.axes.len()];
        for (i, a) in self.axes.iter().enumerate().rev() {
            idx[i] = k % a.values.len();
            k /= a.values.len();
        }
        idx
    }

    /// Check the size (computed in floating point, so it never overflows or
    /// iterates) against MAX_POINTS, MAX_SOLVES, MAX_SLOT_VALUES (per-slot and
    /// per-iteration arrays alike), MAX_SYMBOLS.
    pub fn check_size(&self, slots: u64, history: u64, trials: u64) -> Result<Counts> {
        let points: f64 = self.axes.iter().map(|a| a.values.len() as f64).product();
        let solves = points * self.schemes.len() as f64;
        let slot_values = solves * slots.max(history) as f64;
        let symbols = solves * slots as f64 * trials as f64;
        if points > MAX_POINTS as f64 {
            return Err(too_big("grid points", points, MAX_POINTS as f64));
        }
        if solves > MAX_SOLVES as f64 {
            return Err(too_big("solves", solves, MAX_SOLVES as f64));
        }
        if slot_values > MAX_SLOT_VALUES as f64 {
            return Err(too_big(
                "per-slot values",
                slot_values,
                MAX_SLOT_VALUES as f64,
            ));
        }
        if symbols > MAX_SYMBOLS {
            return Err(too_big("simulated symbols", symbols, MAX_SYMBOLS));
        }
        Ok(Counts {
            points: points as u64,
            solves: solves as u64,
            slot_values: slot_values as u64,
            symbols,
        })
    }

    /// Check every axis: a known numeric field, given once, and every value
    /// in the field's own range (set alone on `base`). A value that is valid
    /// alone but not with the other axes' values makes a skipped point.
    pub fn check_axes(&self, base: &Scenario) -> Result<()> {
        for (i, a) in self.axes.iter().enumerate() {
            check_field(base, &a.field).map_err(|e| with_flag(e, a))?;
            if self.axes[..i].iter().any(|b| b.field == a.field) {
                return Err(Error::input(
                    &a.field,
                    "is swept twice; allowed: one axis per field",
                ));
            }
            for (j, &v) in a.values.iter().enumerate() {
                let mut t = scenario_table(base)?;
                field::set_field(&mut t, &a.field, v).map_err(|e| with_flag(e, a))?;
                match field::scenario_from_table(t) {
                    Err(Error::Input { field, message })
                        if self.invalid_everywhere(base, i, j, &field)? =>
                    {
                        if names_axis(&field, &a.field) {
                            return Err(with_flag(Error::Input { field, message }, a));
                        }
                        // Invalid with a base field: the base and this value conflict.
                        return Err(Error::Input {
                            field,
                            message: format!(
                                "{message} (at every point of --axis {}={v})",
                                a.field
                            ),
                        });
                    }
                    Err(e @ Error::Internal(_)) => return Err(e),
                    _ => {}
                }
            }
        }
        // FJTDORA needs fbl.blocklength, from the base or an axis.
        if !self.axes.iter().any(|a| a.field == "fbl.blocklength") {
            crate::solver::check_schemes_runnable(&self.schemes, base.fbl.targets())?;
        }
        coded::check_sweep_coded(base, &self.axes)
    }

    /// Whether value `j` of axis `i` makes every point with it (checked up to
    /// MAX_VALUE_CHECKS of them) invalid, naming `field` (the axis's, or a base
    /// field it conflicts with): then the value is out of range or in conflict
    /// with the scenario, not merely a bad combination (a skipped point).
    fn invalid_everywhere(&self, base: &Scenario, i: usize, j: usize, field: &str) -> Result<bool> {
        let t = scenario_table(base)?;
        let shape = self.shape();
        let others: usize = shape
            .iter()
            .enumerate()
            .filter(|&(a, _)| a != i)
            .map(|(_, n)| n)
            .product();
        for m in 0..others.min(MAX_VALUE_CHECKS) {
            // Row-major index over the other axes, with axis i fixed at j.
            let (mut rest, mut k, mut stride) = (m, 0, 1);
            for (a, &n) in shape.iter().enumerate().rev() {
                let idx = if a == i {
                    j
                } else {
                    let r = rest % n;
                    rest /= n;
                    r
                };
                k += idx * stride;
                stride *= n;
            }
            match self.scenario(&t, k) {
                Err(Error::Input { field: f, .. }) if f == field => {}
                Err(e @ Error::Internal(_)) => return Err(e),
                _ => return Ok(false),
            }
        }
        Ok(true)
    }

    /// The scenario table of point `k`: the present fields' axes first, then
    /// the optional fields' (so an absent pair's default is the point's own).
    pub fn table(&self, base: &toml::Table, k: usize) -> Result<toml::Table> {
        let mut t = base.clone();
        let idx = self.multi_index(k);
        for optional in [false, true] {
            for (a, &i) in self.axes.iter().zip(&idx) {
                if field::is_optional(&a.field) == optional {
                    field::set_field(&mut t, &a.field, a.values[i])?;
                }
            }
        }
        Ok(t)
    }

    /// The scenario of point `k`; an input error is the reason it is skipped.
    pub fn scenario(&self, base: &toml::Table, k: usize) -> Result<Scenario> {
        field::scenario_from_table(self.table(base, k)?)
    }
}

/// Whether a validation error about `field` is about the axis `axis` (a pair's
/// error names the pair, its axes the components).
fn names_axis(field: &str, axis: &str) -> bool {
    field == axis || axis.strip_suffix(".x").or(axis.strip_suffix(".y")) == Some(field)
}

/// Prefix the flag (`--duration-s (mobility.duration_s)`) to an input error's field.
fn with_flag(e: Error, a: &Axis) -> Error {
    match e {
        Error::Input { field, message } if a.flag != "--axis" => Error::Input {
            field: format!("{} ({field})", a.flag),
            message,
        },
        Error::Input { field, message } => Error::Input {
            field: format!("--axis {field}"),
            message,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(field: &str, n: usize) -> Axis {
        Axis {
            field: field.into(),
            flag: "--axis".into(),
            values: (0..n).map(|k| k as f64).collect(),
        }
    }

    #[test]
    fn huge_grids_are_refused_without_iterating() {
        let g = Grid {
            axes: vec![
                axis("mobility.duration_s", 10_000),
                axis("power.p_ave_dbm", 10_000),
                axis("power.lambda", 10_000),
            ],
            schemes: Scheme::ALL.to_vec(),
        };
        let e = g.check_size(100, 101, 0).unwrap_err();
        assert!(e.to_string().contains("at most 1e6 grid points"), "{e}");
    }

    #[test]
    fn multi_index_is_row_major() {
        let g = Grid {
            axes: vec![axis("a.b", 3), axis("c.d", 4)],
            schemes: vec![Scheme::Tdpc],
        };
        assert_eq!(g.multi_index(0), vec![0, 0]);
        assert_eq!(g.multi_index(5), vec![1, 1]);
        assert_eq!(g.multi_index(11), vec![2, 3]);
    }
}
