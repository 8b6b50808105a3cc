//! Unit conversions. Inside the code powers are in watts and gains are linear.

/// dBm to watts: 0 dBm = 1 mW.
pub fn dbm_to_watt(dbm: f64) -> f64 {
    1e-3 * 10f64.powf(dbm / 10.0)
}

/// Watts to dBm.
pub fn watt_to_dbm(w: f64) -> f64 {
    10.0 * (w / 1e-3).log10()
}

/// dB to a linear ratio.
pub fn db_to_linear(db: f64) -> f64 {
    10f64.powf(db / 10.0)
}

/// Natural log to bits: ln(x) / ln(2).
pub fn nats_to_bits(nats: f64) -> f64 {
    nats / std::f64::consts::LN_2
}

/// A number for a message: plain when moderate, scientific when tiny or huge
/// (`1e-80`, not eighty zeros).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e7).contains(&a) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dbm_round_trip() {
        assert_eq!(dbm_to_watt(0.0), 1e-3);
        assert!((dbm_to_watt(30.0) - 1.0).abs() < 1e-15);
        for &p in &[-17.3, 0.0, 6.02, 43.0] {
            assert!((watt_to_dbm(dbm_to_watt(p)) - p).abs() < 1e-12);
        }
        assert!((db_to_linear(80.0) - 1e8).abs() < 1e-6);
    }
}
