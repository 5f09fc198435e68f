//! Local, linear flat shell triangle: DKT plate bending + Allman membrane with
//! vertex drilling rotations, stabilised by a Hughes–Brezzi drilling penalty.
//!
//! The element lives in its own plane (local z = 0). It is the linear kernel
//! used by the corotational shell formulation; it knows nothing about large
//! rotations.
//!
//! # Conventions (binding for the corotational wrapper)
//!
//! * Local DOF order per node `i = 0..3`: `[u, v, w, θx, θy, θz]`, global
//!   element index `6 i + c` (see [`dof`]).
//! * `θx, θy, θz` are right-handed rotation-vector components about local
//!   x, y, z. A fibre initially along the normal at height ζ is displaced by
//!   `ζ (βx, βy)` with `βx = θy`, `βy = −θx`.
//! * Strain at height ζ: `ε(ζ) = e + ζ κ`, with mid-surface strain
//!   `e = [u,x, v,y, u,y + v,x]` and curvature
//!   `κ = [βx,x, βy,y, βx,y + βy,x]` (Voigt, engineering shear). In Kirchhoff
//!   kinematics `β = −∇w`, hence `κxx = −w,xx`.
//! * Energy `U = ∫ [½ eᵀA e + ½ κᵀD κ − eᵀN* − κᵀM*] dA + U_drill`, i.e. for
//!   the element `U(d) = ½ dᵀK d − dᵀf*` with
//!   `f* = ∫B_mᵀ dA · N* + ∫B_bᵀ dA · M*` for constant `N*, M*` ([`EigenOperators`]).
//! * Membrane and bending are uncoupled (no `B` coupling matrix; homogeneous
//!   or symmetric section).
//!
//! # References
//! * J.-L. Batoz, K.-J. Bathe, L.-W. Ho, "A study of three-node triangular
//!   plate bending elements", IJNME 15 (1980) 1771–1812 (DKT).
//! * D. J. Allman, "A compatible triangular element including vertex rotations
//!   for plane elasticity analysis", Comput. Struct. 19 (1984) 1–8.
//! * T. J. R. Hughes, F. Brezzi, "On drilling degrees of freedom",
//!   CMAME 72 (1989) 105–121 (penalty on `θz − ω`).
//!
//! Units are whatever the caller uses consistently.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use std::fmt;

/// 18×18 element matrix (3 nodes × 6 DOFs).
pub type Mat18 = SMatrix<f64, 18, 18>;
/// Element vector of the 18 DOFs.
pub type Vec18 = SVector<f64, 18>;

type Row18 = SMatrix<f64, 1, 18>;
/// Linear map from the 18 element DOFs to a vector field (2 components) at
/// the 6 nodes of a quadratic triangle (3 corners, then midsides of edges
/// 0-1, 1-2, 2-0), ordered `[f0x, f0y, f1x, f1y, …, f5x, f5y]`.
type NodalMap = SMatrix<f64, 12, 18>;
/// Strain-type operator of a 6-node quadratic vector field (see [`quad_strain_op`]).
type QuadB = SMatrix<f64, 3, 12>;

/// Number of DOFs per node.
pub const DOFS_PER_NODE: usize = 6;

/// Component offsets of the per-node DOF block `[u, v, w, θx, θy, θz]`.
pub mod dof {
    pub const U: usize = 0;
    pub const V: usize = 1;
    pub const W: usize = 2;
    pub const RX: usize = 3;
    pub const RY: usize = 4;
    pub const RZ: usize = 5;
}

