//! Consistent tangent: the assembled tangent matches central finite
//! differences of the assembled internal force at a deformed, actuated state, and Newton
//! converges quadratically near the solution.

use lce_fem::assembly::{Assembler, TangentForm};
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::rotation::exp_so3;
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

/// The test plate, clamped at x = 0.
fn model(nx: usize, ny: usize) -> ShellModel {
    plate(nx, ny, true)
}

/// A 10 × 3 lit plate with an oblique director, clamped at x = 0 or not supported at all.
fn plate(nx: usize, ny: usize, clamped: bool) -> ShellModel {
    let mesh = Mesh::rectangle(10.0, 3.0, nx, ny, CellKind::Tri);
    let supports: Vec<Support> = if clamped {
        vec![Support {
            nodes: mesh.node_sets["x_min"].clone(),
            kind: SupportKind::Clamped,
        }]
    } else {
        Vec::new()
    };
    ShellModel::new(
        mesh,
        0.5,
        Material {
            young: 100.0,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel: -0.05,
            strain_perpendicular: 0.02,
            profile: PenetrationProfile::Exponential {
                penetration_depth: 0.1,
            },
        },
        30.0,
        &supports,
        &[],
    )
    .unwrap()
}

/// A strongly deformed state: the strip rolled about y by up to 1.5 rad, plus noise.
fn deformed(model: &ShellModel, rng: &mut impl Rng) -> ShellState {
    let mut s = ShellState::reference(&model.mesh);
    for (n, p) in model.mesh.nodes.iter().enumerate() {
        let t = 0.15 * p[0];
        let r = 1.0 / 0.15;
        s.positions[n] = Vector3::new(r * t.sin(), p[1], r * (1.0 - t.cos()))
            + Vector3::from_fn(|_, _| rng.random_range(-0.05..0.05));
        s.rotations[n] = exp_so3(
            &(Vector3::new(0.0, -t, 0.0) + Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1))),
        );
    }
    s
}

#[test]
fn assembled_tangent_matches_central_differences() {
    let model = model(4, 2);
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let state = deformed(&model, &mut rng);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.0..1.0))
        .collect();
    let scales = model.element_scales(&illum, 0.8);
    let mut asm = Assembler::new(&model);
    asm.form = TangentForm::Full;
    asm.evaluate(&model, &state, &scales, 0.8, true);
    let k = asm.tangent().to_dense();
    let n = model.n_equations;
    let h = 1e-6;
    let mut max_err: f64 = 0.0;
    let kmax = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(k[(i, j)].abs()));
    for col in 0..n {
        let mut e = vec![0.0; n];
        e[col] = h;
        let mut sp = state.clone();
        sp.apply_increment(&model, &e, 1.0);
        let mut sm = state.clone();
        sm.apply_increment(&model, &e, -1.0);
        let rp = asm.evaluate(&model, &sp, &scales, 0.8, false).residual;
        let rm = asm.evaluate(&model, &sm, &scales, 0.8, false).residual;
        for row in 0..n {
            let fd = (rp[row] - rm[row]) / (2.0 * h);
            max_err = max_err.max((fd - k[(row, col)]).abs());
        }
    }
    let rel = max_err / kmax;
    eprintln!("max |K - K_fd| / max |K| = {rel:e}");
    assert!(rel < 1e-6, "{rel:e}");
}

