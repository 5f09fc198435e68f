//! One step of the generalised-α scheme as a `NonlinearProblem` (docs/theory.md §14): the
//! state is the shell at the end of the step, the residual the balance of inertia, damping,
//! internal and external forces at t_{n+1−α}, the tangent its derivative with respect to the
//! translations and spatial spins Newton applies.

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use nalgebra::{Matrix3, Vector3};

use super::alpha::GeneralisedAlpha;
use super::coupling::add_contact;
use super::inertia::Inertia;
use super::setup::{Loads, Setup};
use super::Motion;
use crate::assembly::{Assembler, TangentForm};
use crate::contact::Contact;
use crate::model::{ShellModel, ShellState, NODE_DOFS};
use crate::nonlinear::{norm, NonlinearProblem, Residual};
use crate::rotation::{inverse_tangent, log_so3};
use crate::statics::shell_correction_limit;

/// The velocities, accelerations and coordinate increments at the end of a step, over all
/// DOFs (zero on the fixed ones), and the incremental rotation vector of each node.
pub(super) struct EndOfStep {
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    /// Δu = x − x_n on translations, θ = log(R R_nᵀ) on rotations.
    pub increment: Vec<f64>,
    pub theta: Vec<Vector3<f64>>,
}

impl EndOfStep {
    /// Newmark's relations (`GeneralisedAlpha::end_of_step`) applied to every free DOF of
    /// `state`, a step of length `h` after `start`: translations by their displacement
    /// increment, rotations by the spatial incremental rotation vector θ = log(R R_nᵀ).
    pub fn new(
        model: &ShellModel,
        scheme: &GeneralisedAlpha,
        start: &Motion,
        state: &ShellState,
        h: f64,
    ) -> Self {
        let n = model.mesh.n_nodes();
        let mut end = EndOfStep {
            velocity: vec![0.0; NODE_DOFS * n],
            acceleration: vec![0.0; NODE_DOFS * n],
            increment: vec![0.0; NODE_DOFS * n],
            theta: Vec::with_capacity(n),
        };
        for a in 0..n {
            let du = state.positions[a] - start.state.positions[a];
            let theta = log_so3(&(state.rotations[a] * start.state.rotations[a].transpose()));
            for k in 0..NODE_DOFS {
                let dof = NODE_DOFS * a + k;
                if model.equation[dof].is_none() {
                    continue;
                }
                let d = if k < 3 { du[k] } else { theta[k - 3] };
                let (v, acc) =
                    scheme.end_of_step(h, d, start.velocity[dof], start.acceleration[dof]);
                end.velocity[dof] = v;
                end.acceleration[dof] = acc;
                end.increment[dof] = d;
            }
            end.theta.push(theta);
        }
        end
    }
}

/// y = K x for a matrix in the assembler's form (the full matrix, or the upper triangle of a
/// symmetric one).
pub(super) fn multiply(
    matrix: SparseColMatRef<'_, usize, f64>,
    form: TangentForm,
    x: &[f64],
) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    let (col_ptr, row_idx, values) = (
        matrix.symbolic().col_ptr(),
        matrix.symbolic().row_idx(),
        matrix.val(),
    );
    for col in 0..x.len() {
        for p in col_ptr[col]..col_ptr[col + 1] {
            let row = row_idx[p];
            y[row] += values[p] * x[col];
            if form == TangentForm::SymmetricUpper && row != col {
                y[col] += values[p] * x[row];
            }
        }
    }
    y
}

/// An entry of the tangent's pattern that carries inertia: the diagonal of a translation, or
/// an entry of a node's 3 × 3 block of rotations (local DOFs `row`, `col` of node `node`).
struct InertiaEntry {
    index: usize,
    node: usize,
    row: usize,
    col: usize,
}

