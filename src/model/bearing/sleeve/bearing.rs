//! The sleeve auxiliary bearing as a drop component (chapter VI): the rigid
//! rotor surface against the bore nodes of an elastic, heat-conducting sleeve
//! (section 6.1.4), the sleeve in modal coordinates on its mount, and its
//! temperature field loading it through thermal expansion (eqs. 101–105).
//!
//! States: the modal coordinates q (m), their rates q̇ (m), then the
//! temperature rises of the nodes not held at ambient when heat is modelled.
//! The sleeve does not turn: the whole slip is the rotor's.

use nalgebra::{DMatrix, DVector, DVectorView, DVectorViewMut};

use crate::model::component::{Component, ContactReport, PortLoad, RotorPort};

use super::contact::{NodeContact, NodeForce};
use super::heat::SleeveHeat;
use super::material::SleeveMaterial;
use super::plane_strain::von_mises;
use super::structure::SleeveStructure;

/// A sleeve (bushing) auxiliary bearing.
#[derive(Debug, Clone)]
pub struct SleeveBearing {
    pub name: String,
    pub node: usize,
    pub contact: NodeContact,
    pub structure: SleeveStructure,
    pub heat: Option<SleeveHeat>,
    pub material: SleeveMaterial,
    /// Gravity acting on the sleeve, m/s² (along −z).
    pub gravity: f64,
    /// Unit outward normals (cos θ_j, sin θ_j) of the bore nodes.
    normals: Vec<[f64; 2]>,
    /// The sleeve's mass, kg, and its weight as a modal load.
    mass: f64,
    weight: DVector<f64>,
    /// Quasi-static displacement under the weight (the residual modes'), every dof and each bore node's, m.
    weight_sag: DVector<f64>,
    weight_bore: Vec<[f64; 2]>,
}

/// A bore node the rotor reaches before the contact forces' own give.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    node: usize,
    /// Penetration δ⁰, m.
    depth: f64,
    slip: f64,
    /// Friction coefficient at that slip (eq. 109).
    mu: f64,
}

/// The candidates at one instant, and the deepest penetration of any node reached.
#[derive(Debug, Clone, Default)]
struct Candidates {
    nodes: Vec<Candidate>,
    deepest: f64,
}

/// The bore nodes in contact at one instant.
#[derive(Debug, Clone, Default)]
struct Contacts {
    /// (bore node, its contact).
    nodes: Vec<(usize, NodeForce)>,
    /// Largest penetration of any bore node before the contact forces' own give, m.
    deepest: f64,
}

/// The sleeve's fields at one instant, for results and plots.
#[derive(Debug, Clone, PartialEq)]
pub struct SleeveFields {
    /// Von Mises stress at each element's centre, Pa.
    pub von_mises: Vec<f64>,
    /// Temperature rise at each mesh node, K.
    pub temperature_rise: Vec<f64>,
    /// Displacement of each mesh node `[y, z]`, m.
    pub displacement: Vec<[f64; 2]>,
}

impl SleeveBearing {
    pub fn new(
        name: String,
        node: usize,
        contact: NodeContact,
        structure: SleeveStructure,
        heat: Option<SleeveHeat>,
        material: SleeveMaterial,
        gravity: f64,
    ) -> Self {
        let mesh = &structure.mesh;
        let normals = mesh
            .bore_nodes()
            .iter()
            .map(|&k| {
                let p = mesh.nodes[k];
                let r = p[0].hypot(p[1]);
                [p[0] / r, p[1] / r]
            })
            .collect();
        let mass = -structure.weight(1.0).iter().skip(1).step_by(2).sum::<f64>();
        let weight_nodal = structure.weight(gravity);
        let weight = structure.modal_load(&weight_nodal);
        let weight_sag = &structure.residual * &weight_nodal;
        let weight_bore = mesh.bore_nodes().iter().map(|&k| [weight_sag[2 * k], weight_sag[2 * k + 1]]).collect();
        Self { name, node, contact, structure, heat, material, gravity, normals, mass, weight, weight_sag, weight_bore }
    }

    fn n_modes(&self) -> usize {
        self.structure.n_modes()
    }

    /// Penalty stiffness as a multiple of the sleeve's largest stiffness entry (the text: 10⁴).
    pub fn penalty_factor(&self) -> f64 {
        self.contact.penalty / self.structure.largest_stiffness
    }

