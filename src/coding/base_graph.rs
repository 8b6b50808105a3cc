//! 5G NR LDPC base graphs and lifting sizes (TS 38.212 5.3.2, docs/coding.md §1).
//!
//! The shift tables are ldpc-toolbox's (`codes::nr5g`, TS 38.212 Tables
//! 5.3.2-2 and 5.3.2-3); this module reads them back as (column, shift) lists
//! per base-graph row, the form the encoder and the layered decoder use.

use ldpc_toolbox::codes::nr5g::{BaseGraph as ToolboxGraph, LiftingSize};

/// The two 5G NR LDPC base graphs (TS 38.212 5.3.2).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum BaseGraph {
    /// Base graph 1: 46 x 68, 22 systematic columns, large blocks / high rates.
    Bg1,
    /// Base graph 2: 42 x 52, 10 systematic columns, small blocks / low rates.
    Bg2,
}

/// Largest code block of a base graph, K_cb (TS 38.212 5.2.2).
pub(crate) const fn max_code_block(bg: BaseGraph) -> usize {
    match bg {
        BaseGraph::Bg1 => 8448,
        BaseGraph::Bg2 => 3840,
    }
}

impl BaseGraph {
    /// Number of base-graph rows (46 or 42).
    pub const fn rows(self) -> usize {
        match self {
            BaseGraph::Bg1 => 46,
            BaseGraph::Bg2 => 42,
        }
    }

    /// Number of base-graph columns (68 or 52).
    pub const fn cols(self) -> usize {
        match self {
            BaseGraph::Bg1 => 68,
            BaseGraph::Bg2 => 52,
        }
    }

    /// Systematic base-graph columns: K = 22 Zc (BG1) or 10 Zc (BG2), TS 38.212 5.2.2.
    pub const fn systematic_cols(self) -> usize {
        match self {
            BaseGraph::Bg1 => 22,
            BaseGraph::Bg2 => 10,
        }
    }

    /// 1 or 2, the standard's number.
    pub const fn number(self) -> u8 {
        match self {
            BaseGraph::Bg1 => 1,
            BaseGraph::Bg2 => 2,
        }
    }

    fn toolbox(self) -> ToolboxGraph {
        match self {
            BaseGraph::Bg1 => ToolboxGraph::BG1,
            BaseGraph::Bg2 => ToolboxGraph::BG2,
        }
    }
}

/// Base graph for a payload of `a` bits at code rate `r` (TS 38.212 7.2.2):
/// BG2 if A <= 292, or A <= 3824 and R <= 0.67, or R <= 0.25; else BG1.
pub fn select_base_graph(a: usize, r: f64) -> BaseGraph {
    if a <= 292 || (a <= 3824 && r <= 0.67) || r <= 0.25 {
        BaseGraph::Bg2
    } else {
        BaseGraph::Bg1
    }
}

/// The lifting sizes of TS 38.212 Table 5.3.2-1, ascending: Z = a 2^j <= 384 for
/// a in {2, 3, 5, 7, 9, 11, 13, 15}.
pub fn lifting_sizes() -> Vec<usize> {
    let mut zs = Vec::new();
    for a in [2usize, 3, 5, 7, 9, 11, 13, 15] {
        let mut z = a;
        while z <= 384 {
            zs.push(z);
            z *= 2;
        }
    }
    zs.sort_unstable();
    zs
}

/// Columns K_b of the systematic part that must hold K' bits (TS 38.212 5.2.2):
/// 22 for BG1; for BG2 10, 9, 8 or 6 as K' > 640, > 560, > 192 or not.
pub fn kb_columns(bg: BaseGraph, k_prime: usize) -> usize {
    match bg {
        BaseGraph::Bg1 => 22,
        BaseGraph::Bg2 if k_prime > 640 => 10,
        BaseGraph::Bg2 if k_prime > 560 => 9,
        BaseGraph::Bg2 if k_prime > 192 => 8,
        BaseGraph::Bg2 => 6,
    }
}

/// Smallest Z of Table 5.3.2-1 with K_b Z >= K' (TS 38.212 5.2.2), if any.
pub fn select_lifting_size(bg: BaseGraph, k_prime: usize) -> Option<usize> {
    let kb = kb_columns(bg, k_prime);
    lifting_sizes().into_iter().find(|&z| kb * z >= k_prime)
}

/// One nonzero block of a base graph: column and cyclic shift (mod Z).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    /// Base-graph column.
    pub col: u32,
    /// Shift s: block row r has its one in block column (r + s) mod Z.
    pub shift: u32,
}

/// The lifted base graph: per row its edges, sorted by column (TS 38.212 5.3.2).
#[derive(Clone, Debug)]
pub struct LiftedGraph {
    /// Which base graph.
    pub bg: BaseGraph,
    /// Lifting size Z.
    pub z: usize,
    /// Per base-graph row, its (column, shift mod Z) edges.
    pub rows: Vec<Vec<Edge>>,
}

/// The toolbox's lifting-size enum value for `z`, if `z` is in Table 5.3.2-1.
fn toolbox_lifting(z: usize) -> Option<LiftingSize> {
    use clap::ValueEnum;
    LiftingSize::value_variants()
        .iter()
        .copied()
        .find(|&l| usize::from(l) == z)
}

impl LiftedGraph {
    /// Reads the shifts of `bg` at lifting size `z` from ldpc-toolbox's matrices
    /// (row 0 of each Z x Z block gives the shift); `None` if `z` is not in Table 5.3.2-1.
    pub fn new(bg: BaseGraph, z: usize) -> Option<Self> {
        let h = bg.toolbox().h(toolbox_lifting(z)?);
        let rows = (0..bg.rows())
            .map(|i| {
                let mut edges: Vec<Edge> = h
                    .iter_row(i * z)
                    .map(|&c| Edge {
                        col: (c / z) as u32,
                        shift: (c % z) as u32,
                    })
                    .collect();
                edges.sort_by_key(|e| e.col);
                edges
            })
            .collect();
        Some(LiftedGraph { bg, z, rows })
    }

    /// The full parity-check matrix as ldpc-toolbox builds it (tests, references).
    pub fn toolbox_matrix(&self) -> ldpc_toolbox::sparse::SparseMatrix {
        self.bg
            .toolbox()
            .h(toolbox_lifting(self.z).expect("z was validated in LiftedGraph::new"))
    }
}
