//! Step-size control shared by the adaptive integrators: a PI controller
//! (Gustafsson 1991; Hairer & Wanner, *Solving ODEs II*, IV.2) that uses the
//! last accepted error as well as the current one. Against the elementary
//! controller `h ← h · 0.9 err^(−1/k)` it damps the oscillation between
//! accepted and rejected steps that a step held near a stability limit shows.

use super::ode::{IntegrationError, IntegrationStats};

/// PI step-size controller for an error estimate of order `k` (err ∝ h^k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiController {
    /// Exponent on the current error (the "I" part), 0.7/k.
    alpha: f64,
    /// Exponent on the previous accepted error (the "P" part), 0.4/k.
    beta: f64,
    /// Exponent of the elementary controller used after a rejection, 1/k.
    elementary: f64,
    safety: f64,
    min_factor: f64,
    max_factor: f64,
    last_error: f64,
    last_rejected: bool,
}

impl PiController {
    /// Controller for a local error estimate of order `k`.
    pub fn new(k: f64) -> Self {
        Self {
            alpha: 0.7 / k,
            beta: 0.4 / k,
            elementary: 1.0 / k,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 5.0,
            last_error: 1e-4,
            last_rejected: false,
        }
    }

    /// Next step after a step of size `h` with normalised error `err` was accepted.
    pub fn accepted(&mut self, h: f64, err: f64) -> f64 {
        let err = err.max(1e-10);
        let mut factor =
            (self.safety * err.powf(-self.alpha) * self.last_error.powf(self.beta)).clamp(self.min_factor, self.max_factor);
        if self.last_rejected {
            factor = factor.min(1.0);
        }
        self.last_error = err.max(1e-4);
        self.last_rejected = false;
        h * factor
    }

    /// Retry size after a step of size `h` with normalised error `err > 1` was rejected.
    pub fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.last_rejected = true;
        let factor = if err.is_finite() { (self.safety * err.powf(-self.elementary)).max(self.min_factor) } else { 0.1 };
        h * factor
    }
}

/// After a step of size `h` failed (normalised error `err`, or a non-finite
/// state): the size to retry with, or why integration cannot go on.
pub(crate) fn retry_after_failure(
    control: &mut PiController,
    h: f64,
    err: f64,
    finite: bool,
    min_step: f64,
    t: f64,
    stats: &mut IntegrationStats,
) -> Result<f64, IntegrationError> {
    if !finite || !err.is_finite() {
        if h <= min_step {
            return Err(IntegrationError::NonFinite { t, stats: *stats });
        }
        stats.rejected_steps += 1;
        return Ok(control.rejected(h, f64::INFINITY));
    }
    stats.rejected_steps += 1;
    let next = control.rejected(h, err);
    if next < min_step {
        return Err(IntegrationError::StepUnderflow { t, h: next, stats: *stats });
    }
    Ok(next)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_the_step_where_the_error_is_on_target() {
        let mut c = PiController::new(5.0);
        // err = 1 on two successive steps: the step shrinks only by the safety factor and the P part.
        c.accepted(1.0, 1.0);
        let h = c.accepted(1.0, 1.0);
        assert!((h - 0.9).abs() < 1e-12, "{h}");
        // A rejection never lets the next accepted step grow.
        let h = c.rejected(1.0, 4.0);
        assert!(h < 1.0);
        assert!(c.accepted(h, 1e-6) <= h);
    }
}
