//! `simulate --code nr-ldpc`: the modulation/code interplay checked before any
//! work, the coded packets of every design, their table and JSON
//! (docs/coded-sim.md).

use super::args::{ModulationArg, SimulateArgs};
use crate::error::{Error, Result};
use crate::io::hdf5_coded::{CodedOutput, write_coded};
use crate::model::fbl::FblTargets;
use crate::scenario::Scenario;
use crate::scenario::coding::coded_qm;
use crate::sim::coded::{CodedConfig, CodedReport, check_coded_blocklength};
use crate::sim::{Modulation, SimConfig};
use crate::study::Design;
use crate::study::coded::{backoff_meeting_epsilon, simulate_coded_designs};
use serde_json::json;
use std::fmt::Write;

/// The symbol-level alphabet and, with a code, the coded settings (with the
/// forced Q_m of `--modulation` or coding.modulation). Gaussian symbols with a
/// code, or 64/256-QAM without one, are input errors naming both settings.
pub(super) fn modulations(
    a: &SimulateArgs,
    sc: &Scenario,
) -> Result<(Modulation, Option<(CodedConfig, FblTargets)>)> {
    let coded = sc.coding.enabled();
    let code_field = if a.scenario.fixed.code.is_some() {
        "--code (coding.code)"
    } else {
        "coding.code"
    };
    let m = a.modulation;
    if coded && m == Some(ModulationArg::Gaussian) {
        return Err(Error::input(
            format!("--modulation, {code_field}"),
            "Gaussian symbols cannot be coded; allowed with a code: qpsk, 16qam, 64qam, 256qam (or no --modulation: the MCS table's choice)",
        ));
    }
    if !coded && matches!(m, Some(ModulationArg::Qam64 | ModulationArg::Qam256)) {
        return Err(Error::input(
            format!("--modulation, {code_field}"),
            "64qam and 256qam are for coded packets only; allowed without a code: gaussian, qpsk, 16qam",
        ));
    }
    let symbols = match m {
        Some(ModulationArg::Qpsk) => Modulation::Qpsk,
        Some(ModulationArg::Qam16) => Modulation::Qam16,
        _ => Modulation::Gaussian,
    };
    if !coded {
        return Ok((symbols, None));
    }
    let mut c = sc.coding.config()?;
    let forced = match m {
        Some(ModulationArg::Qpsk) => Some("qpsk"),
        Some(ModulationArg::Qam16) => Some("16qam"),
        Some(ModulationArg::Qam64) => Some("64qam"),
        Some(ModulationArg::Qam256) => Some("256qam"),
        _ => None,
    };
    if let Some(f) = forced {
        c.qm = coded_qm(f);
    }
    let n_flag = a.scenario.fixed.blocklength.is_some();
    let t = coded_targets(sc, code_field, n_flag, c.qm)?;
    Ok((symbols, Some((c, t))))
}

/// The finite-blocklength targets of a coded run: a code without
/// `fbl.blocklength`, or a blocklength beyond one code block at Q_m, is an
/// input error naming the field (the flag's name when `--blocklength` gave it).
pub(crate) fn coded_targets(
    sc: &Scenario,
    code_field: &str,
    blocklength_flag: bool,
    qm: Option<u8>,
) -> Result<FblTargets> {
    let Some(t) = sc.fbl.targets() else {
        return Err(Error::input(
            format!("{code_field}, fbl.blocklength"),
            "coded packets need a blocklength: give --blocklength N",
        ));
    };
    let n_field = if blocklength_flag {
        "--blocklength (fbl.blocklength)"
    } else {
        "fbl.blocklength"
    };
    check_coded_blocklength(t.blocklength as u64, qm).map_err(|e| match e {
        Error::Input { message, .. } => Error::input(n_field, message),
        e => e,
    })?;
    Ok(t)
}

/// Every design's coded report and, with `--code-backoff-search`, the
/// smallest backoff meeting eps per design.
pub(super) fn run_coded(
    sc: &Scenario,
    sys: &crate::model::System,
    cfg: &SimConfig,
    jobs: &[Design],
    coded: &CodedConfig,
    t: &FblTargets,
    search: bool,
) -> Result<CodedRun> {
    let r = sc.geometry.eve_uncertainty_m;
    let reports = simulate_coded_designs(sys, jobs, cfg, coded, t, r)?;
    let backoffs = if search {
        jobs.iter()
            .map(|d| backoff_meeting_epsilon(sys, d, cfg, coded, t, r))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .map(|o| o.map(|rep| rep.backoff_db))
            .collect()
    } else {
        Vec::new()
    };
    Ok(CodedRun {
        config: *coded,
        targets: *t,
        reports,
        backoffs,
        fbl_omitted: None,
    })
}

/// The coded part of a finished run.
pub(super) struct CodedRun {
    pub config: CodedConfig,
    pub targets: FblTargets,
    pub reports: Vec<CodedReport>,
    /// Per design the smallest backoff meeting eps (empty: not searched).
    pub backoffs: Vec<Option<f64>>,
    /// Why the short-packet predictions of the simulated world were not
    /// evaluated (a packet ending in part of a coherence block; None: they were).
    pub fbl_omitted: Option<String>,
}

fn opt(x: Option<f64>) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.3e}"))
}

