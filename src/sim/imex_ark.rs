//! Additive (IMEX) Runge–Kutta: an explicit method for the system and an
//! L-stable ESDIRK for its stiff low-rank part, with the pair's coefficients
//! from [`super::ark_tableau`]: ARK4(3)6L[2]SA (the default, fourth order) or
//! ARS(4,4,3) (third order, each step ending on its implicit last stage).
//!
//! The split is linear and frozen over a step: with the stiff Jacobian
//! `T = Σ u_k v_kᵀ` of the system's *coupling* terms
//! ([`OdeSystem::coupling_stiff_jacobian`]: the rotor–bearing contacts' normal
//! force and friction slope, eq. 25),
//!
//!   f(y) = [f(y) − T (y − y_n)] + T (y − y_n),
//!
//! the first part explicit, the second implicit. The additive method keeps
//! its order for any T (the coupling conditions hold for any split), and each
//! implicit stage is one linear solve with `W = I − hγT` by the
//! Sherman–Morrison–Woodbury identity in the r-dimensional space of the terms.
//!
//! A friction term may carry its law ([`crate::model::component::SlipSaturation`]):
//! its implicit part is then `u φ(vᵀ(y − y_n))`, the friction force's increment
//! N [μ(s + Δs) − μ(s)] with N frozen, not its tangent, and each stage solves
//! for it by Newton in the r-dimensional space, from the linear solution,
//! which is kept where every slip moves by |ε_f Δs| ≤ 0.03 (at the shipped
//! ε_f = 100 nearly always). At the text's ε_f = 1e4 the arctan of eq. (25)
//! bends within a step; a tangent treatment then chatters across its knee
//! (docs/validation.md, "Implicit friction saturation").
//!
//! A stuck friction term at ε_f = 1e4 relaxes within any step (hλ ~ 1e3):
//! each accepted step's end is settled onto its quasi-steady slip
//! ([`super::slip_settle`]), which ARK436's explicit weights leave it off. A
//! step that starts with every friction term settled takes each law's
//! tangent in its stages: the slips stay near the creep they start from, the
//! settling puts them back on the law at the step's end, and the Newton's
//! updates and the fresh T each one asks for cost 0.8e9 instructions over the
//! ring-fixed drop for no change in its results (docs/validation.md,
//! "Stuck slips settled").
//!
//! A step that starts with every friction term settled is taken on the
//! stick manifold ([`super::stick_projection`]): each stage's rates are
//! projected so that the stuck slips stay put, with that stage's own friction
//! terms (from the same contact evaluations as its right-hand side), and T's
//! stiff part is projected alike and frozen. The stuck slips then leave the
//! step's accuracy; at the text's ε_f the ring drop takes 0.83× the steps of
//! ε_f = 100 (1.29× settled alone) at the same accuracy (docs/validation.md,
//! "Steps on the stick manifold").
//!
//! Where ROS34PW2 (a third-order W-method, every stiff term implicit) has to
//! resolve the balls' radial ringing with its own third-order accuracy, this
//! method leaves everything but the coupling terms to a fourth-order explicit
//! scheme, as DOPRI5 does, and only removes the friction slope's stability
//! limit that holds DOPRI5's step in the whirl phase. The error estimate is
//! filtered through W⁻¹, as for RADAU5.

use super::ark_tableau::{ARK436, ArkTableau, MAX_STAGES};
use super::low_rank::{LowRankJacobian, SmallShift, fit_square};
use super::ode::{Control, IntegrationError, IntegrationStats, OdeSystem, Step, StepObserver, all_finite};
use super::onset::{Landing, OnsetLocator};
use super::slip_settle::{SlipSettler, any_stuck};
use super::stick_projection::{FrictionTerms, StickProjection};
use super::stage_sum::combine;
use super::step_control::{PiController, retry_after_failure};

/// Settings of the IMEX integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImexArk {
    /// The additive pair: [`ARK436`] or [`super::ark_tableau::ARS443`].
    pub tableau: ArkTableau,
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
    /// Accepted steps one T serves; refreshed at once when a contact opens or
    /// closes, or when a friction law has bent away from T's tangent.
    pub jacobian_reuse_steps: usize,
    /// Settle the stuck friction slips at each accepted step's end
    /// ([`super::slip_settle`]).
    pub settle_stuck_slips: bool,
    /// Take a step that starts with every friction term settled on the stick
    /// manifold ([`super::stick_projection`]): each stage's rates with the
    /// stuck slips' own held at zero by the friction force, as in the limit
    /// of the stiff law, instead of by the law's slope.
    pub stick_manifold: bool,
}

impl Default for ImexArk {
    fn default() -> Self {
        Self { tableau: ARK436, tolerance: 1e-7, max_step: 5e-5, initial_step: 1e-7, min_step: 1e-14, onset_tolerance: 1e-3, jacobian_reuse_steps: 3, settle_stuck_slips: true, stick_manifold: true }
    }
}

impl ImexArk {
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
        let tab = &self.tableau;
        let (stages, gamma) = (tab.stages, tab.gamma);
        let scales = sys.scales();
        let mut stats = IntegrationStats { t_end: t0, ..Default::default() };
        let mut y = y0.to_vec();
        // f at the stages; f[0] is f(y_n), carried over from the last accepted step.
        let mut f: Vec<Vec<f64>> = vec![vec![0.0; n]; stages];
        let mut f_new = vec![0.0; n];
        let (mut y_stage, mut y_new, mut err_vec) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let zero = vec![0.0; n];
        let mut jac = LowRankJacobian::new(n);
        let mut onset = OnsetLocator::new(sys, y0, self.onset_tolerance);
        let mut control = PiController::new(tab.order as f64);

