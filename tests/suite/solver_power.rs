//! (P2) against a clarabel solve of the same convex program, its surrogate
//! against the true rate; (P3) against its KKT conditions.

use crate::common;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    SupportedConeT::{ExponentialConeT, NonnegativeConeT, SecondOrderConeT},
};
use common::system_at;
use rand::prelude::*;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::{Budget, Schedule, SlotLink, System, baseline_trajectory};
use uavsec::test_support::solver::power_alice::{
    alice_power_coefficients, alice_power_surrogate, eve_term_slope, optimize_alice_power,
};
use uavsec::test_support::solver::power_bob::{
    bob_marginal_rate, bob_power_coefficients, optimize_bob_power,
};

/// `sys` with the average powers Pa_bar, Pb_bar (W) replaced.
fn with_averages(sys: &System, pa_bar: f64, pb_bar: f64) -> System {
    let b = sys.budget();
    let mut spec = sys.spec();
    spec.budget = Budget::new(pa_bar, b.pa_hat(), pb_bar, b.pb_hat()).unwrap();
    System::new(spec).unwrap()
}

/// A schedule on the baseline with random powers and splits inside the box.
fn random_schedule(sys: &System, rng: &mut impl Rng) -> Schedule {
    let traj = baseline_trajectory(sys);
    let s = Schedule::try_constant(&traj, 0.0, 0.0, 0.5).unwrap();
    let b = sys.budget();
    let (x, y, mut pa, mut pb, mut alpha) = s.into_parts();
    for n in 0..x.len() {
        pa[n] = rng.random::<f64>() * b.pa_hat();
        pb[n] = rng.random::<f64>() * b.pb_hat();
        // One slot in five without AN (alpha = 1: the linear KKT branch).
        alpha[n] = if n % 5 == 0 {
            1.0
        } else {
            rng.random_range(0.05..0.95)
        };
    }
    Schedule::new(x, y, pa, pb, alpha).unwrap()
}

/// (P2) as a conic program: max sum_n ln((A + B x)/(A + D x)) - A_n x over the box and C5,
/// with x = Pa_hat * xi, (A + Bx)/(A + Dx) = B/D - A (B - D) / (D (A + D x)).
fn p2_by_clarabel(sys: &System, s: &Schedule) -> (Vec<f64>, SolverStatus) {
    let n = s.len();
    let hat = sys.budget().pa_hat();
    // Variables: xi (n), t (n), q (n).
    let (xi, t, q) = (|k: usize| k, |k: usize| n + k, |k: usize| 2 * n + k);
    let mut obj = vec![0.0; 3 * n];
    let (mut ri, mut ci, mut vi, mut b) = (vec![], vec![], vec![], vec![]);
    let mut row = 0;
    let put = |r: usize,
               c: usize,
               v: f64,
               ri: &mut Vec<usize>,
               ci: &mut Vec<usize>,
               vi: &mut Vec<f64>| {
        ri.push(r);
        ci.push(c);
        vi.push(v);
    };
    let mut cones: Vec<SupportedConeT<f64>> = vec![];
    // Box and C5: 2n + 1 nonnegative rows.
    for k in 0..n {
        put(row, xi(k), -1.0, &mut ri, &mut ci, &mut vi);
        b.push(0.0);
        row += 1;
        put(row, xi(k), 1.0, &mut ri, &mut ci, &mut vi);
        b.push(1.0);
        row += 1;
    }
    for k in 0..n {
        put(row, xi(k), 1.0, &mut ri, &mut ci, &mut vi);
    }
    b.push(n as f64 * sys.budget().pa_bar() / hat);
    row += 1;
    cones.push(NonnegativeConeT(2 * n + 1));
    for k in 0..n {
        let l = s.link(sys, k);
        let [a, bb, d] = alice_power_coefficients(l.pb(), l.alpha(), l.h_ab());
        let (bb, d) = (bb * hat, d * hat);
        obj[t(k)] = -1.0;
        obj[xi(k)] = eve_term_slope(l.pa(), l.alpha(), l.h_ae()) * hat;
        // SOC: (q + A + D xi, 2, q - A - D xi), i.e. q (A + D xi) >= 1.
        put(row, q(k), -1.0, &mut ri, &mut ci, &mut vi);
        put(row, xi(k), -d, &mut ri, &mut ci, &mut vi);
        b.push(a);
        b.push(2.0);
        put(row + 2, q(k), -1.0, &mut ri, &mut ci, &mut vi);
        put(row + 2, xi(k), d, &mut ri, &mut ci, &mut vi);
        b.push(-a);
        row += 3;
        cones.push(SecondOrderConeT(3));
        // Exp cone: (t, 1, B/D - A (B - D)/D q); at alpha = 1 (D = 0) directly
        // (t, 1, 1 + (B/A) xi), and q only satisfies its (then idle) cone.
        put(row, t(k), -1.0, &mut ri, &mut ci, &mut vi);
        b.push(0.0);
        b.push(1.0);
        if d > 0.0 {
            put(row + 2, q(k), a * (bb - d) / d, &mut ri, &mut ci, &mut vi);
            b.push(bb / d);
        } else {
            put(row + 2, xi(k), -bb / a, &mut ri, &mut ci, &mut vi);
            b.push(1.0);
        }
        row += 3;
        cones.push(ExponentialConeT());
    }
    let amat = CscMatrix::new_from_triplets(row, 3 * n, ri, ci, vi);
    let p = CscMatrix::zeros((3 * n, 3 * n));
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &obj, &amat, &b, &cones, settings).unwrap();
    solver.solve();
    let x = solver.solution.x[..n].iter().map(|v| v * hat).collect();
    (x, solver.solution.status)
}