    /// Displacement of bore node `j` from everything but the contact forces:
    /// the dynamic modes, and the quasi-static give under the weight and the expansion.
    fn bore_position(&self, j: usize, q: &[f64], rises: &[f64]) -> [f64; 2] {
        let mut u = self.structure.bore_displacement(j, q);
        u[0] += self.weight_bore[j][0];
        u[1] += self.weight_bore[j][1];
        if let Some(h) = &self.heat {
            let (ry, rz) = (h.bore_expansion.row(2 * j), h.bore_expansion.row(2 * j + 1));
            for (i, &t) in rises.iter().enumerate() {
                u[0] += ry[i] * t;
                u[1] += rz[i] * t;
            }
        }
        u
    }

    /// The bore nodes the rotor reaches, before the contact forces' own give:
    /// each one's penetration δ⁰ (eq. 111), slip and friction coefficient.
    fn candidates(&self, port: &RotorPort, x: &[f64]) -> Candidates {
        let m = self.n_modes();
        let (q, qd, rises) = (&x[..m], &x[m..2 * m], &x[2 * m..]);
        let reach = port.position[0].hypot(port.position[1]);
        let mut out = Candidates { nodes: Vec::new(), deepest: f64::NEG_INFINITY };
        for (j, &n) in self.normals.iter().enumerate() {
            // The far side of the bore cannot be reached: skip it without the modal sums.
            let toward = port.position[0] * n[0] + port.position[1] * n[1];
            if toward < 0.5 * reach.min(self.contact.clearance) {
                continue;
            }
            let depth = self.contact.penetration(port, n, self.bore_position(j, q, rises));
            out.deepest = out.deepest.max(depth);
            if depth > 0.0 {
                let slip = self.contact.slip(port, n, self.structure.bore_displacement(j, qd));
                out.nodes.push(Candidate { node: j, depth, slip, mu: self.contact.friction.coefficient(slip) });
            }
        }
        out
    }

    /// The contact forces of eqs. (107)–(111) at the bore nodes the rotor
    /// reaches. The nodes' quasi-static give couples them:
    /// `δ_a = δ⁰_a − Σ_b n_aᵀ W_ab (n_b + μ_b t_b) F_b` with `F = K_p δ`, a
    /// small linear system over the nodes in contact, solved with the nodes
    /// that would pull dropped until every force pushes.
    fn contacts(&self, port: &RotorPort, x: &[f64]) -> Contacts {
        let Candidates { nodes: mut active, deepest } = self.candidates(port, x);
        let w = &self.structure.bore_residual;
        while !active.is_empty() {
            let k = active.len();
            let a = DMatrix::from_fn(k, k, |r, c| {
                let (ja, jb) = (active[r].node, active[c].node);
                let (na, nb, mu) = (self.normals[ja], self.normals[jb], active[c].mu);
                let dir = [nb[0] - mu * nb[1], nb[1] + mu * nb[0]];
                let block = |p: usize, s: usize| w[(2 * ja + p, 2 * jb + s)];
                let give = [block(0, 0) * dir[0] + block(0, 1) * dir[1], block(1, 0) * dir[0] + block(1, 1) * dir[1]];
                let own = if r == c { 1.0 / self.contact.penalty } else { 0.0 };
                own + na[0] * give[0] + na[1] * give[1]
            });
            let rhs = DVector::from_iterator(k, active.iter().map(|c| c.depth));
            let Some(forces) = a.lu().solve(&rhs) else { break };
            if forces.iter().all(|&f| f >= 0.0) {
                let nodes = active
                    .iter()
                    .zip(forces.iter())
                    .map(|(c, &f)| (c.node, NodeForce { penetration: f / self.contact.penalty, normal: f, friction: c.mu * f, slip: c.slip }))
                    .collect();
                return Contacts { nodes, deepest };
            }
            let mut i = 0;
            active.retain(|_| {
                i += 1;
                forces[i - 1] >= 0.0
            });
        }
        Contacts { nodes: Vec::new(), deepest }
    }

    /// The sleeve's stress, temperature and displacement fields at the rotor
    /// position `port` and states `x`.
    pub fn fields(&self, port: &RotorPort, x: &[f64]) -> SleeveFields {
        self.fields_with(&self.contacts(port, x), x)
    }

