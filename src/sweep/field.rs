//! Any numeric scenario field as a sweep axis, by its dotted TOML name
//! (`power.lambda`, `geometry.eve_xy_m.x`): the scenario is serialised to a
//! TOML table, the field set there, and the table deserialised and validated,
//! so every present and future numeric field is sweepable. Optional fields
//! (absent from the serialised scenario when unset) are declared in
//! [`OPTIONAL_FIELDS`]; the fields the solver never reads in [`SIMULATION_ONLY`].

use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// Fields that cannot be an axis, with the reason.
const NOT_SWEEPABLE: [(&str, &str); 1] = [(
    "mobility.slots",
    "the per-slot arrays need one slot count for the whole sweep",
)];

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
pub(crate) const SIMULATION_ONLY: &[&str] = &[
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
fn insert_absent(t: &mut toml::Table, field: &str) -> Result<()> {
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
fn insert_default_fbl(t: &mut toml::Table) -> Result<()> {
    if t.contains_key("fbl") {
        return Ok(());
    }
    let d = toml::Table::try_from(crate::scenario::FblSettings::default())
        .map_err(|e| Error::internal(format!("fbl to TOML: {e}")))?;
    t.insert("fbl".into(), toml::Value::Table(d));
    Ok(())
}

/// The design-relevant part of a scenario table as text: the table with every
/// [`SIMULATION_ONLY`] field removed, serialised (the solve cache's key).
pub(crate) fn design_key(t: &toml::Table) -> Result<String> {
    let mut d = t.clone();
    for f in SIMULATION_ONLY {
        match f.split_once('.') {
            None => {
                d.remove(*f);
            }
            Some((s, k)) => {
                if let Some(sec) = d.get_mut(s).and_then(|v| v.as_table_mut()) {
                    sec.remove(k);
                }
            }
        }
    }
    toml::to_string(&d).map_err(|e| Error::internal(format!("design key: {e}")))
}

/// The scenario as a TOML table (a seed above 2^63 - 1 becomes its decimal
/// string, which the scenario parser reads back exactly).
pub fn scenario_table(s: &Scenario) -> Result<toml::Table> {
    toml::Table::try_from(s).map_err(|e| Error::internal(format!("scenario to TOML: {e}")))
}

/// Every sweepable dotted name of the scenario (pairs as `.x`, `.y`).
pub(crate) fn numeric_fields(t: &toml::Table) -> Vec<String> {
    let mut out = Vec::new();
    for (section, v) in t {
        let Some(sec) = v.as_table() else { continue };
        for (key, v) in sec {
            let name = format!("{section}.{key}");
            match v {
                toml::Value::Float(_) | toml::Value::Integer(_) => out.push(name),
                toml::Value::Array(a) if a.len() == 2 => {
                    out.push(format!("{name}.x"));
                    out.push(format!("{name}.y"));
                }
                _ => {}
            }
        }
    }
    for o in OPTIONAL_FIELDS {
        let names = match o.pair_default {
            None => vec![o.name.to_string()],
            Some(_) => vec![format!("{}.x", o.name), format!("{}.y", o.name)],
        };
        for n in names {
            if !out.contains(&n) {
                out.push(n);
            }
        }
    }
    out.retain(|n| NOT_SWEEPABLE.iter().all(|(f, _)| f != n));
    out
}

/// The slot of `field` in `t`, checked to be a number that may be an axis.
fn slot<'a>(t: &'a mut toml::Table, field: &str) -> Result<&'a mut toml::Value> {
    if let Some((_, why)) = NOT_SWEEPABLE.iter().find(|(f, _)| *f == field) {
        return Err(Error::input(
            field,
            format!("cannot be a sweep axis: {why}"),
        ));
    }
    numeric_slot(t, field)
}