        let mut t = t0;
        sys.rhs(t, &y, &mut f[0]);
        stats.rhs_evaluations += 1;
        let mut h = self.initial_step.min(self.max_step);
        let mut jacobian_fresh = false;
        let mut jacobian_age = 0usize;
        // The stiff terms' algebra in their r-dimensional space: C = VᵀU,
        // q_j = V f_j, and z_j = V Z_j, where T Z_j = U z_j is stage j's implicit part.
        let mut coupling = nalgebra::DMatrix::<f64>::zeros(0, 0);
        let mut coupling_rows: Vec<f64> = Vec::new();
        let mut q: Vec<Vec<f64>> = vec![Vec::new(); stages];
        let mut z: Vec<Vec<f64>> = vec![Vec::new(); stages];
        // φ(z_j): the implicit part's response at stage j (z_j itself for linear terms).
        let mut zphi: Vec<Vec<f64>> = vec![Vec::new(); stages];
        let mut newton = SaturationNewton { relative: 1e-2 * self.tolerance, ..SaturationNewton::default() };
        // Where T was built, and each term's coordinate there relative to the step's start.
        let mut y_built = y0.to_vec();
        let mut offsets: Vec<f64> = Vec::new();
        let (mut c, mut p, mut w) = (Vec::new(), Vec::new(), Vec::new());
        let mut settle_rates = Vec::new();
        let mut small = SmallShift::default();
        let mut settler = SlipSettler::default();
        // Whether the step starts with every friction term settled: its stages
        // then take each law's tangent (no Newton), see the module's comment.
        let mut settled_at_start = false;
        // The step on the stick manifold: T's stiff part projected (frozen over
        // the step), the friction terms at the step's start and at each stage.
        let mut stick = StickProjection::default();
        let (mut coupling_p, mut coupling_rows_p) = (nalgebra::DMatrix::<f64>::zeros(0, 0), Vec::new());
        let (mut start_terms, mut stage_terms) = (FrictionTerms::new(n), FrictionTerms::new(n));
        // Whether `start_terms` were built where this step starts (before its settling).
        let mut start_terms_ready = false;
        // Whether T only aged (same terms), so the settling still stands.
        let mut t_aged = false;
        // f(y_n) as the system gives it, while f[0] holds its projection.
        let mut f0_raw = vec![0.0; n];
        let mut f0_projected = false;
        let mut manifold_declined = false;
        let mut end_rates = Vec::new();