    /// The fields under known contacts: `u = R q + G_res (f_contact + f_weight + G ΔT)`,
    /// the contact's share from the residual's columns at the few loaded dofs.
    fn fields_with(&self, contacts: &Contacts, x: &[f64]) -> SleeveFields {
        let mesh = &self.structure.mesh;
        let s = &self.structure;
        let m = self.n_modes();
        let rises = match &self.heat {
            Some(h) => h.nodal_rises(mesh.n_nodes(), &x[2 * m..]),
            None => vec![0.0; mesh.n_nodes()],
        };
        let mut u = &s.recovery * DVectorView::from_slice(&x[..m], m) + &self.weight_sag;
        if let Some(h) = &self.heat {
            u.gemv(1.0, &h.expansion_give, &DVectorView::from_slice(&x[2 * m..], h.n_states()), 1.0);
        }
        for (j, c) in &contacts.nodes {
            let on = c.on_node(self.normals[*j]);
            u.axpy(on[0], &s.residual.column(s.bore_dofs[2 * j]), 1.0);
            u.axpy(on[1], &s.residual.column(s.bore_dofs[2 * j + 1]), 1.0);
        }
        let alpha = self.heat.as_ref().map_or(0.0, |h| h.expansion);
        let von_mises = mesh
            .elements
            .iter()
            .map(|e| {
                let xe = e.map(|k| mesh.nodes[k]);
                let ue: [f64; 8] = std::array::from_fn(|l| u[2 * e[l / 2] + l % 2]);
                von_mises(&s.elastic.centre_stress(&xe, &ue, alpha, &e.map(|k| rises[k])))
            })
            .collect();
        let displacement = (0..mesh.n_nodes()).map(|k| [u[2 * k], u[2 * k + 1]]).collect();
        SleeveFields { von_mises, temperature_rise: rises, displacement }
    }
}

impl Component for SleeveBearing {
    fn name(&self) -> &str {
        &self.name
    }
    fn node(&self) -> usize {
        self.node
    }
    fn clearance(&self) -> f64 {
        self.contact.clearance
    }
    fn n_states(&self) -> usize {
        2 * self.n_modes() + self.heat.as_ref().map_or(0, |h| h.n_states())
    }

    /// The sleeve at rest, sagged under its own weight on its mount, at ambient.
    fn initial_state(&self, x: &mut [f64]) {
        x.fill(0.0);
        for k in 0..self.n_modes() {
            x[k] = self.weight[k] / self.structure.omega2[k];
        }
    }

    fn state_scales(&self, scale: &mut [f64]) {
        let m = self.n_modes();
        // A mass-normalised coordinate of size c√(m_sleeve) moves the bore by ~c;
        // the sleeve's deformations are a fraction of it.
        let mass = self.mass;
        let size = 1e-2 * self.contact.clearance * mass.sqrt();
        let highest = self.structure.omega2.max().sqrt();
        scale[..m].fill(size);
        scale[m..2 * m].fill(size * highest);
        scale[2 * m..].fill(10.0);
    }

    fn rhs(&self, port: &RotorPort, x: &[f64], dx: &mut [f64]) -> PortLoad {
        let m = self.n_modes();
        let s = &self.structure;
        let (q, rest) = x.split_at(m);
        let (qd, rises) = rest.split_at(m);
        let (dq, drest) = dx.split_at_mut(m);
        let (dqd, drises) = drest.split_at_mut(m);
        dq.copy_from_slice(qd);
        // q̈ = Rᵀ f − C_q q̇ − Λ q (+ the expansion's modal load), Ṫ = −C⁻¹(K + H) ΔT (+ heat in).
        let mut acc = DVectorViewMut::from_slice(dqd, m);
        acc.gemv(-1.0, &s.modal_damping, &DVectorView::from_slice(qd, m), 0.0);
        for k in 0..m {
            acc[k] += self.weight[k] - s.omega2[k] * q[k];
        }
        if let Some(h) = &self.heat {
            let t = DVectorView::from_slice(rises, rises.len());
            acc.gemv(1.0, &h.modal_expansion, &t, 1.0);
            DVectorViewMut::from_slice(drises, rises.len()).gemv(-1.0, &h.decay, &t, 0.0);
        }
        let mut load = PortLoad::default();
        for (j, f) in self.contacts(port, x).nodes {
            let on_node = f.on_node(self.normals[j]);
            let (ry, rz) = (s.bore_rows.row(2 * j), s.bore_rows.row(2 * j + 1));
            for k in 0..m {
                dqd[k] += ry[k] * on_node[0] + rz[k] * on_node[1];
            }
            load.force[0] -= on_node[0];
            load.force[1] -= on_node[1];
            load.spin_torque -= self.contact.shaft_radius * f.friction;
            if let Some(h) = &self.heat {
                let p = f.heat();
                for (i, d) in drises.iter_mut().enumerate() {
                    *d += h.inflow[(i, j)] * p;
                }
            }
        }
        load
    }

