//! Heat conduction on the sleeve's quadrilaterals (eqs. 88–100): element
//! conductance (eq. 97), heat capacity (eq. 98), convection on a bore edge
//! (eqs. 99–100). The text's equations are per unit axial length; here every
//! matrix carries the sleeve's width, so conductances are W/K and loads W.
//!
//! **Eq. (99) as printed has h² where the edge length h belongs**:
//! ∫ β ψᵢ ψⱼ ds over an edge of length h is β h/6 [[2, 1], [1, 2]] (W/(m·K)
//! per unit width, the units of the conduction matrix); β h² would be W/K·m⁻¹·m,
//! off by a length. Eq. (100) has h, consistently.

use super::quad4::{GAUSS_2X2, at, shape_product_integral};

/// An isotropic conductor (k_y = k_z = k), over an axial width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conduction {
    /// Thermal conductivity, W/(m·K).
    pub conductivity: f64,
    /// Density, kg/m³, and specific heat C_T, J/(kg·K).
    pub density: f64,
    pub specific_heat: f64,
    /// Axial width, m.
    pub width: f64,
}

impl Conduction {
    /// Element conductance t k ∫ (H_yᵀH_y + H_zᵀH_z) dΩ, eq. (97), W/K.
    pub fn element_conductance(&self, x: &[[f64; 2]; 4]) -> [[f64; 4]; 4] {
        let mut k = [[0.0; 4]; 4];
        for &(p, w) in &GAUSS_2X2 {
            let v = at(x, p);
            let f = self.width * self.conductivity * w * v.det_j;
            for a in 0..4 {
                for b in 0..4 {
                    k[a][b] += f * (v.dn_dy[a] * v.dn_dy[b] + v.dn_dz[a] * v.dn_dz[b]);
                }
            }
        }
        k
    }

    /// Consistent heat capacity t C_T ρ ∫ NᵀN dΩ, eq. (98), J/K.
    pub fn element_capacity(&self, x: &[[f64; 2]; 4]) -> [[f64; 4]; 4] {
        let f = self.width * self.density * self.specific_heat;
        shape_product_integral(x).map(|row| row.map(|v| f * v))
    }

    /// Convection β on an edge of length h: the conductance t β h/6 [[2, 1], [1, 2]]
    /// (eq. 99 with h, see the module note) and the load t β T∞ h/2 [1, 1] (eq. 100).
    pub fn edge_convection(&self, a: [f64; 2], b: [f64; 2], beta: f64, ambient: f64) -> ([[f64; 2]; 2], [f64; 2]) {
        let h = (b[0] - a[0]).hypot(b[1] - a[1]);
        let g = self.width * beta * h / 6.0;
        ([[2.0 * g, g], [g, 2.0 * g]], [3.0 * g * ambient; 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A uniform temperature conducts nothing; a linear field carries the
    /// flux k ∇T through the element; capacity adds up to ρ c t A.
    #[test]
    fn conduction_element_carries_the_flux_of_a_linear_field() {
        let c = Conduction { conductivity: 47.0, density: 8300.0, specific_heat: 380.0, width: 0.05 };
        let x = [[0.0, 0.0], [0.01, 0.0], [0.01, 0.01], [0.0, 0.01]];
        let k = c.element_conductance(&x);
        for row in &k {
            assert!(row.iter().sum::<f64>().abs() < 1e-12);
        }
        // T = 100 y (K/m): heat leaves through the +y face at k·100·(face area).
        let t: Vec<f64> = x.iter().map(|p| 100.0 * p[0]).collect();
        let q: Vec<f64> = (0..4).map(|a| (0..4).map(|b| k[a][b] * t[b]).sum()).collect();
        let out_face = q[1] + q[2];
        assert!((out_face - 47.0 * 100.0 * 0.01 * 0.05).abs() < 1e-12, "{out_face}");
        let m = c.element_capacity(&x);
        let total: f64 = m.iter().flatten().sum();
        assert!((total - 8300.0 * 380.0 * 0.05 * 1e-4).abs() < 1e-9 * total);
        // Convection: a uniform T exchanges β h t (T − T∞).
        let (h, p) = c.edge_convection([0.0, 0.0], [0.0, 0.02], 20.0, 25.0);
        let net = (h[0][0] + h[0][1]) * 80.0 + (h[1][0] + h[1][1]) * 80.0 - p[0] - p[1];
        assert!((net - 20.0 * 0.02 * 0.05 * (80.0 - 25.0)).abs() < 1e-12, "{net}");
    }
}
