//! A sweep axis's dotted field name (`power.lambda`, `geometry.eve_xy_m.x`,
//! `geometry.extra_eves_xy_m[1].y`) and the numeric slot it names in a
//! scenario table. A pair is an array of two numbers (a position); an array
//! of pairs (`geometry.extra_eves_xy_m`) is indexed first, so a list of two
//! positions is never taken for a pair.

use super::NOT_SWEEPABLE;
use super::optional::OPTIONAL_FIELDS;

/// A dotted field name taken apart: `section.key`, then an optional list
/// index `[i]` and an optional pair component (`.x` = 0, `.y` = 1).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FieldPath<'a> {
    pub section: &'a str,
    pub key: &'a str,
    pub index: Option<usize>,
    pub component: Option<usize>,
}

impl<'a> FieldPath<'a> {
    /// The parts of `field`, or None if it is not of the forms above.
    pub(crate) fn parse(field: &'a str) -> Option<Self> {
        let parts: Vec<&str> = field.split('.').collect();
        let (section, key, component) = match parts.as_slice() {
            [s, k] => (*s, *k, None),
            [s, k, "x"] => (*s, *k, Some(0)),
            [s, k, "y"] => (*s, *k, Some(1)),
            _ => return None,
        };
        let (key, index) = match key.split_once('[') {
            None => (key, None),
            Some((k, rest)) => {
                let i = rest.strip_suffix(']')?;
                // Digits only: no sign, no spaces, no leading zeros but "0".
                if i.is_empty()
                    || !i.bytes().all(|b| b.is_ascii_digit())
                    || (i.len() > 1 && i.starts_with('0'))
                {
                    return None;
                }
                (k, Some(i.parse().ok()?))
            }
        };
        if section.is_empty() || key.is_empty() || (index.is_some() && component.is_none()) {
            return None;
        }
        Some(FieldPath {
            section,
            key,
            index,
            component,
        })
    }

    /// The numeric value this path names in `t` (None if absent or not a number).
    pub(crate) fn locate<'t>(&self, t: &'t mut toml::Table) -> Option<&'t mut toml::Value> {
        let mut v = t.get_mut(self.section)?.as_table_mut()?.get_mut(self.key)?;
        if let Some(i) = self.index {
            v = match v {
                toml::Value::Array(a) if a.iter().all(is_pair) => a.get_mut(i)?,
                _ => return None,
            };
        }
        if let Some(c) = self.component {
            v = match v {
                toml::Value::Array(_) if is_pair(v) => v.as_array_mut()?.get_mut(c)?,
                _ => return None,
            };
        }
        is_number(v).then_some(v)
    }
}

/// Whether `v` is a TOML number.
fn is_number(v: &toml::Value) -> bool {
    matches!(v, toml::Value::Float(_) | toml::Value::Integer(_))
}

/// Whether `v` is a pair: an array of exactly two numbers.
fn is_pair(v: &toml::Value) -> bool {
    matches!(v, toml::Value::Array(a) if a.len() == 2 && a.iter().all(is_number))
}

/// The `.x`, `.y` names of the pair `name`.
fn components(name: &str) -> [String; 2] {
    [format!("{name}.x"), format!("{name}.y")]
}

/// Every sweepable dotted name of the scenario: numbers, pairs as `.x`,
/// `.y`, lists of pairs as `[i].x`, `[i].y`, and the optional fields.
pub(crate) fn numeric_fields(t: &toml::Table) -> Vec<String> {
    let mut out = Vec::new();
    for (section, v) in t {
        let Some(sec) = v.as_table() else { continue };
        for (key, v) in sec {
            let name = format!("{section}.{key}");
            match v {
                _ if is_number(v) => out.push(name),
                _ if is_pair(v) => out.extend(components(&name)),
                toml::Value::Array(a) if a.iter().all(is_pair) => {
                    for i in 0..a.len() {
                        out.extend(components(&format!("{name}[{i}]")));
                    }
                }
                _ => {}
            }
        }
    }
    for o in OPTIONAL_FIELDS {
        let names = match o.pair_default {
            None => vec![o.name.to_string()],
            Some(_) => components(o.name).to_vec(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_with_and_without_index() {
        let p = FieldPath::parse("geometry.extra_eves_xy_m[1].y").unwrap();
        assert_eq!(
            (p.section, p.key, p.index, p.component),
            ("geometry", "extra_eves_xy_m", Some(1), Some(1))
        );
        let p = FieldPath::parse("power.lambda").unwrap();
        assert_eq!((p.index, p.component), (None, None));
        for bad in [
            "geometry.extra_eves_xy_m[1]",
            "geometry.extra_eves_xy_m[-1].x",
            "geometry.extra_eves_xy_m[01].x",
            "geometry.extra_eves_xy_m[].x",
            "geometry.extra_eves_xy_m[1.x",
            "a.b.z",
            "x",
        ] {
            assert_eq!(FieldPath::parse(bad), None, "{bad}");
        }
    }

    #[test]
    fn a_list_of_two_positions_is_not_a_pair() {
        let mut t: toml::Table = toml::from_str(
            "[geometry]\neve_xy_m = [100.0, 0.0]\nextra_eves_xy_m = [[-100.0, 0.0], [0.0, 150.0]]\n",
        )
        .unwrap();
        let names = numeric_fields(&t);
        for n in [
            "geometry.eve_xy_m.x",
            "geometry.extra_eves_xy_m[0].x",
            "geometry.extra_eves_xy_m[1].y",
        ] {
            assert!(names.contains(&n.to_string()), "{n}: {names:?}");
        }
        assert!(
            !names.contains(&"geometry.extra_eves_xy_m.x".to_string()),
            "{names:?}"
        );
        let path = FieldPath::parse("geometry.extra_eves_xy_m.x").unwrap();
        assert!(path.locate(&mut t).is_none());
        let path = FieldPath::parse("geometry.extra_eves_xy_m[1].y").unwrap();
        assert_eq!(path.locate(&mut t).and_then(|v| v.as_float()), Some(150.0));
        assert!(
            FieldPath::parse("geometry.extra_eves_xy_m[2].y")
                .unwrap()
                .locate(&mut t)
                .is_none()
        );
    }
}
