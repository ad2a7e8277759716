//! Stuck friction terms settled onto their quasi-steady slip at a step's end.
//!
//! While a shaft rolls on its race, the friction force of eq. (25) at the
//! text's ε_f = 1e4 is a stiff term whose slip relaxes at a rate λ = |v·u|
//! (the slope N μ'(s) times the slip's response to one newton) of ~1e7–1e8
//! 1/s: within any step it has reached the force the rest of the system asks
//! of it. A step of an additive pair whose explicit weights are not its last
//! stage (ARK436) ends off that quasi-steady slip, and the next steps' error
//! estimate sees the slip chatter about the stick branch (docs/validation.md,
//! "A step that ends on its implicit stage").
//!
//! Settling moves the accepted y_{n+1} along the stuck terms' own effect
//! columns u_k (a friction impulse α_k, equal and opposite on the two bodies,
//! so momentum is kept) until each stuck slip is stationary, `ṡ_k = 0`:
//! with q = V f(y_{n+1}) and C = VᵀU restricted to the stuck terms S,
//!
//!   q_S + C_SS φ(x) = 0,   x = C_SS α,
//!
//! where φ_k(x_k) is term k's force increment (its law with N frozen). The
//! first equation gives the force increments φ, each law's inverse the
//! coordinates x, the second the impulses α. It is the limit h λ → ∞ of an
//! implicit Euler step on the fast slips alone, so it is applied only where
//! h λ is large (the exact slip has then relaxed within the step to
//! e^(−hλ)) and the asked-for force lies on the law's stick branch.

use nalgebra::DMatrix;

use super::low_rank::{LowRankJacobian, SmallShift, fit_square};

/// hλ beyond which a friction term counts as stuck. At the text's ε_f = 1e4
/// a rolling shaft's hλ is 1e3–1e4; at ε_f = 100 (the cases' value until session 24) it stays below
/// 100 on every shipped case, whose drops are therefore unchanged. At 30 the
/// ring SFD drop at 1e4 would settle too (25,665 steps over 0.1 s against
/// 104,273), but ring-fixed-mu035 at ε_f = 100 would settle 13 % of its steps
/// for 6 % more instructions (docs/validation.md, "Stuck slips settled").
const STUCK_STIFFNESS: f64 = 100.0;

/// Share of min(μ_s, μ_d) N a stuck term's force may reach; beyond it the
/// term is sliding, and the step's own solution stands.
const STICK_REACH: f64 = 0.9;

/// Whether friction term k may be stuck against a step of length h: the
/// relaxation rate of its slip on the stick branch, −C_kk scaled from the
/// slope T holds to the branch's steepest, N μ'(0), exceeds the threshold.
/// Wherever the slip sits now (a step can end past the knee), this is what
/// it relaxes at once settled.
fn is_stuck(jac: &LowRankJacobian, coupling: &DMatrix<f64>, h: f64, k: usize) -> bool {
    jac.law(k).is_some_and(|law| -coupling[(k, k)] * (law.stick_slope() / law.slope()) * h > STUCK_STIFFNESS)
}

/// Whether any term of `jac` counts as stuck after a step of length h: only
/// then is there anything to settle.
pub fn any_stuck(jac: &LowRankJacobian, coupling: &DMatrix<f64>, h: f64) -> bool {
    (0..jac.rank()).any(|k| is_stuck(jac, coupling, h, k))
}

#[derive(Debug, Default)]
pub struct SlipSettler {
    stuck: Vec<usize>,
    /// `I − C_SS`, whose shift by one [`SmallShift`] factorises as C_SS.
    block: DMatrix<f64>,
    lu: SmallShift,
    rhs: Vec<f64>,
    coef: Vec<f64>,
}

impl SlipSettler {
    /// Each term's impulse α_k from the last [`SlipSettler::settle`], N·s (zero
    /// for the terms it left alone): `y += U α` settles y.
    pub fn impulses(&self) -> &[f64] {
        &self.coef
    }

