//! Contact of the rigid rotor surface with one bore node of the sleeve
//! (section 6.1.4): the node's radial penetration (eq. 111), a penalty spring
//! (eq. 107), Stribeck friction on the relative tangential velocity
//! (eqs. 108–109) and the frictional heat (eq. 112).
//!
//! Eq. (110) prints the transformation of the nodal (normal, tangential)
//! forces to (y, z) as a rotation by −θ; with `n = (cos θ, sin θ)` the force on
//! the rotor is `−F_n n − F_t t` (t = (−sin θ, cos θ)), the rotor pushed back
//! toward the centre and dragged against its slip. The equal and opposite
//! force loads the node.
//!
//! Penetrations and forces of the nodes in contact are solved together
//! (the bore's quasi-static give couples them, see `structure`), so this file
//! holds the pieces: the node's penetration and slip, and its forces.

use crate::model::component::RotorPort;
use crate::model::contact::StribeckFriction;

/// One bore node's contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeContact {
    /// Penalty stiffness K_p, N/m.
    pub penalty: f64,
    /// Radial clearance between the rotor surface and the undeformed bore, m.
    pub clearance: f64,
    /// Rotor surface radius R_r, m.
    pub shaft_radius: f64,
    pub friction: StribeckFriction,
}

/// The contact at one node and instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NodeForce {
    /// Radial penetration δ, m (negative: the gap).
    pub penetration: f64,
    /// Normal force F_n, N (0 while apart).
    pub normal: f64,
    /// Friction force F_t along the node's tangent on the rotor's slip, N.
    pub friction: f64,
    /// Slip of the rotor surface over the node, m/s.
    pub slip: f64,
}

impl NodeContact {
    /// Radial penetration δ (eq. 111) of the rotor into the node with unit
    /// normal `n`, displaced `u`, m (negative: the gap).
    #[inline]
    pub fn penetration(&self, port: &RotorPort, n: [f64; 2], u: [f64; 2]) -> f64 {
        (port.position[0] - u[0]) * n[0] + (port.position[1] - u[1]) * n[1] - self.clearance
    }

    /// Slip of the rotor surface over the node moving `v` along its tangent, m/s.
    #[inline]
    pub fn slip(&self, port: &RotorPort, n: [f64; 2], v: [f64; 2]) -> f64 {
        (port.velocity[0] - v[0]) * -n[1] + (port.velocity[1] - v[1]) * n[0] + port.spin_speed * self.shaft_radius
    }
}

impl NodeForce {
    /// Force on the node `[F_y, F_z]` (minus that on the rotor), N, eq. (110).
    #[inline]
    pub fn on_node(&self, n: [f64; 2]) -> [f64; 2] {
        [self.normal * n[0] - self.friction * n[1], self.normal * n[1] + self.friction * n[0]]
    }

    /// Frictional heat, W, eq. (112).
    pub fn heat(&self) -> f64 {
        (self.friction * self.slip).abs()
    }
}
