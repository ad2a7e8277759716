//! Plane-strain elasticity of the sleeve's 4-node quadrilaterals: the material
//! matrix (eq. 81), the element stiffness and consistent mass by 2 × 2 Gauss
//! quadrature (eqs. 84–85), and the nodal load of a thermal expansion
//! (eqs. 101–105).
//!
//! Element dofs are `[y₁, z₁, y₂, z₂, y₃, z₃, y₄, z₄]`.

use super::quad4::{GAUSS_2X2, at, shape_product_integral};

/// An isotropic elastic material in plane strain, over an axial width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneStrain {
    /// Young's modulus, Pa.
    pub e: f64,
    pub nu: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Axial width of the sleeve t̂ᵉ, m.
    pub width: f64,
}

impl PlaneStrain {
    /// E/((1+ν)(1−2ν)) [[1−ν, ν, 0], [ν, 1−ν, 0], [0, 0, (1−2ν)/2]], eq. (81),
    /// acting on engineering shear strain γ = 2ε₁₂.
    pub fn material(&self) -> [[f64; 3]; 3] {
        let (e, nu) = (self.e, self.nu);
        let f = e / ((1.0 + nu) * (1.0 - 2.0 * nu));
        [[f * (1.0 - nu), f * nu, 0.0], [f * nu, f * (1.0 - nu), 0.0], [0.0, 0.0, f * (1.0 - 2.0 * nu) / 2.0]]
    }

    /// Element stiffness, eq. (84).
    pub fn element_stiffness(&self, x: &[[f64; 2]; 4]) -> [[f64; 8]; 8] {
        let d = self.material();
        let mut k = [[0.0; 8]; 8];
        for &(p, w) in &GAUSS_2X2 {
            let v = at(x, p);
            let b = strain_displacement(&v.dn_dy, &v.dn_dz);
            // Bᵀ D B, 3 × 8.
            let mut db = [[0.0; 8]; 3];
            for i in 0..3 {
                for c in 0..8 {
                    db[i][c] = (0..3).map(|m| d[i][m] * b[m][c]).sum();
                }
            }
            let f = self.width * w * v.det_j;
            for r in 0..8 {
                for c in 0..8 {
                    k[r][c] += f * (0..3).map(|m| b[m][r] * db[m][c]).sum::<f64>();
                }
            }
        }
        k
    }

    /// Consistent element mass, eq. (85).
    pub fn element_mass(&self, x: &[[f64; 2]; 4]) -> [[f64; 8]; 8] {
        let nn = shape_product_integral(x);
        let f = self.density * self.width;
        let mut m = [[0.0; 8]; 8];
        for a in 0..4 {
            for b in 0..4 {
                m[2 * a][2 * b] = f * nn[a][b];
                m[2 * a + 1][2 * b + 1] = f * nn[a][b];
            }
        }
        m
    }

    /// Nodal forces of a free thermal expansion α ΔT (ΔT at the element's
    /// nodes, interpolated), eqs. (101)–(105): F = t̂ ∫ Bᵀ D ε₀ dΩ with the
    /// plane-strain thermal strain ε₀ = (1+ν) α ΔT [1, 1, 0], so
    /// D ε₀ = E α ΔT/(1−2ν) [1, 1, 0]. (Eq. 101 prints the initial stress
    /// σ₀ = −D ε₀; the load that expands the ring is −∫ Bᵀ σ₀.)
    pub fn element_thermal_load(&self, x: &[[f64; 2]; 4], alpha: f64, delta_t: &[f64; 4]) -> [f64; 8] {
        let mut f = [0.0; 8];
        for &(p, w) in &GAUSS_2X2 {
            let v = at(x, p);
            let dt: f64 = (0..4).map(|k| v.n[k] * delta_t[k]).sum();
            let s = self.e * alpha * dt / (1.0 - 2.0 * self.nu);
            let b = strain_displacement(&v.dn_dy, &v.dn_dz);
            let g = self.width * w * v.det_j;
            for c in 0..8 {
                f[c] += g * s * (b[0][c] + b[1][c]);
            }
        }
        f
    }
}

