//! Dormand–Prince 5(4) embedded Runge–Kutta with PI step-size control, a
//! maximum step, and contact-onset landing: a step that would carry a contact
//! from open to deeply closed is retried to end at the located onset, so
//! impacts are resolved from their first instant rather than stepped over.

use super::ode::{Control, IntegrationError, IntegrationStats, OdeSystem, Step, StepObserver, all_finite};
use super::onset::{Landing, OnsetLocator};
use super::stage_sum::combine;
use super::step_control::{PiController, retry_after_failure};

/// Settings of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance; the absolute tolerance of state i is `tolerance × scale_i`.
    pub tolerance: f64,
    /// Largest step, s.
    pub max_step: f64,
    /// First step tried, s.
    pub initial_step: f64,
    /// Smallest step before giving up, s.
    pub min_step: f64,
    /// Largest normalised event overshoot accepted at an onset (event units).
    pub onset_tolerance: f64,
}

impl Default for Dopri5 {
    fn default() -> Self {
        Self { tolerance: 1e-6, max_step: 5e-5, initial_step: 1e-7, min_step: 1e-14, onset_tolerance: 1e-3 }
    }
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Difference between the 5th- and 4th-order weights (error estimate).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl Dopri5 {
    /// Integrates from `t0` to `t_end`, handing every accepted step to `observer`.
    pub fn integrate<S: OdeSystem, O: StepObserver>(
        &self,
        sys: &S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        observer: &mut O,
    ) -> Result<IntegrationStats, IntegrationError> {
        let n = sys.dim();
        let scales = sys.scales();
        let mut stats = IntegrationStats { t_end: t0, ..Default::default() };
        let mut y = y0.to_vec();
        let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; 7];
        let mut y_stage = vec![0.0; n];
        let mut y_new = vec![0.0; n];
        let mut err_vec = vec![0.0; n];
        let zero = vec![0.0; n];

        let mut t = t0;
        sys.rhs(t, &y, &mut k[0]);
        stats.rhs_evaluations += 1;
        let mut h = self.initial_step.min(self.max_step);
        let mut control = PiController::new(5.0);
        let mut onset = OnsetLocator::new(sys, y0, self.onset_tolerance);

        while t < t_end {
            let h_try = h.min(self.max_step).min(t_end - t);
            for s in 1..7 {
                let (done, rest) = k.split_at_mut(s);
                let mut terms: [(f64, &[f64]); 6] = [(0.0, &[]); 6];
                let mut used = 0;
                for (j, kj) in done.iter().enumerate() {
                    let a = h_try * A[s][j];
                    if a != 0.0 {
                        terms[used] = (a, kj);
                        used += 1;
                    }
                }
                combine(&y, &terms[..used], &mut y_stage);
                sys.rhs(t + C[s] * h_try, &y_stage, &mut rest[0]);
            }
            stats.rhs_evaluations += 6;
            // Stage 7 is evaluated at the 5th-order solution (FSAL), so y_stage holds y_new.
            y_new.copy_from_slice(&y_stage);

            // The embedded error Σ E_s k_s (E_1 = 0).
            let terms: [(f64, &[f64]); 6] = [(E[0], &k[0]), (E[2], &k[2]), (E[3], &k[3]), (E[4], &k[4]), (E[5], &k[5]), (E[6], &k[6])];
            combine(&zero, &terms, &mut err_vec);
            let mut err2 = 0.0;
            for i in 0..n {
                let sc = self.tolerance * (scales[i] + y[i].abs().max(y_new[i].abs()));
                err2 += (h_try * err_vec[i] / sc).powi(2);
            }
            let err = (err2 / n as f64).sqrt();

            let finite = all_finite(&y_new);
            if !finite || !err.is_finite() || err > 1.0 {
                h = retry_after_failure(&mut control, h_try, err, finite, self.min_step, t, &mut stats)?;
                continue;
            }

            // Contact onset: land on it instead of stepping through.
            let step = Step { t0: t, t1: t + h_try, y0: &y, y1: &y_new, f0: &k[0], f1: &k[6] };
            if let Landing::Retry(h_retry) = onset.land(sys, &step, self.min_step, &mut stats) {
                h = h_retry;
                continue;
            }
            let verdict = observer.observe(&step);
            t += h_try;
            std::mem::swap(&mut y, &mut y_new);
            k.swap(0, 6);
            stats.steps += 1;
            stats.t_end = t;
            if verdict == Control::Stop {
                break;
            }
            h = control.accepted(h_try, err);
        }
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped oscillator ẍ = −ω² x.
    struct Oscillator(f64);
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -self.0 * self.0 * y[0];
        }
        fn scales(&self) -> Vec<f64> {
            vec![1.0, self.0]
        }
    }
    struct Last(Vec<f64>);
    impl StepObserver for Last {
        fn observe(&mut self, s: &Step) -> Control {
            self.0 = s.y1.to_vec();
            Control::Continue
        }
    }

    #[test]
    fn oscillator_error_shrinks_with_tolerance() {
        let omega = 2.0 * std::f64::consts::PI * 50.0;
        let t_end = 0.1;
        let error = |tol: f64| {
            let d = Dopri5 { tolerance: tol, max_step: 1.0, ..Default::default() };
            let mut obs = Last(vec![]);
            let stats = d.integrate(&Oscillator(omega), 0.0, &[1.0, 0.0], t_end, &mut obs).unwrap();
            assert!((stats.t_end - t_end).abs() < 1e-12);
            ((obs.0[0] - (omega * t_end).cos()).abs(), stats.steps)
        };
        let (e1, n1) = error(1e-6);
        let (e2, n2) = error(1e-9);
        assert!(e1 < 1e-4, "{e1}");
        assert!(e2 < e1 / 100.0, "{e2} vs {e1}");
        // Fifth order: 1000× tighter tolerance costs about 1000^(1/5) ≈ 4× the steps.
        let ratio = n2 as f64 / n1 as f64;
        assert!(ratio > 2.5 && ratio < 6.0, "{ratio}");
    }

    /// Ball falling onto a stiff floor: event y ≥ 0 while apart.
    struct Ball;
    impl OdeSystem for Ball {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -9.81 + if y[0] < 0.0 { -1e8 * y[0] } else { 0.0 };
        }
        fn scales(&self) -> Vec<f64> {
            vec![1e-3, 1.0]
        }
        fn n_events(&self) -> usize {
            1
        }
        fn events(&self, y: &[f64], out: &mut [f64]) {
            out[0] = y[0] / 1e-3;
        }
    }
    struct Deepest(f64, u64);
    impl StepObserver for Deepest {
        fn observe(&mut self, s: &Step) -> Control {
            if s.y0[0] >= 0.0 && s.y1[0] < 0.0 {
                self.0 = self.0.min(s.y1[0]);
                self.1 += 1;
            }
            Control::Continue
        }
    }

    #[test]
    fn does_not_step_through_contact_onset() {
        let d = Dopri5 { tolerance: 1e-3, max_step: 1e-2, ..Default::default() };
        let mut obs = Deepest(0.0, 0);
        let stats = d.integrate(&Ball, 0.0, &[1e-3, 0.0], 0.02, &mut obs).unwrap();
        assert!(obs.1 >= 1, "the ball must reach the floor");
        // The step that first enters contact ends within the onset tolerance (1 µm).
        assert!(obs.0 >= -1.0e-6 - 1e-12, "entered {:.3e} m deep in one step", obs.0);
        assert!(stats.onset_retries > 0);
    }
}
