//! The static equilibrium of a shell model under illumination and a load factor
//! (docs/theory.md §6) as a `NonlinearProblem`: r(u, λ) = f_int(u, λ I) − λ f_ext over the
//! free equations, the illumination I and the external loads scaled together by λ.

use faer::sparse::SparseColMatRef;
use nalgebra::Vector3;
use rayon::prelude::*;

use crate::assembly::{gather_nodes, Assembler, TangentForm};
use crate::corotational::Vec18;
use crate::error::FemError;
use crate::mesh::Mesh;
use crate::model::{NodalLoad, ShellModel, ShellState, NODE_DOFS};
use crate::nonlinear::{norm, NonlinearProblem, Residual};

/// The self-weight of a shell of thickness `thickness` and density `density` under the
/// gravitational acceleration `gravity` (global components, fixed in space) as nodal forces
/// (docs/theory.md §6, "Gravity"): f_a = ρ h A_a g with the lumped area A_a of each node
/// (`Mesh::lumped_areas`, the lumping of the dynamics' masses), a dead load scaled with the
/// other loads by the load factor. Nodes without area get none.
pub fn gravity_loads(
    mesh: &Mesh,
    thickness: f64,
    density: f64,
    gravity: Vector3<f64>,
) -> Vec<NodalLoad> {
    mesh.lumped_areas()
        .iter()
        .enumerate()
        .filter(|(_, a)| **a > 0.0)
        .map(|(node, a)| NodalLoad {
            node,
            force: gravity * (density * thickness * a),
            moment: Vector3::zeros(),
        })
        .collect()
}

/// What the static problem of one model keeps between solves: the assembler (sparsity
/// pattern, gather maps, the tangent's values), the element forces at the reference state
/// under unit actuation and the round-off floor of the residual.
pub struct StaticShell {
    pub assembler: Assembler,
    /// Element forces at the reference state under unit actuation, f_t(X, 1): the force
    /// there is linear in the actuation scale, f_t(X, s) = s f_t(X, 1), so `reference_force`
    /// needs no assembly once these are known.
    unit_reference_forces: Vec<Vec18>,
    /// Residual norm below which round-off dominates: 4 ε |X|max √(Σ_e |K̄_e|²).
    noise_floor: f64,
}

/// f_t(X, 1) of every element: its internal force at the reference state under unit
/// actuation scale.
fn unit_reference_forces(model: &ShellModel) -> Vec<Vec18> {
    let reference = ShellState::reference(&model.mesh);
    model
        .elements
        .par_iter()
        .map(|el| {
            let (x, r) = gather_nodes(&reference, &el.nodes);
            el.response(&x, &r, 1.0, false).force
        })
        .collect()
}

