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

use super::low_rank::{LowRankJacobian, SmallShift};
use super::ode::{Control, IntegrationError, IntegrationStats, OdeSystem, Step, StepObserver, all_finite};
use super::onset::{Landing, OnsetLocator};
use super::step_control::{PiController, retry_after_failure};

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

/// ROS2 (Verwer, Spee, Blom & Hundsdorfer, *SIAM J. Sci. Comput.* 20, 1999):
/// two stages, order 2 for any T, L-stable with γ = 1 − 1/√2; the embedded
/// estimate is the linearly implicit Euler step (order 1).
pub const ROS2: RosenbrockTableau = RosenbrockTableau {
    name: "ros2",
    stages: 2,
    gamma: 1.0 - std::f64::consts::FRAC_1_SQRT_2,
    alpha: [[0.0; 4], [1.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4]],
    gamma_off: [[0.0; 4], [-2.0 * (1.0 - std::f64::consts::FRAC_1_SQRT_2), 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4]],
    b: [0.5, 0.5, 0.0, 0.0],
    b_hat: [1.0, 0.0, 0.0, 0.0],
    error_order: 2.0,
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
    /// Accepted steps one T serves (1: a fresh T every step). A W-method keeps
    /// its order for any T, so T is re-evaluated only this often, and at once
    /// when a contact opens or closes (the set of stiff terms changes).
    pub jacobian_reuse_steps: usize,
}

