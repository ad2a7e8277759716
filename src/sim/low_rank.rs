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

    /// `out += T x`.
    pub fn apply_add(&self, x: &[f64], out: &mut [f64]) {
        for k in 0..self.rank() {
            let s = dot(self.v_col(k), x);
            if s != 0.0 {
                axpy(s, self.u_col(k), out);
            }
        }
    }

    /// Factorises `W = I − hγ T` for the step at hand.
    pub fn shifted(&self, h_gamma: f64) -> ShiftedSolve<'_> {
        let r = self.rank();
        if r == 0 {
            return ShiftedSolve { jac: self, h_gamma, lu: None, work: Vec::new() };
        }
        let small = DMatrix::from_fn(r, r, |i, j| {
            let delta = if i == j { 1.0 } else { 0.0 };
            delta - h_gamma * dot(self.v_col(i), self.u_col(j))
        });
        ShiftedSolve { jac: self, h_gamma, lu: Some(small.lu()), work: vec![0.0; r] }
    }
}

/// `W⁻¹ = (I − hγ T)⁻¹` applied by Woodbury.
pub struct ShiftedSolve<'a> {
    jac: &'a LowRankJacobian,
    h_gamma: f64,
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    work: Vec<f64>,
}

impl ShiftedSolve<'_> {
    /// Whether `W` is singular (hγ hit an eigenvalue of T exactly); the step must be shortened.
    pub fn is_singular(&self) -> bool {
        self.lu.as_ref().is_some_and(|lu| !lu.is_invertible())
    }

    /// Overwrites `x` with `W⁻¹ x`. Returns false if `W` is singular.
    pub fn solve_in_place(&mut self, x: &mut [f64]) -> bool {
        let Some(lu) = &self.lu else {
            return true;
        };
        let r = self.jac.rank();
        for k in 0..r {
            self.work[k] = dot(self.jac.v_col(k), x);
        }
        let mut z = DVector::from_column_slice(&self.work);
        if !lu.solve_mut(&mut z) {
            return false;
        }
        for k in 0..r {
            axpy(self.h_gamma * z[k], self.jac.u_col(k), x);
        }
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
