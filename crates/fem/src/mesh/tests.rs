//! Unit tests of the mesh generators and queries.

use super::*;

#[test]
fn rectangle_counts_and_area() {
    let m = Mesh::rectangle(6.0, 2.0, 6, 2, CellKind::Tri);
    assert_eq!(m.n_nodes(), 21);
    assert_eq!(m.triangles.len(), 24);
    assert_eq!(m.n_cells(), 24);
    let a: f64 = m.cell_areas().iter().sum();
    assert!((a - 12.0).abs() < 1e-12);
    let q = Mesh::rectangle(6.0, 2.0, 6, 2, CellKind::Quad);
    assert_eq!(q.n_cells(), 12);
    assert_eq!(q.triangles.len(), 24);
    let c = q.cell_centroids();
    assert!((c[0][0] - 0.5).abs() < 1e-14 && (c[0][1] - 0.5).abs() < 1e-14);
    assert_eq!(m.node_sets["x_max"], vec![6, 13, 20]);
    assert_eq!(m.boundary_edges().len(), 16);
    // counter-clockwise: positive signed area
    for t in &m.triangles {
        let (a, b, c) = (m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
        let s = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        assert!(s > 0.0);
    }
}

#[test]
fn slit_annulus_has_coincident_distinct_edges() {
    let m = Mesh::annulus(6.0, 10.0, 360.0, 2, 8, CellKind::Tri);
    let a = &m.node_sets["theta_min"];
    let b = &m.node_sets["theta_max"];
    for (&i, &j) in a.iter().zip(b) {
        assert_ne!(i, j);
        assert!(dist(&m.nodes[i], &m.nodes[j]) < 1e-12);
    }
    let p = m.nearest_node([10.0, 0.0, 0.0], Some("theta_max")).unwrap();
    assert_eq!(p.node, *b.last().unwrap());
    let area: f64 = m.cell_areas().iter().sum();
    // polygonal approximation of the annulus area π(Ro² - Ri²), 8 sides
    let exact = 0.5 * 8.0 * (std::f64::consts::PI / 4.0).sin() * (100.0 - 36.0);
    assert!((area - exact).abs() < 1e-10);
}

#[test]
fn mesh_from_parts_with_sets() {
    // a unit square as one quad cell of two triangles, and a triangle cell beside it
    let nodes = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [2.0, 0.0, 0.0],
    ];
    let triangles = vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]];
    let cells = vec![vec![0, 1, 2, 3], vec![1, 4, 2]];
    let node_sets = NamedSets::from([("left".to_string(), vec![0, 3])]);
    let element_sets = NamedSets::from([("wing".to_string(), vec![1])]);
    let parts = |owners: Vec<usize>, sets: NamedSets| {
        Mesh::new(
            nodes.clone(),
            triangles.clone(),
            owners,
            cells.clone(),
            node_sets.clone(),
            sets,
        )
    };
    let m = parts(vec![0, 0, 1], element_sets.clone()).unwrap();
    assert_eq!(m.n_cells(), 2);
    assert_eq!(m.node_sets["left"], vec![0, 3]);
    assert_eq!(m.element_sets["wing"], vec![1]);
    assert!((m.element_size - 2f64.sqrt()).abs() < 1e-15);
    assert!((m.cell_areas()[0] - 1.0).abs() < 1e-15);
    assert_eq!(
        m.nearest_node([0.1, 0.9, 0.0], Some("left")).unwrap().node,
        3
    );
    assert_eq!(
        parts(vec![0, 0], element_sets.clone()).unwrap_err(),
        MeshError::OwnerCount {
            triangles: 3,
            owners: 2
        }
    );
    assert_eq!(
        parts(vec![0, 0, 0], element_sets.clone()).unwrap_err(),
        MeshError::EmptyCell { cell: 1 }
    );
    let bad_set = NamedSets::from([("wing".to_string(), vec![2])]);
    let err = parts(vec![0, 0, 1], bad_set).unwrap_err();
    assert_eq!(
        err.to_string(),
        "element set 'wing' refers to cell 2, but the mesh has 2 cells"
    );
    let err = Mesh::new(
        nodes.clone(),
        vec![[0, 1, 5]],
        vec![0],
        vec![vec![0, 1, 2]],
        NamedSets::new(),
        NamedSets::new(),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "triangle 0 refers to node 5, but the mesh has 5 nodes"
    );
}

