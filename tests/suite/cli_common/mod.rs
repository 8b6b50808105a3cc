//! Shared helpers of the tests that run the binary: run it, read its JSON,
//! build a scenario from scenarios/paper.toml, and assert a success or an
//! exit-2 refusal.

use std::path::Path;
use std::process::{Command, Output};

/// Run the uavsec binary with `args`.
pub fn uavsec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_uavsec"))
        .args(args)
        .output()
        .expect("run uavsec")
}

/// The run exited 0 (its stderr shown otherwise).
pub fn assert_ok(out: &Output) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON on stdout of a run that exited 0.
pub fn json_of(out: &Output) -> serde_json::Value {
    assert_ok(out);
    serde_json::from_slice(&out.stdout).expect("stdout is JSON and nothing else")
}

/// Run the binary with `args` and read the JSON on its stdout (exit 0).
pub fn json(args: &[&str]) -> serde_json::Value {
    json_of(&uavsec(args))
}

/// `simulate` and then `validate` (300 trials, quiet) with the extra `args`
/// both exit 2 with an empty stdout and a stderr that holds every needle.
pub fn simulate_and_validate_refuse(args: &[&str], needles: &[&str]) {
    for cmd in ["simulate", "validate"] {
        let mut a = vec![cmd, "--trials", "300", "--quiet"];
        a.extend(args);
        let out = uavsec(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{a:?}: {err}");
        assert!(out.stdout.is_empty(), "{a:?}");
        for n in needles {
            assert!(err.contains(n), "{a:?}: stderr lacks {n:?}: {err}");
        }
    }
}

/// The names in folder `d`, sorted: what a run left behind.
pub fn dir_names(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

pub fn paper_with(edit: impl Fn(String) -> String) -> String {
    edit(
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml"))
            .unwrap(),
    )
}

/// The run of `args` exits 2 with `field` in its stderr.
pub fn refused(args: &[&str], field: &str) {
    let out = uavsec(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(field), "{args:?}: {err}");
}

pub fn assert_bad(out: Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(
        out.stdout.is_empty(),
        "stdout not empty: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

pub fn bad_file(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.toml");
    std::fs::write(&p, text).unwrap();
    assert_bad(uavsec(&["asr", p.to_str().unwrap()]), needles);
}

/// Run the calling test alone among this binary's tests that use HDF5.
///
/// A test that holds an HDF5 file open (HDF5 takes an `flock` on it) while
/// another test of the same process spawns `uavsec` lets the child inherit
/// that descriptor, and with it the lock; the first test's own `uavsec` on
/// the file then fails with "unable to lock file" (errno 11) until the other
/// child exits. Holding this guard for the whole test rules that out.
pub fn hdf5_serial() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}