        while t < t_end {
            let h_try = h.min(self.max_step).min(t_end - t);
            if f0_projected {
                f[0].copy_from_slice(&f0_raw);
                f0_projected = false;
            }
            if !jacobian_fresh {
                let r = build_t(sys, t, &y, &mut jac, &mut coupling, &mut coupling_rows, &mut y_built);
                jacobian_fresh = true;
                jacobian_age = 0;
                // A T built here for a contact that opened or closed may hold
                // terms the last settling did not see: their stages get the
                // Newton. One that only aged holds the same terms.
                settled_at_start &= t_aged;
                fit_to_terms(r, [&mut q, &mut z, &mut zphi], [&mut c, &mut p, &mut w, &mut offsets, &mut settle_rates]);
            }
            t_aged = false;
            let r = jac.rank();
            let saturating = r > 0 && jac.saturates();
            let n_friction = (0..r).filter(|&k| jac.is_saturating(k)).count();
            // A pair whose steps end on their implicit stage (ARS443) holds the
            // stuck slips there already, and hands its last stage's f on as
            // f(y_{n+1}): it stays off the manifold.
            let projected = self.stick_manifold
                && !tab.ends_on_last_stage
                && saturating
                && settled_at_start
                && !std::mem::take(&mut manifold_declined)
                && stick.prepare(&coupling, (0..r).filter(|&k| jac.is_saturating(k)))
                && (start_terms_ready || start_terms.build(sys, t, &y, n_friction));
            start_terms_ready &= projected;
            if projected {
                stick.projected_coupling(&coupling, &mut coupling_p, &mut coupling_rows_p);
                small.refactor(&coupling_p, h_try * gamma);
            } else {
                small.refactor(&coupling, h_try * gamma);
            }
            let rows = if projected { &coupling_rows_p } else { &coupling_rows };
            newton.invalidate();
            let mut singular = small.is_singular();
            if r > 0 {
                if projected {
                    f0_raw.copy_from_slice(&f[0]);
                    f0_projected = true;
                    singular |= !start_terms.project(&mut f[0]);
                }
                jac.project(&f[0], &mut q[0]);
                z[0].fill(0.0);
                zphi[0].fill(0.0);
            }
            for i in 1..stages {
                let (done, rest) = f.split_at_mut(i);
                weighted_sum(&y, done, &tab.a_e[i], h_try, &mut y_stage);
                if r > 0 {
                    // c = Σ (a^I − a^E) z_j, p = V R = h Σ a^E q_j + h C c, z_i = S⁻¹ p,
                    // Y_i = y + h Σ a^E f_j + U (h c + hγ z_i).
                    c.fill(0.0);
                    p.fill(0.0);
                    for j in 0..i {
                        let (ai, ae) = (tab.a_i[i][j], tab.a_e[i][j]);
                        for a in 0..r {
                            c[a] += (ai - ae) * zphi[j][a];
                            p[a] += h_try * ae * q[j][a];
                        }
                    }
                    for (pa, row) in p.iter_mut().zip(rows.chunks_exact(r)) {
                        *pa += h_try * row.iter().zip(&c).map(|(x, y)| x * y).sum::<f64>();
                    }
                    let (zi, _) = z[i..].split_first_mut().expect("stage in range");
                    zi.copy_from_slice(&p);
                    singular |= !small.solve_in_place(zi);
                    if saturating && !singular && !settled_at_start {
                        // z − hγ C φ(z) = p, from the linear solution.
                        singular |= !newton.solve(&jac, &coupling, h_try * gamma, &p, &offsets, zi);
                    }
                    for a in 0..r {
                        zphi[i][a] = if saturating && !settled_at_start && !jac.nearly_linear(a, offsets[a], zi[a]) { jac.response_from(a, offsets[a], zi[a]).0 } else { zi[a] };
                        w[a] = h_try * c[a] + h_try * gamma * zphi[i][a];
                    }
                    if projected {
                        stick.project_coefficients(&mut w);
                    }
                    jac.expand_add(&w, &mut y_stage);
                }
                stats.rhs_evaluations += 1;
                if !projected {
                    sys.rhs(t + tab.c[i] * h_try, &y_stage, &mut rest[0]);
                } else {
                    // The stage's own friction terms, from the right-hand
                    // side's contact evaluations (a contact that opened within
                    // the step has none: the step is taken again off the manifold).
                    if !stage_terms.build_with_rhs(sys, t + tab.c[i] * h_try, &y_stage, &mut rest[0], n_friction) {
                        manifold_declined = true;
                        break;
                    }
                    singular |= !stage_terms.project(&mut rest[0]);
                }
                // q_i = V f_i feeds the later stages' right-hand sides; the last
                // stage has none after it, except on the manifold, where its
                // projected f enters the solution.
                if r > 0 && (i + 1 < stages || projected) {
                    jac.project(&rest[0], &mut q[i]);
                }
            }
            if manifold_declined {
                stats.rejected_steps += 1;
                continue;
            }

            // y_{n+1}: the last stage for a globally stiffly accurate pair, else
            // y + h Σ b^E_j f_j + U h Σ (b^I_j − b^E_j) φ(z_j) (f_j holds both parts,
            // U φ(z_j) the implicit one); the error alike with the weights e.
            if tab.ends_on_last_stage {
                y_new.copy_from_slice(&y_stage);
            } else {
                weighted_sum(&y, &f, &tab.b_e, h_try, &mut y_new);
                implicit_correction(&mut jac, &zphi, &tab.b_e, &tab.b_i, h_try, &mut w, projected.then_some(&mut stick), &mut y_new);
            }
            weighted_sum(&zero, &f, &tab.e_e, h_try, &mut err_vec);
            implicit_correction(&mut jac, &zphi, &tab.e_e, &tab.e_i, h_try, &mut w, projected.then_some(&mut stick), &mut err_vec);
            // The estimate filtered through W⁻¹ (Hairer & Wanner, *Solving ODEs II*,
            // IV.8). ARK436's embedding is not L-stable (R̂(−∞) = −0.15): along a
            // stiff term's quasi-steady path its raw estimate follows the slow
            // drift times h instead of vanishing. ARS443's embedding is L-stable,
            // but its raw estimate still holds the step where the friction law
            // bends or T is reused (1.5× the steps at ε_f = 100, 6.3× at 1e4,
            // docs/validation.md). W⁻¹ leaves the non-stiff part alone.
            if r > 0 {
                jac.project(&err_vec, &mut p);
                singular |= !small.solve_in_place(&mut p);
                for a in 0..r {
                    w[a] = h_try * gamma * p[a];
                }
                if projected {
                    stick.project_coefficients(&mut w);
                }
                jac.expand_add(&w, &mut err_vec);
            }
            let err = scaled_rms(&err_vec, |i| self.tolerance * (scales[i] + y[i].abs().max(y_new[i].abs())));

            let finite = !singular && all_finite(&y_new);
            let mut end_terms_built = false;
            if !finite || !err.is_finite() || err > 1.0 {
                h = retry_after_failure(&mut control, h_try, err, finite, self.min_step, t, &mut stats)?;
                continue;
            }

            // f at the new point: the Hermite interpolant's end slope and the
            // next step's first stage (the last stage's f where that is y_{n+1}).
            if tab.ends_on_last_stage {
                std::mem::swap(&mut f_new, &mut f[stages - 1]);
            } else if projected {
                // With the friction terms there, for the settling.
                end_terms_built = stage_terms.build_with_rhs(sys, t + h_try, &y_new, &mut f_new, n_friction);
                stats.rhs_evaluations += 1;
            } else {
                sys.rhs(t + h_try, &y_new, &mut f_new);
                stats.rhs_evaluations += 1;
            }

            // The stuck slips onto their quasi-steady value, with T built afresh
            // at the step's end (the laws' normal forces as they are there; the
            // next step keeps it); f again where y moved.
            let mut settled_at_end = false;
            let mut built_at_end = false;
            if projected {
                // The creep put back on each law with the friction terms where the
                // step ended; T serves on (its friction terms are inert on the
                // manifold), and the next step stays on it if every term settles.
                if end_terms_built {
                    let terms = &mut stage_terms.jac;
                    end_rates.resize(terms.rank(), 0.0);
                    terms.project(&f_new, &mut end_rates);
                    let settled = settler.settle(terms, &stage_terms.coupling, h_try, &end_rates);
                    if settled > 0 {
                        err_vec.fill(0.0);
                        terms.expand_add(settler.impulses(), &mut err_vec);
                        if scaled_rms(&err_vec, |i| self.tolerance * (scales[i] + y_new[i].abs())) > SETTLE_WORTH {
                            for (a, d) in y_new.iter_mut().zip(&err_vec) {
                                *a += d;
                            }
                            sys.rhs(t + h_try, &y_new, &mut f_new);
                            stats.rhs_evaluations += 1;
                            stats.settled_steps += 1;
                        }
                    }
                    settled_at_end = settled == n_friction;
                }
            } else if self.settle_stuck_slips && saturating && any_stuck(&jac, &coupling, h_try) {
                let r = build_t(sys, t + h_try, &y_new, &mut jac, &mut coupling, &mut coupling_rows, &mut y_built);
                built_at_end = true;
                fit_to_terms(r, [&mut q, &mut z, &mut zphi], [&mut c, &mut p, &mut w, &mut offsets, &mut settle_rates]);
                jac.project(&f_new, &mut settle_rates);
                let settled = settler.settle(&jac, &coupling, h_try, &settle_rates);
                if settled > 0 {
                    // A move within a tenth of the step's tolerance is not worth
                    // the right-hand side it costs.
                    err_vec.fill(0.0);
                    jac.expand_add(settler.impulses(), &mut err_vec);
                    if scaled_rms(&err_vec, |i| self.tolerance * (scales[i] + y_new[i].abs())) > SETTLE_WORTH {
                        for (a, d) in y_new.iter_mut().zip(&err_vec) {
                            *a += d;
                        }
                        // The next step starts where the settling left each term:
                        // the settled friction terms linearised there afresh (the
                        // slope at the unsettled slip, off the stick branch, can be
                        // a tenth of the stuck one), the others at their offsets.
                        jac.project(&err_vec, &mut offsets);
                        for k in 0..r {
                            if settler.impulses()[k] != 0.0 {
                                let factor = jac.relinearise(k, offsets[k]);
                                offsets[k] = 0.0;
                                for j in 0..r {
                                    coupling[(k, j)] *= factor;
                                    coupling_rows[k * r + j] *= factor;
                                }
                            }
                        }
                        sys.rhs(t + h_try, &y_new, &mut f_new);
                        stats.rhs_evaluations += 1;
                        stats.settled_steps += 1;
                    }
                }
                settled_at_end = settled > 0 && settled == (0..r).filter(|&k| jac.is_saturating(k)).count();
            }
            let step = Step { t0: t, t1: t + h_try, y0: &y, y1: &y_new, f0: &f[0], f1: &f_new };
            match onset.land(sys, &step, self.min_step, &mut stats) {
                Landing::Retry(h_retry) => {
                    h = h_retry;
                    // A T built at the rejected end does not serve the retry.
                    jacobian_fresh &= !built_at_end;
                    continue;
                }
                Landing::Accept { contact_changed } => jacobian_fresh &= !contact_changed,
            }
            settled_at_start = settled_at_end;
            f0_projected = false;
            if projected {
                if settled_at_end {
                    // Built where this step ended: the next step's start.
                    std::mem::swap(&mut start_terms, &mut stage_terms);
                    start_terms_ready = true;
                } else {
                    // A term slides: off the manifold, with T afresh.
                    jacobian_fresh = false;
                }
            }
            let verdict = observer.observe(&step);
            t += h_try;
            std::mem::swap(&mut y, &mut y_new);
            std::mem::swap(&mut f[0], &mut f_new);
            stats.steps += 1;
            stats.t_end = t;
            if verdict == Control::Stop {
                break;
            }
            h = control.accepted(h_try, err);
            if built_at_end {
                // Built where this step ended: new for the next one.
                jacobian_age = 0;
            } else {
                jacobian_age += 1;
                if jacobian_age >= self.jacobian_reuse_steps.max(1) {
                    t_aged = jacobian_fresh;
                    jacobian_fresh = false;
                } else if saturating && jacobian_fresh && !projected {
                    // A frozen T serves on only while each friction law is nearly
                    // its tangent: at every stage of the step (else the Newton
                    // ran) and between where T was built and the next step's start.
                    for ((o, a), b) in err_vec.iter_mut().zip(&y).zip(&y_built) {
                        *o = a - b;
                    }
                    jac.project(&err_vec, &mut offsets);
                    jacobian_fresh = !newton.ran_this_step() && (0..r).all(|k| jac.nearly_linear(k, offsets[k], 0.0));
                }
            }
        }
        Ok(stats)
    }
}

