//! The precision target (`--target-stderr`, docs/statistics.md "A precision
//! target"): the two-stage rule's rounds are batch index ranges (the main
//! sample is a fixed-trials run on batches [B, 2B)), bit-identical for any
//! thread count; the main sample's 95 % interval covers the closed form at its
//! nominal rate over 400 seeds; and bad flags exit 2 before any work.

use crate::cli_common::{assert_bad, json, uavsec};
use crate::common::{anera, paper_system, truncate};
use uavsec::model::{Schedule, System};
use uavsec::sim::config::pilot_trials;
use uavsec::sim::{EveMode, SimConfig, SimReport, simulate_schedule};
use uavsec::test_support::sim::precision::main_trials;

/// A cheap run: 1 slot of ANERA, the paper's Eve only.
fn cheap() -> (System, Schedule) {
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 1);
    (sys, sched)
}

fn target_config(seed: u64, target: f64, threads: usize) -> SimConfig {
    SimConfig {
        seed,
        eve: EveMode::Baseline,
        target_stderr: Some(target),
        threads: Some(threads),
        ..SimConfig::default()
    }
}

/// Every field but the wall-clock ones.
fn strip_timing(mut r: SimReport) -> SimReport {
    r.seconds = 0.0;
    r.ns_per_symbol = 0.0;
    r.threads = 0;
    r.config.threads = None;
    r
}

/// The pilot's stderr on `cheap()` at 10^4 symbols is about 6.6e-3: this
/// target asks a main sample about 4x the pilot.
const TARGET: f64 = 4e-3;

#[test]
fn rounds_are_batch_ranges_and_thread_count_free() {
    let (sys, sched) = cheap();
    let one = simulate_schedule(&sys, &sched, &target_config(7, TARGET, 1), None).unwrap();
    let two = simulate_schedule(&sys, &sched, &target_config(7, TARGET, 2), None).unwrap();
    let p = one.precision.clone().expect("a precision summary");
    assert_eq!(strip_timing(one.clone()), strip_timing(two));
    assert_eq!(p.rounds, 2);
    let cfg = target_config(7, TARGET, 1);
    assert_eq!(p.pilot_trials, pilot_trials(&cfg));
    assert!(p.main_trials > p.pilot_trials, "{p:?}");
    assert_eq!(p.symbols, p.pilot_trials + p.main_trials);
    assert_eq!(p.reached, p.stderr <= TARGET);
    assert_eq!(Some(p.stderr), one.asr_empirical_stderr);
    // Round 1 is the fixed-trials run of the pilot's size on batches [0, B), and
    // its stderr sized round 2 ...
    let fixed = |trials, first_batch| SimConfig {
        trials,
        first_batch,
        target_stderr: None,
        ..cfg.clone()
    };
    let pilot = simulate_schedule(&sys, &sched, &fixed(p.pilot_trials, 0), None).unwrap();
    assert_eq!(pilot.asr_empirical_stderr, Some(p.pilot_stderr));
    assert_eq!(
        main_trials(&cfg, p.pilot_trials, p.pilot_stderr, p.pilot_dof, TARGET),
        (p.main_trials, false)
    );
    // ... and round 2 is the fixed-trials run of the main size on batches [B, 2B).
    let main = simulate_schedule(&sys, &sched, &fixed(p.main_trials, 50), None).unwrap();
    let strip = |mut r: SimReport| {
        r.precision = None;
        r.config.target_stderr = None;
        strip_timing(r)
    };
    assert_eq!(strip(one), strip(main));
}

#[test]
fn the_pilot_has_the_blocks_per_batch_validate_needs_under_fading() {
    let mut cfg = target_config(1, 1e-3, 1);
    assert_eq!(pilot_trials(&cfg), 10_000);
    cfg.impairments.fading = uavsec::model::fading::FadingSpec::rician(4.0).unwrap();
    // 10 coherence blocks of 100 symbols in each of 50 batches.
    assert_eq!(pilot_trials(&cfg), 50_000);
    uavsec::test_support::sim::validate::check_fading_batches(&SimConfig {
        trials: pilot_trials(&cfg),
        ..cfg
    })
    .unwrap();
}

#[test]
fn main_size_is_capped_by_max_trials() {
    let cfg = SimConfig {
        max_trials: 30_000,
        ..target_config(1, 1e-6, 1)
    };
    // (1.5e-3 / 1e-6)^2 pilots would be 2e10 symbols; the cap leaves 20000.
    assert_eq!(
        main_trials(&cfg, 10_000, 1.5e-3, 49.0, 1e-6),
        (20_000, true)
    );
    // A pilot already below the target still gets a main sample of its size.
    assert_eq!(main_trials(&cfg, 10_000, 1e-9, 49.0, 1e-3), (10_000, false));
    // n0 (s0 (1 + 1.645 / sqrt(dof)) / X)^2, rounded up to whole batches (50).
    let m = 1.0 + 1.645 / 100f64.sqrt();
    let want = (10_000.0 * (2e-3 * m / 1e-3f64).powi(2)).ceil() as u64;
    let cfg = SimConfig {
        max_trials: 10_000_000,
        ..cfg
    };
    assert_eq!(
        main_trials(&cfg, 10_000, 2e-3, 100.0, 1e-3),
        (want.div_ceil(50) * 50, false)
    );
}

