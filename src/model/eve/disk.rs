//! The worst-case Eve over a horizontal disk of radius r around her nominal
//! position: per slot the disk's nearest point to the UAV (docs/robust-eve.md
//! section 2; closed forms in `model::eve_region`).

use super::EveModel;
use super::nominal::nominal_term;
use crate::model::eve_region::{
    disk_distance_sq, disk_distance_sq_gradient, worst_case_asr, worst_case_link,
};
use crate::model::link::SlotLink;
use crate::model::schedule::Schedule;
use crate::model::system::{Point, System};

pub(super) const NAME: &str = "worst-case-disk";

/// Eve anywhere within `r` metres of `System::eve`; the design is judged at
/// her worst point. With `r = 0` every method is [`super::Nominal`]'s, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstCaseDisk {
    /// Disk radius r (m), finite and >= 0.
    pub radius: f64,
}

impl WorstCaseDisk {
    /// The disk model of radius `r` (m); a negative or non-finite `r` is
    /// treated as 0 (the scenario rejects it before it gets here).
    pub fn new(r: f64) -> Self {
        WorstCaseDisk {
            radius: if r.is_finite() && r > 0.0 { r } else { 0.0 },
        }
    }
}

impl EveModel for WorstCaseDisk {
    fn name(&self) -> &str {
        NAME
    }

    /// h_ae,wc = gamma0 / (max(||w - e|| - r, 0)^2 + H^2) (docs/robust-eve.md (E2)).
    fn link(&self, sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> SlotLink {
        worst_case_link(sys, w, pa, pb, alpha, self.radius)
    }

    /// One term: `f = max(||ws - e/H|| - r/H, 0)^2` and its gradient
    /// (docs/robust-eve.md (E1), (E3)).
    fn distance_terms_scaled(&self, sys: &System, ws: Point) -> Vec<(f64, Point)> {
        vec![disk_term(sys, sys.eve, self.radius, ws)]
    }

    fn asr(&self, s: &Schedule, sys: &System) -> f64 {
        worst_case_asr(s, sys, self.radius)
    }
}

/// Eve term of the disk of radius `r` (m) around `e` (m) at the scaled `ws`:
/// `(max(||ws - e/H|| - r/H, 0)^2, gradient)`; `r = 0` is the nominal term.
pub(super) fn disk_term(sys: &System, e: Point, r: f64, ws: Point) -> (f64, Point) {
    if r == 0.0 {
        return nominal_term(sys, e, ws);
    }
    let e = [e[0] / sys.height, e[1] / sys.height];
    let r = r / sys.height;
    (
        disk_distance_sq(ws, e, r),
        disk_distance_sq_gradient(ws, e, r),
    )
}
