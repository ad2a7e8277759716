//! A low-rank approximation `T = Σ_k u_k v_kᵀ` of the stiff part of a system's
//! Jacobian, and the solve with `W = I − hγ T` that a linearly implicit
//! (Rosenbrock-W) step needs at every stage.
//!
//! The stiff couplings of a rotor drop are scalar forces — a contact's normal
//! force, its friction force — each depending steeply on one combination of the
//! states (penetration and its rate, the slip velocity, eq. 27). Each is a
//! rank-one term: `u_k` says what one newton does to the state rates, `v_k` is
//! the force's gradient. With r terms, the Sherman–Morrison–Woodbury identity
//! `W⁻¹ = I + hγ U (I_r − hγ VᵀU)⁻¹ Vᵀ` costs an r×r factorisation per step and
//! O(n r) per stage, instead of an n×n factorisation.

use nalgebra::{DMatrix, DVector};

/// Rank-one terms `u_k v_kᵀ`, columns of length `n` stored end to end.
#[derive(Debug, Clone, Default)]
pub struct LowRankJacobian {
    n: usize,
    u: Vec<f64>,
    v: Vec<f64>,
}

impl LowRankJacobian {
    pub fn new(n: usize) -> Self {
        Self { n, u: Vec::new(), v: Vec::new() }
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Number of rank-one terms.
    pub fn rank(&self) -> usize {
        if self.n == 0 { 0 } else { self.u.len() / self.n }
    }

    pub fn clear(&mut self) {
        self.u.clear();
        self.v.clear();
    }

    /// Appends a zero term and returns its `(u, v)` columns to fill.
    pub fn push(&mut self) -> (&mut [f64], &mut [f64]) {
        let start = self.u.len();
        self.u.resize(start + self.n, 0.0);
        self.v.resize(start + self.n, 0.0);
        (&mut self.u[start..], &mut self.v[start..])
    }

    fn u_col(&self, k: usize) -> &[f64] {
        &self.u[k * self.n..(k + 1) * self.n]
    }
    fn v_col(&self, k: usize) -> &[f64] {
        &self.v[k * self.n..(k + 1) * self.n]
    }

    /// `out[k] = v_k · x`: the state seen by each term.
    pub fn project(&self, x: &[f64], out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate().take(self.rank()) {
            *o = dot(self.v_col(k), x);
        }
    }

    /// `out += Σ_k c_k u_k`.
    pub fn expand_add(&self, c: &[f64], out: &mut [f64]) {
        for (k, &ck) in c.iter().enumerate().take(self.rank()) {
            if ck != 0.0 {
                axpy(ck, self.u_col(k), out);
            }
        }
    }

    /// `out += T x`.
    pub fn apply_add(&self, x: &[f64], out: &mut [f64]) {
        let mut c = vec![0.0; self.rank()];
        self.project(x, &mut c);
        self.expand_add(&c, out);
    }

    /// The r×r coupling `VᵀU` of the terms with one another.
    pub fn coupling(&self) -> DMatrix<f64> {
        let r = self.rank();
        DMatrix::from_fn(r, r, |i, j| dot(self.v_col(i), self.u_col(j)))
    }

    /// Factorises `W = I − hγ T` for the step at hand.
    pub fn shifted(&self, h_gamma: f64) -> ShiftedSolve<'_> {
        let coupling = self.coupling();
        ShiftedSolve { jac: self, h_gamma, small: SmallShift::new(&coupling, h_gamma) }
    }
}

/// The r×r matrix `S = I_r − hγ VᵀU` of the Woodbury identity, factorised.
#[derive(Debug, Clone)]
pub struct SmallShift {
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    rhs: DVector<f64>,
}

impl SmallShift {
    /// Factorises `I − hγ C` for the coupling `C = VᵀU`.
    pub fn new(coupling: &DMatrix<f64>, h_gamma: f64) -> Self {
        let r = coupling.nrows();
        if r == 0 {
            return Self { lu: None, rhs: DVector::zeros(0) };
        }
        let s = DMatrix::identity(r, r) - coupling * h_gamma;
        Self { lu: Some(s.lu()), rhs: DVector::zeros(r) }
    }

    /// Whether S is singular (hγ hit the inverse of an eigenvalue of T): shorten the step.
    pub fn is_singular(&self) -> bool {
        self.lu.as_ref().is_some_and(|lu| !lu.is_invertible())
    }

    /// Overwrites `z` with `S⁻¹ z`. Returns false if S is singular.
    pub fn solve_in_place(&mut self, z: &mut [f64]) -> bool {
        let Some(lu) = &self.lu else {
            return true;
        };
        self.rhs.as_mut_slice().copy_from_slice(z);
        if !lu.solve_mut(&mut self.rhs) {
            return false;
        }
        z.copy_from_slice(self.rhs.as_slice());
        true
    }
}

/// `W⁻¹ = (I − hγ T)⁻¹ = I + hγ U S⁻¹ Vᵀ` applied to full state vectors.
pub struct ShiftedSolve<'a> {
    jac: &'a LowRankJacobian,
    h_gamma: f64,
    small: SmallShift,
}

impl ShiftedSolve<'_> {
    pub fn is_singular(&self) -> bool {
        self.small.is_singular()
    }

    /// Overwrites `x` with `W⁻¹ x`. Returns false if `W` is singular.
    pub fn solve_in_place(&mut self, x: &mut [f64]) -> bool {
        let mut z = vec![0.0; self.jac.rank()];
        self.jac.project(x, &mut z);
        if !self.small.solve_in_place(&mut z) {
            return false;
        }
        z.iter_mut().for_each(|v| *v *= self.h_gamma);
        self.jac.expand_add(&z, x);
        true
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p * q).sum()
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

    #[test]
    fn woodbury_solve_matches_the_dense_inverse() {
        let n = 7;
        let mut jac = LowRankJacobian::new(n);
        for k in 0..3 {
            let (u, v) = jac.push();
            for i in 0..n {
                u[i] = ((i * 7 + k * 3) % 5) as f64 - 2.0;
                v[i] = ((i * 3 + k * 5) % 4) as f64 * 0.7 - 1.0;
            }
        }
        let h_gamma = 0.37;
        let mut dense = DMatrix::<f64>::identity(n, n);
        for k in 0..jac.rank() {
            let (u, v) = (DVector::from_column_slice(jac.u_col(k)), DVector::from_column_slice(jac.v_col(k)));
            dense -= h_gamma * &u * v.transpose();
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.5).collect();
        let mut x = b.clone();
        assert!(jac.shifted(h_gamma).solve_in_place(&mut x));
        let back = &dense * DVector::from_column_slice(&x);
        for i in 0..n {
            assert!((back[i] - b[i]).abs() < 1e-12, "row {i}: {} vs {}", back[i], b[i]);
        }
        // T x by terms equals the dense product.
        let mut tx = vec![0.0; n];
        jac.apply_add(&b, &mut tx);
        let dense_t = (DMatrix::<f64>::identity(n, n) - dense) / h_gamma;
        let expect = dense_t * DVector::from_column_slice(&b);
        for i in 0..n {
            assert!((tx[i] - expect[i]).abs() < 1e-12);
        }
    }
}