    /// The impulses that settle the stuck terms of `jac` (built at y, coupling
    /// `coupling`, `q = V f(y)`) after a step of length `h`; returns how many terms it settles (0: none),
    /// and [`SlipSettler::impulses`] holds them.
    /// A term whose asked-for force lies beyond its stick branch is sliding: it
    /// is left out, and the rest are settled without it.
    pub fn settle(&mut self, jac: &LowRankJacobian, coupling: &DMatrix<f64>, h: f64, q: &[f64]) -> usize {
        let r = jac.rank();
        self.stuck.clear();
        self.stuck.extend((0..r).filter(|&k| is_stuck(jac, coupling, h, k)));
        'terms: while !self.stuck.is_empty() {
            let m = self.stuck.len();
            fit_square(&mut self.block, m);
            for (i, &a) in self.stuck.iter().enumerate() {
                for (j, &b) in self.stuck.iter().enumerate() {
                    self.block[(i, j)] = f64::from(u8::from(i == j)) - coupling[(a, b)];
                }
            }
            self.lu.refactor(&self.block, 1.0);
            // φ = −C⁻¹ q.
            self.rhs.clear();
            self.rhs.extend(self.stuck.iter().map(|&a| -q[a]));
            if !self.lu.solve_in_place(&mut self.rhs) {
                return 0;
            }
            // x from each law's inverse, measured from where T was built (here).
            for i in 0..m {
                let a = self.stuck[i];
                let law = jac.law(a).expect("stuck terms saturate");
                let now = law.normal_force() * law.coefficient();
                // On the stick branch, and stiff there (its rate at the settled slip).
                let settled = law.coordinate_for_force(now + self.rhs[i], STICK_REACH).filter(|&x| -coupling[(a, a)] * (law.relinearised(x).slope() / law.slope()) * h > STUCK_STIFFNESS);
                match settled {
                    Some(x) => self.rhs[i] = x,
                    None => {
                        self.stuck.remove(i);
                        continue 'terms;
                    }
                }
            }
            // α = C⁻¹ x.
            if !self.lu.solve_in_place(&mut self.rhs) {
                return 0;
            }
            self.coef.clear();
            self.coef.resize(r, 0.0);
            for (&a, &alpha) in self.stuck.iter().zip(&self.rhs) {
                self.coef[a] = alpha;
            }
            return m;
        }
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::StribeckFriction;
    use crate::sim::ImexArk;
    use crate::sim::ode::OdeSystem;
    use crate::sim::test_systems::{Last, RollingPair};

    fn pair(epsilon_f: f64, drive: f64) -> RollingPair {
        RollingPair {
            m1: 1.0,
            m2: 0.5,
            normal: 1e4,
            drive,
            omega: 2.0 * std::f64::consts::PI * 100.0,
            friction: StribeckFriction { mu_static: 0.45, mu_dynamic: 0.35, epsilon_f, delta_f: 1.0 },
        }
    }

    /// Settles `y` as the integrator does after a step of length h.
    fn settle(sys: &RollingPair, t: f64, h: f64, y: &mut [f64]) -> bool {
        let mut jac = LowRankJacobian::new(2);
        sys.coupling_stiff_jacobian(t, y, &mut jac);
        let coupling = jac.coupling();
        let mut f = [0.0; 2];
        sys.rhs(t, y, &mut f);
        let mut q = [0.0];
        jac.project(&f, &mut q);
        let mut settler = SlipSettler::default();
        let settled = settler.settle(&jac, &coupling, h, &q) > 0;
        if settled {
            jac.expand_add(settler.impulses(), y);
        }
        settled
    }

    /// A stuck pair whose slip is off its quasi-steady value: settled, the slip
    /// is stationary (both bodies accelerate alike), the friction force is
    /// the stick force P m₂/(m₁ + m₂), and the momentum is unchanged: the move
    /// is an impulse between the two bodies.
    #[test]
    fn a_settled_stuck_slip_is_stationary_and_keeps_the_momentum() {
        let sys = pair(1e4, 1e3);
        let t = 1.3e-3;
        let stick_force = sys.drive * (sys.omega * t).sin() * sys.m2 / (sys.m1 + sys.m2);
        for slip in [-2e-4, -1e-6, 0.0, 3e-5, 1e-4] {
            let mut y = [0.3 + slip, 0.3];
            let momentum = sys.m1 * y[0] + sys.m2 * y[1];
            assert!(settle(&sys, t, 1e-4, &mut y), "slip {slip}: not settled");
            let mut f = [0.0; 2];
            sys.rhs(t, &y, &mut f);
            assert!((f[0] - f[1]).abs() < 1e-9 * f[1].abs(), "slip {slip}: accelerations {f:?}");
            assert!((sys.friction_force(t, &y) - stick_force).abs() < 1e-9 * stick_force, "slip {slip}: {} N against {stick_force} N", sys.friction_force(t, &y));
            assert!((sys.m1 * y[0] + sys.m2 * y[1] - momentum).abs() < 1e-14, "slip {slip}: momentum moved");
        }
    }