/// The effective tangent of a step on the assembler's pattern: the stiffness the assembler
/// gathers, scaled, plus the inertia and damping terms.
pub(super) struct EffectiveMatrix {
    form: TangentForm,
    symbolic: SymbolicSparseColMat<usize>,
    values: Vec<f64>,
    entries: Vec<InertiaEntry>,
    /// The places of each node's 3 × 3 block of translations in the pattern (None for a
    /// fixed DOF, or below the diagonal of a symmetric form), where contact forces add their
    /// stiffness.
    translation_blocks: Vec<[[Option<usize>; 3]; 3]>,
}

impl EffectiveMatrix {
    /// The matrix on the pattern of `assembler` (in its form) for `model`.
    pub fn new(model: &ShellModel, assembler: &Assembler) -> Self {
        let symbolic = assembler
            .matrix()
            .symbolic()
            .to_owned()
            .expect("a copy of the tangent's pattern");
        let form = assembler.form;
        let (col_ptr, row_idx) = (symbolic.col_ptr(), symbolic.row_idx());
        let mut entries = Vec::new();
        for node in 0..model.mesh.n_nodes() {
            for row in 0..NODE_DOFS {
                for col in 0..NODE_DOFS {
                    let carries = if row < 3 { col == row } else { col >= 3 };
                    let eqs = (
                        model.equation[NODE_DOFS * node + row],
                        model.equation[NODE_DOFS * node + col],
                    );
                    let (true, (Some(r), Some(c))) = (carries, eqs) else {
                        continue;
                    };
                    if form == TangentForm::SymmetricUpper && r > c {
                        continue;
                    }
                    let rows = &row_idx[col_ptr[c]..col_ptr[c + 1]];
                    let index = col_ptr[c] + rows.binary_search(&r).expect("entry in pattern");
                    entries.push(InertiaEntry {
                        index,
                        node,
                        row,
                        col,
                    });
                }
            }
        }
        let translation_blocks = (0..model.mesh.n_nodes())
            .map(|node| {
                let eq = |k: usize| model.equation[NODE_DOFS * node + k];
                let mut block = [[None; 3]; 3];
                for (row, places) in block.iter_mut().enumerate() {
                    for (col, place) in places.iter_mut().enumerate() {
                        let (Some(r), Some(c)) = (eq(row), eq(col)) else {
                            continue;
                        };
                        if form == TangentForm::SymmetricUpper && r > c {
                            continue;
                        }
                        let rows = &row_idx[col_ptr[c]..col_ptr[c + 1]];
                        *place =
                            Some(col_ptr[c] + rows.binary_search(&r).expect("entry in pattern"));
                    }
                }
                block
            })
            .collect();
        let nnz = row_idx.len();
        EffectiveMatrix {
            form,
            symbolic,
            values: vec![0.0; nnz],
            entries,
            translation_blocks,
        }
    }

    /// Add `block` to node `node`'s 3 × 3 block of translations (its symmetric part for a
    /// symmetric form), after `fill`.
    pub fn add_translation_block(&mut self, node: usize, block: &Matrix3<f64>) {
        let added = match self.form {
            TangentForm::Full => *block,
            TangentForm::SymmetricUpper => (block + block.transpose()) * 0.5,
        };
        for (row, places) in self.translation_blocks[node].iter().enumerate() {
            for (col, place) in places.iter().enumerate() {
                if let Some(index) = place {
                    self.values[*index] += added[(row, col)];
                }
            }
        }
    }