/// log P(X = k) for X ~ Binomial(n, p).
fn ln_binomial_pmf(n: u64, k: u64, p: f64) -> f64 {
    let ln_fact = |m: u64| (1..=m).map(|i| (i as f64).ln()).sum::<f64>();
    ln_fact(n) - ln_fact(k) - ln_fact(n - k) + k as f64 * p.ln() + (n - k) as f64 * (1.0 - p).ln()
}

/// The largest c with P(X < c) <= alpha for X ~ Binomial(n, p).
fn binomial_lower_bound(n: u64, p: f64, alpha: f64) -> u64 {
    let mut cdf = 0.0;
    for c in 0..=n {
        let next = cdf + ln_binomial_pmf(n, c, p).exp();
        if next > alpha {
            return c;
        }
        cdf = next;
    }
    n
}

#[test]
fn interval_covers_at_its_nominal_rate_over_400_seeds() {
    // Decision rule and its false-alarm probability: with an honest interval,
    // each seed's D (cf) lies in D (MC) +- 1.96 se with probability >= 0.94:
    // given its size the main sample is a fixed-trials run, (D (MC) - D) / se
    // is Student t with B - 1 = 49 degrees of freedom (batch means of one slot;
    // P(|t_49| <= 1.96) = 0.944) and the estimator's bias is O(se^3). The 400
    // seeds are independent, so the covering count is stochastically >=
    // Binomial(400, 0.94), and the test fails a correct rule with
    // P(count < bound) <= 1e-6, the bound being that exact binomial tail
    // (computed below, about 357). The upper check (count <= 398) catches an
    // interval far too wide to be a 95 % one: P(Bin(400, 0.95) > 398) < 1e-6.
    let (sys, sched) = cheap();
    let n = 400;
    let mut covered = 0;
    let mut reached = 0;
    for seed in 0..n {
        let cfg = target_config(9_000_011 * seed + 3, TARGET, 2);
        let r = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
        let (d, se) = (
            r.asr_signed_empirical.unwrap(),
            r.asr_empirical_stderr.unwrap(),
        );
        covered += u64::from((d - r.asr_signed_analytic).abs() <= 1.96 * se);
        reached += u64::from(r.precision.unwrap().reached);
    }
    let bound = binomial_lower_bound(n, 0.94, 1e-6);
    assert!(ln_binomial_pmf(n, 399, 0.95).exp() + ln_binomial_pmf(n, 400, 0.95).exp() < 1e-6);
    eprintln!("coverage {covered}/{n} (bound {bound}), target reached {reached}/{n}");
    assert!(covered >= bound, "coverage {covered}/{n} < {bound}");
    assert!(covered <= n - 2, "coverage {covered}/{n}: too wide");
    // The margin makes the target reached in about 95 % of runs; below 80 %
    // it is broken (for a rate >= 0.9, P(Bin(400, 0.9) < 320) < 1e-6).
    assert!(reached >= 320, "target reached in {reached}/{n} runs");
}

#[test]
fn exclusive_and_bad_values_exit_2_before_any_work() {
    for cmd in ["simulate", "validate", "sweep"] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o.h5");
        let o = out.to_str().unwrap();
        // validate writes no file.
        let base = if cmd == "validate" {
            vec![cmd, "--quiet"]
        } else {
            vec![cmd, "--quiet", "--output", o]
        };
        let run = |extra: &[&str]| {
            let mut a = base.clone();
            a.extend(extra);
            uavsec(&a)
        };
        assert_bad(
            run(&["--trials", "1000", "--target-stderr", "1e-3"]),
            &["--trials", "--target-stderr", "exclusive"],
        );
        for bad in ["0", "-1e-3", "NaN", "inf", "-inf", "abc", "1e3"] {
            assert_bad(
                run(&["--target-stderr", bad]),
                &["--target-stderr", "allowed: a finite number in (0, 100]"],
            );
        }
        for bad in ["0", "-5", "1.5", "1e13"] {
            assert_bad(
                run(&["--target-stderr", "1e-3", "--max-trials", bad]),
                &["--max-trials", "allowed"],
            );
        }
        assert_bad(
            run(&["--target-stderr", "1e-3", "--max-trials", "15000"]),
            &["--max-trials", "allowed: 20000..="],
        );
        assert_bad(
            run(&["--max-trials", "1e6"]),
            &["--max-trials", "--target-stderr"],
        );
        assert!(!out.exists(), "{cmd}: a refused run touched --output");
    }
}

