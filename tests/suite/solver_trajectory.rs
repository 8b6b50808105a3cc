//! Tests of the trajectory subproblem: the surrogate is a global lower bound of
//! the true per-slot rate (computed independently from `SlotLink`), tight at
//! the expansion point; a solve is feasible and never lowers the true rate sum.

use crate::common;
use common::system_at;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::{
    Budget, Point, Schedule, SlotLink, System, Tolerance, baseline_trajectory, check_constraints,
    distance, minimum_duration,
};
use uavsec::scenario::Scenario;
use uavsec::test_support::solver::trajectory::{
    TrajectoryStatus, TrajectoryStep, optimize_trajectory, trajectory_surrogate,
};

/// The true per-slot objective ln(1+gamma_B) - ln(1+gamma_E) (nats) and its scale
/// |ln(1+gamma_B)| + |ln(1+gamma_E)|, from the model's closed forms.
fn true_slot(sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> (f64, f64) {
    let link = SlotLink::at(sys, w, pa, pb, alpha);
    let bob = link.one_plus_sinr_bob().ln();
    let eve = link.one_plus_sinr_eve().ln();
    (bob - eve, bob.abs() + eve.abs())
}

fn true_sum(sys: &System, sched: &Schedule, traj: &[Point]) -> f64 {
    traj.iter()
        .enumerate()
        .map(|(k, &w)| true_slot(sys, w, sched.pa()[k], sched.pb()[k], sched.alpha()[k]).0)
        .sum()
}

/// The surrogate of `params` around `w0` at `w`: not NaN, at most the true
/// rate at `w`, and the true rate at `w0` itself. Returns (surrogate, truth,
/// scale) at `w`.
fn check_surrogate(sys: &System, params: (f64, f64, f64), w0: Point, w: Point) -> (f64, f64, f64) {
    let (pa, pb, alpha) = params;
    let (truth, scale) = true_slot(sys, w, pa, pb, alpha);
    let surr = trajectory_surrogate(sys, params, w0, w);
    assert!(!surr.is_nan(), "NaN surrogate at {params:?} {w0:?} {w:?}");
    assert!(
        surr <= truth + 1e-12 * scale + 1e-15,
        "surrogate {surr} above truth {truth} at {params:?}, w0 {w0:?}, w {w:?}"
    );
    let (truth0, scale0) = true_slot(sys, w0, pa, pb, alpha);
    let at0 = trajectory_surrogate(sys, params, w0, w0);
    assert!(
        (at0 - truth0).abs() <= 1e-9 * scale0 + 1e-15,
        "not tight at w0: {at0} vs {truth0} at {params:?}, w0 {w0:?}"
    );
    (surr, truth, scale)
}

#[test]
fn surrogate_is_a_tight_global_lower_bound() {
    let sys = system_at(120.0);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20240611);
    let box_point = |rng: &mut Xoshiro256PlusPlus| -> Point {
        [
            rng.random_range(-300.0..300.0),
            rng.random_range(-300.0..300.0),
        ]
    };
    let (mut finite, mut strict) = (0, 0);
    let samples = 3000;
    for i in 0..samples {
        let w0 = box_point(&mut rng);
        let w = if i % 3 == 0 {
            box_point(&mut rng)
        } else {
            let r = rng.random_range(0.0..40.0);
            let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            [w0[0] + r * phi.cos(), w0[1] + r * phi.sin()]
        };
        let mut pa = rng.random_range(0.0..4e-3);
        let mut pb = rng.random_range(0.0..4e-3);
        let mut alpha = rng.random_range(0.0..=1.0);
        match i % 10 {
            0 => pb = 0.0,
            1 => alpha = 1.0,
            2 => {
                pb = 0.0;
                alpha = 1.0;
            }
            3 if i % 20 == 3 => pa = 0.0,
            4 if i % 20 == 4 => alpha = 0.0,
            5 => pb = pa,
            _ => {}
        }
        let (surr, truth, scale) = check_surrogate(&sys, (pa, pb, alpha), w0, w);
        if surr.is_finite() {
            finite += 1;
            if surr < truth - 1e-6 * scale {
                strict += 1;
            }
        }
    }
    // The bound is informative: finite for most points, and not trivially equal.
    assert!(finite > samples * 2 / 3, "only {finite} finite surrogates");
    assert!(strict > samples / 3, "only {strict} strict gaps");
}

