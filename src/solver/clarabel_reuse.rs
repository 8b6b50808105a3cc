//! Reuse of clarabel's setup between trajectory steps (docs/solver.md,
//! "Trajectory step: reuse of the factorisation set-up"): consecutive BCD
//! iterations build programs with the same sparsity pattern and cones, so the
//! solver of the last step (its fill-reducing ordering, symbolic
//! factorisation and work vectors) takes the new `q`, `A`, `b` values instead
//! of being rebuilt. clarabel's `solve` starts every run from its default
//! initial point, so a reused solver computes what a new one would.

use super::trajectory_program::Program;
use clarabel::solver::{DefaultSettings, DefaultSolver, SupportedConeT};

/// The structure a reused solver must match: the constraint matrix's
/// sparsity pattern, the number of variables and the cones.
#[derive(Debug, Clone, PartialEq)]
struct Pattern {
    m: usize,
    n: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Pattern {
    fn of(prog: &Program) -> Self {
        Pattern {
            m: prog.a.m,
            n: prog.a.n,
            colptr: prog.a.colptr.clone(),
            rowval: prog.a.rowval.clone(),
            cones: prog.cones.clone(),
        }
    }

    fn matches(&self, prog: &Program) -> bool {
        self.m == prog.a.m
            && self.n == prog.a.n
            && self.colptr == prog.a.colptr
            && self.rowval == prog.a.rowval
            && self.cones == prog.cones
    }
}

/// The last first-attempt solver of a BCD run, with its pattern. Cloning
/// gives an empty cache (a clarabel solver is not `Clone`); it only saves time.
#[derive(Default)]
pub(crate) struct SolverCache {
    last: Option<(Pattern, Box<DefaultSolver<f64>>)>,
}

impl Clone for SolverCache {
    fn clone(&self) -> Self {
        SolverCache::default()
    }
}

impl std::fmt::Debug for SolverCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolverCache")
            .field("cached", &self.last.is_some())
            .finish()
    }
}

/// Overwrite `solver`'s data with `prog`'s (same pattern); false if clarabel refuses.
fn load(solver: &mut DefaultSolver<f64>, prog: &Program) -> bool {
    let empty: Vec<f64> = Vec::new();
    solver.update_P(&empty).is_ok()
        && solver.update_q(&prog.q).is_ok()
        && solver.update_A(&prog.a).is_ok()
        && solver.update_b(&prog.b).is_ok()
}

impl SolverCache {
    /// A solver holding `prog` with `settings`, solved: the cached one with
    /// new data when the pattern and the settings match and equilibration is
    /// off (its scaling would be the old program's), else a new one that
    /// replaces it.
    pub(crate) fn solve(
        &mut self,
        prog: &Program,
        settings: DefaultSettings<f64>,
    ) -> Result<&DefaultSolver<f64>, String> {
        let hit = match &mut self.last {
            Some((pattern, solver))
                if !settings.equilibrate_enable
                    && pattern.matches(prog)
                    && same_settings(solver.settings(), &settings) =>
            {
                load(solver, prog)
            }
            _ => false,
        };
        if !hit {
            let solver =
                DefaultSolver::new(&prog.p, &prog.q, &prog.a, &prog.b, &prog.cones, settings)
                    .map_err(|e| format!("clarabel setup: {e:?}"))?;
            self.last = Some((Pattern::of(prog), Box::new(solver)));
        }
        let (_, solver) = self.last.as_mut().expect("set above");
        clarabel::solver::IPSolver::solve(solver.as_mut());
        Ok(solver)
    }
}

/// Whether two settings are the ones this module uses interchangeably
/// (the fields `clarabel_settings` sets).
fn same_settings(a: &DefaultSettings<f64>, b: &DefaultSettings<f64>) -> bool {
    a.equilibrate_enable == b.equilibrate_enable
        && a.iterative_refinement_enable == b.iterative_refinement_enable
        && a.max_iter == b.max_iter
        && a.tol_gap_abs == b.tol_gap_abs
        && a.tol_gap_rel == b.tol_gap_rel
        && a.tol_feas == b.tol_feas
}
