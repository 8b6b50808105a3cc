//! Reuse of clarabel's setup between trajectory steps (docs/solver.md,
//! "Trajectory step: reuse of the factorisation set-up"): consecutive BCD
//! iterations build programs with the same sparsity pattern and cones, so the
//! solver of the last step (its fill-reducing ordering, symbolic
//! factorisation and work vectors) takes the new `q`, `A`, `b` values instead
//! of being rebuilt. clarabel's `solve` starts every run from its default
//! initial point, so a reused solver computes what a new one would. The
//! set-ups outlive a run in a per-thread pool (`SolverCache::pooled`).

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

/// First-attempt solvers with their patterns, most recently used first (at
/// most [`CAPACITY`] of them, [`MAX_ROWS`] constraint rows in all). A cache
/// made by [`SolverCache::pooled`] takes the thread's pool of set-ups and
/// gives them back when dropped, so consecutive solves on one thread (a
/// sweep's points, JTDORA's corner-escape restart) reuse each other's
/// set-ups. Cloning gives an empty, unpooled cache (a clarabel solver is not
/// `Clone`); it only saves time.
#[derive(Default)]
pub(crate) struct SolverCache {
    entries: Vec<(Pattern, Box<DefaultSolver<f64>>)>,
    pooled: bool,
}

/// Set-ups kept per cache: a run's programs change pattern when a slot's
/// Eve form flips (docs/solver.md), and a sweep point runs several schemes.
const CAPACITY: usize = 8;

/// Constraint rows kept per cache in all (about 19 per slot): bounds the
/// memory a thread's pool holds at large N.
const MAX_ROWS: usize = 400_000;

thread_local! {
    /// The set-ups of the thread's last finished BCD runs.
    static POOL: std::cell::RefCell<Vec<(Pattern, Box<DefaultSolver<f64>>)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

impl Clone for SolverCache {
    fn clone(&self) -> Self {
        SolverCache::default()
    }
}

impl Drop for SolverCache {
    fn drop(&mut self) {
        if !self.pooled {
            return;
        }
        let mut mine = std::mem::take(&mut self.entries);
        // During thread teardown the pool may be gone: then the set-ups are dropped.
        let _ = POOL.try_with(|pool| {
            let mut pool = pool.borrow_mut();
            mine.append(&mut pool);
            truncate(&mut mine, 0);
            *pool = mine;
        });
    }
}

impl std::fmt::Debug for SolverCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolverCache")
            .field("cached", &self.entries.len())
            .field("pooled", &self.pooled)
            .finish()
    }
}

/// Keep the first entries within [`CAPACITY`] and [`MAX_ROWS`], and at least `min`.
fn truncate(entries: &mut Vec<(Pattern, Box<DefaultSolver<f64>>)>, min: usize) {
    let mut rows = 0;
    let keep = entries
        .iter()
        .take(CAPACITY)
        .take_while(|(p, _)| {
            rows += p.m;
            rows <= MAX_ROWS
        })
        .count();
    entries.truncate(keep.max(min));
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
    /// A cache holding the thread's pool of set-ups, returned to it on drop.
    pub(crate) fn pooled() -> Self {
        let entries = POOL
            .try_with(|pool| std::mem::take(&mut *pool.borrow_mut()))
            .unwrap_or_default();
        SolverCache {
            entries,
            pooled: true,
        }
    }

    /// A solver holding `prog` with `settings`, solved: a cached one with
    /// new data when its pattern and settings match and equilibration is
    /// off (its scaling would be the old program's), else a new one that
    /// is cached.
    pub(crate) fn solve(
        &mut self,
        prog: &Program,
        settings: DefaultSettings<f64>,
    ) -> Result<&DefaultSolver<f64>, String> {
        let hit = if settings.equilibrate_enable {
            None
        } else {
            self.entries.iter().position(|(pattern, solver)| {
                pattern.matches(prog) && same_settings(solver.settings(), &settings)
            })
        };
        let loaded = match hit {
            Some(i) => {
                // Most recently used first.
                self.entries[..=i].rotate_right(1);
                load(&mut self.entries[0].1, prog)
            }
            None => false,
        };
        if !loaded {
            if hit.is_some() {
                // clarabel refused the update: that set-up is not reusable.
                self.entries.remove(0);
            }
            let solver =
                DefaultSolver::new(&prog.p, &prog.q, &prog.a, &prog.b, &prog.cones, settings)
                    .map_err(|e| format!("clarabel setup: {e:?}"))?;
            self.entries
                .insert(0, (Pattern::of(prog), Box::new(solver)));
            // The new set-up stays even beyond MAX_ROWS (for this run;
            // the pool does not keep it).
            truncate(&mut self.entries, 1);
        }
        let (_, solver) = self.entries.first_mut().expect("set above");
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
