//! Rigid disk lumped at a rotor node (impeller, motor core, thrust collar).

use nalgebra::DMatrix;

use super::dof::{Dof, dof_index};

/// A rigid disk: mass plus polar and diametral inertia at one node.
#[derive(Debug, Clone, PartialEq)]
pub struct Disk {
    /// Rotor node index.
    pub node: usize,
    /// Mass m, kg.
    pub mass: f64,
    /// Polar moment of inertia Ip (about the spin axis), kg·m².
    pub polar_inertia: f64,
    /// Diametral moment of inertia Id, kg·m².
    pub diametral_inertia: f64,
}

impl Disk {
    /// Adds the disk to the global mass and gyroscopic matrices.
    ///
    /// Gyroscopic moments of a spinning disk: `Id θ̈y + Ip Ω θ̇z = My`,
    /// `Id θ̈z − Ip Ω θ̇y = Mz`, so `G[θy, θz] = Ip = −G[θz, θy]`.
    pub fn scatter(&self, mass: &mut DMatrix<f64>, gyro: &mut DMatrix<f64>) {
        let (y, z) = (dof_index(self.node, Dof::Y), dof_index(self.node, Dof::Z));
        let (ty, tz) = (dof_index(self.node, Dof::ThetaY), dof_index(self.node, Dof::ThetaZ));
        mass[(y, y)] += self.mass;
        mass[(z, z)] += self.mass;
        mass[(ty, ty)] += self.diametral_inertia;
        mass[(tz, tz)] += self.diametral_inertia;
        gyro[(ty, tz)] += self.polar_inertia;
        gyro[(tz, ty)] -= self.polar_inertia;
    }
}
