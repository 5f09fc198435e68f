//! Smoothed Heaviside projection (tanh form) and β-continuation.
//!
//! ```text
//!   P(x) = (tanh(βη) + tanh(β(x − η))) / (tanh(βη) + tanh(β(1 − η))),
//!   P'(x) = β (1 − tanh²(β(x − η))) / (tanh(βη) + tanh(β(1 − η))),
//! ```
//!
//! Wang, Lazarov & Sigmund 2011, "On projection methods, convergence and
//! robust formulations in topology optimization", SMO 43, eq. (8).
//! `P(0) = 0`, `P(1) = 1`, `P(η) = tanh(βη) / (tanh(βη) + tanh(β(1−η)))`, and
//! `P → x` as `β → 0`, `P → H(x − η)` as `β → ∞`.

use crate::OptError;

/// The smoothed Heaviside projection with threshold `eta` and sharpness
/// `beta`, see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeavisideProjection {
    /// Threshold η ∈ [0, 1].
    pub eta: f64,
    /// Sharpness β > 0.
    pub beta: f64,
}

impl HeavisideProjection {
    /// Creates a projection after checking `0 <= eta <= 1` and `beta > 0`
    /// (both finite).
    pub fn new(eta: f64, beta: f64) -> Result<Self, OptError> {
        if !(eta.is_finite() && (0.0..=1.0).contains(&eta)) {
            return Err(OptError::InvalidParameter {
                name: "eta",
                value: eta,
                reason: "the threshold must lie in [0, 1]",
            });
        }
        if !(beta.is_finite() && beta > 0.0) {
            return Err(OptError::InvalidParameter {
                name: "beta",
                value: beta,
                reason: "the sharpness must be finite and > 0",
            });
        }
        Ok(Self { eta, beta })
    }

    /// Denominator `tanh(βη) + tanh(β(1 − η))`.
    fn denom(&self) -> f64 {
        (self.beta * self.eta).tanh() + (self.beta * (1.0 - self.eta)).tanh()
    }

    /// `P(x)` for a single value (Wang, Lazarov & Sigmund 2011, eq. 8).
    pub fn value(&self, x: f64) -> f64 {
        ((self.beta * self.eta).tanh() + (self.beta * (x - self.eta)).tanh()) / self.denom()
    }

    /// `P'(x)` for a single value.
    pub fn slope(&self, x: f64) -> f64 {
        let t = (self.beta * (x - self.eta)).tanh();
        self.beta * (1.0 - t * t) / self.denom()
    }

    /// `out_e = P(x_e)`.
    ///
    /// # Panics
    /// If `x.len() != out.len()`.
    pub fn project(&self, x: &[f64], out: &mut [f64]) {
        assert_eq!(
            x.len(),
            out.len(),
            "HeavisideProjection::project: length mismatch"
        );
        for (o, &xi) in out.iter_mut().zip(x) {
            *o = self.value(xi);
        }
    }

    /// `out_e = P'(x_e) = β sech²(β(x_e − η)) / (tanh(βη) + tanh(β(1 − η)))`,
    /// the diagonal of the Jacobian (chain rule `∂f/∂x = P'(x) ∂f/∂P`).
    ///
    /// # Panics
    /// If `x.len() != out.len()`.
    pub fn derivative(&self, x: &[f64], out: &mut [f64]) {
        assert_eq!(
            x.len(),
            out.len(),
            "HeavisideProjection::derivative: length mismatch"
        );
        for (o, &xi) in out.iter_mut().zip(x) {
            *o = self.slope(xi);
        }
    }
}

/// β-continuation: start at `beta_start`, multiply by `factor` whenever the
/// caller decides the design has settled, never exceed `beta_max`
/// (the usual doubling scheme, e.g. Wang, Lazarov & Sigmund 2011, §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continuation {
    /// Initial sharpness.
    pub beta_start: f64,
    /// Final sharpness.
    pub beta_max: f64,
    /// Multiplier applied at each raise (> 1; 2 = doubling).
    pub factor: f64,
    /// Minimum number of optimiser iterations between two raises.
    pub min_interval: usize,
    /// Raise early (after `min_interval`) once the design change drops below
    /// this value; otherwise raise after `max_interval` iterations.
    pub change_tol: f64,
    /// Maximum number of optimiser iterations spent at one β.
    pub max_interval: usize,
}

impl Default for Continuation {
    /// β = 1, 2, 4, …, 32; at least 20 and at most 50 iterations per step,
    /// stepping early once max |Δx| < 0.01.
    fn default() -> Self {
        Self {
            beta_start: 1.0,
            beta_max: 32.0,
            factor: 2.0,
            min_interval: 20,
            change_tol: 1e-2,
            max_interval: 50,
        }
    }
}

impl Continuation {
    /// The schedule of a design's optimisation: β = 1, 2, 4, … up to `beta_max`, at least
    /// 10 and at most max_iterations/(levels + 2) iterations per level (levels =
    /// ⌈log₂ beta_max⌉), stepping early once the design change falls below 0.01.
    pub fn doubling(beta_max: f64, max_iterations: usize) -> Continuation {
        let levels = beta_max.max(1.0).log2().ceil() as usize;
        Continuation {
            beta_start: 1.0,
            beta_max,
            factor: 2.0,
            min_interval: 10,
            change_tol: 1e-2,
            max_interval: (max_iterations / (levels + 2)).max(10),
        }
    }

    /// The next sharpness after `beta`: `Some(min(factor·beta, beta_max))`, or
    /// `None` when `beta` has already reached `beta_max` (continuation over).
    pub fn next_beta(&self, beta: f64) -> Option<f64> {
        if beta >= self.beta_max || self.factor <= 1.0 {
            None
        } else {
            Some((beta * self.factor).min(self.beta_max))
        }
    }

    /// Whether to raise β now, given the number of iterations done at the
    /// current β and the last design change (max |Δx|).
    pub fn should_raise(&self, iterations_at_beta: usize, change: f64) -> bool {
        iterations_at_beta >= self.max_interval
            || (iterations_at_beta >= self.min_interval && change < self.change_tol)
    }
}
