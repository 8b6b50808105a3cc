//! Nakagami-m block fading (docs/impairments.md section 6): the power gain
//! `X = |h|^2 / E|h|^2 ~ Gamma(m, 1/m)` (unit mean), m >= 1/2, independent
//! across links and blocks; the amplitude variable `t = sqrt(m X)` has the
//! density `2 t^{2m-1} e^{-t^2} / Gamma(m)` (eq. (N1)). m = 1 is Rayleigh
//! (Rician K = 0). The block coefficient keeps the LoS phase: every receiver
//! knows or estimates each block's coefficient, so only |h|^2 matters.

use super::{GainLaw, GainSource};
use crate::model::units::num;
use num_complex::Complex64;

/// Smallest shape m (the Nakagami family's own bound: below it the
/// amplitude density is not of the family).
pub const MIN_NAKAGAMI_M: f64 = 0.5;
/// Largest shape m accepted: X has standard deviation 1/sqrt(m) = 0.01 there,
/// already close to LoS, and the rule's panels stay accurate (tested up to it).
pub const MAX_NAKAGAMI_M: f64 = 1e4;

/// The Nakagami-m law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nakagami {
    m: f64,
    /// 2m - 1 and the mode t0 = sqrt(m - 1/2) of the amplitude density.
    exponent: f64,
    mode: f64,
    /// Marsaglia-Tsang constants of Gamma(a, 1), a = m (m >= 1) or m + 1.
    d: f64,
    c: f64,
}

impl Nakagami {
    /// The law for shape m in [`MIN_NAKAGAMI_M`]..=[`MAX_NAKAGAMI_M`]; None outside (or NaN).
    pub fn new(m: f64) -> Option<Self> {
        if !(MIN_NAKAGAMI_M..=MAX_NAKAGAMI_M).contains(&m) {
            return None;
        }
        let a = if m >= 1.0 { m } else { m + 1.0 };
        let d = a - 1.0 / 3.0;
        Some(Nakagami {
            m,
            exponent: 2.0 * m - 1.0,
            mode: (m - 0.5).sqrt(),
            d,
            c: 1.0 / (9.0 * d).sqrt(),
        })
    }

    /// The shape m.
    pub fn m(&self) -> f64 {
        self.m
    }

    /// One Gamma(m, 1) draw: Marsaglia and Tsang's squeeze-and-reject for
    /// shape >= 1, and Gamma(m + 1) U^{1/m} below (docs/impairments.md eq. (N4)).
    fn gamma_draw(&self, src: &mut dyn GainSource) -> f64 {
        let g = loop {
            let x = src.normal();
            let v = 1.0 + self.c * x;
            if v <= 0.0 {
                continue;
            }
            let v = v * v * v;
            let u = src.uniform();
            let x2 = x * x;
            if u < 1.0 - 0.0331 * x2 * x2 || u.ln() < 0.5 * x2 + self.d * (1.0 - v + v.ln()) {
                break self.d * v;
            }
        };
        if self.m >= 1.0 {
            g
        } else {
            g * src.uniform().powf(1.0 / self.m)
        }
    }
}

impl GainLaw for Nakagami {
    /// t^{2m-1} e^{-t^2} relative to its value at the mode t0 (eq. (N1); the
    /// ratio keeps every m in range, the rule normalises it).
    fn density(&self, t: f64) -> f64 {
        if self.exponent == 0.0 {
            return (-t * t).exp();
        }
        if t <= 0.0 {
            return 0.0;
        }
        (self.exponent * (t / self.mode).ln() - (t * t - self.mode * self.mode)).exp()
    }
    /// sqrt(max(m - 1, 0)): 0 at m = 1, so that the rule's panels are Rayleigh's (Rician K = 0).
    fn centre(&self) -> f64 {
        (self.m - 1.0).max(0.0).sqrt()
    }
    fn denom(&self) -> f64 {
        self.m
    }
    /// c sqrt(X), X ~ Gamma(m, 1/m).
    fn fade(&self, c: Complex64, src: &mut dyn GainSource) -> Complex64 {
        c * self.power_gain(src).sqrt()
    }
    fn power_gain(&self, src: &mut dyn GainSource) -> f64 {
        self.gamma_draw(src) / self.m
    }
    fn describe(&self) -> String {
        format!(
            "Nakagami-m block fading m = {} on the air-to-ground links",
            num(self.m)
        )
    }
    fn attributes(&self) -> Vec<(&'static str, f64)> {
        vec![("nakagami_m", self.m)]
    }
}