fn p2_objective(sys: &System, s: &Schedule, pa: &[f64]) -> f64 {
    (0..s.len())
        .map(|k| alice_power_surrogate(&s.link(sys, k), s.pa()[k], pa[k]))
        .sum()
}

#[test]
fn alice_power_matches_clarabel() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    for (t, reps) in [(100.0, 2), (120.0, 3), (160.0, 2)] {
        let sys = system_at(t);
        for _ in 0..reps {
            let s = random_schedule(&sys, &mut rng);
            let ours = optimize_alice_power(&sys, &s).expect("multiplier bracketed");
            let (cl, status) = p2_by_clarabel(&sys, &s);
            assert!(
                matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved),
                "{status:?}"
            );
            let (fo, fc) = (
                p2_objective(&sys, &s, &ours.power),
                p2_objective(&sys, &s, &cl),
            );
            // Exact KKT solution is at least as good as the interior-point one, and close.
            assert!(
                fo >= fc - 1e-7 * fc.abs().max(1.0),
                "ours {fo} clarabel {fc}"
            );
            assert!(
                (fo - fc).abs() <= 1e-6 * fc.abs().max(1.0),
                "ours {fo} clarabel {fc}"
            );
            let hat = sys.budget().pa_hat();
            for (k, (o, c)) in ours.power.iter().zip(&cl).enumerate() {
                assert!((o - c).abs() < 1e-4 * hat, "slot {k}: {o} vs {c}");
            }
            let mean = ours.power.iter().sum::<f64>() / s.len() as f64;
            assert!(mean <= sys.budget().pa_bar() * (1.0 + 1e-12));
        }
    }
}

#[test]
fn alice_surrogate_is_a_tight_global_lower_bound() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(22);
    for _ in 0..5000 {
        let h = |r: &mut Xoshiro256PlusPlus| 1e8 / (1e4 + r.random::<f64>() * 2e5);
        let link = SlotLink::new(
            0.0,
            rng.random::<f64>() * 4e-3,
            if rng.random::<f64>() < 0.1 {
                1.0
            } else {
                rng.random()
            },
            h(&mut rng),
            h(&mut rng),
        )
        .unwrap();
        let (pa0, pa) = (rng.random::<f64>() * 4e-3, rng.random::<f64>() * 4e-3);
        let truth = |p: f64| {
            let l = SlotLink::new(p, link.pb(), link.alpha(), link.h_ab(), link.h_ae()).unwrap();
            l.one_plus_sinr_bob().ln() - l.one_plus_sinr_eve().ln()
        };
        let sur = alice_power_surrogate(&link, pa0, pa);
        assert!(sur <= truth(pa) + 1e-12, "{sur} > {}", truth(pa));
        assert!(
            (alice_power_surrogate(&link, pa0, pa0) - truth(pa0)).abs()
                <= 1e-9 * truth(pa0).abs().max(1e-3)
        );
    }
}

