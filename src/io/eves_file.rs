//! Several Eves in HDF5: `/schemes/<NAME>/montecarlo/eves` (docs/hdf5-layout.md
//! "Several Eves"): every Eve's per-slot columns as [eve, slot] datasets, the
//! worst Eve's per-slot columns, the positions and the worst-Eve summaries.

use super::hdf5_file::{group, put_f64_array, put_f64_attr, put_str_attr};
use crate::error::Result;
use crate::sim::eves::{EVE_COLUMNS, EvesReport, SUMMARY_COLUMNS, WORST_COLUMNS};
use hdf5::Group;

/// Write `e` into `mc/eves`. A column is written when every Eve and slot has a
/// finite value (no NaN is ever written), as for the scenario's Eve.
pub(crate) fn write_eves(mc: &Group, e: &EvesReport) -> Result<()> {
    let g = group(mc, "eves")?;
    let k = e.positions.len();
    let n = e.worst.len();
    let xy: Vec<f64> = e.positions.iter().flatten().copied().collect();
    put_f64_array(&g, "eve_xy_m", &xy, &[k, 2], "m", &["eve", "xy"])?;
    put_str_attr(
        &g,
        "worst_eve_rule",
        "per slot the analytically worst Eve, argmax_k of her gain h_ae,k (the design's rule; ties: lowest index); eve 0 is geometry.eve_xy_m, eve k >= 1 geometry.extra_eves_xy_m[k - 1], each on her own random stream",
    )?;
    for &(name, _, _, get) in SUMMARY_COLUMNS {
        if let Some(v) = get(e).filter(|v| v.is_finite()) {
            put_f64_attr(&g, name, v)?;
        }
    }
    for &(name, unit, _, get) in EVE_COLUMNS {
        let v: Option<Vec<f64>> = e.per_eve.iter().flatten().map(get).collect();
        if let Some(v) = v.filter(|v| v.iter().all(|x| x.is_finite())) {
            put_f64_array(&g, name, &v, &[k, n], unit, &["eve", "slot"])?;
        }
    }
    for &(name, unit, _, get) in WORST_COLUMNS {
        let v: Option<Vec<f64>> = e.worst.iter().map(get).collect();
        if let Some(v) = v.filter(|v| v.iter().all(|x| x.is_finite())) {
            put_f64_array(&g, &format!("worst_{name}"), &v, &[n], unit, &["slot"])?;
        }
    }
    Ok(())
}
