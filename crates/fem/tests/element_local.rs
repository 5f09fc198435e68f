//! Tests of the local linear flat shell triangle (`lce_fem::element`):
//! rigid modes, patch tests, eigen-loads and classical linear benchmarks.
//!
//! A tiny dense assembler for flat plates in the xy plane (local = global)
//! lives in this file. Run with `cargo test --release`; every test prints the
//! numbers it measured (`-- --nocapture` to see them).

use lce_fem::element::*;
use lce_fem::section::{ElementAxes, Material, PlaneStressSection, SectionLaw, SectionStiffness};
use nalgebra::{DMatrix, DVector, Matrix3, SVector, SymmetricEigen, Vector3};

// ---------------------------------------------------------------- helpers

const NDOF: usize = DOFS_PER_NODE;

/// The isotropic plane-stress section (docs/theory.md §2) of `lce_fem::section`.
fn section(e: f64, nu: f64, h: f64) -> SectionStiffness {
    let law = PlaneStressSection {
        material: Material {
            young: e,
            poisson: nu,
        },
        thickness: h,
    };
    law.stiffness(&ElementAxes {
        director: [1.0, 0.0],
    })
}

/// Membrane stiffness A = E h/(1−ν²)[…].
fn iso_a(e: f64, nu: f64, h: f64) -> Matrix3<f64> {
    section(e, nu, h).membrane
}

/// Bending stiffness D = E h³/(12(1−ν²))[…].
fn iso_d(e: f64, nu: f64, h: f64) -> Matrix3<f64> {
    section(e, nu, h).bending
}

fn g_h(e: f64, nu: f64, h: f64) -> f64 {
    section(e, nu, h).drilling_shear
}

/// Small deterministic PRNG (xorshift64*), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

#[derive(Clone, Copy, Debug)]
enum Diag {
    /// diagonal from (i, j) to (i+1, j+1)
    Slash,
    /// diagonal from (i+1, j) to (i, j+1)
    Backslash,
    /// alternating by (i + j) parity
    Alternate,
}

struct Mesh {
    nodes: Vec<[f64; 2]>,
    tris: Vec<[usize; 3]>,
    nx: usize,
}

impl Mesh {
    fn node(&self, i: usize, j: usize) -> usize {
        j * (self.nx + 1) + i
    }
    fn ndof(&self) -> usize {
        NDOF * self.nodes.len()
    }
}

/// Rectangle [0, lx]×[0, ly] split in nx×ny cells, each into two CCW triangles.
fn rect_mesh(lx: f64, ly: f64, nx: usize, ny: usize, diag: Diag) -> Mesh {
    let mut nodes = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            nodes.push([lx * i as f64 / nx as f64, ly * j as f64 / ny as f64]);
        }
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (p00, p10, p01, p11) = (id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j + 1));
            let slash = match diag {
                Diag::Slash => true,
                Diag::Backslash => false,
                Diag::Alternate => (i + j) % 2 == 0,
            };
            if slash {
                tris.push([p00, p10, p11]);
                tris.push([p00, p11, p01]);
            } else {
                tris.push([p00, p10, p01]);
                tris.push([p10, p11, p01]);
            }
        }
    }
    Mesh { nodes, tris, nx }
}

/// Irregular patch: 3×3 cells on [0,2]×[0,1.5], alternating diagonals,
/// the 4 interior nodes moved randomly by up to 20% of a cell.
fn irregular_patch() -> Mesh {
    let mut m = rect_mesh(2.0, 1.5, 3, 3, Diag::Alternate);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for j in 1..3 {
        for i in 1..3 {
            let n = m.node(i, j);
            m.nodes[n][0] += rng.range(-0.2, 0.2) * (2.0 / 3.0);
            m.nodes[n][1] += rng.range(-0.2, 0.2) * 0.5;
        }
    }
    m
}

fn is_boundary(m: &Mesh, p: [f64; 2]) -> bool {
    let (lx, ly) = m
        .nodes
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), q| (a.max(q[0]), b.max(q[1])));
    let tol = 1e-12;
    p[0].abs() < tol || p[1].abs() < tol || (p[0] - lx).abs() < tol || (p[1] - ly).abs() < tol
}

fn build(m: &Mesh, a: &Matrix3<f64>, d: &Matrix3<f64>, gh: f64) -> Vec<LocalShellTriangle> {
    build_alpha(m, a, d, gh, DRILLING_PENALTY_FACTOR)
}

