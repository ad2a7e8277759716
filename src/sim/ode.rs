//! What the integrators integrate: a first-order system `ẏ = f(t, y)` with
//! error scales and contact-onset event functions. Integrators know nothing
//! else about the physics.

use thiserror::Error;

use super::low_rank::LowRankJacobian;

/// A first-order ODE system.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Typical magnitude of each state: the absolute part of the error tolerance is
    /// `tolerance × scale`.
    fn scales(&self) -> Vec<f64>;
    /// Number of event functions.
    fn n_events(&self) -> usize {
        0
    }
    /// Event functions, normalised to O(1): positive while a contact is open.
    /// An onset is a change from ≥ 0 to < 0.
    fn events(&self, _y: &[f64], _out: &mut [f64]) {}
    /// Writes the stiff part of the Jacobian ∂f/∂y at `y` into `jac` (cleared
    /// by the caller) as rank-one terms. Linearly implicit integrators treat it
    /// implicitly; explicit ones never ask. Default: nothing is stiff.
    fn stiff_jacobian(&self, _t: f64, _y: &[f64], _jac: &mut LowRankJacobian) {}
    /// The part of [`OdeSystem::stiff_jacobian`] that couples the system's
    /// parts (in a drop: the rotor with a bearing, through their contact), for
    /// integrators that treat only those terms implicitly and leave the
    /// parts' own stiffness to an explicit method. Default: all terms.
    fn coupling_stiff_jacobian(&self, t: f64, y: &[f64], jac: &mut LowRankJacobian) {
        self.stiff_jacobian(t, y, jac);
    }
    /// The terms of [`OdeSystem::coupling_stiff_jacobian`] that carry a
    /// friction law, in its order: what a step on the stick manifold
    /// ([`super::stick_projection`]) asks at each stage. Default: all coupling
    /// terms (the caller keeps those with a law).
    fn friction_stiff_jacobian(&self, t: f64, y: &[f64], jac: &mut LowRankJacobian) {
        self.coupling_stiff_jacobian(t, y, jac);
    }
    /// [`OdeSystem::rhs`] and [`OdeSystem::friction_stiff_jacobian`] at one
    /// state (`jac` cleared by the caller), for a system that reads both off
    /// the same contact evaluations. Default: the two calls.
    fn rhs_with_friction_terms(&self, t: f64, y: &[f64], dy: &mut [f64], jac: &mut LowRankJacobian) {
        self.rhs(t, y, dy);
        self.friction_stiff_jacobian(t, y, jac);
    }
}

/// One accepted step, with the derivatives at both ends (for Hermite interpolation).
pub struct Step<'a> {
    pub t0: f64,
    pub t1: f64,
    pub y0: &'a [f64],
    pub y1: &'a [f64],
    pub f0: &'a [f64],
    pub f1: &'a [f64],
}

impl Step<'_> {
    /// Cubic Hermite interpolation of the state at `t` in `[t0, t1]`.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let h = self.t1 - self.t0;
        let s = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        for i in 0..out.len() {
            out[i] = h00 * self.y0[i] + h10 * h * self.f0[i] + h01 * self.y1[i] + h11 * h * self.f1[i];
        }
    }
}

/// Whether integration goes on after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    Continue,
    Stop,
}

/// Sees every accepted step.
pub trait StepObserver {
    fn observe(&mut self, step: &Step) -> Control;
}

/// Work counters of an integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct IntegrationStats {
    pub steps: u64,
    pub rejected_steps: u64,
    /// Contact onsets landed on (a step that closed a contact too deeply was retried).
    pub onsets: u64,
    /// Steps retried to land on a contact onset instead of stepping through it.
    pub onset_retries: u64,
    pub rhs_evaluations: u64,
    /// Accepted steps whose stuck friction slips were settled (IMEX methods).
    pub settled_steps: u64,
    /// Time reached, s.
    pub t_end: f64,
}

/// Why an integration stopped early.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IntegrationError {
    #[error("state became non-finite at t = {t:.6e} s (the simulation diverged)")]
    NonFinite { t: f64, stats: IntegrationStats },
    #[error("step size fell to {h:.3e} s at t = {t:.6e} s (the problem is too stiff or diverging)")]
    StepUnderflow { t: f64, h: f64, stats: IntegrationStats },
}

impl IntegrationError {
    pub fn stats(&self) -> IntegrationStats {
        match self {
            IntegrationError::NonFinite { stats, .. } | IntegrationError::StepUnderflow { stats, .. } => *stats,
        }
    }
}

pub(crate) fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_is_exact_for_cubics() {
        // y = t³ on [1, 2].
        let (y0, y1, f0, f1) = ([1.0], [8.0], [3.0], [12.0]);
        let step = Step { t0: 1.0, t1: 2.0, y0: &y0, y1: &y1, f0: &f0, f1: &f1 };
        let mut out = [0.0];
        step.interpolate(1.3, &mut out);
        assert!((out[0] - 1.3f64.powi(3)).abs() < 1e-12);
    }
}
