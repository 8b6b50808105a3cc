//! The checks of a sweep file read from disk (`merge`, `compare`, `--resume`;
//! docs/hdf5-layout.md, "Integrity"): every file is untrusted, so before its
//! data are used every array is read in full (libhdf5 verifies each chunk's
//! fletcher32 checksum and, in the 1.10 format, each metadata checksum), its
//! type and shape are checked against the file's own axes, and its values:
//! `done` and `skipped` are 0 or 1, a skipped point is done, a done point
//! belongs to the file's shard, every number is finite, and a point not done
//! (or skipped) holds the fill value 0. Any failure is bad input (exit 2)
//! naming the file and the dataset.

use super::sweep_file::{Kind, Parts, SkipText, StopText, attr_text, open_sweep, var_dims, vars};
use crate::error::{Error, Result};
use crate::scenario::MAX_SLOTS;
use crate::solver::parse_schemes;
use crate::sweep::{Axis, Grid, MAX_POINTS, MAX_SHARDS};
use hdf5::types::{IntSize, TypeDescriptor, VarLenUnicode};
use hdf5::{Dataset, Group, H5Type};
use std::path::Path;

/// Most values per axis (sweep::range) and entries of a convergence history
/// (`solver.max_iterations` <= 10000, plus the start).
const MAX_AXIS_VALUES: usize = 10_000;
const MAX_HISTORY: u64 = 10_001;

/// Check the sweep file `path` in full (module doc); its grid and flags.
pub(crate) fn check_sweep_file(path: &Path) -> Result<()> {
    let (_f, g) = open_sweep(path)?;
    let c = Checker { path, g: &g };
    c.check()
}

struct Checker<'a> {
    path: &'a Path,
    g: &'a Group,
}