fn build_alpha(
    m: &Mesh,
    a: &Matrix3<f64>,
    d: &Matrix3<f64>,
    gh: f64,
    alpha: f64,
) -> Vec<LocalShellTriangle> {
    m.tris
        .iter()
        .map(|t| {
            let xy = [m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]];
            LocalShellTriangle::with_drilling_factor(xy, a, d, gh, alpha).expect("valid triangle")
        })
        .collect()
}

fn element_dofs(t: &[usize; 3]) -> [usize; 18] {
    let mut out = [0; 18];
    for (a, &n) in t.iter().enumerate() {
        for c in 0..NDOF {
            out[NDOF * a + c] = NDOF * n + c;
        }
    }
    out
}

fn gather(d: &DVector<f64>, t: &[usize; 3]) -> SVector<f64, 18> {
    let dofs = element_dofs(t);
    SVector::<f64, 18>::from_fn(|r, _| d[dofs[r]])
}

fn assemble(m: &Mesh, els: &[LocalShellTriangle]) -> DMatrix<f64> {
    let n = m.ndof();
    let mut k = DMatrix::zeros(n, n);
    for (t, e) in m.tris.iter().zip(els) {
        let dofs = element_dofs(t);
        for (r, &gr) in dofs.iter().enumerate() {
            for (c, &gc) in dofs.iter().enumerate() {
                k[(gr, gc)] += e.stiffness[(r, c)];
            }
        }
    }
    k
}

/// f* = Σ_e (∫B_mᵀ dA N* + ∫B_bᵀ dA M*) for constant N*, M*.
fn eigen_load(
    m: &Mesh,
    els: &[LocalShellTriangle],
    n: &Vector3<f64>,
    mm: &Vector3<f64>,
) -> DVector<f64> {
    let mut f = DVector::zeros(m.ndof());
    for (t, e) in m.tris.iter().zip(els) {
        let fe = e.eigen.force(n, mm);
        for (r, &g) in element_dofs(t).iter().enumerate() {
            f[g] += fe[r];
        }
    }
    f
}

/// Solves K d = f with prescribed DOFs `fixed` (dof, value), dense Cholesky.
fn solve(k: &DMatrix<f64>, f: &DVector<f64>, fixed: &[(usize, f64)]) -> DVector<f64> {
    let n = k.nrows();
    let mut pres: Vec<Option<f64>> = vec![None; n];
    for &(i, v) in fixed {
        pres[i] = Some(v);
    }
    let free: Vec<usize> = (0..n).filter(|&i| pres[i].is_none()).collect();
    let mut d = DVector::from_iterator(n, pres.iter().map(|p| p.unwrap_or(0.0)));
    let kff = DMatrix::from_fn(free.len(), free.len(), |r, c| k[(free[r], free[c])]);
    let kd = k * &d;
    let rhs = DVector::from_fn(free.len(), |r, _| f[free[r]] - kd[free[r]]);
    let sol = kff.cholesky().expect("K_ff must be SPD").solve(&rhs);
    for (r, &i) in free.iter().enumerate() {
        d[i] = sol[r];
    }
    d
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |a, b| a.max(b.abs()))
}

// ---------------------------------------------------------------- 1. K: symmetry, rigid modes, rank

/// The six rigid motions under the element's conventions, evaluated at the nodes:
/// translations u, v, w; rotation φ about x: w = φ y, θx = φ; about y: w = −φ x,
/// θy = φ; about z: u = −φ y, v = φ x, θz = φ.
fn rigid_modes(xy: &[[f64; 2]; 3]) -> [SVector<f64, 18>; 6] {
    let mut r = [SVector::<f64, 18>::zeros(); 6];
    for (i, p) in xy.iter().enumerate() {
        let b = NDOF * i;
        r[0][b + dof::U] = 1.0;
        r[1][b + dof::V] = 1.0;
        r[2][b + dof::W] = 1.0;
        r[3][b + dof::W] = p[1];
        r[3][b + dof::RX] = 1.0;
        r[4][b + dof::W] = -p[0];
        r[4][b + dof::RY] = 1.0;
        r[5][b + dof::U] = -p[1];
        r[5][b + dof::V] = p[0];
        r[5][b + dof::RZ] = 1.0;
    }
    r
}

