//! Linearly implicit Rosenbrock-W integration: ROS34PW2 (Rang & Angermann,
//! *BIT* 45, 2005), four stages, order 3 with an embedded order-2 estimate,
//! L-stable, stiffly accurate, and of order 3 for *any* approximation T of the
//! Jacobian (a W-method).
//!
//! That last property is why it is used here. The stiffness of a rotor drop
//! sits in a few scalar forces — the contacts' normal and friction forces, whose
//! slope in the slip velocity (eq. 25, ε_f) holds an explicit step at ~1 µs
//! while the shaft rolls on the race. The system hands those as a low-rank T
//! ([`OdeSystem::stiff_jacobian`]); everything else (rotor modes, supports, heat)
//! is treated explicitly. Each stage solves `(I − hγT) k_i = h f(Y_i) + hT Σ γ_ij k_j`
//! by Sherman–Morrison–Woodbury, so a step costs four right-hand sides and an
//! r×r factorisation (r = number of stiff terms).
//!
//! Step control is the PI controller of [`super::step_control`]; contact onsets
//! are landed on as in DOPRI5 ([`super::onset`]). Dense output for observers is
//! the cubic Hermite interpolant of the step's ends.

use super::low_rank::LowRankJacobian;
use super::ode::{Control, IntegrationError, IntegrationStats, OdeSystem, Step, StepObserver, all_finite};
use super::onset::OnsetLocator;
use super::step_control::PiController;

/// Coefficients of a Rosenbrock-W method in the (α, γ) form:
/// `Y_i = y + Σ_{j<i} α_ij k_j`, `(I − hγT) k_i = h f(Y_i) + hT Σ_{j<i} γ_ij k_j`,
/// `y₁ = y + Σ b_i k_i`, error `Σ (b_i − b̂_i) k_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosenbrockTableau {
    pub name: &'static str,
    pub stages: usize,
    pub gamma: f64,
    pub alpha: [[f64; 4]; 4],
    pub gamma_off: [[f64; 4]; 4],
    pub b: [f64; 4],
    pub b_hat: [f64; 4],
    /// Order of the error estimate (embedded order + 1).
    pub error_order: f64,
}

