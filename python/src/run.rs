//! Long calls off the Python thread: the work runs on a thread of its own,
//! inside one rayon pool sized by `threads` (as the CLI's `--threads`), while
//! the calling thread, with the GIL released, waits in short slices, reports
//! progress and polls for signals. On Ctrl-C the work is told to stop (its
//! progress hooks unwind at the next work item) and the call raises
//! `KeyboardInterrupt` within a second, whether or not the work has ended.

use crate::errors::{InternalError, to_py};
use pyo3::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// How often the waiting thread wakes to poll signals and draw progress.
const POLL: Duration = Duration::from_millis(50);
/// How long a cancelled call waits for its work to unwind before returning.
const UNWIND_GRACE: Duration = Duration::from_millis(500);

/// The unwinding payload of a cancelled run (not a panic: no hook runs).
struct Cancelled;

/// What the work and the waiting thread share: the stop flag and the units done.
#[derive(Clone, Default)]
pub struct Ctl {
    stop: Arc<AtomicBool>,
    done: Arc<AtomicU64>,
    total: Arc<AtomicU64>,
}

impl Ctl {
    /// Unwind out of the work if the caller asked to stop.
    pub fn check(&self) {
        if self.stop.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Cancelled));
        }
    }

    /// A progress hook for the library: check for a stop, count `n` units done.
    pub fn advance(&self, n: u64) {
        self.check();
        self.count(n);
    }

    /// Whether the caller asked to stop.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Count `n` units done (no stop check: for code that must not unwind).
    pub fn count(&self, n: u64) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }

    /// Set the number of units the run will do (for the progress bar).
    pub fn set_total(&self, n: u64) {
        self.total.store(n, Ordering::Relaxed);
    }
}

/// The message of a panic payload.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Call `progress(done, total)` if given.
fn report(py: Python<'_>, progress: Option<&Bound<'_, PyAny>>, ctl: &Ctl) -> PyResult<()> {
    if let Some(p) = progress {
        let done = ctl.done.load(Ordering::Relaxed);
        let total = ctl.total.load(Ordering::Relaxed);
        p.call1((done, total))?;
    }
    let _ = py;
    Ok(())
}

/// Run `work` on its own thread in a pool of `threads` workers (None: one
/// per core), the GIL released; Ctrl-C raises `KeyboardInterrupt`, an error
/// of the library its Python exception, a panic `InternalError`.
pub fn run<T: Send + 'static>(
    py: Python<'_>,
    threads: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Ctl) -> uavsec::Result<T> + Send + 'static,
) -> PyResult<T> {
    let ctl = Ctl::default();
    let (tx, rx) = channel();
    let c = ctl.clone();
    std::thread::Builder::new()
        .name("uavsec".into())
        .spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| {
                uavsec::study::with_pool(threads, || work(&c))
            }));
            let _ = tx.send(r);
        })
        .map_err(|e| InternalError::new_err(format!("cannot start the worker thread: {e}")))?;
    let mut rx = rx;
    loop {
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Err(RecvTimeoutError::Timeout) => {
                // A failing progress callable or a signal stops the work.
                if let Err(e) = report(py, progress, &ctl).and_then(|_| py.check_signals()) {
                    ctl.stop.store(true, Ordering::Relaxed);
                    let deadline = Instant::now() + UNWIND_GRACE;
                    py.detach(move || {
                        while Instant::now() < deadline {
                            if !matches!(rx.recv_timeout(POLL), Err(RecvTimeoutError::Timeout)) {
                                break;
                            }
                        }
                    });
                    return Err(e);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(InternalError::new_err(
                    "the worker thread ended without a result",
                ));
            }
            Ok(r) => {
                report(py, progress, &ctl)?;
                return match r {
                    Ok(Ok(Ok(v))) => Ok(v),
                    Ok(Ok(Err(e))) | Ok(Err(e)) => Err(to_py(py, e)),
                    Err(p) if p.is::<Cancelled>() => {
                        Err(pyo3::exceptions::PyKeyboardInterrupt::new_err("stopped"))
                    }
                    Err(p) => Err(InternalError::new_err(format!(
                        "internal error: a Rust panic: {}",
                        panic_message(p.as_ref())
                    ))),
                };
            }
        }
    }
}
