//! Any numeric scenario field as a sweep axis, by its dotted TOML name
//! (`power.lambda`, `geometry.eve_xy_m.x`): the scenario is serialised to a
//! TOML table, the field set there, and the table deserialised and validated,
//! so every present and future numeric field is sweepable. Optional fields
//! (absent from the serialised scenario when unset) are declared in
//! [`OPTIONAL_FIELDS`]; the fields the solver never reads in [`SIMULATION_ONLY`].

mod optional;
mod path;

pub use optional::{OPTIONAL_FIELDS, OptionalField};
use optional::{SIMULATION_ONLY, insert_absent, insert_default_fbl};
pub(crate) use optional::{is_optional, is_simulation_only};
use path::{FieldPath, numeric_fields};

use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// Fields that cannot be an axis, with the reason.
const NOT_SWEEPABLE: [(&str, &str); 1] = [(
    "mobility.slots",
    "the per-slot arrays need one slot count for the whole sweep",
)];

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
    FieldPath::parse(field)
        .and_then(|p| p.locate(t))
        .ok_or_else(unknown)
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
