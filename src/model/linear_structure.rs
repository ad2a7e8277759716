//! Linear finite-element structures shared by the flexible parts (wavy spring,
//! sleeve): the static solution with fixed degrees of freedom and the Guyan
//! reduction (static condensation, eqs. 65–70).
//!
//! Guyan keeps the `retained` degrees of freedom and condenses the rest
//! statically: `q = T q_r` with `T = [I; −K_cc⁻¹ K_cr]` (eq. 70), reduced
//! stiffness `K_rr − K_rc K_cc⁻¹ K_cr` (eq. 68), exact for static loads at
//! retained nodes. The mass is the consistent mass reduced the same way,
//! `Tᵀ M T`; eq. (67) keeps only `m_rr`, which drops the inertia of the
//! condensed nodes (docs/assumptions.md).

use nalgebra::{DMatrix, DVector};

/// A reduction to some of the degrees of freedom.
#[derive(Debug, Clone)]
pub struct Reduced {
    /// Retained degrees of freedom of the full model, in order.
    pub retained: Vec<usize>,
    pub stiffness: DMatrix<f64>,
    pub mass: DMatrix<f64>,
    /// Full displacements from retained ones, `q = T q_r` (eq. 69), n × n_r.
    pub transformation: DMatrix<f64>,
}

/// Guyan reduction of (`stiffness`, `mass`) to `retained` (eqs. 65–70).
pub fn guyan(stiffness: &DMatrix<f64>, mass: &DMatrix<f64>, retained: &[usize]) -> Result<Reduced, String> {
    let n = stiffness.nrows();
    let mut is_retained = vec![false; n];
    for &r in retained {
        is_retained[r] = true;
    }
    let condensed: Vec<usize> = (0..n).filter(|&i| !is_retained[i]).collect();
    let pick = |m: &DMatrix<f64>, rows: &[usize], cols: &[usize]| DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])]);
    let k_cc = pick(stiffness, &condensed, &condensed);
    let k_cr = pick(stiffness, &condensed, retained);
    let chol = k_cc.cholesky().ok_or("the condensed stiffness K_cc is singular: every node must connect to a retained node")?;
    let back = -chol.solve(&k_cr);
    let mut transformation = DMatrix::zeros(n, retained.len());
    for (j, &r) in retained.iter().enumerate() {
        transformation[(r, j)] = 1.0;
    }
    for (i, &c) in condensed.iter().enumerate() {
        for j in 0..retained.len() {
            transformation[(c, j)] = back[(i, j)];
        }
    }
    let k_r = transformation.transpose() * stiffness * &transformation;
    let m_r = transformation.transpose() * mass * &transformation;
    Ok(Reduced {
        retained: retained.to_vec(),
        stiffness: 0.5 * (&k_r + k_r.transpose()),
        mass: 0.5 * (&m_r + m_r.transpose()),
        transformation,
    })
}

/// Static displacement `K u = f` with `fixed` degrees of freedom held at zero.
pub fn solve_static(stiffness: &DMatrix<f64>, force: &DVector<f64>, fixed: &[usize]) -> Result<DVector<f64>, String> {
    let n = stiffness.nrows();
    let free: Vec<usize> = (0..n).filter(|i| !fixed.contains(i)).collect();
    let k = DMatrix::from_fn(free.len(), free.len(), |i, j| stiffness[(free[i], free[j])]);
    let f = DVector::from_fn(free.len(), |i, _| force[free[i]]);
    let u = k.cholesky().ok_or("the supported structure is not held: its stiffness is singular")?.solve(&f);
    let mut full = DVector::zeros(n);
    for (i, &d) in free.iter().enumerate() {
        full[d] = u[i];
    }
    Ok(full)
}
