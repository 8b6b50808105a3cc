//! Column-compressed assembly of the trajectory program's constraint matrix
//! (docs/solver.md, "Trajectory step: assembly"): the program is written row
//! by row, so a stable counting sort by column (O(nnz)) puts the entries in
//! the (column, row) order that `CscMatrix::new_from_triplets` reaches with a
//! comparison sort, and repeated (row, column) entries are summed in the same
//! order: the same matrix, bit for bit.

use clarabel::algebra::CscMatrix;

/// The `m x n` CSC matrix of the triplets `(ai[k], aj[k], av[k])`, whose rows
/// `ai` must be non-decreasing (`None` otherwise); repeated entries are summed.
pub fn csc_from_row_ordered_triplets(
    m: usize,
    n: usize,
    ai: &[usize],
    aj: &[usize],
    av: &[f64],
) -> Option<CscMatrix<f64>> {
    let rows_ordered = ai.windows(2).all(|w| w[0] <= w[1]);
    if !rows_ordered || ai.len() != aj.len() || ai.len() != av.len() {
        return None;
    }
    if ai.iter().any(|&i| i >= m) || aj.iter().any(|&j| j >= n) {
        return None;
    }
    // Column starts, then a stable scatter (row order kept within a column).
    let mut colptr = vec![0usize; n + 1];
    for &j in aj {
        colptr[j + 1] += 1;
    }
    for j in 0..n {
        colptr[j + 1] += colptr[j];
    }
    let mut next = colptr[..n].to_vec();
    let mut rowval = vec![0usize; ai.len()];
    let mut nzval = vec![0.0; ai.len()];
    for ((&i, &j), &v) in ai.iter().zip(aj).zip(av) {
        let p = next[j];
        rowval[p] = i;
        nzval[p] = v;
        next[j] += 1;
    }
    // Sum repeated rows within each column (adjacent after the scatter).
    let mut write = 0;
    let mut start = 0;
    for j in 0..n {
        let end = colptr[j + 1];
        let first = write;
        for p in start..end {
            if write > first && rowval[write - 1] == rowval[p] {
                nzval[write - 1] += nzval[p];
            } else {
                rowval[write] = rowval[p];
                nzval[write] = nzval[p];
                write += 1;
            }
        }
        start = end;
        colptr[j + 1] = write;
    }
    rowval.truncate(write);
    nzval.truncate(write);
    Some(CscMatrix::new(m, n, colptr, rowval, nzval))
}
