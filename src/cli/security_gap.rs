//! `uavsec security-gap`: BLER and secret-bit BER of one packet code against
//! SINR on a constant-SINR AWGN test channel, the reliability and security
//! thresholds, the gap, and where JTDORA's designed slots sit
//! (docs/security-gap.md).

use super::args::SecurityGapArgs;
use super::{emit, print_json};
use crate::error::{Error, Result};
use crate::io::Provenance;
use crate::io::hdf5_file::check_output_path;
use crate::io::security_gap_file::{gap_output_is_hdf5, write_gap_output};
use crate::scenario::coding::{MAX_ITERATIONS, MAX_PACKETS};
use crate::sim::coded::code::PacketCode;
use crate::solver::Scheme;
use crate::study::security_gap::{GapCode, GapSettings, check_grid, mcs_row};
use crate::study::security_gap_design::{GapReport, designed_slots, security_gap, typical_code};
use crate::study::solve_designs;
use serde_json::json;
use std::fmt::Write;

/// `START:STOP:STEP` (STOP included within half a step) or `v1,v2,...`.
pub(super) fn parse_grid(text: &str, field: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| {
        Error::input(
            field,
            format!("{text:?}: {why}; allowed: START:STOP:STEP or a comma list of dB values"),
        )
    };
    let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad("not a number"));
    let parts: Vec<&str> = text.split(':').collect();
    let g = match parts.as_slice() {
        [one] => one.split(',').map(num).collect::<Result<Vec<f64>>>()?,
        [a, b, c] => {
            let (a, b, c) = (num(a)?, num(b)?, num(c)?);
            if !(c.is_finite() && c > 0.0 && a.is_finite() && b.is_finite() && b >= a) {
                return Err(bad("needs STEP > 0 and STOP >= START"));
            }
            let n = ((b - a) / c + 0.5).floor();
            if n >= crate::study::security_gap::MAX_GRID_POINTS as f64 {
                return Err(bad("too many points"));
            }
            (0..=n as usize).map(|i| a + i as f64 * c).collect()
        }
        _ => return Err(bad("not a grid")),
    };
    check_grid(&g, field)?;
    Ok(g)
}

fn in_range(v: i64, lo: i64, hi: i64, field: &str) -> Result<u64> {
    if (lo..=hi).contains(&v) {
        Ok(v as u64)
    } else {
        Err(Error::input(
            field,
            format!("{v} is out of range; allowed: {lo}..={hi}"),
        ))
    }
}

/// Run `security-gap`: every input checked before the solve and the packets.
pub(super) fn run(a: &SecurityGapArgs) -> Result<i32> {
    let sc = a.scenario.scenario()?;
    let grid = parse_grid(&a.sinr_db, "--sinr-db")?;
    let c = &sc.coding;
    let max_packets = in_range(
        a.max_packets.unwrap_or(c.max_packets as i64),
        1,
        MAX_PACKETS as i64,
        "--max-packets (coding.max_packets)",
    )?;
    let max_block_errors = in_range(
        a.max_block_errors.unwrap_or(c.max_block_errors as i64),
        1,
        MAX_PACKETS as i64,
        "--max-block-errors (coding.max_block_errors)",
    )?;
    let max_iterations = in_range(
        a.max_iterations.unwrap_or(c.max_iterations as i64),
        1,
        MAX_ITERATIONS as i64,
        "--coding-max-iterations (coding.max_iterations)",
    )? as u32;
    if !(a.delta_s > 0.0 && a.delta_s < 0.5) {
        return Err(Error::input(
            "--delta-s",
            format!("{} is out of range; allowed: (0, 0.5)", a.delta_s),
        ));
    }
    let Some(t) = sc.fbl.targets() else {
        return Err(Error::input(
            "--blocklength (fbl.blocklength)",
            "the code's packets need a blocklength; allowed: give --blocklength N",
        ));
    };
    let n = t.blocklength as u64;
    if a.mcs.is_some() == a.from_slot {
        return Err(Error::input(
            "--mcs, --from-slot",
            "give exactly one: --mcs I (a table row) or --from-slot (JTDORA's typical slot)",
        ));
    }
    if a.from_slot && a.random_bits.is_some() {
        return Err(Error::input(
            "--random-bits, --from-slot",
            "--random-bits is for --mcs only (--from-slot takes the slot's coset bits)",
        ));
    }
    if let Some(p) = &a.output {
        gap_output_is_hdf5(p)?;
        check_output_path(p, a.force)?;
    }
    let fixed = match a.mcs {
        Some(i) => {
            let m = mcs_row(i, "--mcs")?;
            let r = in_range(a.random_bits.unwrap_or(0), 0, i64::MAX, "--random-bits")?;
            let c = GapCode::of_mcs(&m, n, r, "--random-bits")?;
            check_code(&c)?;
            Some(c)
        }
        None => None,
    };
    let sys = sc.system()?;
    let design = solve_designs(&sc, &[Scheme::Jtdora])?
        .into_iter()
        .next()
        .ok_or_else(|| Error::internal("no JTDORA design"))?;
    let slots = designed_slots(&sys, &design, &t, sc.geometry.eve_uncertainty_m, None);
    let (typical, code) = match fixed {
        Some(c) => (None, c),
        None => {
            let (k, c) = typical_code(&slots, "--from-slot")?;
            check_code(&c)?;
            (Some(k), c)
        }
    };
    let settings = GapSettings {
        code,
        sinr_db: grid,
        max_packets,
        max_block_errors,
        max_iterations,
        seed: sc.simulation.seed,
        epsilon: t.epsilon,
        delta_s: a.delta_s,
    };
    let (ds, codes): (Vec<_>, Vec<_>) = slots.into_iter().unzip();
    let start = std::time::Instant::now();
    let rep = security_gap(&settings, typical, ds, &codes)?;
    let seconds = start.elapsed().as_secs_f64();
    let prov = Provenance::now(&sc, 0, rayon::current_num_threads());
    let mut j = json!(rep);
    j["interval"] = json!("bler: Wilson 95 % over packets; ber: normal 95 % over packets");
    j["channel"] = json!("constant-SINR AWGN, r = s + w, w ~ CN(0, 1/SINR)");
    j["seconds"] = json!(seconds);
    j["provenance"] = json!({
        "version": prov.version, "git_commit": prov.git_commit,
        "command_line": prov.command_line, "seed": prov.seed, "created_utc": prov.created_utc,
    });
    crate::io::finite::ensure_finite_value("security-gap report", &j)?;
    if a.json {
        print_json(&j)?;
    } else {
        emit(&table(&rep, seconds))?;
    }
    if let Some(p) = &a.output {
        write_gap_output(p, a.force, &rep, &j)?;
    }
    Ok(0)
}

