//! The Method of Moving Asymptotes.
//!
//! Svanberg 1987, "The method of moving asymptotes — a new method for
//! structural optimization", IJNME 24; asymptote and coefficient rules of
//! Svanberg's 2007 note "MMA and GCMMA – two methods for nonlinear
//! optimization" (eqs. 2.3–2.5 there), as also used by his `mmasub.m`.
//!
//! The problem solved is
//!
//! ```text
//!   min  f0(x) + a0 z + Σ_i (c_i y_i + ½ d_i y_i²)
//!   s.t. f_i(x) − a_i z − y_i ≤ 0,   xmin ≤ x ≤ xmax,   y ≥ 0,  z ≥ 0,
//! ```
//!
//! which with `a0 = 1, a_i = 0, c_i = 1000, d_i = 1` ([`MmaSettings::new`]) is
//! the ordinary problem `min f0 s.t. f_i ≤ 0` with elastic variables `y`, and
//! with `f0 = 0, a0 = 1, a_i = 1, d_i = 0, c_i` large
//! ([`MmaSettings::min_max`]) the min–max problem `min max_i f_i`.
//!
//! Each iteration builds the convex separable subproblem [`MmaSubproblem`]
//! and solves it, by default as a second-order cone program with Clarabel
//! ([`socp`] has the formulation, [`polish`] the accuracy fix). The state between iterations is the plain data in
//! [`MmaState`].

pub mod polish;
pub mod socp;
mod subproblem;

pub use socp::{solve_clarabel, ClarabelWorkspace};
pub use subproblem::{MmaSubproblem, SubproblemSolution};

use crate::OptError;

/// Options of the Clarabel subproblem solver.
///
/// Defaults: stage-1 tolerances 3e-1 (Clarabel only has to identify the
/// active set and approximate multipliers; the Newton polish then solves the
/// subproblem to ~1e-14, see the `socp` module docs for the measurements
/// behind this choice), fallback tolerance 1e-9, QDLDL, no equilibration
/// and no iterative refinement (the data are pre-scaled; both cost time and
/// did not change the polished iterates in our tests), solver reused between
/// iterations. With `polish = false` set the `tol_*` fields to ~1e-9 yourself:
/// even then the raw iterate is accurate only to ~1e-5 relative.
#[derive(Debug, Clone, PartialEq)]
pub struct ClarabelOptions {
    /// Absolute duality-gap tolerance.
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance.
    pub tol_gap_rel: f64,
    /// Primal/dual feasibility tolerance.
    pub tol_feas: f64,
    /// κ/τ tolerance.
    pub tol_ktratio: f64,
    /// Tolerance (gap and feasibility) of the second solve, run only when the
    /// polish of the first is rejected (`polish = true`), or when the first
    /// solve fails. Set it ≥ `tol_gap_rel` to disable the second solve.
    pub fallback_tol: f64,
    /// Interior-point iteration limit.
    pub max_iter: u32,
    /// Ruiz equilibration (computed once per solver build).
    pub equilibrate: bool,
    /// Keep the solver between MMA iterations and only update its data.
    pub reuse_solver: bool,
    /// Clarabel's direct LDLᵀ method ("qdldl" or "auto").
    pub direct_solve_method: String,
    /// Iterative refinement of each KKT solve.
    pub iterative_refinement: bool,
    /// Threads for multithreaded KKT solvers (0 = solver's choice).
    pub max_threads: u32,
    /// Print Clarabel's log.
    pub verbose: bool,
    /// Newton-polish Clarabel's solution on its active set (see the
    /// `polish` module docs); kept only if it lowers the subproblem KKT
    /// residual.
    pub polish: bool,
    /// Before building the cone program, test whether any constraint binds at the
    /// minimiser of the objective's approximation over the box; if none does, that
    /// minimiser is the subproblem's exact solution and Clarabel is not called (the
    /// `socp` module docs).
    pub screen: bool,
}

impl Default for ClarabelOptions {
    fn default() -> Self {
        Self {
            tol_gap_abs: 3e-1,
            tol_gap_rel: 3e-1,
            tol_feas: 3e-1,
            tol_ktratio: 3e-1,
            fallback_tol: 1e-9,
            max_iter: 100,
            equilibrate: false,
            reuse_solver: true,
            direct_solve_method: "qdldl".to_string(),
            iterative_refinement: false,
            max_threads: 0,
            verbose: false,
            polish: true,
            screen: true,
        }
    }
}

