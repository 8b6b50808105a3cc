//! Channel gains, closed-form SINRs and secrecy rates (paper eqs. (9)-(11);
//! model.md "Closed forms", in the division-free forms valid at alpha = 1).

use super::system::{Point, System};
use super::system_spec::check;
use crate::error::Result;

/// Squared 3-D distance from the UAV at `w` (height `h`) to ground point `g`.
pub fn distance_sq(w: Point, g: Point, h: f64) -> f64 {
    let dx = w[0] - g[0];
    let dy = w[1] - g[1];
    dx * dx + dy * dy + h * h
}

/// Normalised LoS gain h = gamma0 / d^2 (paper eq. (8)).
pub fn los_gain(gamma0: f64, d_sq: f64) -> f64 {
    gamma0 / d_sq
}

/// Mean of the exponential G2G power gain |g_be|^2 = gamma0 / d_be^eta (paper, phase I).
pub fn g2g_mean_gain(gamma0: f64, d_be: f64, eta: f64) -> f64 {
    gamma0 / d_be.powf(eta)
}

/// The per-slot link quantities that the closed forms need. Built from
/// outside the crate by [`SlotLink::new`] (checked) or [`SlotLink::at`]; the
/// crate's hot paths (the solver, the simulator) build it unchecked through
/// the `pub(crate)` fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotLink {
    /// Alice's power Pa (W).
    pub(crate) pa: f64,
    /// Bob's AN power Pb (W).
    pub(crate) pb: f64,
    /// Share of Alice's power on the information symbol.
    pub(crate) alpha: f64,
    /// Alice-Bob gain h_ab (= h_ba by reciprocity).
    pub(crate) h_ab: f64,
    /// Alice-Eve gain h_ae.
    pub(crate) h_ae: f64,
}

impl SlotLink {
    /// A link from its quantities: powers `pa`, `pb` (W) and gains `h_ab`,
    /// `h_ae` finite and >= 0, the split `alpha` in [0, 1]; the error names
    /// the field (`link.pa`, ...) and the allowed range.
    pub fn new(pa: f64, pb: f64, alpha: f64, h_ab: f64, h_ae: f64) -> Result<SlotLink> {
        let fields = [
            ("link.pa", pa, f64::INFINITY, "finite and >= 0 W"),
            ("link.pb", pb, f64::INFINITY, "finite and >= 0 W"),
            ("link.alpha", alpha, 1.0, "[0, 1]"),
            ("link.h_ab", h_ab, f64::INFINITY, "finite and >= 0"),
            ("link.h_ae", h_ae, f64::INFINITY, "finite and >= 0"),
        ];
        for (field, v, hi, allowed) in fields {
            check(field, v, (0.0..=hi).contains(&v), allowed)?;
        }
        Ok(SlotLink {
            pa,
            pb,
            alpha,
            h_ab,
            h_ae,
        })
    }

    /// Alice's power Pa (W).
    pub fn pa(&self) -> f64 {
        self.pa
    }

    /// Bob's AN power Pb (W).
    pub fn pb(&self) -> f64 {
        self.pb
    }

    /// Share of Alice's power on the information symbol.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Alice-Bob gain h_ab (= h_ba by reciprocity).
    pub fn h_ab(&self) -> f64 {
        self.h_ab
    }

    /// Alice-Eve gain h_ae.
    pub fn h_ae(&self) -> f64 {
        self.h_ae
    }

    /// The link of slot with UAV position `w` and powers `pa`, `pb`, split
    /// `alpha` (unchecked: the gains come from `sys`, the rest as given).
    pub fn at(sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> Self {
        SlotLink {
            pa,
            pb,
            alpha,
            h_ab: los_gain(sys.gamma0, distance_sq(w, sys.bob, sys.height)),
            h_ae: los_gain(sys.gamma0, distance_sq(w, sys.eve, sys.height)),
        }
    }

    /// 1 + gamma_B = (1 + g1 + g2 + a g1 g2) / (1 + g2 + (1 - a) g1), g1 = Pa h_ab, g2 = Pb h_ab.
    pub fn one_plus_sinr_bob(&self) -> f64 {
        let g1 = self.pa * self.h_ab;
        let g2 = self.pb * self.h_ab;
        let a = self.alpha;
        (1.0 + g1 + g2 + a * g1 * g2) / (1.0 + g2 + (1.0 - a) * g1)
    }

    /// 1 + gamma_E = (1 + g3) / (1 + (1 - a) g3), g3 = Pa h_ae (Eve ignores phase I).
    pub fn one_plus_sinr_eve(&self) -> f64 {
        let g3 = self.pa * self.h_ae;
        (1.0 + g3) / (1.0 + (1.0 - self.alpha) * g3)
    }

    /// gamma_B = a g1 (g2 + 1) / (g2 + (1 - a) g1 + 1) (paper eq. (9)).
    pub fn sinr_bob(&self) -> f64 {
        let g1 = self.pa * self.h_ab;
        let g2 = self.pb * self.h_ab;
        let a = self.alpha;
        a * g1 * (g2 + 1.0) / (g2 + (1.0 - a) * g1 + 1.0)
    }

    /// gamma_E = a g3 / ((1 - a) g3 + 1) (paper eq. (10)).
    pub fn sinr_eve(&self) -> f64 {
        let g3 = self.pa * self.h_ae;
        let a = self.alpha;
        a * g3 / ((1.0 - a) * g3 + 1.0)
    }

    /// Signed secrecy rate before [.]^+, in bit/s/Hz with the 1/2 pre-log:
    /// 0.5 (log2(1 + gamma_B) - log2(1 + gamma_E)).
    pub fn secrecy_rate_signed(&self) -> f64 {
        0.5 * (self.one_plus_sinr_bob().log2() - self.one_plus_sinr_eve().log2())
    }

    /// R_sec = 0.5 [log2(1 + gamma_B) - log2(1 + gamma_E)]^+ (paper eq. (11)).
    pub fn secrecy_rate(&self) -> f64 {
        secrecy_rate_from_sinr(self.sinr_bob(), self.sinr_eve())
    }
}

/// 0.5 [log2(1 + gamma_B) - log2(1 + gamma_E)]^+ (paper eq. (11)).
pub fn secrecy_rate_from_sinr(gamma_b: f64, gamma_e: f64) -> f64 {
    (0.5 * (gamma_b.ln_1p() - gamma_e.ln_1p()) / std::f64::consts::LN_2).max(0.0)
}
