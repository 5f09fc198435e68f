//! The cylindrical arc-length method (docs/theory.md §6, "Path following") on a problem with
//! an exact path through two limit points and a snap-back: a shallow two-bar (von Mises)
//! truss loaded through a soft spring.

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use lce_fem::linear::{LdltSolver, LuSolver, SparseSolver};
use lce_fem::nonlinear::{NonlinearProblem, Residual};
use lce_fem::solver::{
    constraint_root, next_length, predictor_sign, ArcLengthSettings, Newton, NewtonSettings,
    SolveStatus,
};

/// Half span a, rise h and axial stiffness EA of the truss; stiffness k of the spring.
const A: f64 = 1.0;
const H: f64 = 0.2;
const EA: f64 = 1000.0;
const K: f64 = 20.0;

/// The truss's vertical resistance g(w) at apex deflection w (downwards), exact for
/// straight bars: g = 2EA (L0 − L)(h − w)/(L0 L), L = √(a² + (h − w)²).
fn g(w: f64) -> f64 {
    let l0 = (A * A + H * H).sqrt();
    let l = (A * A + (H - w) * (H - w)).sqrt();
    2.0 * EA * (l0 - l) * (H - w) / (l0 * l)
}

/// g′(w) = (2EA/L0) [(h − w)² L0/L³ − (L0/L − 1)].
fn dg(w: f64) -> f64 {
    let l0 = (A * A + H * H).sqrt();
    let l = (A * A + (H - w) * (H - w)).sqrt();
    2.0 * EA / l0 * ((H - w) * (H - w) * l0 / (l * l * l) - (l0 / l - 1.0))
}

/// A root of f in [lo, hi] (f(lo), f(hi) of opposite signs) by bisection to round-off.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The state (v, w): the load point's and the apex's deflections. The load λ acts at the
/// load point, which pushes the apex through the spring: r_v = k(v − w) − λ,
/// r_w = g(w) − k(v − w). The spring is softer than −min g′ = −g′(h), so v snaps back.
struct SpringTruss {
    pattern: SymbolicSparseColMat<usize>,
    /// [[k, −k], [−k, g′ + k]] by columns: its upper triangle (for LDLᵀ) or all of it (LU).
    values: Vec<f64>,
    full: bool,
}

impl SpringTruss {
    fn new(full: bool) -> Self {
        let pattern = if full {
            SymbolicSparseColMat::new_checked(2, 2, vec![0, 2, 4], None, vec![0, 1, 0, 1])
        } else {
            SymbolicSparseColMat::new_checked(2, 2, vec![0, 1, 3], None, vec![0, 0, 1])
        };
        SpringTruss {
            values: vec![0.0; pattern.row_idx().len()],
            pattern,
            full,
        }
    }
}

impl NonlinearProblem for SpringTruss {
    type State = [f64; 2];

    fn initial_state(&self) -> [f64; 2] {
        [0.0, 0.0]
    }

    fn evaluate(&mut self, u: &[f64; 2], load_factor: f64, tangent: bool) -> Residual {
        let [v, w] = *u;
        if tangent {
            self.values = if self.full {
                vec![K, -K, -K, dg(w) + K]
            } else {
                vec![K, -K, dg(w) + K]
            };
        }
        Residual {
            residual: vec![K * (v - w) - load_factor, g(w) - K * (v - w)],
            floor: 0.0,
            energy: 0.0,
        }
    }

    fn tangent(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.pattern.as_ref(), &self.values)
    }

    fn update(&self, u: &mut [f64; 2], increment: &[f64], step: f64) {
        u[0] += step * increment[0];
        u[1] += step * increment[1];
    }

    fn reference(&self) -> f64 {
        1.0
    }

    fn noise_floor(&self) -> f64 {
        1e-13
    }

    fn correction_limit(&self) -> f64 {
        1e8
    }
}

