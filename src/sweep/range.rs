//! Axis values from the command line: `start:stop:step` ranges built from an
//! integer count, or comma lists (docs/hdf5-layout.md, "Axis values").

use crate::error::{Error, Result};

/// Largest number of values one sweep axis may have.
pub(crate) const MAX_AXIS_POINTS: usize = 10_000;

/// Relative tolerance within which (stop - start) / step counts as an integer.
const COUNT_TOL: f64 = 1e-9;

/// A list value: a number, or `inf` / `-inf` (an optional field's "absent"
/// end, e.g. `bob.an_residual_db=-inf`; the field's validation decides).
fn list_number(field: &str, s: &str) -> Result<f64> {
    match s.trim() {
        "inf" | "+inf" => Ok(f64::INFINITY),
        "-inf" => Ok(f64::NEG_INFINITY),
        _ => number(field, s),
    }
}

fn number(field: &str, s: &str) -> Result<f64> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| Error::input(field, format!("{s:?} is not a number")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::input(field, format!("{s} is not a finite number")))
    }
}

/// Number of values of `start:stop:step`: round(q) + 1 when q = (stop - start)/step
/// is within a relative 1e-9 of an integer (then `true`: the range ends at
/// stop), else floor(q) + 1.
pub(crate) fn range_count(start: f64, stop: f64, step: f64) -> (f64, bool) {
    let q = (stop - start) / step;
    let r = q.round();
    // Relative 1e-9, plus the rounding of start and stop themselves (a few ulps
    // of the larger, in units of step: 120:120.0000001:1e-8 has q = 10.0000008).
    let ulps = 4.0 * f64::EPSILON * start.abs().max(stop.abs()) / step;
    if (q - r).abs() <= COUNT_TOL * r.abs().max(1.0) + ulps {
        (r + 1.0, true)
    } else {
        (q.floor() + 1.0, false)
    }
}

/// The values of `start:stop:step`: start + k step for k < count, the last one
/// snapped to `stop` when it equals it within rounding.
fn range_values(field: &str, text: &str, a: f64, b: f64, h: f64) -> Result<Vec<f64>> {
    if h <= 0.0 || h.is_nan() {
        return Err(Error::input(
            field,
            format!("step {h} of {text:?}; allowed: step > 0"),
        ));
    }
    if b < a {
        return Err(Error::input(
            field,
            format!("{text:?} has stop < start; allowed: start <= stop"),
        ));
    }
    let (count, ends_at_stop) = range_count(a, b, h);
    if count.is_nan() || count > MAX_AXIS_POINTS as f64 {
        return Err(Error::input(
            field,
            format!("{text:?} has {count:e} values; allowed: at most {MAX_AXIS_POINTS} per axis"),
        ));
    }
    let n = count as usize;
    let mut v: Vec<f64> = (0..n).map(|k| a + k as f64 * h).collect();
    if let (true, Some(last)) = (ends_at_stop, v.last_mut()) {
        *last = b;
    }
    Ok(v)
}

/// Parse `start:stop:step` (stop included when within rounding).
fn parse_range(field: &str, text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(Error::input(
            field,
            format!("{text:?} is not a range; allowed: start:stop:step or a comma list"),
        ));
    }
    let (a, b, h) = (
        number(field, parts[0])?,
        number(field, parts[1])?,
        number(field, parts[2])?,
    );
    range_values(field, text, a, b, h)
}

/// Parse a comma list whose items are numbers, `inf`, `-inf` or ranges
/// `start:stop:step` (docs/hdf5-layout.md, "Axis values"): `-inf,-60:0:10`.
pub fn parse_axis(field: &str, text: &str) -> Result<Vec<f64>> {
    let too_many = || {
        Error::input(
            field,
            format!("more than {MAX_AXIS_POINTS} values; allowed: 1..={MAX_AXIS_POINTS}"),
        )
    };
    if text.split(',').count() > MAX_AXIS_POINTS {
        return Err(too_many());
    }
    let mut values = Vec::new();
    for item in text.split(',') {
        if item.contains(':') {
            values.extend(parse_range(field, item.trim())?);
        } else {
            values.push(list_number(field, item)?);
        }
        if values.len() > MAX_AXIS_POINTS {
            return Err(too_many());
        }
    }
    if values.is_empty() {
        return Err(Error::input(field, "no value; allowed: 1..=10000 values"));
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_built_from_an_integer_count() {
        let v = parse_axis("--lambda", "0.09:1:0.07").unwrap();
        assert_eq!(v.len(), 14);
        assert!((v[13] - 1.0).abs() < 1e-15 && v[13] == 1.0, "{v:?}");
        let v = parse_axis("--duration-s", "120:120.0000001:1e-8").unwrap();
        assert_eq!(v.len(), 11);
        assert_eq!(*v.last().unwrap(), 120.0000001);
        let v = parse_axis("--lambda", "0:1:0.3").unwrap();
        assert_eq!(v.len(), 4);
        assert!((v[3] - 0.9).abs() < 1e-15);
        assert_eq!(parse_axis("x", "5:5:1").unwrap(), vec![5.0]);
        assert_eq!(parse_axis("x", "1,2.5").unwrap(), vec![1.0, 2.5]);
        assert_eq!(parse_axis("x", "-200:200:100").unwrap().len(), 5);
        let v = parse_axis("x", "-inf, -60:0:30,inf").unwrap();
        assert_eq!(v, vec![f64::NEG_INFINITY, -60.0, -30.0, 0.0, f64::INFINITY]);
    }

    #[test]
    fn bad_ranges_name_the_field() {
        for bad in [
            "1:0:1",
            "0:1:0",
            "0:1:-1",
            "0:1",
            "a",
            "0:1e9:1e-3",
            "nan",
            "0:inf:1",
            "-inf:0:1",
            "1,nan",
            "1,,2",
            "0:1e4:1,1",
        ] {
            match parse_axis("--duration-s", bad) {
                Err(Error::Input { field, .. }) => assert_eq!(field, "--duration-s", "{bad}"),
                other => panic!("{bad}: {other:?}"),
            }
        }
    }
}
