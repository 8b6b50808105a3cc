//! Scenario: every parameter of the paper's Table 1 plus what it leaves open,
//! with explicit units in the field names, defaults equal to Table 1, and
//! validation that names the offending field and its allowed range.

use crate::error::{Error, Result};
use crate::model::units::{db_to_linear, dbm_to_watt};
use crate::model::{Budget, System, distance, minimum_duration};
use serde::{Deserialize, Serialize};

/// Largest number of slots accepted (the solver's problems grow linearly in N).
pub const MAX_SLOTS: u64 = 100_000;

/// A complete scenario (TOML layout of `scenarios/paper.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub geometry: Geometry,
    pub mobility: Mobility,
    pub power: Power,
    pub channel: Channel,
    pub solver: SolverSettings,
    pub simulation: Simulation,
}

/// Node positions (m). Ground nodes at z = 0, the UAV at z = height_m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Geometry {
    /// UAV flying height H (m), > 0. Table 1: 100.
    pub height_m: f64,
    /// Bob's position (x, y) (m). Table 1: (0, 0).
    pub bob_xy_m: [f64; 2],
    /// Eve's position (x, y) (m). Table 1: (100, 0).
    pub eve_xy_m: [f64; 2],
    /// UAV start (x, y) (m). Table 1: (50, 200).
    pub start_xy_m: [f64; 2],
    /// UAV end (x, y) (m). Table 1: (50, -200).
    pub end_xy_m: [f64; 2],
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            height_m: 100.0,
            bob_xy_m: [0.0, 0.0],
            eve_xy_m: [100.0, 0.0],
            start_xy_m: [50.0, 200.0],
            end_xy_m: [50.0, -200.0],
        }
    }
}

/// Mission time and discretisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mobility {
    /// UAV speed V (m/s), > 0. Table 1: 4.
    pub speed_mps: f64,
    /// Mission time T (s), >= the minimum flight time. Not in Table 1; 120 s is
    /// the value of the paper's ASR-vs-P_ave figure.
    pub duration_s: f64,
    /// Number of slots N, 1..=100000. Table 1: 100.
    pub slots: u64,
}

impl Default for Mobility {
    fn default() -> Self {
        Mobility {
            speed_mps: 4.0,
            duration_s: 120.0,
            slots: 100,
        }
    }
}

/// Power budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Power {
    /// Network average power P_ave (dBm). Table 1: 0.
    pub p_ave_dbm: f64,
    /// Peak powers Pa_hat = Pb_hat = peak_to_average * P_ave (linear ratio), > 1
    /// so that every average-power constraint is non-trivial. Table 1: 4.
    pub peak_to_average: f64,
    /// Alice's share of P_ave: Pa_bar = lambda P_ave, Pb_bar = (1 - lambda) P_ave; in [0, 1]. Table 1: 0.5.
    pub lambda: f64,
    /// Fixed AN split alpha_bar of the benchmark schemes, in [0, 1]. Table 1: 0.5.
    pub alpha_bar: f64,
}

impl Default for Power {
    fn default() -> Self {
        Power {
            p_ave_dbm: 0.0,
            peak_to_average: 4.0,
            lambda: 0.5,
            alpha_bar: 0.5,
        }
    }
}

/// Channel parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Channel {
    /// Reference SNR gamma0 = beta0 / N0 at 1 m (dB). Table 1: 80.
    pub gamma0_db: f64,
    /// G2G (Bob-Eve) path-loss exponent eta, > 2. Not in Table 1; default 3
    /// (a typical ground-level exponent, between free space and urban 4).
    pub eta: f64,
    /// Carrier frequency (Hz), > 0, used only for the deterministic LoS phase
    /// of the link-level simulator. Default 2.4 GHz.
    pub carrier_hz: f64,
}

impl Default for Channel {
    fn default() -> Self {
        Channel {
            gamma0_db: 80.0,
            eta: 3.0,
            carrier_hz: 2.4e9,
        }
    }
}

/// BCD stopping rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Stop when the fractional increase of the true ASR is below epsilon, > 0. Table 1: 1e-4.
    pub epsilon: f64,
    /// Iteration cap of the BCD loop, 1..=10000. Default 100.
    pub max_iterations: u64,
    /// Passes of the cheap exact blocks (Alice's power, Bob's power, alpha)
    /// per BCD iteration before the trajectory step, while they still gain;
    /// 1..=1000, 1 = the paper's Algorithm 1 exactly. Default 20.
    pub inner_passes: u64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            epsilon: 1e-4,
            max_iterations: 100,
            inner_passes: 20,
        }
    }
}

/// Monte-Carlo settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    /// Master seed of every random stream.
    pub seed: u64,
    /// Symbols per G2G coherence block (one draw of g_be per block), >= 1. Default 100.
    pub coherence_symbols: u64,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            seed: 20_210_601,
            coherence_symbols: 100,
        }
    }
}

fn finite(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::input(field, format!("{v} is not a finite number")))
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!("{v} is out of range; allowed: > 0"),
        ))
    }
}

fn unit_interval(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!("{v} is out of range; allowed: [0, 1]"),
        ))
    }
}

impl Scenario {
    /// The built-in Table-1 scenario (identical to `scenarios/paper.toml`).
    pub fn paper() -> Self {
        Scenario::default()
    }