fn traced<L: SparseSolver>(linear: L, full: bool) {
    let w_max = bisect(dg, 0.0, H);
    let w_min = 2.0 * H - w_max;
    let limit = g(w_max);
    assert!(limit > 2.0 && limit < 4.0, "limit load {limit}");
    assert!(K < -dg(H), "the spring is soft enough to snap back");
    // the levels: two before the limit point, one on the stiff branch beyond the snap
    let levels = [1.0, 2.0, 5.0];
    let settings = NewtonSettings {
        tolerance: 1e-12,
        ..Default::default()
    };
    let mut newton = Newton::new(settings, linear);
    let arc = ArcLengthSettings {
        initial_increment: 0.1,
        max_length: 1.0,
        ..Default::default()
    };
    let mut path = Vec::new();
    let trace = newton
        .follow_path(
            &mut SpringTruss::new(full),
            &arc,
            &levels,
            &mut |step, u| path.push((step.load_factor, *u)),
        )
        .unwrap();
    assert_eq!(trace.status, SolveStatus::Converged, "{:?}", trace.status);
    assert_eq!(trace.levels.len(), 3);
    for (eq, &level) in trace.levels.iter().zip(&levels) {
        let (lo, hi) = if level < limit {
            (0.0, w_max)
        } else {
            (2.0 * H, 10.0 * H)
        };
        let w = bisect(|w| g(w) - level, lo, hi);
        let v = w + level / K;
        assert_eq!(eq.load_factor, level);
        let [ev, ew] = eq.state;
        assert!(
            (ew - w).abs() < 1e-10 && (ev - v).abs() < 1e-10,
            "λ {level}: {ev} {ew}, exact {v} {w}"
        );
    }
    // every point of the path is an equilibrium: λ = g(w) = k(v − w), never above the limit
    for &(lambda, [v, w]) in &path {
        assert!((lambda - g(w)).abs() < 1e-9 && (lambda - K * (v - w)).abs() < 1e-9);
    }
    let top = path.iter().fold(f64::MIN, |m, p| m.max(p.0));
    let below_limit: Vec<f64> = path
        .iter()
        .filter(|p| p.1[1] < w_min)
        .map(|p| p.0)
        .collect();
    let highest_before = below_limit.iter().fold(f64::MIN, |m, l| m.max(*l));
    assert!(
        highest_before <= limit + 1e-12 && highest_before > 0.99 * limit,
        "{highest_before} of {limit}"
    );
    assert!(top >= 5.0);
    // two limit points: the maximum g(w*) and the minimum −g(w*) (g(2h − w) = −g(w))
    assert_eq!(trace.limit_points.len(), 2, "{:?}", trace.limit_points);
    assert!((trace.limit_points[0] - limit).abs() < 0.01 * limit);
    assert!((trace.limit_points[1] + limit).abs() < 0.01 * limit);
    // the apex went on while the load point came back: the snap-back was followed
    let back = path
        .windows(2)
        .any(|p| p[1].1[0] < p[0].1[0] && p[1].1[1] > p[0].1[1]);
    assert!(back, "no snap-back on the path");
}

#[test]
fn arc_length_follows_the_truss_through_its_limit_points_and_snap_back() {
    traced(LdltSolver::new(), false);
    traced(LuSolver::new(), true);
}

#[test]
fn the_constraint_root_keeps_the_arc_length() {
    // |Δu + δu_r + δλ δu_t| = Δl for the root chosen, and the root turns with Δu
    let increment = [0.3, 0.4];
    let du_r = [0.01, -0.02];
    let du_t = [1.0, 2.0];
    let dl = constraint_root(&increment, &du_r, &du_t, 0.5).unwrap();
    let x = [
        increment[0] + du_r[0] + dl * du_t[0],
        increment[1] + du_r[1] + dl * du_t[1],
    ];
    assert!(((x[0] * x[0] + x[1] * x[1]).sqrt() - 0.5).abs() < 1e-15);
    assert!(x[0] * increment[0] + x[1] * increment[1] > 0.0);
    // no real root: the circle of radius Δl misses the line
    assert!(constraint_root(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0], 0.5).is_none());
    assert_eq!(predictor_sign(None, &du_t), 1.0);
    assert_eq!(predictor_sign(Some(&[-1.0, 0.0]), &du_t), -1.0);
    assert_eq!(next_length(1.0, 20, 5, 0.1, 10.0), 0.5);
    assert_eq!(next_length(1.0, 1, 4, 0.1, 1.5), 1.5);
    assert_eq!(next_length(1.0, 5, 5, 0.1, 10.0), 1.0);
}
