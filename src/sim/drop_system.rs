//! State assembly of a rotor drop: the rotor in modal coordinates, its spin,
//! and every component's own states, in one vector the integrators advance.
//!
//! Layout: `[η (m), η̇ (m), Ω, φ, component states…]`, where η are the modal
//! coordinates, Ω the spin speed and φ the spin angle. Each right-hand-side
//! evaluation runs the same short list of stages:
//! 1. **ports** — read the rotor's motion at each component's node from η, η̇;
//! 2. **components** — each writes its state rates and returns its load on the rotor;
//! 3. **spin** — friction torques slow the rotor, `J_p Ω̇ = Σ T` (eq. 21);
//! 4. **external loads** — AMB forces of a partial drop, imbalance, gravity,
//!    rotor supports that stay engaged (`in_drop`, a rig's self-aligning bearing);
//! 5. **rotor** — `η̈ = Φᵀ F − C_m η̇ − Ω Gₘ η̇ − Λ η` (eq. 28 in modal form), with
//!    `C_m = diag(α_M + α_K ω_j²)` on the elastic modes and 0 on the rigid-body modes.

use crate::model::amb::MagneticBearing;
use crate::model::bearing::AuxBearing;
use crate::model::component::{Component, ContactReport, RotorPort, StiffTerm};
use crate::model::dense_rows::{DenseRows, dot4};
use crate::model::rotor::{Dof, Imbalance, LinearSupport, RayleighDamping, Rotor, dof_index};

use crate::model::modal_basis::ModalBasis;
use super::low_rank::LowRankJacobian;
use super::ode::OdeSystem;

/// Everything that defines a drop, in SI.
#[derive(Debug, Clone)]
pub struct DropModel {
    pub rotor: Rotor,
    pub bearings: Vec<AuxBearing>,
    pub ambs: Vec<MagneticBearing>,
    pub imbalances: Vec<Imbalance>,
    /// Gravity, m/s² (acts along −z).
    pub gravity: f64,
    /// Spin speed at the instant of the drop, rad/s.
    pub drop_speed: f64,
}

/// How the rotor reads one node: rows of Φ for y and z.
#[derive(Debug, Clone)]
struct NodeReader {
    y: Vec<f64>,
    z: Vec<f64>,
}

impl NodeReader {
    fn new(basis: &ModalBasis, node: usize) -> Self {
        Self { y: basis.row(dof_index(node, Dof::Y)), z: basis.row(dof_index(node, Dof::Z)) }
    }
    #[inline]
    fn read(&self, eta: &[f64]) -> [f64; 2] {
        [dot4(&self.y, eta), dot4(&self.z, eta)]
    }
    /// Adds the modal force of a linear spring–damper to ground at the node,
    /// `F = −k x − c ẋ`.
    #[inline]
    fn load_spring(&self, stiffness: f64, damping: f64, eta: &[f64], eta_dot: &[f64], modal: &mut [f64]) {
        let (p, v) = (self.read(eta), self.read(eta_dot));
        self.load([-stiffness * p[0] - damping * v[0], -stiffness * p[1] - damping * v[1]], modal);
    }
    /// Energy of that spring, J.
    #[inline]
    fn spring_energy(&self, stiffness: f64, eta: &[f64]) -> f64 {
        let p = self.read(eta);
        0.5 * stiffness * (p[0] * p[0] + p[1] * p[1])
    }
    /// Adds the modal force of a nodal force: `Φ_rowsᵀ F`.
    #[inline]
    fn load(&self, force: [f64; 2], modal: &mut [f64]) {
        for ((m, y), z) in modal.iter_mut().zip(&self.y).zip(&self.z) {
            *m += y * force[0] + z * force[1];
        }
    }
}

