//! Any numeric scenario field as a sweep axis, by its dotted TOML name
//! (`power.lambda`, `geometry.eve_xy_m.x`): the scenario is serialised to a
//! TOML table, the field set there, and the table deserialised and validated,
//! so every present and future numeric field is sweepable.

use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// Fields that cannot be an axis, with the reason.
const NOT_SWEEPABLE: [(&str, &str); 1] = [(
    "mobility.slots",
    "the per-slot arrays need one slot count for the whole sweep",
)];

/// The scenario as a TOML table (a seed above 2^63 - 1 becomes its decimal
/// string, which the scenario parser reads back exactly).
pub fn scenario_table(s: &Scenario) -> Result<toml::Table> {
    toml::Table::try_from(s).map_err(|e| Error::internal(format!("scenario to TOML: {e}")))
}

/// Every sweepable dotted name of the scenario (pairs as `.x`, `.y`).
pub fn numeric_fields(t: &toml::Table) -> Vec<String> {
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
    out.retain(|n| NOT_SWEEPABLE.iter().all(|(f, _)| f != n));
    out
}

/// The slot of `field` in `t`, checked to be a number.
fn slot<'a>(t: &'a mut toml::Table, field: &str) -> Result<&'a mut toml::Value> {
    if let Some((_, why)) = NOT_SWEEPABLE.iter().find(|(f, _)| *f == field) {
        return Err(Error::input(
            field,
            format!("cannot be a sweep axis: {why}"),
        ));
    }
    let known = numeric_fields(t).join(", ");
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
pub fn check_field(base: &Scenario, field: &str) -> Result<()> {
    slot(&mut scenario_table(base)?, field).map(|_| ())
}

/// Set `field` to `value` in `t` (integer fields take integral values only).
pub fn set_field(t: &mut toml::Table, field: &str, value: f64) -> Result<()> {
    let v = slot(t, field)?;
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

/// The scenario `t` describes, validated.
pub fn scenario_from_table(t: toml::Table) -> Result<Scenario> {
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
}
