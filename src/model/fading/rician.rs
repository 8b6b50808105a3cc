//! Rician block fading (docs/impairments.md section 3): `h = c (sqrt(K/(K+1))
//! + sqrt(1/(K+1)) w e^{-j arg c})`, `w ~ CN(0,1)`; in the amplitude
//! `r = |sqrt(K) + w|`, `X = r^2 / (K + 1)` and r has the density
//! `2 r e^{-(r^2+K)} I0(2 sqrt(K) r)` (docs/impairments.md eq. (R4)).

use super::{GainLaw, GainSource};
use crate::model::quadrature::bessel_i0_scaled;
use crate::model::units::num;
use num_complex::Complex64;
use std::f64::consts::FRAC_1_SQRT_2;

/// Above this linear K-factor the rule is the LoS point mass: x = |sqrt K + w|^2 /
/// (K + 1) has standard deviation sqrt(2K + 1) / (K + 1) < 1.5e-16, below the
/// resolution of an f64 at 1, and the panels around sqrt K would lose every digit
/// (docs/impairments.md section 4).
pub const K_POINT_MASS: f64 = 1e32;

/// The Rician law with linear K-factor `k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rician {
    k: f64,
    /// sqrt(K): the LoS amplitude.
    sk: f64,
    /// sqrt(K/(K+1)) and sqrt(1/(K+1)): the weights of the LoS and scattered parts.
    los_weight: f64,
    scatter_weight: f64,
}

impl Rician {
    /// Linear K >= 0 (+inf or above [`K_POINT_MASS`] = the LoS point mass); None for NaN or K < 0.
    pub fn new(k: f64) -> Option<Self> {
        if k.is_nan() || k < 0.0 {
            return None;
        }
        let k = if k > K_POINT_MASS { f64::INFINITY } else { k };
        Some(Rician {
            k,
            sk: k.sqrt(),
            los_weight: (k / (k + 1.0)).sqrt(),
            scatter_weight: (1.0 / (k + 1.0)).sqrt(),
        })
    }

    /// The linear K-factor.
    pub fn k(&self) -> f64 {
        self.k
    }
}

/// One CN(0, 1) draw (two standard normals, real part first).
#[inline(always)]
fn cn(src: &mut dyn GainSource) -> Complex64 {
    let re = src.normal();
    let im = src.normal();
    Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2)
}

impl GainLaw for Rician {
    fn is_point_mass(&self) -> bool {
        self.k == f64::INFINITY
    }
    /// 2 r exp(-(r - sqrt K)^2) I0e(2 sqrt(K) r) = 2 r e^{-(r^2+K)} I0(2 sqrt(K) r).
    fn density(&self, r: f64) -> f64 {
        let sk = self.sk;
        2.0 * r * (-(r - sk) * (r - sk)).exp() * bessel_i0_scaled(2.0 * sk * r)
    }
    fn centre(&self) -> f64 {
        self.sk
    }
    fn denom(&self) -> f64 {
        self.k + 1.0
    }
    /// c sqrt(K/(K+1)) + w |c| sqrt(1/(K+1)), w ~ CN(0,1).
    #[inline]
    fn fade(&self, c: Complex64, src: &mut dyn GainSource) -> Complex64 {
        let w = cn(src);
        c * self.los_weight + w * (c.norm() * self.scatter_weight)
    }
    /// |sqrt(K) + w|^2 / (K + 1).
    fn power_gain(&self, src: &mut dyn GainSource) -> f64 {
        let (re, im) = (src.normal(), src.normal());
        let (a, b) = (self.sk + re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2);
        (a * a + b * b) / (self.k + 1.0)
    }
    fn describe(&self) -> String {
        format!(
            "Rician block fading K = {} dB on the air-to-ground links",
            num(10.0 * self.k.log10())
        )
    }
    /// rician_k, and rician_k_db when K > 0.
    fn attributes(&self) -> Vec<(&'static str, f64)> {
        let mut v = vec![("rician_k", self.k)];
        if self.k > 0.0 {
            v.push(("rician_k_db", 10.0 * self.k.log10()));
        }
        v
    }
}