#[test]
fn newton_converges_quadratically_near_the_solution() {
    // With no external moments the solver factorises the symmetric part of the tangent (its
    // skew part vanishes at equilibrium); Newton must still converge quadratically.
    use lce_fem::multilevel::EquilibriumSolver;
    use lce_fem::solver::{NewtonSettings, Start};
    // One full-load Newton solve from the equilibrium under 0.99 of the light, so that the
    // iterations do not depend on how the load-stepping schedule splits the load.
    let model = model(16, 2);
    let settings = NewtonSettings {
        load_steps: 4,
        tolerance: 1e-14,
        max_iterations: 40,
        // plain Newton: the secant steps would finish the last iterations instead
        secant_steps: 0,
        ..Default::default()
    };
    let near = EquilibriumSolver::new(&model, settings)
        .unwrap()
        .solve(
            &model,
            &vec![0.99; model.n_cells()],
            Start::Cold,
            &mut |_| {},
        )
        .unwrap();
    assert_eq!(near.status, lce_fem::solver::SolveStatus::Converged);
    let illum = vec![1.0; model.n_cells()];
    let mut last = Vec::new();
    let start = Start::Warm {
        state: near.state,
        reuse_factorisation: false,
    };
    let eq = EquilibriumSolver::new(&model, settings)
        .unwrap()
        .solve(&model, &illum, start, &mut |s| {
            if s.converged {
                last = s.residuals.clone();
            }
        })
        .unwrap();
    assert_eq!(eq.status, lce_fem::solver::SolveStatus::Converged);
    // orders p_k = log(r_{k+1}/r_k) / log(r_k/r_{k-1}) over the iterations whose residuals
    // are well above round-off (1e-9 of the first; the last residual, 4e-11 of the first,
    // sits at the round-off floor). The start is close enough for the whole sequence to be
    // in the asymptotic range: 1.2e-2, 1.4e-3, 2.5e-5, 4.5e-9 give orders 1.9 and 2.2.
    let r0 = last[0];
    let rs: Vec<f64> = last.iter().copied().filter(|r| *r > 1e-9 * r0).collect();
    let orders: Vec<f64> = rs
        .windows(3)
        .map(|w| (w[2] / w[1]).ln() / (w[1] / w[0]).ln())
        .collect();
    eprintln!("residuals {last:?} orders {orders:?}");
    assert!(
        !orders.is_empty(),
        "not enough iterations in the asymptotic range: {last:?}"
    );
    assert!(orders.iter().all(|p| *p >= 1.8), "orders {orders:?}");
}

#[test]
fn load_increments_reuse_the_factorisation_the_previous_one_ended_with() {
    // An increment's first (Euler) step uses the tangent of the converged state it starts
    // from; the previous increment ended by factorising exactly that tangent, so plain
    // Newton factorises once per iteration except at the first iteration of every attempt
    // that follows a converged one.
    use lce_fem::linear::SparseSolver;
    use lce_fem::multilevel::EquilibriumSolver;
    use lce_fem::solver::{NewtonSettings, SolveStatus, Start};
    let model = model(16, 2);
    let mut solver = EquilibriumSolver::new(
        &model,
        NewtonSettings {
            load_steps: 20,
            secant_steps: 0,
            ..Default::default()
        },
    )
    .unwrap();
    let mut attempts = Vec::new();
    let eq = solver
        .solve(&model, &vec![1.0; model.n_cells()], Start::Cold, &mut |s| {
            attempts.push(s.converged)
        })
        .unwrap();
    let factorisations = solver.newton.linear.timings().factorisations;
    assert_eq!(eq.status, SolveStatus::Converged);
    let reused = attempts.windows(2).filter(|w| w[0]).count();
    eprintln!(
        "{} attempts {attempts:?}, {} iterations, {} factorisations",
        attempts.len(),
        eq.iterations,
        factorisations
    );
    assert!(reused >= 2, "{attempts:?}");
    assert_eq!(factorisations, eq.iterations - reused);
}

