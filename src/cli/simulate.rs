//! `uavsec simulate`: solve (or read) the schedules, run the link-level Monte
//! Carlo, print a link-level-simulator style report, optionally write HDF5.

use super::args::{EveArg, ModulationArg, SimulateArgs};
use super::montecarlo::{designs, sim_config};
use super::{emit, print_json, progress_bar};
use crate::error::Result;
use crate::io::Provenance;
use crate::io::finite::ensure_finite_value;
use crate::io::hdf5_file::{check_output_path, group, write_atomic, write_provenance};
use crate::io::montecarlo_file::{DESIGN_NOTE, write_joint_eve_curve, write_report};
use crate::io::results::{write_convergence, write_schedule};
use crate::model::System;
use crate::sim::metrics::REPORT_METRICS;
use crate::sim::{EveMode, Modulation, SimReport};
use crate::study::{Design, joint_eve_curve, simulate_designs, slot_averaged_ber};
use serde_json::json;
use std::fmt::Write;

/// A z-score for a table: fixed-point when moderate, scientific otherwise.
fn zfmt(z: f64) -> String {
    if z.abs() < 1e4 {
        format!("{z:.2}")
    } else {
        format!("{z:.1e}")
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.5}")).unwrap_or_else(|| "-".into())
}

/// Run `simulate`.
pub fn run(a: &SimulateArgs) -> Result<i32> {
    let sc = a
        .scenario
        .scenario_with_schedule(a.mc.schedule.as_deref())?;
    let sc = a.mc.impairments.apply(sc)?;
    let sys = sc.system()?;
    let mut cfg = sim_config(&sc, &a.mc)?;
    cfg.eve = match a.eve {
        EveArg::Baseline => EveMode::Baseline,
        EveArg::Joint => EveMode::Joint,
        EveArg::Both => EveMode::Both,
    };
    cfg.modulation = match a.modulation {
        ModulationArg::Gaussian => Modulation::Gaussian,
        ModulationArg::Qpsk => Modulation::Qpsk,
        ModulationArg::Qam16 => Modulation::Qam16,
    };
    if let Some(path) = &a.output.output {
        check_output_path(path, a.output.force)?;
    }
    let jobs = designs(&sc, &a.mc, &a.scheme.schemes)?;
    let total = cfg.trials * sys.slots as u64 * jobs.len() as u64;
    let bar = progress_bar(total, "symbols", a.mc.quiet || total < 20_000_000);
    let inc = |n: u64| bar.inc(n);
    let reports = simulate_designs(&sys, &jobs, &cfg, Some(&inc))?;
    bar.finish_and_clear();
    ensure_finite_value("simulate results", &reports)?;
    // Written after the results are printed: a run that loses the race for
    // --output (exit 2) has still reported them.
    let write_output = || -> Result<()> {
        let Some(path) = &a.output.output else {
            return Ok(());
        };
        let threads = reports.first().map(|r| r.threads).unwrap_or(1);
        let prov = Provenance::now(&sc, cfg.trials, threads);
        write_atomic(path, a.output.force, |f| {
            write_provenance(f, &prov, "simulate")?;
            let root = group(f, "schemes")?;
            for (job, r) in jobs.iter().zip(&reports) {
                let g = group(&root, job.scheme.name())?;
                write_schedule(&g, &sys, job.scheme, &job.schedule)?;
                if let Some(sol) = &job.solution {
                    write_convergence(&g, sol)?;
                }
                write_report(&g, r)?;
            }
            write_joint_eve_curve(f, &joint_eve_curve(&sys, &jobs, &reports))
        })
    };
    if a.mc.json {
        let schemes: Vec<_> = jobs
            .iter()
            .zip(&reports)
            .map(|(j, r)| {
                let mut v = json!({ "name": j.scheme.name() });
                for m in REPORT_METRICS {
                    // Without an uncertainty disk there is no worst case to report.
                    if m.name == "asr_worst_case" && r.asr_worst_case.is_none() {
                        continue;
                    }
                    v[m.name] = match (m.unit, (m.get)(r)) {
                        ("symbols", Some(x)) => json!(x as u64),
                        (_, x) => json!(x),
                    };
                }
                v["symbols_per_second"] = json!(r.symbols as f64 / r.seconds.max(1e-12));
                if a.per_slot {
                    v["per_slot"] = json!(r.per_slot);
                }
                v
            })
            .collect();
        print_json(&json!({
            "trials": cfg.trials,
            "seed": cfg.seed,
            "batches": cfg.batches,
            "modulation": cfg.modulation.cli_name(),
            "eve": cfg.eve.cli_name(),
            "duration_s": sys.duration,
            "slots": sys.slots,
            "impairments": cfg.impairments,
            "impairments_text": cfg.impairments.describe(),
            "design_note": DESIGN_NOTE,
            "schemes": schemes,
        }))?;
        write_output()?;
        return Ok(0);
    }
    emit(&report_table(&sys, &cfg, &jobs, &reports, a.per_slot))?;
    write_output()?;
    Ok(0)
}

