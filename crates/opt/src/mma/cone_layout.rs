//! The row and column layout of the MMA subproblem's cone program (the formulation is in
//! the `socp` module docs): which variable and which row each quantity occupies, the cones,
//! and the fixed sparsity pattern of `A`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

/// Row/column layout of the cone program for given `(n, m)`.
pub(super) struct Layout {
    pub(super) n: usize,
    pub(super) m: usize,
}

impl Layout {
    /// `(ξ, ŵ, v̂)` per design variable, then `ỹ`, `z̃` and the epigraph
    /// variables `r_i ≥ ½ D_i ỹ_i²` of the quadratic penalty.
    pub(super) fn nvar(&self) -> usize {
        3 * self.n + 2 * self.m + 1
    }
    /// Size of the single non-negative cone: m constraints, 2n bounds, m+1 signs.
    pub(super) fn n_nonneg(&self) -> usize {
        2 * self.m + 2 * self.n + 1
    }
    pub(super) fn nrows(&self) -> usize {
        self.n_nonneg() + 6 * self.n + 3 * self.m
    }
    pub(super) fn cone_base(&self, j: usize) -> usize {
        self.n_nonneg() + 6 * j
    }
    /// First row of the cone of the penalty epigraph of `ỹ_i`.
    pub(super) fn penalty_base(&self, i: usize) -> usize {
        self.n_nonneg() + 6 * self.n + 3 * i
    }
    pub(super) fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = Vec::with_capacity(1 + 2 * self.n + self.m);
        cones.push(SupportedConeT::NonnegativeConeT(self.n_nonneg()));
        for _ in 0..2 * self.n + self.m {
            cones.push(SupportedConeT::SecondOrderConeT(3));
        }
        cones
    }

    /// CSC pattern of `A` (column pointers and row indices). The value
    /// order is the one produced by [`Values::fill`].
    pub(super) fn a_pattern(&self) -> (Vec<usize>, Vec<usize>) {
        let (n, m) = (self.n, self.m);
        let nnz = 6 * n + 2 * n * (m + 2) + 6 * m + 1;
        let mut colptr = Vec::with_capacity(self.nvar() + 1);
        let mut rowval = Vec::with_capacity(nnz);
        colptr.push(0);
        // ξ_j
        for j in 0..n {
            let base = self.cone_base(j);
            rowval.extend_from_slice(&[m + j, m + n + j, base, base + 1, base + 3, base + 4]);
            colptr.push(rowval.len());
        }
        // ŵ_j
        for j in 0..n {
            let base = self.cone_base(j);
            rowval.extend(0..m);
            rowval.extend_from_slice(&[base, base + 1]);
            colptr.push(rowval.len());
        }
        // v̂_j
        for j in 0..n {
            let base = self.cone_base(j);
            rowval.extend(0..m);
            rowval.extend_from_slice(&[base + 3, base + 4]);
            colptr.push(rowval.len());
        }
        // y_i
        for i in 0..m {
            rowval.extend_from_slice(&[i, m + 2 * n + i, self.penalty_base(i) + 2]);
            colptr.push(rowval.len());
        }
        // z
        rowval.extend(0..m);
        rowval.push(2 * m + 2 * n);
        colptr.push(rowval.len());
        // r_i
        for i in 0..m {
            let base = self.penalty_base(i);
            rowval.extend_from_slice(&[base, base + 1]);
            colptr.push(rowval.len());
        }
        debug_assert_eq!(rowval.len(), nnz);
        (colptr, rowval)
    }

    /// `P = 0`: the problem is linear over its cones (module docs, "Why
    /// P = 0").
    pub(super) fn p_empty(&self) -> CscMatrix<f64> {
        CscMatrix::zeros((self.nvar(), self.nvar()))
    }
}
