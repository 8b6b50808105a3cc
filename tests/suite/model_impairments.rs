//! Imperfect AN cancellation at Bob: the fixed-residual closed form against its
//! reductions and the signal model's coefficients, and the LS-estimated
//! cancellation against a brute-force Monte Carlo of the signal model.

use crate::common;
use common::draws::{random_link, rel};
use num_complex::Complex64;
use rand::prelude::*;
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::impairments::*;

#[test]
fn residual_zero_is_the_paper_and_one_is_no_cancellation() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    for _ in 0..10_000 {
        let l = random_link(&mut rng, -6.0);
        let g1 = l.pa() * l.h_ab();
        let a = l.alpha();
        assert!(rel(sinr_bob_residual(&l, 0.0), l.sinr_bob()) < 1e-12);
        assert!(rel(one_plus_sinr_bob_residual(&l, 0.0), l.one_plus_sinr_bob()) < 1e-12);
        assert!(rel(sinr_bob_residual(&l, 1.0), a * g1 / ((1.0 - a) * g1 + 1.0)) < 1e-12);
        let rho = 10f64.powf(-6.0 * rng.random::<f64>());
        let g = sinr_bob_residual(&l, rho);
        assert!(rel(one_plus_sinr_bob_residual(&l, rho), 1.0 + g) < 1e-12);
        // Signal model read off the coefficients: rho of the AN power stays.
        let p = BobSamplePowers::of(&l);
        assert!(rel(g, p.signal / (rho * p.an + p.noise)) < 1e-12);
        assert!(secrecy_rate_residual(&l, rho) <= l.secrecy_rate() * (1.0 + 1e-12) + 1e-300);
    }
}

#[test]
fn ls_block_needs_two_symbols() {
    assert!(LsBlock::new(0).is_none());
    assert!(LsBlock::new(1).is_none());
    assert_eq!(LsBlock::new(2).map(|b| b.symbols()), Some(2.0));
}

#[test]
fn ls_sinr_forms_agree_and_tend_to_perfect() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
    for _ in 0..10_000 {
        let l = random_link(&mut rng, -6.0);
        let gb = l.sinr_bob();
        for &n in &[2u64, 3, 10, 1000] {
            let b = LsBlock::new(n).unwrap();
            let ln = n as f64;
            // gamma_LS = gamma_B (L - 1) / (L + gamma_B).
            assert!(rel(sinr_bob_ls(&l, b), gb * (ln - 1.0) / (ln + gb)) < 1e-12);
            assert!(sinr_bob_ls(&l, b) < ln - 1.0);
        }
        let big = LsBlock::new(1 << 52).unwrap();
        assert!(rel(sinr_bob_ls(&l, big), gb) < 1e-12 || gb > 1e3);
    }
}

/// Per-block statistics of LS cancellation, simulated from the signal model
/// y_k = c z_k + sqrt(a g1) s_k + m_k.
fn block_stats(rng: &mut impl Rng, p: &BobSamplePowers, n: usize, b_an: f64) -> [f64; 4] {
    let mut cn = |var: f64| {
        let s = (var / 2.0).sqrt();
        Complex64::new(
            s * rng.sample::<f64, _>(StandardNormal),
            s * rng.sample::<f64, _>(StandardNormal),
        )
    };
    let c = cn(2.0).unscale(cn(2.0).norm()) * p.an.sqrt(); // |c|^2 = an, random phase
    let a = p.signal.sqrt();
    let (mut z, mut s, mut y) = (vec![], vec![], vec![]);
    for _ in 0..n {
        let (zk, sk) = (cn(1.0), cn(1.0));
        y.push(c * zk + a * sk + cn(p.noise));
        z.push(zk);
        s.push(sk);
    }
    let szz: f64 = z.iter().map(|v| v.norm_sqr()).sum();
    let syz: Complex64 = y.iter().zip(&z).map(|(y, z)| y * z.conj()).sum();
    let c_hat = syz / szz;
    let (mut t1, mut t2, mut t3) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let r = y[k] - c_hat * z[k];
        t1 += r.norm_sqr();
        t2 += (r * s[k].conj()).re;
        t3 += (r - b_an * s[k]).norm_sqr();
    }
    let nf = n as f64;
    [t1 / nf, t2 / nf, t3 / nf, (c_hat - c).norm_sqr()]
}