/// Default drilling penalty factor α in `γ = α · g_h` (see
/// [`LocalShellTriangle::with_drilling_factor`]).
///
/// Chosen by test (`tests/element_local.rs`). Patch tests, eigen-load tests
/// and rigid modes do not depend on α (linear fields with θz equal to their
/// rotation have `θz_h − ω = 0`). Allman's quadratic field cannot satisfy
/// `θz = ω` for in-plane bending, so the penalty stiffens in-plane bending:
/// on the 16×2-cell in-plane cantilever the tip deflection relative to the
/// beam value is 0.915 (α → 0), 0.909 (α = 1e-3), 0.889 (1e-2), 0.868 (1e-1),
/// 0.839 (1). α = 1e-3 costs < 1% there, yet keeps the formerly spurious
/// Allman mode (equal θz, zero displacement) a clear positive eigenvalue
/// (≥ 2e-7 of the largest for a 50:1 sliver, vs. ~1e-16 round-off).
/// Hughes & Brezzi show that any γ > 0 yields a convergent formulation.
pub const DRILLING_PENALTY_FACTOR: f64 = 1.0e-3;

/// Triangles with `area <= MIN_AREA_RATIO · (sum of squared edge lengths)`
/// are rejected as degenerate.
pub const MIN_AREA_RATIO: f64 = 1.0e-10;

/// Edges as (start, end) corner pairs; midside node `3 + k` sits on edge `k`.
const EDGES: [(usize, usize); 3] = [(0, 1), (1, 2), (2, 0)];

/// Interior 3-point rule on the triangle (Strang & Fix), area coordinates,
/// each weight 1/3 of the area. Exact for polynomials of degree 2, hence for
/// every integrand here (linear strains/curvatures/rotations, squared).
const GAUSS3: [[f64; 3]; 3] = [
    [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
    [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
];

/// Why a [`LocalShellTriangle`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ElementError {
    /// A coordinate or material entry is NaN or infinite.
    NonFinite,
    /// The nodes are ordered clockwise (negative signed area).
    Clockwise { signed_area: f64 },
    /// `|area| <= MIN_AREA_RATIO · Σ l²` (collinear or coincident nodes).
    Degenerate { area: f64, edge_sq_sum: f64 },
    /// The drilling penalty `γ = α g_h` would be negative (`g_h < 0` or `α < 0`).
    NegativeDrillingPenalty { g_h: f64, alpha: f64 },
}

impl fmt::Display for ElementError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ElementError::NonFinite => {
                write!(f, "shell triangle: non-finite coordinate or material entry")
            }
            ElementError::Clockwise { signed_area } => write!(
                f,
                "shell triangle: nodes ordered clockwise (signed area {signed_area:e})"
            ),
            ElementError::Degenerate { area, edge_sq_sum } => write!(
                f,
                "shell triangle: degenerate (area {area:e}, sum of squared edges {edge_sq_sum:e})"
            ),
            ElementError::NegativeDrillingPenalty { g_h, alpha } => write!(
                f,
                "shell triangle: negative drilling penalty (g_h = {g_h:e}, alpha = {alpha:e})"
            ),
        }
    }
}

impl std::error::Error for ElementError {}

/// The eigen-load operators of a local element: `membrane = ∫ B_mᵀ dA` and
/// `bending = ∫ B_bᵀ dA` (18×3 each), the equivalent nodal loads of unit constant eigen
/// resultants.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenOperators {
    pub membrane: SMatrix<f64, 18, 3>,
    pub bending: SMatrix<f64, 18, 3>,
}

impl EigenOperators {
    /// Equivalent nodal load of constant eigen resultants: `f* = membrane · N* + bending · M*`.
    pub fn force(&self, membrane: &Vector3<f64>, bending: &Vector3<f64>) -> Vec18 {
        self.membrane * membrane + self.bending * bending
    }
}

/// Local linear flat shell triangle in its own plane (local z = 0).
#[derive(Debug, Clone)]
pub struct LocalShellTriangle {
    /// 18x18 symmetric stiffness, local DOF order per node i=0..3: [u, v, w, θx, θy, θz]
    pub stiffness: Mat18,
    /// Equivalent nodal loads of constant eigen resultants N*, M*.
    pub eigen: EigenOperators,
    /// Triangle area (> 0).
    pub area: f64,
    /// Cartesian gradients of the area coordinates, `grad_l[i] = [L_i,x, L_i,y]`.
    grad_l: [[f64; 2]; 3],
    /// Allman map: DOFs → in-plane displacement (u, v) at the 6 quadratic nodes.
    membrane_map: NodalMap,
    /// DKT map: DOFs → fibre rotation (βx, βy) at the 6 quadratic nodes.
    bending_map: NodalMap,
    /// Drilling penalty γ (force/length, same units as A).
    drilling_gamma: f64,
}

