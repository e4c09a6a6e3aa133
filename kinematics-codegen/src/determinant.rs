//! Exact-structure determinants: Laplace expansion memoised over row subsets.
//!
//! Columns are expanded one at a time (sparsest first); the minor left after expanding `k`
//! columns is identified by the bitmask of rows used so far, so each of the at most `2^n`
//! minors is built once, and structurally zero entries (constant-0 nodes) and zero minors are
//! skipped. A block-triangular Jacobian (the Cartesian arm) therefore collapses to its
//! non-trivial block without any cancellation: for a unit-vector arm block the result is
//! exactly `±det(wrist block)`.

use std::collections::HashMap;

use crate::expr::{Dag, NodeId};

/// Determinant of the `n`×`n` matrix `m` given column-major (`m[col * n + row]`), `n <= 16`.
pub fn determinant(dag: &mut Dag, n: usize, m: &[NodeId]) -> NodeId {
    assert!(
        n <= 16 && m.len() == n * n,
        "determinant of a {n}x{n} matrix"
    );
    if n == 0 {
        return dag.one();
    }
    let nonzeros = |col: usize| (0..n).filter(|&r| !dag.is_zero(m[col * n + r])).count();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&c| (nonzeros(c), c));
    let inversions = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .filter(|&(i, j)| order[i] > order[j])
        .count();
    let mut expansion = Expansion {
        n,
        m,
        order: &order,
        memo: HashMap::new(),
    };
    let det = expansion.minor(dag, 0);
    if inversions % 2 == 1 {
        dag.neg(det)
    } else {
        det
    }
}

struct Expansion<'a> {
    n: usize,
    m: &'a [NodeId],
    order: &'a [usize],
    memo: HashMap<u32, NodeId>,
}

impl Expansion<'_> {
    /// Determinant of the rows not in `used` and the columns `order[popcount(used)..]`.
    fn minor(&mut self, dag: &mut Dag, used: u32) -> NodeId {
        let k = used.count_ones() as usize;
        if k == self.n {
            return dag.one();
        }
        if let Some(&id) = self.memo.get(&used) {
            return id;
        }
        let col = self.order[k];
        let mut acc = dag.zero();
        let mut position = 0;
        for row in 0..self.n {
            if used & (1 << row) != 0 {
                continue;
            }
            let entry = self.m[col * self.n + row];
            let even = position % 2 == 0;
            position += 1;
            if dag.is_zero(entry) {
                continue;
            }
            let sub = self.minor(dag, used | (1 << row));
            if dag.is_zero(sub) {
                continue;
            }
            let term = dag.mul(entry, sub);
            acc = if even {
                dag.add(acc, term)
            } else {
                dag.sub(acc, term)
            };
        }
        self.memo.insert(used, acc);
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lu_det(n: usize, a: &[f64]) -> f64 {
        // a is column-major; copy to row-major and do partial-pivot elimination.
        let mut m: Vec<Vec<f64>> = (0..n)
            .map(|r| (0..n).map(|c| a[c * n + r]).collect())
            .collect();
        let mut det = 1.0;
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
                .unwrap();
            if m[p][k] == 0.0 {
                return 0.0;
            }
            if p != k {
                m.swap(p, k);
                det = -det;
            }
            det *= m[k][k];
            let pivot = m[k].clone();
            for row in m.iter_mut().skip(k + 1) {
                let f = row[k] / pivot[k];
                for (x, p) in row.iter_mut().zip(&pivot).skip(k) {
                    *x -= f * p;
                }
            }
        }
        det
    }

    #[test]
    fn matches_lu_on_dense_and_sparse_matrices() {
        let values = [
            0.3, -1.2, 0.7, 2.0, 0.1, -0.4, 1.5, 0.9, -0.8, 0.25, 0.6, -2.2, 1.1, 0.05, -0.3, 0.8,
        ];
        for n in 1..=4 {
            for sparse in [false, true] {
                let mut dag = Dag::new();
                let m: Vec<NodeId> = (0..n * n)
                    .map(|i| {
                        if sparse && (i * 7) % 3 == 0 {
                            dag.zero()
                        } else {
                            dag.var(i)
                        }
                    })
                    .collect();
                let det = determinant(&mut dag, n, &m);
                let q: Vec<f64> = values.iter().copied().cycle().take(n * n).collect();
                let numeric: Vec<f64> = m.iter().map(|&id| dag.eval_all(&q)[id.index()]).collect();
                let got = dag.eval_all(&q)[det.index()];
                let want = lu_det(n, &numeric);
                assert!(
                    (got - want).abs() < 1e-12,
                    "n={n} sparse={sparse}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn block_triangular_reduces_to_block() {
        // [[I, B], [0, W]] with a permuted identity: det = ±det(W), no trace of B.
        let mut dag = Dag::new();
        let (zero, one) = (dag.zero(), dag.one());
        let n = 4;
        let mut m = vec![zero; 16];
        m[1] = one; // column 0 has a 1 in row 1
        m[4] = one; // column 1 has a 1 in row 0
        for (k, idx) in [8, 9, 10, 11, 12, 13, 14, 15].into_iter().enumerate() {
            m[idx] = dag.var(k);
        }
        let det = determinant(&mut dag, n, &m);
        // det = -(w00 w11 - w01 w10) with W = rows 2,3 of columns 2,3: vars 2,3 / 6,7.
        let q = [9.0, 9.0, 2.0, 3.0, 9.0, 9.0, 5.0, 7.0];
        let got = dag.eval_all(&q)[det.index()];
        assert_eq!(got, -(2.0 * 7.0 - 5.0 * 3.0));
        let reach = dag.reachable(&[det]);
        for k in [0, 1, 4, 5] {
            let v = dag.var(k);
            assert!(
                v.index() >= reach.len() || !reach[v.index()],
                "B entries must not appear"
            );
        }
    }
}
