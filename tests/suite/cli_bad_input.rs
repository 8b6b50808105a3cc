//! Every bad input gives exit status 2, nothing on stdout, and an error on
//! stderr naming the field (and, where there is one, the allowed range).

use crate::cli_common;
use cli_common::*;
use std::path::Path;

fn replace(from: &'static str, to: &'static str) -> impl Fn(String) -> String {
    move |s: String| {
        assert!(s.contains(from), "{from} not in paper.toml");
        s.replacen(from, to, 1)
    }
}

#[test]
fn the_paper_file_is_accepted() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml");
    let out = uavsec(&["asr", p.to_str().unwrap(), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn missing_and_unreadable_files() {
    assert_bad(
        uavsec(&["asr", "/nonexistent/x.toml"]),
        &["SCENARIO", "/nonexistent/x.toml"],
    );
    let dir = tempfile::tempdir().unwrap();
    assert_bad(
        uavsec(&["asr", dir.path().to_str().unwrap()]),
        &["SCENARIO", "cannot read"],
    );
}

#[test]
fn toml_syntax_unknown_key_wrong_type_non_finite() {
    bad_file(
        &paper_with(replace("[mobility]", "[mobility")),
        &["TOML syntax error"],
    );
    bad_file(
        &paper_with(replace("lambda = 0.5", "lambda = 0.5\nlambdaa = 1")),
        &["power", "lambdaa"],
    );
    bad_file(&paper_with(replace("[solver]", "[solverr]")), &["solverr"]);
    bad_file(
        &paper_with(replace("height_m = 100.0", "height_m = \"high\"")),
        &["geometry.height_m"],
    );
    bad_file(
        &paper_with(replace("slots = 100", "slots = 1.5")),
        &["mobility.slots"],
    );
    bad_file(
        &paper_with(replace("height_m = 100.0", "height_m = inf")),
        &["geometry.height_m", "finite"],
    );
    bad_file(
        &paper_with(replace("eta = 3.0", "eta = nan")),
        &["channel.eta", "finite"],
    );
}

#[test]
fn out_of_range_fields() {
    let cases: &[(&'static str, &'static str, &[&str])] = &[
        (
            "height_m = 100.0",
            "height_m = 0.0",
            &["geometry.height_m", "[1, 10000] m"],
        ),
        (
            "height_m = 100.0",
            "height_m = -5.0",
            &["geometry.height_m", "[1, 10000] m"],
        ),
        (
            "speed_mps = 4.0",
            "speed_mps = 0.0",
            &["mobility.speed_mps", "[0.1, 200] m/s"],
        ),
        ("slots = 100", "slots = 0", &["mobility.slots", "1..=20000"]),
        (
            "slots = 100",
            "slots = 100001",
            &["mobility.slots", "1..=20000"],
        ),
        (
            "duration_s = 120.0",
            "duration_s = 90.0",
            &["mobility.duration_s", "99.0099"],
        ),
        (
            "peak_to_average = 4.0",
            "peak_to_average = 0.5",
            &["power.peak_to_average", "(1, 1000]"],
        ),
        (
            "peak_to_average = 4.0",
            "peak_to_average = 1.0",
            &["power.peak_to_average", "(1, 1000]"],
        ),
        ("lambda = 0.5", "lambda = 1.5", &["power.lambda", "[0, 1]"]),
        ("lambda = 0.5", "lambda = -0.1", &["power.lambda", "[0, 1]"]),
        (
            "alpha_bar = 0.5",
            "alpha_bar = 1.01",
            &["power.alpha_bar", "[0, 1]"],
        ),
        ("eta = 3.0", "eta = 2.0", &["channel.eta", "(2, 10]"]),
        (
            "eve_xy_m = [100.0, 0.0]",
            "eve_xy_m = [0.0, 0.0]",
            &["geometry.eve_xy_m", "Bob", ">= 1 m"],
        ),
        ("epsilon = 1e-4", "epsilon = 0.0", &["solver.epsilon"]),
        (
            "max_iterations = 100",
            "max_iterations = 0",
            &["solver.max_iterations"],
        ),
    ];
    for (from, to, needles) in cases {
        bad_file(&paper_with(replace(from, to)), needles);
    }
}

#[test]
fn start_equal_to_end_needs_a_positive_time() {
    let text = paper_with(replace(
        "end_xy_m = [50.0, -200.0]",
        "end_xy_m = [50.0, 200.0]",
    ));
    let text = text.replacen("duration_s = 120.0", "duration_s = 0.0", 1);
    bad_file(&text, &["mobility.duration_s", "> 0", "[T_min, 1000000] s"]);
    // Start = end with a positive time is a valid loop mission.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("loop.toml");
    std::fs::write(
        &p,
        paper_with(replace(
            "end_xy_m = [50.0, -200.0]",
            "end_xy_m = [50.0, 200.0]",
        )),
    )
    .unwrap();
    assert_eq!(uavsec(&["asr", p.to_str().unwrap()]).status.code(), Some(0));
}

#[test]
fn bad_overrides_name_the_flag() {
    assert_bad(
        uavsec(&["asr", "--duration-s", "10"]),
        &["--duration-s", "99.0099"],
    );
    assert_bad(uavsec(&["asr", "--slots", "0"]), &["--slots", "1..=20000"]);
    assert_bad(uavsec(&["asr", "--lambda", "2"]), &["--lambda", "[0, 1]"]);
    assert_bad(uavsec(&["asr", "--eta", "1.5"]), &["--eta", "(2, 10]"]);
    assert_bad(
        uavsec(&["asr", "--p-ave-dbm", "inf"]),
        &["--p-ave-dbm", "finite"],
    );
    assert_bad(uavsec(&["asr", "--slots", "-3"]), &["--slots"]);
    assert_bad(uavsec(&["asr", "--duration-s", "abc"]), &["--duration-s"]);
    assert_bad(uavsec(&["asr", "--no-such-flag"]), &["--no-such-flag"]);
    assert_bad(uavsec(&["no-such-command"]), &["no-such-command"]);
}
