//! Scenario: every parameter of the paper's Table 1 plus what it leaves open,
//! with explicit units in the field names, defaults equal to Table 1, and
//! validation that names the offending field and its allowed range.

use crate::error::{Error, Result};
use crate::model::eve::EveSpec;
use crate::model::units::{db_to_linear, dbm_to_watt};
use crate::model::{Budget, System, SystemSpec, minimum_duration};
use serde::{Deserialize, Serialize};

mod checks;
pub mod coding;
pub mod fbl;
pub mod impairments;
pub mod limits;
mod seed_repr;
mod solver_settings;

pub use coding::CodingSettings;
pub use fbl::FblSettings;
pub use impairments::{BobSettings, Impairments};

pub use limits::MAX_SLOTS;
pub use solver_settings::SolverSettings;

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
    /// Bob's receiver in the simulation (issue 10; absent = the paper's).
    pub bob: BobSettings,
    /// Short packets (issue 19, docs/fbl.md; absent = infinitely long codewords).
    #[serde(skip_serializing_if = "FblSettings::is_default")]
    pub fbl: FblSettings,
    /// Coded packets (issue 20, docs/coded-sim.md; absent = none).
    #[serde(skip_serializing_if = "CodingSettings::is_default")]
    pub coding: CodingSettings,
}

/// Node positions (m). Ground nodes at z = 0, the UAV at z = height_m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Geometry {
    /// UAV flying height H (m), in [1, 10000]. Table 1: 100.
    pub height_m: f64,
    /// Bob's position (x, y) (m). Table 1: (0, 0).
    pub bob_xy_m: [f64; 2],
    /// Eve's position (x, y) (m). Table 1: (100, 0).
    pub eve_xy_m: [f64; 2],
    /// UAV start (x, y) (m). Table 1: (50, 200).
    pub start_xy_m: [f64; 2],
    /// UAV end (x, y) (m). Table 1: (50, -200).
    pub end_xy_m: [f64; 2],
    /// Radius r (m) of the horizontal disk around `eve_xy_m` where Eve may be
    /// (docs/robust-eve.md), in [0, 1e6]; 0 (default) is the paper's known Eve.
    pub eve_uncertainty_m: f64,
    /// Where Eve really is in the simulation (m; absent = `eve_xy_m`). The solver
    /// designs for `eve_xy_m` (issue 10, scenario/impairments.rs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eve_true_xy_m: Option<[f64; 2]>,
    /// Simulate Eve, per slot, at that slot's worst point of the disk of radius
    /// `eve_uncertainty_m` (the disk's point nearest to the UAV; docs/robust-eve.md
    /// section 5). Excludes `eve_true_xy_m`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub eve_at_worst_point: bool,
    /// Further non-colluding Eves (x, y) (m), at most `limits::MAX_EXTRA_EVES`;
    /// every scheme designs for and reports the worst Eve of each slot
    /// (docs/robust-eve.md section 4). Empty (default): the paper's one Eve.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub extra_eves_xy_m: Vec<[f64; 2]>,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            height_m: 100.0,
            bob_xy_m: [0.0, 0.0],
            eve_xy_m: [100.0, 0.0],
            start_xy_m: [50.0, 200.0],
            end_xy_m: [50.0, -200.0],
            eve_uncertainty_m: 0.0,
            eve_true_xy_m: None,
            eve_at_worst_point: false,
            extra_eves_xy_m: Vec::new(),
        }
    }
}

/// Mission time and discretisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mobility {
    /// UAV speed V (m/s), in [0.1, 200]. Table 1: 4.
    pub speed_mps: f64,
    /// Mission time T (s), in [T_min, 1e6] with T_min the minimum flight time. Not in Table 1; 120 s is
    /// the value of the paper's ASR-vs-P_ave figure.
    pub duration_s: f64,
    /// Number of slots N, 1..=20000 (`limits::MAX_SLOTS`). Table 1: 100.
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
    /// Network average power P_ave (dBm), in [-100, 60]. Table 1: 0.
    pub p_ave_dbm: f64,
    /// Peak powers Pa_hat = Pb_hat = peak_to_average * P_ave (linear ratio), in (1, 1000]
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
    /// Reference SNR gamma0 = beta0 / N0 at 1 m (dB), in [0, 150]. Table 1: 80.
    pub gamma0_db: f64,
    /// G2G (Bob-Eve) path-loss exponent eta, in (2, 10]. Not in Table 1; default 3
    /// (a typical ground-level exponent, between free space and urban 4).
    pub eta: f64,
    /// Carrier frequency (Hz), in [1e6, 1e12], used only for the deterministic LoS phase
    /// of the link-level simulator. Default 2.4 GHz.
    pub carrier_hz: f64,
    /// Rician K-factor (dB) of the simulated air-to-ground links: a number >= -20
    /// or +inf; absent or +inf = pure LoS (the paper). Issue 10, scenario/impairments.rs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rician_k_db: Option<f64>,
    /// Nakagami-m shape of the simulated air-to-ground links (power gain ~
    /// Gamma(m, 1/m)): a number in [0.5, 1e4]; absent = no Nakagami fading.
    /// Not together with rician_k_db (docs/impairments.md section 6).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nakagami_m: Option<f64>,
}

