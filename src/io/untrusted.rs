//! A bound on reading an untrusted file (docs/hdf5-layout.md, "Integrity"):
//! libhdf5 can hang (or crash) on damaged metadata, and offers no timeout, so
//! the uavsec binary first reads and checks the whole file in a child process
//! of itself (`uavsec check-file`), killed after a time bound; only a file
//! the child read without fault is then read in this process. A child that
//! hangs, crashes or refuses the file makes the file bad input (exit 2).

use crate::error::{Error, Result};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What a file is expected to be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FileKind {
    /// A sweep file or shard (`sweep --output`, `merge`).
    Sweep,
    /// A `solve`/`simulate` output read for its schedules (`--schedule`).
    Schedule,
}

impl FileKind {
    /// The name `check-file --kind` takes.
    pub(crate) fn name(self) -> &'static str {
        match self {
            FileKind::Sweep => "sweep",
            FileKind::Schedule => "schedule",
        }
    }
}

static IN_CHILD: AtomicBool = AtomicBool::new(false);

/// Read untrusted files in a child process first: set by the uavsec binary
/// (its own executable is the child); a library caller reads in-process only.
pub fn read_untrusted_in_child_process() {
    IN_CHILD.store(true, Ordering::Relaxed);
}

/// Environment variable overriding the time bound (seconds, > 0).
pub(crate) const TIMEOUT_ENV: &str = "UAVSEC_READ_TIMEOUT_S";

/// The time bound of reading `bytes`: 30 s plus 1 s per 10 MB, or
/// `UAVSEC_READ_TIMEOUT_S`.
fn bound(bytes: u64) -> Duration {
    if let Some(s) = std::env::var(TIMEOUT_ENV)
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0 && *s < 1e7)
    {
        return Duration::from_secs_f64(s);
    }
    Duration::from_secs(30 + bytes / 10_000_000)
}

/// The checks of `kind` in this process (what the child runs).
pub(crate) fn check_here(path: &Path, kind: FileKind) -> Result<()> {
    match kind {
        FileKind::Sweep => super::sweep_check::check_sweep_file(path).map(|_| ()),
        FileKind::Schedule => {
            super::results::read_stored_scenario(path)?;
            super::results::read_schedules(path).map(|_| ())
        }
    }
}

/// Check `path` as a `kind` file in a child process with a time bound (when
/// enabled, else nothing: the caller's own reading checks the file). The
/// child prints a refusal's field and message on two lines of stdout.
pub(crate) fn check_bounded(path: &Path, kind: FileKind) -> Result<()> {
    if !IN_CHILD.load(Ordering::Relaxed) {
        return Ok(());
    }
    let name = path.display().to_string();
    let bad = |m: String| Error::input(name.clone(), m);
    let meta = std::fs::metadata(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    if !meta.is_file() {
        return Err(bad("is not a regular file".into()));
    }
    let exe = std::env::current_exe()
        .map_err(|e| Error::internal(format!("cannot find the uavsec executable: {e}")))?;
    let mut child = Command::new(exe)
        .arg("check-file")
        .arg("--kind")
        .arg(kind.name())
        .arg(path)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| Error::internal(format!("cannot start the file check: {e}")))?;
    let limit = bound(meta.len());
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) if start.elapsed() < limit => std::thread::sleep(Duration::from_millis(5)),
            Ok(None) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(bad(format!(
                    "reading it did not finish within {:.0} s (libhdf5 hangs on its damaged \
                     metadata): the file is damaged (bound: {TIMEOUT_ENV})",
                    limit.as_secs_f64()
                )));
            }
            Err(e) => return Err(Error::internal(format!("waiting for the file check: {e}"))),
        }
    };
    let mut out = String::new();
    if let Some(mut s) = child.stdout.take() {
        use std::io::Read;
        let _ = s.read_to_string(&mut out);
    }
    match status.code() {
        Some(0) => Ok(()),
        Some(2) => {
            let (field, message) = out.split_once('\n').unwrap_or((&name, &out));
            Err(Error::input(field, message.trim_end()))
        }
        _ => Err(bad(format!(
            "reading it made libhdf5 fail ({status}): the file is damaged"
        ))),
    }
}
