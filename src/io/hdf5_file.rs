//! HDF5 output (layout in `docs/hdf5-layout.md`): atomic writes, units and
//! provenance as attributes, strings as variable-length unicode.

pub(crate) use super::output_path::check_output_path;
use super::output_path::{publish, sync_file, temp_path};
use super::provenance::Provenance;
use crate::error::{Error, Result};
use hdf5::types::VarLenUnicode;
use hdf5::{File, Group, Location};
use std::path::Path;

/// A failed HDF5 call while writing an output: the environment's failure
/// (disk full, I/O error), exit 4; nothing is reported as written.
pub(crate) fn h5err(what: &str) -> impl Fn(hdf5::Error) -> Error + '_ {
    move |e| Error::environment(format!("HDF5 {what}: {e}"))
}

/// Create `path` exclusively as an HDF5 file in the 1.10 format, whose
/// metadata (superblock, object headers, chunk indices) all carry checksums
/// (docs/hdf5-layout.md, "Integrity"). For files written at once
/// (`write_atomic`): a 1.10 superblock marks a file open for writing, and
/// libhdf5 refuses to open one whose writer was killed.
pub(crate) fn create_file(path: &Path) -> hdf5::Result<File> {
    File::with_options()
        .with_fapl(|p| p.libver_v110())
        .create_excl(path)
}

/// Create `path` exclusively as an HDF5 file in the 1.8 format (checksummed
/// superblock and object headers; chunk indices are version-1 B-trees, which
/// have none): for a streamed sweep file, which must open again after its
/// writer was killed (`--resume`).
pub(crate) fn create_streamed_file(path: &Path) -> hdf5::Result<File> {
    File::with_options()
        .with_fapl(|p| p.libver_v18())
        .create_excl(path)
}

/// A unicode string for HDF5 (NUL bytes, which HDF5 strings cannot hold, become U+FFFD).
fn unicode(s: &str) -> VarLenUnicode {
    s.replace('\0', "\u{FFFD}").parse().unwrap_or_default()
}

/// Write a variable-length unicode string attribute.
pub(crate) fn put_str_attr(loc: &Location, name: &str, value: &str) -> Result<()> {
    loc.new_attr::<VarLenUnicode>()
        .create(name)
        .and_then(|a| a.write_scalar(&unicode(value)))
        .map_err(h5err(name))
}

/// The last guard before a number reaches a file: a non-finite value is an
/// internal error naming the quantity (never written).
pub(crate) fn ensure_finite(loc: &Location, name: &str, data: &[f64]) -> Result<()> {
    match data.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::internal(format!(
            "{}/{name}[{i}] = {} is not finite; nothing was written",
            loc.name().trim_end_matches('/'),
            data[i]
        ))),
    }
}

/// Write a scalar f64 attribute (finite).
pub fn put_f64_attr(loc: &Location, name: &str, value: f64) -> Result<()> {
    ensure_finite(loc, name, &[value])?;
    put_input_f64_attr(loc, name, value)
}

/// Write a scalar f64 attribute holding an input that may be documented as
/// infinite (`bob.an_residual_db = -inf`, `channel.rician_k_db = inf`): stored
/// as the IEEE infinity, read back as such; NaN is never written.
pub(crate) fn put_input_f64_attr(loc: &Location, name: &str, value: f64) -> Result<()> {
    if value.is_nan() {
        return Err(Error::internal(format!(
            "{}/{name} is NaN; nothing was written",
            loc.name().trim_end_matches('/')
        )));
    }
    loc.new_attr::<f64>()
        .create(name)
        .and_then(|a| a.write_scalar(&value))
        .map_err(h5err(name))
}

/// Write a scalar u64 attribute.
pub(crate) fn put_u64_attr(loc: &Location, name: &str, value: u64) -> Result<()> {
    loc.new_attr::<u64>()
        .create(name)
        .and_then(|a| a.write_scalar(&value))
        .map_err(h5err(name))
}

/// Write a 1-D f64 dataset (finite) with a `units` attribute.
pub fn put_f64_dataset(g: &Group, name: &str, data: &[f64], units: &str) -> Result<()> {
    ensure_finite(g, name, data)?;
    let ds = g
        .new_dataset_builder()
        .fletcher32()
        .with_data(data)
        .create(name)
        .map_err(h5err(name))?;
    put_str_attr(&ds, "units", units)?;
    flush_dataset(&ds, name)
}

/// Flush a dataset just written while its handle is open: a write error (a
/// full disk) is reported here. Dropping a dataset with unwritten data would
/// lose the error (libhdf5's close fails silently) and has left an identifier
/// that crashed a later flush (issue 17).
pub(crate) fn flush_dataset(ds: &hdf5::Dataset, name: &str) -> Result<()> {
    ds.flush().map_err(h5err(name))
}

/// Write an n-D f64 dataset (row-major `shape`) with `units` and the names of its axes.
pub(crate) fn put_f64_array(
    g: &Group,
    name: &str,
    data: &[f64],
    shape: &[usize],
    units: &str,
    axes: &[&str],
) -> Result<()> {
    ensure_finite(g, name, data)?;
    let arr = ndarray::ArrayD::from_shape_vec(ndarray::IxDyn(shape), data.to_vec())
        .map_err(|e| Error::internal(format!("shape of {name}: {e}")))?;
    let ds = g
        .new_dataset_builder()
        .fletcher32()
        .with_data(&arr)
        .create(name)
        .map_err(h5err(name))?;
    put_str_attr(&ds, "units", units)?;
    put_str_attr(&ds, "axes", &axes.join(","))?;
    flush_dataset(&ds, name)
}

