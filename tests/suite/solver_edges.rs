//! Issue 8, "Solver": no silent failure at high SNR or at the corners of the
//! pinned input box, a typed stop reason when a step fails, and no hang in the
//! multiplier search whatever the gains.

use crate::common;
use common::solve;
use uavsec::model::{Tolerance, check_constraints};
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, Solution, StopReason, solve_scheme, solve_scheme_at};
use uavsec::test_support::solver::multiplier::allocate_average_power;

/// The checks every returned solution must pass: finite, C1-C8, true ASR,
/// non-decreasing history, and a stop reason that vouches for the point.
fn assert_sound(what: &str, sys: &uavsec::model::System, sol: &Solution) {
    assert_sound_at(what, sys, sol, 0.0)
}

/// [`assert_sound`] with the ASR against the scheme's Eve model for radius `r`.
fn assert_sound_at(what: &str, sys: &uavsec::model::System, sol: &Solution, r: f64) {
    let ssys = sol.scheme.system(sys);
    assert!(
        sol.schedule.is_finite() && sol.asr.is_finite(),
        "{what}: non-finite"
    );
    check_constraints(&ssys, &sol.schedule, Tolerance::default())
        .unwrap_or_else(|v| panic!("{what}: {v}"));
    let eve = sol
        .scheme
        .eve_model(&uavsec::model::eve::EveSpec::single(sys, r));
    assert_eq!(sol.asr, eve.asr(&sol.schedule, &ssys), "{what}");
    assert!(
        sol.asr_worst_case.is_finite() && sol.asr_ideal.is_finite(),
        "{what}"
    );
    assert!(sol.history.windows(2).all(|w| w[1] >= w[0]), "{what}");
    assert_eq!(
        sol.stats.trajectory_failures, 0,
        "{what}: {:?}",
        sol.stats.last_failure
    );
    assert_eq!(
        sol.stats.power_failures, 0,
        "{what}: {:?}",
        sol.stats.last_failure
    );
    assert!(
        sol.stop.is_converged() || matches!(sol.stop, StopReason::Degenerate(_)),
        "{what}: {}",
        sol.stop.label()
    );
}

#[test]
fn tdpc_asr_non_decreasing_in_power() {
    // The feasible set grows with P_ave, so a converged TDPC cannot fall.
    let mut prev = 0.0;
    for k in 0..=20 {
        let p = -10.0 + 2.5 * k as f64;
        let mut sc = Scenario::paper();
        sc.power.p_ave_dbm = p;
        let (sys, sol) = solve(&sc, Scheme::Tdpc);
        assert_sound(&format!("TDPC at {p} dBm"), &sys, &sol);
        // 1e-4 relative: the stopping tolerance of two converged runs.
        assert!(
            sol.asr >= prev * (1.0 - 1e-4),
            "TDPC {p} dBm: {} < {prev}",
            sol.asr
        );
        prev = sol.asr;
    }
}

#[test]
fn no_trajectory_failure_at_high_power() {
    for p in [30.0, 60.0] {
        for t in [100.0, 120.0, 160.0] {
            let mut sc = Scenario::paper();
            sc.power.p_ave_dbm = p;
            sc.mobility.duration_s = t;
            for scheme in Scheme::ALL {
                let (sys, sol) = solve(&sc, scheme);
                assert_sound(&format!("{scheme} at {p} dBm, T = {t}"), &sys, &sol);
            }
        }
    }
}