#[test]
fn bob_power_satisfies_kkt() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(23);
    for t in [100.0, 120.0, 140.0] {
        let sys = system_at(t);
        for _ in 0..3 {
            let s = random_schedule(&sys, &mut rng);
            let alloc = optimize_bob_power(&sys, &s).expect("multiplier bracketed");
            let (mu, hat) = (alloc.multiplier, sys.budget().pb_hat());
            let n = s.len();
            let mean = alloc.power.iter().sum::<f64>() / n as f64;
            assert!(mean <= sys.budget().pb_bar() * (1.0 + 1e-12));
            if mu > 0.0 {
                assert!(
                    (mean - sys.budget().pb_bar()).abs() <= 1e-9 * sys.budget().pb_bar(),
                    "C7 not tight with mu > 0"
                );
            }
            for k in 0..n {
                let l = s.link(&sys, k);
                let c = bob_power_coefficients(l.pa(), l.alpha(), l.h_ab());
                let x = alloc.power[k];
                let g = bob_marginal_rate(c, x);
                assert!((0.0..=hat).contains(&x));
                if x <= 0.0 {
                    assert!(
                        g <= mu * (1.0 + 1e-6),
                        "slot {k}: x=0 but marginal {g} > mu {mu}"
                    );
                } else if x >= hat {
                    assert!(
                        g >= mu * (1.0 - 1e-6),
                        "slot {k}: x=hat but marginal {g} < mu {mu}"
                    );
                } else {
                    assert!(
                        (g - mu).abs() <= 1e-6 * mu,
                        "slot {k}: marginal {g} vs mu {mu}"
                    );
                }
            }
            // The KKT point beats random feasible perturbations (concavity sanity check).
            let rate = |pb: &[f64]| -> f64 {
                (0..n)
                    .map(|k| {
                        let l = s.link(&sys, k);
                        let l =
                            SlotLink::new(l.pa(), pb[k], l.alpha(), l.h_ab(), l.h_ae()).unwrap();
                        l.one_plus_sinr_bob().ln()
                    })
                    .sum()
            };
            let best = rate(&alloc.power);
            for _ in 0..50 {
                let mut p = alloc.power.clone();
                let (i, j) = (rng.random_range(0..n), rng.random_range(0..n));
                let d = (rng.random::<f64>() * 1e-4).min(p[i]).min(hat - p[j]);
                p[i] -= d;
                p[j] += d;
                assert!(rate(&p) <= best + 1e-12);
            }
        }
    }
}

#[test]
fn degenerate_budgets_and_splits() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(24);
    let mut sys = system_at(120.0);
    let (x, y, pa0, pb0, mut alpha) = random_schedule(&sys, &mut rng).into_parts();
    // alpha = 0 in a slot: Alice's power buys nothing there, so P2 gives it none.
    alpha[3] = 0.0;
    alpha[50] = 0.0;
    let s = Schedule::new(
        x.clone(),
        y.clone(),
        pa0.clone(),
        pb0.clone(),
        alpha.clone(),
    )
    .unwrap();
    let pa = optimize_alice_power(&sys, &s)
        .expect("multiplier bracketed")
        .power;
    assert_eq!((pa[3], pa[50]), (0.0, 0.0));
    assert!(pa.iter().all(|p| p.is_finite() && *p >= 0.0));
    // alpha in {0, 1} in a slot: Pb has no effect there (K = 0), so P3 gives it none.
    alpha[7] = 1.0;
    let s = Schedule::new(x, y, pa0, pb0, alpha).unwrap();
    let pb = optimize_bob_power(&sys, &s).expect("multiplier bracketed");
    assert_eq!((pb.power[3], pb.power[7], pb.power[50]), (0.0, 0.0, 0.0));
    // No AN budget at all: every Pb is exactly 0.
    sys = with_averages(&sys, sys.budget().pa_bar(), 0.0);
    let pb = optimize_bob_power(&sys, &s).expect("multiplier bracketed");
    assert!(pb.power.iter().all(|&p| p == 0.0));
    // No power for Alice: every Pa is exactly 0.
    sys = with_averages(&sys, 0.0, sys.budget().pb_bar());
    assert!(
        optimize_alice_power(&sys, &s)
            .expect("multiplier bracketed")
            .power
            .iter()
            .all(|&p| p == 0.0)
    );
}
