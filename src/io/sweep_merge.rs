//! `merge` and `compare` of sweep files (docs/hdf5-layout.md, "Shards and merge"):
//! shards of one sweep are checked to be the same sweep and to cover every
//! point once, then combined point by point into one file whose data arrays
//! equal the unsharded run's.

use super::hdf5_file::{
    flush_dataset, h5err as write_err, put_str_attr, write_atomic, write_provenance,
};
use super::sweep_file::{
    IDENTITY_ATTRS, Parts, SweepHeader, TIMING_VARS, attr_text, create_sweep, open_sweep,
    read_done, read_err as h5err, vars,
};
use super::{Provenance, parse_scenario};
use crate::error::{Error, Result};
use crate::solver::parse_schemes;
use crate::sweep::{Axis, Grid};
use hdf5::types::{TypeDescriptor, VarLenUnicode};
use hdf5::{Dataset, Group, H5Type};
use std::path::{Path, PathBuf};

/// Check the sweep file `path` before use: in a bounded child process (the
/// uavsec binary), then here (io::untrusted, io::sweep_check).
pub(crate) fn check_untrusted_sweep(path: &Path) -> Result<()> {
    super::untrusted::check_bounded(path, super::untrusted::FileKind::Sweep)?;
    super::sweep_check::check_sweep_file(path)
}