/// T built at (t, y): its terms, their coupling VᵀU (also by rows) and where
/// it was built; returns its rank.
fn build_t<S: OdeSystem>(
    sys: &S,
    t: f64,
    y: &[f64],
    jac: &mut LowRankJacobian,
    coupling: &mut nalgebra::DMatrix<f64>,
    coupling_rows: &mut Vec<f64>,
    y_built: &mut [f64],
) -> usize {
    jac.clear();
    sys.coupling_stiff_jacobian(t, y, jac);
    jac.coupling_into(coupling);
    let r = jac.rank();
    coupling_rows.clear();
    for a in 0..r {
        coupling_rows.extend((0..r).map(|b| coupling[(a, b)]));
    }
    y_built.copy_from_slice(y);
    r
}

/// The buffers of a new T's r terms: each stage's and the step's, all zero.
fn fit_to_terms(r: usize, per_stage: [&mut Vec<Vec<f64>>; 3], per_step: [&mut Vec<f64>; 5]) {
    for v in per_stage.into_iter().flat_map(|s| s.iter_mut()).chain(per_step) {
        v.clear();
        v.resize(r, 0.0);
    }
}

/// `√(Σ (v_i / scale(i))² / n)`: the step's error norm.
fn scaled_rms(v: &[f64], scale: impl Fn(usize) -> f64) -> f64 {
    let sum: f64 = v.iter().enumerate().map(|(i, x)| (x / scale(i)).powi(2)).sum();
    (sum / v.len() as f64).sqrt()
}

/// `out = base + h Σ_j weights_j f_j` over the stages with a weight.
fn weighted_sum(base: &[f64], f: &[Vec<f64>], weights: &[f64; MAX_STAGES], h: f64, out: &mut [f64]) {
    let mut terms: [(f64, &[f64]); MAX_STAGES] = [(0.0, &[]); MAX_STAGES];
    let mut used = 0;
    for (fj, &b) in f.iter().zip(weights) {
        if b != 0.0 {
            terms[used] = (h * b, fj);
            used += 1;
        }
    }
    combine(base, &terms[..used], out);
}