/// A drop assembled for integration.
#[derive(Debug, Clone)]
pub struct DropSystem {
    pub model: DropModel,
    pub basis: ModalBasis,
    n_modes: usize,
    damping: Vec<f64>,
    /// Modal gyroscopic matrix Φᵀ G Φ.
    gyroscopic: DenseRows,
    gravity_load: Vec<f64>,
    polar_inertia: f64,
    bearing_readers: Vec<NodeReader>,
    bearing_offsets: Vec<usize>,
    /// Each bearing's dense rate columns ([`Component::rate_columns`]), and
    /// the index of its first among T's shared columns (after the rotor's four per bearing).
    bearing_columns: Vec<Vec<(usize, Vec<f64>)>>,
    column_base: Vec<usize>,
    amb_readers: Vec<NodeReader>,
    imbalance_readers: Vec<NodeReader>,
    /// Rotor supports engaged through the drop, with their readers.
    drop_supports: Vec<(LinearSupport, NodeReader)>,
    dim: usize,
}

impl DropSystem {
    /// Assembles a drop with the free–free modes up to `modal_cutoff_hz` (all when `None`).
    pub fn new(model: DropModel, modal_cutoff_hz: Option<f64>) -> Self {
        // Residual flexibility where forces act: the bearing nodes and active AMBs.
        let mut loaded: Vec<usize> = model.bearings.iter().map(|b| b.node()).collect();
        loaded.extend(model.ambs.iter().filter(|a| a.is_active()).map(|a| a.node));
        loaded.extend(model.rotor.supports.iter().filter(|s| s.in_drop).map(|s| s.node));
        loaded.sort_unstable();
        loaded.dedup();
        let loaded_dofs: Vec<usize> =
            loaded.iter().flat_map(|&n| [dof_index(n, Dof::Y), dof_index(n, Dof::Z)]).collect();
        let basis = ModalBasis::of_rotor_with_residuals(&model.rotor, modal_cutoff_hz, &loaded_dofs);
        let matrices = model.rotor.matrices();
        let m = basis.n_modes();
        let damping = modal_damping(&model.rotor.damping, &basis);
        let g = basis.project(&matrices.gyroscopic);
        let gyroscopic = DenseRows::from_dense(&g);
        // Gravity: F = −g M e_z, projected.
        let n = model.rotor.n_dof();
        let ez = nalgebra::DVector::from_fn(n, |i, _| if i % 4 == Dof::Z as usize { 1.0 } else { 0.0 });
        let gravity_load: Vec<f64> =
            (basis.shapes.transpose() * (&matrices.mass * ez) * -model.gravity).iter().copied().collect();
        let bearing_readers = model.bearings.iter().map(|b| NodeReader::new(&basis, b.node())).collect();
        let mut bearing_offsets = Vec::new();
        let mut offset = 2 * m + 2;
        for b in &model.bearings {
            bearing_offsets.push(offset);
            offset += b.n_states();
        }
        let bearing_columns: Vec<Vec<(usize, Vec<f64>)>> = model.bearings.iter().map(|b| b.rate_columns()).collect();
        let mut column_base = Vec::new();
        let mut base = 4 * model.bearings.len();
        for columns in &bearing_columns {
            column_base.push(base);
            base += columns.len();
        }
        let amb_readers = model.ambs.iter().map(|a| NodeReader::new(&basis, a.node)).collect();
        let imbalance_readers = model.imbalances.iter().map(|u| NodeReader::new(&basis, u.node)).collect();
        let drop_supports =
            model.rotor.supports.iter().filter(|s| s.in_drop).map(|s| (s.clone(), NodeReader::new(&basis, s.node))).collect();
        Self {
            polar_inertia: model.rotor.polar_inertia(),
            model,
            basis,
            n_modes: m,
            damping,
            gyroscopic,
            gravity_load,
            bearing_readers,
            bearing_offsets,
            bearing_columns,
            column_base,
            amb_readers,
            imbalance_readers,
            drop_supports,
            dim: offset,
        }
    }

    pub fn n_modes(&self) -> usize {
        self.n_modes
    }