/// Corners of the pinned box (peak SNRs up to 150 dB, heights 1 and 1e4 m,
/// coordinates 1e5 m, speeds 0.1 and 200 m/s, eta 2+ and 10).
fn corners() -> Vec<(&'static str, Scenario)> {
    let mut out = Vec::new();
    let base = || {
        let mut sc = Scenario::paper();
        sc.mobility.slots = 40;
        sc
    };
    let mut sc = base();
    // Peak SNR max(Pa_hat, Pb_hat) gamma0 / H^2 = 1e15 exactly.
    sc.geometry.height_m = 1.0;
    sc.channel.gamma0_db = 150.0;
    sc.power.p_ave_dbm = 10.0 * (0.25f64 * 1e3).log10();
    out.push(("H = 1 m, 150 dB peak SNR", sc));
    let mut sc = base();
    sc.geometry.height_m = 1e4;
    sc.channel.gamma0_db = 150.0;
    sc.power.p_ave_dbm = 60.0;
    sc.channel.eta = 10.0;
    out.push(("H = 1e4 m, 60 dBm, 150 dB", sc));
    let mut sc = base();
    sc.power.p_ave_dbm = -100.0;
    sc.channel.gamma0_db = 0.0;
    out.push(("-100 dBm, 0 dB", sc));
    let mut sc = base();
    sc.power.p_ave_dbm = 60.0;
    sc.power.peak_to_average = 1000.0;
    sc.channel.gamma0_db = 100.0;
    out.push(("60 dBm, peak/ave 1000, 100 dB", sc));
    let mut sc = base();
    sc.power.peak_to_average = 1.0 + 1e-9;
    sc.channel.eta = 2.0 + 1e-9;
    out.push(("peak/ave 1+, eta 2+", sc));
    let mut sc = base();
    sc.geometry.start_xy_m = [-1e5, 1e5];
    sc.geometry.end_xy_m = [1e5, -1e5];
    sc.geometry.bob_xy_m = [1e5, 1e5];
    sc.geometry.eve_xy_m = [-1e5, -1e5];
    sc.mobility.speed_mps = 200.0;
    sc.mobility.duration_s = 2000.0;
    sc.power.p_ave_dbm = 60.0;
    sc.channel.gamma0_db = 150.0;
    out.push(("coordinates 1e5 m, 200 m/s", sc));
    let mut sc = base();
    sc.geometry.height_m = 1.0;
    sc.geometry.start_xy_m = [0.5, 2.0];
    sc.geometry.end_xy_m = [0.5, -2.0];
    sc.geometry.eve_xy_m = [1.0, 0.0];
    sc.mobility.speed_mps = 0.1;
    sc.mobility.duration_s = 60.0;
    sc.channel.gamma0_db = 150.0;
    sc.power.p_ave_dbm = 10.0 * (0.25f64 * 1e3).log10();
    out.push(("H = 1 m, 0.1 m/s, Eve 1 m from Bob, 150 dB", sc));
    out
}

#[test]
fn every_scheme_sound_at_the_corners_of_the_pinned_box() {
    for (what, sc) in corners() {
        for scheme in Scheme::ALL {
            let (sys, sol) = solve(&sc, scheme);
            assert_sound(&format!("{scheme}, {what}"), &sys, &sol);
        }
    }
}

#[test]
fn robust_schemes_sound_at_the_corners_of_the_pinned_box() {
    // Disks from 1 m to one covering the whole box (Eve under the UAV everywhere).
    for (what, sc) in corners() {
        let sys = sc.system().unwrap();
        for r in [1.0, 50.0, 1e6] {
            for scheme in Scheme::ROBUST {
                let sol = solve_scheme_at(&sys, scheme, (&sc.solver).try_into().unwrap(), r);
                assert_sound_at(&format!("{scheme}, r = {r} m, {what}"), &sys, &sol, r);
            }
        }
    }
}

#[test]
fn multiplier_search_returns_a_typed_failure_instead_of_hanging() {
    // Responses that never fall below the peak (overflowed gains): the bracket
    // cannot be closed; the search must give up, not double forever.
    let r = allocate_average_power(10, 1.0, 4.0, f64::INFINITY, |_, _| f64::INFINITY);
    let e = r.expect_err("cannot bracket");
    assert!(e.to_string().contains("not bracketed"), "{e}");
    let r = allocate_average_power(10, 1.0, 4.0, 1.0, |_, _| f64::NAN);
    assert!(r.is_ok(), "NaN responses count as 0");
}

#[test]
fn tiny_height_does_not_hang() {
    // Outside the pinned range (heights below 1 m are rejected by the scenario
    // checks), but the solver itself must still return.
    for h in [1e-50, 1e-60, 1e-70] {
        let mut sc = Scenario::paper();
        sc.geometry.height_m = h;
        sc.mobility.slots = 20;
        let Ok(sys) = sc.system() else { continue };
        for scheme in Scheme::ALL {
            let sol = solve_scheme(&sys, scheme, (&sc.solver).try_into().unwrap());
            assert!(sol.schedule.is_finite(), "{scheme} at H = {h}");
        }
    }
}

#[test]
fn a_failed_step_is_never_reported_as_converged() {
    let t = StopReason::TrajectoryFailed {
        iteration: 3,
        reason: "clarabel: InsufficientProgress".into(),
    };
    assert!(!t.is_converged());
    assert_eq!(
        t.label(),
        "trajectory-failed at iteration 3: clarabel: InsufficientProgress"
    );
    let p = StopReason::PowerFailed {
        iteration: 1,
        reason: "power multiplier not bracketed".into(),
    };
    assert!(!p.is_converged() && p.label().starts_with("power-failed"));
    assert!(!StopReason::MaxIterations.is_converged());
    assert!(StopReason::Converged.is_converged());
}