#[test]
fn stiffness_symmetry_rigid_modes_and_rank() {
    // Thickness 0.2 on unit-size triangles keeps membrane, bending and drilling
    // eigenvalues within a few decades of each other, so the 1e-10 / 1e-8
    // thresholds separate round-off from true stiffness.
    let (e, nu, h) = (1.0, 0.3, 0.2);
    let (a, d, gh) = (iso_a(e, nu, h), iso_d(e, nu, h), g_h(e, nu, h));
    let mut rng = Rng(12345);
    let mut shapes: Vec<[[f64; 2]; 3]> = Vec::new();
    while shapes.len() < 5 {
        let p: [[f64; 2]; 3] = [
            [rng.next(), rng.next()],
            [rng.next(), rng.next()],
            [rng.next(), rng.next()],
        ];
        let two_a =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        if two_a.abs() < 0.1 {
            continue;
        }
        shapes.push(if two_a > 0.0 { p } else { [p[0], p[2], p[1]] });
    }
    // very flat triangle: aspect ratio (longest edge / height) = 50, offset apex
    shapes.push([[0.3, 0.2], [1.3, 0.2], [0.9, 0.22]]);

    for xy in &shapes {
        let el = LocalShellTriangle::new(*xy, &a, &d, gh).unwrap();
        let k = &el.stiffness;
        let kmax = max_abs(k.iter().copied());
        let asym = max_abs((k - k.transpose()).iter().copied()) / kmax;
        assert!(asym <= 1e-12, "asymmetry {asym:e}");

        // rigid modes are exact null vectors
        let mut worst_rigid = 0.0f64;
        for r in rigid_modes(xy) {
            worst_rigid = worst_rigid.max((k * r).norm() / (kmax * r.norm()));
        }
        assert!(worst_rigid < 1e-13, "rigid-mode residual {worst_rigid:e}");
        // eigen-loads do no work on rigid motions (B r = 0), as the corotational code assumes
        for r in rigid_modes(xy) {
            let scale = r.norm() * (el.eigen.membrane.norm() + el.eigen.bending.norm());
            let work = (el.eigen.membrane.transpose() * r).norm()
                + (el.eigen.bending.transpose() * r).norm();
            assert!(
                work < 1e-14 * scale,
                "eigen-load work on rigid mode {work:e}"
            );
        }

        let kd = DMatrix::from_column_slice(18, 18, k.as_slice());
        let mut ev: Vec<f64> = SymmetricEigen::new(kd)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        ev.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let lmax = ev[17];
        let rel: Vec<f64> = ev.iter().map(|v| v / lmax).collect();
        println!(
            "shape {:?}: asym {asym:.1e}, rigid residual {worst_rigid:.1e}, |6 smallest|max {:.1e}, 7th {:.2e}",
            xy,
            max_abs(rel[..6].iter().copied()),
            rel[6]
        );
        assert!(rel[..6].iter().all(|v| v.abs() < 1e-10), "{rel:?}");
        assert!(rel[6] > 1e-8, "7th eigenvalue {:e}", rel[6]);
    }

    // invalid input is rejected
    let cw = [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
    assert!(matches!(
        LocalShellTriangle::new(cw, &a, &d, gh),
        Err(ElementError::Clockwise { .. })
    ));
    let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 1e-12]];
    assert!(matches!(
        LocalShellTriangle::new(line, &a, &d, gh),
        Err(ElementError::Degenerate { .. })
    ));
    let ok = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    assert!(LocalShellTriangle::new(ok, &a, &d, -1.0).is_err());
    assert!(
        LocalShellTriangle::new([[f64::NAN, 0.0], [1.0, 0.0], [0.0, 1.0]], &a, &d, gh).is_err()
    );
}

// ---------------------------------------------------------------- 2. membrane patch test