impl Checker<'_> {
    fn bad(&self, what: &str, m: impl std::fmt::Display) -> Error {
        Error::input(
            self.path.display().to_string(),
            format!("{what}: {m} (the file is damaged or not a uavsec sweep file)"),
        )
    }

    fn attr(&self, name: &str) -> Result<String> {
        attr_text(self.g, name)
            .map_err(|_| self.bad(&format!("attribute /sweep/{name}"), "missing or unreadable"))
    }

    fn count(&self, name: &str, lo: u64, hi: u64) -> Result<u64> {
        let t = self.attr(name)?;
        match t.parse::<u64>() {
            Ok(v) if (lo..=hi).contains(&v) => Ok(v),
            _ => Err(self.bad(
                &format!("attribute /sweep/{name}"),
                format!("is {t:?}; allowed: an integer in {lo}..={hi}"),
            )),
        }
    }

    fn dataset(&self, name: &str) -> Result<Dataset> {
        self.g
            .dataset(name)
            .map_err(|e| self.bad(&format!("dataset /sweep/{name}"), format!("missing: {e}")))
    }

    fn read<T: H5Type>(&self, ds: &Dataset, name: &str) -> Result<Vec<T>> {
        ds.read_raw::<T>().map_err(|e| {
            self.bad(
                &format!("dataset /sweep/{name}"),
                format!("cannot be read (checksum or structure): {e}"),
            )
        })
    }

    fn shard(&self) -> Result<(u64, u64)> {
        let s = self.attr("shard")?;
        let parsed = s
            .split_once('/')
            .and_then(|(k, n)| Some((k.parse::<u64>().ok()?, n.parse::<u64>().ok()?)));
        match parsed {
            Some((k, n)) if k < n && n <= MAX_SHARDS => Ok((k, n)),
            _ => Err(self.bad(
                "attribute /sweep/shard",
                format!("is {s:?}; allowed: K/N with 0 <= K < N <= {MAX_SHARDS}"),
            )),
        }
    }

    fn axis(&self, field: &str) -> Result<Axis> {
        let ds = self.dataset(field)?;
        let shape = ds.shape();
        if shape.len() != 1 || shape[0] == 0 || shape[0] > MAX_AXIS_VALUES {
            return Err(self.bad(
                &format!("axis dataset /sweep/{field}"),
                format!("has shape {shape:?}; allowed: 1-D with 1..={MAX_AXIS_VALUES} values"),
            ));
        }
        let values: Vec<f64> = self.read(&ds, field)?;
        if values.iter().any(|v| v.is_nan()) {
            return Err(self.bad(&format!("axis dataset /sweep/{field}"), "holds NaN"));
        }
        Ok(Axis {
            field: field.into(),
            flag: "--axis".into(),
            values,
        })
    }

    fn grid(&self) -> Result<Grid> {
        let axes_attr = self.attr("axes")?;
        let axes = axes_attr
            .split(',')
            .filter(|a| !a.is_empty())
            .map(|f| self.axis(f))
            .collect::<Result<Vec<_>>>()?;
        let text = self.attr("schemes")?;
        let schemes = parse_schemes(&text)
            .map_err(|e| self.bad("attribute /sweep/schemes", format!("{text:?}: {e}")))?;
        let grid = Grid { axes, schemes };
        let points: f64 = grid.axes.iter().map(|a| a.values.len() as f64).product();
        if points > MAX_POINTS as f64 {
            return Err(self.bad(
                "the axes",
                format!("{points:e} points; allowed: at most {MAX_POINTS}"),
            ));
        }
        let names: Vec<VarLenUnicode> = self.read(&self.dataset("scheme")?, "scheme")?;
        let expect: Vec<&str> = grid.schemes.iter().map(|s| s.name()).collect();
        if names.iter().map(|n| n.as_str()).ne(expect.iter().copied()) {
            return Err(self.bad("dataset /sweep/scheme", format!("is not {expect:?}")));
        }
        Ok(grid)
    }

    fn check(&self) -> Result<()> {
        let grid = self.grid()?;
        let slots = self.count("slots", 1, MAX_SLOTS)? as usize;
        let history_length = self.count("history_length", 1, MAX_HISTORY)? as usize;
        let trials = self.count("trials", 0, u64::MAX)?;
        self.count("batches", 0, u64::from(u32::MAX))?;
        self.count("seed", 0, u64::MAX)?;
        let shard = self.shard()?;
        if let Ok(a) = self.g.attr("identity_fnv1a64") {
            let stored: u64 = a
                .read_scalar()
                .map_err(|e| self.bad("attribute /sweep/identity_fnv1a64", e))?;
            let now = super::sweep_file::identity_digest(self.g)
                .map_err(|e| self.bad("the identity attributes", e))?;
            if stored != now {
                return Err(self.bad(
                    "the identity attributes of /sweep",
                    "do not match their checksum identity_fnv1a64",
                ));
            }
        }
        let toml = self.attr("scenario_toml")?;
        let scenario = super::parse_scenario(
            &toml,
            &format!("{} (/sweep/scenario_toml)", self.path.display()),
        )?;
        let parts = Parts::of(&scenario, &grid, trials);
        for (name, n) in [("slot", slots), ("iteration", history_length)] {
            let v: Vec<u64> = self.read(&self.dataset(name)?, name)?;
            if !v.iter().copied().eq(0..n as u64) {
                return Err(self.bad(&format!("dataset /sweep/{name}"), format!("is not 0..{n}")));
            }
        }
        let mut flags: Vec<(&str, Vec<u8>)> = Vec::new();
        for var in vars(&parts) {
            let ds = self.dataset(var.name)?;
            let (shape, _) = var_dims(&grid, var.per, slots, history_length);
            if ds.shape() != shape {
                return Err(self.bad(
                    &format!("dataset /sweep/{}", var.name),
                    format!(
                        "has shape {:?}; allowed: {shape:?} (from the file's axes)",
                        ds.shape()
                    ),
                ));
            }
            self.check_type(&ds, var.name, var.kind)?;
            if var.kind == Kind::U8 {
                flags.push((var.name, self.read(&ds, var.name)?));
            }
        }
        let (done, skipped) = (&flags[0].1, &flags[1].1);
        for (name, v) in &flags {
            if let Some(k) = v.iter().position(|&x| x > 1) {
                return Err(self.bad(
                    &format!("dataset /sweep/{name}"),
                    format!("point {k} is {}; allowed: 0 or 1", v[k]),
                ));
            }
        }
        if let Some(k) = (0..done.len()).find(|&k| skipped[k] == 1 && done[k] == 0) {
            return Err(self.bad(
                "dataset /sweep/done",
                format!("point {k} is skipped but not done"),
            ));
        }
        if let Some(k) = (0..done.len()).find(|&k| done[k] == 1 && k as u64 % shard.1 != shard.0) {
            return Err(self.bad(
                "dataset /sweep/done",
                format!("point {k} is done but not in shard {}/{}", shard.0, shard.1),
            ));
        }
        let has_values: Vec<bool> = (0..done.len())
            .map(|k| done[k] == 1 && skipped[k] == 0)
            .collect();
        for var in vars(&parts) {
            self.check_values(var.name, var.kind, &has_values)?;
        }
        Ok(())
    }

    fn check_type(&self, ds: &Dataset, name: &str, kind: Kind) -> Result<()> {
        let t = ds.dtype().and_then(|t| t.to_descriptor()).map_err(|e| {
            self.bad(
                &format!("dataset /sweep/{name}"),
                format!("unreadable type: {e}"),
            )
        })?;
        let ok = matches!(
            (kind, &t),
            (Kind::F64, TypeDescriptor::Float(hdf5::types::FloatSize::U8))
                | (Kind::U64, TypeDescriptor::Unsigned(IntSize::U8))
                | (Kind::U8, TypeDescriptor::Unsigned(IntSize::U1))
                | (Kind::Stop, TypeDescriptor::FixedAscii(64))
                | (Kind::Skip, TypeDescriptor::FixedAscii(200))
        );
        if ok {
            Ok(())
        } else {
            Err(self.bad(
                &format!("dataset /sweep/{name}"),
                format!("has type {t:?}; allowed: {kind:?}"),
            ))
        }
    }

    /// Values of one array: finite numbers; the fill value where a point has none.
    fn check_values(&self, name: &str, kind: Kind, has: &[bool]) -> Result<()> {
        let ds = self.dataset(name)?;
        let block = ds.size() / has.len().max(1);
        let what = format!("dataset /sweep/{name}");
        let bad_at =
            |i: usize, why: &str| self.bad(&what, format!("point {} {why}", i / block.max(1)));
        match kind {
            Kind::F64 => {
                let v: Vec<f64> = self.read(&ds, name)?;
                for (i, x) in v.iter().enumerate() {
                    if !x.is_finite() {
                        return Err(bad_at(i, &format!("holds {x}; allowed: finite numbers")));
                    }
                    if !has[i / block] && *x != 0.0 {
                        return Err(bad_at(
                            i,
                            "has no result but holds a value other than the fill 0",
                        ));
                    }
                }
            }
            Kind::U64 => {
                let v: Vec<u64> = self.read(&ds, name)?;
                if let Some(i) = (0..v.len()).find(|&i| !has[i / block] && v[i] != 0) {
                    return Err(bad_at(
                        i,
                        "has no result but holds a count other than the fill 0",
                    ));
                }
            }
            Kind::Stop => {
                let v: Vec<StopText> = self.read(&ds, name)?;
                if let Some(i) = (0..v.len()).find(|&i| !has[i / block] && !v[i].is_empty()) {
                    return Err(bad_at(i, "has no result but holds a stop reason"));
                }
            }
            Kind::Skip => {
                let _: Vec<SkipText> = self.read(&ds, name)?;
            }
            Kind::U8 => {}
        }
        Ok(())
    }
}
