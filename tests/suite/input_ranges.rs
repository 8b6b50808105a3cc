//! The pinned input ranges at both ends, the derived peak-SNR checks, and the
//! old reproducers of overflow (now exit 2 before any computation).

use crate::cli_common;
use cli_common::*;

/// `asr` on the scenario `text` exits 0 and prints only finite numbers.
fn accepted(text: &str) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.toml");
    std::fs::write(&p, text).unwrap();
    let out = uavsec(&["asr", p.to_str().unwrap(), "--json", "--per-slot"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{text}\n{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["asr"].as_f64().unwrap().is_finite(), "{v}");
    for r in v["per_slot"].as_array().unwrap() {
        assert!(r.as_f64().is_some(), "non-finite rate printed as {r}");
    }
}

/// A section of paper.toml with one line replaced (the key must be in it).
fn with_line(key: &str, line: &str) -> String {
    let text = paper_with(|s| s);
    let old = text
        .lines()
        .find(|l| l.starts_with(&format!("{key} =")))
        .unwrap_or_else(|| panic!("{key} not in paper.toml"))
        .to_string();
    text.replacen(&old, line, 1)
}

/// (key, accepted values, refused values, needles of the refusal)
type RangeCase = (
    &'static str,
    &'static [&'static str],
    &'static [&'static str],
    &'static [&'static str],
);

#[test]
fn pinned_ranges_are_accepted_at_their_ends_and_refused_beyond() {
    // (key, accepted values, refused values, needles of the refusal)
    let cases: &[RangeCase] = &[
        (
            "height_m",
            &["1.0", "10000.0"],
            &["0.999", "10001.0", "1e-80", "1e-308"],
            &["geometry.height_m", "[1, 10000] m"],
        ),
        (
            "bob_xy_m",
            &["[-1e5, 1e5]"],
            &["[100000.5, 0.0]", "[0.0, -1e6]"],
            &["geometry.bob_xy_m", "|x|, |y| <= 100000 m"],
        ),
        (
            "eve_xy_m",
            &["[1.0, 0.0]", "[1e5, -1e5]"],
            &["[0.999, 0.0]", "[1e-103, 0.0]"],
            &["geometry.eve_xy_m", ">= 1 m"],
        ),
        (
            "start_xy_m",
            &["[-100.0, 200.0]"],
            &["[50.0, 1.5e5]"],
            &["geometry.start_xy_m", "100000"],
        ),
        (
            "speed_mps",
            &["200.0"],
            &["0.09", "201.0"],
            &["mobility.speed_mps", "[0.1, 200] m/s"],
        ),
        (
            "duration_s",
            &["1e6"],
            &["1.1e6"],
            &["mobility.duration_s", "[T_min, 1000000] s"],
        ),
        (
            "p_ave_dbm",
            &["-100.0", "60.0"],
            &["-100.1", "60.1"],
            &["power.p_ave_dbm", "[-100, 60] dBm"],
        ),
        (
            "peak_to_average",
            &["1.0001", "1000.0"],
            &["1.0", "1000.5"],
            &["power.peak_to_average", "(1, 1000]"],
        ),
        (
            "gamma0_db",
            &["0.0", "150.0"],
            &["-0.1", "150.1"],
            &["channel.gamma0_db", "[0, 150] dB"],
        ),
        (
            "eta",
            &["2.0001", "10.0"],
            &["2.0", "10.01"],
            &["channel.eta", "(2, 10]"],
        ),
        (
            "carrier_hz",
            &["1e6", "1e12"],
            &["9.9e5", "1.1e12"],
            &["channel.carrier_hz", "[1000000, 1000000000000] Hz"],
        ),
        (
            "coherence_symbols",
            &["1", "10000000"],
            &["0", "10000001"],
            &["simulation.coherence_symbols", "1..=10000000"],
        ),
    ];
    for (key, ok, bad, needles) in cases {
        for v in *ok {
            accepted(&with_line(key, &format!("{key} = {v}")));
        }
        for v in *bad {
            bad_file(&with_line(key, &format!("{key} = {v}")), needles);
        }
    }
}

