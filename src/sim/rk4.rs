//! Classical fixed-step fourth-order Runge–Kutta: the reference integrator
//! (the dissertation's own choice, section 2.2) against which the adaptive
//! one is checked.

use super::ode::{Control, IntegrationError, IntegrationStats, OdeSystem, Step, StepObserver, all_finite};

/// Fixed-step RK4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    /// Step size, s.
    pub step: f64,
}

impl Rk4 {
    pub fn integrate<S: OdeSystem, O: StepObserver>(
        &self,
        sys: &S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        observer: &mut O,
    ) -> Result<IntegrationStats, IntegrationError> {
        let n = sys.dim();
        let mut stats = IntegrationStats { t_end: t0, ..Default::default() };
        let mut y = y0.to_vec();
        let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut tmp = vec![0.0; n];
        let mut y_new = vec![0.0; n];
        let mut t = t0;
        sys.rhs(t, &y, &mut k1);
        stats.rhs_evaluations += 1;
        let n_steps = ((t_end - t0) / self.step).ceil() as u64;
        for i in 0..n_steps {
            let t_next = (t0 + (i + 1) as f64 * self.step).min(t_end);
            let h = t_next - t;
            for j in 0..n {
                tmp[j] = y[j] + 0.5 * h * k1[j];
            }
            sys.rhs(t + 0.5 * h, &tmp, &mut k2);
            for j in 0..n {
                tmp[j] = y[j] + 0.5 * h * k2[j];
            }
            sys.rhs(t + 0.5 * h, &tmp, &mut k3);
            for j in 0..n {
                tmp[j] = y[j] + h * k3[j];
            }
            sys.rhs(t + h, &tmp, &mut k4);
            for j in 0..n {
                y_new[j] = y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            if !all_finite(&y_new) {
                return Err(IntegrationError::NonFinite { t, stats });
            }
            // f at the new point is the next step's first stage.
            sys.rhs(t_next, &y_new, &mut k4);
            stats.rhs_evaluations += 4;
            let control = observer.observe(&Step { t0: t, t1: t_next, y0: &y, y1: &y_new, f0: &k1, f1: &k4 });
            std::mem::swap(&mut y, &mut y_new);
            std::mem::swap(&mut k1, &mut k4);
            t = t_next;
            stats.steps += 1;
            stats.t_end = t;
            if control == Control::Stop {
                break;
            }
        }
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay;
    impl OdeSystem for Decay {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -y[0];
        }
        fn scales(&self) -> Vec<f64> {
            vec![1.0]
        }
    }
    struct Last(f64);
    impl StepObserver for Last {
        fn observe(&mut self, s: &Step) -> Control {
            self.0 = s.y1[0];
            Control::Continue
        }
    }

    #[test]
    fn fourth_order_convergence() {
        let err = |h: f64| {
            let mut o = Last(0.0);
            Rk4 { step: h }.integrate(&Decay, 0.0, &[1.0], 1.0, &mut o).unwrap();
            (o.0 - (-1.0f64).exp()).abs()
        };
        let ratio = err(0.1) / err(0.05);
        assert!((ratio - 16.0).abs() < 1.5, "{ratio}");
    }
}
