//! A full disk and an unwritable directory (issue 17 items 1 and 3, and the
//! small items on files): each test mounts a small tmpfs (as root, as CI
//! runs; skipped with a message otherwise), unmounted by a guard. A write
//! that fails is exit 4 (README, "Exit status") with nothing reported as
//! written; a sweep's points marked done are durable and `--resume`
//! completes the rest; `merge` never crashes and leaves no temporary file.

use crate::cli_common::{assert_ok, dir_names, uavsec};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A tmpfs of `kb` KiB mounted in a temporary directory; unmounted on drop.
struct Tmpfs {
    _dir: tempfile::TempDir,
    mnt: PathBuf,
    kb: u64,
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false)
}

impl Tmpfs {
    /// The mount, or None (with a message) when not root or mount fails.
    fn mount(kb: u64, read_only: bool) -> Option<Tmpfs> {
        if !is_root() {
            eprintln!("skipped: mounting a tmpfs needs root (CI runs as root)");
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        let mnt = dir.path().join("mnt");
        std::fs::create_dir(&mnt).unwrap();
        let opts = format!("size={kb}k{}", if read_only { ",ro" } else { "" });
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &opts, "tmpfs"])
            .arg(&mnt)
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if !ok {
            eprintln!("skipped: cannot mount a tmpfs here (no mount permission)");
            return None;
        }
        Some(Tmpfs { _dir: dir, mnt, kb })
    }

    fn path(&self, name: &str) -> PathBuf {
        self.mnt.join(name)
    }

    /// Empty the mount, then leave about `free_kb` KiB free with a filler file.
    fn leave_free(&self, free_kb: u64) {
        for e in std::fs::read_dir(&self.mnt).unwrap() {
            let _ = std::fs::remove_file(e.unwrap().path());
        }
        let fill = self.kb.saturating_sub(free_kb) as usize * 1024;
        // A filler larger than the space left fails part-way: still full.
        let _ = std::fs::write(self.path("fill"), vec![0u8; fill]);
    }

    /// The names in the mount other than the filler.
    fn left_behind(&self) -> Vec<String> {
        dir_names(&self.mnt)
            .into_iter()
            .filter(|n| n != "fill")
            .collect()
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let ok = Command::new("umount")
            .arg(&self.mnt)
            .status()
            .map(|s| s.success());
        if !matches!(ok, Ok(true)) {
            let _ = Command::new("umount").arg("-l").arg(&self.mnt).status();
        }
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "sweep",
        "--slots",
        "50",
        "--scheme",
        "JTDORA,TDPC",
        "--axis",
        "power.lambda=0.1:0.9:0.2",
        "--axis",
        "power.p_ave_dbm=-5,0,5",
        "--quiet",
        "--threads",
        "1",
    ];
    a.extend(extra);
    a.extend(["--output", s(out)]);
    uavsec(&a)
}

fn identical(a: &Path, b: &Path) {
    let c = uavsec(&["compare", s(a), s(b)]);
    assert_eq!(
        c.status.code(),
        Some(0),
        "{}{}",
        text(&c.stdout),
        text(&c.stderr)
    );
}

/// The reproducer on a smaller grid: at every amount of free space
/// the sweep either succeeds with the reference data or exits 4 without
/// "wrote", and a file it leaves is completed by `--resume` once there is
/// space (old main: exit 0, "wrote", zeros marked done).
#[test]
fn a_sweep_on_a_full_disk_fails_with_exit_4_and_resumes() {
    let Some(fs) = Tmpfs::mount(512, false) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("ref.h5");
    assert_ok(&sweep(&reference, &[]));
    let out = fs.path("sw.h5");
    let (mut failed, mut passed) = (0, 0);
    for free in [0, 40, 80, 120, 160, 200, 260, 320, 400] {
        fs.leave_free(free);
        let r = sweep(&out, &[]);
        let err = text(&r.stderr);
        match r.status.code() {
            Some(0) => {
                passed += 1;
                identical(&out, &reference);
            }
            Some(4) => {
                failed += 1;
                assert!(!err.contains("wrote"), "free {free} KiB: {err}");
                assert!(err.contains("write failed"), "free {free} KiB: {err}");
                assert!(r.stdout.is_empty(), "free {free} KiB: {}", text(&r.stdout));
                if out.exists() {
                    std::fs::remove_file(fs.path("fill")).unwrap();
                    assert_ok(&sweep(&out, &["--resume"]));
                    identical(&out, &reference);
                }
            }
            c => panic!("free {free} KiB: exit {c:?}: {err}"),
        }
        let _ = std::fs::remove_file(&out);
    }
    assert!(failed > 0 && passed > 0, "failed {failed}, passed {passed}");
}

