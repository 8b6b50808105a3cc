//! A sweep's output file: created exclusively with the plan's header, or
//! reopened for `--resume` after checking it holds the same sweep.

use super::Provenance;
use super::hdf5_file::{check_output_path, write_provenance};
use super::sweep_file::{IDENTITY_ATTRS, SweepHeader, create_sweep};
use super::sweep_merge::{attr_text, identity_difference, open_sweep};
use crate::error::{Error, Result};
use crate::study::SweepPlan;
use std::path::{Path, PathBuf};

/// The file header of `p`.
pub(crate) fn sweep_header(p: &SweepPlan) -> SweepHeader<'_> {
    SweepHeader {
        grid: &p.grid,
        slots: p.base.mobility.slots as usize,
        history_length: p.history_length,
        trials: p.mc.as_ref().map_or(0, |c| c.trials),
        batches: p.mc.as_ref().map_or(0, |c| c.batches),
        scenario_toml: p.base.to_toml(),
        seed: p.base.simulation.seed,
        shard: p.shard,
        fbl: crate::sweep::sweep_has_fbl(&p.base, &p.grid),
    }
}

/// Create the output exclusively (replacing a regular file only with `force`).
pub(crate) fn create_sweep_output(path: &Path, force: bool, p: &SweepPlan) -> Result<hdf5::File> {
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
    let h = sweep_header(p);
    let prov = Provenance::now(&p.base, h.trials, rayon::current_num_threads());
    let made = write_provenance(&f, &prov, "sweep").and_then(|_| create_sweep(&f, &h).map(|_| ()));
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
pub(crate) fn reopen_sweep_output(path: &Path, p: &SweepPlan) -> Result<hdf5::File> {
    let field = format!("--resume {}", path.display());
    {
        let (_f, g) = open_sweep(path)?;
        let probe = probe_file(p)?;
        let (_pf, pg) = open_sweep(&probe.0)?;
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

/// A throw-away file with this sweep's header, to compare against on --resume.
fn probe_file(p: &SweepPlan) -> Result<TempFile> {
    let path = std::env::temp_dir().join(format!("uavsec-resume-probe-{}.h5", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let f =
        hdf5::File::create_excl(&path).map_err(|e| Error::internal(format!("probe file: {e}")))?;
    let t = TempFile(path);
    create_sweep(&f, &sweep_header(p))?;
    Ok(t)
}

/// A file removed when dropped.
struct TempFile(PathBuf);

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}