impl StaticShell {
    /// The static problem of `model`. `symmetric_tangent`: gather the symmetric part of the
    /// tangent (for LDLᵀ) instead of the full tangent (for LU); None: symmetric unless the
    /// model carries external moments (a fixed-axis moment is not conservative, and the
    /// tangent's skew part then persists at equilibrium). A model whose supports leave a
    /// rigid-body motion free is refused (`FemError::Unsupported`).
    pub fn new(model: &ShellModel, symmetric_tangent: Option<bool>) -> Result<Self, FemError> {
        if !model.restrains_rigid_motion() {
            return Err(FemError::Unsupported);
        }
        let xmax = model
            .mesh
            .nodes
            .iter()
            .map(|p| p.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .fold(0.0f64, f64::max);
        let kscale = model
            .elements
            .iter()
            .map(|e| e.stiffness.norm_squared())
            .sum::<f64>()
            .sqrt();
        let has_moments = model
            .external
            .chunks(NODE_DOFS)
            .any(|c| c[3..].iter().any(|m| *m != 0.0));
        let mut assembler = Assembler::new(model);
        assembler.form = if symmetric_tangent.unwrap_or(!has_moments) {
            TangentForm::SymmetricUpper
        } else {
            TangentForm::Full
        };
        Ok(StaticShell {
            assembler,
            unit_reference_forces: unit_reference_forces(model),
            noise_floor: 4.0 * f64::EPSILON * xmax.max(model.mesh.element_size) * kscale,
        })
    }

    /// Reference force at load factor 1: |f*| + |f_ext|, f* the eigen forces of the
    /// illumination at the reference state, Σ_t s_t f_t(X, 1) scattered into the equations.
    pub fn reference_force(&self, model: &ShellModel, illumination: &[f64]) -> f64 {
        let scales = model.element_scales(illumination, 1.0);
        let mut f = vec![0.0; model.n_equations];
        for (e, (unit, s)) in self.unit_reference_forces.iter().zip(&scales).enumerate() {
            Assembler::scatter_element(model, e, &(unit * *s), &mut f);
        }
        let ext: f64 = model
            .equation
            .iter()
            .zip(&model.external)
            .filter(|(e, _)| e.is_some())
            .map(|(_, f)| f * f)
            .sum::<f64>()
            .sqrt();
        norm(&f) + ext
    }

    /// The equilibrium problem of `model` (the one this was built for) under `illumination`
    /// (one level per design cell).
    pub fn problem<'a>(
        &'a mut self,
        model: &'a ShellModel,
        illumination: &'a [f64],
    ) -> Result<ShellProblem<'a>, FemError> {
        if illumination.len() != model.n_cells() {
            return Err(FemError::IlluminationLength {
                expected: model.n_cells(),
                got: illumination.len(),
            });
        }
        Ok(ShellProblem {
            reference: self.reference_force(model, illumination).max(1e-300),
            noise_floor: self.noise_floor,
            assembler: &mut self.assembler,
            model,
            illumination,
            scales: None,
        })
    }
}

/// The static equilibrium of a shell model under one illumination: r(u, λ) with its
/// consistent tangent, assembled in the assembler's form.
pub struct ShellProblem<'a> {
    model: &'a ShellModel,
    assembler: &'a mut Assembler,
    illumination: &'a [f64],
    reference: f64,
    noise_floor: f64,
    /// The element actuation scales λ I_cell of the last load factor evaluated.
    scales: Option<(f64, Vec<f64>)>,
}

impl NonlinearProblem for ShellProblem<'_> {
    type State = ShellState;

    fn initial_state(&self) -> ShellState {
        ShellState::reference(&self.model.mesh)
    }

    fn evaluate(&mut self, state: &ShellState, load_factor: f64, tangent: bool) -> Residual {
        if self
            .scales
            .as_ref()
            .is_none_or(|(l, _)| l.to_bits() != load_factor.to_bits())
        {
            let scales = self.model.element_scales(self.illumination, load_factor);
            self.scales = Some((load_factor, scales));
        }
        let (_, scales) = self.scales.as_ref().expect("scales");
        let ev = self
            .assembler
            .evaluate(self.model, state, scales, load_factor, tangent);
        Residual {
            residual: ev.residual,
            floor: ev.element_force_norm,
            energy: ev.energy,
        }
    }

    fn tangent(&self) -> SparseColMatRef<'_, usize, f64> {
        self.assembler.matrix()
    }

    fn update(&self, state: &mut ShellState, increment: &[f64], step: f64) {
        state.apply_increment(self.model, increment, step);
    }

    fn reference(&self) -> f64 {
        self.reference
    }

    fn noise_floor(&self) -> f64 {
        self.noise_floor
    }

    fn correction_limit(&self) -> f64 {
        shell_correction_limit(self.model)
    }
}

/// The largest credible entry of a correction of a shell state, static or of a time step:
/// 10⁸ max(1, element size). A larger one comes from a singular tangent (a free rigid-body or
/// mechanism mode).
pub(crate) fn shell_correction_limit(model: &ShellModel) -> f64 {
    1e8 * model.mesh.element_size.max(1.0)
}