impl LocalShellTriangle {
    /// Builds the element with the default drilling factor
    /// [`DRILLING_PENALTY_FACTOR`]; see [`Self::with_drilling_factor`].
    ///
    /// xy: local in-plane node coordinates (counter-clockwise); a_mem = membrane stiffness A
    /// (3x3, Voigt [xx, yy, xy] with engineering shear), d_bend = bending stiffness D (3x3),
    /// g_h = shear modulus times thickness (scales the drilling penalty).
    pub fn new(
        xy: [[f64; 2]; 3],
        a_mem: &Matrix3<f64>,
        d_bend: &Matrix3<f64>,
        g_h: f64,
    ) -> Result<Self, ElementError> {
        Self::with_drilling_factor(xy, a_mem, d_bend, g_h, DRILLING_PENALTY_FACTOR)
    }

    /// Builds the element with drilling penalty `γ = alpha · g_h`.
    ///
    /// Stiffness (all three integrands are exactly integrated by the interior
    /// 3-point rule since `B_m`, `B_b`, `b_d` are linear in position):
    ///
    /// `K = ∫ [B_mᵀ A B_m + B_bᵀ D B_b + γ b_dᵀ b_d] dA`,
    ///
    /// * `e = B_m d`: Allman (1984) membrane, quadratic (LST) field with
    ///   midside values `u_ij = ½(u_i + u_j) + (l_ij/8)(θz_j − θz_i) n_ij`
    ///   (`n_ij` outward normal; see `allman_membrane_map`);
    /// * `κ = B_b d`: DKT (Batoz, Bathe & Ho 1980), quadratic β field with
    ///   discrete Kirchhoff constraints on the edges (see `dkt_rotation_map`);
    /// * `b_d d = θz_h − ω`, `θz_h = Σ L_i θz_i`, `ω = ½(v,x − u,y)` of the
    ///   Allman field: the drilling penalty `½ γ ∫ (θz_h − ω)² dA` of Hughes &
    ///   Brezzi (1989), which removes Allman's zero-energy mode (equal θz,
    ///   zero displacement) and keeps every rigid motion energy-free.
    ///
    /// Eigen-load operators (constant `N*`, `M*`, see [`EigenOperators`]):
    /// `∫ B_mᵀ dA` and `∫ B_bᵀ dA`.
    ///
    /// Only the symmetric parts of `a_mem`, `d_bend` enter (the energy
    /// `½ eᵀA e` does not see the skew part).
    pub fn with_drilling_factor(
        xy: [[f64; 2]; 3],
        a_mem: &Matrix3<f64>,
        d_bend: &Matrix3<f64>,
        g_h: f64,
        alpha: f64,
    ) -> Result<Self, ElementError> {
        let finite = xy.iter().flatten().all(|v| v.is_finite())
            && a_mem.iter().all(|v| v.is_finite())
            && d_bend.iter().all(|v| v.is_finite())
            && g_h.is_finite()
            && alpha.is_finite();
        if !finite {
            return Err(ElementError::NonFinite);
        }
        if g_h < 0.0 || alpha < 0.0 {
            return Err(ElementError::NegativeDrillingPenalty { g_h, alpha });
        }

        let (area, grad_l) = geometry(&xy)?;
        let membrane_map = allman_membrane_map(&xy);
        let bending_map = dkt_rotation_map(&xy);
        let drilling_gamma = alpha * g_h;

        let a = 0.5 * (a_mem + a_mem.transpose());
        let d = 0.5 * (d_bend + d_bend.transpose());

        let mut stiffness = Mat18::zeros();
        let mut membrane_eigen = SMatrix::<f64, 18, 3>::zeros();
        let mut bending_eigen = SMatrix::<f64, 18, 3>::zeros();
        let weight = area / 3.0;
        for l in GAUSS3 {
            let grads = quad_gradients(&grad_l, l);
            let q = quad_strain_op(&grads);
            let bm = q * membrane_map;
            let bb = q * bending_map;
            let bd = drilling_row(&grads, l, &membrane_map);
            stiffness += (bm.transpose() * a * bm
                + bb.transpose() * d * bb
                + bd.transpose() * bd * drilling_gamma)
                * weight;
            membrane_eigen += bm.transpose() * weight;
            bending_eigen += bb.transpose() * weight;
        }
        // Exact symmetry (the products above are symmetric only up to round-off).
        let stiffness = 0.5 * (stiffness + stiffness.transpose());

        Ok(Self {
            stiffness,
            eigen: EigenOperators {
                membrane: membrane_eigen,
                bending: bending_eigen,
            },
            area,
            grad_l,
            membrane_map,
            bending_map,
            drilling_gamma,
        })
    }

