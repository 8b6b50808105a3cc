//! The `--output` path: every check that can fail is made before any
//! computation, and the final step is exclusive (docs/output-files.md): a
//! temporary file in the target directory is fsynced and hard-linked to the
//! target (`link(2)` fails if the target exists), or with `--force` renamed
//! over it if it is a regular file.

use crate::error::{Error, Result};
use std::ffi::OsStr;
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Longest file name most file systems accept (bytes, NAME_MAX).
pub(crate) const NAME_MAX: usize = 255;
/// Bytes the temporary name adds to the target's name: `.` + `.tmp-` + pid
/// (<= 10 digits) + `-` + a counter (<= 20 digits).
pub(crate) const TEMP_NAME_EXTRA: usize = 1 + 5 + 10 + 1 + 20;

fn bad(path: &Path, why: impl std::fmt::Display) -> Error {
    Error::input("--output", format!("{}: {why}", path.display()))
}

/// The directory that will hold `path` ("." for a bare name).
pub(crate) fn output_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Check `path` can receive the output: a file name (no trailing slash) short
/// enough for its temporary twin, in an existing directory, and either absent
/// or (with `force`) a regular file. Symbolic links are refused.
pub(crate) fn check_output_path(path: &Path, force: bool) -> Result<()> {
    let raw = path.as_os_str().as_bytes();
    if raw.is_empty() {
        return Err(Error::input("--output", "is empty; allowed: a file name"));
    }
    if raw.ends_with(b"/") {
        return Err(bad(
            path,
            "ends with '/'; allowed: a file name, not a directory",
        ));
    }
    let Some(name) = path.file_name() else {
        return Err(bad(path, "has no file name; allowed: a file name"));
    };
    if name.len() + TEMP_NAME_EXTRA > NAME_MAX {
        return Err(bad(
            path,
            format!(
                "the file name is {} bytes; allowed: at most {} bytes (its temporary name adds {TEMP_NAME_EXTRA} to the limit of {NAME_MAX})",
                name.len(),
                NAME_MAX - TEMP_NAME_EXTRA
            ),
        ));
    }
    let dir = output_dir(path);
    if !dir.is_dir() {
        return Err(bad(
            path,
            format!("directory {} does not exist", dir.display()),
        ));
    }
    check_target(path, force)?;
    check_writable(path)
}

/// The directory of `path` takes a new file: one is created exclusively
/// under this process's temporary name and removed (a read-only file
/// system, a missing permission or a full inode table is found before any
/// computation, exit 2).
fn check_writable(path: &Path) -> Result<()> {
    let probe = temp_path(path);
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(f) => {
            drop(f);
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(bad(
            path,
            format!(
                "cannot create a file in directory {}: {e}",
                output_dir(path).display()
            ),
        )),
    }
}

/// The target itself: absent, or a regular file when `force`.
fn check_target(path: &Path, force: bool) -> Result<()> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(bad(path, format!("cannot inspect it: {e}"))),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Err(bad(
            path,
            "is a symbolic link; allowed: a new name or (with --force) a regular file",
        ));
    }
    if kind.is_dir() {
        return Err(bad(path, "is a directory; allowed: a file name"));
    }
    if !kind.is_file() {
        return Err(bad(
            path,
            "is not a regular file (a device, FIFO or socket); allowed: a new name or (with --force) a regular file",
        ));
    }
    if !force {
        return Err(bad(path, "exists; pass --force to overwrite it"));
    }
    Ok(())
}

/// A fresh temporary name next to `path`, unique within this process.
pub(crate) fn temp_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path.file_name().unwrap_or(OsStr::new("out.h5"));
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".tmp-{}-{k}", std::process::id()));
    path.with_file_name(tmp)
}

/// fsync a file (its data and metadata) by path.
pub(crate) fn sync_file(path: &Path) -> Result<()> {
    std::fs::File::open(path)
        .and_then(|f| f.sync_all())
        .map_err(|e| Error::internal(format!("cannot fsync {}: {e}", path.display())))
}

/// Move the finished, fsynced `tmp` to `path`: exclusively (`link(2)`, which
/// fails if `path` exists) unless `force`, then with `rename(2)` only over a
/// regular file. `tmp` is removed in every case; the directory is fsynced.
pub(crate) fn publish(tmp: &Path, path: &Path, force: bool) -> Result<()> {
    let result = if force {
        check_target(path, true).and_then(|()| {
            std::fs::rename(tmp, path).map_err(|e| bad(path, format!("cannot replace it: {e}")))
        })
    } else {
        std::fs::hard_link(tmp, path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                bad(
                    path,
                    "was created by another process while this run computed; it was not replaced \
                     (the results are on stdout; pass --force to overwrite)",
                )
            } else {
                bad(path, format!("cannot create it: {e}"))
            }
        })
    };
    let _ = std::fs::remove_file(tmp);
    if result.is_ok() {
        // Make the new directory entry durable; not every file system allows it.
        let _ = std::fs::File::open(output_dir(path)).and_then(|d| d.sync_all());
    }
    result
}
