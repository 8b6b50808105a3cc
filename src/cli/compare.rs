//! `uavsec compare A.h5 B.h5`: the data arrays of two sweep files, bit for bit
//! (attributes, i.e. provenance, and wall-clock arrays are not compared).

use super::args::CompareArgs;
use super::{EXIT_FAIL, emit};
use crate::error::Result;
use crate::io::sweep_merge::first_difference;

/// Run `compare`: exit 0 when identical, 3 naming the first difference.
pub(super) fn run(a: &CompareArgs) -> Result<i32> {
    match first_difference(&a.a, &a.b)? {
        None => {
            emit("identical data arrays\n")?;
            Ok(0)
        }
        Some(d) => {
            emit(&format!("different: {d}\n"))?;
            Ok(EXIT_FAIL)
        }
    }
}
