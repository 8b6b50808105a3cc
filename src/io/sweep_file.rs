//! A sweep in HDF5 (docs/hdf5-layout.md, "Sweep files", layout version 3):
//! every array is indexed by the grid's axes (plus scheme, plus slot), created
//! at the start with its space allocated, and filled point by point as points
//! finish; `done` says which points hold results. Writing a point touches raw
//! data only, then its `done` flag, then flushes, so a killed run leaves a file
//! that `--resume` continues.

use super::dimscale::{attach_scales, make_scale, write_reference_lists};
use super::hdf5_file::{put_f64_dataset, put_str_attr, put_str_dataset, put_u64_attr};
use crate::error::{Error, Result};
use crate::sweep::{Grid, Outcome, PointResult};
use hdf5::dataset::AllocTime;
use hdf5::types::FixedAscii;
use hdf5::{Dataset, File, Group, H5Type, Hyperslab, SliceOrIndex};
use ndarray::{ArrayD, IxDyn};

mod values;
use values::{count_values, history_values, scheme_values, slot_values};

/// Version of this layout (root attribute `sweep_layout_version` and `/sweep` attribute).
pub(crate) const LAYOUT_VERSION: u64 = 3;
/// Bytes of a stop reason and of a skip reason (longer text is cut).
pub(crate) type StopText = FixedAscii<64>;
pub(crate) type SkipText = FixedAscii<200>;

/// The trailing dimensions of an array beyond the grid's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Per {
    Point,
    Scheme,
    Slot,
    /// Per BCD iteration (the convergence history).
    Iteration,
}

/// Element type of an array.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    F64,
    U64,
    U8,
    Stop,
    Skip,
}

/// One data array of `/sweep`.
pub(crate) struct Var {
    pub name: &'static str,
    pub kind: Kind,
    pub per: Per,
    pub units: &'static str,
}

const fn v(name: &'static str, kind: Kind, per: Per, units: &'static str) -> Var {
    Var {
        name,
        kind,
        per,
        units,
    }
}

