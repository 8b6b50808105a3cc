//! The optional numeric scenario fields a sweep axis may set (absent from a
//! serialised scenario until set) and the fields the solver never reads
//! (docs/hdf5-layout.md, "Grid, points and dimensions" and "Solve cache").

use crate::error::{Error, Result};

/// An optional numeric scenario field: what its absence means, and for a pair
/// the field whose components an absent pair's other component takes.
pub struct OptionalField {
    pub name: &'static str,
    pub absent: &'static str,
    pub pair_default: Option<&'static str>,
    /// An integer field (inserted as an integer to be set).
    pub integer: bool,
}

/// Optional numeric fields a sweep axis may set (docs/hdf5-layout.md, "Grid,
/// points and dimensions"). Adding one is one line here.
pub const OPTIONAL_FIELDS: &[OptionalField] = &[
    OptionalField {
        name: "bob.an_residual_db",
        absent: "perfect cancellation (the same as -inf)",
        pair_default: None,
        integer: false,
    },
    OptionalField {
        name: "geometry.eve_true_xy_m",
        absent: "Eve where the design put her (geometry.eve_xy_m)",
        pair_default: Some("geometry.eve_xy_m"),
        integer: false,
    },
    OptionalField {
        name: "channel.rician_k_db",
        absent: "pure LoS (the same as inf)",
        pair_default: None,
        integer: false,
    },
    OptionalField {
        name: "channel.nakagami_m",
        absent: "no Nakagami fading",
        pair_default: None,
        integer: false,
    },
    OptionalField {
        name: "simulation.target_rate",
        absent: "each slot's design rate",
        pair_default: None,
        integer: false,
    },
    OptionalField {
        name: "fbl.blocklength",
        absent: "infinitely long codewords (no short-packet arrays)",
        pair_default: None,
        integer: true,
    },
];

/// Scenario fields (or whole `[sections]`) the solver never reads: they change
/// only what is simulated and evaluated, so points differing only in them share
/// one design (the solve cache, docs/hdf5-layout.md "Solve cache").
pub(super) const SIMULATION_ONLY: &[&str] = &[
    "bob",
    "simulation",
    "geometry.eve_true_xy_m",
    "geometry.eve_at_worst_point",
    "channel.carrier_hz",
    "channel.rician_k_db",
    "channel.nakagami_m",
];

/// Whether `field` (dotted, pair components included) is simulation-only.
pub(crate) fn is_simulation_only(field: &str) -> bool {
    SIMULATION_ONLY
        .iter()
        .any(|s| field == *s || field.starts_with(&format!("{s}.")))
}

/// The optional field `field` names (itself or a component of it).
fn optional(field: &str) -> Option<&'static OptionalField> {
    let base = field.trim_end_matches(".x").trim_end_matches(".y");
    OPTIONAL_FIELDS.iter().find(|o| {
        (o.pair_default.is_none() && o.name == field)
            || (o.pair_default.is_some() && o.name == base && base != field)
    })
}

/// Whether `field` is one of [`OPTIONAL_FIELDS`] (or a component of a pair there).
pub(crate) fn is_optional(field: &str) -> bool {
    optional(field).is_some()
}

/// Insert the absent optional field `field` into `t` (a scalar as 0.0, to be
/// set; a pair as a copy of its default pair) so that it can be set.
pub(super) fn insert_absent(t: &mut toml::Table, field: &str) -> Result<()> {
    let Some(o) = optional(field) else {
        return Ok(());
    };
    let (section, key) = o
        .name
        .split_once('.')
        .ok_or_else(|| Error::internal("optional field without a section"))?;
    let value = match o.pair_default {
        None if o.integer => toml::Value::Integer(0),
        None => toml::Value::Float(0.0),
        Some(d) => {
            let (ds, dk) = d
                .split_once('.')
                .ok_or_else(|| Error::internal("pair default without a section"))?;
            t.get(ds)
                .and_then(|v| v.get(dk))
                .cloned()
                .ok_or_else(|| Error::internal(format!("no {d} in the scenario")))?
        }
    };
    let sec = t
        .entry(section)
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let Some(sec) = sec.as_table_mut() {
        sec.entry(key).or_insert(value);
    }
    Ok(())
}

/// Insert the default `[fbl]` section (epsilon, delta) when the scenario has
/// none (it is not serialised at its defaults), so that its fields can be set.
pub(super) fn insert_default_fbl(t: &mut toml::Table) -> Result<()> {
    if t.contains_key("fbl") {
        return Ok(());
    }
    let d = toml::Table::try_from(crate::scenario::FblSettings::default())
        .map_err(|e| Error::internal(format!("fbl to TOML: {e}")))?;
    t.insert("fbl".into(), toml::Value::Table(d));
    Ok(())
}