    /// K_eff = κ_K K + κ_C β_R K_n + (κ_M + κ_C α_R) M Ĥ: `stiffness` the values of K,
    /// `damping_stiffness` those of K_n with its coefficient κ_C β_R, `inertia_factor`
    /// κ_M + κ_C α_R, and Ĥ = diag(I, H(θ_a)) (its symmetric part for a symmetric form).
    pub fn fill(
        &mut self,
        stiffness: (&[f64], f64),
        damping_stiffness: Option<(&[f64], f64)>,
        inertia: (&Inertia, f64),
        theta: &[Vector3<f64>],
    ) {
        let (k, kf) = stiffness;
        match damping_stiffness {
            Some((kn, cf)) => {
                for ((v, k), kn) in self.values.iter_mut().zip(k).zip(kn) {
                    *v = kf * k + cf * kn;
                }
            }
            None => {
                for (v, k) in self.values.iter_mut().zip(k) {
                    *v = kf * k;
                }
            }
        }
        let (inertia, factor) = inertia;
        let mut node = usize::MAX;
        let mut h = Matrix3::identity();
        for e in &self.entries {
            if e.row < 3 {
                self.values[e.index] += factor * inertia.mass[e.node];
                continue;
            }
            if e.node != node {
                node = e.node;
                let full = inverse_tangent(&theta[node]);
                h = match self.form {
                    TangentForm::Full => full,
                    TangentForm::SymmetricUpper => (full + full.transpose()) * 0.5,
                };
            }
            self.values[e.index] += factor * inertia.rotary[e.node] * h[(e.row - 3, e.col - 3)];
        }
    }

    pub fn matrix(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.symbolic.as_ref(), &self.values)
    }
}

/// The last evaluation of a step, kept so that the accepted state's forces need no new
/// assembly.
struct Evaluated {
    state: ShellState,
    internal: Vec<f64>,
    energy: f64,
}

/// One step of length h from the motion at t_n to t_{n+1} = t_n + h, as the equations
///
///   r(q) = M(a_{n+1−α_m} + α_R v_{n+1−α_f}) + β_R K_n v_{n+1−α_f}
///          + (1 − α_f) f_int(q, s_{n+1}) + α_f f_int,n − (1 − α_f) f_ext,n+1 − α_f f_ext,n − f_g
///
/// in the state q at t_{n+1} (docs/theory.md §14), with a_{n+1−α_m} = (1 − α_m) a_{n+1} + α_m a_n
/// and v_{n+1−α_f} likewise, a_{n+1} and v_{n+1} given by Newmark's relations. Newton starts
/// from the predictor q_p = q_n, the state at the start of the step. The load factor λ of the
/// `NonlinearProblem` is the fraction of the step's equations relative to the predictor:
/// r(q, λ) = r(q) − (1 − λ) r(q_p), so that the predictor (the initial state) solves them at
/// λ = 0; the integrator solves at λ = 1.
pub struct DynamicStep<'a> {
    model: &'a ShellModel,
    setup: &'a Setup,
    assembler: &'a mut Assembler,
    matrix: &'a mut EffectiveMatrix,
    start: &'a Motion,
    h: f64,
    /// The light, levels, actuation scales and external load at t_{n+1}.
    loads: Loads,
    /// r(q_p), once a load factor below 1 has asked for it.
    predictor_residual: Option<Vec<f64>>,
    last: Option<Evaluated>,
    /// The state of the last evaluation that assembled a tangent, kept when the damping
    /// needs the accepted state's stiffness.
    tangent_at: Option<ShellState>,
    reference: f64,
    noise_floor: f64,
    /// |f_int,n|.
    start_internal_norm: f64,
    /// Contact with its multipliers of the current Uzawa iteration: its forces act at t_{n+1}.
    contact: Option<&'a Contact>,
}