    /// State at the instant the AMB lets go: rotor centred and at rest laterally,
    /// spinning at the drop speed; components in their initial state.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.dim];
        y[2 * self.n_modes] = self.model.drop_speed;
        for (b, &o) in self.model.bearings.iter().zip(&self.bearing_offsets) {
            b.initial_state(&mut y[o..o + b.n_states()]);
        }
        y
    }

    /// Spin speed Ω in state `y`, rad/s.
    pub fn spin_speed(&self, y: &[f64]) -> f64 {
        y[2 * self.n_modes]
    }

    /// Rotor motion at bearing `i`.
    pub fn bearing_port(&self, y: &[f64], i: usize) -> RotorPort {
        let m = self.n_modes;
        let r = &self.bearing_readers[i];
        RotorPort { position: r.read(&y[..m]), velocity: r.read(&y[m..2 * m]), spin_speed: y[2 * m] }
    }

    /// States of bearing `i`.
    pub fn bearing_states<'a>(&self, y: &'a [f64], i: usize) -> &'a [f64] {
        let o = self.bearing_offsets[i];
        &y[o..o + self.model.bearings[i].n_states()]
    }

    /// Contact report of bearing `i`.
    pub fn bearing_report(&self, y: &[f64], i: usize) -> ContactReport {
        self.model.bearings[i].report(&self.bearing_port(y, i), self.bearing_states(y, i))
    }

    /// Rotor displacement `[y, z]` at AMB `i`, m.
    pub fn amb_displacement(&self, y: &[f64], i: usize) -> [f64; 2] {
        self.amb_readers[i].read(&y[..self.n_modes])
    }

    /// Physical nodal displacements `X = Φ η`.
    pub fn nodal_displacements(&self, y: &[f64]) -> Vec<f64> {
        let eta = nalgebra::DVector::from_column_slice(&y[..self.n_modes]);
        (&self.basis.shapes * eta).iter().copied().collect()
    }

    /// Total mechanical energy: rotor kinetic (lateral and spin), shaft strain,
    /// gravity potential, AMB springs and every component's own energy, J.
    pub fn energy(&self, y: &[f64]) -> f64 {
        let m = self.n_modes;
        let (eta, eta_dot) = (&y[..m], &y[m..2 * m]);
        let mut e = 0.5 * self.polar_inertia * y[2 * m].powi(2);
        for j in 0..m {
            e += 0.5 * eta_dot[j] * eta_dot[j] + 0.5 * self.basis.omega2[j] * eta[j] * eta[j]
                - self.gravity_load[j] * eta[j];
        }
        for (a, r) in self.model.ambs.iter().zip(&self.amb_readers) {
            e += r.spring_energy(a.stiffness, eta);
        }
        for (s, r) in &self.drop_supports {
            e += r.spring_energy(s.stiffness, eta);
        }
        for (i, b) in self.model.bearings.iter().enumerate() {
            e += b.energy(&self.bearing_port(y, i), self.bearing_states(y, i));
        }
        e
    }
}

/// Rayleigh damping in modal space is diagonal: `α_M + α_K ω_j²` on the
/// elastic modes, none on the rigid-body modes (`RayleighDamping::modal`).
fn modal_damping(d: &RayleighDamping, basis: &ModalBasis) -> Vec<f64> {
    basis.omega2.iter().map(|&w2| d.modal(w2)).collect()
}