/// `out += U h Σ_j (implicit_j − explicit_j) φ(z_j)`: where the parts' weights
/// differ, the implicit part U φ(z_j) of each stage's f_j is reweighted.
fn implicit_correction(
    jac: &mut LowRankJacobian,
    zphi: &[Vec<f64>],
    explicit: &[f64; MAX_STAGES],
    implicit: &[f64; MAX_STAGES],
    h: f64,
    w: &mut [f64],
    stick: Option<&mut StickProjection>,
    out: &mut [f64],
) {
    if w.is_empty() || explicit == implicit {
        return;
    }
    w.fill(0.0);
    for (j, zj) in zphi.iter().enumerate() {
        let d = h * (implicit[j] - explicit[j]);
        if d != 0.0 {
            for (wa, x) in w.iter_mut().zip(zj) {
                *wa += d * x;
            }
        }
    }
    if let Some(stick) = stick {
        stick.project_coefficients(w);
    }
    jac.expand_add(w, out);
}

/// Newton's method on a stage's implicit equation `z − hγ C φ(z) = p` in the
/// r-dimensional space of the terms, where φ is each term's response (the
/// friction law's saturation, eq. 25; the identity for linear terms), measured
/// from the step's start (`offsets`: each term's coordinate there, when T was
/// built earlier).
///
/// The linear terms (L) are eliminated exactly once per step: with
/// `A = I − hγ C_LL`, `z_L = A⁻¹ (p_L + hγ C_LN φ(z_N))`, and Newton runs on the
/// saturating terms (N, one per shaft contact) alone,
/// `g(z_N) = z_N − hγ (C_NN φ(z_N) + C_NL z_L) − p_N = 0`, whose Jacobian is
/// `I − M diag φ'` with `M = hγ (C_NN + hγ C_NL A⁻¹ C_LN)`. Newton is exact on
/// linear equations, so its iterates are those of the full r-dimensional
/// Newton; each costs an |N|×|N| solve instead of an r×r factorisation.
#[derive(Debug, Default)]
struct SaturationNewton {
    /// Saturating and linear terms.
    sat: Vec<usize>,
    lin: Vec<usize>,
    /// A = I − hγ C_LL, factorised; `A⁻¹ C_LN` by columns (|L| per saturating term); M (|N|×|N|, by rows).
    a_lu: SmallShift,
    a_inv_c_ln: Vec<f64>,
    m: Vec<f64>,
    /// Whether the three above belong to this step's C and hγ.
    prepared: bool,
    scratch: nalgebra::DMatrix<f64>,
    jacobian: nalgebra::DMatrix<f64>,
    lu: SmallShift,
    y_l: Vec<f64>,
    z_l: Vec<f64>,
    residual: Vec<f64>,
    response: Vec<(f64, f64)>,
    /// The residual each saturating row carries from rounding the responses, N.
    rounding: Vec<f64>,
    /// Relative residual accepted: a hundredth of the step's tolerance.
    relative: f64,
    /// Newton updates the last solve took.
    updates: usize,
    /// The saturating terms at the update's start, and its Newton direction.
    start: Vec<f64>,
    direction: Vec<f64>,
}

/// Error norm (in units of the step's tolerance) a settling move must exceed
/// to be made.
const SETTLE_WORTH: f64 = 0.1;

/// Newton updates before a stage is given up (the step is then retried shorter).
const NEWTON_ITERATIONS: usize = 12;

/// Sufficient decrease of ‖g‖² a damped update must reach, per unit of its damping.
const ARMIJO: f64 = 1e-4;

/// Full Newton steps a stage may take without decreasing ‖g‖ before its
/// updates are damped: a single overshoot across the knee usually converges
/// from the other side, and damping it costs more updates than it saves.
const FREE_OVERSHOOTS: usize = 2;

/// Smallest damping tried; an update damped this far is taken as it is.
const MIN_DAMPING: f64 = 1.0 / 64.0;

impl SaturationNewton {
    /// A new step (or a new T): the elimination is redone at the next solve that needs it.
    fn invalidate(&mut self) {
        self.prepared = false;
    }

    /// Whether a stage of this step needed the Newton (a friction law bent):
    /// only then is the step's elimination prepared.
    fn ran_this_step(&self) -> bool {
        self.prepared
    }

    /// The step's elimination: the term partition, A's factors, `A⁻¹ C_LN`, M,
    /// and each saturating row's rounding allowance; false if A is singular.
    fn prepare(&mut self, jac: &LowRankJacobian, coupling: &nalgebra::DMatrix<f64>, h_gamma: f64) -> bool {
        let r = coupling.nrows();
        self.sat.clear();
        self.lin.clear();
        for k in 0..r {
            if jac.is_saturating(k) { self.sat.push(k) } else { self.lin.push(k) }
        }
        let (nn, nl) = (self.sat.len(), self.lin.len());
        fit_square(&mut self.scratch, nl);
        for (i, &a) in self.lin.iter().enumerate() {
            for (j, &b) in self.lin.iter().enumerate() {
                self.scratch[(i, j)] = coupling[(a, b)];
            }
        }
        self.a_lu.refactor(&self.scratch, h_gamma);
        if self.a_lu.is_singular() && nl > 0 {
            return false;
        }
        self.a_inv_c_ln.clear();
        for &b in &self.sat {
            let start = self.a_inv_c_ln.len();
            self.a_inv_c_ln.extend(self.lin.iter().map(|&a| coupling[(a, b)]));
            if !self.a_lu.solve_in_place(&mut self.a_inv_c_ln[start..]) && nl > 0 {
                return false;
            }
        }
        self.m.clear();
        for &a in &self.sat {
            for (j, &b) in self.sat.iter().enumerate() {
                let through: f64 = self.lin.iter().enumerate().map(|(i, &l)| coupling[(a, l)] * self.a_inv_c_ln[j * nl + i]).sum();
                self.m.push(h_gamma * (coupling[(a, b)] + h_gamma * through));
            }
        }
        self.jacobian.resize_mut(nn, nn, 0.0);
        self.rounding.clear();
        self.rounding.extend(self.sat.iter().map(|&a| h_gamma * (0..r).map(|b| coupling[(a, b)].abs() * jac.response_rounding(b)).sum::<f64>()));
        self.prepared = true;
        true
    }