/// Unit normal of triangle t, (b − a) × (c − a) normalised.
fn normal(m: &Mesh, t: &[usize; 3]) -> [f64; 3] {
    let [a, b, c] = t.map(|n| m.nodes[n]);
    let w = triangle_cross(&a, &b, &c);
    let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    w.map(|x| x / n)
}

fn centroid(m: &Mesh, t: &[usize; 3]) -> [f64; 3] {
    let p = t.map(|n| m.nodes[n]);
    std::array::from_fn(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0)
}

/// Total length of the boundary edges.
fn boundary_length(m: &Mesh) -> f64 {
    m.boundary_edges()
        .iter()
        .map(|e| dist(&m.nodes[e[0]], &m.nodes[e[1]]))
        .sum()
}

#[test]
fn open_cylinder_panel() {
    let (r, l) = (4.0, 10.0);
    let m = Mesh::cylinder(r, l, 90.0, 5, 6, CellKind::Tri).unwrap();
    assert_eq!(m.n_nodes(), 7 * 6);
    assert_eq!(m.triangles.len(), 60);
    // outward normals: along the radius of the centroid
    for t in &m.triangles {
        let (n, c) = (normal(&m, t), centroid(&m, t));
        let radial = (n[0] * c[0] + n[1] * c[1]) / c[0].hypot(c[1]);
        assert!(radial > 0.99 && n[2].abs() < 1e-12, "normal {n:?}");
    }
    // the facets' area: 6 chords 2R sin(7.5°) by L
    let chord = 2.0 * r * 7.5f64.to_radians().sin();
    let area: f64 = m.cell_areas().iter().sum();
    assert!((area - 6.0 * chord * l).abs() < 1e-11);
    assert_eq!(m.element_size, 2.0);
    for &n in &m.node_sets["theta_min"] {
        assert_eq!(m.nodes[n][1], 0.0);
    }
    // θ = 90° exactly on the yz plane
    for &n in &m.node_sets["theta_max"] {
        assert_eq!(m.nodes[n][0], 0.0);
        assert_eq!(m.nodes[n][1], r);
    }
    for (k, &n) in m.node_sets["z_max"].iter().enumerate() {
        assert_eq!(m.nodes[n][2], l);
        assert_eq!(n, m.node_sets["z_max"][0] + k);
    }
    let q = Mesh::cylinder(r, l, 90.0, 5, 6, CellKind::Quad).unwrap();
    assert_eq!((q.n_cells(), q.triangles.len()), (30, 60));
}

#[test]
fn closed_cylinder_shares_its_seam() {
    let m = Mesh::cylinder(2.0, 3.0, 360.0, 4, 8, CellKind::Tri).unwrap();
    assert_eq!(m.n_nodes(), 8 * 5);
    assert!(!m.node_sets.contains_key("theta_min") && !m.node_sets.contains_key("theta_max"));
    let ring = &m.node_sets["z_min"];
    assert_eq!(ring.len(), 9);
    assert_eq!(ring[0], ring[8]);
    // only the two end rings are boundary: 8 edges each
    assert_eq!(m.boundary_edges().len(), 16);
    for t in &m.triangles {
        let (n, c) = (normal(&m, t), centroid(&m, t));
        assert!(n[0] * c[0] + n[1] * c[1] > 0.0);
    }
    // a ring's edge load is spread over all 8 segments: equal shares
    let loads = crate::model::edge_loads(
        &m,
        ring,
        nalgebra::Vector3::new(0.0, 0.0, 8.0),
        nalgebra::Vector3::zeros(),
    );
    let mut per_node = vec![0.0; m.n_nodes()];
    for l in &loads {
        per_node[l.node] += l.force[2];
    }
    for &n in &ring[..8] {
        assert!((per_node[n] - 1.0).abs() < 1e-14);
    }
}

