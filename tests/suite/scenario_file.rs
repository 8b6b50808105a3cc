//! The built-in scenario equals `scenarios/paper.toml`, and it is Table 1.

use uavsec::io::{PAPER_TOML, load_scenario, parse_scenario};
use uavsec::scenario::Scenario;

#[test]
fn built_in_equals_paper_file() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml");
    let from_file = load_scenario(Some(&path)).unwrap();
    assert_eq!(from_file, Scenario::paper());
    assert_eq!(load_scenario(None).unwrap(), Scenario::paper());
    assert_eq!(parse_scenario(PAPER_TOML, "x").unwrap(), from_file);
    // And the serialised form parses back to the same value.
    assert_eq!(
        parse_scenario(&Scenario::paper().to_toml(), "x").unwrap(),
        Scenario::paper()
    );
}

#[test]
fn table_one_in_si_units() {
    let sys = Scenario::paper().system().unwrap();
    assert_eq!(sys.height(), 100.0);
    assert_eq!((sys.bob(), sys.eve()), ([0.0, 0.0], [100.0, 0.0]));
    assert_eq!((sys.start(), sys.end()), ([50.0, 200.0], [50.0, -200.0]));
    assert!((sys.gamma0() - 1e8).abs() < 1e-6);
    assert!((sys.p_ave() - 1e-3).abs() < 1e-18);
    assert!((sys.budget().pa_bar() - 0.5e-3).abs() < 1e-18);
    assert!((sys.budget().pb_bar() - 0.5e-3).abs() < 1e-18);
    assert!((sys.budget().pa_hat() - 4e-3).abs() < 1e-18);
    assert!((sys.budget().pb_hat() - 4e-3).abs() < 1e-18);
    assert_eq!(
        (sys.speed(), sys.slots(), sys.duration()),
        (4.0, 100, 120.0)
    );
    assert!((sys.max_step() - 4.8).abs() < 1e-12);
}

#[test]
fn partial_files_take_table_one_defaults() {
    let s = parse_scenario("[mobility]\nduration_s = 140.0\n", "x").unwrap();
    assert_eq!(s.mobility.duration_s, 140.0);
    assert_eq!(s.power, Scenario::paper().power);
}

#[test]
fn seeds_round_trip_exactly_through_to_toml() {
    for seed in [
        0,
        20_210_601,
        i64::MAX as u64,
        (1u64 << 63) + 12345,
        u64::MAX,
    ] {
        let mut s = Scenario::paper();
        s.simulation.seed = seed;
        let text = s.to_toml();
        assert!(!text.is_empty());
        assert_eq!(parse_scenario(&text, "x").unwrap(), s, "{text}");
    }
    let s = parse_scenario("[simulation]\nseed = \"18446744073709551615\"\n", "x").unwrap();
    assert_eq!(s.simulation.seed, u64::MAX);
    for bad in [
        "seed = -1",
        "seed = \"-1\"",
        "seed = \"18446744073709551616\"",
        "seed = 1.5",
    ] {
        let e = parse_scenario(&format!("[simulation]\n{bad}\n"), "x").unwrap_err();
        assert!(e.to_string().contains("simulation.seed"), "{bad}: {e}");
    }
}

#[test]
fn a_section_must_be_a_table() {
    // `mobility = [8.0]` used to set the speed to 8.
    for text in ["mobility = [8.0]", "geometry = 1.0", "solver = \"fast\""] {
        let e = parse_scenario(text, "x").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let section = text.split(' ').next().unwrap();
        assert!(e.to_string().contains(&format!("`{section}`")), "{e}");
    }
}
