//! uavsec: physical-layer security research on AN-aided UAV links.
//!
//! Layers, each depending only on those above it in this list:
//! [`model`] (pure closed forms) <- [`scenario`] (parameters) <- [`solver`]
//! (BCD / SCA, schemes) <- [`sim`] (link-level Monte Carlo) <- [`study`] and
//! [`sweep`] (what a command does) <- [`io`] (scenario files, HDF5) <- [`cli`]
//! (parse, call, print). Beside [`model`], [`coding`] is the 5G NR LDPC code
//! layer (pure: encode, rate match, decode), used by [`sim`].
//!
//! The public API (docs/api.md, held by tests/suite/api_surface.rs against
//! docs/api-paths.txt): the study layer ([`study`], [`sweep`]: what a command
//! does), the [`scenario`], the [`model`] (types and closed forms, all of it),
//! the simulator's configuration and report ([`sim`]'s top level and
//! [`sim::config`]), the solver's schemes and solutions ([`solver`]'s top
//! level), the LDPC code ([`coding`]'s top level), the file readers and writers
//! the fronts call ([`io`]'s top level), and the CLI entry ([`cli::run`]).
//! Everything else is `pub(crate)` (`unreachable_pub` below keeps it so); what
//! the tests and benches need beyond the API is re-exported, each with its
//! reason, from the hidden `test_support` module.

#![warn(unreachable_pub)]

pub mod cli;
pub mod coding;
pub mod error;
pub mod io;
pub mod model;
pub mod scenario;
pub mod sim;
pub mod solver;
pub mod study;
pub mod sweep;
#[doc(hidden)]
pub mod test_support;

pub use error::{Error, Result};
