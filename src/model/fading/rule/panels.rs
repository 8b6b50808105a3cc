//! Panel-wise integration of a [`GainRule`] for the secrecy outage
//! (docs/impairments.md section 4): Chebyshev interpolants of the density and
//! of the CDF per panel, the reference clipped-and-graded expectation, and the
//! adaptive one the outage uses.

use super::{GainRule, panel_nodes};

/// Chebyshev samples per panel (degree 23 for the density, 24 for the mass).
const CHEB_SAMPLES: usize = 24;
/// Most halvings of a clipped panel towards its cut.
const HALVINGS: usize = 24;
/// Graded sub-panels with less mass than this are skipped; stored nodes with
/// less weight too (their whole contribution is below it, the integrands lie in [0, 1]).
const MASS_SKIP: f64 = 1e-15;
/// Tolerance of the monotone stop: the remainder's contribution is known to this.
const MONOTONE_TOL: f64 = 1e-13;
/// A panel or sub-panel with less mass is one evaluation at its centre (error
/// at most its mass: the integrands lie in [0, 1]).
const COLLAPSE_MASS: f64 = 1e-11;
/// Gauss-Legendre orders of the fast route's graded sub-panels, towards a cut
/// with the monotone stop (the x3 integral) and without (the x1 integral).
pub(super) const GRADED_ORDER_MONOTONE: usize = 6;
pub(super) const GRADED_ORDER: usize = 4;

/// Chebyshev coefficients d_j (f ~ sum_j d_j T_j(u), r = mid + half u) of f on
/// [lo, hi] from its values at the first-kind points.
pub(super) fn chebyshev_fit(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Vec<f64> {
    let n = CHEB_SAMPLES;
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let mut d = vec![0.0; n];
    for k in 0..n {
        // T_j(u_k) by the recurrence T_{j+1} = 2 u T_j - T_{j-1}.
        let u = (std::f64::consts::PI * (k as f64 + 0.5) / n as f64).cos();
        let fk = f(mid + half * u);
        let (mut t0, mut t1) = (1.0, u);
        for dj in d.iter_mut() {
            *dj += fk * t0;
            (t0, t1) = (t1, 2.0 * u * t1 - t0);
        }
    }
    for (j, dj) in d.iter_mut().enumerate() {
        *dj *= if j == 0 { 1.0 } else { 2.0 } / n as f64;
    }
    d
}

/// Coefficients of r -> int_lo^r f, from f's coefficients `d` (`half` = (hi - lo)/2):
/// C_j = half (c_{j-1} - c_{j+1}) / (2j) with c_0 = 2 d_0, and C_0 making it 0 at lo.
pub(super) fn chebyshev_integral(d: &[f64], half: f64) -> Vec<f64> {
    let n = d.len();
    let c = |j: usize| match j {
        0 => 2.0 * d[0],
        j if j < n => d[j],
        _ => 0.0,
    };
    let mut out = vec![0.0; n + 1];
    for (j, o) in out.iter_mut().enumerate().skip(1) {
        *o = half * (c(j - 1) - c(j + 1)) / (2.0 * j as f64);
    }
    out[0] = -out
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, &o)| if j % 2 == 0 { o } else { -o })
        .sum::<f64>();
    out
}

