//! A sweep in HDF5 (docs/hdf5-layout.md, "Sweep files", layout version 4):
//! every array is indexed by the grid's axes (plus scheme, plus slot), created
//! at the start with its space allocated, and filled point by point as points
//! finish; `done` says which points hold results. Writing a point touches raw
//! data only, then its `done` flag, then flushes, so a killed run leaves a file
//! that `--resume` continues.

use super::dimscale::{attach_scales, make_scale, write_reference_lists};
use super::hdf5_file::{
    flush_dataset, get_str_attr, h5err, put_f64_dataset, put_str_attr, put_str_dataset,
    put_u64_attr,
};
use crate::error::{Error, Result};
use crate::sweep::Grid;
use hdf5::dataset::{AllocTime, FillTime};
use hdf5::types::FixedAscii;
use hdf5::{Dataset, File, Group, H5Type};
use std::path::Path;

mod values;
mod vars;
mod writer;
pub(crate) use vars::{Kind, TIMING_VARS, Var, vars};
pub(crate) use vars::{Parts, Per};
pub use writer::SweepWriter;

/// Version of this layout (root attribute `sweep_layout_version` and `/sweep` attribute).
pub(crate) const LAYOUT_VERSION: u64 = 4;
/// Bytes of a stop reason and of a skip reason (longer text is cut).
pub(crate) type StopText = FixedAscii<64>;
pub(crate) type SkipText = FixedAscii<200>;

/// Units of an axis from its field name's suffix (before a component and
/// a list index: `geometry.extra_eves_xy_m[0].x` is in m).
fn axis_units(field: &str) -> &'static str {
    let f = field.trim_end_matches(".x").trim_end_matches(".y");
    let f = f.split_once('[').map_or(f, |(f, _)| f);
    [
        ("_dbm", "dBm"),
        ("_db", "dB"),
        ("_hz", "Hz"),
        ("_mps", "m/s"),
        ("_m", "m"),
        ("_s", "s"),
    ]
    .iter()
    .find(|(s, _)| f.ends_with(s))
    .map_or("1", |(_, u)| u)
}

/// An axis's coordinate dataset. The one place a sweep file may hold an
/// infinite number: an optional field's axis value `inf` / `-inf` (which the
/// field's validation accepted, e.g. `bob.an_residual_db = -inf`, perfect
/// cancellation), kept as given so that `.sel()` finds it.
fn put_axis(g: &Group, a: &crate::sweep::Axis) -> Result<()> {
    if a.values.iter().all(|v| v.is_finite()) {
        return put_f64_dataset(g, &a.field, &a.values, axis_units(&a.field));
    }
    if a.values.iter().any(|v| v.is_nan()) {
        return Err(Error::internal(format!("axis {} has a NaN", a.field)));
    }
    let ds = g
        .new_dataset_builder()
        .fletcher32()
        .with_data(&a.values)
        .create(a.field.as_str())
        .map_err(h5err(&a.field))?;
    put_str_attr(&ds, "units", axis_units(&a.field))?;
    flush_dataset(&ds, &a.field)
}

/// Shape and dimension names of `var` in a sweep over `grid` with `slots`
/// slots and convergence histories of `iterations` entries.
pub(crate) fn var_dims(
    grid: &Grid,
    per: Per,
    slots: usize,
    iterations: usize,
) -> (Vec<usize>, Vec<String>) {
    let mut shape = grid.shape();
    let mut names: Vec<String> = grid.axes.iter().map(|a| a.field.clone()).collect();
    if per != Per::Point {
        shape.push(grid.schemes.len());
        names.push("scheme".into());
    }
    if per == Per::Slot {
        shape.push(slots);
        names.push("slot".into());
    }
    if per == Per::Iteration {
        shape.push(iterations);
        names.push("iteration".into());
    }
    (shape, names)
}

/// Bytes a chunk of a sweep array aims at (docs/hdf5-layout.md, "Integrity").
const CHUNK_BYTES: usize = 16 * 1024;