impl Default for RosenbrockW {
    fn default() -> Self {
        Self {
            tableau: ROS34PW2,
            tolerance: 1e-6,
            max_step: 5e-5,
            initial_step: 1e-7,
            min_step: 1e-14,
            onset_tolerance: 1e-3,
            jacobian_reuse_steps: 3,
        }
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
        let (mut y_stage, mut y_new, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut jac = LowRankJacobian::new(n);
        let mut onset = OnsetLocator::new(sys, y0, self.onset_tolerance);
        let mut control = PiController::new(tab.error_order);

        let mut t = t0;
        sys.rhs(t, &y, &mut f0);
        stats.rhs_evaluations += 1;
        let mut h = self.initial_step.min(self.max_step);
        let mut jacobian_fresh = false;
        let mut jacobian_age = 0usize;
        // The Woodbury algebra is done in the r-dimensional space of the stiff
        // terms: C = VᵀU, q_j = Vᵀk_j, so a stage costs r dot products and r axpys.
        let mut coupling = nalgebra::DMatrix::<f64>::zeros(0, 0);
        let mut q: Vec<Vec<f64>> = vec![Vec::new(); ns];
        let (mut c, mut p, mut z, mut w) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut err_vec = vec![0.0; n];
        let mut small = SmallShift::default();
        // VᵀU row-major, for the stages' r×r products.
        let mut coupling_rows: Vec<f64> = Vec::new();

        while t < t_end {
            let h_try = h.min(self.max_step).min(t_end - t);
            if !jacobian_fresh {
                jac.clear();
                sys.stiff_jacobian(t, &y, &mut jac);
                jacobian_fresh = true;
                jacobian_age = 0;
                coupling = jac.coupling();
                let r = jac.rank();
                coupling_rows.clear();
                for a in 0..r {
                    coupling_rows.extend((0..r).map(|b| coupling[(a, b)]));
                }
                for qj in q.iter_mut() {
                    qj.resize(r, 0.0);
                }
                for v in [&mut c, &mut p, &mut z, &mut w] {
                    v.resize(r, 0.0);
                }
            }
            let r = jac.rank();
            small.refactor(&coupling, h_try * tab.gamma);
            let mut singular = small.is_singular();
            for i in 0..ns {
                y_stage.copy_from_slice(&y);
                for j in 0..i {
                    let a = tab.alpha[i][j];
                    if a != 0.0 {
                        axpy(a, &k[j], &mut y_stage);
                    }
                }
                let f = if i == 0 {
                    &f0
                } else {
                    let cst: f64 = tab.alpha[i][..i].iter().sum();
                    sys.rhs(t + cst * h_try, &y_stage, &mut rhs);
                    stats.rhs_evaluations += 1;
                    &rhs
                };
                let ki = &mut k[i];
                for (kv, fv) in ki.iter_mut().zip(f.iter()) {
                    *kv = h_try * fv;
                }
                if r > 0 {
                    c.fill(0.0);
                    for j in 0..i {
                        let g = tab.gamma_off[i][j];
                        if g != 0.0 {
                            for (cv, qv) in c.iter_mut().zip(&q[j]) {
                                *cv += g * qv;
                            }
                        }
                    }
                    jac.project(f, &mut p);
                    for ((za, pa), row) in z.iter_mut().zip(&p).zip(coupling_rows.chunks_exact(r)) {
                        let cc: f64 = row.iter().zip(&c).map(|(x, y)| x * y).sum();
                        *za = h_try * (pa + cc);
                    }
                    singular |= !small.solve_in_place(&mut z);
                    for a in 0..r {
                        w[a] = h_try * c[a] + h_try * tab.gamma * z[a];
                    }
                    jac.expand_add(&w, ki);
                    for ((qa, pa), row) in q[i].iter_mut().zip(&p).zip(coupling_rows.chunks_exact(r)) {
                        let cw: f64 = row.iter().zip(&w).map(|(x, y)| x * y).sum();
                        *qa = h_try * pa + cw;
                    }
                }
            }

            y_new.copy_from_slice(&y);
            err_vec.fill(0.0);
            for (i, ki) in k.iter().enumerate() {
                axpy(tab.b[i], ki, &mut y_new);
                axpy(tab.b[i] - tab.b_hat[i], ki, &mut err_vec);
            }
            let mut err2 = 0.0;
            for idx in 0..n {
                let sc = self.tolerance * (scales[idx] + y[idx].abs().max(y_new[idx].abs()));
                err2 += (err_vec[idx] / sc).powi(2);
            }
            let err = (err2 / n as f64).sqrt();

            let finite = !singular && all_finite(&y_new);
            if !finite || !err.is_finite() || err > 1.0 {
                h = retry_after_failure(&mut control, h_try, err, finite, self.min_step, t, &mut stats)?;
                continue;
            }

            // f at the new point: the Hermite interpolant's end slope and the next step's first stage.
            sys.rhs(t + h_try, &y_new, &mut f1);
            stats.rhs_evaluations += 1;

            let step = Step { t0: t, t1: t + h_try, y0: &y, y1: &y_new, f0: &f0, f1: &f1 };
            match onset.land(sys, &step, self.min_step, &mut stats) {
                Landing::Retry(h_retry) => {
                    h = h_retry;
                    continue;
                }
                Landing::Accept { contact_changed } => jacobian_fresh &= !contact_changed,
            }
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
            jacobian_age += 1;
            if jacobian_age >= self.jacobian_reuse_steps.max(1) {
                jacobian_fresh = false;
            }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_systems::{Last, StiffDamper, exact, stiff_damper_at_large_steps};

    /// Fixed steps of size h: the error control never rejects (huge tolerance)
    /// and the step never grows past `max_step`.
    fn fixed_step_error(tableau: RosenbrockTableau, sys: &StiffDamper, h: f64, t_end: f64) -> f64 {
        let method = RosenbrockW { tableau, tolerance: 1e12, max_step: h, initial_step: h, ..RosenbrockW::default() };
        let mut last = Last(vec![]);
        let stats = method.integrate(sys, 0.0, &[1.0, 0.0], t_end, &mut last).unwrap();
        assert_eq!(stats.rejected_steps, 0);
        (last.0[0] - exact(sys, t_end)).abs()
    }

    fn observed_order(tableau: RosenbrockTableau, sys: &StiffDamper, h: f64, t_end: f64) -> f64 {
        let e1 = fixed_step_error(tableau, sys, h, t_end);
        let e2 = fixed_step_error(tableau, sys, h / 2.0, t_end);
        (e1 / e2).log2()
    }

    #[test]
    fn ros34pw2_is_third_order_on_a_mildly_stiff_oscillator() {
        // Non-stiff regime, exact T: classical order 3.
        let sys = StiffDamper { c: 3.0, omega: 1.0, t_factor: 1.0 };
        let p = observed_order(ROS34PW2, &sys, 0.1, 2.0);
        assert!((p - 3.0).abs() < 0.3, "order {p}");
    }

    #[test]
    fn ros34pw2_keeps_third_order_with_a_wrong_or_missing_jacobian() {
        // The W-method property: any T, here half the true damper and none at all.
        for t_factor in [0.5, 0.0] {
            let sys = StiffDamper { c: 3.0, omega: 1.0, t_factor };
            let p = observed_order(ROS34PW2, &sys, 0.1, 2.0);
            assert!((p - 3.0).abs() < 0.35, "T factor {t_factor}: order {p}");
        }
    }

    #[test]
    fn ros2_is_second_order_for_any_jacobian() {
        for t_factor in [1.0, 0.5, 0.0] {
            let sys = StiffDamper { c: 3.0, omega: 1.0, t_factor };
            let p = observed_order(ROS2, &sys, 0.05, 2.0);
            assert!((p - 2.0).abs() < 0.2, "T factor {t_factor}: order {p}");
        }
    }

    #[test]
    fn a_stiff_damper_in_t_is_stable_at_steps_far_beyond_the_explicit_limit() {
        // c·h = 2000: with the damper in T the slow mode is followed; without, the step diverges.
        let (rel, blew_up) = stiff_damper_at_large_steps(|sys, y0, t_end, h, last| {
            RosenbrockW { tolerance: 1e12, max_step: h, initial_step: h, ..RosenbrockW::default() }.integrate(sys, 0.0, y0, t_end, last)
        });
        assert!(rel < 5e-6, "relative error {rel}");
        assert!(blew_up, "explicit treatment of c h = 2000 must not be stable");
    }

    #[test]
    fn adaptive_error_follows_the_tolerance() {
        let sys = StiffDamper { c: 1e5, omega: 300.0, t_factor: 1.0 };
        let run = |tol: f64| {
            let method = RosenbrockW { tolerance: tol, max_step: 1.0, ..RosenbrockW::default() };
            let mut last = Last(vec![]);
            let stats = method.integrate(&sys, 0.0, &[1.0, 0.0], 0.05, &mut last).unwrap();
            ((last.0[0] - exact(&sys, 0.05)).abs(), stats)
        };
        let (e1, s1) = run(1e-4);
        let (e2, s2) = run(1e-7);
        assert!(e1 < 1e-3 && e2 < e1 / 50.0, "{e1} {e2}");
        // Steps grow like tol^(-1/3), far from the stiff limit (c·h ≫ 1).
        assert!(s2.steps > s1.steps && s2.steps < 20 * s1.steps, "{} {}", s1.steps, s2.steps);
        assert!(s1.steps < 200, "{} steps: the step is limited by stiffness, not accuracy", s1.steps);
    }
}
