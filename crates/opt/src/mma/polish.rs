//! Newton polish of an interior-point solution of the MMA subproblem.
//!
//! Clarabel solves the cone program to its tolerances, but the MMA iterate
//! `x` recovered from the cone variables is less accurate than the
//! multipliers: the position along each hyperbola `ŵ·û = 1` is only weakly
//! determined near the cone boundary. Measured (tests and
//! `examples/bench_mma.rs` data): at gap/feasibility tolerance 1e-9 the raw
//! solution has subproblem KKT residuals of 3e-9–2e-7 and |Δx| up to 3e-6,
//! and MMA driven by raw solutions stalls at original-problem KKT residuals
//! of 1e-6–7e-5 (Svanberg's toy problem: 6.8e-5 after 13 iterations, against
//! 1.8e-9 with the polish), needing about twice the interior-point
//! iterations; tighter tolerances mostly end in `AlmostSolved`. We therefore
//! keep the active set Clarabel found and solve the subproblem's optimality
//! conditions on it exactly, through its separable Lagrangian dual
//! (Svanberg 1987, §4; Fleury 1989, "CONLIN"):
//!
//! For fixed λ ≥ 0 the Lagrangian is minimised in closed form per variable,
//!
//! ```text
//!   P_j = p0_j + Σ_i λ_i p_ij,   Q_j = q0_j + Σ_i λ_i q_ij,
//!   x_j(λ) = clamp((√P_j L_j + √Q_j U_j) / (√P_j + √Q_j), α_j, β_j),
//! ```
//!
//! (the root of `P/(U−x)² = Q/(x−L)²`). On the active set `A` the
//! conditions `f̂_i(x(λ)) − a_i z − y_i = b_i` (i ∈ A), and `Σ a_i λ_i = a0`
//! when `z > 0`, form a square system in `(λ_A, y, z)` whose Jacobian
//! follows from implicit differentiation of `∂ψ/∂x_j = 0`:
//!
//! ```text
//!   ∂f̂_i/∂λ_k = −Σ_{j free} g'_ij g'_kj / φ'_j,
//!   g'_ij = p_ij/(U−x)² − q_ij/(x−L)²,   φ'_j = 2P_j/(U−x)³ + 2Q_j/(x−L)³.
//! ```
//!
//! Newton's method started at Clarabel's λ converges in a few steps. The
//! result is accepted only if every sign condition holds and the
//! subproblem's KKT residual decreased; otherwise Clarabel's solution stands.

use super::subproblem::{MmaSubproblem, SubproblemSolution};
use super::MmaMultipliers;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Kind {
    /// Constraint inactive: λ_i = 0.
    Inactive,
    /// Active, λ_i unknown.
    Lambda,
    /// Active with `d_i = 0` and `y_i > 0`: λ_i = c_i fixed, y_i unknown.
    Elastic,
}

/// Values derived from λ: x(λ), f̂(x), the dual Hessian block and the
/// stationarity derivative dψ/dx (for the bound multipliers).
struct Eval {
    x: Vec<f64>,
    fhat: Vec<f64>,
    /// `H_ik = −Σ_j g'_ij g'_kj / φ'_j` (m × m, row-major).
    h: Vec<f64>,
    dpsi: Vec<f64>,
}

/// Per-chunk partial results: x, dψ/dx, f̂ (m) and H (m × m).
type ChunkPart = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

