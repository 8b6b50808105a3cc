//! Input and output: scenario files, provenance, HDF5.

pub mod dimscale;
pub mod eves_file;
pub mod fbl_output;
pub mod finite;
pub mod hdf5_coded;
pub mod hdf5_file;
pub mod montecarlo_file;
pub mod output_path;
pub mod provenance;
pub mod results;
pub mod scenario_file;
pub mod security_gap_file;
pub mod sweep_check;
pub mod sweep_coded;
pub mod sweep_file;
pub mod sweep_merge;
pub mod sweep_output;
pub mod untrusted;

pub use provenance::Provenance;
pub use scenario_file::{PAPER_TOML, load_scenario, parse_scenario};
