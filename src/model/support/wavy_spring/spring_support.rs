//! The wavy friction spring as a support of the outer race (chapter IV).
//!
//! States: the displacements q and velocities q̇ of the spring's dynamic
//! degrees of freedom, the contact nodes' translations after Guyan reduction
//! (eqs. 65–70) or every node's (y, z, θ) for the full reference model.
//! `M q̈ = −K q − α_K K q̇ + f_contact`.
//!
//! Contacts (eqs. 60–64) are penalty springs at local node 6 of each bump
//! (against the race) and local node 3 (against the housing). Each works in
//! its node's frame at rest, radial n and tangential t. Penetrations are
//! linear in the displacements, which are µm against a 62 mm radius. A
//! contact pushes only (no tension). Stribeck friction (eq. 63 is eq. 25 with
//! the spring's μ_w) acts on the slip between the node and the race surface,
//! or between the node and the housing. The spring's ends are free: it can
//! slide round the housing.

use nalgebra::{DMatrix, DVector};

use crate::model::component::{SlipSaturation, StiffTerm};
use crate::model::contact::StribeckFriction;
use crate::model::dense_rows::{DenseRows, axpy};
use crate::model::support::{RaceStates, SupportLaw, SupportReaction};

use super::geometry::WavySpringGeometry;
use super::structure::{NODE_DOFS, SpringStructure};

/// Which model of the strip the drop integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    /// Contact nodes' translations only (eqs. 65–70), with the consistent
    /// mass reduced by the same transformation.
    Guyan,
    /// Every node's (y, z, θ): the reference.
    Full,
}

/// One contact node: where its (y, z) sit in the dynamic state, and its frame at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeContact {
    /// Node index in the full model.
    pub node: usize,
    /// Indices of its y and z displacement in the dynamic degrees of freedom.
    pub dofs: [usize; 2],
    /// Outward radial unit vector at rest.
    pub normal: [f64; 2],
    /// Tangential unit vector (counter-clockwise) at rest.
    pub tangent: [f64; 2],
}

/// Normal and friction force of one contact on the spring's node, N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    pub normal: f64,
    pub friction: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct WavySpring {
    pub geometry: WavySpringGeometry,
    pub reduction: Reduction,
    /// Stiffness of the dynamic model, N/m (and N, N·m for rotations).
    pub stiffness: DMatrix<f64>,
    pub mass: DMatrix<f64>,
    /// Inverse of its mass matrix.
    pub mass_inverse: DMatrix<f64>,
    /// `M⁻¹ K`.
    pub mass_inverse_stiffness: DMatrix<f64>,
    /// Stiffness-proportional structural damping α_K, s.
    pub alpha_k: f64,
    pub race_contacts: Vec<NodeContact>,
    pub housing_contacts: Vec<NodeContact>,
    /// Penalty stiffness of a race contact, N/m.
    pub race_contact_stiffness: f64,
    /// Stiffness of a housing contact (the housing springs of Fig. 46, or a penalty for a rigid housing), N/m.
    pub housing_stiffness: f64,
    /// Damping of each contact while closed, N·s/m.
    pub contact_damping: f64,
    /// Friction at both interfaces (μ_w).
    pub friction: StribeckFriction,
    /// Whether the contacts' friction is handed to the integrator as stiff
    /// terms ([`SupportLaw::friction_stiff_terms`]); otherwise it stays explicit.
    pub implicit_friction: bool,
    /// Whether a dynamic degree of freedom is a rotation (for error scales).
    rotation: Vec<bool>,
    /// `M⁻¹ K` by rows, for the right-hand side's product.
    mass_inverse_stiffness_rows: DenseRows,
}

