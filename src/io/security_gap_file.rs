//! The output file of `security-gap` (docs/security-gap.md): JSON (`.json`) or
//! HDF5 (`.h5`), written to a temporary file, fsynced and published
//! exclusively as every output (docs/output-files.md).

use super::hdf5_file::{put_f64_attr, put_f64_dataset, put_str_attr, write_atomic};
use super::output_path::{publish, sync_file, temp_path};
use crate::error::{Error, Result};
use crate::study::security_gap_design::GapReport;
use serde_json::Value;
use std::io::Write;
use std::path::Path;

/// The format of an output path by its extension; an input error naming
/// `--output` otherwise.
pub(crate) fn gap_output_is_hdf5(path: &Path) -> Result<bool> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("json") => Ok(false),
        Some("h5") => Ok(true),
        _ => Err(Error::input(
            "--output",
            format!(
                "{}: unknown format; allowed: a name ending in .json or .h5",
                path.display()
            ),
        )),
    }
}

/// Write the report `json` (and, as HDF5, `rep`'s curve as datasets) to `path`.
pub(crate) fn write_gap_output(
    path: &Path,
    force: bool,
    rep: &GapReport,
    json: &Value,
) -> Result<()> {
    let text = serde_json::to_string_pretty(json).map_err(|e| Error::internal(e.to_string()))?;
    if !gap_output_is_hdf5(path)? {
        super::hdf5_file::check_output_path(path, force)?;
        let tmp = temp_path(path);
        let r = (|| {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp)
                .map_err(|e| Error::environment(format!("cannot create {}: {e}", tmp.display())))?;
            f.write_all(text.as_bytes())
                .and_then(|_| f.write_all(b"\n"))
                .map_err(|e| Error::environment(format!("cannot write {}: {e}", tmp.display())))?;
            drop(f);
            sync_file(&tmp)?;
            publish(&tmp, path, force)
        })();
        if r.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        return r;
    }
    write_atomic(path, force, |f| {
        let g = f
            .create_group("security_gap")
            .map_err(super::hdf5_file::h5err("security_gap"))?;
        let col = |h: &dyn Fn(&crate::study::security_gap::GapPoint) -> f64| {
            rep.points.iter().map(h).collect::<Vec<f64>>()
        };
        put_f64_dataset(&g, "sinr_db", &col(&|p| p.sinr_db), "dB")?;
        put_f64_dataset(&g, "packets", &col(&|p| p.packets as f64), "1")?;
        put_f64_dataset(&g, "bler", &col(&|p| p.bler), "1")?;
        put_f64_dataset(&g, "bler_ci95_low", &col(&|p| p.bler_ci95[0]), "1")?;
        put_f64_dataset(&g, "bler_ci95_high", &col(&|p| p.bler_ci95[1]), "1")?;
        put_f64_dataset(&g, "ber", &col(&|p| p.ber), "1")?;
        put_f64_dataset(&g, "ber_ci95_low", &col(&|p| p.ber_ci95[0]), "1")?;
        put_f64_dataset(&g, "ber_ci95_high", &col(&|p| p.ber_ci95[1]), "1")?;
        for (name, v) in [
            ("reliability_threshold_db", rep.reliability_threshold_db),
            ("security_threshold_db", rep.security_threshold_db),
            ("security_gap_db", rep.security_gap_db),
        ] {
            if let Some(v) = v {
                put_f64_attr(&g, name, v)?;
            }
        }
        // Every value of the JSON report (settings, code, designed slots).
        put_str_attr(&g, "report_json", &text)
    })
}
