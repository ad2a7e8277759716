//! A step taken on the stick manifold: the stuck friction terms' slips held
//! by their constraint instead of by their law's slope.
//!
//! At the text's ε_f = 1e4 a stuck slip relaxes at λ ~ 1e7–1e8 1/s, and the
//! drop's slow motion is that of the limit λ → ∞: the friction force is
//! whatever keeps each stuck slip stationary (singular perturbation; the
//! force is the constraint's multiplier, its creep a correction of order
//! 1/λ). Written with T's terms (`C = VᵀU`, the stuck set S), that force
//! turns the right-hand side into its oblique projection
//!
//!   f ↦ P f,   P = I − U_S C_SS⁻¹ V_S,
//!
//! which removes every slip rate `V_S P f = 0` and leaves the rest of f as
//! the law's force plus the multiplier's increment `−C_SS⁻¹ V_S f` moves it.
//! The projected system's stiff part is `P T`, whose S terms vanish
//! (`P U_S = 0`) and whose others act through `P U`. In the r-dimensional
//! space of the terms all of it is three maps:
//! - the coupling `C^P = V P U = C − C_{:,S} C_SS⁻¹ C_{S,:}`;
//! - a term combination expanded through `P U`: `U (w − E_S X w)`, `X = C_SS⁻¹ C_{S,:}`;
//! - a rate: `P f = f − U_S C_SS⁻¹ q_S` and `V P f = q − C_{:,S} C_SS⁻¹ q_S`, q = V f.
//!
//! The slip's creep (the law's inverse of the multiplier) is put back at the
//! step's end by the settling ([`super::slip_settle`]), which also decides
//! whether each term is still stuck for the next step.

use nalgebra::DMatrix;

use super::low_rank::{LowRankJacobian, SmallShift, fit_square};
use super::ode::OdeSystem;

#[derive(Debug, Default)]
pub struct StickProjection {
    stuck: Vec<usize>,
    /// `I − C_SS`, whose shift by one [`SmallShift`] factorises as C_SS.
    block: DMatrix<f64>,
    lu: SmallShift,
    /// X = C_SS⁻¹ C_{S,:}, |S| rows of r, row-major.
    x: Vec<f64>,
    buf: Vec<f64>,
    kappa: Vec<f64>,
}

impl StickProjection {
    /// Prepares the projection for the terms `stuck` of a T with coupling
    /// `coupling`; false (and nothing to project) where C_SS is singular.
    pub fn prepare(&mut self, coupling: &DMatrix<f64>, stuck: impl IntoIterator<Item = usize>) -> bool {
        if !self.prepare_rates(coupling, stuck) {
            return false;
        }
        let (r, m) = (coupling.nrows(), self.stuck.len());
        self.x.clear();
        self.x.resize(m * r, 0.0);
        for b in 0..r {
            for (i, &a) in self.stuck.iter().enumerate() {
                self.buf[i] = coupling[(a, b)];
            }
            if !self.lu.solve_in_place(&mut self.buf) {
                self.stuck.clear();
                return false;
            }
            for i in 0..m {
                self.x[i * r + b] = self.buf[i];
            }
        }
        true
    }

    /// Prepares [`StickProjection::project_rate`] alone.
    pub fn prepare_rates(&mut self, coupling: &DMatrix<f64>, stuck: impl IntoIterator<Item = usize>) -> bool {
        let r = coupling.nrows();
        self.stuck.clear();
        self.stuck.extend(stuck);
        let m = self.stuck.len();
        if m == 0 {
            return false;
        }
        fit_square(&mut self.block, m);
        for (i, &a) in self.stuck.iter().enumerate() {
            for (j, &b) in self.stuck.iter().enumerate() {
                self.block[(i, j)] = f64::from(u8::from(i == j)) - coupling[(a, b)];
            }
        }
        self.lu.refactor(&self.block, 1.0);
        if self.lu.is_singular() {
            self.stuck.clear();
            return false;
        }
        self.buf.resize(m, 0.0);
        self.kappa.resize(r, 0.0);
        true
    }

    /// `C^P = C − C_{:,S} X`, also by rows.
    pub fn projected_coupling(&self, coupling: &DMatrix<f64>, out: &mut DMatrix<f64>, rows: &mut Vec<f64>) {
        let r = coupling.nrows();
        fit_square(out, r);
        out.copy_from(coupling);
        for (i, &s) in self.stuck.iter().enumerate() {
            for a in 0..r {
                let c = coupling[(a, s)];
                for b in 0..r {
                    out[(a, b)] -= c * self.x[i * r + b];
                }
            }
        }
        rows.clear();
        for a in 0..r {
            rows.extend((0..r).map(|b| out[(a, b)]));
        }
    }