/// The chunk of an array of `shape` whose last `tail` dimensions are per
/// point: whole per-point blocks, several points along the last axis up to
/// about [`CHUNK_BYTES`], one index on every other axis.
pub(crate) fn chunk_shape(shape: &[usize], tail: usize, elem_bytes: usize) -> Vec<usize> {
    let axes = shape.len() - tail;
    let block: usize = shape[axes..].iter().product::<usize>() * elem_bytes;
    let mut chunk: Vec<usize> = shape.iter().map(|&n| n.max(1)).collect();
    for c in &mut chunk[..axes] {
        *c = 1;
    }
    if axes > 0 {
        chunk[axes - 1] = (CHUNK_BYTES / block.max(1)).clamp(1, shape[axes - 1].max(1));
    }
    chunk
}

/// An array with its space allocated and filled (zeros) at creation, in
/// checksummed (fletcher32) chunks: writing a point then changes no metadata
/// and needs no new space, and a damaged chunk is detected on read.
fn create_var<T: H5Type>(g: &Group, name: &str, shape: &[usize], tail: usize) -> Result<Dataset> {
    let chunk = chunk_shape(shape, tail, std::mem::size_of::<T>());
    g.new_dataset::<T>()
        .shape(shape)
        .chunk(chunk)
        .fletcher32()
        .alloc_time(Some(AllocTime::Early))
        .fill_time(FillTime::Alloc)
        .create(name)
        .map_err(h5err(name))
}

/// What identifies a sweep: the attributes `merge` and `--resume` compare.
pub(crate) const IDENTITY_ATTRS: [&str; 8] = [
    "uavsec_version",
    "axes",
    "schemes",
    "slots",
    "history_length",
    "trials",
    "batches",
    "scenario_toml",
];

/// FNV-1a 64 of the identity attributes, `seed` and `shard` as text
/// (`name=value` lines): stored as `identity_fnv1a64`, an integer kept in the
/// checksummed object header, while the strings live in libhdf5's global
/// heap, which has no checksum.
pub(crate) fn identity_digest(g: &Group) -> Result<u64> {
    let mut text = String::new();
    for name in IDENTITY_ATTRS.iter().chain(&["seed", "shard"]) {
        text.push_str(&format!("{name}={}\n", attr_text(g, name)?));
    }
    Ok(crate::model::stable_hash::fnv1a64(&text))
}

/// The sweep's identity and shard, written as `/sweep` attributes.
pub struct SweepHeader<'a> {
    pub grid: &'a Grid,
    pub slots: usize,
    /// Entries of each convergence history (max_iterations + 1).
    pub history_length: usize,
    pub trials: u64,
    pub batches: u32,
    pub scenario_toml: String,
    pub seed: u64,
    /// (K, N): this file holds the points k with k mod N = K.
    pub shard: (u64, u64),
    /// Its optional arrays ([`Parts::of`] the base scenario, grid and trials).
    pub parts: Parts,
}