impl WavySpring {
    /// The spring's model for `geometry`, reduced or full.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        geometry: WavySpringGeometry,
        reduction: Reduction,
        race_contact_stiffness: f64,
        housing_stiffness: f64,
        contact_damping: f64,
        alpha_k: f64,
        friction: StribeckFriction,
    ) -> Result<Self, String> {
        geometry.check()?;
        let full = SpringStructure::assemble(&geometry);
        let (race_nodes, housing_nodes) = (geometry.race_nodes(), geometry.housing_nodes());
        // The dynamic degrees of freedom, in the full model's numbering.
        let (kept, stiffness, mass) = match reduction {
            Reduction::Full => ((0..full.n_dof()).collect::<Vec<usize>>(), full.stiffness.clone(), full.mass.clone()),
            Reduction::Guyan => {
                let mut retained: Vec<usize> = race_nodes.iter().chain(&housing_nodes).copied().collect();
                retained.sort_unstable();
                let reduced = full.guyan(&SpringStructure::translations(&retained))?;
                (reduced.retained, reduced.stiffness, reduced.mass)
            }
        };
        let position = |node: usize| {
            let y = kept.iter().position(|&d| d == NODE_DOFS * node).expect("a contact node's translations are kept");
            [y, y + 1]
        };
        let rotation = kept.iter().map(|d| d % NODE_DOFS == 2).collect();
        let mass_inverse = mass.clone().cholesky().ok_or("the spring's mass matrix is not positive definite")?.inverse();
        let contact = |node: usize| {
            let p = full.nodes[node];
            let r = p[0].hypot(p[1]);
            let normal = [p[0] / r, p[1] / r];
            NodeContact { node, dofs: position(node), normal, tangent: [-normal[1], normal[0]] }
        };
        let mass_inverse_stiffness = &mass_inverse * &stiffness;
        Ok(Self {
            mass_inverse_stiffness_rows: DenseRows::from_dense(&mass_inverse_stiffness),
            race_contacts: race_nodes.iter().map(|&n| contact(n)).collect(),
            housing_contacts: housing_nodes.iter().map(|&n| contact(n)).collect(),
            geometry,
            reduction,
            mass_inverse_stiffness,
            stiffness,
            mass,
            mass_inverse,
            alpha_k,
            race_contact_stiffness,
            housing_stiffness,
            contact_damping,
            friction,
            implicit_friction: true,
            rotation,
        })
    }

    /// Dynamic degrees of freedom.
    pub fn n_dof(&self) -> usize {
        self.stiffness.nrows()
    }

    /// Race contact `c`'s compression, m, and its rate, m/s, for race motion (u, v).
    fn race_gap(&self, c: &NodeContact, u: [f64; 2], v: [f64; 2], q: &[f64], qd: &[f64]) -> (f64, f64, f64) {
        let rel = [u[0] - q[c.dofs[0]], u[1] - q[c.dofs[1]]];
        let rel_v = [v[0] - qd[c.dofs[0]], v[1] - qd[c.dofs[1]]];
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        (dot(rel, c.normal), dot(rel_v, c.normal), dot(rel_v, c.tangent))
    }

    /// Housing contact `c`'s compression, its rate, and the node's slip along the housing.
    fn housing_gap(&self, c: &NodeContact, q: &[f64], qd: &[f64]) -> (f64, f64, f64) {
        let (p, w) = ([q[c.dofs[0]], q[c.dofs[1]]], [qd[c.dofs[0]], qd[c.dofs[1]]]);
        (p[0] * c.normal[0] + p[1] * c.normal[1], w[0] * c.normal[0] + w[1] * c.normal[1], w[0] * c.tangent[0] + w[1] * c.tangent[1])
    }

    /// Normal force of a penalty contact: pushes only.
    fn push(&self, stiffness: f64, compression: f64, rate: f64) -> f64 {
        if compression > 0.0 { (stiffness * compression + self.contact_damping * rate).max(0.0) } else { 0.0 }
    }

    /// The friction law of a contact at (compression, its rate, slip), with
    /// its normal force frozen; `None` while the contact is open.
    fn closed_law(&self, stiffness: f64, (d, dd, slip): (f64, f64, f64)) -> Option<SlipSaturation> {
        let normal = self.push(stiffness, d, dd);
        (normal > 0.0).then(|| SlipSaturation::new(self.friction, normal, slip))
    }

    /// Force of race contact `c` on its node: pushes only, friction on the
    /// slip of the race surface past the node (eqs. 61–63).
    fn race_contact(&self, c: &NodeContact, u: [f64; 2], v: [f64; 2], q: &[f64], qd: &[f64]) -> ContactForce {
        let (d, dd, slip) = self.race_gap(c, u, v, q, qd);
        let normal = self.push(self.race_contact_stiffness, d, dd);
        let friction = if normal > 0.0 { self.friction.coefficient(slip) * normal } else { 0.0 };
        ContactForce { normal, friction }
    }

    /// Force of housing contact `c` on its node (inward normal, friction against its slip).
    fn housing_contact(&self, c: &NodeContact, q: &[f64], qd: &[f64]) -> ContactForce {
        let (d, dd, slip) = self.housing_gap(c, q, qd);
        let normal = self.push(self.housing_stiffness, d, dd);
        let friction = if normal > 0.0 { -self.friction.coefficient(slip) * normal } else { 0.0 };
        ContactForce { normal, friction }
    }

    /// Contact forces on the spring's nodes: (race contacts, housing contacts).
    pub fn contact_forces(&self, u: [f64; 2], v: [f64; 2], x: &[f64]) -> (Vec<ContactForce>, Vec<ContactForce>) {
        let (q, qd) = x.split_at(self.n_dof());
        (
            self.race_contacts.iter().map(|c| self.race_contact(c, u, v, q, qd)).collect(),
            self.housing_contacts.iter().map(|c| self.housing_contact(c, q, qd)).collect(),
        )
    }
}