/// The grid a sweep file was made with.
pub(crate) fn read_grid(g: &Group) -> Result<Grid> {
    let axes = attr_text(g, "axes")?;
    let axes = axes
        .split(',')
        .filter(|a| !a.is_empty())
        .map(|field| {
            let values = g
                .dataset(field)
                .and_then(|d| d.read_raw::<f64>())
                .map_err(h5err(field))?;
            Ok(Axis {
                field: field.into(),
                flag: "--axis".into(),
                values,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Grid {
        axes,
        schemes: parse_schemes(&attr_text(g, "schemes")?)?,
    })
}

/// The first identity attribute or axis coordinate in which two sweeps differ.
pub(crate) fn identity_difference(a: &Group, b: &Group) -> Result<Option<String>> {
    for name in IDENTITY_ATTRS {
        let (x, y) = (attr_text(a, name)?, attr_text(b, name)?);
        if x != y {
            return Ok(Some(format!("`{name}` ({x:?} vs {y:?})")));
        }
    }
    let (ga, gb) = (read_grid(a)?, read_grid(b)?);
    for (x, y) in ga.axes.iter().zip(&gb.axes) {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        if bits(&x.values) != bits(&y.values) {
            return Ok(Some(format!("the values of axis `{}`", x.field)));
        }
    }
    Ok(None)
}

fn shard_of(g: &Group) -> Result<(u64, u64)> {
    let s = attr_text(g, "shard")?;
    let (k, n) = s.split_once('/').unwrap_or(("0", "1"));
    Ok((k.parse().unwrap_or(0), n.parse().unwrap_or(1)))
}

/// Values of `ds` merged from `parts` (one per shard): block k from the shard that did point k.
fn merge_values<T: H5Type + Clone>(
    parts: &[Dataset],
    owner: &[usize],
    block: usize,
) -> Result<Vec<T>> {
    // One shard's array in memory at a time (plus the output).
    let mut out: Vec<T> = parts[0].read_raw::<T>().map_err(h5err("read"))?;
    for (s, part) in parts.iter().enumerate().skip(1) {
        let data = part.read_raw::<T>().map_err(h5err("read"))?;
        for (k, _) in owner.iter().enumerate().filter(|&(_, &o)| o == s) {
            out[k * block..(k + 1) * block].clone_from_slice(&data[k * block..(k + 1) * block]);
        }
    }
    Ok(out)
}

macro_rules! by_type {
    ($ds:expr, $f:ident, $($arg:expr),*) => {
        match $ds.dtype().and_then(|t| t.to_descriptor()).map_err(h5err("dtype"))? {
            TypeDescriptor::Float(_) => $f::<f64>($($arg),*),
            TypeDescriptor::Unsigned(hdf5::types::IntSize::U8) => $f::<u8>($($arg),*),
            TypeDescriptor::Unsigned(_) => $f::<u64>($($arg),*),
            TypeDescriptor::FixedAscii(64) => $f::<super::sweep_file::StopText>($($arg),*),
            TypeDescriptor::FixedAscii(200) => $f::<super::sweep_file::SkipText>($($arg),*),
            TypeDescriptor::VarLenUnicode => $f::<VarLenUnicode>($($arg),*),
            other => Err(Error::internal(format!("unexpected dtype {other:?}"))),
        }
    };
}

fn write_merged<T: H5Type + Clone>(
    out: &Dataset,
    parts: &[Dataset],
    owner: &[usize],
    block: usize,
) -> Result<()> {
    let v = merge_values::<T>(parts, owner, block)?;
    out.write_raw(&v).map_err(write_err("write"))?;
    flush_dataset(out, "merged array")
}

/// Check that `shards` are one sweep covering every point once; return, per
/// point, which shard holds it.
fn owners(paths: &[PathBuf], groups: &[Group]) -> Result<Vec<usize>> {
    let n0 = shard_of(&groups[0])?.1;
    let mut owner: Vec<Option<usize>> = vec![None; read_done(&groups[0])?.len()];
    for (s, g) in groups.iter().enumerate() {
        let name = paths[s].display().to_string();
        if let Some(d) = identity_difference(&groups[0], g)? {
            let first = paths[0].display();
            return Err(Error::input(
                name,
                format!("is not the same sweep as {first}: {d} differ"),
            ));
        }
        if shard_of(g)?.1 != n0 {
            return Err(Error::input(
                name,
                format!(
                    "shard {} of a different split than 1/{n0}",
                    attr_text(g, "shard")?
                ),
            ));
        }
        for (k, &d) in read_done(g)?.iter().enumerate() {
            if d == 0 {
                continue;
            }
            if let Some(t) = owner[k] {
                let other = paths[t].display();
                return Err(Error::input(
                    name,
                    format!("point {k} is also in {other}; allowed: each point in one shard"),
                ));
            }
            owner[k] = Some(s);
        }
    }
    let missing: Vec<usize> = (0..owner.len()).filter(|&k| owner[k].is_none()).collect();
    if let Some(&k) = missing.first() {
        return Err(Error::input(
            "SHARD.h5",
            format!(
                "{} of {} points are in no shard (first: point {k}); give every shard, each finished",
                missing.len(),
                owner.len()
            ),
        ));
    }
    Ok(owner.into_iter().map(|o| o.unwrap_or(0)).collect())
}

/// Merge the shard files `paths` into `out` (created exclusively, atomically).
pub(crate) fn merge_shards(out: &Path, force: bool, paths: &[PathBuf]) -> Result<usize> {
    if paths.is_empty() {
        return Err(Error::input(
            "SHARD.h5",
            "no shard given; allowed: one or more sweep files",
        ));
    }
    super::output_path::check_output_path(out, force)?;
    for p in paths {
        check_untrusted_sweep(p)?;
    }
    let opened = paths
        .iter()
        .map(|p| open_sweep(p))
        .collect::<Result<Vec<_>>>()?;
    let groups: Vec<Group> = opened.iter().map(|(_, g)| g.clone()).collect();
    let owner = owners(paths, &groups)?;
    let g0 = &groups[0];
    let grid = read_grid(g0)?;
    let scenario = parse_scenario(&attr_text(g0, "scenario_toml")?, "the shards' scenario")?;
    let num = |n: &str| -> Result<u64> {
        attr_text(g0, n)?
            .parse()
            .map_err(|_| Error::internal(format!("attribute {n}")))
    };
    let trials = num("trials")?;
    let header = SweepHeader {
        grid: &grid,
        slots: num("slots")? as usize,
        history_length: num("history_length")? as usize,
        trials,
        batches: num("batches")? as u32,
        scenario_toml: attr_text(g0, "scenario_toml")?,
        seed: num("seed")?,
        shard: (0, 1),
        parts: Parts::of(&scenario, &grid, trials),
    };
    let prov = Provenance::now(&scenario, trials, rayon::current_num_threads());
    let list: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    write_atomic(out, force, |f| {
        write_provenance(f, &prov, "sweep")?;
        put_str_attr(f, "merged_from_shards", &list.join("\n"))?;
        let g = create_sweep(f, &header)?;
        put_str_attr(&g, "merged_from_shards", &list.join("\n"))?;
        for var in vars(&header.parts) {
            let parts = groups
                .iter()
                .map(|g| g.dataset(var.name).map_err(h5err(var.name)))
                .collect::<Result<Vec<_>>>()?;
            let dst = g.dataset(var.name).map_err(write_err(var.name))?;
            let block = parts[0].size() / owner.len().max(1);
            by_type!(parts[0], write_merged, &dst, &parts, &owner, block)?;
        }
        Ok(())
    })?;
    Ok(owner.len())
}

fn bytes_of<T: H5Type + Clone + std::fmt::Debug>(ds: &Dataset) -> Result<Vec<String>> {
    Ok(ds
        .read_raw::<T>()
        .map_err(h5err("read"))?
        .iter()
        .map(|x| format!("{x:?}"))
        .collect())
}

fn f64_bits(ds: &Dataset) -> Result<Option<Vec<u64>>> {
    match ds
        .dtype()
        .and_then(|t| t.to_descriptor())
        .map_err(h5err("dtype"))?
    {
        TypeDescriptor::Float(_) => Ok(Some(
            ds.read_raw::<f64>()
                .map_err(h5err("read"))?
                .iter()
                .map(|x| x.to_bits())
                .collect(),
        )),
        _ => Ok(None),
    }
}

/// The first difference between the data arrays of two sweep files (None: identical).
pub(crate) fn first_difference(a: &Path, b: &Path) -> Result<Option<String>> {
    check_untrusted_sweep(a)?;
    check_untrusted_sweep(b)?;
    let ((_fa, ga), (_fb, gb)) = (open_sweep(a)?, open_sweep(b)?);
    let mut names = ga.member_names().map_err(h5err("members"))?;
    let names_b = gb.member_names().map_err(h5err("members"))?;
    names.sort();
    let mut sorted_b = names_b.clone();
    sorted_b.sort();
    if names != sorted_b {
        return Ok(Some(format!("different arrays: {names:?} vs {sorted_b:?}")));
    }
    for name in names.iter().filter(|n| !TIMING_VARS.contains(&n.as_str())) {
        let (da, db) = (
            ga.dataset(name).map_err(h5err(name))?,
            gb.dataset(name).map_err(h5err(name))?,
        );
        if da.shape() != db.shape() {
            return Ok(Some(format!(
                "`{name}`: shape {:?} vs {:?}",
                da.shape(),
                db.shape()
            )));
        }
        let same = match (f64_bits(&da)?, f64_bits(&db)?) {
            (Some(x), Some(y)) => first_index(&x, &y),
            (None, None) => {
                let x: Vec<String> = by_type!(da, bytes_of, &da)?;
                let y: Vec<String> = by_type!(db, bytes_of, &db)?;
                first_index(&x, &y)
            }
            _ => Some(0),
        };
        if let Some(i) = same {
            return Ok(Some(format!("`{name}` differs first at flat index {i}")));
        }
    }
    Ok(None)
}

fn first_index<T: PartialEq>(x: &[T], y: &[T]) -> Option<usize> {
    if x.len() != y.len() {
        return Some(x.len().min(y.len()));
    }
    x.iter().zip(y).position(|(a, b)| a != b)
}