fn evaluate(sub: &MmaSubproblem, lam: &[f64]) -> Eval {
    let (n, m) = (sub.n, sub.m);
    const CHUNK: usize = 4096;
    // Per chunk: x, dpsi, partial fhat (m) and partial H (m*m).
    let parts: Vec<ChunkPart> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let j0 = c * CHUNK;
            let j1 = (j0 + CHUNK).min(n);
            let mut xs = Vec::with_capacity(j1 - j0);
            let mut dps = Vec::with_capacity(j1 - j0);
            let mut fh = vec![0.0; m];
            let mut hh = vec![0.0; m * m];
            let mut gp = vec![0.0; m];
            for j in j0..j1 {
                let mut pp = sub.p0[j];
                let mut qq = sub.q0[j];
                for i in 0..m {
                    pp += lam[i] * sub.p[i * n + j];
                    qq += lam[i] * sub.q[i * n + j];
                }
                let (sp, sq) = (pp.sqrt(), qq.sqrt());
                let (l, u) = (sub.low[j], sub.upp[j]);
                let xu = (sp * l + sq * u) / (sp + sq);
                let x = xu.clamp(sub.alpha[j], sub.beta[j]);
                let free = x == xu;
                let ux = u - x;
                let xl = x - l;
                let (ux2, xl2) = (ux * ux, xl * xl);
                dps.push(pp / ux2 - qq / xl2);
                for i in 0..m {
                    let (pij, qij) = (sub.p[i * n + j], sub.q[i * n + j]);
                    fh[i] += pij / ux + qij / xl;
                    gp[i] = pij / ux2 - qij / xl2;
                }
                if free {
                    let phi = 2.0 * pp / (ux2 * ux) + 2.0 * qq / (xl2 * xl);
                    for i in 0..m {
                        let gi = gp[i] / phi;
                        for k in 0..m {
                            hh[i * m + k] -= gi * gp[k];
                        }
                    }
                }
                xs.push(x);
            }
            (xs, dps, fh, hh)
        })
        .collect();
    let mut x = Vec::with_capacity(n);
    let mut dpsi = Vec::with_capacity(n);
    let mut fhat = vec![0.0; m];
    let mut h = vec![0.0; m * m];
    for (xs, dps, fh, hh) in parts {
        x.extend(xs);
        dpsi.extend(dps);
        for i in 0..m {
            fhat[i] += fh[i];
        }
        for k in 0..m * m {
            h[k] += hh[k];
        }
    }
    Eval { x, fhat, h, dpsi }
}