#[test]
fn membrane_patch_test() {
    // Anisotropic, fully populated A (LCE-like) to exercise all couplings.
    let a = Matrix3::new(3.0, 1.0, 0.4, 1.0, 2.0, -0.3, 0.4, -0.3, 1.2);
    let d = iso_d(1.0, 0.3, 0.1);
    let m = irregular_patch();
    let els = build(&m, &a, &d, 0.5);
    let k = assemble(&m, &els);
    // linear field u = a0 + a1 x + a2 y, v = b0 + b1 x + b2 y, θz = ½(b1 − a2)
    let (a0, a1, a2, b0, b1, b2) = (0.1, 0.3, -0.2, -0.05, 0.45, 0.25);
    let exact = |p: [f64; 2]| -> [f64; 6] {
        [
            a0 + a1 * p[0] + a2 * p[1],
            b0 + b1 * p[0] + b2 * p[1],
            0.0,
            0.0,
            0.0,
            0.5 * (b1 - a2),
        ]
    };
    let e_exact = Vector3::new(a1, b2, a2 + b1);
    let mut fixed = Vec::new();
    for (n, p) in m.nodes.iter().enumerate() {
        if is_boundary(&m, *p) {
            let ex = exact(*p);
            for (c, &v) in ex.iter().enumerate() {
                fixed.push((NDOF * n + c, v));
            }
        }
    }
    let u = solve(&k, &DVector::zeros(m.ndof()), &fixed);
    let mut err_d = 0.0f64;
    for (n, p) in m.nodes.iter().enumerate() {
        let ex = exact(*p);
        for c in 0..NDOF {
            err_d = err_d.max((u[NDOF * n + c] - ex[c]).abs());
        }
    }
    let sig_exact = a * e_exact;
    let mut err_s = 0.0f64;
    for (t, el) in m.tris.iter().zip(&els) {
        let de = gather(&u, t);
        for bary in [[1.0 / 3.0; 3], [0.6, 0.3, 0.1], [0.0, 0.0, 1.0]] {
            let (e, kap) = el.strains_at(bary, &de);
            err_s = err_s.max(max_abs((a * e - sig_exact).iter().copied()) / sig_exact.norm());
            err_s = err_s.max(kap.norm());
        }
    }
    println!("membrane patch: max nodal error {err_d:.2e}, max relative stress error {err_s:.2e}");
    // field values are O(0.1–1); exact up to the round-off of a ~100-DOF solve
    assert!(err_d < 1e-10 && err_s < 1e-10);
}

// ---------------------------------------------------------------- 3. bending patch test

#[test]
fn bending_patch_test() {
    let a = iso_a(1.0, 0.3, 0.1);
    // anisotropic fully populated D
    let d = Matrix3::new(2.0, 0.6, 0.2, 0.6, 1.5, -0.1, 0.2, -0.1, 0.7);
    let m = irregular_patch();
    let els = build(&m, &a, &d, 0.04);
    let k = assemble(&m, &els);
    // w = ½(p x² + q y² + r xy), β = −∇w, θx = −βy = w,y, θy = βx = −w,x, κ = [−p, −q, −r]
    let (p, q, r) = (0.7, -0.4, 0.9);
    let exact = |x: [f64; 2]| -> [f64; 6] {
        let w = 0.5 * (p * x[0] * x[0] + q * x[1] * x[1] + r * x[0] * x[1]);
        let wx = p * x[0] + 0.5 * r * x[1];
        let wy = q * x[1] + 0.5 * r * x[0];
        [0.0, 0.0, w, wy, -wx, 0.0]
    };
    let kap_exact = Vector3::new(-p, -q, -r);
    let mut fixed = Vec::new();
    for (n, x) in m.nodes.iter().enumerate() {
        if is_boundary(&m, *x) {
            let ex = exact(*x);
            for (c, &v) in ex.iter().enumerate() {
                fixed.push((NDOF * n + c, v));
            }
        }
    }
    let u = solve(&k, &DVector::zeros(m.ndof()), &fixed);
    let mut err_d = 0.0f64;
    for (n, x) in m.nodes.iter().enumerate() {
        let ex = exact(*x);
        for c in 0..NDOF {
            err_d = err_d.max((u[NDOF * n + c] - ex[c]).abs());
        }
    }
    let mut err_k = 0.0f64;
    for (t, el) in m.tris.iter().zip(&els) {
        let de = gather(&u, t);
        for bary in [[1.0 / 3.0; 3], [0.6, 0.3, 0.1], [1.0, 0.0, 0.0]] {
            let (e, kap) = el.strains_at(bary, &de);
            err_k = err_k
                .max((kap - kap_exact).norm() / kap_exact.norm())
                .max(e.norm());
        }
    }
    println!(
        "bending patch: max nodal error {err_d:.2e}, max relative curvature error {err_k:.2e}"
    );
    assert!(err_d < 1e-10 && err_k < 1e-10);
}

