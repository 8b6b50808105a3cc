//! The checking constructors of the model types (issue 9): `Schedule::new`,
//! `System::new` (with `Budget::new`) and `SlotLink::new` refuse every
//! invalid field with `Error::Input` naming that field, accept and round-trip
//! valid values, and the Table-1 system is what it always was.

use crate::cli_common;
use std::process::Command;
use uavsec::Error;
use uavsec::model::units::{db_to_linear, dbm_to_watt};
use uavsec::model::{
    Budget, Schedule, SlotLink, System, SystemSpec, baseline_trajectory, minimum_duration,
};
use uavsec::scenario::Scenario;

/// The field an input error names, or a panic for anything else.
fn field_of<T: std::fmt::Debug>(r: Result<T, Error>) -> String {
    match r {
        Err(Error::Input { field, .. }) => field,
        other => panic!("expected an input error, got {other:?}"),
    }
}

/// The message of an input error.
fn message_of<T: std::fmt::Debug>(r: Result<T, Error>) -> String {
    match r {
        Err(Error::Input { message, .. }) => message,
        other => panic!("expected an input error, got {other:?}"),
    }
}

fn table1() -> System {
    Scenario::default().system().unwrap()
}

fn anera(sys: &System) -> Schedule {
    let b = sys.budget();
    Schedule::try_constant(
        &baseline_trajectory(sys),
        b.pa_bar(),
        b.pb_bar(),
        sys.alpha_bar(),
    )
    .unwrap()
}

const SCHEDULE_FIELDS: [&str; 5] = ["x", "y", "pa", "pb", "alpha"];

/// `parts` with field `k` replaced by `f` of it, through `Schedule::new`.
fn schedule_with(s: &Schedule, k: usize, f: impl FnOnce(&mut Vec<f64>)) -> Result<Schedule, Error> {
    let (x, y, pa, pb, alpha) = s.clone().into_parts();
    let mut v = [x, y, pa, pb, alpha];
    f(&mut v[k]);
    let [x, y, pa, pb, alpha] = v;
    Schedule::new(x, y, pa, pb, alpha)
}

#[test]
fn schedule_new_names_each_invalid_field_and_slot() {
    let s = anera(&table1());
    for (k, name) in SCHEDULE_FIELDS.iter().enumerate() {
        let field = format!("schedule.{name}");
        let mut bad = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        if k >= 2 {
            bad.push(-1e-3);
        }
        if k == 4 {
            bad.extend([1.0 + 1e-12, 1.5]);
        }
        for v in bad {
            let r = schedule_with(&s, k, |c| c[7] = v);
            let msg = message_of(r.clone());
            assert_eq!(field_of(r), field, "{v}");
            assert!(
                msg.contains("slot 7") && msg.contains("allowed"),
                "{field} = {v}: {msg}"
            );
        }
        // One field of another length: that field is named, whichever it is.
        assert_eq!(field_of(schedule_with(&s, k, |c| c.truncate(99))), field);
        assert_eq!(field_of(schedule_with(&s, k, |c| c.push(0.0))), field);
        let r = schedule_with(&s, k, Vec::clear);
        assert!(message_of(r.clone()).contains("all equal"));
        assert_eq!(field_of(r), field);
    }
    // No slot at all.
    let r = Schedule::new(vec![], vec![], vec![], vec![], vec![]);
    assert!(message_of(r.clone()).contains("at least 1"));
    assert_eq!(field_of(r), "schedule.x");
    // The edges of the domain are accepted.
    for (k, v) in [
        (2, 0.0),
        (3, 0.0),
        (4, 0.0),
        (4, 1.0),
        (0, -1e300),
        (2, 1e300),
    ] {
        schedule_with(&s, k, |c| c[3] = v).unwrap();
    }
}

#[test]
fn schedule_round_trips_and_checked_helpers() {
    let sys = table1();
    let s = anera(&sys);
    let (x, y, pa, pb, alpha) = s.clone().into_parts();
    assert_eq!((s.x(), s.y()), (&x[..], &y[..]));
    assert_eq!((s.pa(), s.pb(), s.alpha()), (&pa[..], &pb[..], &alpha[..]));
    assert_eq!(Schedule::new(x, y, pa, pb, alpha), Ok(s.clone()));
    // try_constant checks like new.
    let traj = baseline_trajectory(&sys);
    let bad = [
        (f64::NAN, 0.0, 0.5, "schedule.pa"),
        (1e-3, -1.0, 0.5, "schedule.pb"),
        (1e-3, 0.0, 2.0, "schedule.alpha"),
    ];
    for (pa, pb, alpha, field) in bad {
        assert_eq!(
            field_of(Schedule::try_constant(&traj, pa, pb, alpha)),
            field
        );
    }
    assert_eq!(
        field_of(Schedule::try_constant(&[], 0.0, 0.0, 0.5)),
        "schedule.x"
    );
    // with_trajectory: one finite point per slot.
    assert_eq!(s.with_trajectory(&traj), Ok(s.clone()));
    assert_eq!(field_of(s.with_trajectory(&traj[1..])), "schedule.x");
    let mut t = traj.clone();
    t[5][1] = f64::NAN;
    assert_eq!(field_of(s.with_trajectory(&t)), "schedule.y");
}