    /// Check every field; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<()> {
        let g = &self.geometry;
        positive("geometry.height_m", g.height_m)?;
        for (name, p) in [
            ("geometry.bob_xy_m", g.bob_xy_m),
            ("geometry.eve_xy_m", g.eve_xy_m),
            ("geometry.start_xy_m", g.start_xy_m),
            ("geometry.end_xy_m", g.end_xy_m),
        ] {
            finite(name, p[0])?;
            finite(name, p[1])?;
        }
        if distance(g.bob_xy_m, g.eve_xy_m) <= 0.0 {
            return Err(Error::input(
                "geometry.eve_xy_m",
                "Eve is at Bob's position; allowed: any point other than geometry.bob_xy_m",
            ));
        }
        let m = &self.mobility;
        positive("mobility.speed_mps", m.speed_mps)?;
        if m.slots == 0 || m.slots > MAX_SLOTS {
            return Err(Error::input(
                "mobility.slots",
                format!("{} is out of range; allowed: 1..={MAX_SLOTS}", m.slots),
            ));
        }
        positive("mobility.duration_s", m.duration_s)?;
        let t_min = minimum_duration(g.start_xy_m, g.end_xy_m, m.slots as usize, m.speed_mps);
        if m.duration_s < t_min * (1.0 - 1e-12) {
            return Err(Error::input(
                "mobility.duration_s",
                format!(
                    "{} s is shorter than the minimum flight time {t_min:.6} s \
                     (|end - start| N / ((N + 1) V)); allowed: >= {t_min:.6}",
                    m.duration_s
                ),
            ));
        }
        let p = &self.power;
        finite("power.p_ave_dbm", p.p_ave_dbm)?;
        if !(-200.0..=100.0).contains(&p.p_ave_dbm) {
            return Err(Error::input(
                "power.p_ave_dbm",
                format!("{} dBm is out of range; allowed: [-200, 100]", p.p_ave_dbm),
            ));
        }
        finite("power.peak_to_average", p.peak_to_average)?;
        if p.peak_to_average <= 1.0 {
            return Err(Error::input(
                "power.peak_to_average",
                format!(
                    "{} makes the peak power no larger than the average power; allowed: > 1",
                    p.peak_to_average
                ),
            ));
        }
        unit_interval("power.lambda", p.lambda)?;
        unit_interval("power.alpha_bar", p.alpha_bar)?;
        let c = &self.channel;
        finite("channel.gamma0_db", c.gamma0_db)?;
        if !(-100.0..=200.0).contains(&c.gamma0_db) {
            return Err(Error::input(
                "channel.gamma0_db",
                format!("{} dB is out of range; allowed: [-100, 200]", c.gamma0_db),
            ));
        }
        finite("channel.eta", c.eta)?;
        if c.eta <= 2.0 || c.eta > 10.0 {
            return Err(Error::input(
                "channel.eta",
                format!("{} is out of range; allowed: (2, 10]", c.eta),
            ));
        }
        positive("channel.carrier_hz", c.carrier_hz)?;
        let s = &self.solver;
        positive("solver.epsilon", s.epsilon)?;
        if s.epsilon >= 1.0 {
            return Err(Error::input(
                "solver.epsilon",
                format!("{} is out of range; allowed: (0, 1)", s.epsilon),
            ));
        }
        if s.max_iterations == 0 || s.max_iterations > 10_000 {
            return Err(Error::input(
                "solver.max_iterations",
                format!("{} is out of range; allowed: 1..=10000", s.max_iterations),
            ));
        }
        if s.inner_passes == 0 || s.inner_passes > 1000 {
            return Err(Error::input(
                "solver.inner_passes",
                format!("{} is out of range; allowed: 1..=1000", s.inner_passes),
            ));
        }
        if self.simulation.coherence_symbols == 0 {
            return Err(Error::input(
                "simulation.coherence_symbols",
                "0 is out of range; allowed: >= 1",
            ));
        }
        Ok(())
    }

    /// The validated system in linear SI units.
    pub fn system(&self) -> Result<System> {
        self.validate()?;
        let p = &self.power;
        let p_ave = dbm_to_watt(p.p_ave_dbm);
        let peak = p.peak_to_average * p_ave;
        Ok(System {
            height: self.geometry.height_m,
            bob: self.geometry.bob_xy_m,
            eve: self.geometry.eve_xy_m,
            start: self.geometry.start_xy_m,
            end: self.geometry.end_xy_m,
            speed: self.mobility.speed_mps,
            duration: self.mobility.duration_s,
            slots: self.mobility.slots as usize,
            gamma0: db_to_linear(self.channel.gamma0_db),
            eta: self.channel.eta,
            p_ave,
            budget: Budget {
                pa_bar: p.lambda * p_ave,
                pa_hat: peak,
                pb_bar: (1.0 - p.lambda) * p_ave,
                pb_hat: peak,
            },
            alpha_bar: p.alpha_bar,
        })
    }

    /// The minimum flight time of this scenario's geometry, slots and speed (s).
    pub fn minimum_duration(&self) -> f64 {
        minimum_duration(
            self.geometry.start_xy_m,
            self.geometry.end_xy_m,
            self.mobility.slots.max(1) as usize,
            self.mobility.speed_mps,
        )
    }

    /// The scenario as TOML text (for provenance).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}