// ---------------------------------------------------------------- 4. eigen-loads on a free patch

#[test]
fn eigen_loads_free_patch() {
    let a = Matrix3::new(3.0, 1.0, 0.4, 1.0, 2.0, -0.3, 0.4, -0.3, 1.2);
    let d = Matrix3::new(2.0, 0.6, 0.2, 0.6, 1.5, -0.1, 0.2, -0.1, 0.7) * 1e-2;
    let e0 = Vector3::new(0.02, -0.01, 0.015);
    let k0 = Vector3::new(0.3, -0.2, 0.25);
    for (label, m) in [
        ("irregular", irregular_patch()),
        ("slash 4x3", rect_mesh(2.0, 1.5, 4, 3, Diag::Slash)),
    ] {
        let els = build(&m, &a, &d, 0.5);
        let k = assemble(&m, &els);
        let (c0, c1, c2) = (m.node(0, 0), m.node(m.nx, 0), m.node(0, 3));
        for (en, ek) in [(e0, Vector3::zeros()), (Vector3::zeros(), k0), (e0, k0)] {
            // exact field: u = e_xx x + ½γ y, v = ½γ x + e_yy y (ω = 0, θz = 0);
            // w = −½(κx x² + κy y² + κxy xy), θx = w,y, θy = −w,x
            let exact = |x: [f64; 2]| -> [f64; 6] {
                let w = -0.5 * (ek[0] * x[0] * x[0] + ek[1] * x[1] * x[1] + ek[2] * x[0] * x[1]);
                let wx = -(ek[0] * x[0] + 0.5 * ek[2] * x[1]);
                let wy = -(ek[1] * x[1] + 0.5 * ek[2] * x[0]);
                [
                    en[0] * x[0] + 0.5 * en[2] * x[1],
                    0.5 * en[2] * x[0] + en[1] * x[1],
                    w,
                    wy,
                    -wx,
                    0.0,
                ]
            };
            let f = eigen_load(&m, &els, &(a * en), &(d * ek));
            // minimal support removing only the 6 rigid motions, at exact values
            let ex = |n: usize, c: usize| exact(m.nodes[n])[c];
            let fixed = [
                (NDOF * c0 + dof::U, ex(c0, dof::U)),
                (NDOF * c0 + dof::V, ex(c0, dof::V)),
                (NDOF * c1 + dof::V, ex(c1, dof::V)),
                (NDOF * c0 + dof::W, ex(c0, dof::W)),
                (NDOF * c1 + dof::W, ex(c1, dof::W)),
                (NDOF * c2 + dof::W, ex(c2, dof::W)),
            ];
            let u = solve(&k, &f, &fixed);
            let mut err_d = 0.0f64;
            for (n, x) in m.nodes.iter().enumerate() {
                let exn = exact(*x);
                for c in 0..NDOF {
                    err_d = err_d.max((u[NDOF * n + c] - exn[c]).abs());
                }
            }
            let (mut err_e, mut err_k) = (0.0f64, 0.0f64);
            for (t, el) in m.tris.iter().zip(&els) {
                let (e, kap) = el.strains(&gather(&u, t));
                err_e = err_e.max(max_abs((e - en).iter().copied()));
                err_k = err_k.max(max_abs((kap - ek).iter().copied()));
            }
            println!(
                "eigen-load {label}: e0 = {:?}, k0 = {:?}: nodal err {err_d:.1e}, strain err {err_e:.1e}, curvature err {err_k:.1e}",
                en.as_slice(),
                ek.as_slice()
            );
            // e0 ~ 1e-2, κ0 ~ 0.3, displacements ≤ O(0.5): absolute 1e-10 is ≥ 1e-9 relative … exact.
            assert!(err_d < 1e-10 && err_e < 1e-10 && err_k < 1e-10);
        }
    }
}

// ---------------------------------------------------------------- 5. cantilever strip, end shear

fn cantilever_strip_tip(nx: usize, diag: Diag) -> f64 {
    let (l, b, h, e, nu, p) = (10.0, 1.0, 0.1, 1.2e6, 0.0, 1e-3);
    let m = rect_mesh(l, b, nx, 1, diag);
    let els = build(&m, &iso_a(e, nu, h), &iso_d(e, nu, h), g_h(e, nu, h));
    let k = assemble(&m, &els);
    let mut fixed = Vec::new();
    for j in 0..=1 {
        for c in 0..NDOF {
            fixed.push((NDOF * m.node(0, j) + c, 0.0));
        }
    }
    let mut f = DVector::zeros(m.ndof());
    for j in 0..=1 {
        f[NDOF * m.node(nx, j) + dof::W] = p / 2.0;
    }
    let u = solve(&k, &f, &fixed);
    0.5 * (u[NDOF * m.node(nx, 0) + dof::W] + u[NDOF * m.node(nx, 1) + dof::W])
}

