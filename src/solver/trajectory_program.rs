//! The conic program of one trajectory step (docs/solver.md, "Trajectory
//! step"): the per-slot surrogates of `trajectory_surrogate` and the mobility
//! constraints C1-C3, in clarabel's form `min q'x` s.t. `A x + s = b`, `s` in
//! the cones.
//!
//! # Scaling
//!
//! The variables are the moves `delta = (w - w0) / d_max` (O(1) whatever the
//! coordinates: every hop is at most `d_max`); the gain constants and squared
//! distances are in units of the flying height `H` (`P gamma0 / H^2`); Bob's
//! squared distance is a per-slot ratio `sigma = s / s0`. Every logarithm is taken of
//! its argument divided by the argument's value at the expansion point `w0`
//! (`ln((s + c) / (s0 + c))`, `ln((1 - tau) / sigma0)`, ...), so the exponential
//! cones see arguments near 1 and variables near 0 whatever the SNR; the
//! dropped constants do not move the optimiser (the step's value is computed
//! from `SlotSurrogate` itself).
//!
//! Variables per slot: `delta` (2); for an active slot also `sigma`
//! (`sigma s0 >= ||w - w_b||^2 / H^2 + 1`), the kept concave Bob terms and Eve's.

use super::csc_assembly::csc_from_row_ordered_triplets;
use super::trajectory_surrogate::SlotSurrogate;
use crate::model::{Point, System};
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

/// Affine expressions `constant + sum coef * var` collected into clarabel's
/// `A x + s = b` form (`A = -coef`, `b = constant`), cone by cone.
struct ConeBuilder {
    rows: usize,
    ai: Vec<usize>,
    aj: Vec<usize>,
    av: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

type Affine<'a> = (f64, &'a [(usize, f64)]);

impl ConeBuilder {
    fn new(capacity_rows: usize) -> Self {
        ConeBuilder {
            rows: 0,
            ai: Vec::with_capacity(3 * capacity_rows),
            aj: Vec::with_capacity(3 * capacity_rows),
            av: Vec::with_capacity(3 * capacity_rows),
            b: Vec::with_capacity(capacity_rows),
            cones: Vec::new(),
        }
    }

