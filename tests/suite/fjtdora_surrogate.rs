//! FJTDORA's trajectory surrogate (docs/fjtdora.md, "Trajectory block"): a
//! global lower bound of the slot's short-packet objective ln 2 [R_B - R_E]^+
//! (computed independently by `model::fbl::fbl_rates` from `SlotLink`'s
//! closed forms), tight at the expansion point where the slot sends; a
//! trajectory step never lowers the true AST.

use crate::fjtdora::targets;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::LN_2;
use uavsec::model::fbl::fbl_rates;
use uavsec::model::{Point, SlotLink, System, Tolerance, check_constraints};
use uavsec::scenario::Scenario;
use uavsec::solver::schedule_design_ast;
use uavsec::test_support::solver::fbl_surrogate::fbl_trajectory_surrogate;
use uavsec::test_support::solver::trajectory::optimize_trajectory_fbl;

/// ln 2 R_s (signed, nats) at `w` from the model's closed forms.
fn true_slot(sys: &System, n: f64, w: Point, p: (f64, f64, f64)) -> f64 {
    let l = SlotLink::at(sys, w, p.0, p.1, p.2);
    LN_2 * fbl_rates(l.sinr_bob(), l.sinr_eve(), &targets(n)).secrecy
}

#[test]
fn surrogate_is_a_tight_global_lower_bound_of_the_short_packet_rate() {
    let sys = Scenario::paper().system().unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261221);
    let point = |rng: &mut Xoshiro256PlusPlus| -> Point {
        [
            rng.random_range(-300.0..300.0),
            rng.random_range(-300.0..300.0),
        ]
    };
    let samples = 10000;
    let (mut sending, mut finite, mut strict) = (0, 0, 0);
    for i in 0..samples {
        let n = [50.0, 100.0, 200.0, 1000.0, 1e4, 1e6][i % 6];
        let w0 = point(&mut rng);
        let w = if i % 3 == 0 {
            point(&mut rng)
        } else {
            let r = rng.random_range(0.0..40.0);
            let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            [w0[0] + r * phi.cos(), w0[1] + r * phi.sin()]
        };
        let pa = 10f64.powf(rng.random_range(-5.0..-1.0));
        let mut pb = 10f64.powf(rng.random_range(-5.0..-1.0));
        let mut alpha = rng.random_range(0.0..=1.0);
        match i % 7 {
            0 => pb = 0.0,
            1 => alpha = 1.0,
            2 => pb = pa,
            _ => {}
        }
        let p = (pa, pb, alpha);
        let truth = true_slot(&sys, n, w, p).max(0.0);
        let surr = fbl_trajectory_surrogate(&sys, &targets(n), p, w0, w);
        let scale = 1.0 + truth.abs();
        assert!(!surr.is_nan(), "NaN at {p:?} {w0:?} {w:?} n {n}");
        assert!(
            surr <= truth + 1e-11 * scale,
            "surrogate {surr} above truth {truth} at {p:?}, w0 {w0:?}, w {w:?}, n {n}"
        );
        let truth0 = true_slot(&sys, n, w0, p);
        let at0 = fbl_trajectory_surrogate(&sys, &targets(n), p, w0, w0);
        if truth0 > 0.0 {
            sending += 1;
            assert!(
                (at0 - truth0).abs() <= 1e-9 * (1.0 + truth0),
                "not tight at w0: {at0} vs {truth0} at {p:?}, w0 {w0:?}, n {n}"
            );
        } else {
            assert_eq!(at0, 0.0, "a silent slot is left out");
        }
        if surr.is_finite() && truth0 > 0.0 {
            finite += 1;
            if surr < truth - 1e-6 * scale {
                strict += 1;
            }
        }
    }
    eprintln!("{sending} sending expansion points, {finite} finite, {strict} strict gaps");
    assert!(sending >= 3000, "only {sending} sending expansion points");
    assert!(finite > sending * 2 / 3, "only {finite} finite surrogates");
    assert!(strict > finite / 3, "only {strict} strict gaps");
}

#[test]
fn trajectory_steps_never_lower_the_true_ast() {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    for n in [100.0, 1000.0] {
        let t = targets(n);
        let mut s = uavsec::solver::Scheme::Fjtdora.initial_schedule(&sys);
        let mut ast = schedule_design_ast(&sys, &s, &t);
        for _ in 0..4 {
            let step = optimize_trajectory_fbl(&sys, &s, &t);
            assert!(
                !matches!(
                    step.status,
                    uavsec::test_support::solver::trajectory::TrajectoryStatus::Failed(_)
                ),
                "{:?}",
                step.status
            );
            s = s.with_trajectory(&step.trajectory).unwrap();
            check_constraints(&sys, &s, Tolerance::default()).unwrap();
            let next = schedule_design_ast(&sys, &s, &t);
            assert!(next >= ast - 1e-12, "n {n}: AST {ast} -> {next}");
            ast = next;
        }
    }
}