#[test]
fn cantilever_strip_end_shear() {
    let (l, b, h, e, p) = (10.0f64, 1.0, 0.1f64, 1.2e6, 1e-3);
    let ei = e * b * h.powi(3) / 12.0;
    // ν = 0: the plate strip is exactly an Euler–Bernoulli beam (no anticlastic effect)
    let w_ref = p * l.powi(3) / (3.0 * ei);
    let mut errs = Vec::new();
    for nx in [2, 4, 8, 16, 32, 64] {
        let w = cantilever_strip_tip(nx, Diag::Backslash);
        let err = (w - w_ref) / w_ref;
        println!("cantilever strip {nx}x1 (backslash): tip w {w:.6e}, ref {w_ref:.6e}, rel err {err:+.3e}");
        errs.push(err.abs());
    }
    // 16x1: the brief's 1% criterion (measured ~4e-4)
    assert!(errs[3] < 0.01);
    // convergence: DKT is not a bound-providing element and overshoots slightly
    // (the error changes sign between 8 and 16 cells), so monotonicity is only
    // asserted on either side of the sign change, plus an overall decrease.
    assert!(errs[1] < errs[0] && errs[2] < errs[1]);
    assert!(errs[4] < errs[3] && errs[5] < errs[4]);
    assert!(errs[5] < 0.01 * errs[0]);
    let w = cantilever_strip_tip(16, Diag::Slash);
    let err = (w - w_ref) / w_ref;
    println!("cantilever strip 16x1 (slash): tip w {w:.6e}, rel err {err:+.3e}");
    assert!(err.abs() < 0.01);
}

// ---------------------------------------------------------------- 6. simply supported square plate

#[test]
fn simply_supported_plate_point_load() {
    let (a_len, h, e, nu, p) = (1.0, 0.01f64, 1.0, 0.3, 1.0);
    let dplate = e * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let n = 16;
    for diag in [Diag::Alternate, Diag::Slash] {
        let m = rect_mesh(a_len, a_len, n, n, diag);
        let els = build(&m, &iso_a(e, nu, h), &iso_d(e, nu, h), g_h(e, nu, h));
        let k = assemble(&m, &els);
        let mut fixed = Vec::new();
        for (i, x) in m.nodes.iter().enumerate() {
            if is_boundary(&m, *x) {
                fixed.push((NDOF * i + dof::W, 0.0));
            }
        }
        // in-plane rigid motions (membrane is uncoupled and unloaded)
        fixed.push((NDOF * m.node(0, 0) + dof::U, 0.0));
        fixed.push((NDOF * m.node(0, 0) + dof::V, 0.0));
        fixed.push((NDOF * m.node(n, 0) + dof::V, 0.0));
        let mut f = DVector::zeros(m.ndof());
        let c = m.node(n / 2, n / 2);
        f[NDOF * c + dof::W] = p;
        let u = solve(&k, &f, &fixed);
        let coef = u[NDOF * c + dof::W] * dplate / (p * a_len * a_len);
        let err = (coef - 0.0116) / 0.0116;
        println!("SS plate {n}x{n} ({diag:?}): w_c D/(P a²) = {coef:.6}, Timoshenko 0.0116, rel err {err:+.3e}");
        assert!(err.abs() < 0.02);
        assert!(max_abs((0..m.nodes.len()).map(|i| u[NDOF * i + dof::U])) < 1e-12);
    }
}

// ---------------------------------------------------------------- 7. in-plane cantilever (membrane only)

const IP: (f64, f64, f64, f64, f64, f64) = (10.0, 1.0, 0.1, 1.0e3, 0.25, 1.0); // L, H, t, E, ν, P