/// sum_j d_j T_j(u) by Clenshaw's recurrence.
#[inline]
fn chebyshev_eval(d: &[f64], u: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &dj in d[1..].iter().rev() {
        let b0 = dj + 2.0 * u * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    d[0] + u * b1 - b2
}

impl GainRule {
    /// Index of the panel with lo <= r < hi (None beyond the last).
    #[inline]
    fn panel_at(&self, r: f64) -> Option<usize> {
        let i = self.panels.partition_point(|p| p.hi <= r);
        (i < self.panels.len()).then_some(i)
    }

    /// u in [-1, 1] of r in panel i.
    #[inline]
    fn panel_u(&self, i: usize, r: f64) -> f64 {
        let p = &self.panels[i];
        ((2.0 * r - p.lo - p.hi) / (p.hi - p.lo)).clamp(-1.0, 1.0)
    }

    /// P(R <= r) of the amplitude by the interpolants (1 beyond the last panel).
    #[inline]
    pub(super) fn cdf_r(&self, r: f64) -> f64 {
        match self.panel_at(r) {
            None => 1.0,
            Some(i) => {
                let p = &self.panels[i];
                (p.mass_below + chebyshev_eval(&p.cdf, self.panel_u(i, r))).clamp(0.0, 1.0)
            }
        }
    }

    /// The largest normalised power the rule covers (the CDF is 1 beyond).
    pub fn x_max(&self) -> f64 {
        match self.panels.last() {
            Some(p) => p.hi * p.hi / (self.denom),
            None => 1.0,
        }
    }
}
impl GainRule {
    /// E[phi(X) 1{X < x_hi}] (see [`GainRule::expect_between`]).
    pub fn expect_below(&self, x_hi: f64, phi: impl Fn(f64) -> f64) -> f64 {
        self.expect_between(0.0, x_hi, phi)
    }

    /// E[phi(X) 1{x_lo < X < x_hi}]: the panels clipped to the interval, each
    /// clipped panel graded geometrically (ratio 2, 24 sub-panels) towards the
    /// cut, where the outage integrands steepen (docs/impairments.md section 4).
    /// The reference route of [`GainRule::expect_between_adaptive`].
    pub fn expect_between(&self, x_lo: f64, x_hi: f64, phi: impl Fn(f64) -> f64) -> f64 {
        let (r_lo, r_hi) = match self.amplitude_interval(x_lo, x_hi) {
            Interval::PointMass(inside) => return if inside { phi(1.0) } else { 0.0 },
            Interval::Empty => return 0.0,
            Interval::Amplitudes(lo, hi) => (lo, hi),
        };
        let (law, scale) = (self.spec.law(), 1.0 / (self.denom));
        let mut sum = 0.0;
        let mut add = |gl: &(Vec<f64>, Vec<f64>), lo: f64, hi: f64| {
            for (r, wr) in panel_nodes(gl, lo, hi) {
                sum += wr * law.density(r) * phi(r * r * scale);
            }
        };
        for p in &self.panels {
            let (a, b) = (p.lo.max(r_lo), p.hi.min(r_hi));
            if a >= b {
                continue;
            }
            let (cut_lo, cut_hi) = (p.lo < r_lo, p.hi > r_hi);
            let mid = 0.5 * (a + b);
            match (cut_lo, cut_hi) {
                (false, false) => add(&self.gl[p.gl], a, b),
                (false, true) => graded(a, b, &mut |u, v| add(&self.gl[1], u, v)),
                (true, false) => graded(b, a, &mut |u, v| add(&self.gl[1], v, u)),
                (true, true) => {
                    graded(mid, b, &mut |u, v| add(&self.gl[1], u, v));
                    graded(mid, a, &mut |u, v| add(&self.gl[1], v, u));
                }
            }
        }
        sum / self.total
    }
}

/// The interval (x_lo, x_hi) of a `GainRule::expect_between*` as the rule sees it.
enum Interval {
    /// The LoS rule (point mass at x = 1): whether 1 lies inside.
    PointMass(bool),
    /// Nothing of [0, inf) inside.
    Empty,
    /// The interval in amplitude r = sqrt(x (K + 1)).
    Amplitudes(f64, f64),
}

impl GainRule {
    /// (x_lo, x_hi) for the expectations over an interval (module docs).
    fn amplitude_interval(&self, x_lo: f64, x_hi: f64) -> Interval {
        if self.is_los() {
            return Interval::PointMass(x_lo < 1.0 && 1.0 < x_hi);
        }
        if x_hi <= x_lo.max(0.0) {
            return Interval::Empty;
        }
        Interval::Amplitudes(
            (x_lo.max(0.0) * (self.denom)).sqrt(),
            (x_hi * (self.denom)).sqrt(),
        )
    }
}

/// Sub-panels from `from` to `to` halving the distance to `to` 24 times (works in either direction).
fn graded(from: f64, to: f64, panel: &mut impl FnMut(f64, f64)) {
    let mut a = from;
    for _ in 0..24 {
        let b = 0.5 * (a + to);
        panel(a, b);
        a = b;
    }
    panel(a, to);
}

impl GainRule {
    /// Mass from panel i's start to r, and the normalised density at r, by its interpolants.
    #[inline]
    fn panel_mass_to(&self, i: usize, r: f64) -> f64 {
        chebyshev_eval(&self.panels[i].cdf, self.panel_u(i, r))
    }

    /// E[phi(X) 1{x_lo < X < x_hi}] as [`GainRule::expect_between`], but
    /// unclipped panels by their stored nodes, the density of graded
    /// sub-panels by the interpolants, masses below MASS_SKIP skipped, and,
    /// when `phi` is non-decreasing with phi(x_hi) = `phi_hi`, a panel whose
    /// end values pin its integral to MONOTONE_TOL taken as their mean and the
    /// grading towards x_hi stopped once the remainder is pinned likewise
    /// (docs/impairments.md section 4).
    pub fn expect_between_adaptive(
        &self,
        x_lo: f64,
        x_hi: f64,
        phi_hi: Option<f64>,
        phi: &mut impl FnMut(f64) -> f64,
    ) -> f64 {
        let (r_lo, r_hi) = match self.amplitude_interval(x_lo, x_hi) {
            Interval::PointMass(inside) => return if inside { phi(1.0) } else { 0.0 },
            Interval::Empty => return 0.0,
            Interval::Amplitudes(lo, hi) => (lo, hi),
        };
        let (mut sum, scale) = (0.0, 1.0 / (self.denom));
        // With a monotone phi, phi at the previous panel's end (shared with this start).
        let mut at_end: Option<f64> = None;
        let start = self.panels.partition_point(|p| p.hi <= r_lo);
        for i in start..self.panels.len() {
            let p = &self.panels[i];
            if p.lo >= r_hi {
                break;
            }
            let (a, b) = (p.lo.max(r_lo), p.hi.min(r_hi));
            let mid = 0.5 * (a + b);
            let unclipped = p.lo >= r_lo && p.hi <= r_hi;
            if unclipped && phi_hi.is_some() {
                // Monotone phi: the panel's integral lies between mass * phi(lo)
                // and mass * phi(hi); their mean when that pins it to MONOTONE_TOL.
                let f_lo = at_end.unwrap_or_else(|| phi(p.lo * p.lo * scale));
                let f_hi = phi(p.hi * p.hi * scale);
                at_end = Some(f_hi);
                if p.mass * (f_hi - f_lo).abs() <= 2.0 * MONOTONE_TOL {
                    sum += p.mass * 0.5 * (f_lo + f_hi);
                    continue;
                }
            }
            sum += match (p.lo < r_lo, p.hi > r_hi) {
                (false, false) if p.mass < COLLAPSE_MASS => p.mass * phi(p.centroid),
                (false, false) => p
                    .nodes
                    .iter()
                    .filter(|&&(_, w)| w >= MASS_SKIP)
                    .map(|&(x, w)| w * phi(x))
                    .sum(),
                (false, true) => self.graded_adaptive(i, a, b, phi_hi, phi),
                (true, false) => self.graded_adaptive(i, b, a, None, phi),
                (true, true) => {
                    self.graded_adaptive(i, mid, b, phi_hi, phi)
                        + self.graded_adaptive(i, mid, a, None, phi)
                }
            };
        }
        sum
    }

    /// Panel i from `from` towards the cut `to` (either direction), halving the
    /// distance up to HALVINGS times; stops when the remaining mass is below
    /// MASS_SKIP or, with phi(to) = `phi_to` for a monotone phi, when the
    /// remainder's midpoint estimate is within MONOTONE_TOL.
    fn graded_adaptive(
        &self,
        i: usize,
        from: f64,
        to: f64,
        phi_to: Option<f64>,
        phi: &mut impl FnMut(f64) -> f64,
    ) -> f64 {
        let scale = 1.0 / (self.denom);
        let mass_to = self.panel_mass_to(i, to);
        let gl = if phi_to.is_some() { 2 } else { 3 };
        let (mut a, mut sum) = (from, 0.0);
        for _ in 0..HALVINGS {
            let rem = (mass_to - self.panel_mass_to(i, a)).abs();
            if rem < MASS_SKIP {
                return sum;
            }
            if let Some(v) = phi_to {
                let fa = phi(a * a * scale);
                if rem * (v - fa).abs() <= 2.0 * MONOTONE_TOL {
                    return sum + rem * 0.5 * (v + fa);
                }
            }
            let b = 0.5 * (a + to);
            sum += self.sub_panel(i, gl, a, b, phi);
            a = b;
        }
        sum + self.sub_panel(i, gl, a, to, phi)
    }

    /// Gauss-Legendre rule `gl` on [u, v] (either order) inside panel i, one
    /// evaluation at the centre below COLLAPSE_MASS.
    fn sub_panel(
        &self,
        i: usize,
        gl: usize,
        u: f64,
        v: f64,
        phi: &mut impl FnMut(f64) -> f64,
    ) -> f64 {
        let scale = 1.0 / (self.denom);
        let mass = (self.panel_mass_to(i, v) - self.panel_mass_to(i, u)).abs();
        if mass < COLLAPSE_MASS {
            let mid = 0.5 * (u + v);
            return mass * phi(mid * mid * scale);
        }
        let pdf = &self.panels[i].pdf;
        let mut sum = 0.0;
        for (r, wr) in panel_nodes(&self.gl[gl], u.min(v), u.max(v)) {
            let w = wr * chebyshev_eval(pdf, self.panel_u(i, r)).max(0.0);
            if w >= MASS_SKIP {
                sum += w * phi(r * r * scale);
            }
        }
        sum
    }
}
