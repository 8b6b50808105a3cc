//! Eve models: who the design protects against (docs/extending.md, "Eve
//! model"). One type per model behind [`EveModel`]; the solver and the
//! reports see only the trait. Adding a model = a new file here and a line in
//! [`REGISTRY`].

mod disk;
mod nominal;

pub use disk::WorstCaseDisk;
pub use nominal::Nominal;

use super::link::SlotLink;
use super::schedule::Schedule;
use super::system::{Point, System};
use std::fmt;
use std::sync::Arc;

/// What the solver and the reports need to know about Eve.
pub trait EveModel: fmt::Debug + Send + Sync {
    /// The model's name, written next to every ASR computed against it.
    fn name(&self) -> &str;

    /// The slot link with this Eve's gain h_ae at UAV position `w` (m): the
    /// data of (P2) and (P4) and of the true rate (eq. (11)).
    fn link(&self, sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> SlotLink;

    /// Eve's term of the trajectory step: `(f(ws), grad f(ws))` of the convex
    /// function `f` with `h_ae = gamma0 / (H^2 (f + 1))`, in units of the
    /// height (`ws = w / H`, `f` = squared horizontal distance / H^2). Its
    /// tangent is the minorant (docs/solver.md, "Eve term"; docs/robust-eve.md (E3)).
    fn distance_sq_scaled(&self, sys: &System, ws: Point) -> (f64, Point);

    /// The link of slot `n` of `s` against this Eve.
    fn slot_link(&self, s: &Schedule, sys: &System, n: usize) -> SlotLink {
        self.link(sys, s.position(n), s.pa[n], s.pb[n], s.alpha[n])
    }

    /// Per-slot secrecy rates against this Eve (eq. (11), bit/s/Hz).
    fn secrecy_rates(&self, s: &Schedule, sys: &System) -> Vec<f64> {
        (0..s.len())
            .map(|n| self.slot_link(s, sys, n).secrecy_rate())
            .collect()
    }

    /// The ASR (1/N) sum_n R_sec[n] against this Eve (problem (P)).
    fn asr(&self, s: &Schedule, sys: &System) -> f64 {
        if s.is_empty() {
            return 0.0;
        }
        self.secrecy_rates(s, sys).iter().sum::<f64>() / s.len() as f64
    }
}

/// A shared handle on an Eve model.
pub type SharedEve = Arc<dyn EveModel>;

/// A registry entry: the model's name and its constructor from the radius of
/// Eve's uncertainty disk `r` (m, `geometry.eve_uncertainty_m`).
pub struct EveEntry {
    pub name: &'static str,
    pub build: fn(r: f64) -> SharedEve,
}

/// Every Eve model, by name.
pub const REGISTRY: &[EveEntry] = &[
    EveEntry {
        name: nominal::NAME,
        build: |_| Arc::new(Nominal),
    },
    EveEntry {
        name: disk::NAME,
        build: |r| Arc::new(WorstCaseDisk::new(r)),
    },
];

/// The registered model `name` for uncertainty radius `r` (m).
pub fn eve_model(name: &str, r: f64) -> Option<SharedEve> {
    REGISTRY
        .iter()
        .find(|e| e.name == name)
        .map(|e| (e.build)(r))
}
