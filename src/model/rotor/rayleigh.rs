//! Proportional (Rayleigh) damping of the shaft, eqs. (86)–(87), applied to
//! the **elastic** deformation only.
//!
//! `C = α_M M + α_K K` taken literally also damps the rigid-body motion of the
//! free (dropped) rotor: α_M M resists the rotor's lateral velocity as a
//! dashpot to ground (α_M m ≈ 120 N·s/m on the reference rotor), which no
//! structural mechanism does. So the mass term acts on the elastic subspace:
//! in free–free modal coordinates each elastic mode gets `α_M + α_K ω_j²` and
//! each rigid-body mode (ω_j < [`RIGID_BODY_LIMIT_HZ`]) none; in physical
//! coordinates `C = α_M (M − M Φ_r Φ_rᵀ M) + α_K K` with Φ_r the mass-normalised
//! rigid-body modes (K Φ_r = 0, so α_K K never touched them).

use nalgebra::{DMatrix, SymmetricEigen};

/// Free–free modes below this frequency are rigid-body modes, Hz (the first
/// elastic mode of any rotor catcher models is hundreds of Hz).
pub const RIGID_BODY_LIMIT_HZ: f64 = 1.0;

/// `C = α_M M + α_K K`, eq. (86).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RayleighDamping {
    /// Mass-proportional coefficient α_M, 1/s.
    pub alpha_m: f64,
    /// Stiffness-proportional coefficient α_K, s.
    pub alpha_k: f64,
}

impl RayleighDamping {
    /// Coefficients that give damping ratios ζ1 at ω1 and ζ2 at ω2 (rad/s), eq. (87):
    /// `[α_M, α_K]ᵀ = [[1, ω1²], [1, ω2²]]⁻¹ [2ω1ζ1, 2ω2ζ2]ᵀ`.
    pub fn from_two_frequencies(omega1: f64, zeta1: f64, omega2: f64, zeta2: f64) -> Self {
        let det = omega2 * omega2 - omega1 * omega1;
        let r1 = 2.0 * omega1 * zeta1;
        let r2 = 2.0 * omega2 * zeta2;
        Self {
            alpha_m: (omega2 * omega2 * r1 - omega1 * omega1 * r2) / det,
            alpha_k: (r2 - r1) / det,
        }
    }

    /// Modal damping ratio of a mode at ω (rad/s): ζ = α_M/(2ω) + α_K ω/2.
    pub fn ratio_at(&self, omega: f64) -> f64 {
        self.alpha_m / (2.0 * omega) + self.alpha_k * omega / 2.0
    }

    /// Damping `2ζω` of a mass-normalised free–free mode with ω² = `omega2`,
    /// 1/s: `α_M + α_K ω²` for an elastic mode, 0 for a rigid-body mode.
    pub fn modal(&self, omega2: f64) -> f64 {
        if is_rigid_body(omega2) { 0.0 } else { self.alpha_m + self.alpha_k * omega2 }
    }

    /// Physical damping matrix of the elastic deformation,
    /// `α_M (M − M Φ_r Φ_rᵀ M) + α_K K`, for free–free `mass` and `stiffness`.
    pub fn elastic_matrix(&self, mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> DMatrix<f64> {
        let mut c = mass * self.alpha_m + stiffness * self.alpha_k;
        if self.alpha_m == 0.0 {
            return c;
        }
        let chol = mass.clone().cholesky().expect("rotor mass matrix must be positive definite");
        let l_inv = chol.l().try_inverse().expect("Cholesky factor is invertible");
        let a = &l_inv * stiffness * l_inv.transpose();
        let eig = SymmetricEigen::new((&a + a.transpose()) * 0.5);
        for (i, &w2) in eig.eigenvalues.iter().enumerate() {
            if is_rigid_body(w2) {
                let m_phi = mass * (l_inv.transpose() * eig.eigenvectors.column(i));
                c -= (&m_phi * m_phi.transpose()) * self.alpha_m;
            }
        }
        c
    }
}

/// Whether a free–free mode with ω² = `omega2` (rad²/s²) is a rigid-body mode.
pub fn is_rigid_body(omega2: f64) -> bool {
    omega2 < (2.0 * std::f64::consts::PI * RIGID_BODY_LIMIT_HZ).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_frequency_fit_reproduces_both_ratios() {
        let d = RayleighDamping::from_two_frequencies(100.0, 0.01, 5000.0, 0.02);
        assert!((d.ratio_at(100.0) - 0.01).abs() < 1e-12);
        assert!((d.ratio_at(5000.0) - 0.02).abs() < 1e-12);
        assert!(d.alpha_m > 0.0 && d.alpha_k > 0.0);
    }

    #[test]
    fn elastic_damping_leaves_rigid_body_motion_free_and_damps_each_elastic_mode_as_eq_86() {
        use crate::model::material::Material;
        use crate::model::rotor::{Rotor, TimoshenkoElement};
        let e = TimoshenkoElement { length: 0.1, outer_diameter: 0.1, inner_diameter: 0.0, material: Material::steel(), shear_coefficient: None };
        let rotor = Rotor { elements: vec![e; 8], disks: vec![], damping: RayleighDamping::default(), supports: vec![] };
        let m = rotor.matrices();
        let d = RayleighDamping::from_two_frequencies(2.0 * std::f64::consts::PI * 100.0, 0.01, 2.0 * std::f64::consts::PI * 2000.0, 0.01);
        let c = d.elastic_matrix(&m.mass, &m.stiffness);
        // A rigid translation and a rigid tilt feel no damping force.
        let n = rotor.n_dof();
        let translate = nalgebra::DVector::from_fn(n, |i, _| if i % 4 == 0 { 1.0 } else { 0.0 });
        let full = &m.mass * d.alpha_m + &m.stiffness * d.alpha_k;
        assert!((&full * &translate).norm() > 1.0, "the literal Rayleigh matrix damps translation");
        assert!((&c * &translate).norm() < 1e-9 * (&full * &translate).norm(), "{}", (&c * &translate).norm());
        // The lowest elastic mode keeps α_M + α_K ω² (eq. 86).
        let basis = crate::sim::ModalBasis::of_rotor(&rotor, None);
        let j = (0..basis.n_modes()).find(|&j| !is_rigid_body(basis.omega2[j])).unwrap();
        let phi = basis.shapes.column(j);
        let modal = (phi.transpose() * &c * phi)[(0, 0)];
        assert!((modal / d.modal(basis.omega2[j]) - 1.0).abs() < 1e-8, "{modal} vs {}", d.modal(basis.omega2[j]));
        assert_eq!(d.modal(0.0), 0.0);
    }
}
