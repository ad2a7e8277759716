//! Timoshenko beam finite element for a spinning shaft (rotary inertia, shear
//! deformation, gyroscopic coupling), the building block of eq. (28).
//!
//! The element uses the interdependent interpolation of Nelson (1980): cubic
//! deflection and quadratic section rotation, coupled through the shear
//! parameter Φ = 12EI/(κGAL²), so the shear strain is constant along the element
//! and there is no shear locking. Matrices are integrated with 4-point Gauss
//! quadrature, which is exact for these polynomial integrands.

use nalgebra::SMatrix;

use crate::model::material::Material;

/// 8×8 element matrix in the local ordering `[y1, z1, θy1, θz1, y2, z2, θy2, θz2]`.
pub type ElementMatrix = SMatrix<f64, 8, 8>;
type Row8 = SMatrix<f64, 1, 8>;

/// A hollow circular shaft segment.
#[derive(Debug, Clone, PartialEq)]
pub struct TimoshenkoElement {
    /// Length L, m.
    pub length: f64,
    /// Outer diameter, m.
    pub outer_diameter: f64,
    /// Inner (bore) diameter, m; 0 for a solid shaft.
    pub inner_diameter: f64,
    /// Shaft material.
    pub material: Material,
    /// Shear coefficient κ; `None` uses Cowper's value for a hollow circle.
    pub shear_coefficient: Option<f64>,
}

/// Mass, stiffness and gyroscopic matrices of one element.
#[derive(Debug, Clone)]
pub struct ElementMatrices {
    /// Consistent mass with rotary inertia, kg (kg·m² on tilts).
    pub mass: ElementMatrix,
    /// Bending plus shear stiffness.
    pub stiffness: ElementMatrix,
    /// Gyroscopic matrix per unit spin speed (skew-symmetric); multiply by Ω.
    pub gyroscopic: ElementMatrix,
}

impl TimoshenkoElement {
    /// Cross-section area A, m².
    pub fn area(&self) -> f64 {
        std::f64::consts::PI / 4.0 * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2))
    }

    /// Diametral second moment of area I, m⁴.
    pub fn second_moment(&self) -> f64 {
        std::f64::consts::PI / 64.0 * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4))
    }

    /// Mass of the element, kg.
    pub fn mass(&self) -> f64 {
        self.material.density * self.area() * self.length
    }

    /// Polar mass moment of inertia about the spin axis, kg·m².
    pub fn polar_inertia(&self) -> f64 {
        self.material.density * 2.0 * self.second_moment() * self.length
    }

    /// Shear coefficient κ: Cowper (1966) for a hollow circular section unless given.
    pub fn kappa(&self) -> f64 {
        if let Some(k) = self.shear_coefficient {
            return k;
        }
        let nu = self.material.poisson_ratio;
        let m = self.inner_diameter / self.outer_diameter;
        let m2 = m * m;
        6.0 * (1.0 + nu) * (1.0 + m2).powi(2)
            / ((7.0 + 6.0 * nu) * (1.0 + m2).powi(2) + (20.0 + 12.0 * nu) * m2)
    }

    /// Shear parameter Φ = 12EI/(κGAL²); Φ → 0 is the Euler–Bernoulli limit.
    pub fn shear_parameter(&self) -> f64 {
        12.0 * self.material.youngs_modulus * self.second_moment()
            / (self.kappa() * self.material.shear_modulus() * self.area() * self.length.powi(2))
    }

    /// Element matrices by Gauss quadrature of the Timoshenko shape functions.
    pub fn matrices(&self) -> ElementMatrices {
        let l = self.length;
        let phi = self.shear_parameter();
        let rho = self.material.density;
        let (a, i) = (self.area(), self.second_moment());
        let ei = self.material.youngs_modulus * i;
        let kga = self.kappa() * self.material.shear_modulus() * a;

        let mut mass = ElementMatrix::zeros();
        let mut stiffness = ElementMatrix::zeros();
        let mut gyroscopic = ElementMatrix::zeros();
        for (xi, w) in GAUSS_4 {
            let s = ShapeRows::at(xi, l, phi);
            let dx = w * l;
            mass += (s.ty.transpose() * s.ty + s.tz.transpose() * s.tz) * (rho * a * dx)
                + (s.ry.transpose() * s.ry + s.rz.transpose() * s.rz) * (rho * i * dx);
            let gamma_y = s.dty - s.rz;
            let gamma_z = s.dtz + s.ry;
            stiffness += (s.dry.transpose() * s.dry + s.drz.transpose() * s.drz) * (ei * dx)
                + (gamma_y.transpose() * gamma_y + gamma_z.transpose() * gamma_z) * (kga * dx);
            gyroscopic += (s.ry.transpose() * s.rz - s.rz.transpose() * s.ry) * (2.0 * rho * i * dx);
        }
        ElementMatrices { mass, stiffness, gyroscopic }
    }
}

/// Gauss–Legendre points and weights on [0, 1].
const GAUSS_4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_87, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// Interpolation rows at one point: translations `ty, tz`, tilts `ry, rz`
/// and their x-derivatives, each as a 1×8 row over the element DOFs.
struct ShapeRows {
    ty: Row8,
    tz: Row8,
    ry: Row8,
    rz: Row8,
    dty: Row8,
    dtz: Row8,
    dry: Row8,
    drz: Row8,
}

