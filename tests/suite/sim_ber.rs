//! Bit-error rates against theory, and the finite-alphabet MI estimate.

use crate::common;
use common::*;
use uavsec::sim::{Modulation, simulate_schedule};

fn check_ber(m: Modulation) {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 30);
    let mut cfg = config(100_000);
    cfg.modulation = m;
    cfg.mi_symbols_per_batch = 200;
    let rep = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
    let mut pooled = [(0.0, 0.0); 3];
    for r in &rep.per_slot {
        let rows = [
            (r.ber_b_empirical, r.ber_b_analytic, r.ber_b_stderr),
            (r.ber_e_empirical, r.ber_e_analytic, r.ber_e_stderr),
            (r.ber_j_empirical, r.ber_j_analytic, r.ber_j_stderr),
        ];
        for (k, (e, t, s)) in rows.into_iter().enumerate() {
            let (e, t, s) = (e.unwrap(), t.unwrap(), s.unwrap());
            // False alarm: 90 batch-means z (Student t, 49 df), P(|T| >= 5) = 8e-6
            // each: <= 7e-4 for the whole loop.
            assert!(
                (e - t).abs() < 5.0 * s.max(1e-9),
                "{m:?} rx {k} slot {}: {e} +- {s} vs {t}",
                r.slot
            );
            pooled[k].0 += e - t;
            pooled[k].1 += s * s;
        }
        // MI is within [0, bits] and not above the Gaussian-input rate (+ noise).
        let bits = m.bits_per_symbol() as f64;
        let mi_b = r.mi_b.unwrap();
        assert!(mi_b > -0.05 && mi_b <= bits + 1e-9);
        assert!(mi_b <= r.rate_b_analytic + 5.0 * r.mi_b_stderr.unwrap() + 1e-9);
        assert!(r.rsec_mi.unwrap() >= 0.0);
    }
    for (k, (d, v)) in pooled.into_iter().enumerate() {
        // False alarm: |z| >= 5 has probability 5.7e-7 for a normal z (per check).
        assert!(
            d.abs() < 5.0 * v.sqrt(),
            "{m:?} rx {k}: pooled BER diff {d} vs se {}",
            v.sqrt()
        );
    }
    assert!(rep.asr_mi.is_some());
}

#[test]
fn qpsk_ber_matches_q_of_sqrt_gamma() {
    check_ber(Modulation::Qpsk);
}

#[test]
fn qam16_ber_matches_gray_theory() {
    check_ber(Modulation::Qam16);
}

#[test]
fn closed_forms_hold_for_finite_alphabets() {
    // The regression SINR estimator is conditioned on the symbols, so the SINRs
    // of QPSK / 16-QAM symbols equal the Gaussian closed forms.
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 30);
    for m in [Modulation::Qpsk, Modulation::Qam16] {
        let mut cfg = config(50_000);
        cfg.modulation = m;
        cfg.mi_symbols_per_batch = 0;
        let rep = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
        // 60 batch-means z (Student t, 49 df): P(max |z| >= 5.5) <= 60 x 1.4e-6 = 9e-5.
        assert!(rep.max_abs_z < 5.5, "{m:?}: {}", rep.max_abs_z);
    }
}
