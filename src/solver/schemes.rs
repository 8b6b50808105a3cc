//! The schemes as data (docs/extending.md, "Scheme"): one [`SchemeDef`] per
//! scheme in [`REGISTRY`] (which blocks run, whose budget, the start point,
//! the Eve model), and [`Scheme`], the typed handle `--scheme` parses into.

use crate::error::{Error, Result};
use crate::model::eve::EveSpec;
use crate::model::fbl::FblTargets;
use crate::model::stable_hash::fnv1a64;
use crate::model::{Schedule, SharedEve, System, baseline_trajectory, eve_model};
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// A block of variables of the BCD (Algorithm 1, steps 3-6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Block {
    /// (P2): Alice's power, one SCA step.
    AlicePower,
    /// (P3): Bob's AN power, exact.
    BobPower,
    /// (P4): the AN split, exact.
    Alpha,
    /// (P6): the trajectory, one SCA step (conic program).
    Trajectory,
}

/// How a scheme shares the network power (C5-C8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PowerRule {
    /// The scenario's split lambda: Alice Pa_bar, Bob Pb_bar (the AN schemes).
    Split,
    /// No AN: Alice gets the whole P_ave, Bob nothing, alpha = 1 (TDPC).
    AliceOnly,
}

/// What a scheme maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// The average secrecy rate (problem (P)).
    Asr,
    /// The design-world average secrecy throughput of short packets
    /// (`model::fbl::design_ast`; docs/fjtdora.md), which needs `fbl.blocklength`.
    DesignAst,
}

/// One scheme's definition.
#[derive(Debug)]
pub struct SchemeDef {
    /// The name as in the paper (and on the command line, case-insensitive).
    pub name: &'static str,
    /// The blocks optimised, in the order of Algorithm 1.
    pub blocks: &'static [Block],
    pub power: PowerRule,
    /// The registered Eve model (`model::eve::REGISTRY`) it is designed against.
    pub eve: &'static str,
    /// Whether a run ending in the no-AN corner is restarted (`solve`).
    pub corner_escape: bool,
    /// The objective every block and the acceptance test use.
    pub goal: Goal,
}

const ALL_BLOCKS: &[Block] = &[
    Block::AlicePower,
    Block::BobPower,
    Block::Alpha,
    Block::Trajectory,
];
const NO_AN_BLOCKS: &[Block] = &[Block::AlicePower, Block::Trajectory];

/// Every scheme; the position is `Scheme`'s discriminant. All start from the
/// baseline trajectory with average powers and the fixed split.
pub(crate) const REGISTRY: [SchemeDef; 8] = [
    def("JTDORA", ALL_BLOCKS, PowerRule::Split, "nominal", true),
    def(
        "ANOPC",
        &[Block::AlicePower, Block::BobPower],
        PowerRule::Split,
        "nominal",
        false,
    ),
    def(
        "ANTD",
        &[Block::Trajectory],
        PowerRule::Split,
        "nominal",
        false,
    ),
    def("ANERA", &[], PowerRule::Split, "nominal", false),
    def("TDPC", NO_AN_BLOCKS, PowerRule::AliceOnly, "nominal", false),
    def(
        "RJTDORA",
        ALL_BLOCKS,
        PowerRule::Split,
        "worst-case-disk",
        true,
    ),
    def(
        "RTDPC",
        NO_AN_BLOCKS,
        PowerRule::AliceOnly,
        "worst-case-disk",
        false,
    ),
    SchemeDef {
        goal: Goal::DesignAst,
        ..def("FJTDORA", ALL_BLOCKS, PowerRule::Split, "nominal", false)
    },
];

const fn def(
    name: &'static str,
    blocks: &'static [Block],
    power: PowerRule,
    eve: &'static str,
    corner_escape: bool,
) -> SchemeDef {
    SchemeDef {
        name,
        blocks,
        power,
        eve,
        corner_escape,
        goal: Goal::Asr,
    }
}

/// A scheme: a typed handle on its [`REGISTRY`] entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Scheme {
    /// Joint trajectory design and optimal resource allocation: all four blocks.
    Jtdora,
    /// AN with optimised powers on the baseline trajectory, alpha = alpha_bar.
    Anopc,
    /// AN with the trajectory optimised, average powers, alpha = alpha_bar.
    Antd,
    /// AN with everything fixed: baseline, average powers, alpha_bar (JTDORA's start).
    Anera,
    /// No AN (alpha = 1, Pb = 0), Alice's budget P_ave; trajectory and Pa optimised.
    Tdpc,
    /// JTDORA's blocks against the worst-case Eve of the uncertainty disk.
    Rjtdora,
    /// TDPC's blocks against the worst-case Eve of the uncertainty disk.
    Rtdpc,
    /// JTDORA's variables and start, maximising the short-packet AST (docs/fjtdora.md).
    Fjtdora,
}

