//! Adjoint gradient of a probe position objective with respect to the illumination levels,
//! against central finite differences of converged equilibria.

mod common;

use lce_fem::model::ShellModel;
use rand::{Rng, SeedableRng};

fn strip(nx: usize, ny: usize, width: f64) -> ShellModel {
    common::clamped_strip((20.0, width), (nx, ny), (-0.05, 0.01), 10.0)
}

fn check(model: ShellModel) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.2..0.9))
        .collect();
    let c = common::adjoint_against_differences(&model, &illum, 12);
    let (worst, checked) = (c.worst, c.checked);
    eprintln!("adjoint vs FD: worst relative error {worst:e} over {checked} components");
    assert!(checked >= 5);
    assert!(worst < 1e-5, "{worst:e}");
}

#[test]
fn adjoint_gradient_matches_finite_differences_on_a_strip() {
    check(strip(12, 2, 3.0));
}

#[test]
fn adjoint_gradient_matches_finite_differences_on_a_wide_plate() {
    check(strip(6, 6, 20.0));
}
