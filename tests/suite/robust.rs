//! The robust design (docs/robust-eve.md): the worst-case Eve's trajectory
//! surrogate is a global lower bound of the true worst-case rate, RJTDORA is
//! feasible, monotone and never worse than JTDORA in the worst case, and it
//! reduces to JTDORA bit for bit at r = 0.

use crate::common;
use common::{paper_at, system_at};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::eve::WorstCaseDisk;
use uavsec::model::eve_region::{link_with_eve_at, worst_case_asr, worst_case_eve_position};
use uavsec::model::{Point, System, Tolerance, check_constraints};
use uavsec::solver::{Scheme, StopReason, solve_scheme, solve_scheme_at};
use uavsec::test_support::solver::trajectory::trajectory_surrogate_against;

/// True worst-case per-slot objective (nats) and its scale, by placing Eve at
/// the disk's nearest point to the UAV (not through `worst_case_eve_gain`).
fn true_worst_slot(sys: &System, w: Point, p: (f64, f64, f64), r: f64) -> (f64, f64) {
    let e = worst_case_eve_position(w, sys.eve(), r);
    let link = link_with_eve_at(sys, w, p.0, p.1, p.2, e);
    let bob = link.one_plus_sinr_bob().ln();
    let eve = link.one_plus_sinr_eve().ln();
    (bob - eve, bob.abs() + eve.abs())
}

#[test]
fn worst_case_surrogate_is_a_tight_global_lower_bound() {
    let sys = system_at(120.0);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261214);
    let (mut finite, mut strict, samples) = (0, 0, 4000);
    for i in 0..samples {
        let r = [10.0, 25.0, 50.0, 300.0][i % 4] * rng.random_range(0.5..1.5);
        let model = WorstCaseDisk::new(r);
        let pt = |rng: &mut Xoshiro256PlusPlus| -> Point {
            [
                rng.random_range(-300.0..400.0),
                rng.random_range(-300.0..300.0),
            ]
        };
        // Expansion points inside, on and outside the disk.
        let w0 = match i % 5 {
            0 => {
                let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                [sys.eve()[0] + r * phi.cos(), sys.eve()[1] + r * phi.sin()]
            }
            1 => [sys.eve()[0] + 0.3 * r, sys.eve()[1]],
            _ => pt(&mut rng),
        };
        let w = if i % 3 == 0 {
            pt(&mut rng)
        } else {
            let d = rng.random_range(0.0..40.0);
            let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            [w0[0] + d * phi.cos(), w0[1] + d * phi.sin()]
        };
        let pa = rng.random_range(0.0..4e-3);
        let pb = if i % 7 == 0 {
            0.0
        } else {
            rng.random_range(0.0..4e-3)
        };
        let alpha = if i % 11 == 0 {
            1.0
        } else {
            rng.random_range(0.0..=1.0)
        };
        let p = (pa, pb, alpha);
        let (truth, scale) = true_worst_slot(&sys, w, p, r);
        let surr = trajectory_surrogate_against(&sys, &model, p, w0, w);
        assert!(
            !surr.is_nan(),
            "NaN surrogate at r {r}, {p:?}, {w0:?}, {w:?}"
        );
        assert!(
            surr <= truth + 1e-12 * scale + 1e-15,
            "surrogate {surr} above worst-case truth {truth} at r {r}, {p:?}, w0 {w0:?}, w {w:?}"
        );
        let (truth0, scale0) = true_worst_slot(&sys, w0, p, r);
        let at0 = trajectory_surrogate_against(&sys, &model, p, w0, w0);
        assert!(
            (at0 - truth0).abs() <= 1e-9 * scale0 + 1e-15,
            "not tight at w0: {at0} vs {truth0} at r {r}, {p:?}, w0 {w0:?}"
        );
        if surr.is_finite() {
            finite += 1;
            if surr < truth - 1e-6 * scale {
                strict += 1;
            }
        }
    }
    assert!(finite > samples * 2 / 3, "only {finite} finite surrogates");
    assert!(strict > samples / 4, "only {strict} strict gaps");
}

