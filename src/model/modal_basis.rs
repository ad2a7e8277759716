//! Modal reduction of a linear structure: the free–free rotor, the sleeve.
//!
//! The rotor is written in mass-normalised modal coordinates η, `X = Φ η`,
//! with `Φᵀ M Φ = I` and `Φᵀ K Φ = Λ = diag(ω_j²)`. Keeping every mode is the
//! full model; keeping the modes below a cut-off removes the highest beam
//! modes that would otherwise set the explicit integrator's step. Rigid-body
//! modes (ω = 0) are always kept: the rotor must be free to fall.
//!
//! Truncation alone makes the shaft too stiff where the contacts act (the
//! discarded modes carry the local flexibility there), which overestimates
//! contact forces. So the basis is augmented with *residual-flexibility*
//! vectors at the loaded DOFs, `ψ_d = Σ_{j discarded} φ_j φ_j[d] / ω_j²` (the
//! static response to a unit load at DOF d carried by the discarded modes), and
//! the augmented set is made M- and K-orthogonal again by a Rayleigh–Ritz solve.
//! This is the static (modal-acceleration) correction of component-mode synthesis.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::model::rotor::Rotor;

/// Modal basis of a rotor.
#[derive(Debug, Clone)]
pub struct ModalBasis {
    /// Mass-normalised mode shapes, `n_dof × n_modes`, ascending frequency.
    pub shapes: DMatrix<f64>,
    /// Squared natural frequencies ω_j², rad²/s².
    pub omega2: DVector<f64>,
    /// Number of modes of the full model.
    pub n_dof: usize,
}

impl ModalBasis {
    /// Free–free modes of the rotor with natural frequency at or below
    /// `cutoff_hz` (all modes when `None`).
    pub fn of_rotor(rotor: &Rotor, cutoff_hz: Option<f64>) -> Self {
        let m = rotor.matrices();
        Self::from_matrices(&m.mass, &m.stiffness, cutoff_hz, &[])
    }

    /// As [`ModalBasis::of_rotor`], plus residual-flexibility vectors at `loaded_dofs`.
    pub fn of_rotor_with_residuals(rotor: &Rotor, cutoff_hz: Option<f64>, loaded_dofs: &[usize]) -> Self {
        let m = rotor.matrices();
        Self::from_matrices(&m.mass, &m.stiffness, cutoff_hz, loaded_dofs)
    }

    /// Generalised eigenproblem `K φ = ω² M φ` through the Cholesky factor of M,
    /// truncated at the cut-off and augmented at `loaded_dofs` (module docs).
    pub fn from_matrices(
        mass: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
        cutoff_hz: Option<f64>,
        loaded_dofs: &[usize],
    ) -> Self {
        let n = mass.nrows();
        let chol = mass.clone().cholesky().expect("the mass matrix must be positive definite");
        let l = chol.l();
        let l_inv = l.clone().try_inverse().expect("Cholesky factor is invertible");
        let a = &l_inv * stiffness * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let limit = cutoff_hz.map(|f| (2.0 * std::f64::consts::PI * f).powi(2));
        let kept: Vec<usize> = order
            .into_iter()
            .filter(|&i| limit.is_none_or(|lim| eig.eigenvalues[i] <= lim))
            .collect();
        let lt_inv = l_inv.transpose();
        let mut shapes = DMatrix::zeros(n, kept.len());
        let mut omega2 = DVector::zeros(kept.len());
        for (c, &i) in kept.iter().enumerate() {
            shapes.set_column(c, &(&lt_inv * eig.eigenvectors.column(i)));
            omega2[c] = eig.eigenvalues[i].max(0.0);
        }
        let discarded: Vec<usize> = (0..n).filter(|i| !kept.contains(i)).collect();
        if discarded.is_empty() || loaded_dofs.is_empty() {
            return Self { shapes, omega2, n_dof: n };
        }

        // Residual-flexibility vectors ψ_d, M-orthogonal to the kept modes by construction.
        let mut residual = DMatrix::zeros(n, loaded_dofs.len());
        for &i in &discarded {
            let phi = &lt_inv * eig.eigenvectors.column(i);
            for (c, &d) in loaded_dofs.iter().enumerate() {
                let w = phi[d] / eig.eigenvalues[i];
                residual.column_mut(c).axpy(w, &phi, 1.0);
            }
        }
        // Rayleigh–Ritz on span(ψ): mass-normalised, K-diagonal Ritz vectors.
        let mr = residual.transpose() * mass * &residual;
        let kr = residual.transpose() * stiffness * &residual;
        let Some(ritz) = Self::ritz(&mr, &kr) else {
            return Self { shapes, omega2, n_dof: n };
        };
        let extra = &residual * &ritz.shapes;
        let total = kept.len() + extra.ncols();
        let mut all_shapes = DMatrix::zeros(n, total);
        all_shapes.columns_mut(0, kept.len()).copy_from(&shapes);
        all_shapes.columns_mut(kept.len(), extra.ncols()).copy_from(&extra);
        let mut all_omega2 = DVector::zeros(total);
        all_omega2.rows_mut(0, kept.len()).copy_from(&omega2);
        all_omega2.rows_mut(kept.len(), extra.ncols()).copy_from(&ritz.omega2);
        Self { shapes: all_shapes, omega2: all_omega2, n_dof: n }
    }

