//! `--output` is exclusive: of concurrent runs to one path exactly one wins and
//! the others exit 2 with their results on stdout; non-regular targets and
//! symbolic links are refused; seeds are stored exactly; a non-finite number
//! never reaches a file.

use crate::cli_common;
use cli_common::{assert_ok, dir_names, uavsec};
use std::process::{Command, Stdio};
use uavsec::Error;
use uavsec::io::parse_scenario;
use uavsec::test_support::io::hdf5_file::{put_f64_attr, put_f64_dataset, write_atomic};

#[test]
fn of_two_concurrent_runs_exactly_one_writes_and_the_other_exits_2_with_its_results() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let pairs = 20;
    let mut children = Vec::new();
    for k in 0..pairs {
        let path = dir.path().join(format!("run{k}.h5"));
        for _ in 0..2 {
            let child = Command::new(env!("CARGO_BIN_EXE_uavsec"))
                .args(["solve", "--scheme", "JTDORA", "--json", "--output"])
                .arg(&path)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            children.push((k, child));
        }
    }
    let mut wins = vec![0; pairs];
    for (k, child) in children {
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        match out.status.code() {
            Some(0) => wins[k] += 1,
            Some(2) => {
                assert!(err.contains(&format!("run{k}.h5")), "{err}");
                // A loser of the final step has computed and printed its result.
                if err.contains("another process") {
                    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
                    assert!(v["schemes"][0]["asr"].as_f64().unwrap() > 0.3, "{v}");
                } else {
                    assert!(err.contains("exists"), "{err}");
                }
            }
            c => panic!("exit {c:?}: {err}"),
        }
    }
    assert_eq!(wins, vec![1; pairs], "winners per pair");
    let expected: Vec<String> = {
        let mut v: Vec<String> = (0..pairs).map(|k| format!("run{k}.h5")).collect();
        v.sort();
        v
    };
    assert_eq!(
        dir_names(dir.path()),
        expected,
        "exactly one file per pair, no temp left"
    );
    for name in &expected {
        assert!(hdf5::File::open(dir.path().join(name)).is_ok());
    }
}

#[test]
fn fifos_and_symbolic_links_are_refused_even_with_force() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let link = dir.path().join("dangling.h5");
    std::os::unix::fs::symlink(dir.path().join("nowhere.h5"), &link).unwrap();
    for (target, why) in [(&fifo, "not a regular file"), (&link, "symbolic link")] {
        let t = target.to_str().unwrap();
        for force in [false, true] {
            let mut args = vec!["solve", "--scheme", "ANERA", "--output", t];
            if force {
                args.push("--force");
            }
            let out = uavsec(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{err}");
            assert!(err.contains("--output") && err.contains(why), "{err}");
            assert!(out.stdout.is_empty());
        }
    }
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo_like()
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(!dir.path().join("nowhere.h5").exists());
    assert_eq!(dir_names(dir.path()), vec!["dangling.h5", "fifo"]);
    // --force replaces a regular file with a regular file.
    let reg = dir.path().join("old.h5");
    std::fs::write(&reg, b"old").unwrap();
    let r = reg.to_str().unwrap();
    let out = uavsec(&["solve", "--scheme", "ANERA", "--output", r, "--force"]);
    assert_ok(&out);
    assert!(hdf5::File::open(&reg).is_ok());
}

trait FifoLike {
    fn is_fifo_like(&self) -> bool;
}
impl FifoLike for std::fs::FileType {
    fn is_fifo_like(&self) -> bool {
        use std::os::unix::fs::FileTypeExt;
        self.is_fifo()
    }
}

#[test]
fn seeds_are_stored_exactly_above_two_to_the_63() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    for seed in [u64::MAX, (1u64 << 63) + 1, (1u64 << 63) - 1, 20_210_601] {
        let path = dir.path().join(format!("s{seed}.h5"));
        let s = seed.to_string();
        let out = uavsec(&[
            "solve",
            "--scheme",
            "ANERA",
            "--seed",
            &s,
            "--output",
            path.to_str().unwrap(),
        ]);
        assert_ok(&out);
        let f = hdf5::File::open(&path).unwrap();
        assert_eq!(f.attr("seed").unwrap().read_scalar::<u64>().unwrap(), seed);
        let g = f.group("scenario").unwrap();
        let a = g.attr("simulation.seed").unwrap();
        assert_eq!(a.read_scalar::<u64>().unwrap(), seed);
        assert_eq!(
            g.attr("mobility.slots")
                .unwrap()
                .read_scalar::<u64>()
                .unwrap(),
            100
        );
        let toml: hdf5::types::VarLenUnicode = g.attr("toml").unwrap().read_scalar().unwrap();
        let back = parse_scenario(toml.as_str(), "x").unwrap();
        assert_eq!(back.simulation.seed, seed);
        let expect_string = seed > i64::MAX as u64;
        assert_eq!(
            toml.as_str().contains(&format!("seed = \"{seed}\"")),
            expect_string,
            "{}",
            toml.as_str()
        );
    }
}

#[test]
fn a_non_finite_number_is_an_internal_error_naming_it_and_no_file_is_left() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.h5");
    let r = write_atomic(&path, false, |f| {
        let g = f.create_group("schemes").unwrap();
        put_f64_dataset(&g, "rsec", &[0.1, f64::NAN], "bit/s/Hz")
    });
    match r {
        Err(Error::Internal(m)) => {
            assert!(m.contains("/schemes/rsec[1]") && m.contains("NaN"), "{m}")
        }
        other => panic!("{other:?}"),
    }
    let r = write_atomic(&path, false, |f| put_f64_attr(f, "asr", f64::INFINITY));
    assert!(matches!(r, Err(Error::Internal(m)) if m.contains("asr") && m.contains("inf")));
    assert!(
        dir_names(dir.path()).is_empty(),
        "{:?}",
        dir_names(dir.path())
    );
}