impl Default for Channel {
    fn default() -> Self {
        Channel {
            gamma0_db: 80.0,
            eta: 3.0,
            carrier_hz: 2.4e9,
            rician_k_db: None,
            nakagami_m: None,
        }
    }
}

/// Monte-Carlo settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    /// Master seed of every random stream: any u64. In TOML an integer when
    /// below 2^63 (TOML integers are i64), a decimal string otherwise.
    #[serde(with = "seed_repr")]
    pub seed: u64,
    /// Symbols per G2G coherence block (one draw of g_be per block), 1..=1e7. Default 100.
    pub coherence_symbols: u64,
    /// Secrecy-outage target rate (bit/s/Hz, finite, >= 0); absent = each slot's
    /// designed rate rsec_ideal. Issue 10, scenario/impairments.rs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_rate: Option<f64>,
    /// Precision target: the standard error of the signed ASR to reach (finite,
    /// > 0); absent = a fixed `--trials`. docs/statistics.md "A precision target".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_stderr: Option<f64>,
    /// The Monte-Carlo monitors to run, by registered name (`sim::monitors::REGISTRY`,
    /// e.g. `["zero_rate_blocks"]`), each at most once (checked with the
    /// Monte-Carlo settings, `SimConfig::check`); default none. `--monitor` flags
    /// replace the list.
    pub monitors: Vec<String>,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            seed: 20_210_601,
            coherence_symbols: 100,
            target_rate: None,
            target_stderr: None,
            monitors: Vec::new(),
        }
    }
}

impl Scenario {
    /// The built-in Table-1 scenario (identical to `scenarios/paper.toml`).
    pub fn paper() -> Self {
        Scenario::default()
    }

    /// Exit 2 naming `geometry.extra_eves_xy_m` when it is set: `command`
    /// simulates one Eve (several Eves reach `solve`, the Python front and the
    /// uncoded long-packet chain of `simulate` and `validate`).
    pub fn one_eve_only(&self, command: &str) -> Result<()> {
        if self.geometry.extra_eves_xy_m.is_empty() {
            return Ok(());
        }
        Err(Error::input(
            "geometry.extra_eves_xy_m",
            format!(
                "{command} simulates one Eve; allowed: an empty list (several Eves reach \
                 `solve`, `sweep`, and `simulate` / `validate` without coding.code and \
                 fbl.blocklength)"
            ),
        ))
    }

    /// The Eve models' parameters: every Eve's position (the scenario's Eve
    /// first) and the uncertainty radius (docs/extending.md, "Eve model").
    pub fn eve_spec(&self) -> EveSpec {
        let g = &self.geometry;
        let mut positions = vec![g.eve_xy_m];
        positions.extend_from_slice(&g.extra_eves_xy_m);
        EveSpec {
            positions,
            radius: g.eve_uncertainty_m,
        }
    }

    /// The first field that fixes a schedule (geometry, speed, T, N) and
    /// differs between `self` and `other`: (field, self's value, other's value).
    pub fn mission_difference(&self, other: &Scenario) -> Option<(&'static str, String, String)> {
        let (a, b) = (&self.geometry, &other.geometry);
        let (m, n) = (&self.mobility, &other.mobility);
        let xy = |v: [f64; 2]| format!("{v:?}");
        let pairs: [(&'static str, String, String); 8] = [
            (
                "geometry.height_m",
                a.height_m.to_string(),
                b.height_m.to_string(),
            ),
            ("geometry.bob_xy_m", xy(a.bob_xy_m), xy(b.bob_xy_m)),
            ("geometry.eve_xy_m", xy(a.eve_xy_m), xy(b.eve_xy_m)),
            ("geometry.start_xy_m", xy(a.start_xy_m), xy(b.start_xy_m)),
            ("geometry.end_xy_m", xy(a.end_xy_m), xy(b.end_xy_m)),
            (
                "mobility.speed_mps",
                m.speed_mps.to_string(),
                n.speed_mps.to_string(),
            ),
            (
                "mobility.duration_s",
                m.duration_s.to_string(),
                n.duration_s.to_string(),
            ),
            ("mobility.slots", m.slots.to_string(), n.slots.to_string()),
        ];
        pairs.into_iter().find(|(_, x, y)| x != y)
    }

    /// The validated system in linear SI units, built by [`System::new`]
    /// (whose model-domain checks [`Scenario::validate`]'s ranges imply).
    pub fn system(&self) -> Result<System> {
        self.validate()?;
        let (g, p) = (&self.geometry, &self.power);
        let p_ave = dbm_to_watt(p.p_ave_dbm);
        let peak = p.peak_to_average * p_ave;
        System::new(SystemSpec {
            height: g.height_m,
            bob: g.bob_xy_m,
            eve: g.eve_xy_m,
            start: g.start_xy_m,
            end: g.end_xy_m,
            speed: self.mobility.speed_mps,
            duration: self.mobility.duration_s,
            slots: self.mobility.slots as usize,
            gamma0: db_to_linear(self.channel.gamma0_db),
            eta: self.channel.eta,
            p_ave,
            budget: Budget::new(p.lambda * p_ave, peak, (1.0 - p.lambda) * p_ave, peak)?,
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