/// `merge` onto a nearly full disk: exit 0 with the clean merge or exit 4
/// with its temporary file removed (old main: exit 139 at <= 20 KB free).
#[test]
fn merge_on_a_full_disk_fails_cleanly() {
    let Some(fs) = Tmpfs::mount(256, false) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let shard = |k: &str| {
        let p = d.join(format!("s{}.h5", &k[..1]));
        let a = [
            "sweep",
            "--slots",
            "20",
            "--scheme",
            "JTDORA,TDPC",
            "--lambda",
            "0.1:0.9:0.2",
            "--quiet",
            "--threads",
            "1",
            "--shard",
            k,
            "--output",
            s(&p),
        ];
        assert_ok(&uavsec(&a));
        p
    };
    let (s0, s1) = (shard("0/2"), shard("1/2"));
    let clean = d.join("clean.h5");
    assert_ok(&uavsec(&["merge", s(&clean), s(&s0), s(&s1)]));
    let out = fs.path("m.h5");
    let mut failed = 0;
    for free in (0..=120).step_by(8) {
        fs.leave_free(free);
        let r = uavsec(&["merge", s(&out), s(&s0), s(&s1)]);
        match r.status.code() {
            Some(0) => identical(&out, &clean),
            Some(4) => {
                failed += 1;
                assert_eq!(fs.left_behind(), Vec::<String>::new(), "free {free} KiB");
            }
            c => panic!(
                "free {free} KiB: exit {c:?} ({}): {}",
                r.status,
                text(&r.stderr)
            ),
        }
    }
    assert!(failed > 0, "no free-space level made the merge fail");
}

/// `solve` and `simulate` onto a full disk: exit 4 (the environment), not 1
/// ("internal error"); the results are on stdout; no file is left.
#[test]
fn solve_and_simulate_on_a_full_disk_exit_4_with_results_on_stdout() {
    let Some(fs) = Tmpfs::mount(64, false) else {
        return;
    };
    let out = fs.path("o.h5");
    for (free, args) in [
        (
            4,
            vec!["solve", "--slots", "20", "--scheme", "JTDORA", "--output"],
        ),
        (
            4,
            vec![
                "simulate", "--slots", "20", "--scheme", "JTDORA", "--trials", "200", "--quiet",
                "--output",
            ],
        ),
    ] {
        fs.leave_free(free);
        let mut a = args.clone();
        a.push(s(&out));
        let r = uavsec(&a);
        let err = text(&r.stderr);
        assert_eq!(r.status.code(), Some(4), "{args:?}: {err}");
        assert!(!err.contains("internal error"), "{args:?}: {err}");
        assert!(
            text(&r.stdout).contains("JTDORA"),
            "{args:?}: results not on stdout"
        );
        assert_eq!(fs.left_behind(), Vec::<String>::new(), "{args:?}");
    }
}

/// An output directory that cannot take a file (a read-only file system) is
/// found before any computation in solve, simulate, sweep and merge: exit 2,
/// nothing on stdout (old main: solve and simulate computed first).
#[test]
fn an_unwritable_output_directory_is_refused_before_computing() {
    let Some(fs) = Tmpfs::mount(64, true) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let shard = dir.path().join("s.h5");
    assert_ok(&uavsec(&[
        "sweep",
        "--slots",
        "5",
        "--lambda",
        "0.5",
        "--quiet",
        "--output",
        s(&shard),
    ]));
    let out = fs.path("o.h5");
    let o = s(&out);
    for args in [
        vec![
            "solve", "--slots", "20", "--scheme", "JTDORA", "--output", o,
        ],
        vec![
            "simulate", "--slots", "20", "--trials", "200", "--quiet", "--output", o,
        ],
        vec![
            "sweep", "--slots", "5", "--lambda", "0.5", "--quiet", "--output", o,
        ],
        vec!["merge", o, s(&shard)],
    ] {
        let r = uavsec(&args);
        let err = text(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("--output") && err.contains("cannot create a file"),
            "{args:?}: {err}"
        );
        assert!(
            r.stdout.is_empty(),
            "{args:?}: computed before refusing: {}",
            text(&r.stdout)
        );
    }
}
