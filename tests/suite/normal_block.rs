//! The chain's block normal generator (`sim::normal_block`, docs/statistics.md
//! "Random numbers"): its streams against an independent route (rand_xoshiro's
//! generators and rand_distr's ziggurat), the instruction-set paths bit for
//! bit, and the normality of 1e7 draws.
//!
//! False alarms: the statistical checks are 4 moment z-tests and 12 lag
//! correlations at |z| < 5 (5.7e-7 each, normal limits of means of 1e7 iid
//! terms) and one Kolmogorov-Smirnov test at sqrt(n) D < 2.7 (P = 9.3e-7 under
//! the Kolmogorov law): family-wise <= 16 x 5.7e-7 + 9.3e-7 < 1.1e-5.

use rand::{Rng, SeedableRng, TryRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::convert::Infallible;
use uavsec::sim::normal_block::{BlockNormals, LANE_KEY, LANES};
use uavsec::sim::rng::{item_seed, item_streams, splitmix64};

/// One given word first, then the words of `rest`: rand_distr's sampler on it
/// takes its first try from the lane word and its slow path from `rest`.
struct ThenRest<'a> {
    first: Option<u64>,
    rest: &'a mut Xoshiro256PlusPlus,
}

impl TryRng for ThenRest<'_> {
    type Error = Infallible;
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok((self.try_next_u64()? >> 32) as u32)
    }
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        Ok(self.first.take().unwrap_or_else(|| self.rest.next_u64()))
    }
    fn try_fill_bytes(&mut self, _: &mut [u8]) -> Result<(), Infallible> {
        unreachable!("the normal sampler draws u64s")
    }
}

/// Draw k of a block is rand_distr's ziggurat on the k-th lane-major word of
/// `LANES` `seed_from_u64` Xoshiro256++ generators keyed as documented, its
/// slow path on the item's scalar generator in draw order: bit for bit, except
/// through exp/log (libm here, the platform's in rand_distr: <= 1e-14 relative).
#[test]
fn blocks_are_the_documented_streams() {
    let h = item_seed(11, 22, 33, 44);
    let mut st = item_streams(11, 22, 33, 44);
    let mut lanes: Vec<_> = (0..LANES as u64)
        .map(|l| Xoshiro256PlusPlus::seed_from_u64(splitmix64(h ^ LANE_KEY ^ l)))
        .collect();
    let mut scalar = Xoshiro256PlusPlus::seed_from_u64(h);
    let mut buf = [0.0f64; 384];
    let (mut exact, mut close) = (0u64, 0u64);
    for _ in 0..2000 {
        st.normals.fill(&mut buf, 1.0, &mut st.rng);
        for (k, &x) in buf.iter().enumerate() {
            let w = lanes[k % LANES].next_u64();
            let mut r = ThenRest {
                first: Some(w),
                rest: &mut scalar,
            };
            let y: f64 = StandardNormal.sample(&mut r);
            if x.to_bits() == y.to_bits() {
                exact += 1;
            } else {
                assert!((x - y).abs() <= 1e-14 * y.abs(), "{x} vs {y}");
                close += 1;
            }
        }
    }
    // The scalar generator is where the reference's is.
    assert_eq!(st.rng.next_u64(), scalar.next_u64());
    assert!(close * 1000 < exact, "{close} inexact of {exact}");
}

/// The AVX-512 / AVX2 path this CPU takes and the baseline path give the same
/// bits and the same masks.
#[test]
fn instruction_set_paths_agree() {
    let mut a = BlockNormals::new(item_seed(5, 6, 7, 8));
    let mut b = a.clone();
    let (mut x, mut y) = ([0.0f64; 512], [0.0f64; 512]);
    for _ in 0..5000 {
        let ma = a.fill_fast(&mut x, 0.5);
        let mb = b.fill_baseline(&mut y, 0.5);
        assert_eq!(ma, mb);
        for (p, q) in x.iter().zip(&y) {
            assert_eq!(p.to_bits(), q.to_bits());
        }
    }
}

/// Normality of 1e7 draws: E x^k for k = 1..4 (0, 1, 0, 3) and the lag-1..12
/// correlations (0) by z-tests, and the Kolmogorov-Smirnov distance to Phi.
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
