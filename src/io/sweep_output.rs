//! A sweep's output file: created exclusively with the plan's header, or
//! reopened for `--resume` after checking it holds the same sweep.

use super::Provenance;
use super::hdf5_file::{check_output_path, create_streamed_file, h5err, write_provenance};
use super::output_path::{publish, temp_path};
use super::sweep_file::{IDENTITY_ATTRS, SweepHeader, create_sweep};
use super::sweep_file::{attr_text, open_sweep};
use super::sweep_merge::identity_difference;
use crate::error::{Error, Result};
use crate::sweep::SweepPlan;
use std::path::Path;

/// The file header of `p`.
pub fn sweep_header(p: &SweepPlan) -> SweepHeader<'_> {
    SweepHeader {
        grid: &p.grid,
        slots: p.base.mobility.slots as usize,
        history_length: p.history_length,
        // With a precision target: its --max-trials bound (the target itself is
        // the scenario's simulation.target_stderr).
        trials: p.mc.as_ref().map_or(0, |c| {
            if c.target_stderr.is_some() {
                c.max_trials
            } else {
                c.trials
            }
        }),
        batches: p.mc.as_ref().map_or(0, |c| c.batches),
        scenario_toml: p.base.to_toml(),
        seed: p.base.simulation.seed,
        shard: p.shard,
        fbl: crate::sweep::sweep_has_fbl(&p.base, &p.grid),
        coded: crate::sweep::coded::sweep_has_coded(&p.base, &p.grid),
        monitors: p.base.simulation.monitors.clone(),
    }
}

/// A sweep's open output file, and with `--force` the lock on the file it
/// replaced, held for the whole run.
pub struct SweepTarget {
    pub file: hdf5::File,
    pub replaced: Option<std::fs::File>,
}

/// The lock every writer of a sweep file holds (`flock(2)`, the lock libhdf5
/// takes on a file it opens for writing, so the one `--resume` meets):
/// a file that is locked is being written by another run, exit 2.
fn lock_replaced(path: &Path) -> Result<std::fs::File> {
    let bad = |m: String| Error::input("--output", format!("{}: {m}", path.display()));
    let f =
        std::fs::File::open(path).map_err(|e| bad(format!("cannot open it to replace it: {e}")))?;
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(std::fs::TryLockError::WouldBlock) => Err(bad(
            "is being written by another uavsec run (it holds the file's lock); nothing was computed"
                .into(),
        )),
        Err(std::fs::TryLockError::Error(e)) => Err(bad(format!("cannot lock it: {e}"))),
    }
}

/// Write the header of `p` into the new file `f` (provenance, `/sweep`, every
/// array allocated and filled), flushed.
fn fill_header(f: &hdf5::File, p: &SweepPlan) -> Result<()> {
    let h = sweep_header(p);
    let prov = Provenance::now(&p.base, h.trials, rayon::current_num_threads());
    write_provenance(f, &prov, "sweep")?;
    create_sweep(f, &h)?;
    f.flush().map_err(h5err("flush"))
}

/// Create `path` (which must not exist) with the header of `p`; on error it
/// is removed.
fn create_new(path: &Path, p: &SweepPlan) -> Result<hdf5::File> {
    let f = create_streamed_file(path).map_err(|e| {
        let text = e.to_string();
        if text.contains("File exists") {
            Error::input(
                "--output",
                format!("cannot create {} exclusively: {text}", path.display()),
            )
        } else {
            // Not EEXIST: a file there is this process's partial one.
            let _ = std::fs::remove_file(path);
            Error::environment(format!(
                "cannot create {}: {text}; nothing was computed",
                path.display()
            ))
        }
    })?;
    if let Err(e) = fill_header(&f, p) {
        drop(f);
        let _ = std::fs::remove_file(path);
        return Err(match e {
            Error::Environment(m) => Error::environment(format!(
                "{m} (allocating the sweep's arrays in {}); nothing was computed, no file is left",
                path.display()
            )),
            other => other,
        });
    }
    Ok(f)
}

/// Create the output exclusively; with `force` an existing regular file is
/// replaced, after taking its lock (exit 2 if another run holds it), by a new
/// file written next to it and renamed over it.
pub fn create_sweep_output(path: &Path, force: bool, p: &SweepPlan) -> Result<SweepTarget> {
    check_output_path(path, force)?;
    if !(force && path.is_file()) {
        return Ok(SweepTarget {
            file: create_new(path, p)?,
            replaced: None,
        });
    }
    let replaced = lock_replaced(path)?;
    let tmp = temp_path(path);
    let file = create_new(&tmp, p)?;
    if let Err(e) = publish(&tmp, path, true) {
        drop(file);
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    Ok(SweepTarget {
        file,
        replaced: Some(replaced),
    })
}

/// Reopen a killed sweep's file; it must be the same sweep and shard.
pub(crate) fn reopen_sweep_output(path: &Path, p: &SweepPlan) -> Result<hdf5::File> {
    let field = format!("--resume {}", path.display());
    super::sweep_merge::check_untrusted_sweep(path)?;
    {
        let (_f, g) = open_sweep(path)?;
        let probe = probe_file(p)?;
        let pg = probe
            .group("sweep")
            .map_err(|e| Error::internal(format!("probe: {e}")))?;
        let mut names: Vec<&str> = IDENTITY_ATTRS.to_vec();
        names.extend(["seed", "shard"]);
        for n in names {
            if attr_text(&g, n)? != attr_text(&pg, n)? {
                return Err(Error::input(
                    field,
                    format!("the file is a different sweep: `{n}` differs from these arguments"),
                ));
            }
        }
        if let Some(d) = identity_difference(&g, &pg)? {
            return Err(Error::input(
                field,
                format!("the file is a different sweep: {d} differ"),
            ));
        }
    }
    hdf5::File::open_rw(path).map_err(|e| Error::input(field, format!("cannot reopen: {e}")))
}

/// An in-memory file (never written to disk, so no temporary directory is
/// needed) with this sweep's header, to compare against on --resume.
fn probe_file(p: &SweepPlan) -> Result<hdf5::File> {
    let name = format!("uavsec-resume-probe-{}.h5", std::process::id());
    let f = hdf5::File::with_options()
        .with_fapl(|a| a.core_filebacked(false))
        .create(&name)
        .map_err(|e| Error::internal(format!("in-memory probe file: {e}")))?;
    create_sweep(&f, &sweep_header(p))?;
    Ok(f)
}