    /// `w ← w − E_S X w`: a combination of T's terms, expanded through `P U`
    /// once expanded through U.
    pub fn project_coefficients(&mut self, w: &mut [f64]) {
        let r = w.len();
        for i in 0..self.stuck.len() {
            self.buf[i] = self.x[i * r..(i + 1) * r].iter().zip(w.iter()).map(|(a, b)| a * b).sum();
        }
        for (i, &s) in self.stuck.iter().enumerate() {
            w[s] -= self.buf[i];
        }
    }

    /// `f ← P f` and `q ← V P f`, with `q = V f` on entry.
    /// How many terms it holds stuck.
    pub fn n_stuck(&self) -> usize {
        self.stuck.len()
    }

    pub fn project_rate(&mut self, jac: &mut LowRankJacobian, coupling: &DMatrix<f64>, f: &mut [f64], q: &mut [f64]) -> bool {
        for (i, &s) in self.stuck.iter().enumerate() {
            self.buf[i] = q[s];
        }
        if !self.lu.solve_in_place(&mut self.buf) {
            return false;
        }
        self.kappa.fill(0.0);
        for (i, &s) in self.stuck.iter().enumerate() {
            self.kappa[s] = -self.buf[i];
        }
        jac.expand_add(&self.kappa, f);
        for (a, qa) in q.iter_mut().enumerate() {
            *qa += self.stuck.iter().map(|&s| coupling[(a, s)] * self.kappa[s]).sum::<f64>();
        }
        true
    }
}

/// The friction terms of a system built at one state (its
/// [`OdeSystem::friction_stiff_jacobian`]): the projection of the rates there
/// with the geometry there, and what the settling at a step's end asks.
///
/// A projection with T's frozen directions is consistent only to first order
/// in the step: the contact's tangent turns with the whirl, and the force
/// that holds a slip along yesterday's tangent is not the one that holds
/// today's. On ring-fixed-mu035 at ε_f = 1e4 it took 36,006 steps against
/// the settled step's 51,733, but its peak force was 0.115 % off instead of
/// 0.007 % (docs/validation.md, "Steps on the stick manifold").
#[derive(Debug)]
pub struct FrictionTerms {
    pub jac: LowRankJacobian,
    pub coupling: DMatrix<f64>,
    projection: StickProjection,
    rates: Vec<f64>,
}

impl FrictionTerms {
    pub fn new(n: usize) -> Self {
        Self { jac: LowRankJacobian::new(n), coupling: DMatrix::zeros(0, 0), projection: StickProjection::default(), rates: Vec::new() }
    }

