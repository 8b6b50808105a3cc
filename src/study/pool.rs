//! The process's one rayon pool, sized by `--threads`.

use crate::error::{Error, Result};

/// Run `f` on a rayon pool of `threads` workers (None: one per core). A
/// command runs inside one such pool, so every parallel loop below it (solves,
/// simulation work items, sweep points) shares it; the simulator, asked for the
/// pool's own size, builds none (`sim::runner`).
pub fn with_pool<R: Send>(threads: Option<usize>, f: impl FnOnce() -> R + Send) -> Result<R> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::internal(format!("thread pool: {e}")))?;
    Ok(pool.install(f))
}
