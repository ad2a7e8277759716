//! Contact-onset location shared by the adaptive integrators. A step that
//! carries a contact from open to deeply closed is not accepted: the instant
//! the gap closes is found on the step's Hermite interpolant (events are cheap
//! to evaluate, right-hand sides are not), and the step is retried once to end
//! just inside the contact. Impacts are then resolved from their first instant
//! without a chain of trial steps.

use super::ode::{IntegrationStats, OdeSystem, Step};

/// Finds the earliest contact onset within a step.
pub(crate) struct OnsetLocator {
    /// Largest normalised penetration accepted at the end of the step that closes a contact.
    tolerance: f64,
    y: Vec<f64>,
    g: Vec<f64>,
    /// Retries spent on the current step.
    tries: u32,
}

/// Retries of one step before it is accepted as it is.
const MAX_TRIES: u32 = 3;

impl OnsetLocator {
    pub(crate) fn new(n: usize, n_events: usize, tolerance: f64) -> Self {
        Self { tolerance, y: vec![0.0; n], g: vec![0.0; n_events], tries: 0 }
    }

    /// The size to retry `step` with if it closes a contact too deeply (counted
    /// in `stats`), or `None` when the step may be accepted.
    pub(crate) fn retry_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        step: &Step,
        g_old: &[f64],
        g_new: &[f64],
        min_step: f64,
        stats: &mut IntegrationStats,
    ) -> Option<f64> {
        let h = step.t1 - step.t0;
        if self.tries < MAX_TRIES {
            if let Some(theta) = self.locate(sys, step, g_old, g_new) {
                if h * theta > min_step * 10.0 {
                    if self.tries == 0 {
                        stats.onsets += 1;
                    }
                    self.tries += 1;
                    stats.onset_retries += 1;
                    return Some(h * theta.clamp(0.01, 0.999));
                }
            }
        }
        self.tries = 0;
        None
    }

    /// Fraction θ ∈ (0, 1) of the step at which the first contact that this step
    /// closes too deeply reaches half the tolerance inside, or `None` if none does.
    /// `g_old`, `g_new` are the event values at the step's ends.
    pub(crate) fn locate<S: OdeSystem>(&mut self, sys: &S, step: &Step, g_old: &[f64], g_new: &[f64]) -> Option<f64> {
        let target = -0.5 * self.tolerance;
        let mut earliest: Option<f64> = None;
        for i in 0..g_old.len() {
            if !(g_old[i] >= 0.0 && g_new[i] < -self.tolerance) {
                continue;
            }
            // Illinois (modified regula falsi) on g_i(θ) − target, bracketed by [0, 1].
            let (mut a, mut fa) = (0.0, g_old[i] - target);
            let (mut b, mut fb) = (1.0, g_new[i] - target);
            let mut theta = b;
            let mut last_side = 0;
            for _ in 0..40 {
                theta = b - fb * (b - a) / (fb - fa);
                let fc = self.event_at(sys, step, theta, i) - target;
                if fc.abs() < 0.1 * self.tolerance || b - a < 1e-9 {
                    break;
                }
                if fc > 0.0 {
                    (a, fa) = (theta, fc);
                    if last_side == 1 {
                        fb *= 0.5;
                    }
                    last_side = 1;
                } else {
                    (b, fb) = (theta, fc);
                    if last_side == -1 {
                        fa *= 0.5;
                    }
                    last_side = -1;
                }
            }
            let theta = theta.clamp(0.0, 1.0);
            earliest = Some(earliest.map_or(theta, |e: f64| e.min(theta)));
        }
        earliest
    }

    fn event_at<S: OdeSystem>(&mut self, sys: &S, step: &Step, theta: f64, i: usize) -> f64 {
        step.interpolate(step.t0 + theta * (step.t1 - step.t0), &mut self.y);
        sys.events(&self.y, &mut self.g);
        self.g[i]
    }
}
