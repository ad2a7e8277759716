//! The rotor: elements and disks assembled through the DOF map into the global
//! matrices of eq. (28), `M Ẍ + (C + Ω G) Ẋ + K X = F`.

use nalgebra::DMatrix;

use super::disk::Disk;
use super::dof::{DOF_PER_NODE, Dof, dof_index};
use super::rayleigh::RayleighDamping;
use super::timoshenko_element::TimoshenkoElement;

/// An isotropic linear spring–damper to ground at a node. Used by linear
/// (modal, Campbell) analysis only; it does not act during a drop.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSupport {
    /// Rotor node index.
    pub node: usize,
    /// Radial stiffness, N/m.
    pub stiffness: f64,
    /// Radial damping, N·s/m.
    pub damping: f64,
    /// Whether the support stays engaged through a drop (a test rig's
    /// self-aligning bearing, Fig. 116: a 1e8 N/m spring with no angular
    /// constraint); otherwise it acts only in `catcher modes`.
    pub in_drop: bool,
}

/// A flexible rotor: a chain of Timoshenko elements (element `e` joins nodes `e`
/// and `e+1`) with rigid disks, shaft damping and linear supports.
#[derive(Debug, Clone)]
pub struct Rotor {
    pub elements: Vec<TimoshenkoElement>,
    pub disks: Vec<Disk>,
    pub damping: RayleighDamping,
    pub supports: Vec<LinearSupport>,
}

/// Global matrices of the free rotor (no supports), size `n_dof × n_dof`.
#[derive(Debug, Clone)]
pub struct RotorMatrices {
    pub mass: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// Gyroscopic matrix per unit spin speed.
    pub gyroscopic: DMatrix<f64>,
}

impl Rotor {
    pub fn n_nodes(&self) -> usize {
        self.elements.len() + 1
    }

    pub fn n_dof(&self) -> usize {
        self.n_nodes() * DOF_PER_NODE
    }

    /// Axial position of each node from the first one, m.
    pub fn node_positions(&self) -> Vec<f64> {
        let mut x = vec![0.0];
        for e in &self.elements {
            x.push(x.last().unwrap() + e.length);
        }
        x
    }

    /// Total mass (shaft plus disks), kg.
    pub fn total_mass(&self) -> f64 {
        self.elements.iter().map(|e| e.mass()).sum::<f64>() + self.disks.iter().map(|d| d.mass).sum::<f64>()
    }

    /// Polar moment of inertia of the whole rotor about the spin axis, kg·m²;
    /// the inertia in the spin equation driven by friction torques, eq. (21).
    pub fn polar_inertia(&self) -> f64 {
        self.elements.iter().map(|e| e.polar_inertia()).sum::<f64>()
            + self.disks.iter().map(|d| d.polar_inertia).sum::<f64>()
    }

    /// Outer radius of the shaft surface at a node, m: the smaller of the
    /// adjacent elements' radii (the journal where a bearing sits).
    pub fn surface_radius(&self, node: usize) -> f64 {
        let left = node.checked_sub(1).and_then(|e| self.elements.get(e));
        let right = self.elements.get(node);
        [left, right]
            .into_iter()
            .flatten()
            .map(|e| e.outer_diameter / 2.0)
            .fold(f64::INFINITY, f64::min)
    }

    /// Assembles M, K and G of the free–free rotor by scattering element and disk matrices.
    pub fn matrices(&self) -> RotorMatrices {
        let n = self.n_dof();
        let mut mass = DMatrix::zeros(n, n);
        let mut stiffness = DMatrix::zeros(n, n);
        let mut gyroscopic = DMatrix::zeros(n, n);
        for (e, element) in self.elements.iter().enumerate() {
            let m = element.matrices();
            let base = e * DOF_PER_NODE;
            for a in 0..8 {
                for b in 0..8 {
                    mass[(base + a, base + b)] += m.mass[(a, b)];
                    stiffness[(base + a, base + b)] += m.stiffness[(a, b)];
                    gyroscopic[(base + a, base + b)] += m.gyroscopic[(a, b)];
                }
            }
        }
        for disk in &self.disks {
            disk.scatter(&mut mass, &mut gyroscopic);
        }
        RotorMatrices { mass, stiffness, gyroscopic }
    }

    /// Stiffness and damping of the linear supports, for linear analysis.
    pub fn support_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n_dof();
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        for s in &self.supports {
            for dof in [Dof::Y, Dof::Z] {
                let i = dof_index(s.node, dof);
                k[(i, i)] += s.stiffness;
                c[(i, i)] += s.damping;
            }
        }
        (k, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::material::Material;

    #[test]
    fn assembled_mass_equals_shaft_plus_disks() {
        let e = TimoshenkoElement {
            length: 0.1,
            outer_diameter: 0.05,
            inner_diameter: 0.01,
            material: Material::steel(),
            shear_coefficient: None,
        };
        let rotor = Rotor {
            elements: vec![e.clone(), e.clone(), e],
            disks: vec![Disk { node: 1, mass: 3.0, polar_inertia: 0.01, diametral_inertia: 0.005 }],
            damping: RayleighDamping::default(),
            supports: vec![],
        };
        let m = rotor.matrices().mass;
        let ones_y = nalgebra::DVector::from_fn(rotor.n_dof(), |i, _| if i % 4 == 0 { 1.0 } else { 0.0 });
        let total = (ones_y.transpose() * &m * &ones_y)[(0, 0)];
        assert!((total - rotor.total_mass()).abs() < 1e-10);
        assert_eq!(rotor.surface_radius(0), 0.025);
    }
}
