//! `validate --code nr-ldpc`: the coded chain's independent check beside the
//! closed-form verdict (docs/coded-sim.md section 7), its settings checked
//! before any work.

use super::args::ValidateArgs;
use super::simulate_coded::coded_targets;
use crate::error::Result;
use crate::model::fbl::FblTargets;
use crate::scenario::Scenario;
use crate::sim::coded::CodedConfig;
use crate::sim::{EveMode, SimConfig};
use crate::study::Design;
use crate::study::coded_check::{CodedCheck, coded_check};
use std::fmt::Write;

/// The coded settings of a validate run (None without a code); a code without
/// a blocklength, or K beyond one code block, is an input error naming the field.
pub(super) fn coded_settings(
    a: &ValidateArgs,
    sc: &Scenario,
) -> Result<Option<(CodedConfig, FblTargets)>> {
    if !sc.coding.enabled() {
        return Ok(None);
    }
    let code_field = if a.scenario.fixed.code.is_some() {
        "--code (coding.code)"
    } else {
        "coding.code"
    };
    let c = sc.coding.config()?;
    let n_flag = a.scenario.fixed.blocklength.is_some();
    let t = coded_targets(sc, code_field, n_flag, c.qm)?;
    Ok(Some((c, t)))
}

/// The coded check of every design against both Eves.
pub(super) fn run_coded_check(
    sc: &Scenario,
    sys: &crate::model::System,
    cfg: &SimConfig,
    designs: &[Design],
    (c, t): &(CodedConfig, FblTargets),
) -> Result<CodedCheck> {
    let cfg = SimConfig {
        eve: EveMode::Both,
        ..cfg.clone()
    };
    coded_check(sys, designs, &cfg, c, t, sc.geometry.eve_uncertainty_m)
}

/// The coded check's lines of the text report.
pub(super) fn coded_text(o: &mut String, c: &CodedCheck) {
    writeln!(
        o,
        "coded chain (5G NR LDPC): hard decisions before decoding against their exact distribution given each block, {} tests (scheme, slot, receiver; Bob only with perfect cancellation), {} packets; Bernstein bound per test, reject below alpha / K = {:.2e}; P(a correct chain fails) <= {:e}; worst |z| = {:.2}: {}",
        c.tests,
        c.packets,
        c.threshold,
        c.alpha,
        c.max_abs_z,
        if c.pass { "PASS" } else { "FAIL" }
    )
    .ok();
    for x in c.rejected.iter().take(10) {
        writeln!(
            o,
            "         {} slot {} {}: {} errors in {} bits, expected {:.1} (z = {:.2}, bound {:.2e})",
            x.scheme, x.slot, x.receiver, x.errors, x.bits, x.expected_errors, x.z, x.p_bound
        )
        .ok();
    }
}