fn report_table(
    sys: &System,
    cfg: &crate::sim::SimConfig,
    jobs: &[Design],
    reports: &[SimReport],
    per_slot: bool,
) -> String {
    let mut o = String::new();
    writeln!(o, "uavsec link-level Monte Carlo").ok();
    writeln!(
        o,
        "  T = {} s, N = {}, trials = {} symbols/slot, {} batches, seed = {}, {} symbols, Eve: {}, eta = {}",
        sys.duration, sys.slots, cfg.trials, cfg.batches, cfg.seed, cfg.modulation.cli_name(), cfg.eve.cli_name(), sys.eta
    )
    .ok();
    if !cfg.impairments.is_ideal() {
        writeln!(
            o,
            "  simulated world differs from the designed one: {}\n  (the solver designed on the ideal model; cf below is in the simulated world)",
            cfg.impairments.describe()
        )
        .ok();
    }
    writeln!(
        o,
        "{:<8} {:>9} {:>9} {:>22} {:>9} {:>9} {:>22} {:>8} {:>10}",
        "scheme",
        "ASR (cf)",
        "D (cf)",
        "D (MC) +- 95% CI",
        "joint ASR",
        "joint D",
        "joint D (MC) +- 95% CI",
        "max|z|",
        "symbols/s"
    )
    .ok();
    let ci = |m: Option<f64>, s: Option<f64>| match (m, s) {
        (Some(m), Some(s)) => format!("{m:.5} +- {:.5}", 1.96 * s),
        _ => "-".into(),
    };
    for (j, r) in jobs.iter().zip(reports) {
        writeln!(
            o,
            "{:<8} {:>9.5} {:>9.5} {:>22} {:>9} {:>9} {:>22} {:>8} {:>10.3e}",
            j.scheme.name(),
            r.asr_analytic,
            r.asr_signed_analytic,
            ci(r.asr_signed_empirical, r.asr_empirical_stderr),
            opt(r.asr_joint_eve_analytic),
            opt(r.asr_joint_eve_signed_analytic),
            ci(r.asr_joint_eve_signed_empirical, r.asr_joint_eve_stderr),
            zfmt(r.max_abs_z),
            r.symbols as f64 / r.seconds.max(1e-12)
        )
        .ok();
    }
    writeln!(
        o,
        "  cf = closed form; MC = Monte Carlo; ASR = mean over slots of 0.5 [log2(1+gamma_B) - log2(1+gamma_E)]^+ (closed form only:\n  \
         clipping noisy estimates at 0 biases them upward); D = the same mean without [.]^+, compared with its estimate;\n  \
         joint = against the Eve that also uses phase I (no Monte-Carlo estimate for QPSK / 16-QAM: none is unbiased there)"
    )
    .ok();
    if !cfg.impairments.is_ideal() {
        designed_vs_realised(&mut o, jobs, reports);
    }
    if cfg.impairments.eve_uncertainty_m > 0.0 {
        worst_case_table(&mut o, cfg.impairments.eve_uncertainty_m, jobs, reports);
    }
    if cfg.modulation != Modulation::Gaussian {
        writeln!(
            o,
            "\n{} symbols: BER averaged over slots (MC / theory), and the finite-alphabet secrecy rate",
            cfg.modulation.cli_name()
        )
        .ok();
        writeln!(
            o,
            "{:<8} {:>21} {:>21} {:>21} {:>10} {:>10}",
            "scheme", "BER Bob", "BER Eve", "BER joint Eve", "R_sec(MI)", "joint(MI)"
        )
        .ok();
        for (j, r) in jobs.iter().zip(reports) {
            let ber = slot_averaged_ber(r);
            let pair = |e: Option<f64>, t: Option<f64>| match (e, t) {
                (Some(e), Some(t)) => format!("{e:.3e} / {t:.3e}"),
                _ => "-".into(),
            };
            writeln!(
                o,
                "{:<8} {:>21} {:>21} {:>21} {:>10} {:>10}",
                j.scheme.name(),
                pair(ber.bob.0, ber.bob.1),
                pair(ber.eve.0, ber.eve.1),
                pair(ber.joint_eve.0, ber.joint_eve.1),
                opt(r.asr_mi),
                opt(r.asr_mi_joint)
            )
            .ok();
        }
    }
    if per_slot {
        for (j, r) in jobs.iter().zip(reports) {
            writeln!(
                o,
                "\n{}: slot  gamma_B cf / MC (z)   gamma_E cf / MC (z)   signed R cf / MC (z)",
                j.scheme.name()
            )
            .ok();
            for s in &r.per_slot {
                writeln!(
                    o,
                    "{:>4} {:>9.4} {:>9.4} ({:>5.2}) {:>9.4} {:>9} ({:>5}) {:>8.5} {:>8} ({:>5})",
                    s.slot,
                    s.gamma_b_analytic,
                    s.gamma_b_empirical,
                    s.gamma_b_z,
                    s.gamma_e_analytic,
                    opt(s.gamma_e_empirical),
                    s.gamma_e_z
                        .map(|z| format!("{z:.2}"))
                        .unwrap_or_else(|| "-".into()),
                    s.rsec_signed_analytic,
                    opt(s.rsec_signed_empirical),
                    s.rsec_z
                        .map(|z| format!("{z:.2}"))
                        .unwrap_or_else(|| "-".into()),
                )
                .ok();
            }
        }
    }
    o
}