impl PlaneStrain {
    /// Stresses at the element's centre `[σ_yy, σ_zz, τ_yz, σ_axial]`, Pa, for
    /// element displacements `u` and nodal temperature rises `delta_t`:
    /// σ = D (B u − ε₀) (eq. 81 with the thermal strain of eqs. 101–102), and
    /// the axial stress of plane strain, σ_axial = ν(σ_yy + σ_zz) − E α ΔT.
    pub fn centre_stress(&self, x: &[[f64; 2]; 4], u: &[f64; 8], alpha: f64, delta_t: &[f64; 4]) -> [f64; 4] {
        let v = at(x, [0.0, 0.0]);
        let b = strain_displacement(&v.dn_dy, &v.dn_dz);
        let dt: f64 = (0..4).map(|k| v.n[k] * delta_t[k]).sum();
        let thermal = (1.0 + self.nu) * alpha * dt;
        let mut eps = [0.0; 3];
        for i in 0..3 {
            eps[i] = (0..8).map(|c| b[i][c] * u[c]).sum();
        }
        eps[0] -= thermal;
        eps[1] -= thermal;
        let d = self.material();
        let s: [f64; 3] = std::array::from_fn(|i| (0..3).map(|m| d[i][m] * eps[m]).sum());
        [s[0], s[1], s[2], self.nu * (s[0] + s[1]) - self.e * alpha * dt]
    }
}

/// Von Mises equivalent stress of `[σ_yy, σ_zz, τ_yz, σ_axial]`, Pa.
pub fn von_mises(s: &[f64; 4]) -> f64 {
    let [a, b, t, c] = *s;
    (0.5 * ((a - b).powi(2) + (b - c).powi(2) + (c - a).powi(2)) + 3.0 * t * t).sqrt()
}

/// B with ε = [ε_yy, ε_zz, γ_yz] = B u.
fn strain_displacement(dn_dy: &[f64; 4], dn_dz: &[f64; 4]) -> [[f64; 8]; 3] {
    let mut b = [[0.0; 8]; 3];
    for k in 0..4 {
        b[0][2 * k] = dn_dy[k];
        b[1][2 * k + 1] = dn_dz[k];
        b[2][2 * k] = dn_dz[k];
        b[2][2 * k + 1] = dn_dy[k];
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    const BRONZE: PlaneStrain = PlaneStrain { e: 110e9, nu: 0.33, density: 8300.0, width: 0.05 };

    /// The element stiffness is symmetric, has exactly the three rigid-body
    /// modes as its null space (two translations, one rotation), and its mass
    /// adds up to ρ t A per direction.
    #[test]
    fn element_matrices_have_the_rigid_body_modes_and_the_mass() {
        let x = [[0.0, 0.0], [0.02, 0.001], [0.021, 0.018], [-0.002, 0.015]];
        let k = BRONZE.element_stiffness(&x);
        for r in 0..8 {
            for c in 0..8 {
                assert!((k[r][c] - k[c][r]).abs() <= 1e-9 * k[r][r].abs());
            }
        }
        let rigid = [
            [1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0],
            {
                let mut u = [0.0; 8];
                for n in 0..4 {
                    u[2 * n] = -x[n][1];
                    u[2 * n + 1] = x[n][0];
                }
                u
            },
        ];
        let scale = k.iter().map(|r| r.iter().map(|v| v.abs()).fold(0.0, f64::max)).fold(0.0, f64::max);
        for u in &rigid {
            for r in 0..8 {
                let f: f64 = (0..8).map(|c| k[r][c] * u[c]).sum();
                assert!(f.abs() < 1e-9 * scale, "a rigid-body motion loads the element: {f}");
            }
        }
        // A stretch is resisted: positive strain energy.
        let stretch: [f64; 8] = [0.0, 0.0, 1e-6, 0.0, 1e-6, 0.0, 0.0, 0.0];
        let energy: f64 = (0..8).map(|r| (0..8).map(|c| stretch[r] * k[r][c] * stretch[c]).sum::<f64>()).sum();
        assert!(energy > 0.0);
        let m = BRONZE.element_mass(&x);
        let total: f64 = (0..8).step_by(2).map(|r| (0..8).step_by(2).map(|c| m[r][c]).sum::<f64>()).sum();
        let area = 0.5 * (0..4).map(|k| x[k][0] * x[(k + 1) % 4][1] - x[(k + 1) % 4][0] * x[k][1]).sum::<f64>();
        assert!((total - BRONZE.density * BRONZE.width * area).abs() < 1e-12 * total);
    }
}
