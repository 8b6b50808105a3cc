//! HDF5 output: every dataset and attribute read back, refusal to overwrite,
//! no file left behind after a failure, schedules read back exactly.

use crate::cli_common;
use cli_common::{assert_ok, dir_names, uavsec};
use hdf5::types::VarLenUnicode;
use uavsec::Error;
use uavsec::io::parse_scenario;
use uavsec::io::read_schedules;
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, solve_scheme};
use uavsec::test_support::io::hdf5_file::{put_f64_dataset, write_atomic};

fn str_attr(loc: &hdf5::Location, name: &str) -> String {
    let v: VarLenUnicode = loc.attr(name).unwrap().read_scalar().unwrap();
    v.as_str().to_string()
}

#[test]
fn solve_output_reads_back() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let p = path.to_str().unwrap();
    let out = uavsec(&["solve", "--duration-s", "110", "--seed", "5", "--output", p]);
    assert_ok(&out);

    let f = hdf5::File::open(&path).unwrap();
    assert_eq!(str_attr(&f, "kind"), "solve");
    assert_eq!(str_attr(&f, "uavsec_version"), env!("CARGO_PKG_VERSION"));
    assert!(str_attr(&f, "command_line").contains("--duration-s 110"));
    assert_eq!(f.attr("seed").unwrap().read_scalar::<u64>().unwrap(), 5);
    assert_eq!(f.attr("trials").unwrap().read_scalar::<u64>().unwrap(), 0);
    assert!(f.attr("threads").unwrap().read_scalar::<u64>().unwrap() >= 1);
    assert!(str_attr(&f, "created_utc").ends_with('Z'));
    let _ = str_attr(&f, "git_commit");
    // The scenario, as TOML text and as attributes.
    let mut want = Scenario::paper();
    want.mobility.duration_s = 110.0;
    want.simulation.seed = 5;
    assert_eq!(
        parse_scenario(&str_attr(&f, "scenario_toml"), "file").unwrap(),
        want
    );
    let sg = f.group("scenario").unwrap();
    assert_eq!(
        sg.attr("mobility.duration_s")
            .unwrap()
            .read_scalar::<f64>()
            .unwrap(),
        110.0
    );
    assert_eq!(
        sg.attr("geometry.eve_xy_m")
            .unwrap()
            .read_raw::<f64>()
            .unwrap(),
        vec![100.0, 0.0]
    );

    let sys = want.system().unwrap();
    for scheme in Scheme::ALL {
        let sol = solve_scheme(&sys, scheme, (&want.solver).try_into().unwrap());
        let g = f.group(&format!("schemes/{}", scheme.name())).unwrap();
        assert_eq!(str_attr(&g, "scheme"), scheme.name());
        assert_eq!(
            g.attr("asr").unwrap().read_scalar::<f64>().unwrap(),
            sol.asr
        );
        assert_eq!(str_attr(&g, "stop_reason"), sol.stop.label());
        let count = |n: &str| g.attr(n).unwrap().read_scalar::<u64>().unwrap();
        assert_eq!(
            count("trajectory_fallbacks"),
            sol.stats.trajectory_fallbacks as u64
        );
        assert_eq!(count("power_failures"), sol.stats.power_failures as u64);
        assert_eq!(count("restarts"), sol.restarts as u64);
        let ds = |n: &str| g.dataset(n).unwrap().read_raw::<f64>().unwrap();
        let units = |n: &str| str_attr(&g.dataset(n).unwrap(), "units");
        assert_eq!(ds("x"), sol.schedule.x());
        assert_eq!(ds("y"), sol.schedule.y());
        assert_eq!(ds("pa"), sol.schedule.pa());
        assert_eq!(ds("pb"), sol.schedule.pb());
        assert_eq!(ds("alpha"), sol.schedule.alpha());
        let ssys = scheme.system(&sys);
        assert_eq!(ds("rsec"), sol.schedule.secrecy_rates(&ssys));
        assert_eq!(ds("t").len(), sys.slots());
        assert!((ds("t")[0] - 0.5 * sys.slot_length()).abs() < 1e-12);
        let gb: Vec<f64> = (0..sys.slots())
            .map(|n| sol.schedule.link(&ssys, n).sinr_bob())
            .collect();
        assert_eq!(ds("gamma_b"), gb);
        assert_eq!(ds("gamma_e").len(), sys.slots());
        for (n, u) in [
            ("t", "s"),
            ("x", "m"),
            ("pa", "W"),
            ("alpha", "1"),
            ("rsec", "bit/s/Hz"),
        ] {
            assert_eq!(units(n), u);
        }
        let conv = g.group("convergence").unwrap();
        assert_eq!(
            conv.dataset("asr").unwrap().read_raw::<f64>().unwrap(),
            sol.history
        );
        assert_eq!(str_attr(&conv, "stop_reason"), sol.stop.label());
    }
    // Round trip of the schedules.
    let back = read_schedules(&path).unwrap();
    assert_eq!(back.len(), 5);
    for (scheme, s) in back {
        assert_eq!(
            s,
            solve_scheme(&sys, scheme, (&want.solver).try_into().unwrap()).schedule
        );
    }
}

#[test]
fn existing_file_is_refused_unless_forced() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let p = path.to_str().unwrap();
    assert_eq!(
        uavsec(&["solve", "--scheme", "ANERA", "--output", p])
            .status
            .code(),
        Some(0)
    );
    let before = std::fs::read(&path).unwrap();
    let out = uavsec(&[
        "solve",
        "--scheme",
        "ANERA",
        "--duration-s",
        "130",
        "--output",
        p,
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
    assert_eq!(std::fs::read(&path).unwrap(), before);
    let out = uavsec(&[
        "solve",
        "--scheme",
        "ANERA",
        "--duration-s",
        "130",
        "--output",
        p,
        "--force",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let f = hdf5::File::open(&path).unwrap();
    assert!(str_attr(&f, "command_line").contains("130"));
    assert_eq!(dir_names(dir.path()), vec!["run.h5".to_string()]);
}

#[test]
fn no_file_left_after_a_failure() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.h5");
    // Injected failure half-way through writing.
    let r = write_atomic(&path, false, |f| {
        let g = f.create_group("schemes").unwrap();
        put_f64_dataset(&g, "x", &[1.0, 2.0], "m")?;
        Err(Error::internal("injected"))
    });
    assert!(r.is_err());
    assert!(
        dir_names(dir.path()).is_empty(),
        "{:?}",
        dir_names(dir.path())
    );
    // Bad input with --output: exit 2 and nothing written.
    let p = path.to_str().unwrap();
    assert_eq!(
        uavsec(&["solve", "--duration-s", "10", "--output", p])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        uavsec(&["sweep", "--duration-s", "90:100:5", "--output", p])
            .status
            .code(),
        Some(2)
    );
    assert!(dir_names(dir.path()).is_empty());
    // A directory that does not exist.
    let out = uavsec(&["solve", "--output", "/nonexistent-dir/x.h5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--output"));
    // A file that is not a uavsec output cannot be read back as schedules.
    std::fs::write(&path, b"not hdf5").unwrap();
    assert!(matches!(read_schedules(&path), Err(Error::Input { .. })));
}