    /// Small generalised eigenproblem of the residual subspace. Vectors that are
    /// linearly dependent (e.g. two loads at one DOF) are dropped.
    fn ritz(mr: &DMatrix<f64>, kr: &DMatrix<f64>) -> Option<Self> {
        let p = mr.nrows();
        // Orthonormalise against M first (eigen-decomposition of M_r drops dependent vectors).
        let me = SymmetricEigen::new((mr + mr.transpose()) * 0.5);
        let top = me.eigenvalues.max();
        let cols: Vec<usize> = (0..p).filter(|&i| me.eigenvalues[i] > 1e-10 * top).collect();
        if cols.is_empty() {
            return None;
        }
        let mut w = DMatrix::zeros(p, cols.len());
        for (c, &i) in cols.iter().enumerate() {
            w.set_column(c, &(me.eigenvectors.column(i) / me.eigenvalues[i].sqrt()));
        }
        let kw = w.transpose() * kr * &w;
        let ke = SymmetricEigen::new((&kw + kw.transpose()) * 0.5);
        let mut order: Vec<usize> = (0..cols.len()).collect();
        order.sort_by(|&i, &j| ke.eigenvalues[i].total_cmp(&ke.eigenvalues[j]));
        let mut shapes = DMatrix::zeros(p, cols.len());
        let mut omega2 = DVector::zeros(cols.len());
        for (c, &i) in order.iter().enumerate() {
            shapes.set_column(c, &(&w * ke.eigenvectors.column(i)));
            omega2[c] = ke.eigenvalues[i].max(0.0);
        }
        Some(Self { shapes, omega2, n_dof: p })
    }

    pub fn n_modes(&self) -> usize {
        self.omega2.len()
    }

    /// Natural frequency of each kept mode, Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega2.iter().map(|w2| w2.sqrt() / (2.0 * std::f64::consts::PI)).collect()
    }

    /// Projects a full matrix into modal space: `Φᵀ A Φ`.
    pub fn project(&self, a: &DMatrix<f64>) -> DMatrix<f64> {
        self.shapes.transpose() * a * &self.shapes
    }

    /// Row of Φ for one global DOF (how that DOF reads the modal coordinates).
    pub fn row(&self, dof: usize) -> Vec<f64> {
        self.shapes.row(dof).iter().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::material::Material;
    use crate::model::rotor::{RayleighDamping, TimoshenkoElement};

    fn beam(n: usize) -> Rotor {
        let e = TimoshenkoElement {
            length: 1.0 / n as f64,
            outer_diameter: 0.05,
            inner_diameter: 0.0,
            material: Material::steel(),
            shear_coefficient: None,
        };
        Rotor { elements: vec![e; n], disks: vec![], damping: RayleighDamping::default(), supports: vec![] }
    }

    #[test]
    fn modes_are_mass_normalised_and_four_are_rigid() {
        let rotor = beam(6);
        let basis = ModalBasis::of_rotor(&rotor, None);
        let m = rotor.matrices();
        let mm = basis.project(&m.mass);
        assert!((mm - DMatrix::identity(basis.n_modes(), basis.n_modes())).norm() < 1e-8);
        let f = basis.frequencies_hz();
        assert!(f[..4].iter().all(|&x| x < 1e-3 * f[4]), "{:?}", &f[..6]);
        // Bending modes come in y/z pairs of equal frequency.
        let reduced = ModalBasis::of_rotor(&rotor, Some(f[9] * 1.01));
        assert_eq!(reduced.n_modes(), 10);

        // Residual vectors at one node's y and z: still orthonormal, and the static
        // flexibility at the loaded DOF equals the full model's.
        let d = crate::model::rotor::dof_index(0, crate::model::rotor::Dof::Y);
        let dz = crate::model::rotor::dof_index(0, crate::model::rotor::Dof::Z);
        let aug = ModalBasis::of_rotor_with_residuals(&rotor, Some(f[9] * 1.01), &[d, dz]);
        assert_eq!(aug.n_modes(), 12);
        let mm = aug.project(&m.mass);
        assert!((mm - DMatrix::identity(12, 12)).norm() < 1e-8);
        let kk = aug.project(&m.stiffness);
        let off: f64 = (0..12).flat_map(|i| (0..12).map(move |j| (i, j))).filter(|(i, j)| i != j).map(|(i, j)| kk[(i, j)].abs()).sum();
        assert!(off < 1e-6 * kk.norm(), "{off}");
        // Elastic flexibility at d (rigid modes excluded): Σ φ[d]²/ω² over elastic modes.
        let flex = |b: &ModalBasis| -> f64 {
            (0..b.n_modes()).filter(|&j| b.omega2[j] > 1e-6 * b.omega2.max()).map(|j| b.shapes[(d, j)].powi(2) / b.omega2[j]).sum()
        };
        let full = ModalBasis::of_rotor(&rotor, None);
        assert!((flex(&aug) / flex(&full) - 1.0).abs() < 1e-6, "{} vs {}", flex(&aug), flex(&full));
        assert!(flex(&reduced) < 0.999 * flex(&full), "truncation alone is too stiff");
    }
}