/// z-score of the mean of i.i.d. block statistics against `mean`.
fn z_score(xs: &[f64], mean: f64) -> f64 {
    let m = xs.len() as f64;
    let avg = xs.iter().sum::<f64>() / m;
    let var = xs.iter().map(|x| (x - avg).powi(2)).sum::<f64>() / (m - 1.0);
    (avg - mean) / (var / m).sqrt()
}

/// The LS derivation against the simulated signal model. Each statistic is a
/// mean over >= 20000 i.i.d. blocks with finite variance (the error power only
/// for L >= 3: for L = 2 its variance is infinite), so its z-score with the
/// sample standard deviation is ~N(0,1). 15 z-scores with |z| < 5: family-wise
/// false-alarm probability <= 15 * 5.7e-7 < 1e-5. The naive per-sample power
/// sigma^2 L / (L - 1), which ignores the correlation, must fail (|z| > 50, L <= 8).
#[test]
fn ls_cancellation_matches_the_signal_model() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261214);
    let link = SlotLink::new(1e-3, 2e-3, 0.6, 5e3, 1e3).unwrap();
    let p = BobSamplePowers::of(&link);
    for &n in &[2usize, 3, 8, 64] {
        let blk = LsBlock::new(n as u64).unwrap();
        let b = ls_signal_amplitude(&p, blk);
        let blocks = 2_000_000 / n.min(20) / 5;
        let mut st: [Vec<f64>; 4] = Default::default();
        for _ in 0..blocks {
            let t = block_stats(&mut rng, &p, n, b);
            for i in 0..4 {
                st[i].push(t[i]);
            }
        }
        let resid = ls_residual_sample_power(&p, blk);
        let z = [
            z_score(&st[0], resid),
            z_score(&st[1], b),
            // Effective noise after regressing on s: gamma_LS = b^2 / this.
            z_score(&st[2], b * b / sinr_bob_ls(&link, blk)),
        ];
        assert!(rel(resid - b * b, b * b / sinr_bob_ls(&link, blk)) < 1e-12);
        for (i, zi) in z.iter().enumerate() {
            assert!(zi.abs() < 5.0, "L = {n}, statistic {i}: z = {zi}");
        }
        if n >= 3 {
            let ze = z_score(&st[3], ls_estimate_error_power(&p, blk));
            assert!(ze.abs() < 5.0, "L = {n}, estimate error: z = {ze}");
        }
        let naive = p.non_an() * n as f64 / (n as f64 - 1.0);
        if n <= 8 {
            assert!(
                z_score(&st[0], naive).abs() > 50.0,
                "L = {n}: the naive power passes"
            );
        }
    }
}

/// Gains 0 and the ends of the pinned box, a in {0, 1}: finite, non-negative.
#[test]
fn corners_of_the_box_give_finite_numbers() {
    let gains: [f64; 3] = [0.0, 1e-12, 1e15];
    for &h_ab in &gains {
        for &g2 in &gains {
            for &h_ae in &gains {
                for alpha in [0.0, 0.5, 1.0] {
                    let pb = if h_ab > 0.0 { g2 / h_ab } else { g2 };
                    let l = SlotLink::new(1.0, pb, alpha, h_ab, h_ae).unwrap();
                    for rho in [0.0, 1e-6, 1.0] {
                        let v = [
                            sinr_bob_residual(&l, rho),
                            one_plus_sinr_bob_residual(&l, rho),
                            secrecy_rate_residual(&l, rho),
                        ];
                        assert!(
                            v.iter().all(|x| x.is_finite() && *x >= 0.0),
                            "{l:?} rho {rho}: {v:?}"
                        );
                    }
                    for n in [2u64, 100, 10_000_000] {
                        let b = LsBlock::new(n).unwrap();
                        let v = [sinr_bob_ls(&l, b), secrecy_rate_ls(&l, b)];
                        assert!(
                            v.iter().all(|x| x.is_finite() && *x >= 0.0),
                            "{l:?} L {n}: {v:?}"
                        );
                    }
                }
            }
        }
    }
}
