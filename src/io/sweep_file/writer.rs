//! Writing the points of a streamed sweep file (docs/hdf5-layout.md,
//! "Streaming, kill and `--resume`"): durably, the `done` flag last.

use super::values::{count_values, history_values, scheme_values, slot_values};
use super::{Kind, Per, SweepHeader, Var, vars};
use crate::error::{Error, Result};
use crate::io::hdf5_file::h5err;
use crate::io::sweep_coded::{coded_count_values, coded_scheme_values};
use crate::sweep::{Outcome, PointResult};
use hdf5::types::FixedAscii;
use hdf5::{Dataset, File, H5Type, Hyperslab, SliceOrIndex};
use ndarray::{ArrayD, IxDyn};

/// Fixed-length ASCII text (non-ASCII bytes become '?', cut to N bytes).
fn fixed<const N: usize>(s: &str) -> FixedAscii<N> {
    let ascii: String = s
        .chars()
        .map(|c| if c.is_ascii() && c != '\0' { c } else { '?' })
        .take(N)
        .collect();
    FixedAscii::from_ascii(&ascii).unwrap_or_default()
}

/// Write `data` (the trailing dims `tail`) of `ds` at the grid index `idx`.
fn put<T: H5Type>(
    ds: &Dataset,
    name: &str,
    idx: &[usize],
    tail: &[usize],
    data: Vec<T>,
) -> Result<()> {
    let mut sel: Vec<SliceOrIndex> = idx.iter().map(|&i| SliceOrIndex::Index(i)).collect();
    sel.extend(tail.iter().map(|&n| SliceOrIndex::from(0..n)));
    let arr = ArrayD::from_shape_vec(IxDyn(tail), data)
        .map_err(|e| Error::internal(format!("shape of {name}: {e}")))?;
    ds.write_slice(&arr, Hyperslab::from(sel))
        .map_err(h5err(name))
}

/// The writer of a streamed sweep file: its arrays stay open for the whole
/// run (a dataset closed with unwritten data would lose the write error), and
/// a point counts as done only once durably written (docs/hdf5-layout.md,
/// "Streaming"): its arrays, flush, fsync, then its `done` flag, flush.
pub struct SweepWriter<'a> {
    file: File,
    /// The same file for fsync.
    sync: std::fs::File,
    h: &'a SweepHeader<'a>,
    arrays: Vec<(&'static Var, Dataset)>,
    done: Dataset,
    path: std::path::PathBuf,
}

impl<'a> SweepWriter<'a> {
    /// The writer of the open sweep file `file` at `path`.
    pub fn new(file: File, path: &std::path::Path, h: &'a SweepHeader<'a>) -> Result<Self> {
        let g = file.group("sweep").map_err(h5err("sweep"))?;
        let mut arrays = Vec::new();
        for var in vars(&h.parts).filter(|v| v.name != "done") {
            arrays.push((var, g.dataset(var.name).map_err(h5err(var.name))?));
        }
        let done = g.dataset("done").map_err(h5err("done"))?;
        let sync = std::fs::File::open(path).map_err(|e| {
            Error::environment(format!("cannot open {} to fsync it: {e}", path.display()))
        })?;
        Ok(SweepWriter {
            file,
            sync,
            h,
            arrays,
            done,
            path: path.to_path_buf(),
        })
    }

    /// Flush the file and fsync it: everything written so far is durable.
    fn make_durable(&self) -> Result<()> {
        self.file.flush().map_err(h5err("flush"))?;
        self.sync
            .sync_data()
            .map_err(|e| Error::environment(format!("cannot fsync {}: {e}", self.path.display())))
    }

    /// Write one finished point durably, then its `done` flag.
    pub fn write_point(&mut self, r: &PointResult) -> Result<()> {
        let (grid, slots) = (self.h.grid, self.h.slots);
        let idx = grid.multi_index(r.index);
        let ns = grid.schemes.len();
        for (var, ds) in &self.arrays {
            let name = var.name;
            match &r.outcome {
                Outcome::Skipped(why) => match name {
                    "skipped" => put(ds, name, &idx, &[], vec![1u8])?,
                    "skip_reason" => put(ds, name, &idx, &[], vec![fixed::<200>(why)])?,
                    _ => {}
                },
                Outcome::Done {
                    sols,
                    analytic,
                    mc: sim,
                    fbl,
                    coded,
                } => match (var.kind, var.per) {
                    (Kind::F64, Per::Scheme) => {
                        let data = scheme_values(
                            sols,
                            analytic,
                            (sim.as_deref(), self.h.parts.monitors.as_slice()),
                            fbl.as_deref(),
                            name,
                        )
                        .or_else(|| coded_scheme_values(coded.as_deref(), name))
                        .ok_or_else(|| Error::internal(format!("no values for {name}")))?;
                        put(ds, name, &idx, &[ns], data)?
                    }
                    (Kind::F64, Per::Slot) => {
                        put(ds, name, &idx, &[ns, slots], slot_values(sols, name))?
                    }
                    (Kind::F64, Per::Iteration) => {
                        let n = self.h.history_length;
                        put(ds, name, &idx, &[ns, n], history_values(sols, n))?
                    }
                    (Kind::U64, _) => put(
                        ds,
                        name,
                        &idx,
                        &[ns],
                        match coded_count_values(coded.as_deref(), name) {
                            Some(v) => v,
                            None => count_values(sols, fbl.as_deref(), name)?,
                        },
                    )?,
                    (Kind::Stop, _) => {
                        let v = sols.iter().map(|s| fixed::<64>(&s.stop.label())).collect();
                        put(ds, name, &idx, &[ns], v)?
                    }
                    _ => {}
                },
            }
        }
        self.make_durable()?;
        put(&self.done, "done", &idx, &[], vec![1u8])?;
        self.file.flush().map_err(h5err("flush"))
    }

    /// The end of the run: the last flags durable, the file closed.
    pub fn finish(self) -> Result<()> {
        self.make_durable()?;
        let SweepWriter {
            file, arrays, done, ..
        } = self;
        drop(arrays);
        drop(done);
        file.close().map_err(h5err("close"))
    }
}
