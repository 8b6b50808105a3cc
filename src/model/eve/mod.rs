//! Eve models: who the design protects against (docs/extending.md, "Eve
//! model"). One type per model behind [`EveModel`]; the solver and the
//! reports see only the trait. Adding a model = a new file here and a line in
//! [`REGISTRY`].

mod disk;
mod nominal;
mod several;

pub use disk::WorstCaseDisk;
pub use nominal::Nominal;
pub use several::WorstOfSeveral;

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

    /// Eve's terms of the trajectory step: per term `k`, `(f_k(ws), grad f_k(ws))`
    /// of a convex function `f_k`, with the worst Eve's gain
    /// `h_ae = gamma0 / (H^2 (min_k f_k + 1))` (the `h_ae` of [`EveModel::link`]), in
    /// units of the height (`ws = w / H`, `f_k` = squared horizontal distance / H^2).
    /// Each tangent gives a minorant; their minimum is the slot's Eve part
    /// (docs/solver.md, "Eve term" and "Several Eve terms"; docs/robust-eve.md (E3)).
    /// At least one term.
    fn distance_terms_scaled(&self, sys: &System, ws: Point) -> Vec<(f64, Point)>;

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

/// Everything an Eve model may need, built once from the scenario
/// (`Scenario::eve_spec`): the Eves' nominal positions and their uncertainty radius.
#[derive(Debug, Clone, PartialEq)]
pub struct EveSpec {
    /// Horizontal positions (m): `geometry.eve_xy_m` first, then
    /// `geometry.extra_eves_xy_m`; at least one.
    pub positions: Vec<Point>,
    /// Each Eve's uncertainty radius r (m, `geometry.eve_uncertainty_m`).
    pub radius: f64,
}

impl EveSpec {
    /// The paper's single Eve at `sys.eve()` with uncertainty radius `r` (m).
    pub fn single(sys: &System, r: f64) -> Self {
        EveSpec {
            positions: vec![sys.eve],
            radius: r,
        }
    }

    /// Whether there is more than one Eve.
    pub fn is_several(&self) -> bool {
        self.positions.len() > 1
    }
}

/// A registry entry: the model's name and its constructor from the scenario's
/// [`EveSpec`] (a model keeps the parameters it needs).
pub struct EveEntry {
    pub name: &'static str,
    pub build: fn(&EveSpec) -> SharedEve,
}

/// Every Eve model, by name. With several Eves in the spec, the paper's and
/// the disk model become the worst of several (each Eve nominal / in her disk).
pub const REGISTRY: &[EveEntry] = &[
    EveEntry {
        name: nominal::NAME,
        build: |s| match s.is_several() {
            false => Arc::new(Nominal),
            true => Arc::new(WorstOfSeveral::new(s, 0.0)),
        },
    },
    EveEntry {
        name: disk::NAME,
        build: |s| match s.is_several() {
            false => Arc::new(WorstCaseDisk::new(s.radius)),
            true => Arc::new(WorstOfSeveral::new(s, s.radius)),
        },
    },
    EveEntry {
        name: several::NAME,
        build: |s| Arc::new(WorstOfSeveral::new(s, s.radius)),
    },
];

/// The registered model `name` built from `spec`.
pub fn eve_model(name: &str, spec: &EveSpec) -> Option<SharedEve> {
    REGISTRY
        .iter()
        .find(|e| e.name == name)
        .map(|e| (e.build)(spec))
}
