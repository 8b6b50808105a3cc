//! Several non-colluding Eves (`geometry.extra_eves_xy_m`, docs/robust-eve.md
//! section 4): the trajectory surrogate (the epigraph of docs/solver.md,
//! "Several Eve terms") is a tight global lower bound of the true worst-Eve
//! rate at random points, for the ASR and FJTDORA's short packets, with and
//! without disks; every scheme's BCD history is monotone against the worst
//! Eve; the design reports the worst Eve per slot; bad input exits 2.

use crate::fjtdora::targets;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::LN_2;
use uavsec::model::eve::{EveModel, EveSpec, WorstOfSeveral};
use uavsec::model::eve_region::{link_with_eve_at, worst_case_eve_position};
use uavsec::model::fbl::fbl_rates;
use uavsec::model::{Point, System, Tolerance, check_constraints};
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, solve_scheme_at, solve_scheme_for};
use uavsec::test_support::solver::fbl_surrogate::fbl_trajectory_surrogate_against;
use uavsec::test_support::solver::trajectory::trajectory_surrogate_against;

/// Table 1 with the extra Eves of the README: (-100, 0) and (0, 150).
fn three_eves() -> Scenario {
    let mut sc = Scenario::paper();
    sc.geometry.extra_eves_xy_m = vec![[-100.0, 0.0], [0.0, 150.0]];
    sc
}

/// The links at `w` with each Eve at her disk's point nearest to the UAV
/// (placed, not through the model's gain).
fn links(
    sys: &System,
    spec: &EveSpec,
    w: Point,
    p: (f64, f64, f64),
) -> Vec<uavsec::model::SlotLink> {
    spec.positions
        .iter()
        .map(|&e| {
            let at = worst_case_eve_position(w, e, spec.radius);
            link_with_eve_at(sys, w, p.0, p.1, p.2, at)
        })
        .collect()
}

/// True worst-Eve objective ln(1 + gB) - max_k ln(1 + gE_k) (nats) and its scale.
fn true_worst(sys: &System, spec: &EveSpec, w: Point, p: (f64, f64, f64)) -> (f64, f64) {
    let ls = links(sys, spec, w, p);
    let bob = ls[0].one_plus_sinr_bob().ln();
    let eve = ls
        .iter()
        .map(|l| l.one_plus_sinr_eve().ln())
        .fold(f64::NEG_INFINITY, f64::max);
    (bob - eve, bob.abs() + eve.abs())
}

/// A random spec: 2..=4 Eves in the flight region, radius 0 or a disk.
fn random_spec(sys: &System, rng: &mut Xoshiro256PlusPlus, i: usize) -> EveSpec {
    let mut positions = vec![sys.eve()];
    for _ in 0..(1 + i % 3) {
        positions.push([
            rng.random_range(-250.0..250.0),
            rng.random_range(-250.0..250.0),
        ]);
    }
    let radius = if i.is_multiple_of(2) {
        0.0
    } else {
        rng.random_range(5.0..60.0)
    };
    EveSpec { positions, radius }
}

fn random_params(rng: &mut Xoshiro256PlusPlus, i: usize) -> (f64, f64, f64) {
    let pa = 10f64.powf(rng.random_range(-5.0..-1.5));
    let mut pb = 10f64.powf(rng.random_range(-5.0..-1.5));
    let mut alpha = rng.random_range(0.0..=1.0);
    match i % 7 {
        0 => pb = 0.0,
        1 => alpha = 1.0,
        _ => {}
    }
    (pa, pb, alpha)
}

fn random_points(rng: &mut Xoshiro256PlusPlus, i: usize) -> (Point, Point) {
    let mut pt = || {
        [
            rng.random_range(-300.0..300.0),
            rng.random_range(-300.0..300.0),
        ]
    };
    let w0 = pt();
    let w = if i.is_multiple_of(3) {
        pt()
    } else {
        let d = rng.random_range(0.0..40.0);
        let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        [w0[0] + d * phi.cos(), w0[1] + d * phi.sin()]
    };
    (w0, w)
}