/// The code's K and E within the standard's range (before any packet).
fn check_code(c: &GapCode) -> Result<()> {
    PacketCode::new(
        c.info_bits as usize,
        c.coded_bits as usize,
        &format!("--blocklength (fbl.blocklength), MCS {}", c.mcs_index),
    )
    .map(|_| ())
}

fn opt(x: Option<f64>) -> String {
    x.map_or("- (not bracketed by the grid)".into(), |v| {
        format!("{v:.2} dB")
    })
}

fn table(r: &GapReport, seconds: f64) -> String {
    let s = &r.settings;
    let c = &s.code;
    let mut o = String::new();
    let from = r.typical_slot.map_or("--mcs".to_string(), |k| {
        format!("JTDORA's typical slot {k}")
    });
    writeln!(o, "security gap: 5G NR LDPC, MCS {} (Q_m {}, R x 1024 = {}), n = {}, K = {}, coset bits {}, secret bits {} ({from}); constant-SINR AWGN; eps = {}, BER >= 0.5 - {} ", c.mcs_index, c.qm, c.code_rate_x1024, c.blocklength, c.info_bits, c.random_bits, c.secret_bits, s.epsilon, s.delta_s).ok();
    writeln!(
        o,
        "{:>8} {:>8} {:>7} {:>10} {:>22} {:>10} {:>22}",
        "SINR dB", "packets", "stop", "BLER", "[95% Wilson]", "BER sec", "[95% normal]"
    )
    .ok();
    for p in &r.points {
        writeln!(
            o,
            "{:>8.2} {:>8} {:>7} {:>10.3e} [{:.2e}, {:.2e}] {:>10.4} [{:.4}, {:.4}]",
            p.sinr_db,
            p.packets,
            p.stop,
            p.bler,
            p.bler_ci95[0],
            p.bler_ci95[1],
            p.ber,
            p.ber_ci95[0],
            p.ber_ci95[1]
        )
        .ok();
    }
    writeln!(
        o,
        "reliability threshold (BLER <= eps): {}",
        opt(r.reliability_threshold_db)
    )
    .ok();
    writeln!(
        o,
        "security threshold (BER >= 0.5 - delta_s): {}",
        opt(r.security_threshold_db)
    )
    .ok();
    writeln!(o, "security gap: {}", opt(r.security_gap_db)).ok();
    let same: Vec<String> = r
        .designed_slots
        .iter()
        .filter(|d| d.same_code)
        .map(|d| {
            format!(
                "{} ({:.1} / {:.1} dB)",
                d.slot, d.sinr_bob_db, d.sinr_eve_db
            )
        })
        .collect();
    writeln!(
        o,
        "designed slots with this code, Bob / Eve SINR: {}",
        same.join(", ")
    )
    .ok();
    writeln!(o, "{seconds:.1} s").ok();
    o
}