impl SupportLaw for WavySpring {
    fn n_states(&self) -> usize {
        2 * self.n_dof()
    }
    fn initial_state(&self, x: &mut [f64]) {
        x.fill(0.0);
    }
    fn state_scales(&self, scale: &mut [f64]) {
        let n = self.n_dof();
        for i in 0..n {
            // The strip's µm ringing does not set the drop's accuracy (docs/validation.md).
            let s = if self.rotation[i] { 1e-2 } else { 1e-4 };
            scale[i] = s;
            scale[n + i] = 100.0 * s;
        }
    }
    fn evaluate(&self, u: [f64; 2], v: [f64; 2], x: &[f64], dx: &mut [f64]) -> SupportReaction {
        let n = self.n_dof();
        let (q, qd) = x.split_at(n);
        let (rates, accelerations) = dx.split_at_mut(n);
        rates.copy_from_slice(qd);
        // q̈ = −M⁻¹K (q + α_K q̇) + M⁻¹ f_contact; the contact forces act on a few
        // nodes, so their part is a sum of M⁻¹'s columns.
        let mut stack = [0.0; 96];
        let mut heap = Vec::new();
        let w: &mut [f64] = if n <= stack.len() {
            &mut stack[..n]
        } else {
            heap.resize(n, 0.0);
            &mut heap
        };
        for ((w, a), b) in w.iter_mut().zip(q).zip(qd) {
            *w = a + self.alpha_k * b;
        }
        self.mass_inverse_stiffness_rows.mul_into(-1.0, w, accelerations);
        let mut on_race = [0.0; 2];
        let columns = self.mass_inverse.as_slice();
        let push_column = |dof: usize, force: f64, acc: &mut [f64]| {
            if force != 0.0 {
                axpy(force, &columns[dof * n..(dof + 1) * n], acc);
            }
        };
        for c in &self.race_contacts {
            let cf = self.race_contact(c, u, v, q, qd);
            if cf.normal == 0.0 {
                continue;
            }
            for k in 0..2 {
                let force = cf.normal * c.normal[k] + cf.friction * c.tangent[k];
                push_column(c.dofs[k], force, accelerations);
                on_race[k] -= force;
            }
        }
        for c in &self.housing_contacts {
            let cf = self.housing_contact(c, q, qd);
            if cf.normal == 0.0 {
                continue;
            }
            for k in 0..2 {
                push_column(c.dofs[k], -cf.normal * c.normal[k] + cf.friction * c.tangent[k], accelerations);
            }
        }
        SupportReaction::force(on_race)
    }
    /// Column j of M⁻¹ on the accelerations: what one newton on degree of freedom j does.
    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        let n = self.n_dof();
        (0..n).map(|j| (n, self.mass_inverse.column(j).iter().copied().collect())).collect()
    }
    /// One term per closed contact: its friction force `F = N μ(s)` (eq. 63)
    /// with N frozen, gradient `N μ'(s) ∇s` over the slip alone (the normal
    /// force's own stiffness stays explicit), effect `M⁻¹ t` on the strip and
    /// `−t/m` on the race for a race contact, `−M⁻¹ t` for a housing contact
    /// (whose friction opposes the node's slip `s = q̇·t`).
    fn friction_stiff_terms(&self, u: [f64; 2], v: [f64; 2], x: &[f64], race: &RaceStates, out: &mut Vec<StiffTerm>) {
        if !self.implicit_friction {
            return;
        }
        let n = self.n_dof();
        let (q, qd) = x.split_at(n);
        let at = |dof: usize| race.internal + n + dof;
        for c in &self.race_contacts {
            let Some(law) = self.closed_law(self.race_contact_stiffness, self.race_gap(c, u, v, q, qd)) else { continue };
            let (sigma, t) = (law.slope(), c.tangent);
            out.push(StiffTerm {
                d_states: [
                    (race.velocity[0], sigma * t[0]),
                    (race.velocity[1], sigma * t[1]),
                    (at(c.dofs[0]), -sigma * t[0]),
                    (at(c.dofs[1]), -sigma * t[1]),
                    (0, 0.0),
                    (0, 0.0),
                ],
                rates: [(race.velocity[0], -t[0] / race.mass), (race.velocity[1], -t[1] / race.mass), (0, 0.0), (0, 0.0), (0, 0.0), (0, 0.0)],
                rate_columns: [(c.dofs[0], t[0]), (c.dofs[1], t[1])],
                saturation: Some(law),
                ..StiffTerm::default()
            });
        }
        for c in &self.housing_contacts {
            let Some(law) = self.closed_law(self.housing_stiffness, self.housing_gap(c, q, qd)) else { continue };
            let (sigma, t) = (law.slope(), c.tangent);
            out.push(StiffTerm {
                d_states: [(at(c.dofs[0]), sigma * t[0]), (at(c.dofs[1]), sigma * t[1]), (0, 0.0), (0, 0.0), (0, 0.0), (0, 0.0)],
                rate_columns: [(c.dofs[0], -t[0]), (c.dofs[1], -t[1])],
                saturation: Some(law),
                ..StiffTerm::default()
            });
        }
    }
    /// Strain energy of the strip plus that of the closed contacts' springs.
    fn potential_energy(&self, u: [f64; 2], x: &[f64]) -> f64 {
        let n = self.n_dof();
        let q = DVector::from_column_slice(&x[..n]);
        let zero = vec![0.0; n];
        let mut e = 0.5 * (q.transpose() * &self.stiffness * &q)[(0, 0)];
        for c in &self.race_contacts {
            let d = self.race_gap(c, u, [0.0; 2], &x[..n], &zero).0;
            if d > 0.0 {
                e += 0.5 * self.race_contact_stiffness * d * d;
            }
        }
        for c in &self.housing_contacts {
            let d = self.housing_gap(c, &x[..n], &zero).0;
            if d > 0.0 {
                e += 0.5 * self.housing_stiffness * d * d;
            }
        }
        e
    }
}