#[test]
fn worst_eve_surrogate_is_a_tight_global_lower_bound() {
    let sys = Scenario::paper().system().unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261221);
    let (mut finite, mut binding_changes, samples) = (0, 0, 4000);
    for i in 0..samples {
        let spec = random_spec(&sys, &mut rng, i);
        let model = WorstOfSeveral::new(&spec, spec.radius);
        let p = random_params(&mut rng, i);
        let (w0, w) = random_points(&mut rng, i);
        let (truth, scale) = true_worst(&sys, &spec, w, p);
        let surr = trajectory_surrogate_against(&sys, &model, p, w0, w);
        assert!(!surr.is_nan(), "NaN at {spec:?} {p:?} {w0:?} {w:?}");
        assert!(
            surr <= truth + 1e-12 * scale + 1e-15,
            "surrogate {surr} above worst-Eve truth {truth} at {spec:?}, {p:?}, w0 {w0:?}, w {w:?}"
        );
        let (truth0, scale0) = true_worst(&sys, &spec, w0, p);
        let at0 = trajectory_surrogate_against(&sys, &model, p, w0, w0);
        assert!(
            (at0 - truth0).abs() <= 1e-9 * scale0 + 1e-15,
            "not tight at w0: {at0} vs {truth0} at {spec:?}, {p:?}, w0 {w0:?}"
        );
        // The model's own link is the worst Eve's.
        let worst = model.link(&sys, w, p.0, p.1, p.2).one_plus_sinr_eve();
        let placed = links(&sys, &spec, w, p)
            .iter()
            .map(|l| l.one_plus_sinr_eve())
            .fold(0.0, f64::max);
        assert!(
            (worst - placed).abs() <= 1e-12 * placed,
            "{worst} vs {placed}"
        );
        finite += usize::from(surr.is_finite());
        binding_changes += usize::from(model.worst_index(w) != model.worst_index(w0));
    }
    // The test exercises finite bounds and points where the worst Eve changes.
    assert!(finite > samples / 2, "{finite} finite of {samples}");
    assert!(
        binding_changes > samples / 10,
        "{binding_changes} of {samples}"
    );
}

#[test]
fn worst_eve_short_packet_surrogate_is_a_tight_global_lower_bound() {
    let sys = Scenario::paper().system().unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261222);
    let samples = 3000;
    let mut sending = 0;
    for i in 0..samples {
        let n = [100.0, 1000.0, 1e5][i % 3];
        let t = targets(n);
        let spec = random_spec(&sys, &mut rng, i);
        let model = WorstOfSeveral::new(&spec, spec.radius);
        let p = random_params(&mut rng, i);
        let (w0, w) = random_points(&mut rng, i);
        let truth_at = |w: Point| {
            let ls = links(&sys, &spec, w, p);
            ls.iter()
                .map(|l| LN_2 * fbl_rates(l.sinr_bob(), l.sinr_eve(), &t).secrecy)
                .fold(f64::INFINITY, f64::min)
        };
        let truth = truth_at(w).max(0.0);
        let surr = fbl_trajectory_surrogate_against(&sys, &model, &t, p, w0, w);
        assert!(!surr.is_nan());
        assert!(
            surr <= truth + 1e-10 * (1.0 + truth.abs()),
            "short-packet surrogate {surr} above {truth} at n {n}, {spec:?}, {p:?}, {w0:?}, {w:?}"
        );
        let t0 = truth_at(w0);
        if t0 > 0.0 {
            sending += 1;
            let at0 = fbl_trajectory_surrogate_against(&sys, &model, &t, p, w0, w0);
            assert!(
                (at0 - t0).abs() <= 1e-9 * (1.0 + t0.abs()),
                "not tight at w0: {at0} vs {t0}"
            );
        }
    }
    assert!(sending > samples / 10, "{sending} sending of {samples}");
}

#[test]
fn every_scheme_designs_for_the_worst_eve_with_a_monotone_history() {
    let sc = three_eves();
    let sys = sc.system().unwrap();
    let spec = sc.eve_spec();
    let set = (&sc.solver).try_into().unwrap();
    for scheme in Scheme::REGISTERED {
        if scheme.def().goal != uavsec::solver::Goal::Asr {
            continue;
        }
        let sol = solve_scheme_for(&sys, scheme, set, &spec);
        let ssys = scheme.system(&sys);
        let what = scheme.name();
        assert!(sol.stop.is_converged(), "{what}: {}", sol.stop.label());
        check_constraints(&ssys, &sol.schedule, Tolerance::default())
            .unwrap_or_else(|v| panic!("{what}: {v}"));
        assert!(
            sol.history.windows(2).all(|h| h[1] >= h[0]),
            "{what}: {:?}",
            sol.history
        );
        // The reported ASR is (1/N) sum_n (C_B - max_k C_Ek)^+ with the Eves placed.
        let truth: f64 = (0..sol.schedule.len())
            .map(|n| {
                let s = &sol.schedule;
                let p = (s.pa()[n], s.pb()[n], s.alpha()[n]);
                let (v, _) = true_worst(
                    &ssys,
                    &EveSpec {
                        radius: 0.0,
                        ..spec.clone()
                    },
                    s.position(n),
                    p,
                );
                // eq. (11): R_sec = [log2(1 + gB) - log2(1 + gE)]^+ / 2 (two phases).
                (0.5 * v / LN_2).max(0.0)
            })
            .sum::<f64>()
            / sol.schedule.len() as f64;
        assert!(
            (sol.asr - truth).abs() <= 1e-12 * truth.max(1e-3),
            "{what}: {} vs {truth}",
            sol.asr
        );
        assert_eq!(sol.asr_ideal, sol.asr, "{what}");
        assert_eq!(sol.eve.name(), "worst-of-3", "{what}");
        // Against the worst of three it can do no better than against the paper's Eve alone.
        let one = solve_scheme_at(&sys, scheme, set, 0.0);
        assert!(
            sol.asr <= one.asr + 1e-12,
            "{what}: {} > {}",
            sol.asr,
            one.asr
        );
    }
}

