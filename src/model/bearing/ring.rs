//! Lumped ("ring") auxiliary bearing: one rigid race of given mass and spin
//! inertia, caught by the shaft through a Hertzian line contact with Stribeck
//! friction (eqs. 18–27), spun up by friction, slowed by its drag torque, and
//! mounted on a [`Support`].
//!
//! States: `[u_y, u_z, v_y, v_z, ω]` of the race, then the support's own.

use crate::model::component::{Component, ContactReport, PortLoad, RotorPort};
use crate::model::contact::{LineContact, StribeckFriction};
use crate::model::support::{Support, SupportLaw};

use super::drag_torque::DragTorque;

const OWN_STATES: usize = 5;

/// A rigid-race auxiliary bearing.
#[derive(Debug, Clone)]
pub struct RingBearing {
    pub name: String,
    /// Rotor node at the bearing.
    pub node: usize,
    /// Radial clearance c between shaft and race bore, m.
    pub clearance: f64,
    /// Shaft surface radius R_r at the bearing, m.
    pub shaft_radius: f64,
    /// Race radial mass (everything that moves with the race on its support), kg.
    pub mass: f64,
    /// Race spin inertia, kg·m².
    pub spin_inertia: f64,
    pub contact: LineContact,
    pub friction: StribeckFriction,
    pub drag: DragTorque,
    pub support: Support,
    /// Gravity acting on the race, m/s² (along −z).
    pub gravity: f64,
}

/// Contact kinematics and forces at one instant.
struct ContactState {
    normal_force: f64,
    friction_force: f64,
    penetration: f64,
    normal: [f64; 2],
    relative: [f64; 2],
    slip: f64,
}

impl RingBearing {
    /// Race bore radius R_b = R_r + c, m.
    pub fn race_radius(&self) -> f64 {
        self.shaft_radius + self.clearance
    }

    /// Eqs. (18)–(27) for the shaft at `port` and the race state `x`.
    #[inline]
    fn contact_state(&self, port: &RotorPort, x: &[f64]) -> ContactState {
        let relative = [port.position[0] - x[0], port.position[1] - x[1]];
        let e = (relative[0] * relative[0] + relative[1] * relative[1]).sqrt();
        let penetration = e - self.clearance;
        if penetration <= 0.0 || e == 0.0 {
            return ContactState {
                normal_force: 0.0,
                friction_force: 0.0,
                penetration,
                normal: [0.0, 0.0],
                relative,
                slip: 0.0,
            };
        }
        let normal = [relative[0] / e, relative[1] / e];
        let tangent = [-normal[1], normal[0]];
        let dv = [port.velocity[0] - x[2], port.velocity[1] - x[3]];
        let rate = dv[0] * normal[0] + dv[1] * normal[1];
        // Slip of the shaft surface over the race surface at the contact point, eq. (27).
        let slip = dv[0] * tangent[0] + dv[1] * tangent[1] + port.spin_speed * self.shaft_radius
            - x[4] * self.race_radius();
        let normal_force = self.contact.normal_force(penetration, rate);
        let friction_force = self.friction.coefficient(slip) * normal_force;
        ContactState { normal_force, friction_force, penetration, normal, relative, slip }
    }
}

impl Component for RingBearing {
    fn name(&self) -> &str {
        &self.name
    }
    fn node(&self) -> usize {
        self.node
    }
    fn clearance(&self) -> f64 {
        self.clearance
    }
    fn n_states(&self) -> usize {
        OWN_STATES + self.support.n_states()
    }
    fn initial_state(&self, x: &mut [f64]) {
        x[..OWN_STATES].fill(0.0);
        self.support.initial_state(&mut x[OWN_STATES..]);
    }
    fn state_scales(&self, scale: &mut [f64]) {
        let c = self.clearance;
        scale[..4].copy_from_slice(&[c, c, c * 1e3, c * 1e3]);
        scale[4] = 1e3;
        self.support.state_scales(&mut scale[OWN_STATES..]);
    }

    #[inline]
    fn rhs(&self, port: &RotorPort, x: &[f64], dx: &mut [f64]) -> PortLoad {
        let s = self.contact_state(port, x);
        let n = s.normal;
        let t = [-n[1], n[0]];
        // Contact force on the shaft: normal push inwards, friction against slip (eqs. 18–20).
        let on_shaft = [
            -s.normal_force * n[0] - s.friction_force * t[0],
            -s.normal_force * n[1] - s.friction_force * t[1],
        ];
        let (own, support_x) = x.split_at(OWN_STATES);
        let (d_own, d_support) = dx.split_at_mut(OWN_STATES);
        let housing = self.support.evaluate([own[0], own[1]], [own[2], own[3]], support_x, d_support);
        d_own[0] = own[2];
        d_own[1] = own[3];
        d_own[2] = (housing[0] - on_shaft[0]) / self.mass;
        d_own[3] = (housing[1] - on_shaft[1]) / self.mass - self.gravity;
        let race_torque = self.race_radius() * s.friction_force + self.drag.torque(own[4], s.normal_force);
        d_own[4] = race_torque / self.spin_inertia;
        PortLoad { force: on_shaft, spin_torque: -self.shaft_radius * s.friction_force }
    }

    fn gap(&self, port: &RotorPort, x: &[f64]) -> f64 {
        let relative = [port.position[0] - x[0], port.position[1] - x[1]];
        self.clearance - (relative[0] * relative[0] + relative[1] * relative[1]).sqrt()
    }

    fn report(&self, port: &RotorPort, x: &[f64]) -> ContactReport {
        let s = self.contact_state(port, x);
        ContactReport {
            normal_force: s.normal_force,
            penetration: s.penetration,
            relative_position: s.relative,
            race_position: [x[0], x[1]],
            race_speed: x[4],
            shaft_surface_speed: port.spin_speed * self.shaft_radius,
            race_surface_speed: x[4] * self.race_radius(),
            slip_velocity: s.slip,
            friction_power: (s.friction_force * s.slip).abs(),
        }
    }

    fn energy(&self, port: &RotorPort, x: &[f64]) -> f64 {
        let s = self.contact_state(port, x);
        0.5 * self.mass * (x[2] * x[2] + x[3] * x[3])
            + 0.5 * self.spin_inertia * x[4] * x[4]
            + self.mass * self.gravity * x[1]
            + self.contact.potential_energy(s.penetration)
            + self.support.potential_energy([x[0], x[1]], &x[OWN_STATES..])
    }
}
