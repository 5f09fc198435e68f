//! The two kinds of singular system (docs/theory.md §6): a model whose supports leave a
//! rigid-body motion free is bad input, refused when its solver is built; a tangent that
//! becomes singular during the solve of a valid problem (a limit point of its equilibrium
//! path) fails the solve and reports the last converged load factor.

mod common;

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use lce_fem::coarse::CoarseLevel;
use lce_fem::linear::{LdltSolver, LuSolver, SparseSolver};
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::nonlinear::{NonlinearProblem, Residual};
use lce_fem::solver::{Newton, NewtonSettings, Start};
use lce_fem::FemError;

#[test]
fn a_model_without_supports_is_bad_input_when_its_solver_is_built() {
    let free = |nx, ny| {
        common::shell(
            Mesh::rectangle(10.0, 3.0, nx, ny, CellKind::Tri),
            (-0.05, 0.0),
            0.0,
            &[],
        )
    };
    let model = free(8, 4);
    for symmetric in [true, false] {
        let settings = NewtonSettings {
            symmetric_tangent: Some(symmetric),
            ..Default::default()
        };
        let Err(err) = EquilibriumSolver::new(&model, settings) else {
            panic!("a solver of an unsupported model");
        };
        assert!(matches!(err, FemError::Unsupported), "{err}");
        assert!(err.is_bad_input());
        assert!(err
            .to_string()
            .contains("not supported against rigid motion"));
    }
    // a coarse level without supports below a supported model is refused the same way
    let clamped = common::clamped_strip((10.0, 3.0), (8, 4), (-0.05, 0.0), 0.0);
    let level = CoarseLevel::new(&clamped, free(4, 2)).expect("a coarsening");
    let built = EquilibriumSolver::new(&clamped, NewtonSettings::default())
        .unwrap()
        .with_coarse_levels(vec![level]);
    assert!(matches!(built, Err(FemError::Unsupported)));
}

/// A bar that yields: internal force g(u) = min(u, 1) against the load 2λ, so that the
/// equilibrium path u = 2λ ends at the limit point λ = 1/2, beyond which the tangent
/// g'(u) = 0 is singular. One equation; its 1 × 1 tangent serves both LDLᵀ and LU.
struct YieldingBar {
    pattern: SymbolicSparseColMat<usize>,
    stiffness: [f64; 1],
}

impl YieldingBar {
    fn new() -> Self {
        YieldingBar {
            pattern: SymbolicSparseColMat::new_checked(1, 1, vec![0, 1], None, vec![0]),
            stiffness: [0.0],
        }
    }
}

impl NonlinearProblem for YieldingBar {
    type State = f64;

    fn initial_state(&self) -> f64 {
        0.0
    }

    fn evaluate(&mut self, u: &f64, load_factor: f64, tangent: bool) -> Residual {
        if tangent {
            self.stiffness[0] = if *u < 1.0 { 1.0 } else { 0.0 };
        }
        Residual {
            residual: vec![u.min(1.0) - 2.0 * load_factor],
            floor: 0.0,
            energy: 0.0,
        }
    }

    fn tangent(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.pattern.as_ref(), &self.stiffness)
    }

    fn update(&self, u: &mut f64, increment: &[f64], step: f64) {
        *u += step * increment[0];
    }

    fn reference(&self) -> f64 {
        2.0
    }

    fn noise_floor(&self) -> f64 {
        0.0
    }

    fn correction_limit(&self) -> f64 {
        1e8
    }
}

/// Load stepping along the yielding bar's path up to its limit point, with `linear`.
fn solve_past_the_limit_point<L: SparseSolver>(linear: L) {
    let mut newton = Newton::new(NewtonSettings::default(), linear);
    let mut converged = Vec::new();
    let err = newton
        .solve(&mut YieldingBar::new(), Start::Cold, &mut |s| {
            if s.converged {
                converged.push(s.load_factor);
            }
        })
        .unwrap_err();
    let last = *converged.last().expect("increments before the limit point");
    eprintln!("converged at {converged:?}; {err}");
    let FemError::SingularTangent { last_load_factor } = err else {
        panic!("not a singular tangent: {err}");
    };
    assert!(!err.is_bad_input());
    assert!(last > 0.0 && last <= 0.5, "{converged:?}");
    assert_eq!(last_load_factor, last);
}

#[test]
fn a_singular_tangent_during_a_solve_fails_it_with_the_last_converged_load_factor() {
    solve_past_the_limit_point(LdltSolver::new());
    solve_past_the_limit_point(LuSolver::new());
}