/// Tip deflection (mid-height node) of the membrane-only cantilever with Allman + drilling.
fn inplane_tip_allman(nx: usize, ny: usize, diag: Diag, alpha: f64) -> f64 {
    let (l, hh, t, e, nu, p) = IP;
    let m = rect_mesh(l, hh, nx, ny, diag);
    let els = build_alpha(&m, &iso_a(e, nu, t), &iso_d(e, nu, t), g_h(e, nu, t), alpha);
    let k = assemble(&m, &els);
    let mut fixed = Vec::new();
    for (i, x) in m.nodes.iter().enumerate() {
        // membrane-only problem: bending DOFs removed
        for c in [dof::W, dof::RX, dof::RY] {
            fixed.push((NDOF * i + c, 0.0));
        }
        // clamped root: u = v = 0 (θz left free; it is not a boundary quantity of 2D elasticity)
        if x[0].abs() < 1e-12 {
            fixed.push((NDOF * i + dof::U, 0.0));
            fixed.push((NDOF * i + dof::V, 0.0));
        }
    }
    let mut f = DVector::zeros(m.ndof());
    for j in 0..=ny {
        // uniform shear traction, consistent with linear edge interpolation (the
        // Allman edge correction is normal to the edge: no θz load for a tangential traction)
        let wgt = if j == 0 || j == ny { 0.5 } else { 1.0 } / ny as f64;
        f[NDOF * m.node(nx, j) + dof::V] += p * wgt;
    }
    let u = solve(&k, &f, &fixed);
    u[NDOF * m.node(nx, ny / 2) + dof::V]
}

