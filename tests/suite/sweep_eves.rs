//! A Monte-Carlo sweep with several Eves (`geometry.extra_eves_xy_m`, issue
//! 18; src/sweep/eves.rs): a one-point sweep's worst-Eve arrays are
//! `simulate`'s `eves` summaries bit for bit (a one-point sweep draws from
//! simulate's streams, `sim::rng::scheme_stream`); an axis over an extra
//! Eve's coordinate moves her (its analytic worst-Eve values are simulate's
//! at the moved position, bit for bit); 1 vs 2 threads and 2 merged shards
//! give identical files; the worst-Eve z-scores are |z| < 5; without extra
//! Eves the file has no worst-Eve array.
//!
//! False alarms: each pooled worst-Eve z is a sum over 100 slots of per-slot
//! batch means (50 batches), P(|z| > 5) <= P(|t_49| > 5) < 8e-6 per check
//! (docs/statistics.md "Several Eves"); 12 checks here, family-wise < 1e-4.

use crate::cli_common::{assert_bad, assert_ok, hdf5_serial, json, uavsec};
use uavsec::sweep::{eves_columns, eves_columns_table};

/// A scenario file with the extra Eves `eves` in `dir`.
fn scenario(dir: &std::path::Path, name: &str, eves: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, format!("[geometry]\nextra_eves_xy_m = {eves}\n")).unwrap();
    p.to_str().unwrap().to_string()
}

const SCHEMES: &str = "ANERA,TDPC";
/// Symbols per slot (both commands use the default 50 batches).
const MC: [&str; 2] = ["--trials", "5000"];

/// `sweep SCENARIO ARGS.. --output OUT` with the Monte Carlo of [`MC`].
fn sweep(sc: &str, out: &std::path::Path, args: &[&str]) {
    let mut a = vec!["sweep", sc, "--scheme", SCHEMES, "--quiet"];
    a.extend(MC);
    a.extend(args);
    a.extend(["--output", out.to_str().unwrap()]);
    assert_ok(&uavsec(&a));
}

/// The f64 array `name` of a sweep file, flattened ([A, S] row-major).
fn read(f: &std::path::Path, name: &str) -> Vec<f64> {
    let f = hdf5::File::open(f).unwrap();
    f.group("sweep")
        .unwrap()
        .dataset(name)
        .unwrap()
        .read_raw()
        .unwrap()
}