#[test]
fn hemisphere_quadrant() {
    let r = 10.0;
    let m = Mesh::hemisphere(r, 18.0, 90.0, 8, 8, CellKind::Quad).unwrap();
    assert_eq!(m.n_nodes(), 81);
    assert_eq!(m.n_cells(), 64);
    for t in &m.triangles {
        let (n, c) = (normal(&m, t), centroid(&m, t));
        let len = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        assert!((n[0] * c[0] + n[1] * c[1] + n[2] * c[2]) / len > 0.99);
    }
    for p in &m.nodes {
        assert!(((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - r).abs() < 1e-12);
    }
    for &n in &m.node_sets["equator"] {
        assert_eq!(m.nodes[n][2], 0.0);
    }
    for &n in &m.node_sets["hole"] {
        assert!((m.nodes[n][2] - r * 18f64.to_radians().cos()).abs() < 1e-12);
    }
    for &n in &m.node_sets["phi_min"] {
        assert_eq!(m.nodes[n][1], 0.0);
    }
    for &n in &m.node_sets["phi_max"] {
        assert_eq!(m.nodes[n][0], 0.0);
    }
    // the load points of a quadrant model: on the equator at φ = 0 and φ = 90°
    let a = m.nearest_node([r, 0.0, 0.0], Some("equator")).unwrap();
    let b = m.nearest_node([0.0, r, 0.0], Some("equator")).unwrap();
    assert!(a.distance < 1e-15 && b.distance < 1e-15);
    // the facets' area approaches the zone's 2πR² cos(18°)/4 from below
    let area: f64 = m.cell_areas().iter().sum();
    let fine: f64 = Mesh::hemisphere(r, 18.0, 90.0, 32, 32, CellKind::Tri)
        .unwrap()
        .cell_areas()
        .iter()
        .sum();
    let exact = 0.5 * std::f64::consts::PI * r * r * 18f64.to_radians().cos();
    assert!(area < fine && fine < exact && exact - fine < 2e-3 * exact);
}

#[test]
fn whole_hemisphere_shares_its_seam() {
    let m = Mesh::hemisphere(1.0, 30.0, 360.0, 3, 12, CellKind::Tri).unwrap();
    assert_eq!(m.n_nodes(), 4 * 12);
    assert_eq!(m.boundary_edges().len(), 24);
    assert_eq!(m.node_sets.len(), 2);
    assert_eq!(m.node_sets["equator"].len(), 13);
}

#[test]
fn generator_parameters_are_checked() {
    let err = Mesh::cylinder(1.0, 1.0, 400.0, 2, 2, CellKind::Tri).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the cylinder's angle must be in (0, 360] degrees (got 400)"
    );
    assert!(Mesh::cylinder(1.0, 1.0, 360.0, 2, 2, CellKind::Tri).is_err());
    assert!(Mesh::cylinder(-1.0, 1.0, 90.0, 2, 2, CellKind::Tri).is_err());
    assert!(Mesh::hemisphere(1.0, 0.0, 90.0, 2, 2, CellKind::Tri).is_err());
    assert!(Mesh::hemisphere(1.0, 18.0, 90.0, 0, 2, CellKind::Tri).is_err());
    let spec = HoneycombSpec {
        length: 66.0,
        width: 14.0,
        wall: 5.0,
        cells: HoneycombCells::Counts {
            along: 13,
            across: 3,
        },
        layers: 1,
    };
    assert!(matches!(
        Mesh::honeycomb(&spec),
        Err(MeshError::Parameter { .. })
    ));
}

/// The honeycomb of the strips of 66 × 14 with walls of 1.
fn strip(cells: HoneycombCells, layers: usize) -> Mesh {
    Mesh::honeycomb(&HoneycombSpec {
        length: 66.0,
        width: 14.0,
        wall: 1.0,
        cells,
        layers,
    })
    .unwrap()
}

