//! Issue-10 scenario fields: what the simulation relaxes of the paper's model
//! (docs/impairments.md). The solver never reads them: it designs on the ideal
//! model; they change only what is simulated and evaluated.

use super::Scenario;
use super::limits::{self, position};
use crate::error::{Error, Result};
use crate::model::eve_region::worst_case_eve_position;
use crate::model::fading::{FadingSpec, MAX_NAKAGAMI_M, MIN_NAKAGAMI_M};
use crate::model::impairments::LsBlock;
use crate::model::units::{db_to_linear, dbm_to_watt};
use crate::model::{Point, System, distance};
use serde::{Deserialize, Serialize};

/// Bob's receiver (`[bob]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BobSettings {
    /// Fraction of the forwarded AN power Bob's cancellation leaves (dB, <= 0;
    /// absent = perfect cancellation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub an_residual_db: Option<f64>,
    /// How Bob removes his AN: with the true coefficient ("perfect", default) or
    /// with its least-squares estimate per coherence block ("estimated",
    /// docs/impairments.md section 2).
    #[serde(skip_serializing_if = "AnCancellation::is_perfect")]
    pub an_cancellation: AnCancellation,
}

/// Bob's AN cancellation (`bob.an_cancellation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AnCancellation {
    /// Bob subtracts his AN with the true composite coefficient (the paper).
    #[default]
    Perfect,
    /// Bob subtracts `c_hat z`, `c_hat` the least-squares estimate from the same
    /// coherence block (docs/impairments.md eqs. (I3)-(I6)).
    Estimated,
}

impl AnCancellation {
    /// True for the paper's perfect cancellation.
    pub fn is_perfect(&self) -> bool {
        *self == AnCancellation::Perfect
    }
}

/// Largest accepted `bob.an_residual_db` (dB): a residual above the AN itself is not a residual.
pub const MAX_AN_RESIDUAL_DB: f64 = 0.0;

/// Smallest coherence block (symbols) for LS-estimated cancellation (docs/impairments.md (I3)).
pub const MIN_LS_BLOCK_SYMBOLS: u64 = 2;

/// Smallest coherence block (symbols) under Rician fading: the per-block SINR
/// estimate `|h^|^2 (M-2)/RSS - 1/S` needs M >= 3 (docs/statistics.md).
pub const MIN_FADING_BLOCK_SYMBOLS: u64 = 3;

/// The impairments of the simulated world, in linear units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Impairments {
    /// rho: residual fraction of the forwarded AN power at Bob (0 = perfect).
    pub an_residual: f64,
    /// Where Eve really is (None = where the design put her).
    pub eve_true_xy_m: Option<[f64; 2]>,
    /// Radius r (m) of Eve's uncertainty disk around the designed position
    /// (`geometry.eve_uncertainty_m`): `asr_worst_case` is reported when r > 0.
    pub eve_uncertainty_m: f64,
    /// Eve simulated, per slot, at the disk's point nearest to the UAV (the
    /// worst case of docs/robust-eve.md section 2).
    pub eve_at_worst_point: bool,
    /// Small-scale fading of the three air-to-ground links (LoS = the paper;
    /// `channel.rician_k_db` or `channel.nakagami_m`, docs/impairments.md
    /// sections 3 and 6), validated once by [`Scenario::fading`].
    #[serde(flatten)]
    pub fading: FadingSpec,
    /// Secrecy-outage target (bit/s/Hz; None = each slot's rsec_ideal;
    /// `simulation.target_rate`). Changes no rate, only the outage columns.
    pub target_rate: Option<f64>,
    /// Bob's AN cancellation; with `Estimated`, `ls_block_symbols` is its block L.
    pub an_cancellation: AnCancellation,
    /// L: symbols per coherence block of the LS estimate (`simulation.coherence_symbols`).
    pub ls_block_symbols: u64,
}

impl Impairments {
    /// The paper's world: no impairment, no uncertainty disk.
    pub const IDEAL: Impairments = Impairments {
        an_residual: 0.0,
        eve_true_xy_m: None,
        eve_uncertainty_m: 0.0,
        eve_at_worst_point: false,
        fading: FadingSpec::Los,
        target_rate: None,
        an_cancellation: AnCancellation::Perfect,
        ls_block_symbols: 0,
    };

    /// True when the simulated world is the paper's.
    pub fn is_ideal(&self) -> bool {
        self.an_residual == 0.0
            && self.eve_true_xy_m.is_none()
            && !self.eve_at_worst_point
            && !self.fading.is_faded()
            && self.an_cancellation.is_perfect()
    }

