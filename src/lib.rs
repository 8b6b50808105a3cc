//! uavsec: physical-layer security research on AN-aided UAV links.
//!
//! Layers, each depending only on those above it in this list:
//! [`model`] (pure closed forms) <- [`scenario`] (parameters) <- [`solver`]
//! (BCD / SCA, schemes) <- [`sim`] (link-level Monte Carlo) <- [`study`] and
//! [`sweep`] (what a command does) <- [`io`] (scenario files, HDF5) <- [`cli`]
//! (parse, call, print). Beside [`model`], [`coding`] is the 5G NR LDPC code
//! layer (pure: encode, rate match, decode), used by [`sim`].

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