#[test]
fn honeycomb_is_a_conforming_mesh_of_the_walls() {
    let sqrt3 = 3f64.sqrt();
    for (along, across, holes) in [(10, 2, 19), (13, 3, 38), (8, 4, 30), (12, 2, 23)] {
        for layers in [1, 2] {
            let m = strip(HoneycombCells::Counts { along, across }, layers);
            // the pitch the counts allow, as the layout computes it
            let p = ((66.0 - 1.0) / along as f64)
                .min((12.0 + 2.0 / sqrt3) / ((across - 1) as f64 * 0.5 * sqrt3 + 2.0 / sqrt3));
            let apothem = 0.5 * (p - 1.0);
            let hole_area = 2.0 * sqrt3 * apothem * apothem;
            let side = 2.0 * apothem / sqrt3;
            let area: f64 = m.cell_areas().iter().sum();
            assert!(
                (area - (66.0 * 14.0 - holes as f64 * hole_area)).abs() < 1e-9,
                "{along} x {across}: area {area}"
            );
            // no hanging nodes: the boundary is the rectangle's and the holes' only
            let expect = 2.0 * (66.0 + 14.0) + holes as f64 * 6.0 * side;
            assert!((boundary_length(&m) - expect).abs() < 1e-9);
            let mut min_angle = f64::INFINITY;
            for t in &m.triangles {
                let [a, b, c] = t.map(|n| m.nodes[n]);
                let s = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
                assert!(s > 0.0, "counter-clockwise");
                for k in 0..3 {
                    let [p, q, r] = [t[k], t[(k + 1) % 3], t[(k + 2) % 3]].map(|n| m.nodes[n]);
                    let (u, v) = ([q[0] - p[0], q[1] - p[1]], [r[0] - p[0], r[1] - p[1]]);
                    let cos = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
                    min_angle = min_angle.min(cos.acos().to_degrees());
                }
            }
            eprintln!(
                "{along} x {across}, {layers} layers: {} triangles, smallest angle {min_angle:.1}°",
                m.triangles.len()
            );
            assert!(
                min_angle > 5.0,
                "{along} x {across}: smallest angle {min_angle}°"
            );
            let (walls, solid) = (&m.element_sets["walls"], &m.element_sets["solid"]);
            assert_eq!(walls.len() + solid.len(), m.n_cells());
            wall_sets_lie_on_their_sides(&m, across);
            for (set, axis, value) in [
                ("x_min", 0, 0.0),
                ("x_max", 0, 66.0),
                ("y_min", 1, 0.0),
                ("y_max", 1, 14.0),
            ] {
                let nodes = &m.node_sets[set];
                assert!(nodes.len() >= 2);
                let along = 1 - axis;
                for w in nodes.windows(2) {
                    assert!(m.nodes[w[0]][along] < m.nodes[w[1]][along]);
                }
                for &n in nodes {
                    assert_eq!(m.nodes[n][axis], value);
                }
            }
        }
    }
}

/// The rows and ends of `Mesh::honeycomb`'s wall sets: subsets of `walls`, disjoint in
/// pairs, on their side of the arm's middle (mean centroid), and with two rows the top and
/// bottom rows are all the walls.
fn wall_sets_lie_on_their_sides(m: &Mesh, across: usize) {
    let centroids = m.cell_centroids();
    let walls: std::collections::BTreeSet<usize> =
        m.element_sets["walls"].iter().copied().collect();
    let set = |name: &str| -> std::collections::BTreeSet<usize> {
        let s: std::collections::BTreeSet<usize> = m.element_sets[name].iter().copied().collect();
        assert!(!s.is_empty() && s.is_subset(&walls), "{name}");
        s
    };
    let mean = |s: &std::collections::BTreeSet<usize>, axis: usize| {
        s.iter().map(|&c| centroids[c][axis]).sum::<f64>() / s.len() as f64
    };
    let (top, bottom) = (set("walls_top"), set("walls_bottom"));
    let (left, right) = (set("walls_x_min"), set("walls_x_max"));
    assert!(top.is_disjoint(&bottom) && left.is_disjoint(&right));
    assert!(mean(&top, 1) > 7.0 && mean(&bottom, 1) < 7.0);
    assert!(mean(&left, 0) < 33.0 && mean(&right, 0) > 33.0);
    if across == 2 {
        assert_eq!(
            top.union(&bottom)
                .copied()
                .collect::<std::collections::BTreeSet<_>>(),
            walls
        );
    }
}

