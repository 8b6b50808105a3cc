//! The solver speed-ups of issue 22 (docs/solver.md) leave every result bit
//! for bit as it was: the counting-sort assembly of the trajectory program's
//! matrix against clarabel's own triplet sort, and the per-thread pool of
//! clarabel set-ups (a solve after other solves on the same thread against
//! the same solve on a fresh thread, whose pool is empty). Deterministic: no
//! tolerance involved.

use clarabel::algebra::CscMatrix;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::scenario::Scenario;
use uavsec::solver::{BcdSettings, Scheme, Solution, solve_scheme};
use uavsec::test_support::solver::csc_assembly::csc_from_row_ordered_triplets;

#[test]
fn counting_sort_assembly_equals_clarabel_triplets_bit_for_bit() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(22);
    for case in 0..200 {
        let m = rng.random_range(1..40usize);
        let n = rng.random_range(1..30usize);
        let len = rng.random_range(0..120usize);
        let mut ai: Vec<usize> = (0..len).map(|_| rng.random_range(0..m)).collect();
        ai.sort();
        // Few columns in some cases, so that repeated (row, column) entries occur.
        let cols = if case % 3 == 0 { n.min(3) } else { n };
        let aj: Vec<usize> = (0..len).map(|_| rng.random_range(0..cols)).collect();
        let av: Vec<f64> = (0..len).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mine = csc_from_row_ordered_triplets(m, n, &ai, &aj, &av).expect("rows ordered");
        let theirs = CscMatrix::new_from_triplets(m, n, ai, aj, av);
        assert_eq!((mine.m, mine.n), (theirs.m, theirs.n), "case {case}");
        assert_eq!(mine.colptr, theirs.colptr, "case {case}");
        assert_eq!(mine.rowval, theirs.rowval, "case {case}");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&mine.nzval), bits(&theirs.nzval), "case {case}");
    }
}

#[test]
fn counting_sort_assembly_refuses_unordered_or_out_of_range_rows() {
    let v = [1.0, 2.0];
    assert!(csc_from_row_ordered_triplets(3, 3, &[2, 1], &[0, 0], &v).is_none());
    assert!(csc_from_row_ordered_triplets(3, 3, &[0, 3], &[0, 0], &v).is_none());
    assert!(csc_from_row_ordered_triplets(3, 3, &[0, 1], &[0, 3], &v).is_none());
    assert!(csc_from_row_ordered_triplets(3, 3, &[0, 1], &[0], &v).is_none());
}

fn scenario(eve: [f64; 2], t: f64) -> (uavsec::model::System, BcdSettings) {
    let mut sc = Scenario::paper();
    sc.geometry.eve_xy_m = eve;
    sc.mobility.duration_s = t;
    let sys = sc.system().expect("valid scenario");
    let settings = (&sc.solver).try_into().unwrap();
    (sys, settings)
}

fn same(a: &Solution, b: &Solution, what: &str) {
    assert_eq!(a.schedule, b.schedule, "{what}");
    assert_eq!(a.history, b.history, "{what}");
    assert_eq!(a.asr.to_bits(), b.asr.to_bits(), "{what}");
    assert_eq!(a.stop, b.stop, "{what}");
    assert_eq!(a.restarts, b.restarts, "{what}");
}

#[test]
fn pooled_setups_give_the_same_solutions_as_a_fresh_thread() {
    let schemes = [Scheme::Jtdora, Scheme::Tdpc, Scheme::Antd];
    let points = [
        ([100.0, 0.0], 120.0),
        ([10.0, 10.0], 140.0),
        ([-50.0, 80.0], 120.0),
    ];
    // Warm: every point's solves on this thread, one after another, twice
    // (the second round finds the first round's set-ups in the pool).
    let mut warm = Vec::new();
    for round in 0..2 {
        for &(eve, t) in &points {
            let (sys, set) = scenario(eve, t);
            for s in schemes {
                warm.push((round, eve, s, solve_scheme(&sys, s, set)));
            }
        }
    }
    for (round, eve, s, sol) in &warm {
        let t = points.iter().find(|p| p.0 == *eve).unwrap().1;
        let (eve, s) = (*eve, *s);
        let cold = std::thread::spawn(move || {
            let (sys, set) = scenario(eve, t);
            solve_scheme(&sys, s, set)
        })
        .join()
        .expect("solve thread");
        same(sol, &cold, &format!("{s} at {eve:?}, round {round}"));
    }
}