    /// Where the pair would slide (the stick force beyond 0.9 μ_d N), or where
    /// the slip relaxes slowly against the step (hλ below the threshold), the
    /// state is left alone.
    #[test]
    fn a_sliding_or_slow_slip_is_left_alone() {
        let t = 2.5e-3; // the drive at its crest
        let mut y = [0.3 + 1e-5, 0.3];
        let before = y;
        assert!(!settle(&pair(1e4, 2e4), t, 1e-4, &mut y));
        assert_eq!(y, before);
        // ε_f = 1: λ = N μ'(0) (1/m₁ + 1/m₂) ≈ 1.2e4 1/s, hλ ≈ 1.2.
        assert!(!settle(&pair(1.0, 1e3), t, 1e-4, &mut y));
        assert_eq!(y, before);
    }

    /// Every accepted step's end: (t, v₁ − v₂).
    struct Slips(Vec<(f64, f64)>);
    impl crate::sim::StepObserver for Slips {
        fn observe(&mut self, s: &crate::sim::Step) -> crate::sim::Control {
            self.0.push((s.t1, s.y1[0] - s.y1[1]));
            crate::sim::Control::Continue
        }
    }

    /// The integrator on the rolling pair at the text's ε_f = 1e4: settled, the
    /// steps follow the drive; without, the slip chatters about the stick
    /// branch and the error estimate holds the step. Both are checked against
    /// closed forms: the centre of mass's velocity ∫P dt / (m₁ + m₂), which no
    /// friction changes, and at every step's end the creep slip s* at which the
    /// law gives the stick force, N μ(s*) = P m₂/(m₁ + m₂).
    #[test]
    fn settling_frees_the_steps_of_a_stuck_pair() {
        let sys = pair(1e4, 1e3);
        let t_end = 0.0213;
        let total = sys.m1 + sys.m2;
        let creep = |t: f64| {
            let stick_force = sys.drive * (sys.omega * t).sin() * sys.m2 / total;
            let (mut lo, mut hi) = (-1e-3, 1e-3);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if sys.normal_force(t) * sys.friction.coefficient(mid) > stick_force { hi = mid } else { lo = mid }
            }
            0.5 * (lo + hi)
        };
        let run = |settle_stuck_slips: bool| {
            let method = ImexArk { tolerance: 1e-7, max_step: 1.0, settle_stuck_slips, ..ImexArk::default() };
            let mut slips = Slips(vec![]);
            let stats = method.integrate(&sys, 0.0, &[0.0, 0.0], t_end, &mut slips).unwrap();
            let mut last = Last(vec![]);
            method.integrate(&sys, 0.0, &[0.0, 0.0], t_end, &mut last).unwrap();
            let centre = (sys.m1 * last.0[0] + sys.m2 * last.0[1]) / total;
            // The median of |s − s*| / |s*| over the step ends, away from the
            // drive's zeros (where s* → 0).
            let mut off: Vec<f64> = slips.0.iter().filter(|(t, _)| (sys.omega * t).sin().abs() > 0.3).map(|&(t, s)| ((s - creep(t)) / creep(t)).abs()).collect();
            off.sort_by(f64::total_cmp);
            ((centre - sys.stick_velocity(t_end)).abs(), off[off.len() / 2], stats)
        };
        let (e_settled, off_settled, settled) = run(true);
        let (e_plain, off_plain, plain) = run(false);
        // Global errors within a few tolerances (1e-7, scale 1 m/s): 4.7e-7
        // settled in 175 steps, 8.7e-10 plain in 1,262.
        assert!(e_settled < 1e-6 && e_plain < 1e-6, "centre-of-mass errors {e_settled:e} settled, {e_plain:e} plain");
        // Settled, the slip sits on its creep (7e-12 measured, with T built at
        // each settled step's end; 0.26 with the normal force frozen in a T up
        // to three steps old while it swings by half at 150 Hz). Plain, the
        // chatter leaves it 1.4 % off.
        assert!(off_settled < 1e-6 && off_plain > 1e-3, "slip off its creep by {off_settled:e} settled, {off_plain:e} plain (median, relative)");
        assert!(settled.settled_steps > settled.steps / 2, "{} of {} steps settled", settled.settled_steps, settled.steps);
        assert!(3 * settled.steps < plain.steps, "{} steps settled, {} plain", settled.steps, plain.steps);
    }
}