/// Each schedule's worst-case ASR over Eve's uncertainty disk of radius `r` (m).
fn worst_case_table(o: &mut String, r: f64, jobs: &[Design], reports: &[SimReport]) {
    writeln!(
        o,
        "\n{:<8} {:>22}   (closed form over the r = {r} m disk, docs/robust-eve.md)",
        "scheme", "worst-case ASR (cf)"
    )
    .ok();
    let at_worst = reports
        .first()
        .is_some_and(|r| r.config.impairments.eve_at_worst_point);
    for (j, rep) in jobs.iter().zip(reports) {
        let mc = match (at_worst, rep.asr_signed_empirical, rep.asr_empirical_stderr) {
            (true, Some(m), Some(s)) => format!(
                "   D (cf) {:.5}, D (MC) {m:.5} +- {:.5} with Eve at each slot's worst point",
                rep.asr_signed_analytic,
                1.96 * s
            ),
            _ => String::new(),
        };
        writeln!(
            o,
            "{:<8} {:>22}{mc}",
            j.scheme.name(),
            opt(rep.asr_worst_case)
        )
        .ok();
    }
}

/// Designed ASR (the ideal model) against the realised one: its closed form, and
/// the signed D (no [.]^+) closed form beside its unbiased Monte-Carlo estimate.
fn designed_vs_realised(o: &mut String, jobs: &[Design], reports: &[SimReport]) {
    writeln!(
        o,
        "\n{:<8} {:>13} {:>14} {:>14} {:>26}",
        "scheme", "designed ASR", "realised (cf)", "realised D (cf)", "realised D (MC) +- 95% CI"
    )
    .ok();
    for (j, r) in jobs.iter().zip(reports) {
        let mc = match (r.asr_signed_empirical, r.asr_empirical_stderr) {
            (Some(m), Some(s)) => format!("{m:.5} +- {:.5}", 1.96 * s),
            _ => "-".into(),
        };
        writeln!(
            o,
            "{:<8} {:>13.5} {:>14.5} {:>15.5} {:>26}",
            j.scheme.name(),
            r.asr_ideal,
            r.asr_analytic,
            r.asr_signed_analytic,
            mc
        )
        .ok();
    }
    writeln!(
        o,
        "  designed = the paper's closed form of the schedule; realised = in the simulated world; D = without [.]^+ (the quantity with an unbiased estimate)"
    )
    .ok();
}
