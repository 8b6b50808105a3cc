//! What a BCD run maximises (docs/fjtdora.md, "Objective"): the ASR
//! (problem (P)) or, for FJTDORA, the design-world average secrecy throughput
//! of short packets, `model::fbl::design_ast` at the schedule's closed-form
//! SINRs against the run's Eve model.

use super::schemes::{Goal, Scheme};
use crate::model::eve::{EveModel, Nominal};
use crate::model::fbl::{FblTargets, design_ast, fbl_rates};
use crate::model::{Schedule, System};

/// The objective of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Objective {
    /// The ASR against the run's Eve model.
    Asr,
    /// The design-world AST for these targets against the run's Eve model.
    Ast(FblTargets),
}

impl Objective {
    /// The objective of `scheme` with the targets `fbl`; `None` when the
    /// scheme needs targets and there are none.
    pub(crate) fn of(scheme: Scheme, fbl: Option<FblTargets>) -> Option<Objective> {
        match scheme.goal() {
            Goal::Asr => Some(Objective::Asr),
            Goal::DesignAst => fbl.map(Objective::Ast),
        }
    }

    /// The objective's value at `s` (bit/s/Hz).
    pub(crate) fn value(&self, eve: &dyn EveModel, s: &Schedule, sys: &System) -> f64 {
        match self {
            Objective::Asr => eve.asr(s, sys),
            Objective::Ast(t) => design_ast(&schedule_sinrs(eve, s, sys), t),
        }
    }
}

/// The closed-form SINRs (gamma_B, gamma_E) of every slot of `s` against `eve`
/// (paper eqs. (9), (10)).
pub(crate) fn schedule_sinrs(eve: &dyn EveModel, s: &Schedule, sys: &System) -> Vec<(f64, f64)> {
    (0..s.len())
        .map(|n| {
            let l = eve.slot_link(s, sys, n);
            (l.sinr_bob(), l.sinr_eve())
        })
        .collect()
}

/// The design-world AST of `s` (the paper's Eve, LoS; docs/fbl.md (F7)) on
/// the scheme's system `sys`.
pub fn schedule_design_ast(sys: &System, s: &Schedule, t: &FblTargets) -> f64 {
    schedule_design_ast_against(&Nominal, sys, s, t)
}

/// [`schedule_design_ast`] against the Eve model `eve`.
pub(crate) fn schedule_design_ast_against(
    eve: &dyn EveModel,
    sys: &System,
    s: &Schedule,
    t: &FblTargets,
) -> f64 {
    design_ast(&schedule_sinrs(eve, s, sys), t)
}

/// Slots of `s` that send no secret packet in the design world (R_s <= 0,
/// docs/fbl.md (F3)), the paper's Eve, on the scheme's system `sys`.
pub fn silent_slots(sys: &System, s: &Schedule, t: &FblTargets) -> usize {
    silent_slots_against(&Nominal, sys, s, t)
}

/// [`silent_slots`] against the Eve model `eve`.
pub(crate) fn silent_slots_against(
    eve: &dyn EveModel,
    sys: &System,
    s: &Schedule,
    t: &FblTargets,
) -> usize {
    schedule_sinrs(eve, s, sys)
        .iter()
        .filter(|&&(gb, ge)| !fbl_rates(gb, ge, t).sends())
        .count()
}