/// The slot of `field` in `t`, checked to be a number.
fn numeric_slot<'a>(t: &'a mut toml::Table, field: &str) -> Result<&'a mut toml::Value> {
    if field.starts_with("fbl.") {
        insert_default_fbl(t)?;
    }
    let known = numeric_fields(t).join(", ");
    insert_absent(t, field)?;
    let unknown = || {
        Error::input(
            field,
            format!("no such numeric scenario field; allowed: {known}"),
        )
    };
    let parts: Vec<&str> = field.split('.').collect();
    let (section, key, comp) = match parts.as_slice() {
        [s, k] => (*s, *k, None),
        [s, k, "x"] => (*s, *k, Some(0)),
        [s, k, "y"] => (*s, *k, Some(1)),
        _ => return Err(unknown()),
    };
    let v = t
        .get_mut(section)
        .and_then(|v| v.as_table_mut())
        .and_then(|t| t.get_mut(key))
        .ok_or_else(unknown)?;
    let v = match comp {
        None => v,
        Some(i) => match v {
            toml::Value::Array(a) if a.len() == 2 => &mut a[i],
            _ => return Err(unknown()),
        },
    };
    match v {
        toml::Value::Float(_) | toml::Value::Integer(_) => Ok(v),
        _ => Err(unknown()),
    }
}

/// Check that `field` names a numeric scenario field.
pub(crate) fn check_field(base: &Scenario, field: &str) -> Result<()> {
    slot(&mut scenario_table(base)?, field).map(|_| ())
}

/// Set `field` to `value` in `t` (integer fields take integral values only).
pub(crate) fn set_field(t: &mut toml::Table, field: &str, value: f64) -> Result<()> {
    set_number(slot(t, field)?, field, value)
}

/// Set the numeric slot `v` of `field` to `value` (integral for an integer field).
fn set_number(v: &mut toml::Value, field: &str, value: f64) -> Result<()> {
    *v = match v {
        toml::Value::Integer(_) => {
            if value.fract() != 0.0 || !(0.0..=9.007_199_254_740_992e15).contains(&value) {
                return Err(Error::input(
                    field,
                    format!("{value} is out of range; allowed: an integer in [0, 2^53]"),
                ));
            }
            toml::Value::Integer(value as i64)
        }
        _ => toml::Value::Float(value),
    };
    Ok(())
}

/// A value [`with_values`] sets: a number (as a sweep axis sets it) or a flag
/// or name (as a scenario file sets it).
#[derive(Debug, Clone, PartialEq)]
pub enum FieldValue {
    Number(f64),
    Flag(bool),
    Name(String),
}

/// `base` with each dotted field of `values` set, validated: numbers by the
/// code of `sweep --axis` (the same names and errors, present fields before
/// optional ones as at a sweep point; `mobility.slots` too), flags and names
/// as `section.key` of a scenario file (errors name the field).
pub fn with_values(base: &Scenario, values: &[(String, FieldValue)]) -> Result<Scenario> {
    let mut t = scenario_table(base)?;
    for optional in [false, true] {
        for (f, v) in values {
            if let FieldValue::Number(x) = v
                && is_optional(f) == optional
            {
                set_number(numeric_slot(&mut t, f)?, f, *x)?;
            }
        }
    }
    for (f, v) in values {
        let v = match v {
            FieldValue::Number(_) => continue,
            FieldValue::Flag(b) => toml::Value::Boolean(*b),
            FieldValue::Name(s) => toml::Value::String(s.clone()),
        };
        let sec = match f.split_once('.') {
            Some((s, k)) if !k.is_empty() && !k.contains('.') => t
                .entry(s)
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                .as_table_mut()
                .map(|sec| (sec, k)),
            _ => None,
        };
        let Some((sec, key)) = sec else {
            return Err(Error::input(
                f.as_str(),
                "no such scenario field; allowed: section.key for a flag or a name",
            ));
        };
        sec.insert(key.to_string(), v);
    }
    let s: Scenario = serde_path_to_error::deserialize(toml::Value::Table(t))
        .map_err(|e| Error::input(e.path().to_string(), e.inner().to_string()))?;
    s.validate()?;
    Ok(s)
}

