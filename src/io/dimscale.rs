//! HDF5 dimension scales written as the attributes of the HDF5 Dimension
//! Scale specification (the `H5DS` high-level library is not built here):
//! a scale carries `CLASS = "DIMENSION_SCALE"`, `NAME` and `REFERENCE_LIST`;
//! a dataset carries `DIMENSION_LIST`, one list of scale references per axis.
//! netCDF-4 readers (h5netcdf, so xarray) take the named dimensions from them
//! (docs/hdf5-layout.md, "Dimensions").

use crate::error::{Error, Result};
use hdf5::types::{FixedAscii, VarLenArray};
use hdf5::{Dataset, Group, H5Type, ObjectReference1};

fn h5err(what: &str) -> impl Fn(hdf5::Error) -> Error + '_ {
    move |e| Error::internal(format!("HDF5 dimension scale {what}: {e}"))
}

/// One entry of a scale's REFERENCE_LIST: which dataset, which of its axes.
#[derive(H5Type, Clone, Copy)]
#[repr(C)]
struct DimRef {
    dataset: ObjectReference1,
    dimension: i32,
}

/// Make the 1-D dataset `name` of `g` a dimension scale named `name`.
pub(crate) fn make_scale(g: &Group, name: &str) -> Result<()> {
    let ds = g.dataset(name).map_err(h5err(name))?;
    let class = FixedAscii::<16>::from_ascii("DIMENSION_SCALE")
        .map_err(|e| Error::internal(e.to_string()))?;
    ds.new_attr::<FixedAscii<16>>()
        .create("CLASS")
        .and_then(|a| a.write_scalar(&class))
        .map_err(h5err("CLASS"))?;
    let short: String = name.chars().filter(|c| c.is_ascii()).take(255).collect();
    let n = FixedAscii::<256>::from_ascii(&short).map_err(|e| Error::internal(e.to_string()))?;
    ds.new_attr::<FixedAscii<256>>()
        .create("NAME")
        .and_then(|a| a.write_scalar(&n))
        .map_err(h5err("NAME"))
}

/// Attach the scales `dims` (dataset names in `g`, one per axis) to dataset `var`.
pub(crate) fn attach_scales(g: &Group, var: &str, dims: &[String]) -> Result<()> {
    let ds: Dataset = g.dataset(var).map_err(h5err(var))?;
    let refs = dims
        .iter()
        .map(|d| g.reference::<ObjectReference1>(d).map_err(h5err(d)))
        .collect::<Result<Vec<_>>>()?;
    let list: Vec<VarLenArray<ObjectReference1>> = refs
        .iter()
        .map(|r| VarLenArray::from_slice(&[*r]))
        .collect();
    ds.new_attr_builder()
        .with_data(&list)
        .create("DIMENSION_LIST")
        .map_err(h5err("DIMENSION_LIST"))?;
    Ok(())
}

/// Write each scale's REFERENCE_LIST: every (dataset, axis) it is attached to.
pub(crate) fn write_reference_lists(g: &Group, uses: &[(String, Vec<String>)]) -> Result<()> {
    let mut scales: Vec<String> = uses.iter().flat_map(|(_, d)| d.iter().cloned()).collect();
    scales.sort();
    scales.dedup();
    for s in scales {
        let mut entries = Vec::new();
        for (var, dims) in uses {
            for (axis, d) in dims.iter().enumerate() {
                if *d == s {
                    entries.push(DimRef {
                        dataset: g.reference::<ObjectReference1>(var).map_err(h5err(var))?,
                        dimension: axis as i32,
                    });
                }
            }
        }
        let ds = g.dataset(&s).map_err(h5err(&s))?;
        ds.new_attr_builder()
            .with_data(&entries)
            .create("REFERENCE_LIST")
            .map_err(h5err("REFERENCE_LIST"))?;
    }
    Ok(())
}
