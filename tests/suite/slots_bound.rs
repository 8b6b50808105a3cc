//! Issue 17 item 9: `mobility.slots` is bounded by what runs in reasonable time
//! (1..=20000; N = 50000 took 270 s and 2.1 GB), and `simulate` / `validate`
//! print an a-priori time estimate to stderr before a long run starts.

use crate::cli_common;
use cli_common::uavsec;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

#[test]
fn slots_beyond_the_bound_are_refused_before_any_work() {
    for cmd in ["solve", "simulate", "asr"] {
        for n in ["20001", "50000", "100000"] {
            let out =
                uavsec(&[cmd, "--slots", n, "--quiet"][..if cmd == "simulate" { 4 } else { 3 }]);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} --slots {n}: {err}");
            assert!(
                err.contains("mobility.slots") && err.contains("1..=20000"),
                "{err}"
            );
        }
    }
}

#[test]
fn a_long_simulate_prints_its_estimate_before_solving() {
    for cmd in ["simulate", "validate"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_uavsec"))
            .args([cmd, "--slots", "20000", "--trials", "1e3", "--quiet"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stderr.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        // The note comes first; the run itself (about a minute) is not waited for.
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(
            line.starts_with("uavsec: note: this run is estimated at about"),
            "{cmd}: {line}"
        );
        assert!(line.contains("solving"), "{line}");
    }
    // Table 1 prints no such note.
    let out = uavsec(&["simulate", "--trials", "1e3", "--quiet"]);
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("estimated at"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
