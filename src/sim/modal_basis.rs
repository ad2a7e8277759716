//! Modal reduction of the free–free rotor.
//!
//! The rotor is written in mass-normalised modal coordinates η, `X = Φ η`,
//! with `Φᵀ M Φ = I` and `Φᵀ K Φ = Λ = diag(ω_j²)`. Keeping every mode is the
//! full model; keeping the modes below a cut-off removes the highest beam
//! modes that would otherwise set the explicit integrator's step. Rigid-body
//! modes (ω = 0) are always kept: the rotor must be free to fall.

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
        Self::from_matrices(&m.mass, &m.stiffness, cutoff_hz)
    }

    /// Generalised eigenproblem `K φ = ω² M φ` through the Cholesky factor of M.
    pub fn from_matrices(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>, cutoff_hz: Option<f64>) -> Self {
        let n = mass.nrows();
        let chol = mass.clone().cholesky().expect("rotor mass matrix must be positive definite");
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
        Self { shapes, omega2, n_dof: n }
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
    }
}
