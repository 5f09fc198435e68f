//! Sparse linear solves with faer: one symbolic LU analysis per pattern, a numeric
//! refactorisation per Newton iteration, forward and transpose (adjoint) solves.

use std::time::{Duration, Instant};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LdltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

use crate::assembly::{Assembler, TangentForm};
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

/// Factorisation of the tangent, reusing the symbolic analysis: LDLᵀ (AMD ordering,
/// supernodal) of the symmetric part, or LU of the full tangent.
#[derive(Default)]
pub struct LinearSolver {
    symbolic: Option<SymbolicLu<usize>>,
    lu: Option<Lu<usize, f64>>,
    chol: Option<SymbolicCholesky<usize>>,
    ldlt_values: Vec<f64>,
    ldlt_ready: bool,
    scratch: Option<MemBuffer>,
    pub timings: LinearTimings,
}

impl LinearSolver {
    pub fn new() -> Self {
        Self::default()
    }

    /// Factorise the tangent of the assembler's last evaluation, in the assembler's form.
    pub fn factorize_tangent(&mut self, asm: &Assembler) -> Result<(), FemError> {
        match asm.form {
            TangentForm::Full => self.factorize(asm.tangent()),
            TangentForm::SymmetricUpper => self.factorize_symmetric(asm.tangent_upper()),
        }
    }

    /// LDLᵀ of a symmetric matrix given by its upper triangle (no pivoting; a zero pivot is
    /// reported as a singular tangent).
    pub fn factorize_symmetric(
        &mut self,
        upper: SparseColMatRef<'_, usize, f64>,
    ) -> Result<(), FemError> {
        let par = Par::Seq;
        if self.chol.is_none() {
            let t = Instant::now();
            let s = factorize_symbolic_cholesky(
                upper.symbolic(),
                Side::Upper,
                SymmetricOrdering::Amd,
                Default::default(),
            )
            .map_err(|e| FemError::LinearSolver(format!("{e:?}")))?;
            let req = s
                .factorize_numeric_ldlt_scratch::<f64>(par, Default::default())
                .or(s.solve_in_place_scratch::<f64>(1, par));
            self.scratch = Some(
                MemBuffer::try_new(req).map_err(|e| FemError::LinearSolver(format!("{e:?}")))?,
            );
            self.ldlt_values = vec![0.0; s.len_val()];
            self.chol = Some(s);
            self.timings.symbolic += t.elapsed();
        }
        let t = Instant::now();
        let s = self.chol.as_ref().expect("symbolic");
        let stack = MemStack::new(self.scratch.as_mut().expect("scratch"));
        self.ldlt_ready = false;
        s.factorize_numeric_ldlt(
            &mut self.ldlt_values,
            upper,
            Side::Upper,
            LdltRegularization::default(),
            par,
            stack,
            Default::default(),
        )
        .map_err(|_| FemError::Singular)?;
        self.ldlt_ready = true;
        self.lu = None;
        self.timings.numeric += t.elapsed();
        self.timings.factorisations += 1;
        Ok(())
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
        self.ldlt_ready = false;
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
        let t = Instant::now();
        let n = b.len();
        let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
        if self.ldlt_ready {
            // symmetric: the transpose solve is the same solve
            let s = self.chol.as_ref().expect("symbolic");
            let stack = MemStack::new(self.scratch.as_mut().expect("scratch"));
            LdltRef::new(s, &self.ldlt_values).solve_in_place_with_conj(
                Conj::No,
                rhs,
                Par::Seq,
                stack,
            );
        } else if let Some(lu) = self.lu.as_ref() {
            if transpose {
                lu.solve_transpose_in_place(rhs);
            } else {
                lu.solve_in_place(rhs);
            }
        } else {
            return Err(FemError::LinearSolver("no factorisation".into()));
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
        self.lu.is_some() || self.ldlt_ready
    }
}