    fn rows(&mut self, exprs: &[Affine<'_>]) {
        for &(constant, terms) in exprs {
            for &(var, coef) in terms {
                self.ai.push(self.rows);
                self.aj.push(var);
                self.av.push(-coef);
            }
            self.b.push(constant);
            self.rows += 1;
        }
    }

    fn soc(&mut self, exprs: &[Affine<'_>]) {
        self.rows(exprs);
        self.cones
            .push(SupportedConeT::SecondOrderConeT(exprs.len()));
    }

    /// `(x, 1, z)` in the exponential cone: `x <= ln z`.
    fn log(&mut self, x: Affine<'_>, z: Affine<'_>) {
        self.rows(&[x, (1.0, &[]), z]);
        self.cones.push(SupportedConeT::ExponentialConeT());
    }
}

/// The assembled program: `q`, `A`, `b`, the cones, and each slot's `delta`
/// indices; the waypoint is `w0 + unit * delta` (m).
pub(crate) struct Program {
    pub p: CscMatrix<f64>,
    pub q: Vec<f64>,
    pub a: CscMatrix<f64>,
    pub b: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    pub xy: Vec<(usize, usize)>,
    pub origin: Vec<Point>,
    pub unit: f64,
}

/// Bob's kept concave terms of one active slot (variable `is` = sigma): the
/// cones and objective entries of `sum_i ln((s0 sigma + c_i) / (s0 + c_i))`.
fn bob_terms(b: &mut ConeBuilder, q: &mut Vec<f64>, slot: &SlotSurrogate, is: usize) {
    let s0 = slot.s0;
    match slot.concave[..] {
        [c1, c2] => {
            // gm^2 <= X Y, X = (s + c1) / (s0 + c1), Y = (s + c2) / (s0 + c2):
            // one rotated cone and one exponential cone (objective 2 ln gm).
            let (igm, it) = (q.len(), q.len() + 1);
            q.extend([0.0, -2.0]);
            let (kx, ky) = (s0 / (s0 + c1), s0 / (s0 + c2));
            let (x0, y0) = (c1 / (s0 + c1), c2 / (s0 + c2));
            b.soc(&[
                (x0 + y0, &[(is, kx + ky)]),
                (0.0, &[(igm, 2.0)]),
                (x0 - y0, &[(is, kx - ky)]),
            ]);
            b.log((0.0, &[(it, 1.0)]), (0.0, &[(igm, 1.0)]));
        }
        _ => {
            for &c in &slot.concave {
                let it = q.len();
                q.push(-1.0);
                let k = 1.0 / (s0 + c);
                b.log((0.0, &[(it, 1.0)]), (c * k, &[(is, s0 * k)]));
            }
        }
    }
}

/// Eve's term of one active slot (module docs of `trajectory_surrogate`);
/// `ell = d_max / H`, so `v_t - v0 = ell grad_v . delta`.
fn eve_terms(
    b: &mut ConeBuilder,
    q: &mut Vec<f64>,
    slot: &SlotSurrogate,
    (ix, iy): (usize, usize),
    ell: f64,
) {
    let term = &slot.eve[0];
    let g = [term.grad_v[0] * ell, term.grad_v[1] * ell];
    let m0 = term.v0 + slot.c3;
    let u0 = m0 + slot.c2;
    if term.exact {
        // tau (u / u0) >= tau0 = c2 / u0, t_e <= ln((1 - tau) / sigma0).
        let (itau, ite) = (q.len(), q.len() + 1);
        q.extend([0.0, -1.0]);
        let tau0 = slot.c2 / u0;
        let k = 1.0 / u0;
        let uu = [(itau, 1.0), (ix, g[0] * k), (iy, g[1] * k)];
        let ud = [(itau, 1.0), (ix, -g[0] * k), (iy, -g[1] * k)];
        b.soc(&[(1.0, &uu), (2.0 * tau0.sqrt(), &[]), (-1.0, &ud)]);
        let ks = 1.0 / term.sigma0;
        b.log((0.0, &[(ite, 1.0)]), (ks, &[(itau, -ks)]));
    } else {
        // t_e <= ln((v_t + c3) / m0), plus the linear -(v_t - v0) / u0.
        let ite = q.len();
        q.push(-1.0);
        let k = 1.0 / m0;
        b.log(
            (0.0, &[(ite, 1.0)]),
            (1.0, &[(ix, g[0] * k), (iy, g[1] * k)]),
        );
        q[ix] += g[0] / u0;
        q[iy] += g[1] / u0;
    }
}

/// The Eve part of one active slot with several Eve terms: an epigraph
/// variable `T` (objective `-T`) with `T <= e_k(delta)` for every term `k`
/// (docs/solver.md, "Several Eve terms"), each one exponential cone in
/// `T - [affine part of e_k]`; `T` is shifted by `e_ref = min_k e_k(0)` so it is
/// near 0 at `w0`. An exact term adds its `tau_k` (as in `eve_terms`), a
/// short-packet term its `z_k >= m0_k / (v_t,k + c3)` (as in `fbl_terms`).
fn worst_eve_terms(
    b: &mut ConeBuilder,
    q: &mut Vec<f64>,
    slot: &SlotSurrogate,
    (ix, iy): (usize, usize),
    ell: f64,
) {
    let it = q.len();
    q.push(-1.0);
    let fbl = slot.fbl.as_ref();
    // Each term's constant at w0 (nats): ln sigma0_k - k_e / m0_k + (C_k - C_0).
    let at_w0 = |k: usize| {
        let t = &slot.eve[k];
        let m0 = t.v0 + slot.c3;
        t.sigma0.ln() + fbl.map_or(0.0, |f| -f.eve[k] / m0 + (f.constant[k] - f.constant[0]))
    };
    let e_ref = (0..slot.eve.len()).map(at_w0).fold(f64::INFINITY, f64::min);
    for (k, term) in slot.eve.iter().enumerate() {
        let g = [term.grad_v[0] * ell, term.grad_v[1] * ell];
        let m0 = term.v0 + slot.c3;
        let u0 = m0 + slot.c2;
        // x = T + (e_ref - ln sigma0_k - dC_k) [+ linear Eve part] [+ fbl z]: x <= ln(arg).
        let mut x: Vec<(usize, f64)> = vec![(it, 1.0)];
        let dc = fbl.map_or(0.0, |f| f.constant[k] - f.constant[0]);
        let x0 = e_ref - term.sigma0.ln() - dc;
        if let Some(f) = fbl.filter(|f| f.eve[k] > 0.0) {
            let iz = q.len();
            q.push(0.0);
            x.push((iz, f.eve[k] / m0));
            let gz = [g[0] / m0, g[1] / m0];
            b.soc(&[
                (1.0, &[(iz, 1.0), (ix, gz[0]), (iy, gz[1])]),
                (2.0, &[]),
                (-1.0, &[(iz, 1.0), (ix, -gz[0]), (iy, -gz[1])]),
            ]);
        }
        if term.exact {
            // tau (u / u0) >= tau0 = c2 / u0; T - ... <= ln((1 - tau) / sigma0).
            let itau = q.len();
            q.push(0.0);
            let tau0 = slot.c2 / u0;
            let kk = 1.0 / u0;
            let uu = [(itau, 1.0), (ix, g[0] * kk), (iy, g[1] * kk)];
            let ud = [(itau, 1.0), (ix, -g[0] * kk), (iy, -g[1] * kk)];
            b.soc(&[(1.0, &uu), (2.0 * tau0.sqrt(), &[]), (-1.0, &ud)]);
            let ks = 1.0 / term.sigma0;
            b.log((x0, &x), (ks, &[(itau, -ks)]));
        } else {
            // T - ... + (v_t - v0) / u0 <= ln((v_t + c3) / m0).
            x.push((ix, g[0] / u0));
            x.push((iy, g[1] / u0));
            let kk = 1.0 / m0;
            b.log((x0, &x), (1.0, &[(ix, g[0] * kk), (iy, g[1] * kk)]));
        }
    }
}

/// FJTDORA's short-packet terms of one active slot (`fbl_surrogate`), each
/// `-k / (y + d)` with `y` affine as `z >= 1 / Y`, `Y = (y + d) / (y0 + d)`:
/// the rotated cone `z Y >= 1` (`||(2, z - Y)|| <= z + Y`), objective
/// `-k / (y0 + d) z`. Bob's `y = s0 sigma`; Eve's `y = v_t`, `d = c3`.
fn fbl_terms(
    b: &mut ConeBuilder,
    q: &mut Vec<f64>,
    slot: &SlotSurrogate,
    (is, ix, iy): (usize, usize, usize),
    ell: f64,
) {
    let Some(t) = &slot.fbl else { return };
    let s0 = slot.s0;
    for &(k, d) in &t.bob {
        let iz = q.len();
        q.push(k / (s0 + d));
        let (ky, y0) = (s0 / (s0 + d), d / (s0 + d));
        b.soc(&[
            (y0, &[(iz, 1.0), (is, ky)]),
            (2.0, &[]),
            (-y0, &[(iz, 1.0), (is, -ky)]),
        ]);
    }
    if slot.eve.len() == 1 && t.eve[0] > 0.0 {
        let term = &slot.eve[0];
        let m0 = term.v0 + slot.c3;
        let iz = q.len();
        q.push(t.eve[0] / m0);
        let g = [term.grad_v[0] * ell / m0, term.grad_v[1] * ell / m0];
        b.soc(&[
            (1.0, &[(iz, 1.0), (ix, g[0]), (iy, g[1])]),
            (2.0, &[]),
            (-1.0, &[(iz, 1.0), (ix, -g[0]), (iy, -g[1])]),
        ]);
    }
}

/// Assemble the scaled conic program (module docs) around `w0` (m). `trust`,
/// when given, adds `||w - w0|| <= trust * d_max` per slot (the fallback's
/// shorter step).
pub(crate) fn build_program(
    sys: &System,
    slots: &[SlotSurrogate],
    w0: &[Point],
    trust: Option<f64>,
) -> Program {
    let n = slots.len();
    let unit = sys.max_step();
    let ell = unit / sys.height;
    let rel = |a: Point, b: Point| [(a[0] - b[0]) / unit, (a[1] - b[1]) / unit];

    let mut xy = Vec::with_capacity(n);
    let mut q = Vec::with_capacity(7 * n);
    let mut b = ConeBuilder::new(19 * n + 3);
    let mut prev: Option<(usize, usize)> = None;
    for (k, slot) in slots.iter().enumerate() {
        let (ix, iy) = (q.len(), q.len() + 1);
        q.extend([0.0, 0.0]);
        xy.push((ix, iy));
        // C1 / C2: hop from the previous waypoint (or w_i), in units of d_max.
        match prev {
            None => {
                let r = rel(w0[0], sys.start);
                b.soc(&[(1.0, &[]), (r[0], &[(ix, 1.0)]), (r[1], &[(iy, 1.0)])]);
            }
            Some((px, py)) => {
                let r = rel(w0[k], w0[k - 1]);
                b.soc(&[
                    (1.0, &[]),
                    (r[0], &[(ix, 1.0), (px, -1.0)]),
                    (r[1], &[(iy, 1.0), (py, -1.0)]),
                ]);
            }
        }
        prev = Some((ix, iy));
        if let Some(r) = trust {
            b.soc(&[(r, &[]), (0.0, &[(ix, 1.0)]), (0.0, &[(iy, 1.0)])]);
        }
        if !slot.active {
            continue;
        }
        let is = q.len();
        q.push(slot.slope * slot.s0);
        // sigma >= ||z||^2 + e, z = (w - w_b) / (H sqrt(s0)), e = 1 / s0:
        // ||(2 z, sigma - e - 1)|| <= sigma - e + 1.
        let rs = slot.s0.sqrt();
        let zb = [
            (slot.w0[0] - slot.bob[0]) / rs,
            (slot.w0[1] - slot.bob[1]) / rs,
        ];
        let kz = ell / rs;
        let e = 1.0 / slot.s0;
        b.soc(&[
            (1.0 - e, &[(is, 1.0)]),
            (2.0 * zb[0], &[(ix, 2.0 * kz)]),
            (2.0 * zb[1], &[(iy, 2.0 * kz)]),
            (-1.0 - e, &[(is, 1.0)]),
        ]);
        bob_terms(&mut b, &mut q, slot, is);
        if slot.eve.len() == 1 {
            eve_terms(&mut b, &mut q, slot, (ix, iy), ell);
        } else {
            worst_eve_terms(&mut b, &mut q, slot, (ix, iy), ell);
        }
        fbl_terms(&mut b, &mut q, slot, (is, ix, iy), ell);
    }
    // C3: last hop to w_f.
    let (lx, ly) = prev.expect("at least one slot");
    let r = rel(sys.end, w0[n - 1]);
    b.soc(&[(1.0, &[]), (r[0], &[(lx, -1.0)]), (r[1], &[(ly, -1.0)])]);

    let nvar = q.len();
    // Rows are written in order: a counting sort by column (csc_assembly).
    let a = match csc_from_row_ordered_triplets(b.rows, nvar, &b.ai, &b.aj, &b.av) {
        Some(a) => a,
        None => CscMatrix::new_from_triplets(b.rows, nvar, b.ai, b.aj, b.av),
    };
    let p = CscMatrix::zeros((nvar, nvar));
    Program {
        p,
        q,
        a,
        b: b.b,
        cones: b.cones,
        xy,
        origin: w0.to_vec(),
        unit,
    }
}
