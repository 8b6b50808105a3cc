//! FJTDORA on Table 1 (T = 120 s, eps = delta = 1e-3): C1-C8, a
//! non-decreasing AST history, AST >= JTDORA's AST at n = 50 .. 1e4, and the
//! approach to JTDORA's ASR like 1/sqrt(n) (docs/fjtdora.md).

use uavsec::model::fbl::FblTargets;
use uavsec::model::{Tolerance, check_constraints};
use uavsec::scenario::Scenario;
use uavsec::solver::{BcdSettings, Scheme, Solution, schedule_design_ast, solve_scheme};

/// eps = delta = 1e-3 at blocklength `n`.
pub fn targets(n: f64) -> FblTargets {
    FblTargets {
        blocklength: n,
        epsilon: 1e-3,
        delta: 1e-3,
    }
}

/// Table 1 (T = 120 s) solved for `scheme` with the targets of blocklength `n`.
pub fn solve_at(scheme: Scheme, n: f64) -> Solution {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let settings = BcdSettings::of_scenario(&sc)
        .unwrap()
        .with_fbl(Some(targets(n)));
    solve_scheme(&sys, scheme, settings)
}

#[test]
fn fjtdora_beats_jtdora_on_ast_and_is_feasible_and_monotone() {
    let sys = Scenario::paper().system().unwrap();
    for n in [50.0, 100.0, 200.0, 500.0, 1000.0, 1e4] {
        let t = targets(n);
        let j = solve_at(Scheme::Jtdora, n);
        let f = solve_at(Scheme::Fjtdora, n);
        // The JTDORA run is unchanged by the targets; its AST is computed here.
        let ja = schedule_design_ast(&sys, &j.schedule, &t);
        assert_eq!(j.design_ast, Some(ja));
        let fa = schedule_design_ast(&sys, &f.schedule, &t);
        assert_eq!(f.design_ast, Some(fa));
        assert_eq!(
            *f.history.last().unwrap(),
            fa,
            "n {n}: history ends at the AST"
        );
        assert!(fa >= ja, "n {n}: FJTDORA AST {fa} < JTDORA AST {ja}");
        assert!(f.stop.is_converged(), "n {n}: {}", f.stop.label());
        assert_eq!(f.stats.trajectory_failures + f.stats.power_failures, 0);
        check_constraints(
            &Scheme::Fjtdora.system(&sys),
            &f.schedule,
            Tolerance::default(),
        )
        .unwrap_or_else(|v| panic!("n {n}: C1-C8: {v}"));
        assert!(
            f.history.windows(2).all(|w| w[1] >= w[0]),
            "n {n}: AST history not monotone: {:?}",
            f.history
        );
        // The history starts at the common start (ANERA's point).
        let start = Scheme::Jtdora.initial_schedule(&sys);
        assert_eq!(f.history[0], schedule_design_ast(&sys, &start, &t));
        assert_eq!(f.asr, f.schedule.asr(&sys));
        let silent = f.silent_slots.unwrap();
        assert!(silent < sys.slots(), "n {n}: every slot silent");
        eprintln!(
            "n {n}: AST JTDORA {ja:.6} FJTDORA {fa:.6} (+{:.1} %), silent {} / {silent}",
            100.0 * (fa / ja - 1.0),
            j.silent_slots.unwrap()
        );
    }
}

/// As n grows the AST tends to (1 - eps) times JTDORA's ASR (the design
/// world's Bob errs with probability eps at any n), and the gap shrinks like
/// the penalty, 1/sqrt(n): a factor 10 per factor 100 in n.
#[test]
fn long_packets_tend_to_jtdora_asr_like_one_over_sqrt_n() {
    let asr = solve_at(Scheme::Jtdora, 1e4).asr;
    let limit = (1.0 - 1e-3) * asr;
    let gap = |n: f64| {
        limit
            - solve_at(Scheme::Fjtdora, n)
                .history
                .last()
                .copied()
                .unwrap()
    };
    let g = [gap(1e4), gap(1e6), gap(1e8)];
    eprintln!("gaps {g:?}, ratios {} {}", g[0] / g[1], g[1] / g[2]);
    assert!(g.iter().all(|&x| x > 0.0), "gaps {g:?}");
    for r in [g[0] / g[1], g[1] / g[2]] {
        assert!((8.0..12.5).contains(&r), "gap ratio {r} (gaps {g:?})");
    }
}

/// The table of docs/fjtdora.md ("Numbers"), regenerated: AST (and the ASR
/// beside it) of JTDORA, TDPC and FJTDORA on Table 1 with eps = delta = 1e-3,
/// and the silent slots. Print with
/// `cargo test --test suite fjtdora::documented_numbers -- --nocapture`.
#[test]
fn documented_numbers_are_current() {
    let mut rows = vec![
        "| n | JTDORA AST (ASR) | TDPC AST (ASR) | FJTDORA AST (ASR) | FJTDORA / JTDORA | silent slots J / T / F |".to_string(),
        "|---|---|---|---|---|---|".to_string(),
    ];
    for n in [50.0, 100.0, 200.0, 500.0, 1000.0, 1e4] {
        let [j, t, f] = [Scheme::Jtdora, Scheme::Tdpc, Scheme::Fjtdora].map(|s| solve_at(s, n));
        let cell = |s: &Solution| format!("{:.4} ({:.4})", s.design_ast.unwrap(), s.asr);
        let gain = f.design_ast.unwrap() / j.design_ast.unwrap() - 1.0;
        rows.push(format!(
            "| {n} | {} | {} | {} | {:+.1} % | {} / {} / {} |",
            cell(&j),
            cell(&t),
            cell(&f),
            100.0 * gain,
            j.silent_slots.unwrap(),
            t.silent_slots.unwrap(),
            f.silent_slots.unwrap()
        ));
    }
    let table = rows.join("\n");
    println!("{table}");
    let doc = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/fjtdora.md"),
    )
    .unwrap();
    assert!(
        doc.contains(&table),
        "docs/fjtdora.md's table is out of date; it is now:\n{table}"
    );
}

