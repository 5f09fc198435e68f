//! What the self-shadowing of a directional light costs (docs/theory.md §14, "Light from a
//! direction"): the wall time of the visibility of every cell and of the exposure
//! max(0, −n·l) v of a closed band.
//!
//! Run: `cargo run --release -p lce-fem --example bench_shadow -- [N_CIRC N_AXIAL] [REPEATS]`
//! (default 200 × 50 = 10⁴ quadrilateral cells, 2 × 10⁴ triangles, 20 repeats).
//!
//! The band has radius 5 and length 10 about z, lit along −x (from +x). Printed: the cells, the
//! cells shadowed (the far half), and the medians over the repeats of the time of
//! `shadow::visible_cells` (grid, centroids and one ray per cell) and of
//! `DirectionalLight::exposure` (rays only for the cells facing the light).

use std::time::Instant;

use lce_fem::dynamics::shadow::visible_cells;
use lce_fem::dynamics::DirectionalLight;
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState};
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::Vector3;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("arguments: [N_CIRC N_AXIAL] [REPEATS]"))
        .collect();
    let (n_circ, n_axial) = match args.as_slice() {
        [c, a, ..] => (*c, *a),
        _ => (200, 50),
    };
    let repeats = args.get(2).copied().unwrap_or(20);
    let mesh = Mesh::cylinder(5.0, 10.0, 360.0, n_axial, n_circ, CellKind::Quad).expect("band");
    let model = ShellModel::new(
        mesh,
        0.1,
        Material {
            young: 1.0,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel: -0.01,
            strain_perpendicular: 0.0,
            profile: PenetrationProfile::Uniform,
        },
        0.0,
        &[],
        &[],
    )
    .expect("model");
    let state = ShellState::reference(&model.mesh);
    let l = Vector3::new(-1.0, 0.0, 0.0);
    let light = DirectionalLight::new(l, Box::new(|_: f64| 1.0)).expect("light");
    let (mut visibility, mut exposure) = (Vec::new(), Vec::new());
    let mut dark = 0;
    for _ in 0..repeats {
        let start = Instant::now();
        let visible = visible_cells(&model.mesh, &state.positions, &l);
        visibility.push(start.elapsed().as_secs_f64());
        dark = visible.iter().filter(|v| !**v).count();
        let start = Instant::now();
        let levels = light.exposure(&model, &state.positions);
        exposure.push(start.elapsed().as_secs_f64());
        assert_eq!(levels.len(), model.n_cells());
    }
    println!(
        "band {n_circ} × {n_axial}: {} cells ({} triangles), {dark} shadowed; median of {repeats}: visibility {:.2} ms, exposure {:.2} ms",
        model.n_cells(),
        model.mesh.triangles.len(),
        1e3 * median(visibility),
        1e3 * median(exposure),
    );
}
