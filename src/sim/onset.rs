//! Contact-onset location shared by the adaptive integrators. A step that
//! carries a contact from open to deeply closed is not accepted: the instant
//! the gap closes is found on the step's Hermite interpolant (events are cheap
//! to evaluate, right-hand sides are not), and the step is retried once to end
//! just inside the contact. Impacts are then resolved from their first instant
//! without a chain of trial steps.

use super::ode::{IntegrationStats, OdeSystem, Step};

/// Finds the earliest contact onset within a step, and keeps the event
/// values at the start of the step for the next one.
pub(crate) struct OnsetLocator {
    /// Largest normalised penetration accepted at the end of the step that closes a contact.
    tolerance: f64,
    y: Vec<f64>,
    g: Vec<f64>,
    /// Event values at the start and at the end of the step being tried.
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    /// Retries spent on the current step.
    tries: u32,
}

/// What to do with a step whose error test passed.
pub(crate) enum Landing {
    /// Retry with this size: the step closes a contact too deeply.
    Retry(f64),
    /// Accept it; whether a contact opened or closed in it (the stiff terms change).
    Accept { contact_changed: bool },
}

/// Retries of one step before it is accepted as it is.
const MAX_TRIES: u32 = 3;

impl OnsetLocator {
    /// For a system starting at `y0`.
    pub(crate) fn new<S: OdeSystem>(sys: &S, y0: &[f64], tolerance: f64) -> Self {
        let n_events = sys.n_events();
        let mut g_old = vec![0.0; n_events];
        sys.events(y0, &mut g_old);
        Self { tolerance, y: vec![0.0; y0.len()], g: vec![0.0; n_events], g_old, g_new: vec![0.0; n_events], tries: 0 }
    }

    /// Checks a step whose error test passed: retry it shorter if it closes a
    /// contact too deeply (counted in `stats`), else accept it and roll the
    /// event values forward.
    pub(crate) fn land<S: OdeSystem>(&mut self, sys: &S, step: &Step, min_step: f64, stats: &mut IntegrationStats) -> Landing {
        if self.g_old.is_empty() {
            return Landing::Accept { contact_changed: false };
        }
        sys.events(step.y1, &mut self.g_new);
        if let Some(h) = self.retry_step(sys, step, min_step, stats) {
            return Landing::Retry(h);
        }
        let contact_changed = self.g_old.iter().zip(&self.g_new).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        std::mem::swap(&mut self.g_old, &mut self.g_new);
        Landing::Accept { contact_changed }
    }

    /// The size to retry `step` with if it closes a contact too deeply, or
    /// `None` when the step may be accepted.
    fn retry_step<S: OdeSystem>(&mut self, sys: &S, step: &Step, min_step: f64, stats: &mut IntegrationStats) -> Option<f64> {
        let h = step.t1 - step.t0;
        if self.tries < MAX_TRIES {
            let (g_old, g_new) = (std::mem::take(&mut self.g_old), std::mem::take(&mut self.g_new));
            let located = self.locate(sys, step, &g_old, &g_new);
            (self.g_old, self.g_new) = (g_old, g_new);
            if let Some(theta) = located {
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
    fn locate<S: OdeSystem>(&mut self, sys: &S, step: &Step, g_old: &[f64], g_new: &[f64]) -> Option<f64> {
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
