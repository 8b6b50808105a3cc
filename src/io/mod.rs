//! Input and output: scenario files, provenance, HDF5.

pub(crate) mod dimscale;
pub(crate) mod eves_file;
pub(crate) mod fbl_output;
pub(crate) mod finite;
pub(crate) mod hdf5_coded;
pub(crate) mod hdf5_file;
pub(crate) mod montecarlo_file;
pub(crate) mod output_path;
pub(crate) mod provenance;
pub(crate) mod results;
pub(crate) mod scenario_file;
pub(crate) mod security_gap_file;
pub(crate) mod sweep_check;
pub(crate) mod sweep_coded;
pub(crate) mod sweep_file;
pub(crate) mod sweep_merge;
pub(crate) mod sweep_output;
pub(crate) mod untrusted;

pub use finite::ensure_finite_value;
pub use provenance::Provenance;
pub use results::read_schedules;
pub use scenario_file::{PAPER_TOML, load_scenario, parse_scenario};
pub use sweep_file::SweepHeader;
pub use sweep_file::SweepWriter;
pub use sweep_output::{SweepTarget, create_sweep_output, sweep_header};
pub use untrusted::read_untrusted_in_child_process;