/// ROS34PW2, Rang & Angermann (2005), Table 4.
pub const ROS34PW2: RosenbrockTableau = RosenbrockTableau {
    name: "ros34pw2",
    stages: 4,
    gamma: 4.3586652150845900e-01,
    alpha: [
        [0.0; 4],
        [8.7173304301691801e-01, 0.0, 0.0, 0.0],
        [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    gamma_off: [
        [0.0; 4],
        [-8.7173304301691801e-01, 0.0, 0.0, 0.0],
        [-9.0338057013044082e-01, 5.4180672388095326e-02, 0.0, 0.0],
        [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0.0],
    ],
    b: [2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00, 4.3586652150845900e-01],
    b_hat: [3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01, 2.1793326075422950e-01],
    error_order: 3.0,
};

/// Settings of the Rosenbrock-W integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosenbrockW {
    pub tableau: RosenbrockTableau,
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

impl Default for RosenbrockW {
    fn default() -> Self {
        Self { tableau: ROS34PW2, tolerance: 1e-6, max_step: 5e-5, initial_step: 1e-7, min_step: 1e-14, onset_tolerance: 1e-3 }
    }
}

impl RosenbrockW {
    /// Integrates from `t0` to `t_end`, handing every accepted step to `observer`.
    pub fn integrate<S: OdeSystem, O: StepObserver>(
        &self,
        sys: &S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        observer: &mut O,
    ) -> Result<IntegrationStats, IntegrationError> {
        let tab = &self.tableau;
        let ns = tab.stages;
        let n = sys.dim();
        let scales = sys.scales();
        let mut stats = IntegrationStats { t_end: t0, ..Default::default() };
        let mut y = y0.to_vec();
        let mut f0 = vec![0.0; n];
        let mut f1 = vec![0.0; n];
        let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; ns];
        let (mut y_stage, mut y_new, mut coupled, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut jac = LowRankJacobian::new(n);
        let n_ev = sys.n_events();
        let (mut ev_old, mut ev_new) = (vec![0.0; n_ev], vec![0.0; n_ev]);
        let mut onset = OnsetLocator::new(n, n_ev, self.onset_tolerance);
        sys.events(&y, &mut ev_old);
        let mut control = PiController::new(tab.error_order);

        let mut t = t0;
        sys.rhs(t, &y, &mut f0);
        stats.rhs_evaluations += 1;
        let mut h = self.initial_step.min(self.max_step);
        let mut onset_tries = 0;
        let mut jacobian_at = f64::NAN;

        while t < t_end {
            let h_try = h.min(self.max_step).min(t_end - t);
            if jacobian_at != t {
                jac.clear();
                sys.stiff_jacobian(t, &y, &mut jac);
                jacobian_at = t;
            }
            let mut solve = jac.shifted(h_try * tab.gamma);
            let mut singular = solve.is_singular();
            for i in 0..ns {
                // Stage state and the coupling Σ γ_ij k_j.
                y_stage.copy_from_slice(&y);
                coupled.fill(0.0);
                let mut any_coupling = false;
                for j in 0..i {
                    let (a, g) = (tab.alpha[i][j], tab.gamma_off[i][j]);
                    if a != 0.0 {
                        axpy(a, &k[j], &mut y_stage);
                    }
                    if g != 0.0 {
                        axpy(g, &k[j], &mut coupled);
                        any_coupling = true;
                    }
                }
                if i == 0 {
                    rhs.copy_from_slice(&f0);
                } else {
                    let c: f64 = tab.alpha[i][..i].iter().sum();
                    sys.rhs(t + c * h_try, &y_stage, &mut rhs);
                    stats.rhs_evaluations += 1;
                }
                if any_coupling {
                    jac.apply_add(&coupled, &mut rhs);
                }
                for v in rhs.iter_mut() {
                    *v *= h_try;
                }
                singular |= !solve.solve_in_place(&mut rhs);
                k[i].copy_from_slice(&rhs);
            }

            let mut err2 = 0.0;
            y_new.copy_from_slice(&y);
            for (i, ki) in k.iter().enumerate() {
                axpy(tab.b[i], ki, &mut y_new);
            }
            for idx in 0..n {
                let e: f64 = (0..ns).map(|i| (tab.b[i] - tab.b_hat[i]) * k[i][idx]).sum();
                let sc = self.tolerance * (scales[idx] + y[idx].abs().max(y_new[idx].abs()));
                err2 += (e / sc).powi(2);
            }
            let err = (err2 / n as f64).sqrt();

            if singular || !err.is_finite() || !all_finite(&y_new) {
                if h_try <= self.min_step {
                    return Err(IntegrationError::NonFinite { t, stats });
                }
                h = control.rejected(h_try, f64::INFINITY);
                stats.rejected_steps += 1;
                continue;
            }
            if err > 1.0 {
                stats.rejected_steps += 1;
                h = control.rejected(h_try, err);
                if h < self.min_step {
                    return Err(IntegrationError::StepUnderflow { t, h, stats });
                }
                continue;
            }

            // f at the new point: the Hermite interpolant's end slope and the next step's first stage.
            sys.rhs(t + h_try, &y_new, &mut f1);
            stats.rhs_evaluations += 1;

            if n_ev > 0 {
                sys.events(&y_new, &mut ev_new);
                let step = Step { t0: t, t1: t + h_try, y0: &y, y1: &y_new, f0: &f0, f1: &f1 };
                if onset_tries < 3 {
                    if let Some(theta) = onset.locate(sys, &step, &ev_old, &ev_new) {
                        if h_try * theta > self.min_step * 10.0 {
                            if onset_tries == 0 {
                                stats.onsets += 1;
                            }
                            onset_tries += 1;
                            stats.onset_retries += 1;
                            h = h_try * theta.clamp(0.01, 0.999);
                            continue;
                        }
                    }
                }
                std::mem::swap(&mut ev_old, &mut ev_new);
            }
            onset_tries = 0;

            let step = Step { t0: t, t1: t + h_try, y0: &y, y1: &y_new, f0: &f0, f1: &f1 };
            let verdict = observer.observe(&step);
            t += h_try;
            std::mem::swap(&mut y, &mut y_new);
            std::mem::swap(&mut f0, &mut f1);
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

#[inline]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