#[test]
fn designing_for_three_eves_beats_the_single_eve_design_against_the_worst() {
    let sc = three_eves();
    let sys = sc.system().unwrap();
    let spec = sc.eve_spec();
    let set = (&sc.solver).try_into().unwrap();
    let three = solve_scheme_for(&sys, Scheme::Jtdora, set, &spec);
    let one = solve_scheme_at(&sys, Scheme::Jtdora, set, 0.0);
    let worst = WorstOfSeveral::new(&spec, 0.0);
    let one_vs_worst = worst.asr(&one.schedule, &sys);
    assert!(three.asr > one_vs_worst, "{} vs {one_vs_worst}", three.asr);
}

#[test]
fn disks_around_several_eves_make_the_worst_case_lower() {
    let mut sc = three_eves();
    sc.geometry.eve_uncertainty_m = 20.0;
    let sys = sc.system().unwrap();
    let spec = sc.eve_spec();
    let set = (&sc.solver).try_into().unwrap();
    let rj = solve_scheme_for(&sys, Scheme::Rjtdora, set, &spec);
    assert!(rj.stop.is_converged());
    assert!(rj.history.windows(2).all(|h| h[1] >= h[0]));
    assert_eq!(rj.asr, rj.asr_worst_case);
    assert_eq!(rj.eve.name(), "worst-of-3-disks");
    assert!(rj.asr_worst_case < rj.asr_ideal);
}

#[test]
fn bad_extra_eves_name_the_field() {
    let mut sc = three_eves();
    sc.geometry.extra_eves_xy_m[1] = [f64::NAN, 0.0];
    let e = sc.system().unwrap_err().to_string();
    assert!(e.contains("geometry.extra_eves_xy_m[1]"), "{e}");
    let mut sc = three_eves();
    sc.geometry.extra_eves_xy_m = vec![[0.5, 0.0]];
    let e = sc.system().unwrap_err().to_string();
    assert!(e.contains("geometry.extra_eves_xy_m[0]"), "{e}");
    let mut sc = three_eves();
    sc.geometry.extra_eves_xy_m = vec![[-100.0, 0.0]; 17];
    let e = sc.system().unwrap_err().to_string();
    assert!(
        e.contains("geometry.extra_eves_xy_m") && e.contains("at most 16"),
        "{e}"
    );
}

#[test]
fn the_cli_designs_for_several_eves_and_refuses_what_simulates_one() {
    use crate::cli_common::{assert_bad, assert_ok, json_of, uavsec};
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, eves: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("[geometry]\nextra_eves_xy_m = {eves}\n")).unwrap();
        p.to_str().unwrap().to_string()
    };
    let good = write("good.toml", "[[-100.0, 0.0], [0.0, 150.0]]");
    let out = uavsec(&["solve", &good, "--scheme", "JTDORA", "--json"]);
    let v = json_of(&out);
    let s = &v["schemes"][0];
    assert_eq!(s["eve_model"], "worst-of-3");
    assert_eq!(s["asr"], s["asr_ideal"]);
    // simulate and validate place every Eve (tests/suite/sim_eves.rs); the
    // short-packet evaluation keeps one.
    for cmd in ["simulate", "validate"] {
        assert_ok(&uavsec(&[
            cmd,
            &good,
            "--trials",
            "300",
            "--batches",
            "3",
            "--quiet",
            "--scheme",
            "ANERA",
        ]));
    }
    assert_bad(
        uavsec(&[
            "simulate",
            &good,
            "--trials",
            "300",
            "--quiet",
            "--blocklength",
            "1000",
        ]),
        &["geometry.extra_eves_xy_m", "simulates one Eve"],
    );
    // A solve-only sweep designs every point for the worst Eve: its JTDORA asr
    // at the scenario's point is solve's; with --trials it adds the worst
    // Eve's arrays (tests/suite/sweep_eves.rs).
    let swp = dir.path().join("sweep.h5");
    let swp = swp.to_str().unwrap();
    let sweep_args = |out: &str, trials: bool| {
        let mut a = vec![
            "sweep".to_string(),
            good.clone(),
            "--axis".into(),
            "power.p_ave_dbm=5,0".into(),
            "--scheme".into(),
            "JTDORA".into(),
            "--quiet".into(),
            "--output".into(),
            out.into(),
        ];
        if trials {
            a.extend(["--trials".into(), "300".into()]);
        }
        a
    };
    let run = |a: Vec<String>| uavsec(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_ok(&run(sweep_args(swp, false)));
    let f = hdf5::File::open(swp).unwrap();
    let asr: Vec<f64> = f
        .group("sweep")
        .unwrap()
        .dataset("asr")
        .unwrap()
        .read_raw()
        .unwrap();
    assert_eq!(asr.len(), 2);
    assert_eq!(asr[1].to_bits(), s["asr"].as_f64().unwrap().to_bits());
    let mc = dir.path().join("mc.h5");
    assert_ok(&run(sweep_args(mc.to_str().unwrap(), true)));
    let f = hdf5::File::open(&mc).unwrap();
    let g = f.group("sweep").unwrap();
    let mc_asr: Vec<f64> = g.dataset("asr").unwrap().read_raw().unwrap();
    assert_eq!(mc_asr, asr);
    let ideal: Vec<f64> = g
        .dataset("asr_worst_eve_ideal")
        .unwrap()
        .read_raw()
        .unwrap();
    assert_eq!(ideal.len(), 2);
    let nan = write("nan.toml", "[[nan, 0.0]]");
    assert_bad(uavsec(&["solve", &nan]), &["geometry.extra_eves_xy_m[0]"]);
    let shape = write("shape.toml", "[[1.0, 2.0, 3.0]]");
    assert_bad(uavsec(&["solve", &shape]), &["extra_eves_xy_m"]);
}

