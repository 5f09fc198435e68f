//! The flat views of the pattern pictures (docs/design-files.md, "Output (`render`)"): a
//! closed band unrolls to 2πR × L with every cell its own width (none drawn across the
//! seam), a hemisphere's azimuthal map puts the hole at R ψ0 and the equator at R π/2, and
//! the mean-normal view of a flat mesh is its plan, of a tilted one its true shape.

use std::f64::consts::PI;

use lce_fem::mesh::{CellKind, Mesh};
use lce_pictures::{plan_polygons, view_polygons, PlanView};

fn extent(poly: &[[f64; 2]], k: usize) -> f64 {
    let lo = poly.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
    let hi = poly.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
    hi - lo
}

#[test]
fn a_closed_band_unrolls_to_its_arc_length_without_cells_across_the_seam() {
    let (r, l, n) = (5.0, 10.0, 16);
    let mesh = Mesh::cylinder(r, l, 360.0, 4, n, CellKind::Quad).unwrap();
    let (polys, bounds) = view_polygons(&mesh, PlanView::UnrolledCylinder { radius: r });
    assert_eq!(polys.len(), mesh.n_cells());
    let width = 2.0 * PI * r / n as f64;
    for p in &polys {
        assert!(
            (extent(p, 0) - width).abs() < 1e-12,
            "a cell {} wide",
            extent(p, 0)
        );
        assert!((extent(p, 1) - l / 4.0).abs() < 1e-12);
    }
    let want = [0.0, 0.0, 2.0 * PI * r, l];
    for (b, w) in bounds.iter().zip(want) {
        assert!((b - w).abs() < 1e-12, "bounds {bounds:?}");
    }
    // the cells tile the strip: their areas add up to 2πR L
    let area: f64 = polys
        .iter()
        .map(|p| {
            let n = p.len();
            0.5 * (0..n)
                .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
                .sum::<f64>()
        })
        .sum();
    assert!((area - 2.0 * PI * r * l).abs() < 1e-9, "area {area}");
}

#[test]
fn the_hemispheres_azimuthal_map_keeps_meridian_lengths() {
    let (r, hole) = (10.0, 18.0f64);
    let mesh = Mesh::hemisphere(r, hole, 90.0, 6, 8, CellKind::Tri).unwrap();
    let (polys, _) = view_polygons(&mesh, PlanView::Azimuthal { radius: r });
    let radius = |p: &[f64; 2]| p[0].hypot(p[1]);
    let all: Vec<f64> = polys.iter().flatten().map(radius).collect();
    let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!((lo - r * hole.to_radians()).abs() < 1e-9, "hole at {lo}");
    assert!((hi - r * PI / 2.0).abs() < 1e-9, "equator at {hi}");
    // a quadrant: every point in the first quadrant of the map
    assert!(polys.iter().flatten().all(|p| p[0] > -1e-9 && p[1] > -1e-9));
}

#[test]
fn the_mean_normal_view_is_the_plan_of_a_flat_mesh_and_the_true_shape_of_a_tilted_one() {
    let flat = Mesh::rectangle(6.0, 2.0, 6, 2, CellKind::Tri);
    assert_eq!(
        view_polygons(&flat, PlanView::MeanNormal),
        plan_polygons(&flat)
    );
    // the rectangle tilted by 60° about the x axis: seen along its normal it is 6 × 2 again
    let (c, s) = (60f64.to_radians().cos(), 60f64.to_radians().sin());
    let mut tilted = flat.clone();
    for p in &mut tilted.nodes {
        *p = [p[0], c * p[1], s * p[1]];
    }
    let (_, b) = view_polygons(&tilted, PlanView::MeanNormal);
    assert!(
        (b[2] - b[0] - 6.0).abs() < 1e-12 && (b[3] - b[1] - 2.0).abs() < 1e-12,
        "{b:?}"
    );
    // while its plan is foreshortened to 6 × 1
    let (_, p) = plan_polygons(&tilted);
    assert!((p[3] - p[1] - 1.0).abs() < 1e-12);
}

/// Twice the signed area of a polygon.
fn area2(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
        .sum()
}

#[test]
fn a_closed_gmsh_band_is_unrolled_about_its_fitted_axis() {
    // designs/meshes/cylinder-band.geo: radius 5 about the z axis, z from 0 to 2, outward
    // normals; its cell normals cancel, so the mean-normal view finds the band
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/meshes/cylinder-band.msh"
    );
    let mesh = lce_gmsh::read_msh(file).unwrap().mesh;
    let band = lce_pictures::closed_band(&mesh).expect("a band");
    let (r, h) = (5.0, 2.0);
    // the axis is that of the facets' normals, which the warp of the quads tilts by 2e-6
    // rad here: the circle fitted to the nodes projected along it is short by 2e-9, the
    // heights of an edge vary by R × 2e-6, the seam moves by as much
    assert!((band.radius - r).abs() < 1e-8 * r, "radius {}", band.radius);
    assert!(band.axis[2] > 1.0 - 1e-8, "axis {:?}", band.axis);
    assert!(band.centre[0].abs() < 1e-4 * r && band.centre[1].abs() < 1e-4 * r);
    assert!(band.e1[0] > 1.0 - 1e-8, "θ = 0 on the x axis");
    let (polys, b) = view_polygons(&mesh, PlanView::MeanNormal);
    // the structured cylinder's view of the same nodes: the two unrollings agree
    let (_, c) = view_polygons(
        &mesh,
        PlanView::UnrolledCylinder {
            radius: band.radius,
        },
    );
    assert!(
        b.iter().zip(c).all(|(x, y)| (x - y).abs() < 1e-4 * r),
        "{b:?} {c:?}"
    );
    // 2πR wide and h high (the nodes of the seam lie at θ = 0, so no cell sticks out)
    assert!((b[2] - b[0] - 2.0 * PI * r).abs() < 1e-6 * r, "{b:?}");
    assert!((b[3] - b[1] - h).abs() < 1e-4 * r, "{b:?}");
    // not degenerate: every cell keeps an area, seen from outside (counter-clockwise, as
    // the outward normals), and the cells tile the unrolled band 2πR × h without gaps or
    // overlaps, up to the tilt of the axis
    assert!(polys.iter().all(|p| area2(p) > 0.0));
    let area = 0.5 * polys.iter().map(|p| area2(p)).sum::<f64>();
    assert!(
        (area / (2.0 * PI * r * h) - 1.0).abs() < 1e-6,
        "area {area}"
    );
    // the band seen from inside (its normals reversed) is the mirror image
    let mut inward = mesh.clone();
    for c in &mut inward.cells {
        c.reverse();
    }
    let inside = lce_pictures::closed_band(&inward).expect("a band");
    assert!((inside.e2[1] + 1.0).abs() < 1e-12, "{:?}", inside.e2);
    // a flat mesh is no band
    assert!(lce_pictures::closed_band(&Mesh::rectangle(6.0, 2.0, 6, 2, CellKind::Tri)).is_none());
}
