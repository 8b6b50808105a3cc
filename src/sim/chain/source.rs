//! The source module: the information symbol (with its bits) and Bob's AN
//! symbol z, drawn in this order for every channel use (docs/extending-sim.md),
//! formed from the chain's block of normals (`sim::normal_block`).

use crate::sim::modulation::Modulation;
use crate::sim::normal::standard_normal;
use num_complex::Complex64;
use rand::Rng;
use std::f64::consts::FRAC_1_SQRT_2;

/// One CN(0, 1) draw (two standard normals, real part first).
#[inline(always)]
pub fn cn<R: Rng + ?Sized>(rng: &mut R) -> Complex64 {
    let re = standard_normal(rng);
    let im = standard_normal(rng);
    Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2)
}

/// What the source emits for one channel use.
#[derive(Debug, Clone, Copy)]
pub struct Emitted {
    /// Alice's information symbol s (E|s|^2 = 1).
    pub s: Complex64,
    /// The bits of s (0 for Gaussian symbols).
    pub bits: u64,
    /// Bob's artificial-noise symbol z ~ CN(0, 1) (phase I).
    pub z: Complex64,
}

/// The information source and Bob's AN generator.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Source {
    pub modulation: Modulation,
}

impl Source {
    /// s (and its bits), then z, from the chain's draws: Gaussian s from the
    /// first two CN(0, 1/2)-component normals of `nu`, z from the next two; a
    /// finite-alphabet s from the top bits of `word`, z from `nu[0..2]`.
    #[inline(always)]
    pub(crate) fn emit(&self, word: u64, nu: &[f64]) -> Emitted {
        if self.modulation.bits_per_symbol() == 0 {
            Emitted {
                s: Complex64::new(nu[0], nu[1]),
                bits: 0,
                z: Complex64::new(nu[2], nu[3]),
            }
        } else {
            let (s, bits) = self.modulation.symbol_of_word(word);
            Emitted {
                s,
                bits,
                z: Complex64::new(nu[0], nu[1]),
            }
        }
    }

    /// Normals per symbol: 4 (s, z) with Gaussian symbols, 2 (z) otherwise.
    pub(crate) fn normals(&self) -> usize {
        if self.modulation.bits_per_symbol() == 0 {
            4
        } else {
            2
        }
    }
}