#[test]
fn the_baseline_point_is_reported_against_the_worst_eve() {
    use crate::cli_common::json;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("three.toml");
    std::fs::write(
        &p,
        "[geometry]\nextra_eves_xy_m = [[-100.0, 0.0], [0.0, 150.0]]\n",
    )
    .unwrap();
    let three = json(&["asr", p.to_str().unwrap(), "--json"]);
    let sc = three_eves();
    let sys = sc.system().unwrap();
    let traj = uavsec::model::baseline_trajectory(&sys);
    let s = uavsec::model::Schedule::average_powers_on(&sys, &traj).unwrap();
    let spec = EveSpec {
        radius: 0.0,
        ..sc.eve_spec()
    };
    let truth: f64 = (0..s.len())
        .map(|n| {
            let p = (s.pa()[n], s.pb()[n], s.alpha()[n]);
            (0.5 * true_worst(&sys, &spec, s.position(n), p).0 / LN_2).max(0.0)
        })
        .sum::<f64>()
        / s.len() as f64;
    let got = three["asr"].as_f64().unwrap();
    assert!((got - truth).abs() <= 1e-12, "{got} vs {truth}");
    assert!(got < json(&["asr", "--json"])["asr"].as_f64().unwrap());
}

#[test]
fn fjtdora_designs_for_the_worst_eve_with_a_monotone_ast_history() {
    use uavsec::model::fbl::design_ast;
    let sc = three_eves();
    let sys = sc.system().unwrap();
    let spec = sc.eve_spec();
    let t = targets(200.0);
    let set = uavsec::solver::BcdSettings::of_scenario(&sc)
        .unwrap()
        .with_fbl(Some(t));
    let f = solve_scheme_for(&sys, Scheme::Fjtdora, set, &spec);
    assert!(f.stop.is_converged(), "{}", f.stop.label());
    check_constraints(&sys, &f.schedule, Tolerance::default()).unwrap();
    assert!(
        f.history.windows(2).all(|h| h[1] >= h[0]),
        "{:?}",
        f.history
    );
    // The design-world AST against the placed Eves' worst, independently.
    let s = &f.schedule;
    let nom = EveSpec {
        radius: 0.0,
        ..spec.clone()
    };
    let sinrs: Vec<(f64, f64)> = (0..s.len())
        .map(|n| {
            let p = (s.pa()[n], s.pb()[n], s.alpha()[n]);
            let ls = links(&sys, &nom, s.position(n), p);
            let ge = ls.iter().map(|l| l.sinr_eve()).fold(0.0, f64::max);
            (ls[0].sinr_bob(), ge)
        })
        .collect();
    let ast = design_ast(&sinrs, &t);
    assert!(
        (f.design_ast.unwrap() - ast).abs() <= 1e-12,
        "{:?} vs {ast}",
        f.design_ast
    );
    assert!((f.history.last().unwrap() - ast).abs() <= 1e-12);
    // Against the worst of three, the three-Eve design beats JTDORA's.
    let j = solve_scheme_for(&sys, Scheme::Jtdora, set, &spec);
    assert!(
        f.design_ast.unwrap() >= j.design_ast.unwrap(),
        "{:?} {:?}",
        f.design_ast,
        j.design_ast
    );
}
