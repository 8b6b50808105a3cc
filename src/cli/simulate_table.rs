//! The terminal report of `uavsec simulate`.

use crate::model::System;
use crate::sim::{Modulation, SimConfig, SimReport};
use crate::study::{Design, slot_averaged_ber};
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

/// The run as the terminal report: the header, one row per scheme, then the
/// sections its settings call for.
pub(super) fn report_table(
    sys: &System,
    cfg: &SimConfig,
    jobs: &[Design],
    reports: &[SimReport],
    per_slot: bool,
) -> String {
    let mut o = String::new();
    header(&mut o, sys, cfg);
    main_rows(&mut o, jobs, reports);
    if cfg.target_stderr.is_some() {
        precision_table(&mut o, jobs, reports);
    }
    if !cfg.impairments.is_ideal() {
        designed_vs_realised(&mut o, jobs, reports);
    }
    if cfg.impairments.eve_uncertainty_m > 0.0 {
        worst_case_table(&mut o, cfg.impairments.eve_uncertainty_m, jobs, reports);
    }
    if !cfg.extra_eves_xy_m.is_empty() {
        several_eves_table(&mut o, jobs, reports);
    }
    if cfg.modulation != Modulation::Gaussian {
        ber_table(&mut o, cfg.modulation, jobs, reports);
    }
    if per_slot {
        per_slot_table(&mut o, jobs, reports);
    }
    o
}

/// The settings and, when the world is impaired, what differs.
fn header(o: &mut String, sys: &System, cfg: &SimConfig) {
    writeln!(o, "uavsec link-level Monte Carlo").ok();
    let trials = match cfg.target_stderr {
        None => format!("trials = {} symbols/slot", cfg.trials),
        Some(x) => format!(
            "target stderr of D = {x:e} (<= {:e} symbols/slot)",
            cfg.max_trials
        ),
    };
    writeln!(
        o,
        "  T = {} s, N = {}, {trials}, {} batches, seed = {}, {} symbols, Eve: {}, eta = {}",
        sys.duration,
        sys.slots,
        cfg.batches,
        cfg.seed,
        cfg.modulation.cli_name(),
        cfg.eve.cli_name(),
        sys.eta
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
}

/// One row per scheme: closed forms, estimates with 95 % CIs, max |z|, speed.
fn main_rows(o: &mut String, jobs: &[Design], reports: &[SimReport]) {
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
}

/// Per scheme, the precision target's rounds: the pilot, the main sample, the
/// stderr reached (docs/statistics.md "A precision target").
fn precision_table(o: &mut String, jobs: &[Design], reports: &[SimReport]) {
    writeln!(
        o,
        "\nprecision target: a pilot round sizes a fresh main sample; the estimates above are the main sample's\n{:<8} {:>6} {:>12} {:>12} {:>12} {:>14} {:>12}  verdict",
        "scheme", "rounds", "pilot/slot", "pilot se", "main/slot", "symbols used", "se reached"
    )
    .ok();
    for (j, r) in jobs.iter().zip(reports) {
        let Some(p) = &r.precision else { continue };
        writeln!(
            o,
            "{:<8} {:>6} {:>12} {:>12.3e} {:>12} {:>14} {:>12.3e}  {}",
            j.scheme.name(),
            p.rounds,
            p.pilot_trials,
            p.pilot_stderr,
            p.main_trials,
            p.symbols,
            p.stderr,
            p.verdict()
        )
        .ok();
    }
}

/// Slot-averaged BERs and the finite-alphabet secrecy rates (QPSK, 16-QAM).
fn ber_table(o: &mut String, m: Modulation, jobs: &[Design], reports: &[SimReport]) {
    writeln!(
        o,
        "\n{} symbols: BER averaged over slots (MC / theory), and the finite-alphabet secrecy rate",
        m.cli_name()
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

/// Per scheme, each slot's closed forms against their estimates and z-scores.
fn per_slot_table(o: &mut String, jobs: &[Design], reports: &[SimReport]) {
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

/// Several Eves: the design's ASR against the worst Eve, the simulated
/// world's closed form, and the signed D of the analytically worst Eve of each
/// slot (closed form beside its unbiased estimate, +- 95 %), then each Eve's
/// mean rate (docs/statistics.md "Several Eves").
fn several_eves_table(o: &mut String, jobs: &[Design], reports: &[SimReport]) {
    writeln!(
        o,
        "\n{:<8} {:>11} {:>11} {:>11} {:>22} {:>7}   (worst Eve per slot: the largest gain h_ae,k)",
        "scheme", "ASR worst", "ASR (cf)", "D (cf)", "D (MC) +- 95%", "z"
    )
    .ok();
    for (j, rep) in jobs.iter().zip(reports) {
        let Some(e) = &rep.eves else { continue };
        let mc = match (e.asr_worst_eve_signed_empirical, e.asr_worst_eve_stderr) {
            (Some(m), Some(s)) => format!("{m:.5} +- {:.5}", 1.96 * s),
            _ => "-".into(),
        };
        writeln!(
            o,
            "{:<8} {:>11.5} {:>11.5} {:>11.5} {:>22} {:>7}",
            j.scheme.name(),
            e.asr_worst_eve_ideal,
            e.asr_worst_eve_analytic,
            e.asr_worst_eve_signed_analytic,
            mc,
            e.asr_worst_eve_z.map_or("-".into(), zfmt)
        )
        .ok();
        for (k, (p, rows)) in e.positions.iter().zip(&e.per_eve).enumerate() {
            let n = rows.len().max(1) as f64;
            let worst = e.worst.iter().filter(|w| w.eve == k).count();
            let rate_a = rows.iter().map(|r| r.rate_e_analytic).sum::<f64>() / n;
            let rate_e: Option<f64> = rows.iter().map(|r| r.rate_e_empirical).sum();
            writeln!(
                o,
                "         Eve {k} at ({}, {}) m: mean rate_E (cf) {rate_a:.5}, (MC) {}, worst in {worst} of {} slots",
                p[0],
                p[1],
                opt(rate_e.map(|s| s / n)),
                rows.len()
            )
            .ok();
        }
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