/// Which method solves the MMA subproblem.
#[derive(Debug, Clone, PartialEq)]
pub enum SubproblemSolver {
    /// Second-order cone program solved by Clarabel (default).
    Clarabel(ClarabelOptions),
}

impl Default for SubproblemSolver {
    fn default() -> Self {
        Self::Clarabel(ClarabelOptions::default())
    }
}

/// MMA parameters (plain data).
#[derive(Debug, Clone, PartialEq)]
pub struct MmaSettings {
    /// Move limit as a fraction of `xmax − xmin` (0.5 in `mmasub`).
    pub move_limit: f64,
    /// Initial asymptote distance as a fraction of `xmax − xmin` (0.5).
    pub asy_init: f64,
    /// Asymptote expansion factor for monotone progress (1.2).
    pub asy_incr: f64,
    /// Asymptote contraction factor on oscillation (0.7).
    pub asy_decr: f64,
    /// Minimum asymptote distance, fraction of `xmax − xmin` (0.01).
    pub asy_min: f64,
    /// Maximum asymptote distance, fraction of `xmax − xmin` (10).
    pub asy_max: f64,
    /// `albefa`: α ≥ L + albefa (x − L), β ≤ U − albefa (U − x) (0.1).
    pub albefa: f64,
    /// Regularisation `raa0` in the `raa0/Δ` term of `p`, `q` (1e-5).
    pub raa0: f64,
    /// Weight of `z` in the objective.
    pub a0: f64,
    /// Weights of `z` in the constraints (length m).
    pub a: Vec<f64>,
    /// Linear weights of `y` (length m).
    pub c: Vec<f64>,
    /// Quadratic weights of `y` (length m).
    pub d: Vec<f64>,
    /// Subproblem solver and its options.
    pub solver: SubproblemSolver,
}

impl MmaSettings {
    /// Standard settings for `m` constraints: `move_limit = 0.5`,
    /// `a0 = 1`, `a_i = 0`, `c_i = 1000`, `d_i = 1` (Svanberg's defaults).
    pub fn new(m: usize) -> Self {
        Self {
            move_limit: 0.5,
            asy_init: 0.5,
            asy_incr: 1.2,
            asy_decr: 0.7,
            asy_min: 0.01,
            asy_max: 10.0,
            albefa: 0.1,
            raa0: 1e-5,
            a0: 1.0,
            a: vec![0.0; m],
            c: vec![1000.0; m],
            d: vec![1.0; m],
            solver: SubproblemSolver::default(),
        }
    }

    /// Settings for `min max_{i ∈ I} f_i(x)` with further ordinary
    /// constraints: `a_i = 1, d_i = 0` for the first `n_minmax` functions
    /// (bounded by `z`), `a_i = 0, d_i = 0` for the rest; `c_i = c` for all.
    /// Pass `f0 = 0`, `df0 = 0` to [`MmaState::update`].
    pub fn min_max(n_minmax: usize, m: usize, c: f64) -> Self {
        let mut s = Self::new(m);
        for i in 0..m {
            s.a[i] = if i < n_minmax { 1.0 } else { 0.0 };
            s.c[i] = c;
            s.d[i] = 0.0;
        }
        s
    }

    fn validate(&self, m: usize) -> Result<(), OptError> {
        for (what, len) in [
            ("settings.a", self.a.len()),
            ("settings.c", self.c.len()),
            ("settings.d", self.d.len()),
        ] {
            if len != m {
                return Err(OptError::DimensionMismatch {
                    what,
                    expected: m,
                    got: len,
                });
            }
        }
        let pos = |name: &'static str, v: f64| -> Result<(), OptError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(OptError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and > 0",
                })
            }
        };
        pos("move_limit", self.move_limit)?;
        pos("asy_init", self.asy_init)?;
        pos("asy_incr", self.asy_incr)?;
        pos("asy_decr", self.asy_decr)?;
        pos("asy_min", self.asy_min)?;
        pos("asy_max", self.asy_max)?;
        pos("raa0", self.raa0)?;
        if !(self.albefa > 0.0 && self.albefa < 1.0) {
            return Err(OptError::InvalidParameter {
                name: "albefa",
                value: self.albefa,
                reason: "must lie in (0, 1)",
            });
        }
        if !(self.a0.is_finite() && self.a0 > 0.0) {
            return Err(OptError::InvalidParameter {
                name: "a0",
                value: self.a0,
                reason: "must be > 0",
            });
        }
        for i in 0..m {
            for (name, v) in [("a", self.a[i]), ("c", self.c[i]), ("d", self.d[i])] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(OptError::InvalidParameter {
                        name,
                        value: v,
                        reason: "must be finite and >= 0",
                    });
                }
            }
        }
        Ok(())
    }
}

