//! Auxiliary (catcher) bearings. Each type is one file and one arm of
//! [`AuxBearing`]; all meet the [`Component`] contract.

mod ball;
mod drag_torque;
mod ring;
pub mod sleeve;

pub use ball::{BallBearing, BallLoad, FatigueSettings};
pub use drag_torque::DragTorque;
pub use ring::RingBearing;

use crate::model::component::{Component, ContactReport, PortLoad, RotorPort, StiffTerm};

/// The auxiliary bearing types catcher knows, dispatched statically.
#[derive(Debug, Clone)]
pub enum AuxBearing {
    /// Lumped rigid race on a support ("ring" type).
    Ring(RingBearing),
    /// Ball-by-ball bearing ("ball" type).
    Ball(BallBearing),
}

macro_rules! dispatch {
    ($self:ident, $b:ident => $e:expr) => {
        match $self {
            AuxBearing::Ring($b) => $e,
            AuxBearing::Ball($b) => $e,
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
}
