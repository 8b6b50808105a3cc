//! The chain's block normal generator (`sim::normal_block`, `sim::normal_zig`,
//! docs/statistics.md "Random numbers"): the ziggurat's tables against their
//! defining equations, the fast draws against an independent route
//! (rand_xoshiro's generators and the documented word layout), the squeeze
//! against exp, the instruction-set paths bit for bit, and the normality of
//! 1e7 draws.
//!
//! False alarms: the statistical checks are z-tests at |z| < 5 (5.7e-7 each,
//! normal limits of means or binomial counts of >= 1e6 iid terms): the fast-test
//! failure rate (1), 4 moments, 12 lag correlations and 5 tail masses (22), and
//! one Kolmogorov-Smirnov test at sqrt(n) D < 2.7 (P = 9.3e-7 under the
//! Kolmogorov law): family-wise <= 23 x 5.7e-7 + 9.3e-7 < 1.4e-5.

use rand::{Rng, RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::test_support::sim::normal_block::{BlockNormals, LANE_KEY, LANES};
use uavsec::test_support::sim::normal_zig::{
    LAYERS, ZIG_R, bisect_r, build, tables, wedge_squeeze,
};
use uavsec::test_support::sim::rng::{item_seed, item_streams, splitmix64};

const TWO53: f64 = 9_007_199_254_740_992.0;

/// The tables' defining properties: R is the bisection's, every box has the
/// common area and covers the curve over its heights, the fast bound of box i
/// keeps its accepted points left of f^-1(F[i+1]) (and is within 3 steps of
/// it), the boxes close at the top with a negligible overhang, and N A exceeds
/// the area under the curve by the rejection rate only.
#[test]
fn tables_satisfy_their_equations() {
    assert_eq!(bisect_r(), ZIG_R);
    assert!(build(ZIG_R).is_ok());
    let t = tables();
    let a = t.area;
    assert_eq!(t.width(0) * t.f[1], a);
    assert_eq!(t.x[1], ZIG_R);
    assert!((t.f[1] - libm::exp(-0.5 * ZIG_R * ZIG_R)).abs() < 1e-18);
    let tail = (std::f64::consts::PI / 2.0).sqrt() * libm::erfc(ZIG_R / std::f64::consts::SQRT_2);
    assert!((t.x[0] - (ZIG_R + tail / t.f[1])).abs() < 1e-14);
    assert!(t.width(0) >= t.x[0] && t.width(0) - t.x[0] < 1e-10);
    for i in 1..LAYERS {
        let w = t.width(i);
        let area = w * (t.f[i + 1] - t.f[i]);
        assert!(
            (area / a - 1.0).abs() < 1e-12,
            "box {i}: area {area} vs {a}"
        );
        assert!(w >= t.x[i], "box {i} narrower than the curve");
        let inv = if t.f[i] >= 1.0 {
            0.0
        } else {
            (-2.0 * t.f[i].ln()).sqrt()
        };
        assert!((t.x[i] - inv).abs() < 1e-12, "x[{i}]");
    }
    for i in 0..LAYERS {
        let q = (t.packed[i] & 0xffff) as f64;
        let reach = q * 2f64.powi(37) * f64::from_bits(t.packed[i]);
        assert!(reach <= t.x[i + 1], "box {i}: fast bound too large");
        assert!(
            reach >= t.x[i + 1] - 3.0 * t.width(i) / 65536.0,
            "box {i}: loose bound"
        );
    }
    assert!(t.f[LAYERS - 1] < 1.0 && t.f[LAYERS] >= 1.0 && t.f[LAYERS] - 1.0 < 1e-9);
    let under = (std::f64::consts::PI / 2.0).sqrt();
    let total = LAYERS as f64 * a;
    assert!(
        total > under && total / under - 1.0 < 0.01,
        "{total} vs {under}"
    );
}

/// The tables' bits are pinned: the same on every machine (libm is pure Rust).
#[test]
fn tables_are_pinned() {
    let t = tables();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let words = t.packed.iter().copied();
    let floats = t.x.iter().chain(&t.f).map(|v| v.to_bits());
    for w in words.chain(floats) {
        for b in w.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("tables digest {h:#x}");
    assert_eq!(h, TABLES_DIGEST);
}

const TABLES_DIGEST: u64 = 0xe259_09d8_c06d_f1d6;

/// Draw k of a block whose word passes the fast test is v width_i / 2^53 of the
/// k-th lane-major word of `LANES` `seed_from_u64` Xoshiro256++ generators keyed
/// as documented (box i = low 10 bits, v = 2 (w >> 11) + 1 - 2^53), bit for bit;
/// the words failing it occur at the rate 1 - mean(q_i) / 2^16 (z-test).
#[test]
fn fast_draws_are_the_documented_streams() {
    let t = tables();
    let h = item_seed(11, 22, 33, 44);
    let mut st = item_streams(11, 22, 33, 44);
    let mut lanes: Vec<_> = (0..LANES as u64)
        .map(|l| Xoshiro256PlusPlus::seed_from_u64(splitmix64(h ^ LANE_KEY ^ l)))
        .collect();
    let mut buf = [0.0f64; 384];
    let (mut fast, mut failed) = (0u64, 0u64);
    for _ in 0..4000 {
        st.normals.fill(&mut buf, 1.0, &mut st.rng);
        for (k, &x) in buf.iter().enumerate() {
            let w = lanes[k % LANES].next_u64();
            let i = (w & 1023) as usize;
            let v = ((w >> 11) as i64) * 2 + 1 - (1i64 << 53);
            let e = t.packed[i];
            if v.unsigned_abs() < (e & 0xffff) << 37 {
                assert_eq!(x.to_bits(), (v as f64 * f64::from_bits(e)).to_bits());
                fast += 1;
            } else {
                assert!(x.is_finite());
                failed += 1;
            }
        }
    }
    let p =
        1.0 - t.packed.iter().map(|e| (e & 0xffff) as f64).sum::<f64>() / 65536.0 / LAYERS as f64;
    let n = (fast + failed) as f64;
    let z = (failed as f64 - n * p) / (n * p * (1.0 - p)).sqrt();
    assert!(
        z.abs() < 5.0,
        "fast-test failures {failed} of {n}, p = {p}: z = {z}"
    );
    assert!(p < 0.005, "failure rate {p}");
}

/// Whenever the squeeze decides a wedge point it agrees with the exp test
/// (100 points in each of 1023 wedges, 1e5 in the top box), and it decides
/// more than 90 % of them (99 % in the top box).
#[test]
fn squeeze_agrees_with_exp() {
    let t = tables();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2026);
    let (mut decided, mut all) = (0u64, 0u64);
    for i in 1..LAYERS {
        let (a, b) = (t.x[i + 1], t.x[i]);
        let (fa, fb) = (t.f[i + 1].min(1.0), t.f[i]);
        for _ in 0..100 {
            let ax = a + (b - a) * rng.random::<f64>();
            let y = t.f[i + 1] + (t.f[i] - t.f[i + 1]) * rng.random::<f64>();
            all += 1;
            if let Some(d) = wedge_squeeze(ax, y, a, b, fa, fb) {
                assert_eq!(d, y < libm::exp(-0.5 * ax * ax), "box {i}: x {ax} y {y}");
                decided += 1;
            }
        }
    }
    println!("squeeze decided {decided} of {all}");
    assert!(decided * 10 > all * 9, "squeeze decided {decided} of {all}");
    // The top box (a = 0, all its draws reach the wedge): 1e5 points.
    let i = LAYERS - 1;
    let (b, top) = (t.x[i], t.f[LAYERS]);
    let mut decided = 0u64;
    for _ in 0..100_000 {
        let ax = b * rng.random::<f64>();
        let y = top + (t.f[i] - top) * rng.random::<f64>();
        if let Some(d) = wedge_squeeze(ax, y, 0.0, b, 1.0, t.f[i]) {
            assert_eq!(d, y < libm::exp(-0.5 * ax * ax), "top box: x {ax} y {y}");
            decided += 1;
        }
    }
    println!("top box: squeeze decided {decided} of 100000");
    assert!(
        decided > 99_000,
        "top box: squeeze decided {decided} of 100000"
    );
}

/// The AVX-512 / AVX2 path this CPU takes, the AVX2 path and the baseline path
/// give the same bits and the same masks.
#[test]
fn instruction_set_paths_agree() {
    let a0 = BlockNormals::new(item_seed(5, 6, 7, 8));
    let (mut a, mut b, mut c) = (a0.clone(), a0.clone(), a0);
    let (mut x, mut y, mut z) = ([0.0f64; 512], [0.0f64; 512], [0.0f64; 512]);
    for _ in 0..5000 {
        let ma = a.fill_fast(&mut x, 0.5);
        let mb = b.fill_baseline(&mut y, 0.5);
        assert_eq!(ma, mb);
        if let Some(mc) = c.fill_avx2(&mut z, 0.5) {
            assert_eq!(mc, mb);
            for (p, q) in z.iter().zip(&y) {
                assert_eq!(p.to_bits(), q.to_bits());
            }
        }
        for (p, q) in x.iter().zip(&y) {
            assert_eq!(p.to_bits(), q.to_bits());
        }
    }
}

/// Normality of 1e7 draws: E x^k for k = 1..4 (0, 1, 0, 3) and the lag-1..12
/// correlations (0) by z-tests, the masses beyond 1, 2, 3, 3.5 and R (the
/// wedges, the strip and the tail; >= 500 expected counts) by binomial
/// z-tests, and the
/// Kolmogorov-Smirnov distance to Phi.
#[test]
fn ten_million_draws_are_standard_normal() {
    const N: usize = 10_000_000;
    let mut st = item_streams(2026, 12, 21, 0);
    let mut x = vec![0.0f64; N];
    for chunk in x.chunks_exact_mut(384) {
        st.normals.fill(chunk, 1.0, &mut st.rng);
    }
    let n = x.len() as f64;
    let z_of = |f: &dyn Fn(usize) -> f64, m: usize, target: f64| {
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for i in 0..m {
            let v = f(i);
            s += v;
            s2 += v * v;
        }
        let mean = s / m as f64;
        let var = s2 / m as f64 - mean * mean;
        (mean - target) / (var / m as f64).sqrt()
    };
    for (k, target) in [(1, 0.0), (2, 1.0), (3, 0.0), (4, 3.0)] {
        let z = z_of(&|i| x[i].powi(k), x.len(), target);
        assert!(z.abs() < 5.0, "E x^{k}: z = {z}");
    }
    for lag in 1..=12 {
        let z = z_of(&|i| x[i] * x[i + lag], x.len() - lag, 0.0);
        assert!(z.abs() < 5.0, "lag {lag}: z = {z}");
    }
    for c in [1.0, 2.0, 3.0, 3.5, ZIG_R] {
        let p = libm::erfc(c / std::f64::consts::SQRT_2);
        let k = x.iter().filter(|v| v.abs() > c).count() as f64;
        let z = (k - n * p) / (n * p * (1.0 - p)).sqrt();
        assert!(
            z.abs() < 5.0,
            "P(|x| > {c}): {k} of {n}, expected {}: z = {z}",
            n * p
        );
    }
    x.sort_unstable_by(f64::total_cmp);
    let mut d = 0.0f64;
    for (i, &v) in x.iter().enumerate() {
        let phi = 0.5 * libm::erfc(-v / std::f64::consts::SQRT_2);
        d = d
            .max((phi - i as f64 / n).abs())
            .max(((i + 1) as f64 / n - phi).abs());
    }
    assert!(n.sqrt() * d < 2.7, "KS: sqrt(n) D = {}", n.sqrt() * d);
}