/// The solver's arrays, then the Monte Carlo's (with `--trials`).
pub(crate) const SOLVE_VARS: [Var; 19] = [
    v("done", Kind::U8, Per::Point, "1"),
    v("skipped", Kind::U8, Per::Point, "1"),
    v("skip_reason", Kind::Skip, Per::Point, ""),
    v("asr", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_worst_case", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_ideal", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_analytic", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("iterations", Kind::U64, Per::Scheme, "1"),
    v("trajectory_almost_solved", Kind::U64, Per::Scheme, "1"),
    v("trajectory_failures", Kind::U64, Per::Scheme, "1"),
    v("rejected_steps", Kind::U64, Per::Scheme, "1"),
    v("stop_reason", Kind::Stop, Per::Scheme, ""),
    v("solve_seconds", Kind::F64, Per::Scheme, "s"),
    v("x", Kind::F64, Per::Slot, "m"),
    v("y", Kind::F64, Per::Slot, "m"),
    v("pa", Kind::F64, Per::Slot, "W"),
    v("pb", Kind::F64, Per::Slot, "W"),
    v("alpha", Kind::F64, Per::Slot, "1"),
    v("history", Kind::F64, Per::Iteration, "bit/s/Hz"),
];
pub(crate) const MC_VARS: [Var; 8] = [
    v("asr_signed_analytic", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_signed_empirical", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_signed_stderr", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_joint_eve_analytic", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v(
        "asr_joint_eve_signed_analytic",
        Kind::F64,
        Per::Scheme,
        "bit/s/Hz",
    ),
    v(
        "asr_joint_eve_signed_empirical",
        Kind::F64,
        Per::Scheme,
        "bit/s/Hz",
    ),
    v(
        "asr_joint_eve_signed_stderr",
        Kind::F64,
        Per::Scheme,
        "bit/s/Hz",
    ),
    v("max_abs_z", Kind::F64, Per::Scheme, "1"),
];
/// The short-packet arrays (with fbl.blocklength; docs/fbl.md).
pub(crate) const FBL_VARS: [Var; 6] = [
    v("ast_ideal", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("ast", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("ast_stderr", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("ail", Kind::F64, Per::Scheme, "1"),
    v("bler_bob", Kind::F64, Per::Scheme, "1"),
    v("silent_slots", Kind::U64, Per::Scheme, "1"),
];
/// Arrays whose values are wall-clock times: not compared, not part of the result.
pub(crate) const TIMING_VARS: [&str; 1] = ["solve_seconds"];

/// The arrays of a sweep with or without the Monte Carlo and short packets.
pub(crate) fn vars(mc: bool, fbl: bool) -> impl Iterator<Item = &'static Var> {
    SOLVE_VARS
        .iter()
        .chain(MC_VARS.iter().filter(move |_| mc))
        .chain(FBL_VARS.iter().filter(move |_| fbl))
}

fn h5err(what: &str) -> impl Fn(hdf5::Error) -> Error + '_ {
    move |e| Error::internal(format!("HDF5 {what}: {e}"))
}

/// Units of an axis from its field name's suffix.
fn axis_units(field: &str) -> &'static str {
    let f = field.trim_end_matches(".x").trim_end_matches(".y");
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
        .with_data(&a.values)
        .create(a.field.as_str())
        .map_err(h5err(&a.field))?;
    put_str_attr(&ds, "units", axis_units(&a.field))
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

fn create_var<T: H5Type>(g: &Group, name: &str, shape: &[usize]) -> Result<Dataset> {
    g.new_dataset::<T>()
        .shape(shape)
        .alloc_time(Some(AllocTime::Early))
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

/// The sweep's identity and shard, written as `/sweep` attributes.
pub(crate) struct SweepHeader<'a> {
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
    /// The short-packet arrays are present (`sweep::sweep_has_fbl`).
    pub fbl: bool,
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
    put_str_attr(&g, "order", "row-major over the axes; point k = flat index")?;
    put_str_attr(&g, "design_note", super::montecarlo_file::DESIGN_NOTE)?;
    for a in &h.grid.axes {
        put_axis(&g, a)?;
    }
    put_str_dataset(&g, "scheme", &names)?;
    let slot: Vec<u64> = (0..h.slots as u64).collect();
    g.new_dataset_builder()
        .with_data(&slot)
        .create("slot")
        .map_err(h5err("slot"))?;
    let iteration: Vec<u64> = (0..h.history_length as u64).collect();
    g.new_dataset_builder()
        .with_data(&iteration)
        .create("iteration")
        .map_err(h5err("iteration"))?;
    let mut scales: Vec<&str> = axes.clone();
    scales.extend(["scheme", "slot", "iteration"]);
    for s in &scales {
        make_scale(&g, s)?;
    }
    let mut uses = Vec::new();
    for var in vars(h.trials > 0, h.fbl) {
        let (shape, dims) = var_dims(h.grid, var.per, h.slots, h.history_length);
        let ds = match var.kind {
            Kind::F64 => create_var::<f64>(&g, var.name, &shape)?,
            Kind::U64 => create_var::<u64>(&g, var.name, &shape)?,
            Kind::U8 => create_var::<u8>(&g, var.name, &shape)?,
            Kind::Stop => create_var::<StopText>(&g, var.name, &shape)?,
            Kind::Skip => create_var::<SkipText>(&g, var.name, &shape)?,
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

/// Fixed-length ASCII text (non-ASCII bytes become '?', cut to N bytes).
fn fixed<const N: usize>(s: &str) -> FixedAscii<N> {
    let ascii: String = s
        .chars()
        .map(|c| if c.is_ascii() && c != '\0' { c } else { '?' })
        .take(N)
        .collect();
    FixedAscii::from_ascii(&ascii).unwrap_or_default()
}

/// Write `data` (the trailing dims of `var`) at the grid index `idx`.
fn put<T: H5Type>(
    g: &Group,
    name: &str,
    idx: &[usize],
    tail: &[usize],
    data: Vec<T>,
) -> Result<()> {
    let ds = g.dataset(name).map_err(h5err(name))?;
    let mut sel: Vec<SliceOrIndex> = idx.iter().map(|&i| SliceOrIndex::Index(i)).collect();
    sel.extend(tail.iter().map(|&n| SliceOrIndex::from(0..n)));
    let arr = ArrayD::from_shape_vec(IxDyn(tail), data)
        .map_err(|e| Error::internal(format!("shape of {name}: {e}")))?;
    ds.write_slice(&arr, Hyperslab::from(sel))
        .map_err(h5err(name))
}

/// Write one finished point, then its `done` flag, then flush the file.
pub(crate) fn write_point(f: &File, h: &SweepHeader, r: &PointResult) -> Result<()> {
    let (grid, slots, mc) = (h.grid, h.slots, h.trials > 0);
    let g = f.group("sweep").map_err(h5err("sweep"))?;
    let idx = grid.multi_index(r.index);
    let ns = grid.schemes.len();
    match &r.outcome {
        Outcome::Skipped(why) => {
            put(&g, "skipped", &idx, &[], vec![1u8])?;
            put(&g, "skip_reason", &idx, &[], vec![fixed::<200>(why)])?;
        }
        Outcome::Done {
            sols,
            analytic,
            mc: sim,
            fbl,
        } => {
            for var in vars(mc, h.fbl) {
                match (var.kind, var.per) {
                    (Kind::F64, Per::Scheme) => {
                        let data =
                            scheme_values(sols, analytic, sim.as_deref(), fbl.as_deref(), var.name)
                                .ok_or_else(|| {
                                    Error::internal(format!("no values for {}", var.name))
                                })?;
                        put(&g, var.name, &idx, &[ns], data)?
                    }
                    (Kind::F64, Per::Slot) => put(
                        &g,
                        var.name,
                        &idx,
                        &[ns, slots],
                        slot_values(sols, var.name),
                    )?,
                    (Kind::F64, Per::Iteration) => {
                        let n = h.history_length;
                        put(&g, var.name, &idx, &[ns, n], history_values(sols, n))?
                    }
                    (Kind::U64, _) => put(
                        &g,
                        var.name,
                        &idx,
                        &[ns],
                        count_values(sols, fbl.as_deref(), var.name)?,
                    )?,
                    (Kind::Stop, _) => {
                        let v = sols.iter().map(|s| fixed::<64>(&s.stop.label())).collect();
                        put(&g, var.name, &idx, &[ns], v)?
                    }
                    _ => {}
                }
            }
        }
    }
    put(&g, "done", &idx, &[], vec![1u8])?;
    f.flush().map_err(h5err("flush"))
}

/// The `done` flags of a sweep file, flattened (point k at index k).
pub(crate) fn read_done(g: &Group) -> Result<Vec<u8>> {
    g.dataset("done")
        .and_then(|d| d.read_raw::<u8>())
        .map_err(h5err("done"))
}