impl<'a> DynamicStep<'a> {
    pub(super) fn new(
        model: &'a ShellModel,
        setup: &'a Setup,
        assembler: &'a mut Assembler,
        matrix: &'a mut EffectiveMatrix,
        start: &'a Motion,
        contact: Option<&'a Contact>,
        (loads, h): (Loads, f64),
    ) -> Self {
        let af = setup.scheme.alpha_f;
        let applied: Vec<f64> = loads
            .external
            .iter()
            .zip(&start.external)
            .map(|(e1, e0)| (1.0 - af) * e1 + af * e0)
            .collect();
        let mass_coefficient = (1.0 - setup.scheme.alpha_m) * setup.scheme.acceleration_slope(h);
        let mut noise_floor = 4.0
            * f64::EPSILON
            * setup.position_scale
            * ((1.0 - af) * setup.stiffness_scale + mass_coefficient * setup.inertia_norm);
        if let Some(c) = contact {
            let penalties: Vec<f64> = c
                .laws()
                .iter()
                .map(|l| l.normal_penalty.max(l.tangential_penalty))
                .collect();
            noise_floor += 4.0 * f64::EPSILON * setup.position_scale * norm(&penalties);
        }
        DynamicStep {
            reference: (norm(&applied) + norm(&setup.gravity_force)).max(1e-300),
            noise_floor,
            start_internal_norm: norm(&start.internal),
            model,
            setup,
            assembler,
            matrix,
            start,
            h,
            loads,
            predictor_residual: None,
            last: None,
            tangent_at: None,
            contact,
        }
    }

    /// r(q) at λ = 1, and the effective tangent into `matrix` if `tangent`.
    fn balance(&mut self, state: &ShellState, tangent: bool) -> Residual {
        let model = self.model;
        let s = self.setup;
        let (am, af) = (s.scheme.alpha_m, s.scheme.alpha_f);
        let ev = self
            .assembler
            .evaluate(model, state, &self.loads.scales, 0.0, tangent);
        let end = EndOfStep::new(model, &s.scheme, self.start, state, self.h);
        let start = self.start;
        let mut velocity = vec![0.0; model.n_equations];
        let mut inertia_force = vec![0.0; model.n_equations];
        let mut residual = vec![0.0; model.n_equations];
        for (eq, &dof) in s.dof_of.iter().enumerate() {
            let a = (1.0 - am) * end.acceleration[dof] + am * start.acceleration[dof];
            let v = (1.0 - af) * end.velocity[dof] + af * start.velocity[dof];
            velocity[eq] = v;
            inertia_force[eq] = s.inertia.dof_inertia(dof) * (a + s.damping.mass * v);
            residual[eq] =
                inertia_force[eq] + (1.0 - af) * ev.residual[eq] + af * start.internal[eq]
                    - ((1.0 - af) * self.loads.external[eq] + af * start.external[eq])
                    - s.gravity_force[eq];
        }
        let mut floor = (1.0 - af) * ev.element_force_norm
            + af * self.start_internal_norm
            + norm(&inertia_force);
        let kn = start
            .stiffness
            .as_deref()
            .filter(|_| s.damping.stiffness != 0.0);
        if let Some(kn) = kn {
            let pattern = self.matrix.symbolic.as_ref();
            let kv = multiply(
                SparseColMatRef::new(pattern, kn),
                self.matrix.form,
                &velocity,
            );
            for (r, f) in residual.iter_mut().zip(&kv) {
                *r += s.damping.stiffness * f;
            }
            floor += s.damping.stiffness * norm(&kv);
        }
        if tangent {
            let kappa_m = (1.0 - am) * s.scheme.acceleration_slope(self.h);
            let kappa_c = (1.0 - af) * s.scheme.velocity_slope(self.h);
            self.matrix.fill(
                (self.assembler.matrix().val(), 1.0 - af),
                kn.map(|kn| (kn, kappa_c * s.damping.stiffness)),
                (&s.inertia, kappa_m + kappa_c * s.damping.mass),
                &end.theta,
            );
            if s.damping.stiffness != 0.0 {
                self.tangent_at = Some(state.clone());
            }
        }
        if let Some(contact) = self.contact {
            let matrix = tangent.then_some(&mut *self.matrix);
            floor += add_contact(
                model,
                contact,
                state,
                &self.start.state,
                &mut residual,
                matrix,
            );
        }
        self.last = Some(Evaluated {
            state: state.clone(),
            internal: ev.residual,
            energy: ev.energy,
        });
        Residual {
            residual,
            floor,
            energy: ev.energy,
        }
    }