impl OdeSystem for DropSystem {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        self.rates(y, dy, None);
    }

    /// The rates and, from the same contact evaluations, the friction terms.
    fn rhs_with_friction_terms(&self, _t: f64, y: &[f64], dy: &mut [f64], jac: &mut LowRankJacobian) {
        self.ensure_shared(jac);
        self.rates(y, dy, Some(jac));
    }

    fn scales(&self) -> Vec<f64> {
        let m = self.n_modes;
        let clearance = self.model.bearings.iter().map(|b| b.clearance()).fold(1e-3, f64::min);
        let eta_scale = self.model.rotor.total_mass().sqrt() * clearance;
        let mut s = vec![0.0; self.dim];
        s[..m].fill(eta_scale);
        s[m..2 * m].fill(eta_scale * 1e3);
        s[2 * m] = self.model.drop_speed.abs().max(1.0);
        s[2 * m + 1] = 1e9; // the spin angle follows Ω; it needs no error control of its own
        for (b, &o) in self.model.bearings.iter().zip(&self.bearing_offsets) {
            b.state_scales(&mut s[o..o + b.n_states()]);
        }
        s
    }

    fn n_events(&self) -> usize {
        self.model.bearings.len()
    }

    /// Each component's stiff terms ([`Component::stiff_terms`]) mapped onto the
    /// drop's state: the gradient through the node's rows of Φ (η for positions,
    /// η̇ for velocities), the spin Ω and the component's own slice; the effect
    /// through `Φᵀ` (modal forces), `1/J_p` (spin) and the component's rates.
    fn stiff_jacobian(&self, _t: f64, y: &[f64], jac: &mut LowRankJacobian) {
        self.stiff_terms_into(y, jac, TermSet::All);
    }

    /// Only the terms that reach the rotor (the shaft contacts' normal force
    /// and friction slope); a bearing's internal stiffness (ball contacts,
    /// housing) stays explicit.
    fn coupling_stiff_jacobian(&self, _t: f64, y: &[f64], jac: &mut LowRankJacobian) {
        self.stiff_terms_into(y, jac, TermSet::Coupling);
    }

    fn friction_stiff_jacobian(&self, _t: f64, y: &[f64], jac: &mut LowRankJacobian) {
        self.stiff_terms_into(y, jac, TermSet::Friction);
    }

    fn events(&self, y: &[f64], out: &mut [f64]) {
        for (i, b) in self.model.bearings.iter().enumerate() {
            out[i] = b.gap(&self.bearing_port(y, i), self.bearing_states(y, i)) / b.clearance();
        }
    }
}

impl DropSystem {
    /// The bearings' stiff terms of the set `set` as rank-one terms of T.
    fn stiff_terms_into(&self, y: &[f64], jac: &mut LowRankJacobian, set: TermSet) {
        self.ensure_shared(jac);
        TERMS.with_borrow_mut(|terms| {
            for (i, b) in self.model.bearings.iter().enumerate() {
                terms.clear();
                let (port, states) = (self.bearing_port(y, i), self.bearing_states(y, i));
                match set {
                    TermSet::All => b.stiff_terms(&port, states, terms),
                    TermSet::Coupling => b.coupling_stiff_terms(&port, states, terms),
                    TermSet::Friction => b.friction_stiff_terms(&port, states, terms),
                }
                self.map_terms(i, terms, jac);
            }
        });
    }

    /// f(y), with each bearing's friction terms added to `jac` where given.
    #[inline]
    fn rates(&self, y: &[f64], dy: &mut [f64], mut jac: Option<&mut LowRankJacobian>) {
        let m = self.n_modes;
        let (eta, rest) = y.split_at(m);
        let (eta_dot, rest) = rest.split_at(m);
        let (omega, angle) = (rest[0], rest[1]);
        let (d_eta, d_rest) = dy.split_at_mut(m);
        let (modal_force, d_rest) = d_rest.split_at_mut(m);
        let (d_spin, d_components) = d_rest.split_at_mut(2);
        d_eta.copy_from_slice(eta_dot);
        modal_force.copy_from_slice(&self.gravity_load);

        // Stages 1–2: ports and components.
        let mut spin_torque = 0.0;
        for (i, b) in self.model.bearings.iter().enumerate() {
            let r = &self.bearing_readers[i];
            let port = RotorPort { position: r.read(eta), velocity: r.read(eta_dot), spin_speed: omega };
            let o = self.bearing_offsets[i] - 2 * m - 2;
            let ns = b.n_states();
            let o_y = self.bearing_offsets[i];
            let (states, d) = (&y[o_y..o_y + ns], &mut d_components[o..o + ns]);
            let load = match jac.as_deref_mut() {
                None => b.rhs(&port, states, d),
                Some(jac) => TERMS.with_borrow_mut(|terms| {
                    terms.clear();
                    let load = b.rhs_with_friction_terms(&port, states, d, terms);
                    self.map_terms(i, terms, jac);
                    load
                }),
            };
            r.load(load.force, modal_force);
            spin_torque += load.spin_torque;
        }

        // Stage 3: spin, eq. (21).
        let spin_acceleration = spin_torque / self.polar_inertia;
        d_spin[0] = spin_acceleration;
        d_spin[1] = omega;

        // Stage 4: external loads.
        for (a, r) in self.model.ambs.iter().zip(&self.amb_readers) {
            if a.is_active() {
                r.load_spring(a.stiffness, a.damping, eta, eta_dot, modal_force);
            }
        }
        for (u, r) in self.model.imbalances.iter().zip(&self.imbalance_readers) {
            r.load(u.force(angle, omega, spin_acceleration), modal_force);
        }
        for (s, r) in &self.drop_supports {
            r.load_spring(s.stiffness, s.damping, eta, eta_dot, modal_force);
        }

        // Stage 5: rotor, eq. (28) in modal coordinates.
        for j in 0..m {
            let gyro = self.gyroscopic.row_dot(j, eta_dot);
            modal_force[j] -= self.damping[j] * eta_dot[j] + omega * gyro + self.basis.omega2[j] * eta[j];
        }
    }

