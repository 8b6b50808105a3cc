//! The monitor `zero_rate_blocks` (src/sim/monitors/zero_rate.rs): the
//! fraction of coherence blocks with zero secrecy rate, against an independent
//! evaluation of the same blocks, its closed form, and in every output.

use crate::common;
use common::*;
use num_complex::Complex64;
use uavsec::model::fading::FadingSpec;
use uavsec::model::{Schedule, System};
use uavsec::sim::{SimConfig, SimReport, SlotResult, simulate_schedule};
use uavsec::test_support::sim::chain::channel::Channel;
use uavsec::test_support::sim::chain::fading::FadedChannel;
use uavsec::test_support::sim::rng::item_rng;

/// `common::config` with the monitor selected (monitors are opt-in).
fn config(trials: u64) -> SimConfig {
    SimConfig {
        monitors: vec!["zero_rate_blocks".into()],
        ..common::config(trials)
    }
}

fn col(s: &SlotResult, name: &str) -> f64 {
    let v = serde_json::to_value(s).unwrap();
    v[name]
        .as_f64()
        .unwrap_or_else(|| panic!("slot {}: no {name}", s.slot))
}

/// The block's secrecy rate written out from its coefficients (the signal
/// model of docs/statistics.md, not `sim::outage::block_sinrs`): Bob after
/// subtracting his AN up to the residual rho, the paper's Eve in phase II.
fn block_rate(sa: f64, fwd: f64, kz: Complex64, hb: Complex64, he: Complex64, rho: f64) -> f64 {
    let sig = |h: Complex64| sa * sa * h.norm_sqr();
    let an = |h: Complex64, keep: f64| h.norm_sqr() * fwd * fwd * (1.0 + keep * kz.norm_sqr());
    let gb = sig(hb) / (an(hb, rho) + 1.0);
    let ge = sig(he) / (an(he, 1.0) + 1.0);
    0.5 * ((1.0 + gb).log2() - (1.0 + ge).log2())
}

/// `batches` batches of one coherence block each, under Rician fading.
fn one_block_per_batch(sys: &System, sched: &Schedule, batches: u32, rho: f64) -> SimReport {
    let mut cfg = config(u64::from(batches) * 64);
    cfg.batches = batches;
    cfg.coherence_symbols = 64;
    cfg.impairments.fading = FadingSpec::rician(1.0).unwrap();
    cfg.impairments.an_residual = rho;
    simulate_schedule(sys, sched, &cfg, None).unwrap()
}

#[test]
fn the_fraction_is_that_of_the_drawn_blocks_evaluated_from_their_coefficients() {
    // With one block per batch, batch b's block is the first draw of its
    // stream (item_rng(seed, stream, slot, b)): redraw it and decide directly.
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 8);
    let mut zero_somewhere = (false, false);
    for rho in [0.0, 0.05] {
        let batches = 60;
        let r = one_block_per_batch(&sys, &sched, batches, rho);
        let cfg: &SimConfig = &r.config;
        for s in &r.per_slot {
            let ch = FadedChannel::new(
                &sys,
                &sched,
                s.slot,
                cfg.carrier_hz,
                cfg.g2g_scale,
                cfg.impairments.fading,
            );
            let zero = (0..u64::from(batches))
                .filter(|&b| {
                    let mut rng = item_rng(cfg.seed, cfg.stream, s.slot as u64, b);
                    let k = ch.block(&mut rng);
                    block_rate(k.sa, k.fwd, k.kz, k.hb, k.he, rho) < 1e-9
                })
                .count();
            let expect = zero as f64 / f64::from(batches);
            let got = col(s, "zero_rate_blocks_empirical");
            assert_eq!(
                got.to_bits(),
                expect.to_bits(),
                "slot {}: {got} vs {expect}",
                s.slot
            );
            zero_somewhere.0 |= zero > 0;
            zero_somewhere.1 |= zero < batches as usize;
        }
    }
    assert!(
        zero_somewhere.0 && zero_somewhere.1,
        "every block decided alike"
    );
}

#[test]
fn the_fraction_matches_its_closed_form_under_fading() {
    // 50 batches of 100 blocks of 10 symbols. Each batch's fraction is a mean of
    // 100 i.i.d. indicators, so the batch-means z is close to t(49), whose
    // two-sided tail at 5 is 8e-6: the family-wise false-alarm probability over
    // the slots tested (at most 2 x 12) is below 2e-4.
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    let mut tested = 0;
    for fading in [
        FadingSpec::rician(1.0).unwrap(),
        FadingSpec::nakagami(0.8).unwrap(),
    ] {
        let mut cfg = config(50 * 1000);
        cfg.coherence_symbols = 10;
        cfg.impairments.fading = fading;
        let r = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
        for s in &r.per_slot {
            let (a, e, se) = (
                col(s, "zero_rate_blocks_analytic"),
                col(s, "zero_rate_blocks_empirical"),
                col(s, "zero_rate_blocks_stderr"),
            );
            assert!((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&e));
            if se == 0.0 {
                // Every block alike: then the closed form must be certain too.
                assert!(
                    !(1e-6..=1.0 - 1e-6).contains(&a),
                    "slot {}: {e} vs {a}",
                    s.slot
                );
                continue;
            }
            let z = (e - a) / se;
            assert!(
                z.abs() < 5.0,
                "slot {}: {e} vs {a} (se {se}, z {z})",
                s.slot
            );
            assert_eq!(col(s, "zero_rate_blocks_z").to_bits(), z.to_bits());
            tested += 1;
        }
        let scheme = serde_json::to_value(&r).unwrap();
        let mean = |k: &str| r.per_slot.iter().map(|s| col(s, k)).sum::<f64>() / 12.0;
        for k in ["zero_rate_blocks_analytic", "zero_rate_blocks_empirical"] {
            assert_eq!(scheme[k].as_f64().unwrap(), mean(k), "{k}");
        }
    }
    assert!(tested >= 6, "only {tested} slots with random blocks");
}

#[test]
fn under_los_every_block_has_the_slot_s_rate() {
    // The paper's channel: every block has the slot's gamma_B, gamma_E (the G2G
    // draw enters only the joint Eve), so the fraction is the 0/1 indicator of
    // the slot's closed-form signed rate; slot 3 (Pa = 0) has zero rate.
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 6);
    let r = simulate_schedule(&sys, &sched, &config(5000), None).unwrap();
    for s in &r.per_slot {
        let zero = f64::from(u8::from(s.rsec_signed_analytic < 1e-9));
        assert_eq!(
            col(s, "zero_rate_blocks_empirical"),
            zero,
            "slot {}",
            s.slot
        );
        assert_eq!(col(s, "zero_rate_blocks_analytic"), zero, "slot {}", s.slot);
        assert_eq!(col(s, "zero_rate_blocks_stderr"), 0.0);
    }
    assert_eq!(col(&r.per_slot[3], "zero_rate_blocks_empirical"), 1.0);
    assert_eq!(col(&r.per_slot[0], "zero_rate_blocks_empirical"), 0.0);
}

#[test]
fn the_values_do_not_depend_on_the_thread_count() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 4);
    let run = |threads| {
        let mut cfg = config(20_000);
        cfg.coherence_symbols = 7;
        cfg.impairments.fading = FadingSpec::rician(2.0).unwrap();
        cfg.threads = Some(threads);
        simulate_schedule(&sys, &sched, &cfg, None).unwrap()
    };
    let (a, b) = (run(1), run(3));
    for (x, y) in a.per_slot.iter().zip(&b.per_slot) {
        assert_eq!(x.monitors, y.monitors);
    }
    assert_eq!(a.monitors, b.monitors);
}
