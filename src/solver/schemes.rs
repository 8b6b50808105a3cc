//! The schemes of the paper's "Numerical results": which blocks each
//! optimises, what it fixes, and its starting point.

use crate::error::{Error, Result};
use crate::model::{Schedule, System, baseline_trajectory};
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

/// The five schemes.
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
}

impl Scheme {
    /// All schemes in the order of the paper's figures.
    pub const ALL: [Scheme; 5] = [
        Scheme::Jtdora,
        Scheme::Anopc,
        Scheme::Antd,
        Scheme::Anera,
        Scheme::Tdpc,
    ];

    /// The scheme's name as in the paper.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Jtdora => "JTDORA",
            Scheme::Anopc => "ANOPC",
            Scheme::Antd => "ANTD",
            Scheme::Anera => "ANERA",
            Scheme::Tdpc => "TDPC",
        }
    }

    /// Index used to separate random streams.
    pub fn index(self) -> u64 {
        Scheme::ALL.iter().position(|&s| s == self).unwrap_or(0) as u64
    }

    /// The blocks the scheme optimises, in the order of Algorithm 1.
    pub fn blocks(self) -> &'static [Block] {
        match self {
            Scheme::Jtdora => &[
                Block::AlicePower,
                Block::BobPower,
                Block::Alpha,
                Block::Trajectory,
            ],
            Scheme::Anopc => &[Block::AlicePower, Block::BobPower],
            Scheme::Antd => &[Block::Trajectory],
            Scheme::Anera => &[],
            Scheme::Tdpc => &[Block::AlicePower, Block::Trajectory],
        }
    }

    /// The system as the scheme sees it: TDPC gives Alice the whole P_ave and Bob nothing.
    pub fn system(self, sys: &System) -> System {
        let mut s = sys.clone();
        if self == Scheme::Tdpc {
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
        (self != Scheme::Tdpc && b.pb_bar <= 0.0 && b.pa_bar > 0.0).then(|| {
            format!(
                "{self}: Bob's average AN power is 0 (power.lambda = 1), so {self} runs without AN"
            )
        })
    }

    /// The starting schedule: the baseline trajectory, average powers and the
    /// fixed split (alpha_bar, or 1 for TDPC).
    pub fn initial_schedule(self, sys: &System) -> Schedule {
        let s = self.system(sys);
        let alpha = if self == Scheme::Tdpc {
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

impl FromStr for Scheme {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Scheme::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::input(
                    "--scheme",
                    format!("unknown scheme {s:?}; allowed: JTDORA, ANOPC, ANTD, ANERA, TDPC, all"),
                )
            })
    }
}

/// Parse `--scheme`: one name or `all`.
pub fn parse_schemes(s: &str) -> Result<Vec<Scheme>> {
    if s.eq_ignore_ascii_case("all") {
        Ok(Scheme::ALL.to_vec())
    } else {
        s.split(',').map(|p| p.trim().parse()).collect()
    }
}