/// `spec` with one field changed by `f`, through `System::new`.
fn system_with(f: impl FnOnce(&mut SystemSpec)) -> Result<System, Error> {
    let mut spec = table1().spec();
    f(&mut spec);
    System::new(spec)
}

#[test]
fn system_new_names_each_invalid_field() {
    type Set = fn(&mut SystemSpec, f64);
    let scalars: [(&str, Set, &[f64]); 7] = [
        ("system.height", |s, v| s.height = v, &[0.0, -1.0]),
        ("system.speed", |s, v| s.speed = v, &[0.0, -4.0]),
        ("system.duration", |s, v| s.duration = v, &[0.0, -120.0]),
        ("system.gamma0", |s, v| s.gamma0 = v, &[0.0, -1.0]),
        ("system.eta", |s, v| s.eta = v, &[2.0, 1.5, 0.0]),
        ("system.p_ave", |s, v| s.p_ave = v, &[0.0, -1e-3]),
        ("system.alpha_bar", |s, v| s.alpha_bar = v, &[-0.1, 1.1]),
    ];
    for (field, set, out_of_range) in scalars {
        let nonfinite = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        for &v in nonfinite.iter().chain(out_of_range) {
            let r = system_with(|s| set(s, v));
            assert!(message_of(r.clone()).contains("allowed"), "{field} = {v}");
            assert_eq!(field_of(r), field, "{v}");
        }
    }
    type SetPoint = fn(&mut SystemSpec) -> &mut [f64; 2];
    let points: [(&str, SetPoint); 4] = [
        ("system.bob", |s| &mut s.bob),
        ("system.eve", |s| &mut s.eve),
        ("system.start", |s| &mut s.start),
        ("system.end", |s| &mut s.end),
    ];
    for (field, at) in points {
        for (i, v) in [(0, f64::NAN), (1, f64::INFINITY), (0, f64::NEG_INFINITY)] {
            assert_eq!(field_of(system_with(|s| at(s)[i] = v)), field);
        }
    }
    assert_eq!(field_of(system_with(|s| s.slots = 0)), "system.slots");
    // The end out of reach: T below T_min names the duration.
    let sys = table1();
    let t_min = minimum_duration(sys.start(), sys.end(), sys.slots(), sys.speed());
    let r = system_with(|s| s.duration = 0.5 * t_min);
    assert!(message_of(r.clone()).contains("T_min"));
    assert_eq!(field_of(r), "system.duration");
    system_with(|s| s.duration = t_min).unwrap();
    system_with(|s| s.eta = 2.0 + 1e-9).unwrap();
    system_with(|s| s.alpha_bar = 1.0).unwrap();
}

#[test]
fn budget_new_names_each_invalid_entry() {
    let ok = [0.5e-3, 4e-3, 0.5e-3, 4e-3];
    let names = ["pa_bar", "pa_hat", "pb_bar", "pb_hat"];
    for (k, name) in names.iter().enumerate() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e-3] {
            let mut b = ok;
            b[k] = v;
            let r = Budget::new(b[0], b[1], b[2], b[3]);
            assert_eq!(field_of(r), format!("system.budget.{name}"), "{v}");
        }
    }
    // A peak below its average names the peak.
    assert_eq!(
        field_of(Budget::new(1e-3, 0.5e-3, 0.0, 0.0)),
        "system.budget.pa_hat"
    );
    assert_eq!(
        field_of(Budget::new(0.0, 0.0, 1e-3, 0.5e-3)),
        "system.budget.pb_hat"
    );
    // Zero budgets (TDPC's Bob) and peak = average are in the domain.
    let b = Budget::new(1e-3, 1e-3, 0.0, 0.0).unwrap();
    assert_eq!(
        [b.pa_bar(), b.pa_hat(), b.pb_bar(), b.pb_hat()],
        [1e-3, 1e-3, 0.0, 0.0]
    );
}

#[test]
fn system_round_trips_through_its_spec() {
    let sys = table1();
    assert_eq!(System::new(sys.spec()), Ok(sys.clone()));
    let mut s = sys.spec();
    s.eta = 3.5;
    let e = System::new(s).unwrap();
    assert_eq!(e.eta(), 3.5);
    assert_eq!(System::new(e.spec()), Ok(e.clone()));
    assert_ne!(e, sys);
}