    /// membrane strain e (3) and curvature k (3) at the centroid for local displacements d (18)
    /// (for output/post-processing): `e = B_m(⅓,⅓,⅓) d`, `κ = B_b(⅓,⅓,⅓) d`.
    /// Both fields are linear, so these are also the element averages.
    pub fn strains(&self, d: &Vec18) -> (Vector3<f64>, Vector3<f64>) {
        self.strains_at([1.0 / 3.0; 3], d)
    }

    /// Membrane strain `e = B_m(L) d` and curvature `κ = B_b(L) d` at the
    /// point with area coordinates `bary = [L0, L1, L2]` (sum 1).
    pub fn strains_at(&self, bary: [f64; 3], d: &Vec18) -> (Vector3<f64>, Vector3<f64>) {
        (self.membrane_b(bary) * d, self.bending_b(bary) * d)
    }

    /// Membrane strain operator `B_m(L)` (3×18), `e = B_m d` (Allman field).
    pub fn membrane_b(&self, bary: [f64; 3]) -> SMatrix<f64, 3, 18> {
        quad_strain_op(&quad_gradients(&self.grad_l, bary)) * self.membrane_map
    }

    /// Curvature operator `B_b(L)` (3×18), `κ = B_b d` (DKT field).
    pub fn bending_b(&self, bary: [f64; 3]) -> SMatrix<f64, 3, 18> {
        quad_strain_op(&quad_gradients(&self.grad_l, bary)) * self.bending_map
    }

    /// Drilling defect `θz_h − ω` at `bary` for displacements `d` (zero for
    /// rigid motions and for linear fields with θz equal to their rotation).
    pub fn drilling_defect_at(&self, bary: [f64; 3], d: &Vec18) -> f64 {
        let grads = quad_gradients(&self.grad_l, bary);
        (drilling_row(&grads, bary, &self.membrane_map) * d)[(0, 0)]
    }

    /// The drilling penalty γ = α g_h used in the stiffness.
    pub fn drilling_gamma(&self) -> f64 {
        self.drilling_gamma
    }
}

