//! Several non-colluding Eves (`geometry.eve_xy_m` and
//! `geometry.extra_eves_xy_m`), each anywhere in her disk of radius r (r = 0:
//! at her position); per slot the design is judged against the worst of them,
//! `(C_B - max_k C_Ek)^+` (docs/robust-eve.md section 4).
//!
//! Eve's SINR `a Pa h / ((1 - a) Pa h + 1)` increases with her gain `h` for
//! every power and split, so the worst Eve of a slot is the one of largest
//! `h_ae` whatever the powers: the power and split blocks see her link, and
//! the trajectory step one convex distance term per Eve (the epigraph of
//! docs/solver.md, "Several Eve terms").

use super::disk::disk_term;
use super::{EveModel, EveSpec};
use crate::model::eve_region::disk_distance_sq;
use crate::model::link::{SlotLink, los_gain};
use crate::model::system::{Point, System};

pub(super) const NAME: &str = "worst-of-several";

/// The worst of several Eves, each within `radius` m of her position.
#[derive(Debug, Clone, PartialEq)]
pub struct WorstOfSeveral {
    /// The Eves' nominal horizontal positions (m), the scenario's Eve first.
    pub positions: Vec<Point>,
    /// Each Eve's uncertainty radius r (m), finite and >= 0.
    pub radius: f64,
    name: String,
}

impl WorstOfSeveral {
    /// The model of `spec`'s Eves, named `worst-of-N` (`worst-of-N-disks` with r > 0), each with the disk of radius `radius` (m;
    /// 0 for the nominal design, `spec.radius` for the robust one).
    pub fn new(spec: &EveSpec, radius: f64) -> Self {
        let radius = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            0.0
        };
        let n = spec.positions.len();
        WorstOfSeveral {
            // Short enough for the `solve` table's "designed for" column.
            name: match radius > 0.0 {
                false => format!("worst-of-{n}"),
                true => format!("worst-of-{n}-disks"),
            },
            positions: spec.positions.clone(),
            radius,
        }
    }

    /// The index of the worst Eve for the UAV at `w` (m): the one whose disk
    /// comes nearest (largest `h_ae`); ties go to the lowest index.
    pub fn worst_index(&self, w: Point) -> usize {
        let mut best = (0, f64::INFINITY);
        for (k, &e) in self.positions.iter().enumerate() {
            let d = disk_distance_sq(w, e, self.radius);
            if d < best.1 {
                best = (k, d);
            }
        }
        best.0
    }

    /// Eve `k`'s gain `gamma0 / (max(||w - e_k|| - r, 0)^2 + H^2)` at `w` (m).
    pub fn gain(&self, sys: &System, w: Point, k: usize) -> f64 {
        let d = disk_distance_sq(w, self.positions[k], self.radius);
        los_gain(sys.gamma0, d + sys.height * sys.height)
    }
}

impl EveModel for WorstOfSeveral {
    fn name(&self) -> &str {
        &self.name
    }

    /// The link with the worst Eve's gain `max_k h_ae,k` (her SINR is the largest).
    fn link(&self, sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> SlotLink {
        SlotLink {
            h_ae: self.gain(sys, w, self.worst_index(w)),
            ..SlotLink::at(sys, w, pa, pb, alpha)
        }
    }

    /// One term per Eve: `f_k = max(||ws - e_k/H|| - r/H, 0)^2`, convex.
    fn distance_terms_scaled(&self, sys: &System, ws: Point) -> Vec<(f64, Point)> {
        self.positions
            .iter()
            .map(|&e| disk_term(sys, e, self.radius, ws))
            .collect()
    }
}