#[test]
fn honeycomb_of_a_given_pitch_fits_as_many_cells_as_room_allows() {
    // pitch 5, walls 1: 13 along ((66 − 1)/5), and rows while
    // 2 (5 − 1)/√3 + (r − 1)(√3/2) 5 ≤ 14 − 2, so r = 2: 13 + 12 holes of side 4/√3
    let m = strip(HoneycombCells::Pitch(5.0), 1);
    let side = 4.0 / 3f64.sqrt();
    let holes = (boundary_length(&m) - 2.0 * (66.0 + 14.0)) / (6.0 * side);
    assert!((holes - 25.0).abs() < 1e-9, "{holes} holes");
}

/// The print directions of `Mesh::honeycomb_with_directors`: each wall triangle's is the unit
/// vector along the side of its hole in its angular sector about the hole's centre (the
/// side between the corners at 30° + 60° k and 30° + 60° (k + 1), direction 150° + 60° k),
/// every edge of it on its hole's outline is parallel to it, and the solid cells have none.
#[test]
fn honeycomb_wall_triangles_point_along_their_walls() {
    for (along, across, layers) in [(12, 3, 1), (10, 2, 2)] {
        let spec = HoneycombSpec {
            length: 66.0,
            width: 14.0,
            wall: 0.8,
            cells: HoneycombCells::Counts { along, across },
            layers,
        };
        let (m, directors) = Mesh::honeycomb_with_directors(&spec).unwrap();
        let plain = Mesh::honeycomb(&spec).unwrap();
        assert_eq!((&m.nodes, &m.triangles), (&plain.nodes, &plain.triangles));
        assert_eq!(directors.len(), m.n_cells());
        let (centres, rho) = spec.holes().unwrap();
        let centroids = m.cell_centroids();
        let on_hole = |p: [f64; 3]| {
            centres.iter().any(|c| {
                let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                // on the hexagon of circumradius ρ (corners at 30° + 60° k): its apothem
                // along the side's normal at 60° k
                (0..6).any(|k| {
                    let a = (60.0 * k as f64).to_radians();
                    (dx * a.cos() + dy * a.sin() - 0.5 * 3f64.sqrt() * rho).abs() < 1e-9
                }) && dx.hypot(dy) <= rho + 1e-9
            })
        };
        for &c in &m.element_sets["solid"] {
            assert_eq!(directors[c], None);
        }
        let mut edges_checked = 0;
        for &c in &m.element_sets["walls"] {
            let d = directors[c].expect("a wall triangle has a direction");
            assert!((d[0].hypot(d[1]) - 1.0).abs() < 1e-14);
            let g = centroids[c];
            let hole = centres
                .iter()
                .min_by(|a, b| {
                    let da = (g[0] - a[0]).hypot(g[1] - a[1]);
                    da.total_cmp(&(g[0] - b[0]).hypot(g[1] - b[1]))
                })
                .unwrap();
            let theta = (g[1] - hole[1]).atan2(g[0] - hole[0]).to_degrees();
            let k = ((theta - 30.0) / 60.0).floor();
            let side = (150.0 + 60.0 * k).to_radians();
            let cross = d[0] * side.sin() - d[1] * side.cos();
            assert!(
                cross.abs() < 1e-12,
                "cell {c}: {d:?} against {}°",
                150.0 + 60.0 * k
            );
            let t = m.triangles[c];
            for e in 0..3 {
                let (p, q) = (m.nodes[t[e]], m.nodes[t[(e + 1) % 3]]);
                if on_hole(p) && on_hole(q) {
                    let (ex, ey) = (q[0] - p[0], q[1] - p[1]);
                    assert!(
                        (d[0] * ey - d[1] * ex).abs() < 1e-9 * ex.hypot(ey),
                        "cell {c}"
                    );
                    edges_checked += 1;
                }
            }
        }
        // each edge of the holes' outlines is a side of one wall triangle
        let hole_edges = m
            .boundary_edges()
            .iter()
            .filter(|e| on_hole(m.nodes[e[0]]) && on_hole(m.nodes[e[1]]))
            .count();
        assert!(hole_edges > 0);
        assert_eq!(edges_checked, hole_edges);
    }
}
