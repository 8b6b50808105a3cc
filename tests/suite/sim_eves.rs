//! Several Eves in the simulator (`geometry.extra_eves_xy_m`, issue 18):
//! each extra Eve's estimates follow her own closed forms (computed here from
//! her position by `link_with_eve_at`, an independent route), the worst
//! Eve's D follows the design's worst-Eve ASR, adding an Eve changes no bit
//! of Bob's, Eve 0's or another Eve's results, the thread count changes
//! nothing, and without extra Eves `simulate` prints what today's main printed.
//!
//! False alarms: every z check is |z| < 5 of a batch-means z with 49 degrees of
//! freedom, P(|t_49| > 5) < 8e-6 per check; stated beside each test with its
//! count. `validate` runs have a family-wise false-alarm probability <= 1e-3.

use crate::cli_common::{assert_bad, assert_ok, uavsec};
use crate::common::*;
use uavsec::model::eve::{EveModel, WorstOfSeveral};
use uavsec::model::eve_region::link_with_eve_at;
use uavsec::model::fading::FadingSpec;
use uavsec::model::{Schedule, System};
use uavsec::scenario::{Impairments, Scenario};
use uavsec::sim::JointEve;
use uavsec::sim::{EveMode, SimConfig, SimReport, simulate_schedule};

const EXTRA: [[f64; 2]; 2] = [[-100.0, 0.0], [0.0, 150.0]];

/// Table 1 with the extra Eves at (-100, 0) and (0, 150).
fn three_eves() -> Scenario {
    let mut sc = Scenario::paper();
    sc.geometry.extra_eves_xy_m = EXTRA.to_vec();
    sc
}

fn cfg(trials: u64, extra: &[[f64; 2]], eve: EveMode) -> SimConfig {
    SimConfig {
        eve,
        extra_eves_xy_m: extra.to_vec(),
        ..config(trials)
    }
}

fn sched12(sys: &System) -> Schedule {
    truncate(&varied(sys), 12)
}

/// |z| < 5 with the batch-means estimate and its stderr (None: not checked).
fn check_z(what: &str, emp: Option<f64>, ana: f64, se: Option<f64>) -> usize {
    let (Some(e), Some(s)) = (emp, se) else {
        return 0;
    };
    let z = (e - ana) / s;
    assert!(z.abs() < 5.0, "{what}: {e} vs {ana}, z = {z}");
    1
}

#[test]
fn each_eve_matches_her_own_closed_forms() {
    let sc = three_eves();
    let sys = sc.system().unwrap();
    let sched = sched12(&sys);
    let r = simulate_schedule(&sys, &sched, &cfg(50_000, &EXTRA, EveMode::Both), None).unwrap();
    let e = r.eves.as_ref().expect("several Eves reported");
    assert_eq!(e.positions.len(), 3);
    assert_eq!(e.per_eve.len(), 3);
    let model = WorstOfSeveral::new(&sc.eve_spec(), 0.0);
    let mean_g = |k: usize| {
        let p = e.positions[k];
        let d = ((p[0] - sys.bob()[0]).powi(2) + (p[1] - sys.bob()[1]).powi(2)).sqrt();
        uavsec::model::link::g2g_mean_gain(sys.gamma0(), d, sys.eta())
    };
    let mut checks = 0;
    for k in 1..3 {
        for (n, row) in e.per_eve[k].iter().enumerate() {
            if row.silent_eve {
                assert_eq!(row.gamma_e_empirical, Some(0.0));
                continue;
            }
            // Her link placed at her position, not through the simulator.
            let (w, p) = (sched.position(n), e.positions[k]);
            let link = link_with_eve_at(&sys, w, sched.pa()[n], sched.pb()[n], sched.alpha()[n], p);
            let g = model.gain(&sys, w, k);
            assert!(
                (link.h_ae() - g).abs() <= 1e-12 * g,
                "{} vs {g}",
                link.h_ae()
            );
            let ge = link.sinr_eve();
            assert!((row.gamma_e_analytic - ge).abs() <= 1e-12 * ge.max(1e-300));
            let what = format!("Eve {k} slot {n}");
            checks += check_z(&what, row.gamma_e_empirical, ge, row.gamma_e_stderr);
            checks += check_z(
                &what,
                row.rate_e_empirical,
                ge.ln_1p() / 2f64.ln(),
                row.rate_e_stderr,
            );
            let je = JointEve::new(&link, mean_g(k));
            let (gj, rj) = (je.ergodic_sinr(), je.ergodic_rate());
            assert!((row.gamma_j_analytic.unwrap() - gj).abs() <= 1e-9 * gj.max(1e-300));
            checks += check_z(&what, row.gamma_j_empirical, gj, row.gamma_j_stderr);
            checks += check_z(&what, row.rate_j_empirical, rj, row.rate_j_stderr);
        }
    }
    // At most 2 Eves x 12 slots x 4 quantities = 96 checks (silent slots are
    // exact instead): family-wise false-alarm probability < 96 x 8e-6 < 1e-3.
    assert!(checks >= 80, "{checks}");
}

