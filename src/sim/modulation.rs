//! Information symbols: Gaussian (default), QPSK and Gray-mapped 16-QAM, all of
//! unit average power; hard decisions, bit-error theory and the Monte-Carlo
//! estimator of the finite-alphabet mutual information.

use crate::sim::normal::standard_normal;
use num_complex::Complex64;
use rand::Rng;
use serde::Serialize;
use std::f64::consts::{FRAC_1_SQRT_2, LN_2};

/// The alphabet of the information symbol s.
/// Written to files with the CLI's spelling (`--modulation`): [`Modulation::cli_name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Modulation {
    /// s ~ CN(0, 1): the capacity-achieving input of the closed forms.
    #[default]
    Gaussian,
    /// Gray QPSK, (+-1 +- j) / sqrt(2), 2 bits per symbol.
    Qpsk,
    /// Gray 16-QAM, per dimension {-3, -1, 1, 3} / sqrt(10), 4 bits per symbol.
    #[serde(rename = "16qam")]
    Qam16,
}

impl Modulation {
    /// The `--modulation` value of this alphabet (the name every output uses).
    pub(crate) fn cli_name(self) -> &'static str {
        match self {
            Modulation::Gaussian => "gaussian",
            Modulation::Qpsk => "qpsk",
            Modulation::Qam16 => "16qam",
        }
    }
}

const QAM16_SCALE: f64 = 0.316_227_766_016_837_94; // 1 / sqrt(10)

/// Gray map of two bits to a 4-PAM level: (sign bit, inner bit) -> +-3 or +-1.
fn pam4(b_sign: u64, b_inner: u64) -> f64 {
    let sign = if b_sign == 1 { 1.0 } else { -1.0 };
    sign * (3.0 - 2.0 * b_inner as f64)
}

impl Modulation {
    /// Bits carried per symbol (0 for Gaussian: no bit-error rate).
    pub fn bits_per_symbol(self) -> u32 {
        match self {
            Modulation::Gaussian => 0,
            Modulation::Qpsk => 2,
            Modulation::Qam16 => 4,
        }
    }

    /// Draw a symbol; returns it and its bits (low bits of the u64).
    #[inline]
    pub fn draw<R: Rng + ?Sized>(self, rng: &mut R) -> (Complex64, u64) {
        match self {
            Modulation::Gaussian => {
                let re = standard_normal(rng);
                let im = standard_normal(rng);
                (Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2), 0)
            }
            _ => self.symbol_of_word(rng.next_u64()),
        }
    }

    /// A finite-alphabet symbol from the top bits of one random word, and its
    /// bits (Gaussian symbols are drawn from normals: [`Modulation::draw`]).
    #[inline]
    pub fn symbol_of_word(self, word: u64) -> (Complex64, u64) {
        match self {
            Modulation::Gaussian => (Complex64::new(0.0, 0.0), 0),
            Modulation::Qpsk => {
                let b = word >> 62;
                let re = if b & 1 == 1 { 1.0 } else { -1.0 };
                let im = if b & 2 == 2 { 1.0 } else { -1.0 };
                (Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2), b)
            }
            Modulation::Qam16 => {
                let b = word >> 60;
                let re = pam4(b & 1, (b >> 1) & 1);
                let im = pam4((b >> 2) & 1, (b >> 3) & 1);
                (Complex64::new(re * QAM16_SCALE, im * QAM16_SCALE), b)
            }
        }
    }

    /// Hard decision on an unbiased estimate r = s + noise: the decided bits.
    #[inline]
    pub(crate) fn decide(self, r: Complex64) -> u64 {
        match self {
            Modulation::Gaussian => 0,
            Modulation::Qpsk => (r.re > 0.0) as u64 | ((r.im > 0.0) as u64) << 1,
            Modulation::Qam16 => {
                let t = 2.0 * QAM16_SCALE;
                let (re, im) = (r.re, r.im);
                (re > 0.0) as u64
                    | ((re.abs() < t) as u64) << 1
                    | ((im > 0.0) as u64) << 2
                    | ((im.abs() < t) as u64) << 3
            }
        }
    }

    /// The constellation points (empty for Gaussian).
    pub fn points(self) -> Vec<Complex64> {
        match self {
            Modulation::Gaussian => Vec::new(),
            Modulation::Qpsk => (0..4)
                .map(|b| {
                    let re = if b & 1 == 1 { 1.0 } else { -1.0 };
                    let im = if b & 2 == 2 { 1.0 } else { -1.0 };
                    Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2)
                })
                .collect(),
            Modulation::Qam16 => (0..16u64)
                .map(|b| {
                    Complex64::new(
                        pam4(b & 1, (b >> 1) & 1) * QAM16_SCALE,
                        pam4((b >> 2) & 1, (b >> 3) & 1) * QAM16_SCALE,
                    )
                })
                .collect(),
        }
    }

    /// Theoretical bit-error rate at SINR `gamma` with Gaussian interference:
    /// QPSK Q(sqrt(gamma)); Gray 16-QAM exactly (3Q(x) + 2Q(3x) - Q(5x)) / 4,
    /// x = sqrt(gamma / 5) (per-dimension Gray 4-PAM, half-distance 1/sqrt(10)).
    pub(crate) fn ber_theory(self, gamma: f64) -> Option<f64> {
        let g = gamma.max(0.0);
        match self {
            Modulation::Gaussian => None,
            Modulation::Qpsk => Some(q_function(g.sqrt())),
            Modulation::Qam16 => {
                let x = (g / 5.0).sqrt();
                Some((3.0 * q_function(x) + 2.0 * q_function(3.0 * x) - q_function(5.0 * x)) / 4.0)
            }
        }
    }
}

/// Gaussian tail Q(x) = erfc(x / sqrt 2) / 2.
pub(crate) fn q_function(x: f64) -> f64 {
    0.5 * libm::erfc(x * FRAC_1_SQRT_2)
}

/// One sample of the standard Monte-Carlo estimator of I(X; Y) in bit for a
/// uniform discrete constellation `points` in CN(0, sigma2) noise, given the
/// unbiased estimate `r = s + n` of the sent point `s`:
/// `log2 M - log2 sum_x' exp(-(|r - x'|^2 - |r - s|^2) / sigma2)`.
/// Its mean over symbols is I(X; Y) (with the true sigma2). `sigma2 = inf` gives 0.
pub(crate) fn mi_sample(points: &[Complex64], s: Complex64, r: Complex64, sigma2: f64) -> f64 {
    if points.is_empty() || sigma2.is_nan() || sigma2 == f64::INFINITY {
        return 0.0;
    }
    let d0 = (r - s).norm_sqr();
    let sum: f64 = points
        .iter()
        .map(|&x| (-((r - x).norm_sqr() - d0) / sigma2).exp())
        .sum();
    (points.len() as f64).log2() - sum.ln() / LN_2
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn unit_power_and_decisions_invert_mapping() {
        for m in [Modulation::Qpsk, Modulation::Qam16] {
            let pts = m.points();
            let p: f64 = pts.iter().map(|x| x.norm_sqr()).sum::<f64>() / pts.len() as f64;
            assert!((p - 1.0).abs() < 1e-12);
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
            for _ in 0..200 {
                let (s, b) = m.draw(&mut rng);
                assert_eq!(m.decide(s), b);
            }
        }
    }
}