/// Multipliers and auxiliary variables of an MMA (sub)problem, named as in
/// Svanberg's `mmasub`/`kktcheck`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MmaMultipliers {
    /// Multipliers λ_i ≥ 0 of the constraints (length m).
    pub lambda: Vec<f64>,
    /// Elastic variables y_i ≥ 0 (length m).
    pub y: Vec<f64>,
    /// Min–max variable z ≥ 0.
    pub z: f64,
    /// Multipliers ξ_j of the lower bounds (length n).
    pub xsi: Vec<f64>,
    /// Multipliers η_j of the upper bounds (length n).
    pub eta: Vec<f64>,
    /// Multipliers μ_i of y_i ≥ 0 (length m).
    pub mu: Vec<f64>,
    /// Multiplier ζ of z ≥ 0.
    pub zet: f64,
    /// Constraint slacks s_i ≥ 0 (length m).
    pub s: Vec<f64>,
}

/// Euclidean and maximum norm of a KKT residual vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KktResidual {
    /// ‖r‖₂ (Svanberg's `residunorm`).
    pub norm2: f64,
    /// ‖r‖∞ (Svanberg's `residumax`).
    pub max: f64,
}

pub(crate) struct KktAcc {
    sq: f64,
    max: f64,
}

impl KktAcc {
    pub(crate) fn push(&mut self, r: f64) {
        self.sq += r * r;
        self.max = self.max.max(r.abs());
    }
    pub(crate) fn finish(self) -> KktResidual {
        KktResidual {
            norm2: self.sq.sqrt(),
            max: self.max,
        }
    }
}

impl KktResidual {
    pub(crate) fn accumulator() -> KktAcc {
        KktAcc { sq: 0.0, max: 0.0 }
    }
}

/// Residual of the KKT conditions of the **original** problem (module docs)
/// at `x`, with gradients `df0`, constraint values `g`, Jacobian `dg`
/// (m × n row-major) and multipliers `mult`, as in Svanberg's `kktcheck`:
///
/// ```text
///   ∂f0/∂x_j + Σ_i λ_i ∂f_i/∂x_j − ξ_j + η_j,
///   c_i + d_i y_i − μ_i − λ_i,        a0 − ζ − Σ_i a_i λ_i,
///   f_i(x) − a_i z − y_i + s_i,
///   ξ_j (x_j − xmin_j),  η_j (xmax_j − x_j),  μ_i y_i,  ζ z,  λ_i s_i.
/// ```
///
/// # Errors
/// [`OptError::DimensionMismatch`] on inconsistent lengths.
#[allow(clippy::too_many_arguments)]
pub fn kkt_residual(
    settings: &MmaSettings,
    x: &[f64],
    xmin: &[f64],
    xmax: &[f64],
    df0: &[f64],
    g: &[f64],
    dg: &[f64],
    mult: &MmaMultipliers,
) -> Result<KktResidual, OptError> {
    let n = x.len();
    let m = g.len();
    check_len("xmin", n, xmin.len())?;
    check_len("xmax", n, xmax.len())?;
    check_len("df0", n, df0.len())?;
    check_len("dg", m * n, dg.len())?;
    check_len("mult.lambda", m, mult.lambda.len())?;
    check_len("mult.y", m, mult.y.len())?;
    check_len("mult.mu", m, mult.mu.len())?;
    check_len("mult.s", m, mult.s.len())?;
    check_len("mult.xsi", n, mult.xsi.len())?;
    check_len("mult.eta", n, mult.eta.len())?;
    settings.validate(m)?;
    let mut acc = KktResidual::accumulator();
    for j in 0..n {
        let mut r = df0[j] - mult.xsi[j] + mult.eta[j];
        for i in 0..m {
            r += mult.lambda[i] * dg[i * n + j];
        }
        acc.push(r);
    }
    let mut atl = 0.0;
    for i in 0..m {
        acc.push(settings.c[i] + settings.d[i] * mult.y[i] - mult.mu[i] - mult.lambda[i]);
        atl += settings.a[i] * mult.lambda[i];
    }
    acc.push(settings.a0 - mult.zet - atl);
    for i in 0..m {
        acc.push(g[i] - settings.a[i] * mult.z - mult.y[i] + mult.s[i]);
    }
    for j in 0..n {
        acc.push(mult.xsi[j] * (x[j] - xmin[j]));
    }
    for j in 0..n {
        acc.push(mult.eta[j] * (xmax[j] - x[j]));
    }
    for i in 0..m {
        acc.push(mult.mu[i] * mult.y[i]);
    }
    acc.push(mult.zet * mult.z);
    for i in 0..m {
        acc.push(mult.lambda[i] * mult.s[i]);
    }
    Ok(acc.finish())
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), OptError> {
    if expected == got {
        Ok(())
    } else {
        Err(OptError::DimensionMismatch {
            what,
            expected,
            got,
        })
    }
}

