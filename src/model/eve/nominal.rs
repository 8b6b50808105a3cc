//! The paper's Eve: at her nominal position `eve_xy_m`, known to Alice.

use super::EveModel;
use crate::model::link::SlotLink;
use crate::model::schedule::Schedule;
use crate::model::system::{Point, System};

pub(super) const NAME: &str = "nominal";

/// Eve exactly at `System::eve` (paper eqs. (8)-(11)).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Nominal;

impl EveModel for Nominal {
    fn name(&self) -> &str {
        NAME
    }

    fn link(&self, sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> SlotLink {
        SlotLink::at(sys, w, pa, pb, alpha)
    }

    /// One term: `f = ||ws - e/H||^2`, `grad f = 2 (ws - e/H)` (paper's (P5) bound).
    fn distance_terms_scaled(&self, sys: &System, ws: Point) -> Vec<(f64, Point)> {
        vec![nominal_term(sys, sys.eve, ws)]
    }

    fn asr(&self, s: &Schedule, sys: &System) -> f64 {
        s.asr(sys)
    }
}

/// `(||ws - e/H||^2, 2 (ws - e/H))` for Eve at `e` (m), `ws` scaled by `H`.
pub(super) fn nominal_term(sys: &System, e: Point, ws: Point) -> (f64, Point) {
    let e = [e[0] / sys.height, e[1] / sys.height];
    let dx = ws[0] - e[0];
    let dy = ws[1] - e[1];
    (dx * dx + dy * dy, [2.0 * dx, 2.0 * dy])
}