/// Create the `/sweep` group: axes as coordinate datasets, every array allocated.
pub(crate) fn create_sweep(f: &File, h: &SweepHeader) -> Result<Group> {
    let g = f.create_group("sweep").map_err(h5err("sweep"))?;
    put_u64_attr(&g, "layout_version", LAYOUT_VERSION)?;
    put_str_attr(&g, "uavsec_version", env!("CARGO_PKG_VERSION"))?;
    let axes: Vec<&str> = h.grid.axes.iter().map(|a| a.field.as_str()).collect();
    put_str_attr(&g, "axes", &axes.join(","))?;
    let names: Vec<&str> = h.grid.schemes.iter().map(|s| s.name()).collect();
    put_str_attr(&g, "schemes", &names.join(","))?;
    put_u64_attr(&g, "slots", h.slots as u64)?;
    put_u64_attr(&g, "history_length", h.history_length as u64)?;
    put_u64_attr(&g, "trials", h.trials)?;
    put_u64_attr(&g, "batches", u64::from(h.batches))?;
    put_u64_attr(&g, "seed", h.seed)?;
    put_str_attr(&g, "scenario_toml", &h.scenario_toml)?;
    put_str_attr(&g, "shard", &format!("{}/{}", h.shard.0, h.shard.1))?;
    let digest = identity_digest(&g)?;
    put_u64_attr(&g, "identity_fnv1a64", digest)?;
    put_str_attr(&g, "order", "row-major over the axes; point k = flat index")?;
    put_str_attr(&g, "design_note", super::montecarlo_file::DESIGN_NOTE)?;
    for a in &h.grid.axes {
        put_axis(&g, a)?;
    }
    put_str_dataset(&g, "scheme", &names)?;
    for (name, n) in [("slot", h.slots), ("iteration", h.history_length)] {
        let v: Vec<u64> = (0..n as u64).collect();
        let ds = g
            .new_dataset_builder()
            .fletcher32()
            .with_data(&v)
            .create(name)
            .map_err(h5err(name))?;
        flush_dataset(&ds, name)?;
    }
    let mut scales: Vec<&str> = axes.clone();
    scales.extend(["scheme", "slot", "iteration"]);
    for s in &scales {
        make_scale(&g, s)?;
    }
    let mut uses = Vec::new();
    for var in vars(&h.parts) {
        let (shape, dims) = var_dims(h.grid, var.per, h.slots, h.history_length);
        let tail = shape.len() - h.grid.axes.len();
        let ds = match var.kind {
            Kind::F64 => create_var::<f64>(&g, var.name, &shape, tail)?,
            Kind::U64 => create_var::<u64>(&g, var.name, &shape, tail)?,
            Kind::U8 => create_var::<u8>(&g, var.name, &shape, tail)?,
            Kind::Stop => create_var::<StopText>(&g, var.name, &shape, tail)?,
            Kind::Skip => create_var::<SkipText>(&g, var.name, &shape, tail)?,
        };
        if !var.units.is_empty() {
            put_str_attr(&ds, "units", var.units)?;
        }
        if matches!(var.kind, Kind::Stop | Kind::Skip) {
            put_str_attr(&ds, "_Encoding", "utf-8")?;
        }
        put_str_attr(&ds, "axes", &dims.join(","))?;
        attach_scales(&g, var.name, &dims)?;
        uses.push((var.name.to_string(), dims));
    }
    write_reference_lists(&g, &uses)?;
    Ok(g)
}

/// The `done` flags of a sweep file, flattened (point k at index k).
pub(crate) fn read_done(g: &Group) -> Result<Vec<u8>> {
    g.dataset("done")
        .and_then(|d| d.read_raw::<u8>())
        .map_err(|e| {
            Error::input(
                g.filename(),
                format!("dataset /sweep/done cannot be read: {e}"),
            )
        })
}

/// A failed read of a sweep file (checked beforehand by `sweep_check`, so
/// this is a damage the check did not see): bad input, exit 2.
pub(crate) fn read_err(what: &str) -> impl Fn(hdf5::Error) -> Error + '_ {
    move |e| Error::input("sweep file", format!("HDF5 {what}: {e}"))
}

/// Open the `/sweep` group of `path`; a file that is not a sweep is bad input.
pub(crate) fn open_sweep(path: &Path) -> Result<(File, Group)> {
    let bad = |m: String| Error::input(path.display().to_string(), m);
    let f = File::open(path).map_err(|e| bad(format!("cannot open as HDF5: {e}")))?;
    let g = f
        .group("sweep")
        .map_err(|_| bad("has no /sweep group (not a uavsec sweep file)".into()))?;
    match g
        .attr("layout_version")
        .and_then(|a| a.read_scalar::<u64>())
    {
        Err(_) => {
            return Err(bad(
                "has no readable sweep layout_version (an old layout, or the file is damaged)"
                    .into(),
            ));
        }
        Ok(v) if v != LAYOUT_VERSION => {
            return Err(bad(format!(
                "has sweep layout_version {v}; allowed: {LAYOUT_VERSION} (this uavsec's)"
            )));
        }
        Ok(_) => {}
    }
    Ok((f, g))
}

/// An attribute as text (strings as they are, integers in decimal).
pub(crate) fn attr_text(g: &Group, name: &str) -> Result<String> {
    if let Ok(s) = get_str_attr(g, name) {
        return Ok(s);
    }
    g.attr(name)
        .and_then(|a| a.read_scalar::<u64>())
        .map(|v| v.to_string())
        .map_err(read_err(name))
}