impl WavySpring {
    /// Kinetic energy of the strip, ½ q̇ᵀ M q̇, J.
    pub fn kinetic_energy(&self, x: &[f64]) -> f64 {
        let n = self.n_dof();
        let qd = DVector::from_column_slice(&x[n..2 * n]);
        0.5 * (qd.transpose() * &self.mass * &qd)[(0, 0)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spring(mu: f64, reduction: Reduction) -> WavySpring {
        let friction = StribeckFriction { mu_static: mu, mu_dynamic: mu, epsilon_f: 100.0, delta_f: 1.0 };
        WavySpring::new(WavySpringGeometry::table6(), reduction, 2e7, 5e8, 0.0, 0.0, friction).unwrap()
    }

    /// Integrates the spring alone (race held at `u`, moving at `v`) with RK4
    /// from `x`, returning the final state and the work the race's force did
    /// on the spring through its motion (zero for a race at rest).
    fn integrate(s: &WavySpring, x: &mut Vec<f64>, u: impl Fn(f64) -> ([f64; 2], [f64; 2]), dt: f64, steps: usize) -> f64 {
        let n = x.len();
        let mut work = 0.0;
        let rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
            let (uu, vv) = u(t);
            s.evaluate(uu, vv, x, dx).force
        };
        let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut tmp = vec![0.0; n];
        for i in 0..steps {
            let t = i as f64 * dt;
            let f1 = rhs(t, x, &mut k1);
            for j in 0..n { tmp[j] = x[j] + 0.5 * dt * k1[j]; }
            let f2 = rhs(t + 0.5 * dt, &tmp, &mut k2);
            for j in 0..n { tmp[j] = x[j] + 0.5 * dt * k2[j]; }
            let f3 = rhs(t + 0.5 * dt, &tmp, &mut k3);
            for j in 0..n { tmp[j] = x[j] + dt * k3[j]; }
            let f4 = rhs(t + dt, &tmp, &mut k4);
            for j in 0..n { x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]); }
            // Work done on the spring by the race: −(force on the race)·v, Simpson in time.
            let v = |t: f64| u(t).1;
            let p = |f: [f64; 2], t: f64| -(f[0] * v(t)[0] + f[1] * v(t)[1]);
            work += dt / 6.0 * (p(f1, t) + 2.0 * p(f2, t + 0.5 * dt) + 2.0 * p(f3, t + 0.5 * dt) + p(f4, t + dt));
        }
        work
    }

    /// The friction terms are the friction part of the right-hand side's
    /// Jacobian: for a small change δ of the slips (node and race velocities,
    /// no contact damping, so the normal forces stay put), the strip's and the
    /// race's accelerations change by `Σ_k u_k (v_k·δ)`, with u_k through the
    /// columns of M⁻¹ and the race's 1/m, at both interfaces.
    #[test]
    fn the_friction_terms_are_the_friction_part_of_the_jacobian() {
        let friction = StribeckFriction { mu_static: 0.3, mu_dynamic: 0.3, epsilon_f: 1e4, delta_f: 1.0 };
        let s = WavySpring::new(WavySpringGeometry::table6(), Reduction::Guyan, 2e7, 5e8, 0.0, 0.0, friction).unwrap();
        let n = s.n_dof();
        let race = RaceStates { mass: 0.6, position: [0, 1], velocity: [2, 3], internal: 4 };
        // Race pressed down 40 µm and moving; crests pushed 1 µm into the housing; slips in the arctan's knee.
        let mut x = vec![0.0; 4 + 2 * n];
        (x[1], x[2], x[3]) = (-4e-5, 3e-5, -1e-5);
        for (k, c) in s.housing_contacts.iter().enumerate() {
            for i in 0..2 {
                x[4 + c.dofs[i]] = 1e-6 * c.normal[i];
                x[4 + n + c.dofs[i]] = 4e-5 * (k as f64 * 0.9).sin() * c.tangent[i];
            }
        }
        let rates = |x: &[f64]| {
            let mut dx = vec![0.0; 2 * n];
            let reaction = s.evaluate([x[0], x[1]], [x[2], x[3]], &x[4..], &mut dx);
            let mut a = vec![reaction.force[0] / race.mass, reaction.force[1] / race.mass];
            a.extend_from_slice(&dx[n..]);
            a
        };
        let mut terms = Vec::new();
        s.friction_stiff_terms([x[0], x[1]], [x[2], x[3]], &x[4..], &race, &mut terms);
        let (closed_race, closed_housing) = s.contact_forces([x[0], x[1]], [x[2], x[3]], &x[4..]);
        let count = |c: &[ContactForce]| c.iter().filter(|f| f.normal > 0.0).count();
        assert!(count(&closed_race) >= 3 && count(&closed_housing) >= 3, "{} race, {} housing contacts closed", count(&closed_race), count(&closed_housing));
        assert_eq!(terms.len(), count(&closed_race) + count(&closed_housing));
        let mut delta = vec![0.0; x.len()];
        (delta[2], delta[3]) = (2e-8, -1e-8);
        for i in 0..n {
            delta[4 + n + i] = 1e-8 * ((i as f64) * 1.3).cos();
        }
        let shifted: Vec<f64> = x.iter().zip(&delta).map(|(a, d)| a + d).collect();
        let (a0, a1) = (rates(&x), rates(&shifted));
        let mut predicted = vec![0.0; 2 + n];
        for t in &terms {
            let force: f64 = t.d_states.iter().map(|&(i, d)| d * delta[i]).sum();
            for &(i, r) in &t.rates {
                if r != 0.0 {
                    predicted[i - 2] += r * force;
                }
            }
            for &(j, a) in &t.rate_columns {
                for (p, m) in predicted[2..].iter_mut().zip(s.mass_inverse.column(j).iter()) {
                    *p += a * force * m;
                }
            }
        }
        let scale = predicted.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        assert!(scale > 0.0);
        for (i, (p, (b, a))) in predicted.iter().zip(a1.iter().zip(&a0)).enumerate() {
            assert!((p - (b - a)).abs() < 1e-3 * scale, "row {i}: T δ {p:.6e} against Δf {:.6e}", b - a);
        }
    }

    /// Frictionless, undamped: strain, contact and kinetic energy are
    /// conserved while the strip rings against the race and the housing.
    #[test]
    fn a_frictionless_spring_conserves_energy_in_free_vibration() {
        for reduction in [Reduction::Guyan, Reduction::Full] {
            let s = spring(0.0, reduction);
            let n = s.n_dof();
            let mut x = vec![0.0; 2 * n];
            // Every contact node moving outward or inward at up to 5 cm/s.
            for (k, c) in s.race_contacts.iter().chain(&s.housing_contacts).enumerate() {
                let speed = 0.05 * ((k as f64 * 1.7).sin());
                x[n + c.dofs[0]] = speed * c.normal[0];
                x[n + c.dofs[1]] = speed * c.normal[1];
            }
            let energy = |x: &[f64]| s.potential_energy([0.0; 2], x) + s.kinetic_energy(x);
            let e0 = energy(&x);
            let dt = if reduction == Reduction::Full { 2e-8 } else { 2e-7 };
            let span = if reduction == Reduction::Full { 2e-4 } else { 1e-3 };
            integrate(&s, &mut x, |_| ([0.0; 2], [0.0; 2]), dt, (span / dt) as usize);
            let closed = s.contact_forces([0.0; 2], [0.0; 2], &x);
            assert!(closed.0.iter().chain(&closed.1).any(|c| c.normal > 0.0) || s.potential_energy([0.0; 2], &x) > 0.0);
            let e1 = energy(&x);
            assert!((e1 / e0 - 1.0).abs() < 2e-3, "{reduction:?}: {e0} → {e1}");
        }
    }

    /// With friction the spring dissipates: the work the moving race does on
    /// it equals the energy it stores plus what friction turned into heat, and
    /// the heat is positive.
    #[test]
    fn friction_dissipates_the_work_the_race_does() {
        let s = spring(0.3, Reduction::Guyan);
        let n = s.n_dof();
        let mut x = vec![0.0; 2 * n];
        // The race pressed down 50 µm and swept sideways ±30 µm at 200 Hz.
        let w = 2.0 * std::f64::consts::PI * 200.0;
        let ramp = 2e-3;
        let u = |t: f64| {
            let r = (t / ramp).min(1.0);
            let dr = if t < ramp { 1.0 / ramp } else { 0.0 };
            ([3e-5 * (w * t).sin(), -5e-5 * r], [3e-5 * w * (w * t).cos(), -5e-5 * dr])
        };
        let (dt, span) = (4e-7, 6e-3);
        let work = integrate(&s, &mut x, u, dt, (span / dt) as usize);
        let (uf, _) = u(span);
        let stored = s.potential_energy(uf, &x) + s.kinetic_energy(&x);
        let heat = work - stored;
        assert!(work > 0.0 && heat > 0.2 * work, "work {work:.4e} J, stored {stored:.4e} J");
        // Frictionless, the same motion returns (almost) all the work.
        let s0 = spring(0.0, Reduction::Guyan);
        let mut x0 = vec![0.0; 2 * n];
        let work0 = integrate(&s0, &mut x0, u, dt, (span / dt) as usize);
        let stored0 = s0.potential_energy(uf, &x0) + s0.kinetic_energy(&x0);
        assert!((work0 - stored0).abs() < 0.02 * work0.abs().max(stored0), "frictionless: work {work0:.4e} vs stored {stored0:.4e}");
    }
}