#[test]
fn the_worst_eve_d_follows_the_designs_worst_eve_asr() {
    let sc = three_eves();
    let sys = sc.system().unwrap();
    let sched = varied(&sys);
    let r = simulate_schedule(&sys, &sched, &cfg(20_000, &EXTRA, EveMode::Both), None).unwrap();
    let e = r.eves.as_ref().unwrap();
    let design = WorstOfSeveral::new(&sc.eve_spec(), 0.0);
    let asr = design.asr(&sched, &sys);
    assert!(
        (e.asr_worst_eve_ideal - asr).abs() <= 1e-12,
        "{} vs {asr}",
        e.asr_worst_eve_ideal
    );
    // The paper's world: the simulated world's closed form is the design's.
    assert!((e.asr_worst_eve_analytic - asr).abs() <= 1e-12);
    // The worst Eve of each slot is the design's (largest gain).
    for (n, w) in e.worst.iter().enumerate() {
        assert_eq!(w.eve, design.worst_index(sched.position(n)), "slot {n}");
    }
    assert!(
        e.worst.iter().any(|w| w.eve != 0),
        "the schedule meets more than one worst Eve"
    );
    // Two checks (paper's and joint Eve), family-wise < 2e-5.
    let z = e.asr_worst_eve_z.unwrap();
    assert!(z.abs() < 5.0, "D: z = {z}");
    let zj = e.asr_worst_joint_eve_z.unwrap();
    assert!(zj.abs() < 5.0, "joint D: z = {zj}");
    // Eve 0 alone promises more than the worst of three.
    assert!(r.asr_ideal >= asr);
}

fn strip(mut r: SimReport) -> SimReport {
    r.seconds = 0.0;
    r.ns_per_symbol = 0.0;
    r.threads = 0;
    r.config.threads = None;
    r
}

#[test]
fn adding_an_eve_changes_no_other_result() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 6);
    for fading in [FadingSpec::Los, FadingSpec::rician(2.0).unwrap()] {
        let run = |extra: &[[f64; 2]]| {
            let c = SimConfig {
                impairments: Impairments {
                    fading,
                    ..Impairments::IDEAL
                },
                coherence_symbols: 100,
                ..cfg(20_000, extra, EveMode::Both)
            };
            strip(simulate_schedule(&sys, &sched, &c, None).unwrap())
        };
        let one = run(&[]);
        let two = run(&EXTRA[..1]);
        let three = run(&EXTRA);
        assert!(one.eves.is_none());
        // Bob's and Eve 0's results: every field bit for bit.
        assert_eq!(one.per_slot, two.per_slot);
        assert_eq!(one.per_slot, three.per_slot);
        // Eve 1's results do not change when Eve 2 joins.
        let (e2, e3) = (two.eves.unwrap(), three.eves.unwrap());
        assert_eq!(e2.per_eve[1], e3.per_eve[1]);
        assert_eq!(e2.per_eve[0], one.per_slot);
        // Eves at different places see different noise: not a copy.
        assert_ne!(
            e3.per_eve[1][0].gamma_e_empirical,
            e3.per_eve[2][0].gamma_e_empirical
        );
    }
}