/// The coded block of the `simulate` table (per scheme; per slot with --per-slot).
pub(super) fn coded_table(out: &mut String, jobs: &[Design], run: &CodedRun, per_slot: bool) {
    let c = &run.config;
    writeln!(
        out,
        "\ncoded packets: 5G NR LDPC, n = {}, backoff {} dB, stop at {} Bob block errors or {} packets per slot, {} iterations max",
        run.targets.blocklength, c.backoff_db, c.max_block_errors, c.max_packets, c.max_iterations
    )
    .ok();
    writeln!(
        out,
        "{:<8} {:>9} {:>10} {:>10} {:>10} {:>10} {:>12} {:>8}  MCS mix",
        "scheme", "ast", "ast_coded", "BLER Bob", "BER Bob", "BER Eve", "BER jointEve", "silent"
    )
    .ok();
    for (j, r) in jobs.iter().zip(&run.reports) {
        let mix: Vec<String> = r.mcs_mix.iter().map(|(i, n)| format!("{i}:{n}")).collect();
        writeln!(
            out,
            "{:<8} {:>9.5} {:>10.5} {:>10} {:>10} {:>10} {:>12} {:>8}  {}",
            j.scheme.name(),
            r.ast_fbl,
            r.ast_coded,
            opt(r.bler_bob),
            opt(r.ber_bob),
            opt(r.ber_eve),
            opt(r.ber_joint_eve),
            format!("{}/{}", r.silent_slots, r.per_slot.len()),
            mix.join(" ")
        )
        .ok();
    }
    if let Some(why) = &run.fbl_omitted {
        writeln!(
            out,
            "short-packet predictions of the simulated world omitted: a packet ends in part of a coherence block ({why}); the coded packets span it (docs/coded-sim.md section 6)"
        )
        .ok();
    }
    for (j, b) in jobs.iter().zip(&run.backoffs) {
        let v = b.map_or("none on the grid up to 30 dB".to_string(), |b| {
            format!("{b} dB")
        });
        writeln!(
            out,
            "{}: smallest backoff (0.25 dB grid) with Bob's mean BLER <= eps = {}: {v}",
            j.scheme.name(),
            run.targets.epsilon
        )
        .ok();
    }
    if !per_slot {
        return;
    }
    for (j, r) in jobs.iter().zip(&run.reports) {
        writeln!(
            out,
            "\n{} per slot: slot MCS Qm R*1024 K S packets stop BLER_Bob [95% Wilson] BER_Bob BER_Eve BER_joint",
            j.scheme.name()
        )
        .ok();
        for (k, s) in r.per_slot.iter().enumerate() {
            let ci = s
                .bler_bob_ci95
                .map_or("-".to_string(), |[lo, hi]| format!("[{lo:.2e}, {hi:.2e}]"));
            writeln!(
                out,
                "{k:>4} {:>3} {:>2} {:>6} {:>5} {:>5} {:>7} {:>7} {:>10} {ci} {} {} {}",
                s.mcs_index.map_or("-".into(), |i| i.to_string()),
                s.qm.map_or("-".into(), |q| q.to_string()),
                s.code_rate_x1024.map_or("-".into(), |r| r.to_string()),
                s.info_bits,
                s.secret_bits,
                s.packets,
                format!("{:?}", s.stop).to_lowercase(),
                opt(s.bler_bob),
                opt(s.ber_bob),
                opt(s.ber_eve),
                opt(s.ber_joint_eve),
            )
            .ok();
        }
    }
}

/// The coded part of the JSON report: settings at the top, per scheme its report.
pub(super) fn put_coded_json(out: &mut serde_json::Value, run: &CodedRun, per_slot: bool) {
    let c = &run.config;
    out["coding"] = json!({
        "code": "nr-ldpc",
        "backoff_db": c.backoff_db,
        "max_block_errors": c.max_block_errors,
        "max_packets": c.max_packets,
        "max_iterations": c.max_iterations,
        "forced_qm": c.qm,
        "interval": "wilson-95",
        "fbl_world_omitted": run.fbl_omitted,
    });
    let Some(schemes) = out["schemes"].as_array_mut() else {
        return;
    };
    for (k, (v, r)) in schemes.iter_mut().zip(&run.reports).enumerate() {
        let mut j = json!(r);
        if !per_slot {
            j["per_slot"] = json!(null);
        }
        if let Some(b) = run.backoffs.get(k) {
            j["backoff_meeting_epsilon_db"] = json!(b);
        }
        v["coded"] = j;
    }
}

/// Every design's coded group `/schemes/<NAME>/coded` (docs/hdf5-layout.md,
/// "Coded packets"), the scheme groups already written.
pub(super) fn write_coded_run(
    root: &hdf5::Group,
    run: &CodedRun,
    designs: &[Design],
    fbl: Option<&[crate::sim::fbl::FblWorld]>,
    seed: u64,
) -> Result<()> {
    for (k, (job, r)) in designs.iter().zip(&run.reports).enumerate() {
        let name = job.scheme.name();
        let g = root
            .group(name)
            .map_err(|e| Error::internal(format!("HDF5 {name}: {e}")))?;
        let o = CodedOutput {
            config: &run.config,
            targets: &run.targets,
            seed,
            stream: crate::sim::rng::scheme_stream(name),
            backoff_meeting_epsilon: run.backoffs.get(k).copied(),
            fbl: fbl.and_then(|w| w.get(k)),
        };
        write_coded(&g, r, &o)?;
    }
    Ok(())
}
