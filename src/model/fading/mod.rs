//! Small-scale fading of the three air-to-ground links: one gain law per file
//! (sampler and law together) and the registry [`FadingSpec`] that names them
//! (docs/impairments.md sections 3-4 and 6; docs/extending-fading.md).
//!
//! A law is the distribution of the normalised power gain `X = |h|^2 / E|h|^2`
//! (unit mean), written through an amplitude variable `t >= 0` with
//! `X = t^2 / denom`: its (unnormalised) density in `t`, where the bulk lies,
//! and how to draw a block's coefficient. [`GainRule`] turns any law into the
//! quadrature rule, CDF and partial expectations that the ergodic rates, the
//! secrecy outage, the FBL averages and the joint Eve's expectations use.

mod ergodic;
mod los;
mod nakagami;
mod rician;
mod rule;

pub use ergodic::{
    ErgodicRates, ergodic_rates, ergodic_secrecy_rate, sinr_bob_fading, sinr_eve_fading,
};
pub(crate) use ergodic::{ln_one_plus_sinr, sinr_form};
pub use los::Los;
pub use nakagami::{MAX_NAKAGAMI_M, MIN_NAKAGAMI_M, Nakagami};
pub use rician::{K_POINT_MASS, Rician};
pub use rule::{GainRule, RuleLayout};

use num_complex::Complex64;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// The random numbers a law's sampler consumes (the simulator supplies them
/// from its keyed streams; docs/statistics.md "Random streams").
pub trait GainSource {
    /// One N(0, 1) draw.
    fn normal(&mut self) -> f64;
    /// One uniform draw in (0, 1].
    fn uniform(&mut self) -> f64;
}

/// A gain law: the density of the amplitude variable t (X = t^2 / denom) and
/// its sampler (docs/extending-fading.md).
pub trait GainLaw: std::fmt::Debug + Send + Sync {
    /// True when X = 1 surely (LoS): the rule is the point mass, the channel the paper's.
    fn is_point_mass(&self) -> bool {
        false
    }
    /// The density of t up to a constant factor (the rule normalises it).
    fn density(&self, t: f64) -> f64;
    /// Where the bulk of t lies: the rule's panels cover centre +- `RuleLayout::tail`.
    fn centre(&self) -> f64;
    /// denom in X = t^2 / denom.
    fn denom(&self) -> f64;
    /// The faded coefficient of a block from the link's LoS coefficient `c`
    /// (E|h|^2 = |c|^2), drawing from `src`.
    fn fade(&self, c: Complex64, src: &mut dyn GainSource) -> Complex64;
    /// One draw of the normalised power gain X.
    fn power_gain(&self, src: &mut dyn GainSource) -> f64;
    /// One line for the run's description, e.g. "Rician block fading K = 6 dB".
    fn describe(&self) -> String;
    /// The law's parameters as (name, value) for the output files' attributes.
    fn attributes(&self) -> Vec<(&'static str, f64)>;
}

/// The validated fading of the simulated air-to-ground links: the registry
/// of gain laws (a new law is a file and a variant here).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FadingSpec {
    /// No small-scale fading (the paper).
    #[default]
    Los,
    /// Rician with a linear K-factor (`channel.rician_k_db`).
    Rician(Rician),
    /// Nakagami-m (`channel.nakagami_m`).
    Nakagami(Nakagami),
}

impl FadingSpec {
    /// The law behind the spec (the registry's one dispatch).
    pub fn law(&self) -> &dyn GainLaw {
        match self {
            FadingSpec::Los => &Los,
            FadingSpec::Rician(l) => l,
            FadingSpec::Nakagami(l) => l,
        }
    }

    /// Rician with linear K >= 0 (LoS above [`K_POINT_MASS`]); None for NaN or K < 0.
    pub fn rician(k: f64) -> Option<Self> {
        Rician::new(k).map(|l| {
            if l.is_point_mass() {
                FadingSpec::Los
            } else {
                FadingSpec::Rician(l)
            }
        })
    }

    /// Nakagami-m; None outside [`MIN_NAKAGAMI_M`]..=[`MAX_NAKAGAMI_M`].
    pub fn nakagami(m: f64) -> Option<Self> {
        Nakagami::new(m).map(FadingSpec::Nakagami)
    }

    /// True when the links fade (anything but LoS).
    pub fn is_faded(&self) -> bool {
        !self.law().is_point_mass()
    }
}

/// As a map of the law's attributes (`{}` for LoS; e.g. `{"rician_k": 3.98}`),
/// flattened into the run's impairments in JSON.
impl Serialize for FadingSpec {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let attrs = self.law().attributes();
        let mut map = ser.serialize_map(Some(attrs.len()))?;
        for (k, v) in attrs {
            map.serialize_entry(k, &v)?;
        }
        map.end()
    }
}
