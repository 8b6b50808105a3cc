//! Input and output: scenario files, HDF5.

pub mod scenario_file;

pub use scenario_file::{Overrides, PAPER_TOML, load_scenario, parse_scenario};