/// Write a 1-D dataset of unicode strings. Variable-length data cannot take
/// HDF5 filters (libhdf5 refuses fletcher32 on them): readers check these
/// names by value (docs/hdf5-layout.md, "Integrity").
pub(crate) fn put_str_dataset(g: &Group, name: &str, data: &[&str]) -> Result<()> {
    let v: Vec<VarLenUnicode> = data.iter().map(|s| unicode(s)).collect();
    g.new_dataset_builder()
        .with_data(&v)
        .create(name)
        .map_err(h5err(name))
        .and_then(|ds| flush_dataset(&ds, name))
}

/// Create a group.
pub(crate) fn group(parent: &Group, name: &str) -> Result<Group> {
    parent.create_group(name).map_err(h5err(name))
}

/// Provenance as root attributes, the scenario as attributes of `/scenario`
/// (one per field, dotted names) and as its TOML text.
pub(crate) fn write_provenance(f: &File, p: &Provenance, kind: &str) -> Result<()> {
    put_str_attr(f, "kind", kind)?;
    put_str_attr(f, "uavsec_version", &p.version)?;
    put_str_attr(f, "git_commit", &p.git_commit)?;
    put_str_attr(f, "command_line", &p.command_line)?;
    put_u64_attr(f, "seed", p.seed)?;
    put_u64_attr(f, "trials", p.trials)?;
    put_u64_attr(f, "threads", p.threads as u64)?;
    put_str_attr(f, "created_utc", &p.created_utc)?;
    let toml_text = p.scenario.to_toml();
    put_str_attr(f, "scenario_toml", &toml_text)?;
    let g = group(f, "scenario")?;
    put_str_attr(&g, "toml", &toml_text)?;
    // The text lives in the global heap, which has no checksum: its digest
    // (an integer in the checksummed object header) lets a reader verify it.
    put_u64_attr(
        &g,
        "toml_fnv1a64",
        crate::model::stable_hash::fnv1a64(&toml_text),
    )?;
    let table: toml::Table = toml_text
        .parse()
        .map_err(|e| Error::internal(format!("scenario TOML: {e}")))?;
    for (section, v) in &table {
        let Some(t) = v.as_table() else { continue };
        for (key, v) in t {
            let name = format!("{section}.{key}");
            match v {
                // An input, possibly a documented infinity (-inf / inf).
                toml::Value::Float(x) => put_input_f64_attr(&g, &name, *x)?,
                // Every integer field is a u64; the seed exactly, also above 2^63
                // (where the TOML text holds it as a string).
                _ if name == "simulation.seed" => {
                    put_u64_attr(&g, &name, p.scenario.simulation.seed)?
                }
                toml::Value::Integer(i) => put_u64_attr(&g, &name, *i as u64)?,
                // A list of names (simulation.monitors): its TOML text.
                toml::Value::Array(a)
                    if a.iter().any(toml::Value::is_str) || name == "simulation.monitors" =>
                {
                    put_str_attr(&g, &name, &v.to_string())?
                }
                toml::Value::Array(a) => {
                    let xs: Vec<f64> = a.iter().filter_map(|x| x.as_float()).collect();
                    ensure_finite(&g, &name, &xs)?;
                    g.new_attr_builder()
                        .with_data(&xs)
                        .create(name.as_str())
                        .map_err(h5err(&name))?;
                }
                other => put_str_attr(&g, &name, &other.to_string())?,
            }
        }
    }
    Ok(())
}

/// Write `path` exclusively: `fill` writes a temporary file in the target
/// directory, which is flushed, closed, fsynced and then linked to `path`
/// (failing, exit 2, if `path` appeared meanwhile), or with `force` renamed
/// over the regular file `path` (docs/output-files.md). On any error this
/// process's temporary file is removed and an existing `path` is untouched.
pub fn write_atomic(
    path: &Path,
    force: bool,
    fill: impl FnOnce(&File) -> Result<()>,
) -> Result<()> {
    check_output_path(path, force)?;
    let tmp = temp_path(path);
    let result = (|| {
        let f = create_file(&tmp)
            .map_err(|e| Error::environment(format!("cannot create {}: {e}", tmp.display())))?;
        fill(&f)?;
        f.flush().map_err(h5err("flush"))?;
        f.close().map_err(h5err("close"))?;
        sync_file(&tmp)?;
        publish(&tmp, path, force)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| match e {
        Error::Environment(m) => {
            Error::environment(format!("{m}; {} was not written", path.display()))
        }
        other => other,
    })
}

/// Read a unicode string attribute.
pub(crate) fn get_str_attr(loc: &Location, name: &str) -> Result<String> {
    let a = loc.attr(name).map_err(h5err(name))?;
    let s: VarLenUnicode = a.read_scalar().map_err(h5err(name))?;
    Ok(s.as_str().to_string())
}