fn check_finite(what: &'static str, v: &[f64]) -> Result<(), OptError> {
    match v.iter().position(|a| !a.is_finite()) {
        Some(index) => Err(OptError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// MMA iteration state: everything a resumed run needs, as plain public
/// data (checkpoint these fields; `workspace` is only a cache).
#[derive(Debug, Clone, PartialEq)]
pub struct MmaState {
    /// Number of variables.
    pub n: usize,
    /// Number of constraints.
    pub m: usize,
    /// Number of completed updates (`k − 1` during the k-th call).
    pub iteration: usize,
    /// Iterate before the last update, `x_{k−1}` (meaningful once `iteration ≥ 1`).
    pub x_old1: Vec<f64>,
    /// Iterate two updates ago, `x_{k−2}` (meaningful once `iteration ≥ 2`).
    pub x_old2: Vec<f64>,
    /// Lower asymptotes of the last subproblem.
    pub low: Vec<f64>,
    /// Upper asymptotes of the last subproblem.
    pub upp: Vec<f64>,
    /// `y, z` and multipliers of the last subproblem (empty before the first
    /// update). Used for the KKT residual reported by the next update.
    pub multipliers: MmaMultipliers,
    /// Cached subproblem solver (not needed to resume; `Clone` empties it).
    pub workspace: ClarabelWorkspace,
}

/// What one MMA update did.
#[derive(Debug, Clone, PartialEq)]
pub struct MmaStep {
    /// max_j |x_new − x_old|.
    pub change: f64,
    /// KKT residual ‖r‖₂ of the original problem at the **input** point x,
    /// see [`MmaState::update`].
    pub kkt_residual: f64,
    /// ‖r‖∞ of the same residual.
    pub kkt_residual_max: f64,
    /// Interior-point iterations of the subproblem solver.
    pub subproblem_iterations: u32,
    /// Residual ‖r‖₂ of the subproblem's own KKT conditions at its solution.
    pub subproblem_kkt: f64,
    /// Status reported by the subproblem solver.
    pub subproblem_status: String,
    /// Wall time of the subproblem solve (build/update + solve), seconds.
    pub subproblem_time: f64,
    /// Constraint multipliers λ of the new subproblem.
    pub lambda: Vec<f64>,
    /// Elastic variables y of the new subproblem.
    pub y: Vec<f64>,
    /// z of the new subproblem.
    pub z: f64,
    /// MMA model of f0 evaluated at the new iterate (predicted objective).
    pub predicted_f0: f64,
}

impl MmaState {
    /// Fresh state for `n` variables and `m` constraints.
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            n,
            m,
            iteration: 0,
            x_old1: vec![0.0; n],
            x_old2: vec![0.0; n],
            low: vec![0.0; n],
            upp: vec![0.0; n],
            multipliers: MmaMultipliers::default(),
            workspace: ClarabelWorkspace::default(),
        }
    }

    /// Builds the MMA subproblem at `x` (Svanberg 2007, eqs. 2.3–2.5), and
    /// advances the asymptotes stored in `self` — without solving it and
    /// without touching `iteration`/`x_old*`. Used by [`update`](Self::update);
    /// public so that subproblems can be inspected and tested.
    ///
    /// With `Δ_j = max(xmax_j − xmin_j, 1e-5)` and k the 1-based call count:
    ///
    /// ```text
    ///   k ≤ 2: L = x − asy_init Δ,  U = x + asy_init Δ
    ///   k ≥ 3: γ = asy_decr if (x − x_old1)(x_old1 − x_old2) < 0,
    ///              asy_incr if > 0, else 1;
    ///          L = x − γ (x_old1 − L),  U = x + γ (U − x_old1),
    ///          L ∈ [x − asy_max Δ, x − asy_min Δ],  U ∈ [x + asy_min Δ, x + asy_max Δ]
    ///   α = max(xmin, L + albefa (x − L), x − move Δ),
    ///   β = min(xmax, U − albefa (U − x), x + move Δ),
    ///   p_ij = (U − x)² (1.001 (∂f_i)⁺ + 0.001 (∂f_i)⁻ + raa0/Δ),
    ///   q_ij = (x − L)² (0.001 (∂f_i)⁺ + 1.001 (∂f_i)⁻ + raa0/Δ),
    ///   b_i  = Σ_j (p_ij/(U − x) + q_ij/(x − L)) − f_i(x).
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn subproblem(
        &mut self,
        settings: &MmaSettings,
        x: &[f64],
        xmin: &[f64],
        xmax: &[f64],
        f0: f64,
        df0: &[f64],
        g: &[f64],
        dg: &[f64],
    ) -> Result<MmaSubproblem, OptError> {
        let (n, m) = (self.n, self.m);
        check_len("x", n, x.len())?;
        check_len("xmin", n, xmin.len())?;
        check_len("xmax", n, xmax.len())?;
        check_len("df0", n, df0.len())?;
        check_len("g", m, g.len())?;
        check_len("dg", m * n, dg.len())?;
        check_len("state.low", n, self.low.len())?;
        check_len("state.upp", n, self.upp.len())?;
        check_len("state.x_old1", n, self.x_old1.len())?;
        check_len("state.x_old2", n, self.x_old2.len())?;
        settings.validate(m)?;
        check_finite("x", x)?;
        check_finite("xmin", xmin)?;
        check_finite("xmax", xmax)?;
        check_finite("df0", df0)?;
        check_finite("g", g)?;
        check_finite("dg", dg)?;
        if !f0.is_finite() {
            return Err(OptError::NonFinite {
                what: "f0",
                index: 0,
            });
        }
        for j in 0..n {
            if xmin[j] > xmax[j] {
                return Err(OptError::InvalidBounds {
                    index: j,
                    lower: xmin[j],
                    upper: xmax[j],
                });
            }
            if x[j] < xmin[j] || x[j] > xmax[j] {
                return Err(OptError::InvalidParameter {
                    name: "x",
                    value: x[j],
                    reason: "the current iterate must satisfy xmin <= x <= xmax",
                });
            }
        }

        let k = self.iteration + 1;
        let s = settings;
        let mut alpha = vec![0.0; n];
        let mut beta = vec![0.0; n];
        let mut delta = vec![0.0; n];
        for j in 0..n {
            let dj = (xmax[j] - xmin[j]).max(1e-5);
            delta[j] = dj;
            let xj = x[j];
            if k <= 2 {
                self.low[j] = xj - s.asy_init * dj;
                self.upp[j] = xj + s.asy_init * dj;
            } else {
                let osc = (xj - self.x_old1[j]) * (self.x_old1[j] - self.x_old2[j]);
                let gamma = if osc < 0.0 {
                    s.asy_decr
                } else if osc > 0.0 {
                    s.asy_incr
                } else {
                    1.0
                };
                let l = xj - gamma * (self.x_old1[j] - self.low[j]);
                let u = xj + gamma * (self.upp[j] - self.x_old1[j]);
                self.low[j] = l.clamp(xj - s.asy_max * dj, xj - s.asy_min * dj);
                self.upp[j] = u.clamp(xj + s.asy_min * dj, xj + s.asy_max * dj);
            }
            let (l, u) = (self.low[j], self.upp[j]);
            alpha[j] = xmin[j]
                .max(l + s.albefa * (xj - l))
                .max(xj - s.move_limit * dj);
            beta[j] = xmax[j]
                .min(u - s.albefa * (u - xj))
                .min(xj + s.move_limit * dj);
        }

        let coeff = |dfdx: f64, j: usize| -> (f64, f64) {
            let (pos, negv) = (dfdx.max(0.0), (-dfdx).max(0.0));
            let reg = s.raa0 / delta[j];
            let ux = self.upp[j] - x[j];
            let xl = x[j] - self.low[j];
            (
                ux * ux * (1.001 * pos + 0.001 * negv + reg),
                xl * xl * (0.001 * pos + 1.001 * negv + reg),
            )
        };
        let mut p0 = vec![0.0; n];
        let mut q0 = vec![0.0; n];
        let mut r0 = f0;
        for j in 0..n {
            let (pj, qj) = coeff(df0[j], j);
            p0[j] = pj;
            q0[j] = qj;
            r0 -= pj / (self.upp[j] - x[j]) + qj / (x[j] - self.low[j]);
        }
        let mut p = vec![0.0; m * n];
        let mut q = vec![0.0; m * n];
        let mut b = vec![0.0; m];
        for i in 0..m {
            let mut bi = -g[i];
            for j in 0..n {
                let (pij, qij) = coeff(dg[i * n + j], j);
                p[i * n + j] = pij;
                q[i * n + j] = qij;
                bi += pij / (self.upp[j] - x[j]) + qij / (x[j] - self.low[j]);
            }
            b[i] = bi;
        }
        Ok(MmaSubproblem {
            n,
            m,
            x: x.to_vec(),
            low: self.low.clone(),
            upp: self.upp.clone(),
            alpha,
            beta,
            p0,
            q0,
            p,
            q,
            b,
            r0,
            a0: s.a0,
            a: s.a.clone(),
            c: s.c.clone(),
            d: s.d.clone(),
        })
    }

    /// One MMA iteration: builds the subproblem at `x` from the function
    /// value `f0`, gradient `df0`, constraint values `g` (length m) and
    /// Jacobian `dg` (m × n row-major), solves it, and overwrites `x` with
    /// the new iterate.
    ///
    /// `kkt_residual` in the result is the residual of the original
    /// problem's KKT conditions ([`kkt_residual`]) **at the input `x`**,
    /// using the gradients passed in and the multipliers of the previous
    /// subproblem (whose solution this `x` is) — exactly what Svanberg's and
    /// mmapy's drivers compute with `kktcheck` after re-evaluating the
    /// functions at a new iterate. In the first call there is no previous
    /// subproblem and the multipliers of the current one are used.
    ///
    /// On error, `x` and the state are unchanged.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        settings: &MmaSettings,
        x: &mut [f64],
        xmin: &[f64],
        xmax: &[f64],
        f0: f64,
        df0: &[f64],
        g: &[f64],
        dg: &[f64],
    ) -> Result<MmaStep, OptError> {
        let (saved_low, saved_upp) = (self.low.clone(), self.upp.clone());
        let sub = match self.subproblem(settings, x, xmin, xmax, f0, df0, g, dg) {
            Ok(s) => s,
            Err(e) => {
                self.low = saved_low;
                self.upp = saved_upp;
                return Err(e);
            }
        };
        let sol = match &settings.solver {
            SubproblemSolver::Clarabel(opts) => solve_clarabel(&sub, opts, &mut self.workspace),
        };
        let sol = match sol {
            Ok(s) => s,
            Err(e) => {
                self.low = saved_low;
                self.upp = saved_upp;
                return Err(e);
            }
        };
        let sub_kkt = sub.kkt_residual(&sol.x, &sol.mult);
        let prev_ok = self.iteration > 0
            && self.multipliers.lambda.len() == self.m
            && self.multipliers.xsi.len() == self.n;
        let mult_for_kkt = if prev_ok {
            &self.multipliers
        } else {
            &sol.mult
        };
        let kkt = kkt_residual(settings, x, xmin, xmax, df0, g, dg, mult_for_kkt)?;

        let change = x
            .iter()
            .zip(&sol.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        std::mem::swap(&mut self.x_old2, &mut self.x_old1);
        self.x_old1.copy_from_slice(x);
        x.copy_from_slice(&sol.x);
        self.iteration += 1;
        let step = MmaStep {
            change,
            kkt_residual: kkt.norm2,
            kkt_residual_max: kkt.max,
            subproblem_iterations: sol.iterations,
            subproblem_kkt: sub_kkt.norm2,
            subproblem_status: sol.status,
            subproblem_time: sol.solve_time,
            lambda: sol.mult.lambda.clone(),
            y: sol.mult.y.clone(),
            z: sol.mult.z,
            predicted_f0: sub.model_objective(x),
        };
        self.multipliers = sol.mult;
        Ok(step)
    }
}
