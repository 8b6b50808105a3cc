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

pub use finite::ensure_finite_value;
pub use provenance::Provenance;
pub use results::read_schedules;
pub use scenario_file::{PAPER_TOML, load_scenario, parse_scenario};
pub use sweep_file::SweepHeader;
pub use sweep_file::SweepWriter;
pub use sweep_output::{SweepTarget, create_sweep_output, sweep_header};
pub use untrusted::read_untrusted_in_child_process;