#[test]
fn table1_system_is_unchanged() {
    // The numbers `Scenario::system` computed before `System::new` existed.
    let p_ave = dbm_to_watt(0.0);
    let peak = 4.0 * p_ave;
    let want = SystemSpec {
        height: 100.0,
        bob: [0.0, 0.0],
        eve: [100.0, 0.0],
        start: [50.0, 200.0],
        end: [50.0, -200.0],
        speed: 4.0,
        duration: 120.0,
        slots: 100,
        gamma0: db_to_linear(80.0),
        eta: 3.0,
        p_ave,
        budget: Budget::new(0.5 * p_ave, peak, (1.0 - 0.5) * p_ave, peak).unwrap(),
        alpha_bar: 0.5,
    };
    let sys = table1();
    assert_eq!(sys.spec(), want);
    assert_eq!(
        (sys.height(), sys.bob(), sys.eve(), sys.start(), sys.end()),
        (
            100.0,
            [0.0, 0.0],
            [100.0, 0.0],
            [50.0, 200.0],
            [50.0, -200.0]
        )
    );
    assert_eq!(
        (sys.speed(), sys.duration(), sys.slots()),
        (4.0, 120.0, 100)
    );
    assert_eq!(
        (sys.gamma0(), sys.eta(), sys.p_ave()),
        (want.gamma0, 3.0, want.p_ave)
    );
    assert!((sys.gamma0() / 1e8 - 1.0).abs() < 1e-15 && (sys.p_ave() / 1e-3 - 1.0).abs() < 1e-15);
    let (b, w) = (sys.budget(), want.budget);
    assert_eq!(
        [
            b.pa_bar(),
            b.pa_hat(),
            b.pb_bar(),
            b.pb_hat(),
            sys.alpha_bar()
        ],
        [w.pa_bar(), w.pa_hat(), w.pb_bar(), w.pb_hat(), 0.5]
    );
}

#[test]
fn slot_link_new_names_each_invalid_field() {
    let ok = [1e-3, 2e-3, 0.6, 5e3, 1e3];
    let names = ["pa", "pb", "alpha", "h_ab", "h_ae"];
    let link = |v: [f64; 5]| SlotLink::new(v[0], v[1], v[2], v[3], v[4]);
    for (k, name) in names.iter().enumerate() {
        let mut bad = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e-9];
        if k == 2 {
            bad.push(1.0 + 1e-9);
        }
        for v in bad {
            let mut f = ok;
            f[k] = v;
            assert_eq!(field_of(link(f)), format!("link.{name}"), "{v}");
        }
    }
    let l = link(ok).unwrap();
    assert_eq!([l.pa(), l.pb(), l.alpha(), l.h_ab(), l.h_ae()], ok);
    link([0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    link([0.0, 0.0, 1.0, 0.0, 0.0]).unwrap();
    // The in-crate constructor's links round-trip through the checked one.
    let sys = table1();
    let s = anera(&sys);
    for n in [0, 50, 99] {
        let a = s.link(&sys, n);
        assert_eq!(
            SlotLink::new(a.pa(), a.pb(), a.alpha(), a.h_ab(), a.h_ae()),
            Ok(a)
        );
    }
}

#[test]
fn schedule_file_with_an_invalid_value_is_bad_input_naming_the_field() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("neg.h5");
    let sys = table1();
    let (x, y, mut pa, pb, alpha) = anera(&sys).into_parts();
    pa[7] = -1.0;
    {
        let f = hdf5::File::create(&path).unwrap();
        let g = f
            .create_group("schemes")
            .unwrap()
            .create_group("ANERA")
            .unwrap();
        for (name, v) in SCHEDULE_FIELDS.iter().zip([&x, &y, &pa, &pb, &alpha]) {
            g.new_dataset_builder()
                .with_data(&v[..])
                .create(*name)
                .unwrap();
        }
    }
    let out = Command::new(env!("CARGO_BIN_EXE_uavsec"))
        .args(["simulate", "--schedule", path.to_str().unwrap()])
        .args(["--scheme", "ANERA", "--trials", "150"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(out.stdout.is_empty());
    for needle in [
        "--schedule",
        "/schemes/ANERA",
        "schedule.pa",
        "slot 7",
        ">= 0",
    ] {
        assert!(err.contains(needle), "stderr lacks {needle:?}: {err}");
    }
    assert!(!err.contains("internal error"), "{err}");
}

#[test]
fn bcd_settings_are_checked_when_made() {
    use uavsec::scenario::SolverSettings;
    use uavsec::solver::BcdSettings;
    let d = BcdSettings::default();
    let s = SolverSettings::default();
    assert_eq!(BcdSettings::try_from(&s).unwrap(), d);
    assert_eq!(
        (
            d.epsilon(),
            d.max_iterations() as u64,
            d.inner_passes() as u64
        ),
        (s.epsilon, s.max_iterations, s.inner_passes)
    );
    assert_eq!(BcdSettings::new(1e-6, 50, 1).unwrap().inner_passes(), 1);
    for (eps, it, inner, field) in [
        (f64::NAN, 100, 20, "solver.epsilon"),
        (0.0, 100, 20, "solver.epsilon"),
        (1.0, 100, 20, "solver.epsilon"),
        (-1e-4, 100, 20, "solver.epsilon"),
        (1e-4, 0, 20, "solver.max_iterations"),
        (1e-4, 10_001, 20, "solver.max_iterations"),
        (1e-4, 100, 0, "solver.inner_passes"),
        (1e-4, 100, 1001, "solver.inner_passes"),
    ] {
        assert_eq!(
            field_of(BcdSettings::new(eps, it, inner)),
            field,
            "{eps} {it} {inner}"
        );
    }
    assert_eq!(field_of(d.with_inner_passes(0)), "solver.inner_passes");
}