#[test]
fn simulate_reports_the_rounds_in_json() {
    let v = json(&[
        "simulate",
        "--scheme",
        "ANERA",
        "--eve",
        "baseline",
        "--target-stderr",
        "2e-3",
        "--quiet",
        "--json",
    ]);
    assert_eq!(v["target_stderr"], 2e-3);
    assert!(v["trials"].is_null());
    let p = &v["schemes"][0]["precision"];
    assert_eq!(p["rounds"], 2);
    assert_eq!(p["target_stderr"], 2e-3);
    let se = p["stderr"].as_f64().unwrap();
    assert_eq!(v["schemes"][0]["asr_empirical_stderr"].as_f64(), Some(se));
    assert_eq!(p["reached"].as_bool(), Some(se <= 2e-3));
    let verdict = p["verdict"].as_str().unwrap();
    assert!(verdict == "reached" || verdict.starts_with("target not reached"));
}

#[test]
fn a_one_point_sweep_reproduces_simulate_for_any_thread_count_and_shard() {
    let _serial = crate::cli_common::hdf5_serial();
    let sim = |threads: &str| {
        json(&[
            "simulate",
            "--scheme",
            "ANERA",
            "--target-stderr",
            "1e-3",
            "--threads",
            threads,
            "--json",
            "--quiet",
        ])
    };
    let (a, b) = (sim("1"), sim("2"));
    let s = &a["schemes"][0];
    assert_eq!(s["precision"], b["schemes"][0]["precision"]);
    assert_eq!(
        s["asr_signed_empirical"],
        b["schemes"][0]["asr_signed_empirical"]
    );
    let dir = tempfile::tempdir().unwrap();
    for (name, shard, threads) in [("a.h5", "0/1", "1"), ("b.h5", "0/3", "2")] {
        let path = dir.path().join(name);
        crate::cli_common::assert_ok(&uavsec(&[
            "sweep",
            "--scheme",
            "ANERA",
            "--target-stderr",
            "1e-3",
            "--shard",
            shard,
            "--threads",
            threads,
            "--quiet",
            "--output",
            path.to_str().unwrap(),
        ]));
        let f = hdf5::File::open(&path).unwrap();
        let g = f.group("sweep").unwrap();
        let read = |v: &str| g.dataset(v).unwrap().read_raw::<f64>().unwrap()[0];
        assert_eq!(
            read("asr_signed_empirical").to_bits(),
            s["asr_signed_empirical"].as_f64().unwrap().to_bits(),
            "{name}"
        );
        assert_eq!(read("mc_rounds"), 2.0);
        let p = &s["precision"];
        let per_slot = p["pilot_trials"].as_u64().unwrap() + p["main_trials"].as_u64().unwrap();
        assert_eq!(read("mc_symbols_per_slot"), per_slot as f64);
        let missed = !p["reached"].as_bool().unwrap();
        assert_eq!(read("mc_target_not_reached"), f64::from(u8::from(missed)));
    }
    // simulate --output: the rounds as montecarlo attributes.
    let path = dir.path().join("sim.h5");
    crate::cli_common::assert_ok(&uavsec(&[
        "simulate",
        "--scheme",
        "ANERA",
        "--target-stderr",
        "1e-3",
        "--quiet",
        "--output",
        path.to_str().unwrap(),
    ]));
    let f = hdf5::File::open(&path).unwrap();
    let mc = f.group("schemes/ANERA/montecarlo").unwrap();
    let attr_u64 = |n: &str| mc.attr(n).unwrap().read_scalar::<u64>().unwrap();
    assert_eq!(attr_u64("precision_rounds"), 2);
    assert_eq!(
        attr_u64("trials"),
        s["precision"]["main_trials"].as_u64().unwrap()
    );
    let se = mc
        .attr("precision_stderr")
        .unwrap()
        .read_scalar::<f64>()
        .unwrap();
    assert_eq!(
        se.to_bits(),
        s["precision"]["stderr"].as_f64().unwrap().to_bits()
    );
}

#[test]
fn the_scenario_target_is_checked_and_trials_overrides_it() {
    let dir = tempfile::tempdir().unwrap();
    let with = |x: &str| {
        let p = dir.path().join(format!("s{}.toml", x.len()));
        let text = crate::cli_common::paper_with(|t| {
            t.replace(
                "[simulation]\n",
                &format!("[simulation]\ntarget_stderr = {x}\n"),
            )
        });
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    for bad in ["0.0", "-1e-3", "nan", "inf", "200.0"] {
        assert_bad(
            uavsec(&["simulate", &with(bad), "--quiet"]),
            &["simulation.target_stderr", "allowed: (0, 100]"],
        );
    }
    let good = with("3e-3");
    let v = json(&["simulate", &good, "--scheme", "ANERA", "--quiet", "--json"]);
    assert_eq!(v["target_stderr"], 3e-3);
    assert_eq!(v["schemes"][0]["precision"]["rounds"], 2);
    let v = json(&[
        "simulate", &good, "--scheme", "ANERA", "--trials", "1000", "--quiet", "--json",
    ]);
    assert_eq!(v["trials"], 1000);
    assert!(v["target_stderr"].is_null());
    assert!(v["schemes"][0].get("precision").is_none());
}
