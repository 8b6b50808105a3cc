//! Every scheme at several mission times: every returned schedule passes the
//! C1-C8 checker, the true ASR never decreases over iterations, JTDORA is the
//! best AN scheme and never below its own start (ANERA).

use crate::common;
use common::{paper_at, solve};
use uavsec::model::{Tolerance, check_constraints};
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, StopReason, solve_scheme};

const DURATIONS: [f64; 6] = [100.0, 103.0, 110.0, 120.0, 140.0, 160.0];

#[test]
fn all_schemes_feasible_monotone_and_ordered() {
    for t in DURATIONS {
        let mut asr = std::collections::HashMap::new();
        for scheme in Scheme::ALL {
            let (sys, sol) = solve(&paper_at(t), scheme);
            let ssys = scheme.system(&sys);
            assert!(sol.schedule.is_finite(), "{scheme} T={t}: NaN in schedule");
            check_constraints(&ssys, &sol.schedule, Tolerance::default())
                .unwrap_or_else(|v| panic!("{scheme} at T = {t}: {v}"));
            // The reported ASR is the true ASR of the returned schedule.
            assert!((sol.asr - sol.schedule.asr(&ssys)).abs() < 1e-12);
            assert_eq!(sol.history.len(), sol.iterations + 1);
            assert_eq!(*sol.history.last().unwrap(), sol.asr);
            for w in sol.history.windows(2) {
                assert!(
                    w[1] >= w[0],
                    "{scheme} T={t}: ASR fell {} -> {}",
                    w[0],
                    w[1]
                );
            }
            assert!(
                matches!(
                    sol.stop,
                    StopReason::Converged | StopReason::NothingToOptimise
                ),
                "{scheme} T={t}: {:?}",
                sol.stop
            );
            if scheme == Scheme::Tdpc {
                assert!(sol.schedule.alpha().iter().all(|&a| a == 1.0));
                assert!(sol.schedule.pb().iter().all(|&p| p == 0.0));
            }
            if matches!(scheme, Scheme::Anopc | Scheme::Antd | Scheme::Anera) {
                assert!(sol.schedule.alpha().iter().all(|&a| a == sys.alpha_bar()));
            }
            asr.insert(scheme, sol.asr);
        }
        let j = asr[&Scheme::Jtdora];
        for other in [Scheme::Anopc, Scheme::Antd, Scheme::Anera] {
            assert!(
                j >= asr[&other] - 1e-12,
                "T={t}: JTDORA {j} < {other} {}",
                asr[&other]
            );
        }
        assert!(asr[&Scheme::Antd] >= asr[&Scheme::Anera]);
        assert!(asr[&Scheme::Anopc] >= asr[&Scheme::Anera]);
    }
}

#[test]
fn jtdora_improves_on_its_start_and_optimises_every_block() {
    let (sys, sol) = solve(&paper_at(120.0), Scheme::Jtdora);
    assert!(
        sol.asr > sol.history[0] * 1.2,
        "{} vs start {}",
        sol.asr,
        sol.history[0]
    );
    let start = Scheme::Jtdora.initial_schedule(&sys);
    assert_ne!(sol.schedule.pa(), start.pa());
    assert_ne!(sol.schedule.pb(), start.pb());
    assert_ne!(sol.schedule.alpha(), start.alpha());
    assert_eq!(
        sol.stats.trajectory_failures, 0,
        "{:?}",
        sol.stats.last_failure
    );
    assert_ne!(sol.schedule.x(), start.x());
}

#[test]
fn degenerate_inputs_end_with_a_reason_not_a_panic() {
    // lambda = 0: Alice has no power at all.
    let mut sc = Scenario::paper();
    sc.power.lambda = 0.0;
    let sys = sc.system().unwrap();
    for scheme in [Scheme::Jtdora, Scheme::Anopc, Scheme::Antd] {
        let sol = solve_scheme(&sys, scheme, (&sc.solver).try_into().unwrap());
        assert!(
            matches!(sol.stop, StopReason::Degenerate(_)),
            "{scheme}: {:?}",
            sol.stop
        );
        assert_eq!(sol.asr, 0.0);
        assert!(sol.schedule.is_finite());
        assert!(sol.stop.label().contains("power"));
    }
    // alpha_bar = 0: the start sends no information; JTDORA must still find
    // a positive ASR (P4 moves alpha off 0, then P2 can give Alice power).
    let mut sc0 = Scenario::paper();
    sc0.power.alpha_bar = 0.0;
    let sys0 = sc0.system().unwrap();
    let sol = solve_scheme(&sys0, Scheme::Jtdora, (&sc0.solver).try_into().unwrap());
    assert_eq!(sol.history[0], 0.0);
    let anera = Scheme::Anera.initial_schedule(&Scenario::paper().system().unwrap());
    let anera_asr = anera.asr(&Scenario::paper().system().unwrap());
    assert!(
        sol.asr > anera_asr,
        "JTDORA from alpha = 0 reached only {} (ANERA {anera_asr})",
        sol.asr
    );
    let sol = solve_scheme(&sys0, Scheme::Anopc, (&sc0.solver).try_into().unwrap());
    assert!(
        matches!(sol.stop, StopReason::Degenerate(_)),
        "ANOPC fixes alpha = 0: {:?}",
        sol.stop
    );
    // lambda = 1: Bob has no AN budget; the AN schemes still run and stay feasible,
    // with a note that says so.
    sc.power.lambda = 1.0;
    let sys = sc.system().unwrap();
    assert!(
        Scheme::Jtdora
            .budget_note(&sys)
            .unwrap()
            .contains("lambda = 1")
    );
    assert!(Scheme::Tdpc.budget_note(&sys).is_none());
    assert!(
        Scheme::Jtdora
            .budget_note(&Scenario::paper().system().unwrap())
            .is_none()
    );
    for scheme in Scheme::ALL {
        let sol = solve_scheme(&sys, scheme, (&sc.solver).try_into().unwrap());
        let ssys = scheme.system(&sys);
        check_constraints(&ssys, &sol.schedule, Tolerance::default()).unwrap();
        assert!(sol.schedule.pb().iter().all(|&p| p == 0.0));
        assert!(sol.asr.is_finite() && sol.asr >= 0.0);
    }
}
