//! The scenario's range checks (docs/input-ranges.md): every field against its
//! range in [`limits`], then the derived peak SNRs; each error names the field
//! and the allowed range.

use super::Scenario;
use super::limits::{self, closed, count, finite, open_closed, position};
use crate::error::{Error, Result};
use crate::model::units::{db_to_linear, dbm_to_watt};
use crate::model::{distance, fits_minimum_duration, minimum_duration};

impl Scenario {
    /// Check every field against its range in [`limits`], then the derived
    /// peak SNRs; the error names the field(s) and the allowed range.
    pub fn validate(&self) -> Result<()> {
        self.validate_geometry()?;
        self.validate_mobility()?;
        let p = &self.power;
        closed("power.p_ave_dbm", p.p_ave_dbm, limits::P_AVE_DBM, " dBm")?;
        open_closed(
            "power.peak_to_average",
            p.peak_to_average,
            (1.0, limits::MAX_PEAK_TO_AVERAGE),
            "",
        )?;
        closed("power.lambda", p.lambda, (0.0, 1.0), "")?;
        closed("power.alpha_bar", p.alpha_bar, (0.0, 1.0), "")?;
        let c = &self.channel;
        closed("channel.gamma0_db", c.gamma0_db, limits::GAMMA0_DB, " dB")?;
        open_closed("channel.eta", c.eta, limits::ETA, "")?;
        closed(
            "channel.carrier_hz",
            c.carrier_hz,
            limits::CARRIER_HZ,
            " Hz",
        )?;
        self.solver.check()?;
        self.fbl.check()?;
        self.coding.check(self.fbl.blocklength)?;
        count(
            "simulation.coherence_symbols",
            self.simulation.coherence_symbols,
            1,
            limits::MAX_COHERENCE_SYMBOLS,
        )?;
        if let Some(x) = self.simulation.target_stderr
            && !(x > 0.0 && x <= limits::MAX_TARGET_STDERR)
        {
            return Err(Error::input(
                "simulation.target_stderr",
                format!(
                    "{x} is out of range; allowed: (0, {}] bit/s/Hz, a finite number",
                    limits::MAX_TARGET_STDERR
                ),
            ));
        }
        self.validate_derived()?;
        self.validate_impairments()
    }

    fn validate_geometry(&self) -> Result<()> {
        let g = &self.geometry;
        closed("geometry.height_m", g.height_m, limits::HEIGHT_M, " m")?;
        position("geometry.bob_xy_m", g.bob_xy_m)?;
        position("geometry.eve_xy_m", g.eve_xy_m)?;
        position("geometry.start_xy_m", g.start_xy_m)?;
        position("geometry.end_xy_m", g.end_xy_m)?;
        let r = g.eve_uncertainty_m;
        closed(
            "geometry.eve_uncertainty_m",
            r,
            limits::EVE_UNCERTAINTY_M,
            " m",
        )?;
        bob_eve_distance("geometry.eve_xy_m", g.bob_xy_m, g.eve_xy_m)?;
        self.validate_extra_eves()
    }

    fn validate_extra_eves(&self) -> Result<()> {
        let g = &self.geometry;
        let n = g.extra_eves_xy_m.len();
        if n > limits::MAX_EXTRA_EVES {
            return Err(Error::input(
                "geometry.extra_eves_xy_m",
                format!(
                    "{n} extra Eves; allowed: at most {}",
                    limits::MAX_EXTRA_EVES
                ),
            ));
        }
        for (k, &e) in g.extra_eves_xy_m.iter().enumerate() {
            let field = format!("geometry.extra_eves_xy_m[{k}]");
            position(&field, e)?;
            bob_eve_distance(&field, g.bob_xy_m, e)?;
        }
        Ok(())
    }

    fn validate_mobility(&self) -> Result<()> {
        let (g, m) = (&self.geometry, &self.mobility);
        closed("mobility.speed_mps", m.speed_mps, limits::SPEED_MPS, " m/s")?;
        count("mobility.slots", m.slots, 1, limits::MAX_SLOTS)?;
        finite("mobility.duration_s", m.duration_s)?;
        let t_min = minimum_duration(g.start_xy_m, g.end_xy_m, m.slots as usize, m.speed_mps);
        let t_max = limits::MAX_DURATION_S;
        if m.duration_s <= 0.0
            || !fits_minimum_duration(m.duration_s, t_min)
            || m.duration_s > t_max
        {
            return Err(Error::input(
                "mobility.duration_s",
                format!(
                    "{} s is out of range; allowed: > 0 and in [T_min, {t_max}] s with the minimum \
                     flight time T_min = |end - start| N / ((N + 1) V) = {t_min:.6} s",
                    limits::num(m.duration_s)
                ),
            ));
        }
        Ok(())
    }

    /// The peak SNRs of docs/input-ranges.md, from the already range-checked fields.
    fn validate_derived(&self) -> Result<()> {
        let p_ave = dbm_to_watt(self.power.p_ave_dbm);
        let peak = self.power.peak_to_average * p_ave;
        let gamma0 = db_to_linear(self.channel.gamma0_db);
        let g = &self.geometry;
        limits::peak_air_snr(peak, gamma0, g.height_m)?;
        let d_be = distance(g.bob_xy_m, g.eve_xy_m);
        limits::peak_g2g_snr(peak, gamma0, d_be, self.channel.eta)
    }
}

/// Eve at `e` at least `limits::MIN_BOB_EVE_M` from Bob at `bob` (horizontally).
fn bob_eve_distance(field: &str, bob: [f64; 2], e: [f64; 2]) -> Result<()> {
    let d = distance(bob, e);
    if d < limits::MIN_BOB_EVE_M {
        return Err(Error::input(
            field,
            format!(
                "Eve is {} m from Bob (geometry.bob_xy_m); allowed: a horizontal \
                 Bob-Eve distance >= {} m",
                limits::num(d),
                limits::MIN_BOB_EVE_M
            ),
        ));
    }
    Ok(())
}