/// Area and area-coordinate gradients of a CCW triangle:
/// `2A = (x1−x0)(y2−y0) − (x2−x0)(y1−y0)`,
/// `L_i,x = (y_j − y_k)/(2A)`, `L_i,y = (x_k − x_j)/(2A)`, (i, j, k) cyclic.
fn geometry(xy: &[[f64; 2]; 3]) -> Result<(f64, [[f64; 2]; 3]), ElementError> {
    let [p0, p1, p2] = *xy;
    let two_a = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]);
    let area = 0.5 * two_a;
    let edge_sq_sum: f64 = EDGES
        .iter()
        .map(|&(i, j)| {
            let dx = xy[j][0] - xy[i][0];
            let dy = xy[j][1] - xy[i][1];
            dx * dx + dy * dy
        })
        .sum();
    if area.abs() <= MIN_AREA_RATIO * edge_sq_sum || edge_sq_sum == 0.0 {
        return Err(ElementError::Degenerate { area, edge_sq_sum });
    }
    if area < 0.0 {
        return Err(ElementError::Clockwise { signed_area: area });
    }
    let mut g = [[0.0; 2]; 3];
    for (i, gi) in g.iter_mut().enumerate() {
        let j = (i + 1) % 3;
        let k = (i + 2) % 3;
        *gi = [(xy[j][1] - xy[k][1]) / two_a, (xy[k][0] - xy[j][0]) / two_a];
    }
    Ok((area, g))
}

/// Gradients of the 6-node quadratic shape functions at area coordinates `l`:
/// corners `N_i = L_i(2L_i − 1)` → `∇N_i = (4L_i − 1)∇L_i`; midside of edge
/// (i, j) `N = 4 L_i L_j` → `∇N = 4(L_j ∇L_i + L_i ∇L_j)`.
fn quad_gradients(gl: &[[f64; 2]; 3], l: [f64; 3]) -> [[f64; 2]; 6] {
    let mut g = [[0.0; 2]; 6];
    for i in 0..3 {
        let s = 4.0 * l[i] - 1.0;
        g[i] = [s * gl[i][0], s * gl[i][1]];
    }
    for (k, &(i, j)) in EDGES.iter().enumerate() {
        g[3 + k] = [
            4.0 * (l[j] * gl[i][0] + l[i] * gl[j][0]),
            4.0 * (l[j] * gl[i][1] + l[i] * gl[j][1]),
        ];
    }
    g
}

/// Strain-type operator of a quadratic vector field `f = Σ N_a f_a` (6 nodes):
/// `[f_x,x, f_y,y, f_x,y + f_y,x] = Q · [f0x, f0y, …, f5x, f5y]`.
/// With `f = (u, v)` this is the membrane strain, with `f = (βx, βy)` the
/// curvature.
fn quad_strain_op(grads: &[[f64; 2]; 6]) -> QuadB {
    let mut q = QuadB::zeros();
    for (a, g) in grads.iter().enumerate() {
        q[(0, 2 * a)] = g[0];
        q[(1, 2 * a + 1)] = g[1];
        q[(2, 2 * a)] = g[1];
        q[(2, 2 * a + 1)] = g[0];
    }
    q
}

/// Row `b_d` with `b_d d = θz_h − ω`, `θz_h = Σ L_i θz_i`,
/// `ω = ½(v,x − u,y)` of the Allman field (Hughes & Brezzi 1989).
fn drilling_row(grads: &[[f64; 2]; 6], l: [f64; 3], membrane_map: &NodalMap) -> Row18 {
    let mut rot = SMatrix::<f64, 1, 12>::zeros();
    for (a, g) in grads.iter().enumerate() {
        rot[(0, 2 * a)] = -0.5 * g[1];
        rot[(0, 2 * a + 1)] = 0.5 * g[0];
    }
    let mut row = -(rot * membrane_map);
    for (i, li) in l.iter().enumerate() {
        row[(0, DOFS_PER_NODE * i + dof::RZ)] += li;
    }
    row
}

