//! Files and flags of issue 17 (items 2, 4 and 5 and the small items): the
//! documented infinite inputs stored and read back, damaged values in a
//! shard refused naming the file and the dataset, a file on which libhdf5
//! hangs bounded, `sweep --force` locked out by a run holding the target,
//! `--resume` without a temporary directory, `-inf` as a flag value, short
//! numbers in messages.

use crate::cli_common::{assert_ok, hdf5_serial, uavsec};
use std::path::Path;
use std::process::Command;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn scenario_attr(path: &Path, name: &str) -> f64 {
    let _serial = hdf5_serial();
    let f = hdf5::File::open(path).unwrap();
    f.group("scenario")
        .unwrap()
        .attr(name)
        .unwrap()
        .read_scalar()
        .unwrap()
}

/// `-inf` / `inf` inputs the README documents are stored as IEEE infinities
/// and read back (old main: exit 1 "is not finite; nothing was written").
#[test]
fn documented_infinite_inputs_round_trip_through_hdf5() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (a, b) = (d.join("a.h5"), d.join("b.h5"));
    for (flag, out) in [("--an-residual-db=-inf", &a), ("--rician-k-db=inf", &b)] {
        assert_ok(&uavsec(&[
            "simulate",
            "--slots",
            "5",
            "--trials",
            "200",
            "--quiet",
            flag,
            "--output",
            s(out),
        ]));
    }
    assert_eq!(scenario_attr(&a, "bob.an_residual_db"), f64::NEG_INFINITY);
    assert_eq!(scenario_attr(&b, "channel.rician_k_db"), f64::INFINITY);
    let toml = d.join("inf.toml");
    std::fs::write(
        &toml,
        "[bob]\nan_residual_db = -inf\n[channel]\nrician_k_db = inf\n",
    )
    .unwrap();
    let sol = d.join("sol.h5");
    assert_ok(&uavsec(&[
        "solve",
        s(&toml),
        "--slots",
        "5",
        "--scheme",
        "JTDORA",
        "--output",
        s(&sol),
    ]));
    assert_eq!(scenario_attr(&sol, "bob.an_residual_db"), f64::NEG_INFINITY);
    assert_eq!(scenario_attr(&sol, "channel.rician_k_db"), f64::INFINITY);
    // Read back: the stored scenario (with its infinities) is the default of
    // --schedule and gives the same simulation as the scenario file itself.
    let sim = |extra: &[&str]| {
        let mut v = vec![
            "simulate", "--slots", "5", "--scheme", "JTDORA", "--trials", "200", "--quiet",
            "--json",
        ];
        v.extend(extra);
        let out = uavsec(&v);
        assert_ok(&out);
        let mut j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        j["schemes"][0]
            .as_object_mut()
            .unwrap()
            .remove("symbols_per_second");
        j
    };
    assert_eq!(sim(&["--schedule", s(&sol)]), sim(&[s(&toml)]));
    let sw = d.join("sw.h5");
    assert_ok(&uavsec(&[
        "sweep",
        s(&toml),
        "--slots",
        "5",
        "--scheme",
        "JTDORA",
        "--quiet",
        "--output",
        s(&sw),
    ]));
    assert_ok(&uavsec(&[
        "sweep",
        s(&toml),
        "--slots",
        "5",
        "--scheme",
        "JTDORA",
        "--quiet",
        "--resume",
        "--output",
        s(&sw),
    ]));
}

/// `--an-residual-db -inf` (a separate value) is a value, not a flag `-i`.
#[test]
fn minus_inf_is_a_flag_value() {
    assert_ok(&uavsec(&[
        "simulate",
        "--slots",
        "5",
        "--trials",
        "200",
        "--quiet",
        "--an-residual-db",
        "-inf",
    ]));
}