    /// The motion at the end of the step once Newton has accepted `state`: its velocities and
    /// accelerations, its internal force and stiffness (from the last evaluation when that was
    /// at `state`), and the energies with the work of the loads and of the damping over the
    /// step added.
    pub(super) fn finish(self, state: ShellState) -> Motion {
        let s = self.setup;
        let model = self.model;
        let need_stiffness = s.damping.stiffness != 0.0;
        let cached = self.last.filter(|e| e.state == state);
        let tangent_kept = !need_stiffness || self.tangent_at.as_ref() == Some(&state);
        let (internal, elastic) = match (cached, tangent_kept) {
            (Some(e), true) => (e.internal, e.energy),
            _ => {
                let ev =
                    self.assembler
                        .evaluate(model, &state, &self.loads.scales, 0.0, need_stiffness);
                (ev.residual, ev.energy)
            }
        };
        let stiffness = need_stiffness.then(|| self.assembler.matrix().val().to_vec());
        let start = self.start;
        let end = EndOfStep::new(model, &s.scheme, start, &state, self.h);
        let af = s.scheme.alpha_f;
        let mut external_work = 0.0;
        let mut damping_work = 0.0;
        let mut velocity = vec![0.0; model.n_equations];
        for (eq, &dof) in s.dof_of.iter().enumerate() {
            let d = end.increment[dof];
            external_work += d * 0.5 * (self.loads.external[eq] + start.external[eq]);
            velocity[eq] = (1.0 - af) * end.velocity[dof] + af * start.velocity[dof];
            damping_work += d * s.damping.mass * s.inertia.dof_inertia(dof) * velocity[eq];
        }
        if let (Some(kn), true) = (start.stiffness.as_deref(), need_stiffness) {
            let kv = multiply(
                SparseColMatRef::new(self.matrix.symbolic.as_ref(), kn),
                self.matrix.form,
                &velocity,
            );
            damping_work += s.damping.stiffness
                * kv.iter()
                    .zip(&s.dof_of)
                    .map(|(f, &dof)| f * end.increment[dof])
                    .sum::<f64>();
        }
        let (kinetic_translational, kinetic_rotational) = s.inertia.kinetic_energy(&end.velocity);
        let energies = super::Energies {
            kinetic_translational,
            kinetic_rotational,
            elastic,
            gravity: s.inertia.gravity_potential(&model.mesh, &state),
            external_work: start.energies.external_work + external_work,
            damping_work: start.energies.damping_work + damping_work,
            contact_work: start.energies.contact_work,
        };
        Motion {
            time: start.time + self.h,
            state,
            velocity: end.velocity,
            acceleration: end.acceleration,
            energies,
            internal,
            external: self.loads.external,
            stiffness,
            contact: None,
            light: self.loads.light,
            levels: self.loads.levels,
        }
    }
}

impl NonlinearProblem for DynamicStep<'_> {
    type State = ShellState;

    /// The predictor q_p = q_n, which solves r(q, 0) = 0.
    fn initial_state(&self) -> ShellState {
        self.start.state.clone()
    }

    fn evaluate(&mut self, state: &ShellState, load_factor: f64, tangent: bool) -> Residual {
        if load_factor != 1.0 && self.predictor_residual.is_none() {
            let r = self.balance(&self.start.state, false).residual;
            self.predictor_residual = Some(r);
        }
        let mut ev = self.balance(state, tangent);
        if load_factor != 1.0 {
            let rp = self
                .predictor_residual
                .as_ref()
                .expect("predictor residual");
            for (r, p) in ev.residual.iter_mut().zip(rp) {
                *r -= (1.0 - load_factor) * p;
            }
        }
        ev
    }

    fn tangent(&self) -> SparseColMatRef<'_, usize, f64> {
        self.matrix.matrix()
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