impl Scheme {
    /// The paper's schemes in the order of its figures (`--scheme all`).
    pub const ALL: [Scheme; 5] = [
        Scheme::Jtdora,
        Scheme::Anopc,
        Scheme::Antd,
        Scheme::Anera,
        Scheme::Tdpc,
    ];

    /// The robust schemes (docs/robust-eve.md).
    pub const ROBUST: [Scheme; 2] = [Scheme::Rjtdora, Scheme::Rtdpc];

    /// Every registered scheme, in registry order.
    pub const REGISTERED: [Scheme; 8] = [
        Scheme::Jtdora,
        Scheme::Anopc,
        Scheme::Antd,
        Scheme::Anera,
        Scheme::Tdpc,
        Scheme::Rjtdora,
        Scheme::Rtdpc,
        Scheme::Fjtdora,
    ];

    /// The scheme's definition.
    pub fn def(self) -> &'static SchemeDef {
        &REGISTRY[self as usize]
    }

    /// The scheme's name as in the paper.
    pub fn name(self) -> &'static str {
        self.def().name
    }

    /// Position in the registry (kept for the simulator's present keying;
    /// new code should use [`Scheme::stream_key`]).
    pub fn index(self) -> u64 {
        self as u64
    }

    /// Stable key of the scheme's random streams: FNV-1a of its name, so
    /// adding a scheme changes no other scheme's numbers.
    pub fn stream_key(self) -> u64 {
        fnv1a64(self.name())
    }

    /// What the scheme maximises.
    pub fn goal(self) -> Goal {
        self.def().goal
    }

    /// The blocks the scheme optimises, in the order of Algorithm 1.
    pub fn blocks(self) -> &'static [Block] {
        self.def().blocks
    }

    /// The Eve model the scheme is designed against, built from `spec`.
    pub fn eve_model(self, spec: &EveSpec) -> SharedEve {
        eve_model(self.def().eve, spec).expect("every registry entry names a registered Eve model")
    }

    /// Whether the scheme sends no AN (TDPC's budget: Alice P_ave, Bob 0).
    pub fn is_alice_only(self) -> bool {
        self.def().power == PowerRule::AliceOnly
    }

    /// The system as the scheme sees it: TDPC gives Alice the whole P_ave and Bob nothing.
    pub fn system(self, sys: &System) -> System {
        let mut s = sys.clone();
        if self.is_alice_only() {
            s.budget.pa_bar = sys.p_ave;
            s.budget.pb_bar = 0.0;
            s.budget.pb_hat = 0.0;
        }
        s
    }

    /// A warning when the budget makes the scheme degenerate but still solvable:
    /// an AN scheme whose Bob has no AN power (power.lambda = 1).
    pub fn budget_note(self, sys: &System) -> Option<String> {
        let b = self.system(sys).budget;
        (!self.is_alice_only() && b.pb_bar <= 0.0 && b.pa_bar > 0.0).then(|| {
            format!(
                "{self}: Bob's average AN power is 0 (power.lambda = 1), so {self} runs without AN"
            )
        })
    }

    /// The starting schedule: the baseline trajectory, average powers and the
    /// fixed split (alpha_bar, or 1 without AN).
    pub fn initial_schedule(self, sys: &System) -> Schedule {
        let s = self.system(sys);
        let alpha = if self.is_alice_only() {
            1.0
        } else {
            sys.alpha_bar
        };
        Schedule::constant(
            &baseline_trajectory(&s),
            s.budget.pa_bar,
            s.budget.pb_bar,
            alpha,
        )
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The allowed `--scheme` values, for error messages and help.
pub fn scheme_names() -> String {
    let names: Vec<&str> = REGISTRY.iter().map(|d| d.name).collect();
    format!("{}, all", names.join(", "))
}

impl FromStr for Scheme {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Scheme::REGISTERED
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::input(
                    "--scheme",
                    format!("unknown scheme {s:?}; allowed: {}", scheme_names()),
                )
            })
    }
}

/// Exit-2 check before solving: a scheme that maximises the short-packet
/// throughput needs `fbl.blocklength` (`fbl` = the scenario's targets).
pub fn check_schemes_runnable(schemes: &[Scheme], fbl: Option<FblTargets>) -> Result<()> {
    match schemes.iter().find(|s| s.goal() == Goal::DesignAst) {
        Some(s) if fbl.is_none() => Err(Error::input(
            "fbl.blocklength",
            format!(
                "{s} maximises the short-packet throughput and needs the blocklength; \
                 allowed: 1..={} channel uses (--blocklength N, or blocklength in the scenario's [fbl] section)",
                crate::scenario::fbl::MAX_BLOCKLENGTH
            ),
        )),
        _ => Ok(()),
    }
}

/// Parse `--scheme`: one name, a comma list, or `all` (the paper's five).
pub fn parse_schemes(s: &str) -> Result<Vec<Scheme>> {
    if s.eq_ignore_ascii_case("all") {
        Ok(Scheme::ALL.to_vec())
    } else {
        s.split(',').map(|p| p.trim().parse()).collect()
    }
}
