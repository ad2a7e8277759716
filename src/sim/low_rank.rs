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

/// Rank-one terms `u_k v_kᵀ`, each column stored sparsely as (state index,
/// value): a ball contact touches six states, a shaft contact the rotor's modal
/// coordinates and a few race states, never the whole vector.
#[derive(Debug, Clone, Default)]
pub struct LowRankJacobian {
    n: usize,
    entries_u: Vec<(usize, f64)>,
    entries_v: Vec<(usize, f64)>,
    /// Where each term's entries start in `entries_u` / `entries_v` (one past the last term at the end).
    start_u: Vec<usize>,
    start_v: Vec<usize>,
    scratch: Vec<f64>,
}

impl LowRankJacobian {
    pub fn new(n: usize) -> Self {
        Self { n, start_u: vec![0], start_v: vec![0], scratch: vec![0.0; n], ..Default::default() }
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Number of rank-one terms.
    pub fn rank(&self) -> usize {
        self.start_u.len() - 1
    }

    pub fn clear(&mut self) {
        self.entries_u.clear();
        self.entries_v.clear();
        self.start_u.truncate(1);
        self.start_v.truncate(1);
    }

    /// Appends the term `u vᵀ` from its nonzero entries (repeated indices add up).
    pub fn push_sparse(&mut self, u: impl IntoIterator<Item = (usize, f64)>, v: impl IntoIterator<Item = (usize, f64)>) {
        let n = self.n;
        self.entries_u.extend(u.into_iter().filter(|&(i, x)| x != 0.0 && i < n));
        self.entries_v.extend(v.into_iter().filter(|&(i, x)| x != 0.0 && i < n));
        self.start_u.push(self.entries_u.len());
        self.start_v.push(self.entries_v.len());
    }

    /// Adds entry `i` of the term being built (after the last [`LowRankJacobian::end_term`]).
    #[inline]
    pub fn add_u(&mut self, i: usize, x: f64) {
        if x != 0.0 {
            self.entries_u.push((i, x));
        }
    }

    /// Adds entry `i` of the gradient of the term being built.
    #[inline]
    pub fn add_v(&mut self, i: usize, x: f64) {
        if x != 0.0 {
            self.entries_v.push((i, x));
        }
    }

    /// Closes the term built by [`LowRankJacobian::add_u`] and [`LowRankJacobian::add_v`].
    pub fn end_term(&mut self) {
        self.start_u.push(self.entries_u.len());
        self.start_v.push(self.entries_v.len());
    }

    /// Appends the term `u vᵀ` from dense columns.
    pub fn push_dense(&mut self, u: &[f64], v: &[f64]) {
        self.push_sparse(u.iter().copied().enumerate(), v.iter().copied().enumerate());
    }

    fn u_col(&self, k: usize) -> &[(usize, f64)] {
        &self.entries_u[self.start_u[k]..self.start_u[k + 1]]
    }
    fn v_col(&self, k: usize) -> &[(usize, f64)] {
        &self.entries_v[self.start_v[k]..self.start_v[k + 1]]
    }

    /// `out[k] = v_k · x`: the state seen by each term.
    pub fn project(&self, x: &[f64], out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate().take(self.rank()) {
            *o = self.v_col(k).iter().map(|&(i, v)| v * x[i]).sum();
        }
    }

    /// `out += Σ_k c_k u_k`.
    pub fn expand_add(&self, c: &[f64], out: &mut [f64]) {
        for (k, &ck) in c.iter().enumerate().take(self.rank()) {
            if ck != 0.0 {
                for &(i, u) in self.u_col(k) {
                    out[i] += ck * u;
                }
            }
        }
    }

    /// `out += T x`.
    pub fn apply_add(&self, x: &[f64], out: &mut [f64]) {
        let mut c = vec![0.0; self.rank()];
        self.project(x, &mut c);
        self.expand_add(&c, out);
    }

    /// The r×r coupling `VᵀU` of the terms with one another (each u_b scattered
    /// once into a dense scratch vector, read through every v_a's entries).
    pub fn coupling(&mut self) -> DMatrix<f64> {
        let r = self.rank();
        let mut c = DMatrix::zeros(r, r);
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.resize(self.n, 0.0);
        for b in 0..r {
            for &(i, u) in self.u_col(b) {
                scratch[i] += u;
            }
            for a in 0..r {
                c[(a, b)] = self.v_col(a).iter().map(|&(i, v)| v * scratch[i]).sum();
            }
            for &(i, _) in self.u_col(b) {
                scratch[i] = 0.0;
            }
        }
        self.scratch = scratch;
        c
    }

    /// Factorises `W = I − hγ T` for the step at hand.
    pub fn shifted(&mut self, h_gamma: f64) -> ShiftedSolve<'_> {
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


#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn woodbury_solve_matches_the_dense_inverse() {
        let n = 7;
        let mut jac = LowRankJacobian::new(n);
        let h_gamma = 0.37;
        let mut dense = DMatrix::<f64>::identity(n, n);
        for k in 0..3 {
            let u: Vec<f64> = (0..n).map(|i| ((i * 7 + k * 3) % 5) as f64 - 2.0).collect();
            let v: Vec<f64> = (0..n).map(|i| ((i * 3 + k * 5) % 4) as f64 * 0.7 - 1.0).collect();
            jac.push_dense(&u, &v);
            dense -= h_gamma * DVector::from_column_slice(&u) * DVector::from_column_slice(&v).transpose();
        }
        // A sparse term with a repeated index: (2, 1.0) + (2, 0.5) is 1.5.
        jac.push_sparse([(2, 1.0), (5, -2.0), (2, 0.5)], [(1, 0.25), (6, 3.0)]);
        let (mut u, mut v) = (DVector::zeros(n), DVector::zeros(n));
        (u[2], u[5], v[1], v[6]) = (1.5, -2.0, 0.25, 3.0);
        dense -= h_gamma * u * v.transpose();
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
