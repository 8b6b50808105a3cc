//! Monitor columns declared once: the docs table is generated from them, and a
//! registered monitor's columns reach the JSON, the HDF5 file and the sweep
//! file without any other list naming them; the README's "Extending uavsec"
//! names files that exist.

use crate::cli_common;
use cli_common::{assert_ok, uavsec};
use std::path::Path;
use uavsec::sim::monitors::{
    Pool, REGISTRY, all_columns, monitor_columns_table, registered_columns, scheme_columns,
};

const DOCS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/hdf5-layout.md");
const BLOCK: &str = "monitor-columns";

/// (start, end) of the text between `<!-- NAME:begin -->\n` and `<!-- NAME:end -->`.
fn block_span(d: &str, name: &str) -> (usize, usize) {
    let (b, e) = (
        format!("<!-- {name}:begin -->\n"),
        format!("<!-- {name}:end -->"),
    );
    let i = d.find(&b).unwrap_or_else(|| panic!("no {b} in {DOCS}")) + b.len();
    let j = d[i..]
        .find(&e)
        .unwrap_or_else(|| panic!("no {e} in {DOCS}"))
        + i;
    (i, j)
}

#[test]
fn the_docs_table_is_generated_from_the_monitor_columns() {
    let d = std::fs::read_to_string(DOCS).unwrap();
    let (i, j) = block_span(&d, BLOCK);
    let want = monitor_columns_table();
    if d[i..j] == want {
        return;
    }
    if std::env::var_os("UAVSEC_BLESS").is_some() {
        std::fs::write(DOCS, format!("{}{want}{}", &d[..i], &d[j..])).unwrap();
        return;
    }
    panic!(
        "docs/hdf5-layout.md between <!-- {BLOCK}:begin --> and <!-- {BLOCK}:end --> must be \
         (or rerun with UAVSEC_BLESS=1 to rewrite it):\n{want}"
    );
}

#[test]
fn column_names_are_unique_and_per_scheme_z_refers_to_its_own_columns() {
    let mut names: Vec<&str> = uavsec::sim::SLOT_METRICS.iter().map(|m| m.name).collect();
    names.extend(registered_columns().map(|(_, c)| c.name));
    let n = names.len();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), n, "a monitor column repeats a name");
    for e in REGISTRY {
        let cols = e.monitor.columns();
        for c in cols {
            if let Pool::Z {
                empirical,
                analytic,
                stderr,
            } = c.scheme
            {
                for k in [empirical, analytic, stderr] {
                    assert!(
                        cols.get(k).is_some_and(|x| x.scheme != Pool::None),
                        "{}",
                        c.name
                    );
                }
            }
        }
    }
}

/// The backticked `src/...` paths of the README's "Extending uavsec" section
/// (placeholders such as `<name>.rs` skipped).
fn extending_paths() -> Vec<String> {
    let r = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let i = r
        .find("## Extending uavsec")
        .expect("README: no Extending uavsec");
    let sec = &r[i..];
    let sec = &sec[..sec[3..].find("\n## ").map_or(sec.len(), |j| j + 3)];
    sec.split('`')
        .skip(1)
        .step_by(2)
        .filter(|t| t.starts_with("src/") && !t.contains('<') && !t.contains(' '))
        .map(str::to_string)
        .collect()
}

#[test]
fn the_extending_section_names_files_that_exist() {
    let paths = extending_paths();
    assert!(paths.len() >= 8, "{paths:?}");
    for p in &paths {
        let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(p);
        assert!(
            full.exists(),
            "README Extending uavsec names {p}, which does not exist"
        );
    }
    assert!(paths.iter().any(|p| p == "src/sim/monitors/zero_rate.rs"));
}

#[test]
fn a_selected_monitor_reaches_json_hdf5_and_sweep_files() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let common = [
        "--scheme",
        "JTDORA",
        "--trials",
        "2000",
        "--nakagami-m",
        "1",
        "--monitor",
        "zero_rate_blocks",
        "--quiet",
    ];
    let run = |cmd: &str, extra: &[&str]| {
        let mut a = vec![cmd];
        a.extend(common);
        a.extend(extra);
        let out = uavsec(&a);
        assert_ok(&out);
        out
    };
    let out = run("simulate", &["--json", "--per-slot"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let scheme = &v["schemes"][0];
    let h5 = dir.path().join("sim.h5");
    run("simulate", &["--output", h5.to_str().unwrap()]);
    let sw = dir.path().join("sweep.h5");
    run("sweep", &["--output", sw.to_str().unwrap()]);
    let f = hdf5::File::open(&h5).unwrap();
    let mc = f.group("schemes/JTDORA/montecarlo").unwrap();
    let g = hdf5::File::open(&sw).unwrap().group("sweep").unwrap();
    assert_eq!(
        g.attr("layout_version")
            .unwrap()
            .read_scalar::<u64>()
            .unwrap(),
        4
    );
    let slots = scheme["per_slot"].as_array().unwrap();
    let selected = ["zero_rate_blocks".to_string()];
    for c in all_columns(&selected, &[]) {
        let per_slot: Vec<f64> = slots.iter().map(|s| s[c.name].as_f64().unwrap()).collect();
        let ds = mc.dataset(c.name).unwrap().read_raw::<f64>().unwrap();
        assert_eq!(ds, per_slot, "{}: HDF5 dataset = JSON per slot", c.name);
        if c.scheme == Pool::None {
            continue;
        }
        let x = scheme[c.name].as_f64().unwrap();
        let attr = mc.attr(c.name).unwrap().read_scalar::<f64>().unwrap();
        assert_eq!(attr.to_bits(), x.to_bits(), "{}: attribute = JSON", c.name);
        // A one-point sweep simulates with the same stream as simulate.
        let swept = g.dataset(c.name).unwrap().read_raw::<f64>().unwrap();
        assert_eq!(swept.len(), 1);
        assert_eq!(
            swept[0].to_bits(),
            x.to_bits(),
            "{}: sweep array = JSON",
            c.name
        );
    }
    assert!(scheme_columns(&selected).count() >= 4);
    let frac = scheme["zero_rate_blocks_empirical"].as_f64().unwrap();
    assert!(frac > 0.0 && frac < 1.0, "{frac}");
}
