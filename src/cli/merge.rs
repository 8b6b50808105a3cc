//! `uavsec merge OUT.h5 SHARD.h5...`: one file from the shards of a sweep.

use super::args::MergeArgs;
use crate::error::Result;
use crate::io::sweep_merge::merge_shards;

/// Run `merge`; the summary goes to stderr (stdout carries results only).
pub(super) fn run(a: &MergeArgs) -> Result<i32> {
    let points = merge_shards(&a.output, a.force, &a.shards)?;
    eprintln!(
        "merged {} shards ({points} points) into {}",
        a.shards.len(),
        a.output.display()
    );
    Ok(0)
}
