//! Lumped ("ring") auxiliary bearing: one rigid race of given mass and spin
//! inertia, caught by the shaft through the shaft–race contact (eqs. 18–27),
//! spun up by friction, slowed by its drag torque, and mounted on a [`Support`].
//!
//! States: `[u_y, u_z, v_y, v_z, ω]` of the race, then the support's own.

use crate::model::component::{Component, ContactReport, PortLoad, RotorPort, StiffTerm};
use crate::model::contact::{RaceMotion, ShaftRaceContact};
use crate::model::support::{RaceStates, Support, SupportLaw};

use super::drag_torque::DragTorque;

const OWN_STATES: usize = 5;

/// A rigid-race auxiliary bearing.
#[derive(Debug, Clone)]
pub struct RingBearing {
    pub name: String,
    /// Rotor node at the bearing.
    pub node: usize,
    /// Shaft against the race bore.
    pub shaft: ShaftRaceContact,
    /// Race radial mass (everything that moves with the race on its support), kg.
    pub mass: f64,
    /// Race spin inertia, kg·m².
    pub spin_inertia: f64,
    pub drag: DragTorque,
    pub support: Support,
    /// Gravity acting on the race, m/s² (along −z).
    pub gravity: f64,
}

impl Component for RingBearing {
    fn name(&self) -> &str {
        &self.name
    }
    fn node(&self) -> usize {
        self.node
    }
    fn clearance(&self) -> f64 {
        self.shaft.clearance
    }
    fn n_states(&self) -> usize {
        OWN_STATES + self.support.n_states()
    }
    fn initial_state(&self, x: &mut [f64]) {
        x[..OWN_STATES].fill(0.0);
        self.support.initial_state(&mut x[OWN_STATES..]);
    }
    fn state_scales(&self, scale: &mut [f64]) {
        let c = self.shaft.clearance;
        scale[..4].copy_from_slice(&[c, c, c * 1e3, c * 1e3]);
        scale[4] = 1e3;
        self.support.state_scales(&mut scale[OWN_STATES..]);
    }

    #[inline]
    fn rhs(&self, port: &RotorPort, x: &[f64], dx: &mut [f64]) -> PortLoad {
        let s = self.shaft.evaluate(port, &RaceMotion::from_states(x));
        self.rates(&s, x, dx)
    }

    fn rhs_with_friction_terms(&self, port: &RotorPort, x: &[f64], dx: &mut [f64], out: &mut Vec<StiffTerm>) -> PortLoad {
        let race = RaceMotion::from_states(x);
        let s = self.shaft.evaluate(port, &race);
        self.shaft.friction_term_of(&s, port, &race, self.mass, self.spin_inertia, out);
        self.support_friction_terms(x, out);
        self.rates(&s, x, dx)
    }

    fn gap(&self, port: &RotorPort, x: &[f64]) -> f64 {
        self.shaft.gap(port, [x[0], x[1]])
    }

    fn report(&self, port: &RotorPort, x: &[f64]) -> ContactReport {
        let mut r = self.shaft.report(port, &RaceMotion::from_states(x), None);
        (r.load_drag_power, r.viscous_drag_power) = self.drag.losses(x[4], r.normal_force);
        r
    }

    fn energy(&self, port: &RotorPort, x: &[f64]) -> f64 {
        let s = self.shaft.evaluate(port, &RaceMotion::from_states(x));
        0.5 * self.mass * (x[2] * x[2] + x[3] * x[3])
            + 0.5 * self.spin_inertia * x[4] * x[4]
            + self.mass * self.gravity * x[1]
            + self.shaft.contact.potential_energy(s.penetration)
            + self.support.potential_energy([x[0], x[1]], &x[OWN_STATES..])
    }

    fn coupling_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        // Of the terms `stiff_terms` builds the shaft contact's reach the
        // rotor; the support's friction terms are the others an IMEX step takes implicitly.
        self.shaft.coupling_stiff_terms(port, x, self.mass, self.spin_inertia, out);
        self.support_friction_terms(x, out);
    }

    fn friction_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        self.shaft.friction_stiff_terms(port, x, self.mass, self.spin_inertia, out);
        self.support_friction_terms(x, out);
    }

    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        self.support.rate_columns().into_iter().map(|(start, values)| (OWN_STATES + start, values)).collect()
    }

    fn stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        self.shaft.stiff_terms(port, x, self.mass, self.spin_inertia, out);
        self.support_friction_terms(x, out);
        crate::model::support::damping_stiff_terms(&self.support, [x[0], x[1]], [x[2], x[3]], &x[OWN_STATES..], self.mass, [0, 1], [2, 3], out);
    }
}

impl RingBearing {
    /// The support's friction terms on the race (states 0–3).
    fn support_friction_terms(&self, x: &[f64], out: &mut Vec<StiffTerm>) {
        let race = RaceStates { mass: self.mass, position: [0, 1], velocity: [2, 3], internal: OWN_STATES };
        self.support.friction_stiff_terms([x[0], x[1]], [x[2], x[3]], &x[OWN_STATES..], &race, out);
    }

    /// The race's and the housing's rates and the load on the shaft, with the
    /// shaft contact evaluated at `s`.
    #[inline(always)]
    fn rates(&self, s: &crate::model::contact::ShaftRaceState, x: &[f64], dx: &mut [f64]) -> PortLoad {
        let on_shaft = s.force_on_shaft();
        let (own, support_x) = x.split_at(OWN_STATES);
        let (d_own, d_support) = dx.split_at_mut(OWN_STATES);
        let housing = self.support.evaluate([own[0], own[1]], [own[2], own[3]], support_x, d_support);
        d_own[0] = own[2];
        d_own[1] = own[3];
        let net = [housing.force[0] - on_shaft[0], housing.force[1] - on_shaft[1] - self.mass * self.gravity];
        [d_own[2], d_own[3]] = housing.acceleration(self.mass, net);
        let race_torque = self.shaft.race_radius() * s.friction_force + self.drag.torque(own[4], s.normal_force);
        d_own[4] = race_torque / self.spin_inertia;
        PortLoad { force: on_shaft, spin_torque: -self.shaft.shaft_radius * s.friction_force }
    }
}