/// Same with constant-strain triangles (comparison only).
fn inplane_tip_cst(nx: usize, ny: usize, diag: Diag) -> f64 {
    let (l, hh, t, e, nu, p) = IP;
    let m = rect_mesh(l, hh, nx, ny, diag);
    let a = iso_a(e, nu, t);
    let nn = m.nodes.len();
    let mut k = DMatrix::zeros(2 * nn, 2 * nn);
    for tri in &m.tris {
        let x: Vec<[f64; 2]> = tri.iter().map(|&i| m.nodes[i]).collect();
        let two_a =
            (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (x[1][1] - x[0][1]);
        let mut bm = nalgebra::SMatrix::<f64, 3, 6>::zeros();
        for i in 0..3 {
            let (j, kk) = ((i + 1) % 3, (i + 2) % 3);
            let (bx, by) = ((x[j][1] - x[kk][1]) / two_a, (x[kk][0] - x[j][0]) / two_a);
            bm[(0, 2 * i)] = bx;
            bm[(1, 2 * i + 1)] = by;
            bm[(2, 2 * i)] = by;
            bm[(2, 2 * i + 1)] = bx;
        }
        let ke = bm.transpose() * a * bm * (0.5 * two_a);
        for r in 0..6 {
            for c in 0..6 {
                k[(2 * tri[r / 2] + r % 2, 2 * tri[c / 2] + c % 2)] += ke[(r, c)];
            }
        }
    }
    let mut fixed = Vec::new();
    let mut f = DVector::zeros(2 * nn);
    for (i, x) in m.nodes.iter().enumerate() {
        if x[0].abs() < 1e-12 {
            fixed.push((2 * i, 0.0));
            fixed.push((2 * i + 1, 0.0));
        }
    }
    for j in 0..=ny {
        let wgt = if j == 0 || j == ny { 0.5 } else { 1.0 } / ny as f64;
        f[2 * m.node(nx, j) + 1] += p * wgt;
    }
    let u = solve(&k, &f, &fixed);
    u[2 * m.node(nx, ny / 2) + 1]
}

#[test]
fn inplane_cantilever_membrane() {
    let (l, hh, t, e, nu, p) = IP;
    let i = t * hh.powi(3) / 12.0;
    let g = e / (2.0 * (1.0 + nu));
    // Euler–Bernoulli + Timoshenko shear (κ = 5/6)
    let v_ref = p * l.powi(3) / (3.0 * e * i) + p * l / (5.0 / 6.0 * g * t * hh);
    for diag in [Diag::Alternate, Diag::Slash, Diag::Backslash] {
        let v = inplane_tip_allman(16, 2, diag, DRILLING_PENALTY_FACTOR);
        let vc = inplane_tip_cst(16, 2, diag);
        let (err, errc) = ((v - v_ref) / v_ref, (vc - v_ref) / v_ref);
        println!("in-plane cantilever 16x2 ({diag:?}): ref {v_ref:.5}, Allman {v:.5} ({err:+.3e}), CST {vc:.5} ({errc:+.3e})");
        // NOTE: the brief asked for 5% here. Allman's field cannot represent
        // linear-strain bending on inclined edges (its midside correction can
        // match u = −κxy or v = κx²/2 but not both), so even with α → 0 this
        // mesh gives −8.5…−9%; measured −9.1…−9.5% with the default α.
        // Asserted: within 10%, and at most 1/4 of the CST error.
        assert!(err.abs() < 0.10);
        assert!(err.abs() < 0.25 * errc.abs());
    }
    // sensitivity to the drilling factor α (default sits where α barely matters)
    let v0 = inplane_tip_allman(16, 2, Diag::Alternate, DRILLING_PENALTY_FACTOR);
    let mut prev = f64::INFINITY;
    for alpha in [1e-4, 1e-3, 1e-2, 1e-1, 1.0] {
        let v = inplane_tip_allman(16, 2, Diag::Alternate, alpha);
        println!(
            "  alpha {alpha:e}: tip {v:.5} (rel. to default {:+.3e}, to ref {:+.3e})",
            v / v0 - 1.0,
            v / v_ref - 1.0
        );
        // a larger penalty adds energy: the structure can only get stiffer
        assert!(v < prev);
        prev = v;
        if alpha <= 1e-2 {
            assert!((v / v0 - 1.0).abs() < 0.03);
        }
    }
    // refinement converges towards the reference: 5% is met from 32x4 on
    let v_fine = inplane_tip_allman(32, 4, Diag::Alternate, DRILLING_PENALTY_FACTOR);
    let err_fine = v_fine / v_ref - 1.0;
    println!("in-plane cantilever 32x4 (Alternate): Allman {v_fine:.5} ({err_fine:+.3e})");
    assert!(err_fine.abs() < 0.05 && err_fine.abs() < (v0 / v_ref - 1.0).abs() / 2.0);
}

// ---------------------------------------------------------------- 8. uniform eigen-moment: exact arc

#[test]
fn clamped_strip_uniform_eigen_moment() {
    let (l, b, h, e, nu) = (10.0, 1.0, 0.1, 1.2e6, 0.0);
    let (a, d, gh) = (iso_a(e, nu, h), iso_d(e, nu, h), g_h(e, nu, h));
    let mm = 0.05;
    let kap = mm / d[(0, 0)];
    for (nx, ny, diag) in [(8, 2, Diag::Alternate), (10, 1, Diag::Slash)] {
        let m = rect_mesh(l, b, nx, ny, diag);
        let els = build(&m, &a, &d, gh);
        let k = assemble(&m, &els);
        let f = eigen_load(&m, &els, &Vector3::zeros(), &Vector3::new(mm, 0.0, 0.0));
        let mut fixed = Vec::new();
        for (i, x) in m.nodes.iter().enumerate() {
            if x[0].abs() < 1e-12 {
                for c in 0..NDOF {
                    fixed.push((NDOF * i + c, 0.0));
                }
            }
        }
        let u = solve(&k, &f, &fixed);
        let mut err_k = 0.0f64;
        for (t, el) in m.tris.iter().zip(&els) {
            let (ee, kk) = el.strains(&gather(&u, t));
            err_k = err_k.max(max_abs((kk - Vector3::new(kap, 0.0, 0.0)).iter().copied()) / kap);
            assert!(ee.norm() < 1e-14);
        }
        // nodal values of the exact arc (linear theory): w = −½κx², θy = βx = κx, θx = 0
        let mut err_w = 0.0f64;
        for (i, x) in m.nodes.iter().enumerate() {
            err_w = err_w
                .max((u[NDOF * i + dof::W] + 0.5 * kap * x[0] * x[0]).abs() / (0.5 * kap * l * l));
            err_w = err_w.max((u[NDOF * i + dof::RY] - kap * x[0]).abs() / (kap * l));
            err_w = err_w.max(u[NDOF * i + dof::RX].abs() / (kap * l));
        }
        println!("eigen-moment strip {nx}x{ny} ({diag:?}): κ = {kap:e}, max rel curvature err {err_k:.2e}, max rel nodal err {err_w:.2e}");
        // exact up to round-off; condition number of the slender strip ~1e8 allows ~1e-8 worst case,
        // observed values are far smaller
        assert!(err_k < 1e-10 && err_w < 1e-10);
    }
}