    fn gap(&self, port: &RotorPort, x: &[f64]) -> f64 {
        let deepest = self.candidates(port, x).deepest;
        if deepest.is_finite() { -deepest } else { self.contact.clearance - port.position[0].hypot(port.position[1]) }
    }

    /// The penetration is the contact's, `F_n/K_p` at the deepest node in
    /// contact (the gap while apart), as for the other bearings. The text's
    /// "penetration" (Fig. 84: 0.0187 mm for bronze) is the rotor's excursion
    /// beyond the clearance, the give of the sleeve and its mount included:
    /// the drop summary's `max_excursion_m`. The normal force is the sum over
    /// the bore nodes (eq. 110).
    fn report(&self, port: &RotorPort, x: &[f64]) -> ContactReport {
        let contacts = self.contacts(port, x);
        let mut r = ContactReport {
            penetration: if contacts.deepest.is_finite() {
                contacts.deepest
            } else {
                port.position[0].hypot(port.position[1]) - self.contact.clearance
            },
            shaft_surface_speed: port.spin_speed * self.contact.shaft_radius,
            ..Default::default()
        };
        let mut heaviest = 0.0;
        for (i, (_, f)) in contacts.nodes.iter().enumerate() {
            r.penetration = if i == 0 { f.penetration } else { r.penetration.max(f.penetration) };
            r.normal_force += f.normal;
            r.friction_power += f.heat();
            if f.normal > heaviest {
                heaviest = f.normal;
                r.slip_velocity = f.slip;
            }
        }
        let fields = self.fields_with(&contacts, x);
        let n_bore = self.normals.len();
        let centre = self.structure.mesh.bore_nodes().iter().fold([0.0, 0.0], |c, &k| {
            let u = fields.displacement[k];
            [c[0] + u[0] / n_bore as f64, c[1] + u[1] / n_bore as f64]
        });
        r.race_position = centre;
        r.relative_position = [port.position[0] - centre[0], port.position[1] - centre[1]];
        r.peak_von_mises_pa = Some(peak_von_mises(&fields));
        r.hottest_rise_k = self.heat.as_ref().map(|_| fields.temperature_rise.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        r
    }

    /// Modal kinetic and strain energy with the weight's potential, the
    /// quasi-static give's strain energy `½ fᵀ W f` under the contact forces,
    /// and the penalty springs' `½ F²/K_p` (the thermal load's work is not
    /// mechanical energy; the constant share of the weight is left out).
    fn energy(&self, port: &RotorPort, x: &[f64]) -> f64 {
        let m = self.n_modes();
        let (q, qd) = (&x[..m], &x[m..2 * m]);
        let modal: f64 = (0..m).map(|k| 0.5 * qd[k] * qd[k] + 0.5 * self.structure.omega2[k] * q[k] * q[k] - self.weight[k] * q[k]).sum();
        let contacts = self.contacts(port, x);
        let mut f = DVector::zeros(2 * self.normals.len());
        let mut penalty = 0.0;
        for (j, c) in &contacts.nodes {
            let on = c.on_node(self.normals[*j]);
            f[2 * j] = on[0];
            f[2 * j + 1] = on[1];
            penalty += 0.5 * c.normal * c.normal / self.contact.penalty;
        }
        let give = 0.5 * f.dot(&(&self.structure.bore_residual * &f));
        modal + give + penalty
    }
}

/// Largest von Mises stress of the fields, Pa.
pub fn peak_von_mises(fields: &SleeveFields) -> f64 {
    fields.von_mises.iter().copied().fold(0.0, f64::max)
}
