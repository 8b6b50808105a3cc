//! Channel gains, closed-form SINRs and secrecy rates (paper eqs. (9)-(11);
//! model.md "Closed forms", in the division-free forms valid at alpha = 1).

use super::system::{Point, System};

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

/// The per-slot link quantities that the closed forms need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotLink {
    /// Alice's power Pa (W).
    pub pa: f64,
    /// Bob's AN power Pb (W).
    pub pb: f64,
    /// Share of Alice's power on the information symbol.
    pub alpha: f64,
    /// Alice-Bob gain h_ab (= h_ba by reciprocity).
    pub h_ab: f64,
    /// Alice-Eve gain h_ae.
    pub h_ae: f64,
}

impl SlotLink {
    /// The link of slot with UAV position `w` and powers `pa`, `pb`, split `alpha`.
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