    /// Overwrites `z` (the linear solution on entry) with the root; false if
    /// it does not converge. Where every term is nearly linear over its step
    /// (|ε_f Δs| ≤ 0.03) the linear solution is kept: the stage is then the
    /// linear split's, whose friction increment errs by at most ε_f|Δs|/2 = 1.5 %.
    ///
    /// Each Newton update is damped by backtracking (Armijo on ‖g‖²; Dennis &
    /// Schnabel, *Numerical Methods for Unconstrained Optimization*, 6.3) once
    /// [`FREE_OVERSHOOTS`] full steps have failed to decrease ‖g‖: on the
    /// arctan of eq. (25) a full Newton step from the saturated side can
    /// overshoot across the knee to the other side and back, a two-cycle that
    /// never converges (docs/validation.md, "The saturation Newton damped").
    fn solve(&mut self, jac: &LowRankJacobian, coupling: &nalgebra::DMatrix<f64>, h_gamma: f64, p: &[f64], offsets: &[f64], z: &mut [f64]) -> bool {
        let r = z.len();
        if (0..r).all(|k| jac.nearly_linear(k, offsets[k], z[k])) {
            return true;
        }
        if !self.prepared && !self.prepare(jac, coupling, h_gamma) {
            return false;
        }
        let (nn, nl) = (self.sat.len(), self.lin.len());
        // y_L = A⁻¹ p_L.
        self.y_l.clear();
        self.y_l.extend(self.lin.iter().map(|&a| p[a]));
        if nl > 0 && !self.a_lu.solve_in_place(&mut self.y_l) {
            return false;
        }
        self.residual.resize(nn, 0.0);
        self.z_l.resize(nl, 0.0);
        let (mut merit, mut converged) = self.residual_at(coupling, h_gamma, jac, p, offsets, z);
        let mut overshoots_left = FREE_OVERSHOOTS;
        for iteration in 0..=NEWTON_ITERATIONS {
            self.updates = iteration;
            if converged {
                for (&l, &x) in self.lin.iter().zip(&self.z_l) {
                    z[l] = x;
                }
                return true;
            }
            if iteration == NEWTON_ITERATIONS {
                break;
            }
            // ∂g/∂z_N = I − M diag(φ').
            for i in 0..nn {
                for j in 0..nn {
                    self.jacobian[(i, j)] = self.m[i * nn + j] * self.response[j].1;
                }
            }
            self.lu.refactor(&self.jacobian, 1.0);
            if !self.lu.solve_in_place(&mut self.residual) {
                return false;
            }
            self.start.clear();
            self.start.extend(self.sat.iter().map(|&a| z[a]));
            self.direction.clone_from(&self.residual);
            let mut lambda = 1.0;
            loop {
                for ((&a, z0), d) in self.sat.iter().zip(&self.start).zip(&self.direction) {
                    z[a] = z0 + lambda * d;
                }
                let (trial, trial_converged) = self.residual_at(coupling, h_gamma, jac, p, offsets, z);
                let sufficient = trial <= (1.0 - ARMIJO * lambda) * merit;
                let free = lambda == 1.0 && overshoots_left > 0;
                if free && !sufficient {
                    overshoots_left -= 1;
                }
                if sufficient || free || trial_converged || lambda <= MIN_DAMPING {
                    (merit, converged) = (trial, trial_converged);
                    break;
                }
                lambda *= 0.5;
            }
        }
        false
    }