    /// Shared columns, four per bearing: the node's rows of Φ placed on η
    /// (position gradients) and on η̇ (velocity gradients, and modal forces);
    /// then each bearing's own rate columns on its slice.
    fn ensure_shared(&self, jac: &mut LowRankJacobian) {
        let m = self.n_modes;
        if jac.n_shared() == 0 {
            for r in &self.bearing_readers {
                for (row, offset) in [(&r.y, 0), (&r.z, 0), (&r.y, m), (&r.z, m)] {
                    let mut column = vec![0.0; self.dim];
                    column[offset..offset + m].copy_from_slice(row);
                    jac.add_shared(column);
                }
            }
            for (columns, &o) in self.bearing_columns.iter().zip(&self.bearing_offsets) {
                for (start, values) in columns {
                    let mut column = vec![0.0; self.dim];
                    column[o + start..o + start + values.len()].copy_from_slice(values);
                    jac.add_shared(column);
                }
            }
        }
    }

    /// Bearing i's terms onto the drop's state: the gradient through the
    /// node's rows of Φ, the spin and the bearing's own slice; the effect
    /// through Φᵀ, 1/J_p and the bearing's rates.
    fn map_terms(&self, i: usize, terms: &[StiffTerm], jac: &mut LowRankJacobian) {
        let m = self.n_modes;
        let o = self.bearing_offsets[i];
        let (pos_y, pos_z, vel_y, vel_z) = (4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3);
        for term in terms {
            jac.add_u_shared(vel_y, term.port_force[0]);
            jac.add_u_shared(vel_z, term.port_force[1]);
            jac.add_u(2 * m, term.spin_torque / self.polar_inertia);
            for &(k, rate) in &term.rates {
                jac.add_u(o + k, rate);
            }
            for &(h, a) in &term.rate_columns {
                jac.add_u_shared(self.column_base[i] + h, a);
            }
            jac.add_v_shared(pos_y, term.d_position[0]);
            jac.add_v_shared(pos_z, term.d_position[1]);
            jac.add_v_shared(vel_y, term.d_velocity[0]);
            jac.add_v_shared(vel_z, term.d_velocity[1]);
            jac.add_v(2 * m, term.d_spin);
            for &(k, d) in &term.d_states {
                jac.add_v(o + k, d);
            }
            jac.end_saturating_term(term.saturation);
        }
    }
}

/// Which of the bearings' stiff terms [`DropSystem::stiff_terms_into`] maps.
#[derive(Debug, Clone, Copy)]
enum TermSet {
    All,
    /// Those that reach the rotor.
    Coupling,
    /// Those of the coupling that carry a friction law.
    Friction,
}

thread_local! {
    /// The terms of one bearing as they are built: kept, since the stick
    /// manifold asks for them at every stage.
    static TERMS: std::cell::RefCell<Vec<StiffTerm>> = const { std::cell::RefCell::new(Vec::new()) };
}