#[test]
fn assembly_is_bitwise_identical_for_one_and_two_threads() {
    let model = model(12, 4);
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let state = deformed(&model, &mut rng);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.0..1.0))
        .collect();
    let scales = model.element_scales(&illum, 1.0);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut asm = Assembler::new(&model);
            let ev = asm.evaluate(&model, &state, &scales, 1.0, true);
            let mut k = asm.tangent_upper().val().to_vec();
            asm.form = TangentForm::Full;
            asm.evaluate(&model, &state, &scales, 1.0, true);
            k.extend_from_slice(asm.tangent().val());
            (ev.residual, k, ev.energy)
        })
    };
    let (r1, k1, e1) = run(1);
    let (r2, k2, e2) = run(2);
    assert!(r1.iter().zip(&r2).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(k1.iter().zip(&k2).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(e1.to_bits(), e2.to_bits());
}

#[test]
fn rigid_motion_restraint_check() {
    let mesh = Mesh::rectangle(10.0, 3.0, 4, 2, CellKind::Tri);
    let mk = |supports: Vec<Support>| {
        ShellModel::new(
            mesh.clone(),
            0.5,
            Material {
                young: 100.0,
                poisson: 0.3,
            },
            Actuation {
                strain_parallel: 0.0,
                strain_perpendicular: 0.0,
                profile: PenetrationProfile::Uniform,
            },
            0.0,
            &supports,
            &[],
        )
        .unwrap()
        .restrains_rigid_motion()
    };
    let edge = mesh.node_sets["x_min"].clone();
    assert!(mk(vec![Support {
        nodes: edge.clone(),
        kind: SupportKind::Clamped
    }]));
    // a pinned straight edge leaves the rotation about that edge free
    assert!(!mk(vec![Support {
        nodes: edge.clone(),
        kind: SupportKind::Pinned
    }]));
    assert!(!mk(vec![Support {
        nodes: vec![0],
        kind: SupportKind::Pinned
    }]));
    assert!(!mk(vec![]));
    // three non-collinear pinned nodes restrain everything
    assert!(mk(vec![Support {
        nodes: vec![0, 4, 14],
        kind: SupportKind::Pinned
    }]));
}

#[test]
fn assembled_energy_and_force_are_objective() {
    // no supports: every DOF is an equation, so the full internal force is visible
    let model = plate(4, 2, false);
    let mut rng = rand::rngs::StdRng::seed_from_u64(9);
    let state = deformed(&model, &mut rng);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.0..1.0))
        .collect();
    let scales = model.element_scales(&illum, 1.0);
    let mut asm = Assembler::new(&model);
    let base = asm.evaluate(&model, &state, &scales, 1.0, false);
    for (axis, angle) in [
        (Vector3::new(0.2, -0.9, 0.4), 2.1),
        (Vector3::new(0.0, 0.0, 1.0), std::f64::consts::PI),
        (Vector3::new(1.0, 0.0, 0.0), std::f64::consts::PI),
    ] {
        let q = exp_so3(&(axis.normalize() * angle));
        let t = Vector3::new(4.0, -7.0, 1.5);
        let mut moved = state.clone();
        for n in 0..moved.positions.len() {
            moved.positions[n] = q * state.positions[n] + t;
            moved.rotations[n] = q * state.rotations[n];
        }
        let ev = asm.evaluate(&model, &moved, &scales, 1.0, false);
        assert!(
            (ev.energy - base.energy).abs() <= 1e-10 * base.energy.abs(),
            "energy"
        );
        let fnorm = base.residual.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut err: f64 = 0.0;
        for b in 0..base.residual.len() / 3 {
            let f = Vector3::new(
                base.residual[3 * b],
                base.residual[3 * b + 1],
                base.residual[3 * b + 2],
            );
            let g = Vector3::new(
                ev.residual[3 * b],
                ev.residual[3 * b + 1],
                ev.residual[3 * b + 2],
            );
            err = err.max((g - q * f).norm());
        }
        assert!(
            err <= 1e-10 * fnorm,
            "force not rotated: {err:e} vs {fnorm:e}"
        );
    }
}

/// The reference force of the Newton tolerance, built from the element forces under unit
/// actuation (linear in the actuation), equals the norm of the residual assembled at the
/// reference state under the actual, non-uniform illumination.
#[test]
fn reference_force_without_assembly_matches_the_assembled_one() {
    use lce_fem::statics::StaticShell;
    let model = model(6, 3);
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let illumination: Vec<f64> = (0..model.n_cells()).map(|_| rng.random::<f64>()).collect();
    let shell = StaticShell::new(&model, None).unwrap();
    let mut asm = Assembler::new(&model);
    let reference = ShellState::reference(&model.mesh);
    let ev = asm.evaluate(
        &model,
        &reference,
        &model.element_scales(&illumination, 1.0),
        0.0,
        false,
    );
    let assembled = ev.residual.iter().map(|r| r * r).sum::<f64>().sqrt();
    let cached = shell.reference_force(&model, &illumination);
    assert!(assembled > 0.0);
    assert!(
        (cached - assembled).abs() <= 1e-12 * assembled,
        "{cached} vs {assembled}"
    );
}