/// At FJTDORA's converged schedule (n = 100) no single-slot change of the
/// split (a 501-point scan of [0, 1]) and no transfer of Alice's or Bob's
/// power between two slots (both slots' rates recomputed; the budget kept)
/// raises the AST by more than 1e-6 relative: a brute-force check that the
/// blocks stopped at a point where none of them gains. The power blocks
/// spend the average budgets exactly.
#[test]
fn converged_point_survives_brute_force_moves() {
    let n = 100.0;
    let t = targets(n);
    let f = solve_at(Scheme::Fjtdora, n);
    let sys = Scheme::Fjtdora.system(&Scenario::paper().system().unwrap());
    let s = &f.schedule;
    let ast = schedule_design_ast(&sys, s, &t);
    let bar = ast * (1.0 + 1e-6);
    let b = sys.budget();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!((mean(s.pa()) / b.pa_bar() - 1.0).abs() < 1e-12);
    assert!((mean(s.pb()) / b.pb_bar() - 1.0).abs() < 1e-12);
    let with = |pa: &[f64], pb: &[f64], alpha: &[f64]| {
        let c = uavsec::model::Schedule::new(
            s.x().to_vec(),
            s.y().to_vec(),
            pa.to_vec(),
            pb.to_vec(),
            alpha.to_vec(),
        )
        .unwrap();
        schedule_design_ast(&sys, &c, &t)
    };
    for k in 0..s.len() {
        for i in 0..=500 {
            let mut a = s.alpha().to_vec();
            a[k] = i as f64 / 500.0;
            let v = with(s.pa(), s.pb(), &a);
            assert!(v <= bar, "slot {k} alpha {}: AST {v} > {ast}", a[k]);
        }
    }
    let sending: Vec<usize> = (0..s.len()).filter(|&k| s.pa()[k] > 0.0).collect();
    for (which, peak) in [(0, b.pa_hat()), (1, b.pb_hat())] {
        for &i in &sending {
            for &j in &sending {
                for frac in [0.3, 0.1, 0.01] {
                    let (mut pa, mut pb) = (s.pa().to_vec(), s.pb().to_vec());
                    let p = if which == 0 { &mut pa } else { &mut pb };
                    let d = (frac * p[i]).min(peak - p[j]);
                    if i == j || d <= 0.0 {
                        continue;
                    }
                    p[i] -= d;
                    p[j] += d;
                    let v = with(&pa, &pb, s.alpha());
                    assert!(v <= bar, "power {which} {i} -> {j} ({frac}): {v} > {ast}");
                }
            }
        }
    }
}

/// Off Table 1's default point (T = 103, 160 s; P_ave = -5, 10 dBm;
/// lambda = 0.9) at n = 200: C1-C8, a non-decreasing AST history, a
/// converged stop, and an AST at least JTDORA's.
#[test]
fn other_points_are_feasible_monotone_and_not_below_jtdora() {
    let t = targets(200.0);
    for (dur, p, lambda) in [
        (103.0, 0.0, 0.5),
        (160.0, 0.0, 0.5),
        (120.0, -5.0, 0.5),
        (120.0, 10.0, 0.5),
        (120.0, 0.0, 0.9),
    ] {
        let mut sc = Scenario::paper();
        sc.mobility.duration_s = dur;
        sc.power.p_ave_dbm = p;
        sc.power.lambda = lambda;
        let sys = sc.system().unwrap();
        let settings = BcdSettings::of_scenario(&sc).unwrap().with_fbl(Some(t));
        let j = solve_scheme(&sys, Scheme::Jtdora, settings);
        let f = solve_scheme(&sys, Scheme::Fjtdora, settings);
        let at = format!("T {dur} P {p} lambda {lambda}");
        check_constraints(
            &Scheme::Fjtdora.system(&sys),
            &f.schedule,
            Tolerance::default(),
        )
        .unwrap_or_else(|v| panic!("{at}: C1-C8: {v}"));
        assert!(f.history.windows(2).all(|w| w[1] >= w[0]), "{at}");
        assert!(f.stop.is_converged(), "{at}: {}", f.stop.label());
        let (ja, fa) = (j.design_ast.unwrap(), f.design_ast.unwrap());
        eprintln!("{at}: AST JTDORA {ja:.6} FJTDORA {fa:.6}");
        assert!(fa >= ja, "{at}: FJTDORA AST {fa} < JTDORA AST {ja}");
    }
}