/// Attempts to polish `sol` (see module docs). Returns `None` if the
/// polished point is not better or violates a sign condition.
pub(crate) fn polish(sub: &MmaSubproblem, sol: &SubproblemSolution) -> Option<SubproblemSolution> {
    let m = sub.m;
    let mu0 = &sol.mult;
    // Active set from complementarity pairs of Clarabel's solution.
    let kinds: Vec<Kind> = (0..m)
        .map(|i| {
            if sub.d[i] == 0.0 && mu0.y[i] > mu0.mu[i] {
                Kind::Elastic
            } else if mu0.lambda[i] > mu0.s[i] {
                Kind::Lambda
            } else {
                Kind::Inactive
            }
        })
        .collect();
    let z_active = mu0.z > mu0.zet;

    let mut lam: Vec<f64> = (0..m)
        .map(|i| match kinds[i] {
            Kind::Inactive => 0.0,
            Kind::Lambda => mu0.lambda[i],
            Kind::Elastic => sub.c[i],
        })
        .collect();
    let mut yel: Vec<f64> = (0..m)
        .map(|i| {
            if kinds[i] == Kind::Elastic {
                mu0.y[i]
            } else {
                0.0
            }
        })
        .collect();
    let mut z = if z_active { mu0.z } else { 0.0 };

    // unknown layout: one per active constraint (λ_i or y_i), then z.
    let act: Vec<usize> = (0..m).filter(|&i| kinds[i] != Kind::Inactive).collect();
    let nu = act.len() + usize::from(z_active);
    let y_of = |i: usize, lam: &[f64], yel: &[f64]| -> f64 {
        match kinds[i] {
            Kind::Elastic => yel[i],
            _ if sub.d[i] > 0.0 => ((lam[i] - sub.c[i]) / sub.d[i]).max(0.0),
            _ => 0.0,
        }
    };
    let scale = 1.0 + sub.b.iter().fold(0.0f64, |a, v| a.max(v.abs())) + sub.a0;
    let residual = |ev: &Eval, lam: &[f64], yel: &[f64], z: f64| -> Vec<f64> {
        let mut f = Vec::with_capacity(nu);
        for &i in &act {
            f.push(ev.fhat[i] - sub.a[i] * z - y_of(i, lam, yel) - sub.b[i]);
        }
        if z_active {
            f.push(sub.a0 - (0..m).map(|k| sub.a[k] * lam[k]).sum::<f64>());
        }
        f
    };
    let norm = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>().sqrt();

    let mut ev = evaluate(sub, &lam);
    let mut f = residual(&ev, &lam, &yel, z);
    let mut fnorm = norm(&f);
    for _ in 0..30 {
        if fnorm <= 1e-14 * scale {
            break;
        }
        // Jacobian
        let mut jac = DMatrix::<f64>::zeros(nu, nu);
        for (r, &i) in act.iter().enumerate() {
            for (cidx, &k) in act.iter().enumerate() {
                jac[(r, cidx)] = match kinds[k] {
                    Kind::Lambda => {
                        let mut v = ev.h[i * m + k];
                        if i == k && sub.d[i] > 0.0 && lam[i] > sub.c[i] {
                            v -= 1.0 / sub.d[i];
                        }
                        v
                    }
                    Kind::Elastic => {
                        if i == k {
                            -1.0
                        } else {
                            0.0
                        }
                    }
                    Kind::Inactive => unreachable!(),
                };
            }
            if z_active {
                jac[(r, nu - 1)] = -sub.a[i];
            }
        }
        if z_active {
            for (cidx, &k) in act.iter().enumerate() {
                if kinds[k] == Kind::Lambda {
                    jac[(nu - 1, cidx)] = -sub.a[k];
                }
            }
        }
        let rhs = -DVector::from_vec(f.clone());
        let step = jac.lu().solve(&rhs)?;
        // backtracking on ‖F‖
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let mut lam_t = lam.clone();
            let mut yel_t = yel.clone();
            let mut z_t = z;
            for (cidx, &k) in act.iter().enumerate() {
                match kinds[k] {
                    Kind::Lambda => lam_t[k] += t * step[cidx],
                    Kind::Elastic => yel_t[k] += t * step[cidx],
                    Kind::Inactive => {}
                }
            }
            if z_active {
                z_t += t * step[nu - 1];
            }
            // λ must stay ≥ 0 so that P, Q > 0
            if lam_t.iter().any(|&l| l < 0.0) {
                t *= 0.5;
                continue;
            }
            let ev_t = evaluate(sub, &lam_t);
            let f_t = residual(&ev_t, &lam_t, &yel_t, z_t);
            let fn_t = norm(&f_t);
            if fn_t < fnorm || fn_t <= 1e-14 * scale {
                lam = lam_t;
                yel = yel_t;
                z = z_t;
                ev = ev_t;
                f = f_t;
                fnorm = fn_t;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if fnorm.is_nan() || fnorm > 1e-9 * scale {
        return None;
    }

    // assemble multipliers and check sign conditions
    let tol = 1e-10 * scale;
    let y: Vec<f64> = (0..m).map(|i| y_of(i, &lam, &yel)).collect();
    let mut s = vec![0.0; m];
    for i in 0..m {
        if kinds[i] == Kind::Inactive {
            s[i] = sub.b[i] + sub.a[i] * z + y[i] - ev.fhat[i];
        }
    }
    let mu: Vec<f64> = (0..m)
        .map(|i| sub.c[i] + sub.d[i] * y[i] - lam[i])
        .collect();
    let zet = if z_active {
        0.0
    } else {
        sub.a0 - (0..m).map(|k| sub.a[k] * lam[k]).sum::<f64>()
    };
    let bad = |v: f64| v < -tol;
    if lam.iter().any(|&v| bad(v))
        || y.iter().any(|&v| bad(v))
        || s.iter().any(|&v| bad(v))
        || mu.iter().any(|&v| bad(v))
        || bad(z)
        || bad(zet)
    {
        return None;
    }
    let n = sub.n;
    let mut xsi = vec![0.0; n];
    let mut eta = vec![0.0; n];
    for j in 0..n {
        if ev.x[j] == sub.alpha[j] && ev.dpsi[j] > 0.0 {
            xsi[j] = ev.dpsi[j];
        } else if ev.x[j] == sub.beta[j] && ev.dpsi[j] < 0.0 {
            eta[j] = -ev.dpsi[j];
        }
    }
    let mult = MmaMultipliers {
        lambda: lam.iter().map(|v| v.max(0.0)).collect(),
        y: y.iter().map(|v| v.max(0.0)).collect(),
        z: z.max(0.0),
        xsi,
        eta,
        mu: mu.iter().map(|v| v.max(0.0)).collect(),
        zet: zet.max(0.0),
        s: s.iter().map(|v| v.max(0.0)).collect(),
    };
    let polished = SubproblemSolution {
        x: ev.x,
        mult,
        iterations: sol.iterations,
        status: sol.status.clone(),
        solve_time: sol.solve_time,
    };
    let before = sub.kkt_residual(&sol.x, &sol.mult).norm2;
    let after = sub.kkt_residual(&polished.x, &polished.mult).norm2;
    if after <= before {
        Some(polished)
    } else {
        None
    }
}
