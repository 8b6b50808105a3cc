//! The 95 % Wilson score interval of a block error rate (docs/coded-sim.md
//! section 5): for x errors in m packets, p = x / m,
//! (p + z^2/(2m) +- z sqrt(p (1 - p) / m + z^2 / (4 m^2))) / (1 + z^2 / m), z = 1.96.
//! Unlike the Wald interval it stays inside [0, 1] and is not empty at x = 0.

/// The two-sided 95 % normal quantile.
pub(crate) const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval (lower, upper) of x successes in m trials at z = 1.96
/// ((0, 1) for m = 0).
pub fn wilson_interval(x: u64, m: u64) -> (f64, f64) {
    if m == 0 {
        return (0.0, 1.0);
    }
    let (x, m) = (x as f64, m as f64);
    let p = x / m;
    let z2 = Z95 * Z95;
    let den = 1.0 + z2 / m;
    let centre = p + z2 / (2.0 * m);
    let half = Z95 * (p * (1.0 - p) / m + z2 / (4.0 * m * m)).sqrt();
    // At x = 0 (x = m) the bound is 0 (1) exactly; rounding would leave 1e-18.
    let lo = if x == 0.0 { 0.0 } else { (centre - half) / den };
    let hi = if x == m { 1.0 } else { (centre + half) / den };
    (lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0))
}