    /// The saturating rows' residual −g(z_N) into `residual` (with φ and φ' in
    /// `response`, z_L in `z_l`), its squared norm, and whether every row is
    /// satisfied within the relative accuracy and its rounding.
    fn residual_at(&mut self, coupling: &nalgebra::DMatrix<f64>, h_gamma: f64, jac: &LowRankJacobian, p: &[f64], offsets: &[f64], z: &[f64]) -> (f64, bool) {
        let nl = self.lin.len();
        self.response.clear();
        self.response.extend(self.sat.iter().map(|&k| jac.response_from(k, offsets[k], z[k])));
        // z_L = y_L + hγ A⁻¹ C_LN φ_N.
        self.z_l.copy_from_slice(&self.y_l);
        for (j, &(phi, _)) in self.response.iter().enumerate() {
            for (zl, c) in self.z_l.iter_mut().zip(&self.a_inv_c_ln[j * nl..(j + 1) * nl]) {
                *zl += h_gamma * c * phi;
            }
        }
        let mut converged = true;
        let mut merit = 0.0;
        for (i, &a) in self.sat.iter().enumerate() {
            let cphi = h_gamma
                * (self.sat.iter().zip(&self.response).map(|(&b, &(phi, _))| coupling[(a, b)] * phi).sum::<f64>()
                    + self.lin.iter().zip(&self.z_l).map(|(&l, x)| coupling[(a, l)] * x).sum::<f64>());
            self.residual[i] = -(z[a] - cphi - p[a]);
            merit += self.residual[i] * self.residual[i];
            converged &= self.residual[i].abs() <= self.relative * p[a].abs().max(z[a].abs()).max(cphi.abs()) + self.rounding[i];
        }
        (merit, converged)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_systems::{Last, StiffDamper, exact, stiff_damper_at_large_steps};

    use crate::sim::ark_tableau::ARS443;

    /// Error at `t_end` with fixed steps h (a tolerance no step can miss).
    fn fixed_step_error(tableau: ArkTableau, sys: &StiffDamper, h: f64, t_end: f64) -> f64 {
        let method = ImexArk { tableau, tolerance: 1e12, max_step: h, initial_step: h, ..ImexArk::default() };
        let mut last = Last(vec![]);
        let stats = method.integrate(sys, 0.0, &[1.0, 0.0], t_end, &mut last).unwrap();
        assert_eq!(stats.rejected_steps, 0);
        (last.0[0] - exact(sys, t_end)).abs()
    }

    #[test]
    fn each_pair_keeps_its_order_for_any_frozen_linear_split() {
        // The additive method's coupling conditions hold for any split, so the
        // exact damper, half of it and none at all in T all give the pair's order.
        for tableau in [ARK436, ARS443] {
            for t_factor in [1.0, 0.5, 0.0] {
                let sys = StiffDamper { c: 3.0, omega: 1.0, t_factor };
                let (e1, e2) = (fixed_step_error(tableau, &sys, 0.1, 2.0), fixed_step_error(tableau, &sys, 0.05, 2.0));
                let p = (e1 / e2).log2();
                assert!((p - tableau.order as f64).abs() < 0.3, "{}, T factor {t_factor}: order {p}", tableau.name);
            }
        }
    }

    #[test]
    fn a_stiff_damper_in_t_is_stable_far_beyond_the_explicit_limit() {
        // c·h = 2000: with the damper in T the slow mode is followed; without, the explicit part diverges.
        // In this stiff limit each pair's error is set by its stage order
        // (Hairer & Wanner, *Solving ODEs II*, VI.1): ARK436's ESDIRK has stage
        // order 2, ARS443's (no weight on the first stage) 1, and it errs
        // 1.1e-4 here against ARK436's 8.6e-7.
        for (tableau, allowed) in [(ARK436, 5e-6), (ARS443, 2e-4)] {
            let (rel, blew_up) = stiff_damper_at_large_steps(|sys, y0, t_end, h, last| {
                ImexArk { tableau, tolerance: 1e12, max_step: h, initial_step: h, ..ImexArk::default() }.integrate(sys, 0.0, y0, t_end, last)
            });
            assert!(rel < allowed, "{}: relative error {rel}", tableau.name);
            assert!(blew_up, "explicit treatment of c h = 2000 must not be stable");
        }
    }

    #[test]
    fn adaptive_steps_follow_the_tolerance_not_the_stiffness() {
        for tableau in [ARK436, ARS443] {
            let sys = StiffDamper { c: 1e5, omega: 300.0, t_factor: 1.0 };
            let run = |sys: &StiffDamper, tol: f64| {
                let method = ImexArk { tableau, tolerance: tol, max_step: 1.0, ..ImexArk::default() };
                let mut last = Last(vec![]);
                let stats = method.integrate(sys, 0.0, &[1.0, 0.0], 0.05, &mut last).unwrap();
                ((last.0[0] - exact(sys, 0.05)).abs(), stats)
            };
            let (e1, s1) = run(&sys, 1e-4);
            let (e2, s2) = run(&sys, 1e-8);
            // Each error stays within its tolerance (scale 1), and the tighter one costs more steps.
            assert!(e1 < 1e-4 && e2 < 1e-8 && e2 < e1, "{}: {e1} {e2}", tableau.name);
            assert!(s2.steps > s1.steps, "{}: {} {}", tableau.name, s1.steps, s2.steps);
            // Without T the explicit part's stability limit (h ≲ 3/c) sets the step.
            let (_, explicit) = run(&StiffDamper { t_factor: 0.0, ..sys }, 1e-4);
            assert!(explicit.steps > 1000 && s1.steps * 4 < explicit.steps, "{}: {} steps with T, {} without", tableau.name, s1.steps, explicit.steps);
        }
    }

    /// Newton on `z − hγ C φ(z) = p` with a saturating friction term far in
    /// the stiff range (|hγ C| = 1e4 in the term's own coordinate): the root
    /// satisfies the equation, and where the force saturates the linear guess
    /// is off by orders of magnitude.
    #[test]
    fn newton_solves_a_saturating_stage_equation() {
        use crate::model::component::SlipSaturation;
        use crate::model::contact::StribeckFriction;
        let law = SlipSaturation::new(StribeckFriction { mu_static: 0.35, mu_dynamic: 0.35, epsilon_f: 1e4, delta_f: 0.0 }, 1e4, 2e-5);
        let mut jac = LowRankJacobian::new(2);
        jac.push_sparse([(1, -1.0)], [(1, 1.0)]);
        jac.clear();
        jac.add_u(1, -1.0);
        jac.add_v(1, 1.0);
        jac.end_saturating_term(Some(law));
        let coupling = jac.coupling();
        let h_gamma = 1e4 / (coupling[(0, 0)].abs() * 1.0);
        // |φ| ≤ N (μ_s + |μ(s)|) ≈ 7e3 N, so beyond |p| ≈ 1e4 × 7e3 the root leaves the linear range.
        for p in [-1e9, -1e6, 1e-3, 5e5, 2e8] {
            let mut small = SmallShift::new(&coupling, h_gamma);
            let mut z = vec![p];
            assert!(small.solve_in_place(&mut z));
            let linear = z[0];
            let nearly_linear = jac.nearly_linear(0, 0.0, linear);
            assert!(SaturationNewton { relative: 1e-12, ..SaturationNewton::default() }.solve(&jac, &coupling, h_gamma, &[p], &[0.0], &mut z), "p = {p}");
            let cphi = h_gamma * coupling[(0, 0)] * jac.response(0, z[0]).0;
            let residual = z[0] - cphi - p;
            if nearly_linear {
                // The linear solution is kept; the law's tangent errs by at most ε_f |Δs| / 2 of it.
                assert_eq!(z[0], linear);
                assert!(residual.abs() <= 0.015 * p.abs(), "p = {p}: residual {residual}");
            } else {
                assert!(residual.abs() < 1e-9 * (p.abs() + cphi.abs()) + 1e-6, "p = {p}: residual {residual}");
            }
            if p.abs() > 1e8 {
                assert!((z[0] - linear).abs() > 10.0 * linear.abs(), "p = {p}: {} vs linear {linear}", z[0]);
            }
        }
    }

    /// A stage whose root sits on the arctan's knee while T was built on its
    /// saturated side, as when the shaft's slip reverses through stick: the
    /// linear guess lands on the far side, and undamped Newton steps jump
    /// across the knee and back for ever (a two-cycle, seen in drops at
    /// ε_f = 1e4). The damped updates reach the root, known by construction.
    #[test]
    fn damped_newton_reaches_a_root_on_the_knee_from_the_saturated_side() {
        use crate::model::component::SlipSaturation;
        use crate::model::contact::StribeckFriction;
        let (normal, slip) = (1e4, 3e-4);
        let law = SlipSaturation::new(StribeckFriction { mu_static: 0.35, mu_dynamic: 0.35, epsilon_f: 1e4, delta_f: 0.0 }, normal, slip);
        let mut jac = LowRankJacobian::new(2);
        jac.add_u(1, -1.0);
        jac.add_v(1, 1.0);
        jac.end_saturating_term(Some(law));
        let coupling = jac.coupling();
        for h_gamma in [2.0, 5.33, 20.0] {
            // The root: the slip brought to zero, x = σ Δs = −σ s.
            let root = -law.slope() * slip;
            let p = root - h_gamma * coupling[(0, 0)] * jac.response(0, root).0;
            let mut z = vec![p];
            assert!(SmallShift::new(&coupling, h_gamma).solve_in_place(&mut z));
            assert!(z[0] < 2.0 * root, "the linear guess {} should lie beyond the knee at {root}", z[0]);
            let mut newton = SaturationNewton { relative: 1e-12, ..SaturationNewton::default() };
            assert!(newton.solve(&jac, &coupling, h_gamma, &[p], &[0.0], &mut z), "hγ = {h_gamma}: no convergence");
            assert!((z[0] - root).abs() <= 1e-9 * root.abs(), "hγ = {h_gamma}: {} against the root {root}", z[0]);
        }
    }

    /// Linear and saturating terms coupled to each other (two shaft contacts'
    /// normal and friction terms): the root the Newton returns after
    /// eliminating the linear terms satisfies every row of `z − hγ C φ(z) = p`,
    /// the linear ones included, within a few updates (the reduced Jacobian is exact).
    #[test]
    fn newton_with_linear_terms_eliminated_satisfies_every_row() {
        use crate::model::component::SlipSaturation;
        use crate::model::contact::StribeckFriction;
        let friction = StribeckFriction { mu_static: 0.35, mu_dynamic: 0.3, epsilon_f: 1e4, delta_f: 1.0 };
        let mut jac = LowRankJacobian::new(4);
        // Term k acts on state k and sees a mix of all four.
        let mix = [[1.0, 0.3, -0.2, 0.1], [0.2, -1.0, 0.4, 0.0], [0.1, 0.5, 1.0, -0.3], [-0.4, 0.0, 0.2, 1.0]];
        let laws = [None, Some(SlipSaturation::new(friction, 8e3, 3e-5)), None, Some(SlipSaturation::new(friction, 5e3, -1e-5))];
        for (k, law) in laws.iter().enumerate() {
            jac.add_u(k, -1.0);
            for (i, &v) in mix[k].iter().enumerate() {
                jac.add_v(i, v);
            }
            jac.end_saturating_term(*law);
        }
        let coupling = jac.coupling();
        // hγ C of order one, and p from the tangent's range (|x| ≲ σ/ε_f ≈ 2e3) to far beyond it.
        let h_gamma = 0.5;
        for scale in [3e2, 1e4, 3e7] {
            let p: Vec<f64> = [0.7, -1.1, 0.4, 0.9].iter().map(|v| v * scale).collect();
            let mut z = p.clone();
            assert!(SmallShift::new(&coupling, h_gamma).solve_in_place(&mut z));
            let mut newton = SaturationNewton { relative: 1e-13, ..SaturationNewton::default() };
            assert!(newton.solve(&jac, &coupling, h_gamma, &p, &[0.0; 4], &mut z), "scale {scale}");
            // Newton's quadratic convergence: its Jacobian is exact.
            assert!(newton.updates <= 4, "scale {scale}: {} updates", newton.updates);
            for a in 0..4 {
                let cphi: f64 = h_gamma * (0..4).map(|b| coupling[(a, b)] * jac.response(b, z[b]).0).sum::<f64>();
                let residual = z[a] - cphi - p[a];
                assert!(residual.abs() < 1e-9 * (p[a].abs() + cphi.abs() + z[a].abs()), "scale {scale}, row {a}: residual {residual:e}");
            }
        }
    }

    /// A stiff damper in T whose slow mode drifts: the steps follow the slow
    /// mode, with ARK436's estimate filtered and ARS443's L-stable one raw.
    /// ARK436's raw estimate would hold them at h ≲ tol / (0.15 × drift): 141
    /// steps here, 1,061 with the raw estimate (mutation tried).
    #[test]
    fn a_stiff_term_on_its_quasi_steady_path_takes_long_steps() {
        for tableau in [ARK436, ARS443] {
            let sys = StiffDamper { c: 1e6, omega: 300.0, t_factor: 1.0 };
            let method = ImexArk { tableau, tolerance: 1e-6, max_step: 1.0, ..ImexArk::default() };
            let mut last = Last(vec![]);
            let stats = method.integrate(&sys, 0.0, &[1.0, 0.0], 0.05, &mut last).unwrap();
            let error = (last.0[0] - exact(&sys, 0.05)).abs();
            assert!(error < 1e-6, "{}: error {error}", tableau.name);
            assert!(stats.steps < 400, "{}: {} steps", tableau.name, stats.steps);
        }
    }
}
