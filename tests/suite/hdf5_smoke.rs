//! HDF5 builds and works: a group, an f64 dataset and a variable-length
//! unicode attribute written and read back.

use hdf5::types::VarLenUnicode;

#[test]
fn write_and_read_back_group_dataset_unicode_attribute() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("smoke.h5");
    let data: Vec<f64> = (0..17).map(|k| (k as f64).sqrt() * 1e-3).collect();
    let label = "ASR ≥ 0 · γ₀ = 80 dB";
    {
        let f = hdf5::File::create(&path).unwrap();
        let g = f.create_group("jtdora").unwrap();
        let ds = g
            .new_dataset_builder()
            .with_data(&data)
            .create("pa")
            .unwrap();
        let s: VarLenUnicode = label.parse().unwrap();
        ds.new_attr::<VarLenUnicode>()
            .create("units")
            .unwrap()
            .write_scalar(&s)
            .unwrap();
    }
    let f = hdf5::File::open(&path).unwrap();
    let ds = f.group("jtdora").unwrap().dataset("pa").unwrap();
    assert_eq!(ds.read_raw::<f64>().unwrap(), data);
    let back: VarLenUnicode = ds.attr("units").unwrap().read_scalar().unwrap();
    assert_eq!(back.as_str(), label);
}