impl ShapeRows {
    fn at(xi: f64, l: f64, phi: f64) -> Self {
        let d = 1.0 + phi;
        let (x2, x3) = (xi * xi, xi * xi * xi);
        // Deflection w(ξ) and section slope φ(ξ) in one bending plane, DOFs [w1, φ1, w2, φ2].
        let nw = [
            (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi)) / d,
            l * (xi - 2.0 * x2 + x3 + phi * (xi - x2) / 2.0) / d,
            (3.0 * x2 - 2.0 * x3 + phi * xi) / d,
            l * (-x2 + x3 - phi * (xi - x2) / 2.0) / d,
        ];
        let dnw = [
            (-6.0 * xi + 6.0 * x2 - phi) / (d * l),
            (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - 2.0 * xi) / 2.0) / d,
            (6.0 * xi - 6.0 * x2 + phi) / (d * l),
            (-2.0 * xi + 3.0 * x2 - phi * (1.0 - 2.0 * xi) / 2.0) / d,
        ];
        let nphi = [
            6.0 * (x2 - xi) / (l * d),
            (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - xi)) / d,
            6.0 * (xi - x2) / (l * d),
            (-2.0 * xi + 3.0 * x2 + phi * xi) / d,
        ];
        let dnphi = [
            6.0 * (2.0 * xi - 1.0) / (l * l * d),
            (-4.0 + 6.0 * xi - phi) / (l * d),
            6.0 * (1.0 - 2.0 * xi) / (l * l * d),
            (-2.0 + 6.0 * xi + phi) / (l * d),
        ];
        // x–y plane: w = y, slope φ = θz.  x–z plane: w = z, slope φ = −θy.
        let plane_xy = |n: &[f64; 4]| Row8::from_row_slice(&[n[0], 0.0, 0.0, n[1], n[2], 0.0, 0.0, n[3]]);
        let plane_xz = |n: &[f64; 4]| Row8::from_row_slice(&[0.0, n[0], -n[1], 0.0, 0.0, n[2], -n[3], 0.0]);
        Self {
            ty: plane_xy(&nw),
            tz: plane_xz(&nw),
            rz: plane_xy(&nphi),
            ry: -plane_xz(&nphi),
            dty: plane_xy(&dnw),
            dtz: plane_xz(&dnw),
            drz: plane_xy(&dnphi),
            dry: -plane_xz(&dnphi),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element(l: f64, od: f64) -> TimoshenkoElement {
        TimoshenkoElement {
            length: l,
            outer_diameter: od,
            inner_diameter: 0.0,
            material: Material::steel(),
            shear_coefficient: None,
        }
    }

    /// Closed-form Timoshenko stiffness in one plane (Przemieniecki), DOFs [w1, φ1, w2, φ2].
    fn plane_stiffness(e: &TimoshenkoElement) -> [[f64; 4]; 4] {
        let (l, p) = (e.length, e.shear_parameter());
        let c = e.material.youngs_modulus * e.second_moment() / (l.powi(3) * (1.0 + p));
        [
            [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
            [6.0 * l * c, (4.0 + p) * l * l * c, -6.0 * l * c, (2.0 - p) * l * l * c],
            [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
            [6.0 * l * c, (2.0 - p) * l * l * c, -6.0 * l * c, (4.0 + p) * l * l * c],
        ]
    }

    #[test]
    fn stiffness_matches_closed_form_in_both_planes() {
        let e = element(0.05, 0.1); // thick: Φ is far from zero
        assert!(e.shear_parameter() > 0.1);
        let k = e.matrices().stiffness;
        let kc = plane_stiffness(&e);
        let xy = [0, 3, 4, 7];
        let xz = [1, 2, 5, 6];
        let sign_xz = [1.0, -1.0, 1.0, -1.0];
        for a in 0..4 {
            for b in 0..4 {
                let tol = 1e-9 * kc[0][0].abs().max(kc[1][1].abs());
                assert!((k[(xy[a], xy[b])] - kc[a][b]).abs() < tol, "xy {a}{b}");
                let kz = k[(xz[a], xz[b])] * sign_xz[a] * sign_xz[b];
                assert!((kz - kc[a][b]).abs() < tol, "xz {a}{b}");
            }
        }
    }

    #[test]
    fn mass_sums_to_element_mass_and_gyro_is_skew() {
        let e = element(0.1, 0.08);
        let m = e.matrices();
        // A rigid translation in y: total kinetic mass equals ρAL.
        let mut u = SMatrix::<f64, 8, 1>::zeros();
        u[0] = 1.0;
        u[4] = 1.0;
        let mt = (u.transpose() * m.mass * u)[(0, 0)];
        assert!((mt - e.mass()).abs() < 1e-12 * e.mass());
        assert!((m.gyroscopic + m.gyroscopic.transpose()).norm() < 1e-15);
        assert!((m.mass - m.mass.transpose()).norm() < 1e-15);
        // Rigid tilts (θy = 1 with z = −x; θz = 1 with y = x): the gyroscopic
        // coupling of the two sums to the polar inertia of the segment.
        let l = e.length;
        let ty = SMatrix::<f64, 8, 1>::from_row_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, -l, 1.0, 0.0]);
        let tz = SMatrix::<f64, 8, 1>::from_row_slice(&[0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0]);
        let ip = (ty.transpose() * m.gyroscopic * tz)[(0, 0)];
        assert!((ip - e.polar_inertia()).abs() < 1e-12);
    }

    #[test]
    fn rigid_body_motions_are_strain_free() {
        let e = element(0.2, 0.05);
        let k = e.matrices().stiffness;
        let l = e.length;
        // Translation and rigid tilt in the x–y plane (y = x·θ, θz = θ) and x–z plane (z = x·a, θy = −a).
        let modes = [
            [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0, 0.0, 0.0, l, -1.0, 0.0],
        ];
        for mode in modes {
            let u = SMatrix::<f64, 8, 1>::from_row_slice(&mode);
            assert!((k * u).norm() < 1e-6 * k.norm() * 1e-6, "{:?}", k * u);
        }
    }
}
