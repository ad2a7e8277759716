//! Isotropic linear-elastic material.

use serde::{Deserialize, Serialize};

/// Elastic constants of an isotropic solid (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, –.
    pub poisson_ratio: f64,
    /// Mass density ρ, kg/m³.
    pub density: f64,
}

impl Material {
    /// Through-hardened bearing/shaft steel (AISI 52100-like).
    pub fn steel() -> Self {
        Self { youngs_modulus: 2.08e11, poisson_ratio: 0.3, density: 7850.0 }
    }

    /// Shear modulus G = E / (2(1+ν)), Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Compliance term 4(1−ν²)/E used by the Palmgren line-contact law, eq. (23), 1/Pa.
    pub fn line_contact_compliance(&self) -> f64 {
        4.0 * (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }
}