#[test]
fn surrogate_matches_the_truth_to_first_order() {
    // Tangency: the gap is O(|w - w0|^2).
    let sys = system_at(120.0);
    let w0 = [40.0, 60.0];
    let params = (1e-3, 0.7e-3, 0.6);
    let gap = |h: f64| {
        let w = [w0[0] + 0.6 * h, w0[1] - 0.8 * h];
        true_slot(&sys, w, params.0, params.1, params.2).0
            - trajectory_surrogate(&sys, params, w0, w)
    };
    let (g1, g2) = (gap(1.0), gap(0.5));
    assert!(g1 > 0.0 && g2 > 0.0);
    let ratio = g1 / g2;
    assert!(
        (3.0..5.0).contains(&ratio),
        "gap ratio {ratio} (expected ~4)"
    );
}

/// Solve once from `traj` with constant powers and check feasibility,
/// monotonicity and finiteness; returns the step and the true sums (before, after).
fn solve_and_check(
    sys: &System,
    traj: &[Point],
    pa: f64,
    pb: f64,
    alpha: f64,
) -> (TrajectoryStep, f64, f64) {
    let sched = Schedule::try_constant(traj, pa, pb, alpha).unwrap();
    let step = optimize_trajectory(sys, &sched);
    assert_eq!(step.trajectory.len(), sys.slots());
    assert!(
        step.trajectory
            .iter()
            .all(|w| w[0].is_finite() && w[1].is_finite())
    );
    assert!(!step.surrogate_value.is_nan());
    let new = sched.with_trajectory(&step.trajectory).unwrap();
    check_constraints(sys, &new, Tolerance::default()).expect("feasible trajectory");
    let before = true_sum(sys, &sched, traj);
    let after = true_sum(sys, &sched, &step.trajectory);
    let tol = 1e-12 * before.abs().max(1.0);
    assert!(
        step.surrogate_value >= before - tol,
        "surrogate {} below the true value at w0 {before}",
        step.surrogate_value
    );
    assert!(
        step.surrogate_value <= after + tol,
        "surrogate {} above the true value {after} at the solution",
        step.surrogate_value
    );
    assert!(after >= before - tol, "true sum fell: {before} -> {after}");
    (step, before, after)
}

#[test]
fn table1_anera_step_improves() {
    let sys = system_at(120.0);
    let w0 = baseline_trajectory(&sys);
    let (step, before, after) = solve_and_check(&sys, &w0, 0.5e-3, 0.5e-3, 0.5);
    assert_eq!(step.status, TrajectoryStatus::Solved);
    assert!(step.clarabel_iterations > 0);
    assert!(
        after > before + 1e-3,
        "no real improvement: {before} -> {after}"
    );
}

#[test]
fn repeated_steps_are_monotone() {
    let sys = system_at(120.0);
    let mut traj = baseline_trajectory(&sys);
    let mut last = f64::NEG_INFINITY;
    for _ in 0..6 {
        let (step, before, after) = solve_and_check(&sys, &traj, 0.5e-3, 0.5e-3, 0.5);
        assert_eq!(step.status, TrajectoryStatus::Solved);
        assert!(before >= last - 1e-12 * before.abs());
        last = after;
        traj = step.trajectory;
    }
}

#[test]
fn other_durations_and_tdpc_inputs() {
    /// `sys` with Alice's average power Pa_bar raised to P_ave.
    fn with_pa_bar_p_ave(sys: &System) -> System {
        let b = sys.budget();
        let mut spec = sys.spec();
        spec.budget = Budget::new(sys.p_ave(), b.pa_hat(), b.pb_bar(), b.pb_hat()).unwrap();
        System::new(spec).unwrap()
    }

    for t in [100.0, 103.0, 110.0, 140.0, 160.0] {
        // TDPC: Alice may spend the whole average power (model.md, "Benchmarks").
        let sys = with_pa_bar_p_ave(&system_at(t));
        let w0 = baseline_trajectory(&sys);
        for (pa, pb, alpha) in [(0.5e-3, 0.5e-3, 0.5), (1e-3, 0.0, 1.0)] {
            let (step, before, after) = solve_and_check(&sys, &w0, pa, pb, alpha);
            assert_eq!(
                step.status,
                TrajectoryStatus::Solved,
                "T = {t}, {pa} {pb} {alpha}"
            );
            assert!(
                after > before,
                "T = {t}: no improvement {before} -> {after}"
            );
        }
    }
    let sys = with_pa_bar_p_ave(&system_at(120.0));
    let w0 = baseline_trajectory(&sys);
    let (step, _, _) = solve_and_check(&sys, &w0, 1e-3, 0.0, 1.0);
    assert_eq!(step.status, TrajectoryStatus::Solved);
}

