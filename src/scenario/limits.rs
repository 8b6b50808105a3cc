//! The accepted range of every scenario field (one home per limit) and the
//! checks of the derived quantities (docs/input-ranges.md). Within these
//! ranges every gain and SNR the solver and the simulator see is finite and at
//! most [`MAX_SNR`].

use crate::error::{Error, Result};

/// UAV height H (m): from 1 m (a gain gamma0 / H^2 stays bounded) to 10 km.
pub const HEIGHT_M: (f64, f64) = (1.0, 10_000.0);
/// Largest |x| or |y| of any position (m).
pub const MAX_COORD_M: f64 = 1e5;
/// Smallest horizontal Bob-Eve distance (m) (bounds the G2G gain gamma0 / d^eta).
pub const MIN_BOB_EVE_M: f64 = 1.0;
/// Radius of Eve's uncertainty disk (m): 0 (known Eve) to 1e6 (beyond any flight region).
pub const EVE_UNCERTAINTY_M: (f64, f64) = (0.0, 1e6);
/// Largest number of extra Eves (`geometry.extra_eves_xy_m`): each adds one
/// cone per active slot to the trajectory step.
pub const MAX_EXTRA_EVES: usize = 16;
/// UAV speed V (m/s).
pub const SPEED_MPS: (f64, f64) = (0.1, 200.0);
/// Largest mission time T (s); the smallest is the minimum flight time.
pub const MAX_DURATION_S: f64 = 1e6;
/// Largest number of slots N. The solver is linear in N but costs about 3 ms
/// per slot and scheme (135-185 us per slot and BCD iteration, 14-22
/// iterations) and 24 KB per slot: `simulate --slots 20000 --trials 1e3` takes
/// 37 s and 0.86 GB (release, 2 cores); N = 50000 took 270 s and 2.1 GB
/// (issue 17 item 9).
pub const MAX_SLOTS: u64 = 20_000;
/// Network average power P_ave (dBm).
pub const P_AVE_DBM: (f64, f64) = (-100.0, 60.0);
/// Peak-to-average ratio: (1, 1000].
pub const MAX_PEAK_TO_AVERAGE: f64 = 1000.0;
/// Reference SNR gamma0 at 1 m (dB).
pub const GAMMA0_DB: (f64, f64) = (0.0, 150.0);
/// G2G path-loss exponent eta: (2, 10].
pub const ETA: (f64, f64) = (2.0, 10.0);
/// Carrier frequency (Hz).
pub const CARRIER_HZ: (f64, f64) = (1e6, 1e12);
/// Smallest Rician K-factor (dB) of `channel.rician_k_db` (+inf = LoS is also accepted).
pub const MIN_RICIAN_K_DB: f64 = -20.0;
/// Largest number of symbols per G2G coherence block.
pub const MAX_COHERENCE_SYMBOLS: u64 = 10_000_000;

/// Largest `simulation.target_stderr` / `--target-stderr` (bit/s/Hz): above any
/// possible standard error of an ASR.
pub const MAX_TARGET_STDERR: f64 = 100.0;
/// Largest peak SNR (linear; 150 dB) of the air-to-ground and the G2G links.
pub const MAX_SNR: f64 = 1e15;
/// Largest BCD iteration cap.
pub const MAX_ITERATIONS: u64 = 10_000;
/// Largest number of inner passes.
pub const MAX_INNER_PASSES: u64 = 1000;

pub use crate::model::units::num;

/// `v` is a finite number, or an error naming `field`.
pub fn finite(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::input(field, format!("{v} is not a finite number")))
    }
}

/// `v` in the closed range `[lo, hi]` (with `unit` in the message).
pub fn closed(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<()> {
    finite(field, v)?;
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!(
                "{}{unit} is out of range; allowed: [{lo}, {hi}]{unit}",
                num(v)
            ),
        ))
    }
}

/// `v` in the half-open range `(lo, hi]`.
pub fn open_closed(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<()> {
    finite(field, v)?;
    if v > lo && v <= hi {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!(
                "{}{unit} is out of range; allowed: ({lo}, {hi}]{unit}",
                num(v)
            ),
        ))
    }
}

/// `v` in `lo..=hi` (integers).
pub fn count(field: &str, v: u64, lo: u64, hi: u64) -> Result<()> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!("{v} is out of range; allowed: {lo}..={hi}"),
        ))
    }
}

/// Both coordinates of a position finite and within [`MAX_COORD_M`].
pub fn position(field: &str, p: [f64; 2]) -> Result<()> {
    for v in p {
        finite(field, v)?;
        if v.abs() > MAX_COORD_M {
            return Err(Error::input(
                field,
                format!(
                    "({}, {}) m is out of range; allowed: |x|, |y| <= {MAX_COORD_M} m",
                    num(p[0]),
                    num(p[1])
                ),
            ));
        }
    }
    Ok(())
}

/// Peak SNR of the air-to-ground links, max(Pa_hat, Pb_hat) gamma0 / H^2 (at
/// the nearest possible distance H), at most [`MAX_SNR`].
pub fn peak_air_snr(peak_w: f64, gamma0: f64, height_m: f64) -> Result<()> {
    let snr = peak_w * gamma0 / (height_m * height_m);
    below_max_snr(
        snr,
        "power.p_ave_dbm, power.peak_to_average, channel.gamma0_db, geometry.height_m",
        "peak UAV-ground SNR P_hat gamma0 / H^2",
    )
}

/// Peak SNR of the G2G link at Eve, Pb_hat gamma0 / d_be^eta, at most [`MAX_SNR`].
pub fn peak_g2g_snr(pb_hat_w: f64, gamma0: f64, d_be_m: f64, eta: f64) -> Result<()> {
    let snr = pb_hat_w * gamma0 / d_be_m.powf(eta);
    below_max_snr(
        snr,
        "power.p_ave_dbm, power.peak_to_average, channel.gamma0_db, channel.eta, geometry.bob_xy_m/eve_xy_m",
        "peak Bob-Eve SNR Pb_hat gamma0 / d_be^eta",
    )
}

fn below_max_snr(snr: f64, fields: &str, what: &str) -> Result<()> {
    if snr.is_finite() && snr <= MAX_SNR {
        Ok(())
    } else {
        Err(Error::input(
            fields,
            format!(
                "the {what} is {:.1} dB; allowed: <= 150 dB (1e15); lower the power or gamma0, or raise the distance",
                10.0 * snr.log10()
            ),
        ))
    }
}
