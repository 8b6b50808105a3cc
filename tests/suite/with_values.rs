//! `sweep::with_values` (the Python `Scenario.with_values`): numbers set by the
//! code of `sweep --axis`, so a scenario equals the sweep point with the same
//! values; flags and names as in a scenario file; errors name the field.

use uavsec::Error;
use uavsec::scenario::Scenario;
use uavsec::sweep::{Axis, FieldValue, Grid, scenario_table, with_values};

fn num(f: &str, v: f64) -> (String, FieldValue) {
    (f.to_string(), FieldValue::Number(v))
}

fn field_of(r: uavsec::Result<Scenario>) -> String {
    match r {
        Err(Error::Input { field, .. }) => field,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn numbers_equal_the_sweep_point_with_the_same_values() {
    let base = Scenario::paper();
    // An optional pair's component given first: present fields still go first.
    let values = [
        ("geometry.eve_true_xy_m.y", 15.0),
        ("geometry.eve_xy_m.x", 80.0),
        ("power.p_ave_dbm", 5.0),
        ("bob.an_residual_db", -20.0),
        ("simulation.coherence_symbols", 7.0),
    ];
    let grid = Grid {
        axes: values
            .iter()
            .map(|(f, v)| Axis {
                field: f.to_string(),
                flag: "--axis".into(),
                values: vec![*v],
            })
            .collect(),
        schemes: vec![],
    };
    let at_point = grid.scenario(&scenario_table(&base).unwrap(), 0).unwrap();
    let set: Vec<_> = values.iter().map(|(f, v)| num(f, *v)).collect();
    let s = with_values(&base, &set).unwrap();
    assert_eq!(s, at_point);
    assert_eq!(s.geometry.eve_true_xy_m, Some([80.0, 15.0]));
    assert_eq!(s.power.p_ave_dbm, 5.0);
    assert_eq!(with_values(&base, &[]).unwrap(), base);
}

#[test]
fn slots_flags_and_names_are_settable() {
    let base = Scenario::paper();
    let s = with_values(
        &base,
        &[
            num("mobility.slots", 50.0),
            ("geometry.eve_at_worst_point".into(), FieldValue::Flag(true)),
            num("geometry.eve_uncertainty_m", 10.0),
        ],
    )
    .unwrap();
    assert_eq!(s.mobility.slots, 50);
    assert!(s.geometry.eve_at_worst_point);
    assert_eq!(s.geometry.eve_uncertainty_m, 10.0);
}

#[test]
fn errors_name_the_field() {
    let base = Scenario::paper();
    for (f, v) in [
        ("power.p_ave_dbm", 100.0),
        ("power.nope", 1.0),
        ("geometry.eve_xy_m.z", 1.0),
        ("mobility.slots", 1.5),
        ("bob.an_residual_db", 3.0),
    ] {
        assert_eq!(field_of(with_values(&base, &[num(f, v)])), f, "{f}");
    }
    let flag = |f: &str, v: FieldValue| field_of(with_values(&base, &[(f.into(), v)]));
    assert_eq!(
        flag(
            "geometry.eve_at_worst_point",
            FieldValue::Name("yes".into())
        ),
        "geometry.eve_at_worst_point"
    );
    assert_eq!(
        flag("geometry.no_such_flag", FieldValue::Flag(true)),
        "geometry.no_such_flag"
    );
    assert_eq!(flag("toplevel", FieldValue::Flag(true)), "toplevel");
}
