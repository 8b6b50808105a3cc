//! The bias of Bob's SINR estimators with LS-estimated AN cancellation, measured
//! over many independent seeds (docs/statistics.md "Bob with LS-estimated
//! cancellation"): the per-batch regression mean (not used: biased), the
//! slot-pooled regression and its jackknife over the batches (what the
//! simulator reports).
//!
//! `cargo test --release --test ls_cancellation_bias -- --ignored --nocapture`
//! prints, per (L, SNR, symbols per slot), each estimator's relative bias with
//! its standard error over R runs, and the bias in units of one run's standard
//! error. The assertion: the jackknife's |bias| < 0.1 one-run standard errors
//! plus 5 standard errors of the bias estimate; with 5 sigma per check and the
//! 28 checks of the test the family-wise false-alarm probability is at most
//! 28 x 5.7e-7 < 2e-5 (normal means over R >= 500 independent runs).

use uavsec::model::{Schedule, SlotLink, baseline_trajectory};
use uavsec::scenario::Scenario;
use uavsec::sim::Modulation;
use uavsec::test_support::sim::chain::channel::LosChannel;
use uavsec::test_support::sim::chain::{ItemPlan, run_item};
use uavsec::test_support::sim::estimators::{RegressionAcc, mean_se};
use uavsec::test_support::sim::ls_estimate::{
    item_blocks, jackknife_pseudo_values, sinr_bob_ls_mean_block,
};
use uavsec::test_support::sim::rng::item_streams;

/// One slot's three estimates from `batches` items of `per` symbols.
fn run_slot(ch: &LosChannel, plan: &ItemPlan, batches: u64, seed: u64) -> [f64; 3] {
    let accs: Vec<RegressionAcc> = (0..batches)
        .map(|b| {
            run_item(ch, plan, &mut [], &mut item_streams(seed, 9, 0, b))
                .bob
                .acc
        })
        .collect();
    let naive = accs.iter().map(|a| a.sinr()).sum::<f64>() / batches as f64;
    let total = accs[1..].iter().fold(accs[0], |t, a| t.merged(a));
    let p = jackknife_pseudo_values(&accs);
    [naive, total.sinr(), p.iter().sum::<f64>() / p.len() as f64]
}

/// (relative bias, its standard error, bias / one run's standard error) of the three.
fn measure(
    link: &SlotLink,
    ch: &LosChannel,
    l: u64,
    per: u64,
    batches: u64,
    runs: u64,
) -> [[f64; 3]; 3] {
    let plan = ItemPlan {
        symbols: per,
        coherence: l,
        modulation: Modulation::Gaussian,
        baseline: false,
        joint: false,
        mi_symbols: 0,
        gamma_b: link.sinr_bob(),
        gamma_e: link.sinr_eve(),
        an_keep: 1.0,
        ls: true,
        an_residual: 0.0,
        target_rate: 0.0,
    };
    let lbar = per as f64 / item_blocks(per, l) as f64;
    let g = sinr_bob_ls_mean_block(link, lbar);
    let v: Vec<[f64; 3]> = (0..runs)
        .map(|s| run_slot(ch, &plan, batches, 1000 + s))
        .collect();
    let mut out = [[0.0; 3]; 3];
    for k in 0..3 {
        let m = mean_se(&v.iter().map(|x| x[k] / g - 1.0).collect::<Vec<_>>());
        let sd = m.stderr * (runs as f64).sqrt();
        out[k] = [m.mean, m.stderr, m.mean / sd];
    }
    out
}

#[test]
#[ignore = "measurement (~1 min in release): run with --ignored --nocapture"]
fn ls_estimator_bias_over_independent_seeds() {
    let mut checks = 0;
    for p_ave_dbm in [10.0, 40.0] {
        let mut sc = Scenario::paper();
        sc.power.p_ave_dbm = p_ave_dbm;
        let sys = sc.system().unwrap();
        let sched = Schedule::try_constant(
            &baseline_trajectory(&sys),
            sys.budget().pa_bar(),
            sys.budget().pb_bar(),
            0.6,
        )
        .unwrap();
        let n = 40;
        let link = sched.link(&sys, n);
        let ch = LosChannel::new(&sys, &sched, n, 2.4e9, 1.0);
        for l in [2u64, 3, 10, 100] {
            for (per, batches, runs) in [
                (3u64, 2u64, 20_000u64),
                (50, 2, 20_000),
                (3, 50, 20_000),
                (20, 50, 20_000),
                (2000, 50, 500),
            ] {
                let r = measure(&link, &ch, l, per, batches, runs);
                println!(
                    "P_ave {p_ave_dbm} dBm gamma_B {:.3e} L {l:>3} M {:>6} ({batches} x {per}): naive {:+.2e} +- {:.1e} ({:+.3} sd); pooled {:+.2e} +- {:.1e} ({:+.3} sd); jackknife {:+.2e} +- {:.1e} ({:+.3} sd)",
                    link.sinr_bob(),
                    per * batches,
                    r[0][0],
                    r[0][1],
                    r[0][2],
                    r[1][0],
                    r[1][1],
                    r[1][2],
                    r[2][0],
                    r[2][1],
                    r[2][2]
                );
                if per >= 20 && batches == 50 {
                    checks += 1;
                    let sd = r[2][1] * (runs as f64).sqrt();
                    assert!(
                        r[2][0].abs() < 0.1 * sd + 5.0 * r[2][1],
                        "L {l}, M {}: {:?}",
                        per * batches,
                        r[2]
                    );
                }
            }
        }
    }
    assert!(checks <= 28);
}