#[test]
fn the_old_overflow_reproducers_are_refused_before_solving() {
    // height_m = 1e-80 printed "asr": null and wrote inf; 1e-308 left NaN;
    // 1e-150 and Eve 1e-103 m from Bob panicked in the simulator; 1e-50 hung.
    let dir = tempfile::tempdir().unwrap();
    let out_h5 = dir.path().join("o.h5");
    let o = out_h5.to_str().unwrap();
    for (key, line, field) in [
        ("height_m", "height_m = 1e-80", "geometry.height_m"),
        ("height_m", "height_m = 1e-308", "geometry.height_m"),
        ("height_m", "height_m = 1e-150", "geometry.height_m"),
        ("height_m", "height_m = 1e-50", "geometry.height_m"),
        ("eve_xy_m", "eve_xy_m = [1e-103, 0.0]", "geometry.eve_xy_m"),
    ] {
        let p = dir.path().join("s.toml");
        std::fs::write(&p, with_line(key, line)).unwrap();
        let s = p.to_str().unwrap();
        for args in [
            vec!["asr", s, "--json"],
            vec!["solve", s, "--json", "--output", o],
            vec!["simulate", s, "--trials", "150", "--output", o],
            vec!["validate", s, "--trials", "150"],
        ] {
            assert_bad(uavsec(&args), &[field]);
        }
        assert!(!out_h5.exists());
    }
}

#[test]
fn derived_peak_snrs_are_checked_before_solving() {
    // Air-to-ground: 60 dBm x 1000 x 150 dB at H = 1 m is 210 dB.
    let text = with_line("height_m", "height_m = 1.0");
    let text = text.replacen("p_ave_dbm = 0.0", "p_ave_dbm = 60.0", 1);
    let text = text.replacen("gamma0_db = 80.0", "gamma0_db = 150.0", 1);
    bad_file(
        &text,
        &[
            "geometry.height_m",
            "power.p_ave_dbm",
            "channel.gamma0_db",
            "150 dB",
        ],
    );
    // G2G: 30 dBm x 4 x 150 dB at 1 m from Bob is 156 dB (the A2G link, 116 dB, is fine).
    let text = with_line("eve_xy_m", "eve_xy_m = [1.0, 0.0]");
    let text = text.replacen("p_ave_dbm = 0.0", "p_ave_dbm = 30.0", 1);
    let text = text.replacen("gamma0_db = 80.0", "gamma0_db = 150.0", 1);
    bad_file(
        &text,
        &["channel.eta", "geometry.bob_xy_m/eve_xy_m", "Bob-Eve"],
    );
    // Just inside both bounds: 150 dB exactly at the air link.
    let text = with_line("height_m", "height_m = 1.0");
    let text = text.replacen("peak_to_average = 4.0", "peak_to_average = 1000.0", 1);
    let text = text.replacen("gamma0_db = 80.0", "gamma0_db = 120.0", 1);
    accepted(&text);
}

#[test]
fn a_derived_limit_names_the_flags_that_set_its_fields() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.toml");
    let text = with_line("height_m", "height_m = 1.0");
    std::fs::write(
        &p,
        text.replacen("gamma0_db = 80.0", "gamma0_db = 150.0", 1),
    )
    .unwrap();
    assert_bad(
        uavsec(&["solve", p.to_str().unwrap(), "--p-ave-dbm", "40"]),
        &[
            "--p-ave-dbm (power.p_ave_dbm)",
            "channel.gamma0_db",
            "150 dB",
        ],
    );
}

#[test]
fn an_array_in_place_of_a_section_is_refused() {
    // `mobility = [8.0]` used to set the speed to 8 positionally.
    bad_file("mobility = [8.0]\n", &["mobility", "section"]);
    bad_file("geometry = 5\n", &["geometry", "section"]);
    bad_file("power = [0.0, 4.0, 0.5, 0.5]\n", &["power", "section"]);
}

#[test]
fn duplicate_schemes_and_bad_output_paths_fail_before_computing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = d.join("o.h5");
    let o = o.to_str().unwrap();
    let sub = d.join("sub");
    std::fs::create_dir(&sub).unwrap();
    let long = d.join(format!("{}.h5", "a".repeat(230)));
    let slash = format!("{}/", sub.display());
    let file_slash = format!("{}/x.h5/", d.display());
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["solve", "--scheme", "JTDORA,JTDORA", "--output", o],
            vec!["--scheme", "twice"],
        ),
        (
            vec![
                "simulate",
                "--scheme",
                "ANERA,ANERA",
                "--trials",
                "150",
                "--output",
                o,
            ],
            vec!["--scheme", "twice"],
        ),
        (
            vec!["solve", "--output", sub.to_str().unwrap()],
            vec!["--output", "is a directory"],
        ),
        (
            vec!["solve", "--output", &slash],
            vec!["--output", "ends with '/'"],
        ),
        (
            vec!["solve", "--output", &file_slash],
            vec!["--output", "ends with '/'"],
        ),
        (
            vec!["solve", "--output", long.to_str().unwrap()],
            vec!["--output", "233 bytes", "at most 218"],
        ),
    ];
    for (args, needles) in &cases {
        assert_bad(uavsec(args), needles);
    }
    assert_eq!(dir_names(d), vec!["sub".to_string()]);
}