/// The scenario `t` describes, validated.
pub(crate) fn scenario_from_table(t: toml::Table) -> Result<Scenario> {
    let s: Scenario = toml::Value::Table(t)
        .try_into()
        .map_err(|e| Error::internal(format!("scenario from TOML: {e}")))?;
    s.validate()?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_components_and_scalars_are_set() {
        let base = Scenario::paper();
        let mut t = scenario_table(&base).unwrap();
        set_field(&mut t, "geometry.eve_xy_m.y", -30.0).unwrap();
        set_field(&mut t, "power.lambda", 0.25).unwrap();
        set_field(&mut t, "simulation.coherence_symbols", 7.0).unwrap();
        let s = scenario_from_table(t).unwrap();
        assert_eq!(s.geometry.eve_xy_m, [100.0, -30.0]);
        assert_eq!(s.power.lambda, 0.25);
        assert_eq!(s.simulation.coherence_symbols, 7);
    }

    #[test]
    fn unknown_and_unsweepable_fields_are_refused_by_name() {
        let base = Scenario::paper();
        for f in [
            "power.nope",
            "geometry.eve_xy_m.z",
            "geometry.eve_xy_m",
            "mobility.slots",
            "x",
        ] {
            match check_field(&base, f) {
                Err(Error::Input { field, .. }) => assert_eq!(field, f),
                other => panic!("{f}: {other:?}"),
            }
        }
        let mut t = scenario_table(&base).unwrap();
        assert!(set_field(&mut t, "simulation.coherence_symbols", 1.5).is_err());
    }

    #[test]
    fn optional_fields_are_axes_with_their_absent_defaults() {
        let base = Scenario::paper();
        for f in [
            "bob.an_residual_db",
            "geometry.eve_true_xy_m.x",
            "geometry.eve_true_xy_m.y",
        ] {
            check_field(&base, f).unwrap();
            assert!(numeric_fields(&scenario_table(&base).unwrap()).contains(&f.to_string()));
        }
        let mut t = scenario_table(&base).unwrap();
        set_field(&mut t, "geometry.eve_true_xy_m.y", 20.0).unwrap();
        set_field(&mut t, "bob.an_residual_db", f64::NEG_INFINITY).unwrap();
        let s = scenario_from_table(t).unwrap();
        // The absent pair's other component is the designed Eve's.
        assert_eq!(s.geometry.eve_true_xy_m, Some([100.0, 20.0]));
        assert_eq!(s.bob.an_residual_db, Some(f64::NEG_INFINITY));
        assert_eq!(s.impairments().an_residual, 0.0);
        let mut t = scenario_table(&base).unwrap();
        set_field(&mut t, "bob.an_residual_db", 3.0).unwrap();
        match scenario_from_table(t) {
            Err(Error::Input { field, .. }) => assert_eq!(field, "bob.an_residual_db"),
            other => panic!("{other:?}"),
        }
        assert!(check_field(&base, "bob.an_residual").is_err());
        assert!(check_field(&base, "geometry.eve_true_xy_m").is_err());
    }

    #[test]
    fn the_design_key_ignores_exactly_the_simulation_only_fields() {
        let base = Scenario::paper();
        let key = |f: &str, v: f64| {
            let mut t = scenario_table(&base).unwrap();
            set_field(&mut t, f, v).unwrap();
            design_key(&t).unwrap()
        };
        let k0 = design_key(&scenario_table(&base).unwrap()).unwrap();
        for (f, v) in [
            ("bob.an_residual_db", -20.0),
            ("geometry.eve_true_xy_m.x", 80.0),
            ("simulation.coherence_symbols", 7.0),
            ("simulation.seed", 5.0),
            ("channel.carrier_hz", 1e9),
        ] {
            assert!(is_simulation_only(f), "{f}");
            assert_eq!(key(f, v), k0, "{f}");
        }
        for (f, v) in [
            ("geometry.eve_xy_m.x", 80.0),
            ("geometry.eve_uncertainty_m", 10.0),
            ("power.lambda", 0.3),
            ("channel.eta", 3.5),
        ] {
            assert!(!is_simulation_only(f), "{f}");
            assert_ne!(key(f, v), k0, "{f}");
        }
    }
}