    /// The LS block when Bob estimates his AN coefficient (None: perfect).
    pub fn ls_block(&self) -> Option<LsBlock> {
        match self.an_cancellation {
            AnCancellation::Perfect => None,
            AnCancellation::Estimated => LsBlock::new(self.ls_block_symbols),
        }
    }

    /// One line naming every impairment (empty when ideal).
    pub fn describe(&self) -> String {
        let mut v = Vec::new();
        if self.fading.is_faded() {
            v.push(self.fading.law().describe());
        }
        if self.an_residual > 0.0 {
            v.push(format!(
                "AN residual at Bob {} dB",
                10.0 * self.an_residual.log10()
            ));
        }
        if !self.an_cancellation.is_perfect() {
            v.push(format!(
                "Bob's AN cancellation LS-estimated per block of {} symbols",
                self.ls_block_symbols
            ));
        }
        if let Some([x, y]) = self.eve_true_xy_m {
            v.push(format!("Eve really at ({x}, {y}) m"));
        }
        if self.eve_at_worst_point {
            v.push(format!(
                "Eve at each slot's worst point of the {} m disk",
                self.eve_uncertainty_m
            ));
        }
        v.join(", ")
    }

    /// The system the simulation runs in: `design` with Eve at her true position.
    pub fn simulated_system(&self, design: &System) -> System {
        System {
            eve: self.eve_true_xy_m.unwrap_or(design.eve),
            ..design.clone()
        }
    }

    /// The simulated system of a slot with the UAV at `w`: Eve at the disk's point
    /// nearest to `w` with `eve_at_worst_point`, else [`Self::simulated_system`].
    pub fn simulated_system_at(&self, design: &System, w: Point) -> System {
        if !self.eve_at_worst_point {
            return self.simulated_system(design);
        }
        System {
            eve: worst_case_eve_position(w, design.eve, self.eve_uncertainty_m),
            ..design.clone()
        }
    }
}

