//! Strain sources that are not linear in their field value: the elements evaluate their eigen
//! load at every actuation scale (`lce_fem::eigen::EigenLoad::Evaluated`), and the element
//! response, the assembly and the adjoint sensitivity go through the source's resultants and
//! their derivative.

mod common;

use std::sync::Arc;

use lce_fem::assembly::Assembler;
use lce_fem::eigen::EigenLoad;
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::section::{
    Actuation, EigenResultants, ElementAxes, Material, PenetrationProfile, PlaneStressSection,
    SectionLaw, StrainSource,
};
use lce_fem::sensitivity::illumination_gradient;
use lce_fem::solver::{SolveStatus, Start};
use rand::{Rng, SeedableRng};

const LIGHT: Actuation = Actuation {
    strain_parallel: -0.05,
    strain_perpendicular: 0.01,
    profile: PenetrationProfile::Exponential {
        penetration_depth: 0.1,
    },
};

/// The light's resultants, declared nonlinear: the elements take the evaluated path.
#[derive(Debug)]
struct Evaluated(Actuation);

impl StrainSource for Evaluated {
    fn resultants(&self, section: &dyn SectionLaw, axes: &ElementAxes, s: f64) -> EigenResultants {
        self.0.resultants(section, axes, s)
    }
    fn resultants_derivative(
        &self,
        section: &dyn SectionLaw,
        axes: &ElementAxes,
        s: f64,
    ) -> EigenResultants {
        self.0.resultants_derivative(section, axes, s)
    }
    fn is_linear(&self) -> bool {
        false
    }
}

/// A source quadratic in its field value: ε*(s) = s² ε*_light(1), so N*(s) = s² N*(1) and
/// the energy constant s⁴ U*(1).
#[derive(Debug)]
struct Quadratic(Actuation);

impl StrainSource for Quadratic {
    fn resultants(&self, section: &dyn SectionLaw, axes: &ElementAxes, s: f64) -> EigenResultants {
        self.0.resultants(section, axes, s * s)
    }
    fn resultants_derivative(
        &self,
        section: &dyn SectionLaw,
        axes: &ElementAxes,
        s: f64,
    ) -> EigenResultants {
        let unit = self.0.resultants(section, axes, 1.0);
        EigenResultants {
            membrane: unit.membrane * (2.0 * s),
            bending: unit.bending * (2.0 * s),
            energy_density: unit.energy_density * (4.0 * s * s * s),
        }
    }
    fn is_linear(&self) -> bool {
        false
    }
}

fn strip(source: Arc<dyn StrainSource>, nx: usize, ny: usize) -> ShellModel {
    let mesh = Mesh::rectangle(20.0, 3.0, nx, ny, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.node_sets["x_min"].clone(),
        kind: SupportKind::Clamped,
    };
    let section = PlaneStressSection {
        material: Material {
            young: 1.0,
            poisson: 0.3,
        },
        thickness: 1.0,
    };
    ShellModel::with_physics(mesh, Arc::new(section), source, 10.0, &[clamp], &[]).unwrap()
}

#[test]
fn evaluated_light_matches_the_linear_light() {
    let linear = strip(Arc::new(LIGHT), 8, 2);
    let evaluated = strip(Arc::new(Evaluated(LIGHT)), 8, 2);
    assert!(matches!(linear.elements[0].eigen, EigenLoad::Linear { .. }));
    assert!(matches!(
        evaluated.elements[0].eigen,
        EigenLoad::Evaluated(_)
    ));
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let illum: Vec<f64> = (0..linear.n_cells())
        .map(|_| rng.random_range(0.0..1.0))
        .collect();
    // a deformed state: the linear model's equilibrium
    let mut newton = EquilibriumSolver::new(&linear, common::adjoint_settings()).unwrap();
    let eq = newton
        .solve(&linear, &illum, Start::Cold, &mut |_| {})
        .unwrap();
    assert_eq!(eq.status, SolveStatus::Converged);
    let scales = linear.element_scales(&illum, 0.7);
    let mut a = Assembler::new(&linear);
    let mut b = Assembler::new(&evaluated);
    let ea = a.evaluate(&linear, &eq.state, &scales, 0.7, true);
    let eb = b.evaluate(&evaluated, &eq.state, &scales, 0.7, true);
    let scale = ea.element_force_norm;
    let diff = ea
        .residual
        .iter()
        .zip(&eb.residual)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-14 * scale, "residuals differ by {diff:e}");
    assert!((ea.energy - eb.energy).abs() < 1e-13 * ea.energy.abs());
    let ka = a.tangent_upper();
    let kb = b.tangent_upper();
    let kmax = ka.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (x, y) in ka.val().iter().zip(kb.val()) {
        assert!((x - y).abs() < 1e-13 * kmax);
    }
    // and the unit derivative of the light is the same on both paths
    let reference = ShellState::reference(&linear.mesh);
    let x = [0, 1, 2].map(|k| reference.positions[linear.elements[3].nodes[k]]);
    let r = [0, 1, 2].map(|k| reference.rotations[linear.elements[3].nodes[k]]);
    let da = linear.elements[3].actuation_derivative(&x, &r, 0.4);
    let db = evaluated.elements[3].actuation_derivative(&x, &r, 0.4);
    assert!((da - db).norm() < 1e-14 * da.norm());
}

#[test]
fn adjoint_gradient_of_a_quadratic_source_matches_finite_differences() {
    let model = strip(Arc::new(Quadratic(LIGHT)), 8, 2);
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.3..1.0))
        .collect();
    let mut c = common::adjoint_against_differences(&model, &illum, 8);
    let (worst, checked) = (c.worst, c.checked);
    eprintln!("adjoint vs FD (quadratic source): worst relative error {worst:e} over {checked}");
    assert!(checked >= 5);
    assert!(worst < 1e-5, "{worst:e}");
    let (grad, gmax) = (
        &c.gradient,
        c.gradient.iter().fold(0.0f64, |m, v| m.max(v.abs())),
    );
    // the gradient is not that of the light: the derivative is 2 I times the light's
    let light = strip(Arc::new(LIGHT), 8, 2);
    let grad_light = illumination_gradient(
        &light,
        &c.state,
        &mut c.solver.newton.linear,
        &illum,
        1.0,
        &c.dj_du,
    )
    .unwrap();
    for ((q, l), i) in grad.iter().zip(&grad_light).zip(&illum) {
        assert!((q - 2.0 * i * l).abs() <= 1e-12 * gmax);
    }
}