/// A number in a message is short: `1e-300`, not 300 digits.
#[test]
fn out_of_range_numbers_are_printed_short() {
    let out = uavsec(&[
        "simulate",
        "--slots",
        "5",
        "--trials",
        "200",
        "--an-residual-db",
        "1e-300",
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("1e-300") && err.len() < 400, "{err}");
}

/// A shard whose values are wrong (NaN result, done = 7, a dataset of the
/// wrong shape or missing) is refused by merge, compare and --resume with
/// exit 2 naming the file and the dataset (old main: exit 0 with NaN, 7
/// copied, a panic, exit 1).
#[test]
fn shards_with_bad_values_are_refused_naming_file_and_dataset() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let args = |shard: &str, out: &Path, resume: bool| {
        let mut v = vec![
            "sweep".to_string(),
            "--slots".into(),
            "5".into(),
            "--scheme".into(),
            "JTDORA".into(),
            "--lambda".into(),
            "0.2,0.5,0.8".into(),
            "--quiet".into(),
            "--shard".into(),
            shard.into(),
            "--output".into(),
            s(out).into(),
        ];
        if resume {
            v.push("--resume".into());
        }
        v
    };
    let run = |v: Vec<String>| {
        Command::new(env!("CARGO_BIN_EXE_uavsec"))
            .args(v)
            .output()
            .unwrap()
    };
    let (s0, s1) = (d.join("s0.h5"), d.join("s1.h5"));
    assert_ok(&run(args("0/2", &s0, false)));
    assert_ok(&run(args("1/2", &s1, false)));
    type Edit = fn(&hdf5::Group);
    let edits: [(&str, &str, Edit); 5] = [
        ("nan", "asr", |g| {
            let ds = g.dataset("asr").unwrap();
            let mut v: Vec<f64> = ds.read_raw().unwrap();
            v[0] = f64::NAN;
            ds.write_raw(&v).unwrap();
        }),
        ("done7", "done", |g| {
            let ds = g.dataset("done").unwrap();
            let mut v: Vec<u8> = ds.read_raw().unwrap();
            v[0] = 7;
            ds.write_raw(&v).unwrap();
        }),
        ("not_done_value", "alpha", |g| {
            let ds = g.dataset("alpha").unwrap();
            let mut v: Vec<f64> = ds.read_raw().unwrap();
            let n = v.len();
            v[n / 3] = 0.25; // point 1 (of 3) is shard 1's: no result here
            ds.write_raw(&v).unwrap();
        }),
        ("shape", "x", |g| {
            g.unlink("x").unwrap();
            g.new_dataset::<f64>().shape([3]).create("x").unwrap();
        }),
        ("missing", "history", |g| g.unlink("history").unwrap()),
    ];
    for (tag, dataset, edit) in edits {
        let bad = d.join(format!("{tag}.h5"));
        std::fs::copy(&s0, &bad).unwrap();
        {
            let _serial = hdf5_serial();
            let f = hdf5::File::open_rw(&bad).unwrap();
            edit(&f.group("sweep").unwrap());
        }
        let m = d.join(format!("m_{tag}.h5"));
        for v in [
            vec![
                "merge".to_string(),
                s(&m).into(),
                s(&bad).into(),
                s(&s1).into(),
            ],
            vec!["compare".to_string(), s(&bad).into(), s(&s0).into()],
            args("0/2", &bad, true),
        ] {
            let out = run(v.clone());
            let err = text(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{tag} {v:?}: {err}");
            assert!(
                err.contains(s(&bad)) && err.contains(dataset),
                "{tag} {v:?}: {err}"
            );
        }
        assert!(!m.exists(), "{tag}");
    }
}

/// The file on which libhdf5 hangs (a `solve --slots 10 --scheme
/// JTDORA --output` file of the old layout with 512 bytes zeroed at offset
/// 3472): `simulate --schedule` exits 2 within the read bound instead of
/// hanging (old main: no answer in 20 s).
#[test]
fn a_file_that_hangs_libhdf5_is_refused_within_the_bound() {
    let hang = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/suite/data/hang_solve_10.h5");
    let t = std::time::Instant::now();
    let out = crate::faults_corrupt::run_bounded(
        &[
            "simulate",
            "--schedule",
            s(&hang),
            "--trials",
            "200",
            "--quiet",
        ],
        &[("UAVSEC_READ_TIMEOUT_S", "2")],
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("hang_solve_10.h5") && err.contains("did not finish"),
        "{err}"
    );
    assert!(t.elapsed().as_secs_f64() < 15.0, "{:?}", t.elapsed());
}

/// `sweep --force` onto a file another run holds (its lock, which a sweep
/// holds while writing) exits 2 before computing and leaves the file as it
/// was (old main: deleted it and wrote its own).
#[test]
fn sweep_force_onto_a_locked_file_exits_2_before_computing() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("sw.h5");
    std::fs::write(&p, b"another run's file").unwrap();
    let held = std::fs::File::open(&p).unwrap();
    held.try_lock().unwrap();
    let t = std::time::Instant::now();
    let out = uavsec(&[
        "sweep",
        "--slots",
        "100",
        "--lambda",
        "0.1:0.9:0.1",
        "--quiet",
        "--force",
        "--output",
        s(&p),
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("another uavsec run") && err.contains(s(&p)),
        "{err}"
    );
    assert!(
        t.elapsed().as_secs_f64() < 5.0,
        "computed first: {:?}",
        t.elapsed()
    );
    assert_eq!(std::fs::read(&p).unwrap(), b"another run's file");
    drop(held);
    assert_ok(&uavsec(&[
        "sweep",
        "--slots",
        "5",
        "--lambda",
        "0.5",
        "--quiet",
        "--force",
        "--output",
        s(&p),
    ]));
}

/// Two real `sweep --force` runs to one file: the second, started while the
/// first writes, exits 2 and the first's results are kept.
#[test]
fn two_sweep_force_runs_to_one_file_one_wins() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("sw.h5");
    std::fs::write(&p, b"old").unwrap();
    let args = [
        "sweep",
        "--slots",
        "60",
        "--scheme",
        "JTDORA",
        "--lambda",
        "0.05:0.95:0.05",
        "--quiet",
        "--threads",
        "1",
        "--force",
        "--output",
        s(&p),
    ];
    let mut first = Command::new(env!("CARGO_BIN_EXE_uavsec"))
        .args(args)
        .spawn()
        .unwrap();
    // Wait until the first run has replaced the file (an HDF5 file now).
    let t = std::time::Instant::now();
    while std::fs::read(&p)
        .map(|b| b.starts_with(b"old"))
        .unwrap_or(true)
    {
        assert!(t.elapsed().as_secs() < 60, "the first run did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let overlapped = first.try_wait().unwrap().is_none();
    let second = uavsec(&args);
    let status = first.wait().unwrap();
    assert_eq!(status.code(), Some(0));
    if !overlapped {
        return eprintln!("skipped: the first run ended before the second started");
    }
    assert_eq!(second.status.code(), Some(2), "{}", text(&second.stderr));
    let c = uavsec(&[
        "sweep",
        "--slots",
        "60",
        "--scheme",
        "JTDORA",
        "--lambda",
        "0.05:0.95:0.05",
        "--quiet",
        "--resume",
        "--output",
        s(&p),
    ]);
    assert_ok(&c);
    assert!(
        text(&c.stdout).contains("0 computed now"),
        "{}",
        text(&c.stdout)
    );
}

/// `--resume` needs no temporary directory (old main: exit 1 with TMPDIR
/// pointing nowhere).
#[test]
fn resume_works_without_a_temporary_directory() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("sw.h5");
    assert_ok(&uavsec(&[
        "sweep",
        "--slots",
        "5",
        "--lambda",
        "0.2,0.5",
        "--quiet",
        "--output",
        s(&p),
    ]));
    let out = Command::new(env!("CARGO_BIN_EXE_uavsec"))
        .args([
            "sweep",
            "--slots",
            "5",
            "--lambda",
            "0.2,0.5",
            "--quiet",
            "--resume",
            "--output",
            s(&p),
        ])
        .env("TMPDIR", "/nonexistent")
        .output()
        .unwrap();
    assert_ok(&out);
}

/// `scripts/slurm/submit` refuses a bad `--time`, `--mem` or too many
/// `--shards` (exit 2), and a failed sbatch leaves no DIR/logs behind (old
/// main: `--time '----'`, `99999999999999`, `--mem lots`, `--shards 100000`
/// accepted; DIR/logs created).
#[test]
fn slurm_submit_validates_its_options_and_leaves_nothing_when_sbatch_fails() {
    let submit = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm/submit");
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str], path: &str| {
        Command::new("bash")
            .arg(&submit)
            .args(args)
            .env("UAVSEC", env!("CARGO_BIN_EXE_uavsec"))
            .env("PATH", path)
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    let path = std::env::var("PATH").unwrap();
    let base = ["--dry-run", "--no-check", "--shards", "4", "--out", "d"];
    for (flag, v) in [
        ("--time", "----"),
        ("--time", "99999999999999"),
        ("--time", "0"),
        ("--time", "10:60"),
        ("--merge-time", "2-25"),
        ("--mem", "lots"),
        ("--mem", "0"),
        ("--shards", "100000"),
    ] {
        let mut a: Vec<&str> = base.to_vec();
        a.extend([flag, v]);
        let out = run(&a, &path);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {v}: {err}");
        assert!(err.contains(flag), "{flag} {v}: {err}");
    }
    for (flag, v) in [
        ("--time", "00:05:00"),
        ("--time", "1-00"),
        ("--mem", "4G"),
        ("--shards", "1001"),
    ] {
        let mut a: Vec<&str> = base.to_vec();
        a.extend([flag, v]);
        assert_ok(&run(&a, &path));
    }
    let fake = dir.path().join("bin");
    std::fs::create_dir(&fake).unwrap();
    std::fs::write(fake.join("sbatch"), "#!/bin/sh\necho refused >&2\nexit 1\n").unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(fake.join("sbatch"))
        .status()
        .unwrap();
    let out = run(
        &[
            "--no-check",
            "--shards",
            "2",
            "--out",
            "d",
            "--",
            "--slots",
            "5",
        ],
        &format!("{}:{path}", fake.display()),
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        !dir.path().join("d").exists(),
        "DIR left behind after sbatch failed"
    );
}
