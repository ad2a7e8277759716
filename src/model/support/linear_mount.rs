//! Isotropic linear spring–damper mount of the race (housing fit or squirrel cage).

use super::{SupportLaw, SupportReaction};

/// `F = −k u − c u̇`, isotropic in the y–z plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMount {
    /// Radial stiffness k, N/m.
    pub stiffness: f64,
    /// Radial damping c, N·s/m.
    pub damping: f64,
}

impl SupportLaw for LinearMount {
    fn evaluate(&self, u: [f64; 2], v: [f64; 2], _x: &[f64], _dx: &mut [f64]) -> SupportReaction {
        SupportReaction::force([
            -self.stiffness * u[0] - self.damping * v[0],
            -self.stiffness * u[1] - self.damping * v[1],
        ])
    }
    fn potential_energy(&self, u: [f64; 2], _x: &[f64]) -> f64 {
        0.5 * self.stiffness * (u[0] * u[0] + u[1] * u[1])
    }

}