impl Scenario {
    /// Check the issue-10 fields (exit 2 naming the field).
    pub(super) fn validate_impairments(&self) -> Result<()> {
        self.fading()?;
        if let Some(t) = self.simulation.target_rate
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(Error::input(
                "simulation.target_rate",
                format!(
                    "{} is out of range; allowed: a finite number of bit/s/Hz >= 0",
                    crate::error::short_num(t)
                ),
            ));
        }
        if let Some(r) = self.bob.an_residual_db
            && (r.is_nan() || r > MAX_AN_RESIDUAL_DB)
        {
            return Err(Error::input(
                "bob.an_residual_db",
                format!(
                    "{} is out of range; allowed: a number of dB <= {MAX_AN_RESIDUAL_DB} (a fraction of the AN power; -inf = perfect cancellation)",
                    crate::error::short_num(r)
                ),
            ));
        }
        self.validate_an_cancellation()?;
        self.validate_fading_blocks()?;
        let g = &self.geometry;
        if g.eve_at_worst_point && g.eve_true_xy_m.is_some() {
            return Err(Error::input(
                "geometry.eve_at_worst_point",
                "cannot be combined with geometry.eve_true_xy_m; allowed: one of the two",
            ));
        }
        if let Some(p) = g.eve_true_xy_m {
            position("geometry.eve_true_xy_m", p)?;
            let d = distance(g.bob_xy_m, p);
            if d < limits::MIN_BOB_EVE_M {
                return Err(Error::input(
                    "geometry.eve_true_xy_m",
                    format!(
                        "Eve's true position is {} m from Bob (geometry.bob_xy_m); allowed: a horizontal Bob-Eve distance >= {} m",
                        limits::num(d),
                        limits::MIN_BOB_EVE_M
                    ),
                ));
            }
            let peak = self.power.peak_to_average * dbm_to_watt(self.power.p_ave_dbm);
            limits::peak_g2g_snr(
                peak,
                db_to_linear(self.channel.gamma0_db),
                d,
                self.channel.eta,
            )
            .map_err(|e| {
                Error::input(
                    "geometry.eve_true_xy_m",
                    format!("at Eve's true position: {e}"),
                )
            })?;
        }
        Ok(())
    }

    /// The fading of the simulated links: the one check of `channel.rician_k_db`
    /// and `channel.nakagami_m` (exit 2 naming the field and the range).
    pub fn fading(&self) -> Result<FadingSpec> {
        let c = &self.channel;
        match (c.rician_k_db, c.nakagami_m) {
            (Some(_), Some(_)) => Err(Error::input(
                "channel.rician_k_db, channel.nakagami_m",
                "two fading laws for the same links; allowed: one of channel.rician_k_db and channel.nakagami_m",
            )),
            (None, None) => Ok(FadingSpec::Los),
            (Some(k), None) => (k >= limits::MIN_RICIAN_K_DB && k != f64::NEG_INFINITY)
                .then(|| FadingSpec::rician(db_to_linear(k)))
                .flatten()
                .ok_or_else(|| {
                    Error::input(
                        "channel.rician_k_db",
                        format!(
                            "{k} is out of range; allowed: a number of dB >= {} or +inf (pure LoS)",
                            limits::MIN_RICIAN_K_DB
                        ),
                    )
                }),
            (None, Some(m)) => FadingSpec::nakagami(m).ok_or_else(|| {
                Error::input(
                    "channel.nakagami_m",
                    format!(
                        "{} is out of range; allowed: a number in [{MIN_NAKAGAMI_M}, {}] (m = 1 is Rayleigh)",
                        limits::num(m),
                        limits::num(MAX_NAKAGAMI_M)
                    ),
                )
            }),
        }
    }

    /// The field that set the fading (for messages).
    fn fading_field(&self) -> String {
        match (self.channel.rician_k_db, self.channel.nakagami_m) {
            (_, Some(m)) => format!("channel.nakagami_m = {}", limits::num(m)),
            (k, None) => format!(
                "channel.rician_k_db = {}",
                limits::num(k.unwrap_or(f64::INFINITY))
            ),
        }
    }

    /// Fading needs coherence blocks of >= 3 symbols: the per-block SINR
    /// estimate (docs/statistics.md "Block estimators under fading") divides by
    /// `M_k - 2`, so shorter blocks have no unbiased SINR estimate to report.
    fn validate_fading_blocks(&self) -> Result<()> {
        let fading = self.fading()?;
        let l = self.simulation.coherence_symbols;
        if fading.is_faded() && l < MIN_FADING_BLOCK_SYMBOLS {
            let field = if self.channel.nakagami_m.is_some() {
                "simulation.coherence_symbols, channel.nakagami_m"
            } else {
                "simulation.coherence_symbols, channel.rician_k_db"
            };
            return Err(Error::input(
                field,
                format!(
                    "coherence blocks of {l} symbol(s) with {} fading ({}): the per-block SINR estimate needs >= {MIN_FADING_BLOCK_SYMBOLS} symbols per block (docs/statistics.md \"Block estimators under fading\"); allowed: simulation.coherence_symbols in {MIN_FADING_BLOCK_SYMBOLS}..={} with fading, or {}",
                    if self.channel.nakagami_m.is_some() {
                        "Nakagami-m"
                    } else {
                        "Rician"
                    },
                    self.fading_field(),
                    limits::MAX_COHERENCE_SYMBOLS,
                    if self.channel.nakagami_m.is_some() {
                        "channel.nakagami_m absent (no fading)"
                    } else {
                        "channel.rician_k_db absent or inf (pure LoS)"
                    }
                ),
            ));
        }
        Ok(())
    }

    /// `bob.an_cancellation = "estimated"` needs blocks of >= 2 symbols and no fixed residual.
    fn validate_an_cancellation(&self) -> Result<()> {
        if self.bob.an_cancellation.is_perfect() {
            return Ok(());
        }
        let l = self.simulation.coherence_symbols;
        if l < MIN_LS_BLOCK_SYMBOLS {
            return Err(Error::input(
                "bob.an_cancellation",
                format!(
                    "\"estimated\" needs simulation.coherence_symbols >= {MIN_LS_BLOCK_SYMBOLS} (it is {l}): with one symbol per block the least-squares estimate of the AN coefficient absorbs the whole sample; allowed: \"perfect\", or \"estimated\" with simulation.coherence_symbols in {MIN_LS_BLOCK_SYMBOLS}..={}",
                    limits::MAX_COHERENCE_SYMBOLS
                ),
            ));
        }
        if self.bob.an_residual_db.is_some() {
            return Err(Error::input(
                "bob.an_cancellation",
                "\"estimated\" cannot be combined with bob.an_residual_db (two models of the same residual); allowed: one of bob.an_cancellation = \"estimated\" and bob.an_residual_db",
            ));
        }
        Ok(())
    }

    /// The simulated world's impairments (after `validate`).
    pub fn impairments(&self) -> Impairments {
        Impairments {
            an_residual: self.bob.an_residual_db.map_or(0.0, db_to_linear),
            eve_true_xy_m: self.geometry.eve_true_xy_m,
            eve_uncertainty_m: self.geometry.eve_uncertainty_m,
            eve_at_worst_point: self.geometry.eve_at_worst_point,
            // +inf dB is the paper's LoS channel (the LoS path, bit for bit), and
            // so is any K above the point-mass limit of the quadrature rule.
            fading: self.fading().unwrap_or_default(),
            target_rate: self.simulation.target_rate,
            an_cancellation: self.bob.an_cancellation,
            ls_block_symbols: self.simulation.coherence_symbols,
        }
    }
}