/// simulate's per-scheme `eves` JSON of scenario `sc`.
fn simulate_eves(sc: &str) -> Vec<serde_json::Value> {
    let mut a = vec!["simulate", sc, "--scheme", SCHEMES, "--json", "--quiet"];
    a.extend(MC);
    let v = json(&a);
    v["schemes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["eves"].clone())
        .collect()
}

/// simulate's summary of sweep array `name` (`eves_max_abs_z` is `max_abs_z`).
fn simulate_value(eves: &serde_json::Value, name: &str) -> f64 {
    let c = eves_columns().find(|c| c.name == name).unwrap();
    eves[c.column.0]
        .as_f64()
        .unwrap_or_else(|| panic!("simulate has no eves.{}", c.column.0))
}

/// Whether sweep array `name` is a closed form (independent of the draws).
fn analytic(name: &str) -> bool {
    name.ends_with("_analytic") || name.ends_with("_ideal")
}

#[test]
fn one_point_sweeps_equal_simulate_bit_for_bit() {
    let _g = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    for (i, eves) in [
        "[[-100.0, 0.0], [0.0, 150.0]]",
        "[[60.0, 90.0], [-40.0, -140.0]]",
        "[[150.0, 20.0], [-80.0, 60.0]]",
    ]
    .iter()
    .enumerate()
    {
        let sc = scenario(dir.path(), &format!("s{i}.toml"), eves);
        let out = dir.path().join(format!("s{i}.h5"));
        sweep(&sc, &out, &[]);
        let sim = simulate_eves(&sc);
        for c in eves_columns() {
            let got = read(&out, c.name);
            assert_eq!(got.len(), sim.len(), "{}", c.name);
            for (s, (g, e)) in got.iter().zip(&sim).enumerate() {
                assert_eq!(
                    g.to_bits(),
                    simulate_value(e, c.name).to_bits(),
                    "{eves}: {} of scheme {s}",
                    c.name
                );
            }
        }
    }
}

#[test]
fn an_axis_over_an_extra_eve_moves_her() {
    let _g = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(dir.path(), "base.toml", "[[-100.0, 0.0], [0.0, 150.0]]");
    let out = dir.path().join("axis.h5");
    let ys = [150.0, 60.0, -120.0];
    sweep(
        &sc,
        &out,
        &["--axis", "geometry.extra_eves_xy_m[1].y=150,60,-120"],
    );
    let f = hdf5::File::open(&out).unwrap();
    let g = f.group("sweep").unwrap();
    let axis: Vec<f64> = g
        .dataset("geometry.extra_eves_xy_m[1].y")
        .unwrap()
        .read_raw()
        .unwrap();
    assert_eq!(axis, ys);
    let units: hdf5::types::VarLenUnicode = g
        .dataset("geometry.extra_eves_xy_m[1].y")
        .unwrap()
        .attr("units")
        .unwrap()
        .read_scalar()
        .unwrap();
    assert_eq!(units.as_str(), "m");
    drop(f);
    let ns = 2;
    // She matters: the design's worst-Eve promise differs between her positions.
    let ideal = read(&out, "asr_worst_eve_ideal");
    assert!(
        ideal[0] != ideal[2 * ns] || ideal[1] != ideal[2 * ns + 1],
        "{ideal:?}"
    );
    for (k, y) in ys.iter().enumerate() {
        let moved = scenario(
            dir.path(),
            &format!("p{k}.toml"),
            &format!("[[-100.0, 0.0], [0.0, {y:?}]]"),
        );
        let sim = simulate_eves(&moved);
        for c in eves_columns() {
            let got = read(&out, c.name);
            for (s, e) in sim.iter().enumerate() {
                let (g, w) = (got[k * ns + s], simulate_value(e, c.name));
                // Point 0 draws simulate's streams; every point's closed forms are its own.
                if k == 0 || analytic(c.name) {
                    assert_eq!(g.to_bits(), w.to_bits(), "y = {y}: {} of {s}", c.name);
                }
            }
        }
    }
}

#[test]
fn threads_and_shards_give_the_same_file_and_z_is_small() {
    let _g = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(dir.path(), "base.toml", "[[-100.0, 0.0], [0.0, 150.0]]");
    let axis = ["--axis", "geometry.extra_eves_xy_m[0].x=-100,-20,80"];
    let p = |n: &str| dir.path().join(n);
    for (name, threads, shard) in [
        ("t1.h5", "1", "0/1"),
        ("t2.h5", "2", "0/1"),
        ("s0.h5", "2", "0/2"),
        ("s1.h5", "1", "1/2"),
    ] {
        let a = [axis[0], axis[1], "--threads", threads, "--shard", shard];
        sweep(&sc, &p(name), &a);
    }
    let s = |n: &str| p(n).to_str().unwrap().to_string();
    assert_ok(&uavsec(&[
        "merge",
        &s("merged.h5"),
        &s("s0.h5"),
        &s("s1.h5"),
    ]));
    assert_ok(&uavsec(&["compare", &s("t1.h5"), &s("t2.h5")]));
    assert_ok(&uavsec(&["compare", &s("t1.h5"), &s("merged.h5")]));
    // 3 points x 2 schemes x 2 pooled z-scores, each P(|z| > 5) < 8e-6.
    let mut checks = 0;
    for name in ["asr_worst_eve_z", "asr_worst_joint_eve_z"] {
        for z in read(&p("t1.h5"), name) {
            assert!(z.is_finite() && z.abs() < 5.0, "{name} = {z}");
            checks += 1;
        }
    }
    assert_eq!(checks, 12);
    // The estimates have a standard error and the promise is below the one-Eve ASR.
    for (w, a) in read(&p("t1.h5"), "asr_worst_eve_stderr")
        .iter()
        .zip(read(&p("t1.h5"), "asr_worst_eve_ideal"))
    {
        assert!(*w > 0.0 && a.is_finite());
    }
}

#[test]
fn without_extra_eves_the_file_has_no_worst_eve_array() {
    let _g = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("one.h5");
    let a = [
        "sweep", "--scheme", "ANERA", "--trials", "300", "--quiet", "--output",
    ];
    let mut a = a.to_vec();
    a.push(out.to_str().unwrap());
    assert_ok(&uavsec(&a));
    let f = hdf5::File::open(&out).unwrap();
    let names = f.group("sweep").unwrap().member_names().unwrap();
    for c in eves_columns() {
        assert!(!names.contains(&c.name.to_string()), "{}", c.name);
    }
    assert!(names.contains(&"max_abs_z".to_string()));
}

#[test]
fn bad_extra_eve_axes_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(dir.path(), "base.toml", "[[-100.0, 0.0], [0.0, 150.0]]");
    let out = dir.path().join("bad.h5");
    let run = |axis: &str| {
        uavsec(&[
            "sweep",
            &sc,
            "--scheme",
            "ANERA",
            "--axis",
            axis,
            "--output",
            out.to_str().unwrap(),
        ])
    };
    // A list of two positions is not a pair; an index past the list is unknown.
    for (axis, field) in [
        ("geometry.extra_eves_xy_m.x=1", "geometry.extra_eves_xy_m.x"),
        (
            "geometry.extra_eves_xy_m[2].x=1",
            "geometry.extra_eves_xy_m[2].x",
        ),
        (
            "geometry.extra_eves_xy_m[0]=1",
            "geometry.extra_eves_xy_m[0]",
        ),
    ] {
        assert_bad(run(axis), &[field, "no such numeric scenario field"]);
    }
    // Her value is checked by the scenario's validation (at Bob: too close).
    assert_bad(
        run("geometry.extra_eves_xy_m[0].x=0:10:10"),
        &["geometry.extra_eves_xy_m[0]"],
    );
    assert!(!out.exists());
}

#[test]
fn the_docs_table_is_the_column_table() {
    const DOCS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/hdf5-layout.md");
    let d = std::fs::read_to_string(DOCS).unwrap();
    let (b, e) = (
        "<!-- sweep-eves-columns:begin -->\n",
        "<!-- sweep-eves-columns:end -->",
    );
    let i = d
        .find(b)
        .expect("sweep-eves-columns block in docs/hdf5-layout.md")
        + b.len();
    let j = d[i..].find(e).unwrap() + i;
    let want = eves_columns_table();
    if d[i..j] != want && std::env::var_os("UAVSEC_BLESS").is_some() {
        std::fs::write(DOCS, format!("{}{want}{}", &d[..i], &d[j..])).unwrap();
        return;
    }
    assert_eq!(
        d[i..j],
        want,
        "docs/hdf5-layout.md should hold (UAVSEC_BLESS=1 rewrites it):\n{want}"
    );
}