/// Allman (1984) membrane field as a map DOFs → (u, v) at the 6 quadratic
/// nodes. Corners carry the nodal (u, v). The midside of edge i→j (length
/// `l`, unit tangent `t`, outward normal `n = (t_y, −t_x)` for CCW order)
/// carries the midpoint value of the edge's cubic Hermite normal
/// displacement with end slopes `∂u_n/∂s = −θz` (the slope a rigid rotation
/// θz produces):
///
/// `u_mid = ½(u_i + u_j) + (l/8)(θz_j − θz_i) n`,
/// i.e. `u_mid += (y_j − y_i)(θz_j − θz_i)/8`, `v_mid −= (x_j − x_i)(θz_j − θz_i)/8`.
fn allman_membrane_map(xy: &[[f64; 2]; 3]) -> NodalMap {
    use dof::{RZ, U, V};
    let n = DOFS_PER_NODE;
    let mut g = NodalMap::zeros();
    for i in 0..3 {
        g[(2 * i, n * i + U)] = 1.0;
        g[(2 * i + 1, n * i + V)] = 1.0;
    }
    for (k, &(i, j)) in EDGES.iter().enumerate() {
        let dx = xy[j][0] - xy[i][0];
        let dy = xy[j][1] - xy[i][1];
        let r = 2 * (3 + k);
        g[(r, n * i + U)] = 0.5;
        g[(r, n * j + U)] = 0.5;
        g[(r, n * j + RZ)] = dy / 8.0;
        g[(r, n * i + RZ)] = -dy / 8.0;
        g[(r + 1, n * i + V)] = 0.5;
        g[(r + 1, n * j + V)] = 0.5;
        g[(r + 1, n * j + RZ)] = -dx / 8.0;
        g[(r + 1, n * i + RZ)] = dx / 8.0;
    }
    g
}

/// DKT (Batoz, Bathe & Ho 1980) fibre-rotation field as a map
/// DOFs → (βx, βy) at the 6 quadratic nodes.
///
/// Corners: `βx = θy`, `βy = −θx`. Midside of edge i→j (length `l`, unit
/// tangent `t`, normal `n`), with `β_s = β·t`, `β_n = β·n`:
///
/// * tangential: Kirchhoff constraint `β_s = −∂w/∂s` at the midside, `w`
///   the cubic Hermite interpolant of the end values `w_i, w_j` and end
///   slopes `∂w/∂s = −β_s`:
///   `β_s,mid = −(3/(2l))(w_j − w_i) − ¼(β_s,i + β_s,j)`
///   (equivalently `∫_edge (β_s + w,s) ds = 0` for the quadratic β_s);
/// * normal: linear variation, `β_n,mid = ½(β_n,i + β_n,j)`;
///
/// then `β_mid = β_s,mid t + β_n,mid n`.
fn dkt_rotation_map(xy: &[[f64; 2]; 3]) -> NodalMap {
    use dof::{RX, RY, W};
    let n = DOFS_PER_NODE;
    let mut h = NodalMap::zeros();
    for i in 0..3 {
        h[(2 * i, n * i + RY)] = 1.0;
        h[(2 * i + 1, n * i + RX)] = -1.0;
    }
    for (k, &(i, j)) in EDGES.iter().enumerate() {
        let dx = xy[j][0] - xy[i][0];
        let dy = xy[j][1] - xy[i][1];
        let l = dx.hypot(dy);
        let (tx, ty) = (dx / l, dy / l);
        let (nx, ny) = (ty, -tx);
        let (bxi, byi) = (h.row(2 * i).into_owned(), h.row(2 * i + 1).into_owned());
        let (bxj, byj) = (h.row(2 * j).into_owned(), h.row(2 * j + 1).into_owned());
        let bs_i = bxi * tx + byi * ty;
        let bs_j = bxj * tx + byj * ty;
        let bn_i = bxi * nx + byi * ny;
        let bn_j = bxj * nx + byj * ny;
        let mut dw = Row18::zeros();
        dw[(0, n * j + W)] = 1.0;
        dw[(0, n * i + W)] = -1.0;
        let bs_mid = dw * (-1.5 / l) - (bs_i + bs_j) * 0.25;
        let bn_mid = (bn_i + bn_j) * 0.5;
        let r = 2 * (3 + k);
        h.set_row(r, &(bs_mid * tx + bn_mid * nx));
        h.set_row(r + 1, &(bs_mid * ty + bn_mid * ny));
    }
    h
}
