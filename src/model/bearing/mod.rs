//! Auxiliary (catcher) bearings. Each type is one file and one arm of
//! [`AuxBearing`]; all meet the [`Component`] contract.

mod ball;
mod drag_torque;
mod ring;
pub mod sleeve;

pub use ball::{BallBearing, BallLoad, FatigueSettings};
pub use drag_torque::DragTorque;
pub use ring::RingBearing;

use crate::model::support::Support;
use crate::model::component::{Component, ContactReport, PortLoad, RotorPort, StiffTerm};

/// The auxiliary bearing types catcher knows, dispatched statically.
#[derive(Debug, Clone)]
pub enum AuxBearing {
    /// Lumped rigid race on a support ("ring" type).
    Ring(RingBearing),
    /// Ball-by-ball bearing ("ball" type).
    Ball(BallBearing),
    /// Elastic, heat-conducting sleeve ("sleeve" type, chapter VI).
    Sleeve(Box<sleeve::SleeveBearing>),
}

impl AuxBearing {
    /// The race's support, for the types mounted on one (the sleeve carries its own mount).
    pub fn support(&self) -> Option<&Support> {
        match self {
            AuxBearing::Ring(r) => Some(&r.support),
            AuxBearing::Ball(b) => Some(&b.support),
            AuxBearing::Sleeve(_) => None,
        }
    }

    pub fn support_mut(&mut self) -> Option<&mut Support> {
        match self {
            AuxBearing::Ring(r) => Some(&mut r.support),
            AuxBearing::Ball(b) => Some(&mut b.support),
            AuxBearing::Sleeve(_) => None,
        }
    }

    /// Yield strength of the bearing body whose stress the results report, Pa.
    pub fn yield_strength(&self) -> Option<f64> {
        match self {
            AuxBearing::Sleeve(s) => Some(s.material.yield_strength),
            _ => None,
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $b:ident => $e:expr) => {
        match $self {
            AuxBearing::Ring($b) => $e,
            AuxBearing::Ball($b) => $e,
            AuxBearing::Sleeve($b) => $e,
        }
    };
}

impl Component for AuxBearing {
    fn name(&self) -> &str {
        dispatch!(self, b => b.name())
    }
    fn node(&self) -> usize {
        dispatch!(self, b => b.node())
    }
    fn clearance(&self) -> f64 {
        dispatch!(self, b => b.clearance())
    }
    fn n_states(&self) -> usize {
        dispatch!(self, b => b.n_states())
    }
    fn initial_state(&self, x: &mut [f64]) {
        dispatch!(self, b => b.initial_state(x))
    }
    fn state_scales(&self, scale: &mut [f64]) {
        dispatch!(self, b => b.state_scales(scale))
    }
    #[inline]
    fn rhs(&self, port: &RotorPort, x: &[f64], dx: &mut [f64]) -> PortLoad {
        dispatch!(self, b => b.rhs(port, x, dx))
    }
    fn gap(&self, port: &RotorPort, x: &[f64]) -> f64 {
        dispatch!(self, b => b.gap(port, x))
    }
    fn report(&self, port: &RotorPort, x: &[f64]) -> ContactReport {
        dispatch!(self, b => b.report(port, x))
    }
    fn energy(&self, port: &RotorPort, x: &[f64]) -> f64 {
        dispatch!(self, b => b.energy(port, x))
    }
    fn stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        dispatch!(self, b => b.stiff_terms(port, x, out))
    }
    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        dispatch!(self, b => b.rate_columns())
    }
    fn coupling_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        dispatch!(self, b => b.coupling_stiff_terms(port, x, out))
    }
    fn friction_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        dispatch!(self, b => b.friction_stiff_terms(port, x, out))
    }
    fn rhs_with_friction_terms(&self, port: &RotorPort, x: &[f64], dx: &mut [f64], out: &mut Vec<StiffTerm>) -> PortLoad {
        dispatch!(self, b => b.rhs_with_friction_terms(port, x, dx, out))
    }
}