#[test]
fn rjtdora_beats_jtdora_in_the_worst_case_and_is_feasible_and_monotone() {
    for t in [110.0, 120.0, 140.0] {
        let sc = paper_at(t);
        let sys = sc.system().unwrap();
        let set = (&sc.solver).try_into().unwrap();
        let jt = solve_scheme(&sys, Scheme::Jtdora, set);
        for r in [10.0, 25.0, 50.0] {
            let rj = solve_scheme_at(&sys, Scheme::Rjtdora, set, r);
            assert_eq!(rj.eve.name(), "worst-case-disk");
            assert!(rj.stop.is_converged(), "T {t} r {r}: {}", rj.stop.label());
            check_constraints(&sys, &rj.schedule, Tolerance::default())
                .unwrap_or_else(|v| panic!("T {t} r {r}: C1-C8 violated: {v}"));
            // A rejected step (a block update that would lower the true worst-case
            // ASR) is the acceptance test at work, not a failure: at T = 110 s,
            // r = 25 m one is a rounding tie (1.9e-16 relative). What must hold is
            // the monotone history below and at most a few such ties.
            assert!(rj.stats.rejected_steps <= 2, "T {t} r {r}: rejected steps");
            assert!(
                rj.history.windows(2).all(|h| h[1] >= h[0]),
                "T {t} r {r}: worst-case history not monotone: {:?}",
                rj.history
            );
            // The reported ASR is the worst case of the returned schedule.
            let wc = worst_case_asr(&rj.schedule, &sys, r);
            assert_eq!(rj.asr, wc);
            assert_eq!(rj.asr_worst_case, wc);
            let jt_wc = worst_case_asr(&jt.schedule, &sys, r);
            assert!(
                rj.asr >= jt_wc,
                "T {t} r {r}: RJTDORA worst case {} below JTDORA's {jt_wc}",
                rj.asr
            );
        }
    }
}

#[test]
fn rjtdora_at_r0_is_jtdora_bit_for_bit() {
    let sc = paper_at(120.0);
    let sys = sc.system().unwrap();
    let set = (&sc.solver).try_into().unwrap();
    let jt = solve_scheme(&sys, Scheme::Jtdora, set);
    let rj = solve_scheme_at(&sys, Scheme::Rjtdora, set, 0.0);
    assert_eq!(jt.asr.to_bits(), rj.asr.to_bits());
    assert_eq!(jt.history, rj.history);
    assert_eq!(jt.schedule, rj.schedule);
    assert_eq!(jt.asr_worst_case.to_bits(), jt.asr.to_bits());
    let tp = solve_scheme(&sys, Scheme::Tdpc, set);
    let rtp = solve_scheme_at(&sys, Scheme::Rtdpc, set, 0.0);
    assert_eq!(tp.schedule, rtp.schedule);
}

#[test]
fn a_disk_larger_than_the_flight_region_gives_a_typed_stop_and_a_finite_answer() {
    let sc = paper_at(120.0);
    let sys = sc.system().unwrap();
    let set = (&sc.solver).try_into().unwrap();
    for scheme in Scheme::ROBUST {
        // Eve may be under the UAV at every slot: the disk covers [-1e6, 1e6]^2.
        let sol = solve_scheme_at(&sys, scheme, set, 1e6);
        assert!(
            sol.asr.is_finite() && sol.asr >= 0.0,
            "{scheme}: {}",
            sol.asr
        );
        assert!(sol.history.iter().all(|h| h.is_finite()));
        assert!(sol.schedule.is_finite());
        assert!(
            !matches!(
                sol.stop,
                StopReason::TrajectoryFailed { .. } | StopReason::PowerFailed { .. }
            ),
            "{scheme}: {}",
            sol.stop.label()
        );
        check_constraints(&sys, &sol.schedule, Tolerance::default())
            .unwrap_or_else(|v| panic!("{scheme}: {v}"));
    }
}
