//! No small-scale fading: X = 1 surely (the paper's LoS channel).

use super::{GainLaw, GainSource};
use num_complex::Complex64;

/// The LoS law: the point mass at X = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Los;

impl GainLaw for Los {
    fn is_point_mass(&self) -> bool {
        true
    }
    fn density(&self, _t: f64) -> f64 {
        0.0
    }
    fn centre(&self) -> f64 {
        1.0
    }
    fn denom(&self) -> f64 {
        1.0
    }
    fn fade(&self, c: Complex64, _src: &mut dyn GainSource) -> Complex64 {
        c
    }
    fn power_gain(&self, _src: &mut dyn GainSource) -> f64 {
        1.0
    }
    fn describe(&self) -> String {
        String::new()
    }
    fn attributes(&self) -> Vec<(&'static str, f64)> {
        vec![]
    }
}