#[test]
fn several_eves_are_reproducible_whatever_the_thread_count() {
    let sys = three_eves().system().unwrap();
    let sched = truncate(&varied(&sys), 8);
    let run = |threads| {
        let c = SimConfig {
            threads: Some(threads),
            ..cfg(10_000, &EXTRA, EveMode::Both)
        };
        strip(simulate_schedule(&sys, &sched, &c, None).unwrap())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn validate_counts_every_eves_tests() {
    let sys = three_eves().system().unwrap();
    let sched = sched12(&sys);
    let base = SimConfig {
        seed: 77,
        ..cfg(20_000, &[], EveMode::Baseline)
    };
    let one = simulate_schedule(&sys, &sched, &base, None).unwrap();
    let v1 = validate_default(&sys, &sched, &one);
    let three = SimConfig {
        extra_eves_xy_m: EXTRA.to_vec(),
        ..base
    };
    let r = simulate_schedule(&sys, &sched, &three, None).unwrap();
    let v = validate_default(&sys, &sched, &r);
    // Family-wise false-alarm probability <= 1e-3 per run.
    assert!(v.pass, "{:?}", v.failures);
    // One exact F test of gamma_E,k per non-silent slot and extra Eve.
    let silent: usize = r.eves.as_ref().unwrap().per_eve[1..]
        .iter()
        .flatten()
        .filter(|s| s.silent_eve)
        .count();
    assert_eq!(v.rule.tests, v1.rule.tests + 2 * sched.len() - silent);
    // An extra Eve's closed forms at the wrong place (300 m instead of 150 m) fail.
    let mut bad = r.clone();
    let eves = bad.eves.as_mut().unwrap();
    eves.positions[2] = [0.0, 300.0];
    let vb = validate_default(&sys, &sched, &bad);
    assert!(
        !vb.pass,
        "Eve 2's closed forms at the wrong place must fail"
    );
    assert!(
        vb.failures.iter().any(|f| f.contains("_eve2")),
        "{:?}",
        vb.failures
    );
}

/// The numbers of `simulate --json --per-slot`'s schemes (every number
/// except `symbols_per_second` and the registered monitors' columns, as f64
/// bits, sorted: independent of key names), hashed by FNV-1a 64 over their
/// little-endian bytes.
fn numbers_hash(args: &[&str]) -> (usize, u64) {
    fn is_monitor_column(key: &str) -> bool {
        uavsec::sim::monitors::registered_columns()
            .map(|(_, c)| c)
            .any(|c| c.name == key)
    }
    fn leaves(v: &serde_json::Value, out: &mut Vec<u64>) {
        match v {
            serde_json::Value::Object(m) => m
                .iter()
                .filter(|(k, _)| *k != "symbols_per_second" && !is_monitor_column(k))
                .for_each(|(_, v)| leaves(v, out)),
            serde_json::Value::Array(a) => a.iter().for_each(|v| leaves(v, out)),
            serde_json::Value::Number(x) => out.push(x.as_f64().unwrap().to_bits()),
            _ => {}
        }
    }
    let v = crate::cli_common::json(args);
    let mut bits = Vec::new();
    leaves(&v["schemes"], &mut bits);
    bits.sort_unstable();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bits.iter().flat_map(|x| x.to_le_bytes()) {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    (bits.len(), h)
}

#[test]
fn without_extra_eves_simulate_prints_the_numbers_of_main() {
    // Recorded with the release binary of the block-normal chain (branch
    // normals3, issue 22 part 3: the streams changed once) for the same
    // commands, by the same rule computed in Python from its JSON output; the
    // pins of 36ae819 were 0x23a9_a6eb_1624_bf5a, 0xd8c0_2808_fb12_e799 and
    // 0xabec_16ff_f381_03ea (same counts).
    let base = [
        "simulate",
        "--scheme",
        "ANERA",
        "--trials",
        "20000",
        "--batches",
        "20",
        "--threads",
        "1",
        "--quiet",
        "--json",
        "--per-slot",
    ];
    for (extra, want) in [
        (&[][..], (4415, 0xf9cc_7660_7952_cf6cu64)),
        (&["--rician-k-db", "3"][..], (4918, 0x42e4_6b07_6399_302d)),
        (&["--modulation", "qpsk"][..], (5413, 0xa589_80ef_893b_a2a2)),
    ] {
        let mut a = base.to_vec();
        a.extend(extra);
        assert_eq!(numbers_hash(&a), want, "{extra:?}");
    }
}

#[test]
fn the_cli_simulates_several_eves() {
    let _g = crate::cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("three.toml");
    std::fs::write(
        &p,
        "[geometry]\nextra_eves_xy_m = [[-100.0, 0.0], [0.0, 150.0]]\n",
    )
    .unwrap();
    let p = p.to_str().unwrap();
    let h5 = dir.path().join("out.h5");
    let out = uavsec(&[
        "simulate",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "5000",
        "--batches",
        "10",
        "--quiet",
        "--json",
        "--per-slot",
        "--output",
        h5.to_str().unwrap(),
    ]);
    let v = crate::cli_common::json_of(&out);
    let e = &v["schemes"][0]["eves"];
    assert_eq!(e["eve_xy_m"].as_array().unwrap().len(), 3);
    assert_eq!(e["per_eve"].as_array().unwrap().len(), 3);
    assert!(e["asr_worst_eve_signed_empirical"].is_f64());
    assert!(e["worst"][0]["eve"].is_f64());
    let f = hdf5::File::open(&h5).unwrap();
    let g = f.group("schemes/ANERA/montecarlo/eves").unwrap();
    let ds = g.dataset("rate_e_empirical").unwrap();
    assert_eq!(ds.shape(), vec![3, 100]);
    assert_eq!(g.dataset("worst_eve").unwrap().shape(), vec![100]);
    drop(f);
    // The table names the worst-Eve ASR.
    let t = uavsec(&[
        "simulate",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "3000",
        "--batches",
        "10",
        "--quiet",
    ]);
    assert_ok(&t);
    assert!(String::from_utf8_lossy(&t.stdout).contains("ASR worst"));
    // Short packets keep one Eve (exit 2 naming the field).
    assert_bad(
        uavsec(&[
            "simulate",
            p,
            "--trials",
            "300",
            "--quiet",
            "--blocklength",
            "1000",
        ]),
        &["geometry.extra_eves_xy_m", "simulates one Eve"],
    );
}

/// `validate_report` at a family level alpha = 0.05 on 400 independent seeds
/// with the two extra Eves (40 slots of the `varied` schedule, 1e3 symbols
/// per slot, paper's Eve), as `sim_false_alarm` measures it for one Eve: the
/// fraction of failed runs must be near or below alpha (docs/statistics.md
/// "Several Eves"). Bound: binomial(400, 0.05) mean + 5 sd + 5 (P(spurious) < 1e-6).
#[test]
#[ignore = "measurement: 400 validate runs with three Eves; --ignored --nocapture"]
fn false_alarm_rate_with_three_eves() {
    let sys = three_eves().system().unwrap();
    let sched = truncate(&varied(&sys), 40);
    let crit = uavsec::sim::Criteria { family_alpha: 0.05 };
    let (runs, mut failed, mut tests) = (400u64, 0u64, 0usize);
    for seed in 0..runs {
        let c = SimConfig {
            trials: 1000,
            seed: 1_000_003 * seed + 17,
            ..cfg(1000, &EXTRA, EveMode::Baseline)
        };
        let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
        let v = uavsec::sim::validate_report(
            &sys,
            &sched,
            &r,
            &uavsec::sim::ClosedForms::default(),
            crit,
        )
        .unwrap();
        failed += u64::from(!v.pass);
        tests = v.rule.tests;
    }
    println!("three Eves: {failed} of {runs} runs failed at alpha = 0.05 ({tests} tests per run)");
    let m = runs as f64 * 0.05;
    assert!(
        (failed as f64) <= m + 5.0 * (m * 0.95).sqrt() + 5.0,
        "{failed}"
    );
}

/// The Markdown table of the several-Eves columns (docs/hdf5-layout.md).
fn eves_table() -> String {
    use uavsec::test_support::sim::eves::{EVE_COLUMNS, SUMMARY_COLUMNS, WORST_COLUMNS};
    let mut s = String::from("| name | shape | unit | meaning |\n|---|---|---|---|\n");
    for (name, unit, meaning, _) in SUMMARY_COLUMNS {
        s += &format!("| `{name}` | attr | {unit} | {meaning} |\n");
    }
    s += "| `eve_xy_m` | [K, 2] | m | every Eve's designed position, the scenario's Eve first |\n";
    for (name, unit, meaning, _) in EVE_COLUMNS {
        s += &format!("| `{name}` | [K, N] | {unit} | {meaning} |\n");
    }
    for (name, unit, meaning, _) in WORST_COLUMNS {
        s += &format!("| `worst_{name}` | [N] | {unit} | {meaning} |\n");
    }
    s
}

#[test]
fn the_docs_table_is_the_column_tables() {
    let d = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/hdf5-layout.md"))
        .unwrap();
    let (b, e) = ("<!-- eves-columns:begin -->\n", "<!-- eves-columns:end -->");
    let i = d
        .find(b)
        .expect("eves-columns block in docs/hdf5-layout.md")
        + b.len();
    let j = d[i..].find(e).unwrap() + i;
    let want = eves_table();
    assert_eq!(d[i..j], want, "docs/hdf5-layout.md should hold:\n{want}");
}