fn off_line(sys: &System, w: Point) -> f64 {
    let (a, b) = (sys.start(), sys.end());
    let l = distance(a, b);
    ((b[0] - a[0]) * (w[1] - a[1]) - (b[1] - a[1]) * (w[0] - a[0])).abs() / l
}

#[test]
fn minimum_time_stays_on_the_line() {
    let base = system_at(120.0);
    let t_min = minimum_duration(base.start(), base.end(), base.slots(), base.speed());
    assert!((t_min - 99.0099).abs() < 1e-4);
    // At T_min the feasible set is the line (up to tolerance); just above it
    // the set has an interior and a real (tiny) solve runs.
    for (t, max_dev) in [(t_min, 1e-3), (t_min * (1.0 + 1e-6), 1.0)] {
        let sys = system_at(t);
        let w0 = baseline_trajectory(&sys);
        let (step, _, _) = solve_and_check(&sys, &w0, 0.5e-3, 0.5e-3, 0.5);
        assert!(
            !matches!(step.status, TrajectoryStatus::Failed(_)),
            "T = {t}: {:?}",
            step.status
        );
        let dev = step
            .trajectory
            .iter()
            .map(|&w| off_line(&sys, w))
            .fold(0.0, f64::max);
        assert!(dev < max_dev, "T = {t}: left the straight line by {dev} m");
    }
}

#[test]
fn zero_alice_power_is_a_no_op() {
    let sys = system_at(120.0);
    let w0 = baseline_trajectory(&sys);
    let sched = Schedule::try_constant(&w0, 0.0, 1e-3, 0.5).unwrap();
    let step = optimize_trajectory(&sys, &sched);
    assert!(matches!(
        step.status,
        TrajectoryStatus::Solved | TrajectoryStatus::Failed(_)
    ));
    assert_eq!(step.trajectory, w0);
    assert_eq!(step.surrogate_value, 0.0);
}

// A NaN in the schedule cannot pass `Schedule::new`: the invalid-input case
// of `optimize_trajectory` is a unit test in src/solver/trajectory.rs.

#[test]
fn surrogate_is_a_tight_global_lower_bound_at_high_snr() {
    // gamma0 = 150 dB: peak SNRs up to the pinned 1e15 at Pa = 1e4 W, so most
    // samples use the linearised Eve form (sigma0 < 0.1), some the exact one.
    let mut sc = Scenario::paper();
    sc.channel.gamma0_db = 150.0;
    let sys = sc.system().expect("valid scenario");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
    for i in 0..3000 {
        let w0: Point = [
            rng.random_range(-300.0..300.0),
            rng.random_range(-300.0..300.0),
        ];
        let r = rng.random_range(0.0..60.0);
        let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let w = [w0[0] + r * phi.cos(), w0[1] + r * phi.sin()];
        let pa = 10f64.powf(rng.random_range(-12.0..4.0));
        let pb = if i % 4 == 0 {
            0.0
        } else {
            10f64.powf(rng.random_range(-12.0..4.0))
        };
        let alpha = if i % 5 == 0 {
            1.0
        } else {
            rng.random_range(0.0..=1.0)
        };
        check_surrogate(&sys, (pa, pb, alpha), w0, w);
    }
}

/// docs/solver.md, "reuse of the factorisation set-up": a BCD run reuses its
/// clarabel solver between trajectory steps; a cloned `Bcd` starts with an
/// empty cache and so builds every solver afresh. Both must take the same
/// iterates, bit for bit (deterministic: no tolerance involved).
#[test]
fn reused_clarabel_setup_gives_the_same_iterates_as_a_new_solver() {
    use uavsec::solver::{Bcd, BcdSettings, Scheme};
    for (eve, t) in [([100.0, 0.0], 120.0), ([10.0, 10.0], 140.0)] {
        let mut sc = Scenario::paper();
        sc.geometry.eve_xy_m = eve;
        sc.mobility.duration_s = t;
        let sys = sc.system().expect("valid scenario");
        let settings: BcdSettings = (&sc.solver).try_into().unwrap();
        for scheme in [Scheme::Jtdora, Scheme::Tdpc, Scheme::Antd] {
            let mut cached = Bcd::init(
                &sys,
                scheme,
                settings,
                scheme.eve_model(&uavsec::model::eve::EveSpec::single(&sys, 0.0)),
            );
            for k in 0..8 {
                let mut fresh = cached.clone();
                cached.next_iter();
                fresh.next_iter();
                assert_eq!(
                    cached.schedule(),
                    fresh.schedule(),
                    "{scheme} {eve:?} iteration {k}"
                );
                assert_eq!(
                    cached.history(),
                    fresh.history(),
                    "{scheme} {eve:?} iteration {k}"
                );
            }
        }
    }
}
