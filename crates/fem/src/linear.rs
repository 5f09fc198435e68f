//! Sparse linear solves with faer: one symbolic LU analysis per pattern, a numeric
//! refactorisation per Newton iteration, forward and transpose (adjoint) solves.

use std::time::{Duration, Instant};

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::SparseColMatRef;
use faer::MatMut;

use crate::error::FemError;

/// Cumulative timings of the linear algebra.
#[derive(Debug, Clone, Copy, Default)]
pub struct LinearTimings {
    pub symbolic: Duration,
    pub numeric: Duration,
    pub solve: Duration,
    pub factorisations: usize,
    pub solves: usize,
}

/// LU factorisation of the tangent, reusing the symbolic analysis.
#[derive(Default)]
pub struct LinearSolver {
    symbolic: Option<SymbolicLu<usize>>,
    lu: Option<Lu<usize, f64>>,
    pub timings: LinearTimings,
}

impl LinearSolver {
    pub fn new() -> Self {
        Self::default()
    }

    /// Factorise `k` (numeric LU on the cached symbolic structure).
    pub fn factorize(&mut self, k: SparseColMatRef<'_, usize, f64>) -> Result<(), FemError> {
        if self.symbolic.is_none() {
            let t = Instant::now();
            let s = SymbolicLu::try_new(k.symbolic())
                .map_err(|e| FemError::LinearSolver(format!("{e:?}")))?;
            self.symbolic = Some(s);
            self.timings.symbolic += t.elapsed();
        }
        let t = Instant::now();
        let lu = Lu::try_new_with_symbolic(self.symbolic.clone().expect("symbolic"), k)
            .map_err(|_| FemError::Singular)?;
        self.lu = Some(lu);
        self.timings.numeric += t.elapsed();
        self.timings.factorisations += 1;
        Ok(())
    }

    /// Solve K x = b in place.
    pub fn solve(&mut self, b: &mut [f64]) -> Result<(), FemError> {
        self.solve_impl(b, false)
    }

    /// Solve Kᵀ x = b in place (adjoint), with the last factorisation.
    pub fn solve_transpose(&mut self, b: &mut [f64]) -> Result<(), FemError> {
        self.solve_impl(b, true)
    }

    fn solve_impl(&mut self, b: &mut [f64], transpose: bool) -> Result<(), FemError> {
        let lu = self
            .lu
            .as_ref()
            .ok_or_else(|| FemError::LinearSolver("no factorisation".into()))?;
        let t = Instant::now();
        let n = b.len();
        let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
        if transpose {
            lu.solve_transpose_in_place(rhs);
        } else {
            lu.solve_in_place(rhs);
        }
        self.timings.solve += t.elapsed();
        self.timings.solves += 1;
        if b.iter().any(|v| !v.is_finite()) {
            return Err(FemError::Singular);
        }
        Ok(())
    }

    /// Whether a factorisation is available (for adjoint solves after Newton).
    pub fn is_factorized(&self) -> bool {
        self.lu.is_some()
    }
}