    /// Builds the terms at (t, y); true where `expected` of them carry a
    /// friction law and their coupling C_SS is regular.
    pub fn build<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], expected: usize) -> bool {
        self.jac.clear();
        sys.friction_stiff_jacobian(t, y, &mut self.jac);
        self.prepare(expected)
    }

    /// As [`FrictionTerms::build`], with f(y) from the same contact
    /// evaluations ([`OdeSystem::rhs_with_friction_terms`]).
    pub fn build_with_rhs<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], f: &mut [f64], expected: usize) -> bool {
        self.jac.clear();
        sys.rhs_with_friction_terms(t, y, f, &mut self.jac);
        self.prepare(expected)
    }

    fn prepare(&mut self, expected: usize) -> bool {
        let r = self.jac.rank();
        self.jac.coupling_into(&mut self.coupling);
        let jac = &self.jac;
        self.projection.prepare_rates(&self.coupling, (0..r).filter(|&k| jac.is_saturating(k))) && self.projection.n_stuck() == expected
    }

    /// `f ← P f` with the terms as built: every friction slip's rate removed.
    pub fn project(&mut self, f: &mut [f64]) -> bool {
        self.rates.resize(self.jac.rank(), 0.0);
        self.jac.project(f, &mut self.rates);
        self.projection.project_rate(&mut self.jac, &self.coupling, f, &mut self.rates)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// Three dense terms on a 6-state system; terms 0 and 2 are the stuck ones.
    fn terms() -> (LowRankJacobian, Vec<DVector<f64>>, Vec<DVector<f64>>) {
        let n = 6;
        let mut jac = LowRankJacobian::new(n);
        let (mut us, mut vs) = (Vec::new(), Vec::new());
        for k in 0..3 {
            let u: Vec<f64> = (0..n).map(|i| (1.3 * i as f64 + 0.7 * k as f64).sin()).collect();
            let v: Vec<f64> = (0..n).map(|i| (0.9 * i as f64 - 1.1 * k as f64).cos() + 0.2).collect();
            jac.push_dense(&u, &v);
            us.push(DVector::from_column_slice(&u));
            vs.push(DVector::from_column_slice(&v));
        }
        (jac, us, vs)
    }

    /// `P = I − U_S C_SS⁻¹ V_S` applied densely.
    fn dense_p(us: &[DVector<f64>], vs: &[DVector<f64>], stuck: &[usize], x: &DVector<f64>) -> DVector<f64> {
        let m = stuck.len();
        let c = DMatrix::from_fn(m, m, |i, j| vs[stuck[i]].dot(&us[stuck[j]]));
        let q = DVector::from_fn(m, |i, _| vs[stuck[i]].dot(x));
        let kappa = c.lu().solve(&q).unwrap();
        let mut out = x.clone();
        for (i, &s) in stuck.iter().enumerate() {
            out -= &us[s] * kappa[i];
        }
        out
    }

    /// The projected rate holds every stuck slip (`V_S P f = 0`), differs from
    /// f only along the stuck terms' effects, and matches the dense P; its
    /// slip rates, the projected coupling and the projected combinations are
    /// V P f, V P U and P U w. A wrong sign of the multiplier's increment, or
    /// X taken without C_SS⁻¹, fails it.
    #[test]
    fn the_projection_holds_the_stuck_slips_and_matches_the_dense_one() {
        let (mut jac, us, vs) = terms();
        let stuck = [0, 2];
        let coupling = jac.coupling();
        let mut proj = StickProjection::default();
        assert!(proj.prepare(&coupling, stuck));
        let f0 = DVector::from_column_slice(&[0.4, -1.2, 2.5, 0.3, -0.7, 1.9]);
        let mut f = f0.as_slice().to_vec();
        let mut q = vec![0.0; 3];
        jac.project(&f, &mut q);
        assert!(proj.project_rate(&mut jac, &coupling, &mut f, &mut q));
        let expect = dense_p(&us, &vs, &stuck, &f0);
        for i in 0..6 {
            assert!((f[i] - expect[i]).abs() < 1e-12, "P f at {i}: {} vs {}", f[i], expect[i]);
        }
        let pf = DVector::from_column_slice(&f);
        for k in 0..3 {
            let vpf = vs[k].dot(&pf);
            assert!((q[k] - vpf).abs() < 1e-12, "q_{k} = {} vs V P f = {vpf}", q[k]);
        }
        for &s in &stuck {
            assert!(vs[s].dot(&pf).abs() < 1e-12, "slip {s} still moves: {}", vs[s].dot(&pf));
        }
        // P f − f in span(u_0, u_2): its part off that span vanishes.
        let d = &pf - &f0;
        let basis = nalgebra::DMatrix::from_columns(&[us[0].clone(), us[2].clone()]);
        let fit = basis.clone().svd(true, true).solve(&d, 1e-14).unwrap();
        assert!((&basis * fit - &d).norm() < 1e-12);

        let (mut cp, mut rows) = (DMatrix::zeros(0, 0), Vec::new());
        proj.projected_coupling(&coupling, &mut cp, &mut rows);
        for a in 0..3 {
            for b in 0..3 {
                let expect = vs[a].dot(&dense_p(&us, &vs, &stuck, &us[b]));
                assert!((cp[(a, b)] - expect).abs() < 1e-12, "C^P[{a},{b}] {} vs {expect}", cp[(a, b)]);
                assert_eq!(rows[a * 3 + b], cp[(a, b)]);
            }
        }
        let w0 = [0.7, -0.4, 1.3];
        let mut w = w0;
        proj.project_coefficients(&mut w);
        let mut uw = vec![0.0; 6];
        jac.expand_add(&w, &mut uw);
        let plain = us.iter().zip(w0).fold(DVector::zeros(6), |acc, (u, c)| acc + u * c);
        let expect = dense_p(&us, &vs, &stuck, &plain);
        for i in 0..6 {
            assert!((uw[i] - expect[i]).abs() < 1e-12, "P U w at {i}: {} vs {}", uw[i], expect[i]);
        }
    }

    /// A singular C_SS (a stuck term that moves no slip) is refused, not projected.
    #[test]
    fn a_singular_stick_block_is_refused() {
        let mut jac = LowRankJacobian::new(3);
        jac.push_dense(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]);
        let coupling = jac.coupling();
        assert!(!StickProjection::default().prepare(&coupling, [0]));
    }
}
