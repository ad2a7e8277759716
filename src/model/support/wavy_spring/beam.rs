//! The 2-D Euler beam element of the wavy spring (eqs. 57–59).
//!
//! Local degrees of freedom per node: axial displacement, transverse
//! displacement, rotation. Bending carries the plate factor 1/(1 − ν²) of
//! eq. (57): the strip is wide (16 mm) against its thickness (0.5 mm), so it
//! bends as a plate in cylindrical bending. The mass is the consistent mass
//! of the same element (axial: linear, transverse: cubic Hermite).

use nalgebra::{Matrix6, SMatrix};

/// Material and cross-section of the strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSection {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Thickness t, m.
    pub thickness: f64,
    /// Width b (axial length of the bearing it wraps), m.
    pub width: f64,
}

impl StripSection {
    /// Cross-section area A = b t, m².
    pub fn area(&self) -> f64 {
        self.width * self.thickness
    }
    /// Bending inertia I = b t³/12, m⁴.
    pub fn inertia(&self) -> f64 {
        self.width * self.thickness.powi(3) / 12.0
    }
    /// Bending rigidity with the plate factor, E I/(1 − ν²), N·m².
    pub fn bending_rigidity(&self) -> f64 {
        self.youngs_modulus * self.inertia() / (1.0 - self.poisson_ratio * self.poisson_ratio)
    }
}

/// One element between two nodes in the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamElement {
    pub length: f64,
    /// Angle of the axis from node a to node b against the global x axis, rad.
    pub angle: f64,
}

impl BeamElement {
    pub fn between(a: [f64; 2], b: [f64; 2]) -> Self {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        Self { length: dx.hypot(dy), angle: dy.atan2(dx) }
    }

    /// Stiffness in local coordinates, eq. (57).
    pub fn local_stiffness(&self, s: &StripSection) -> Matrix6<f64> {
        let l = self.length;
        let ea = s.youngs_modulus * s.area() / l;
        let ei = s.bending_rigidity();
        let (k1, k2, k3, k4) = (12.0 * ei / l.powi(3), 6.0 * ei / l.powi(2), 4.0 * ei / l, 2.0 * ei / l);
        Matrix6::from_row_slice(&[
            ea, 0.0, 0.0, -ea, 0.0, 0.0, //
            0.0, k1, k2, 0.0, -k1, k2, //
            0.0, k2, k3, 0.0, -k2, k4, //
            -ea, 0.0, 0.0, ea, 0.0, 0.0, //
            0.0, -k1, -k2, 0.0, k1, -k2, //
            0.0, k2, k4, 0.0, -k2, k3,
        ])
    }

    /// Consistent mass in local coordinates.
    pub fn local_mass(&self, s: &StripSection) -> Matrix6<f64> {
        let l = self.length;
        let m = s.density * s.area() * l;
        let (a, b) = (m / 3.0, m / 6.0);
        let c = m / 420.0;
        Matrix6::from_row_slice(&[
            a, 0.0, 0.0, b, 0.0, 0.0, //
            0.0, 156.0 * c, 22.0 * l * c, 0.0, 54.0 * c, -13.0 * l * c, //
            0.0, 22.0 * l * c, 4.0 * l * l * c, 0.0, 13.0 * l * c, -3.0 * l * l * c, //
            b, 0.0, 0.0, a, 0.0, 0.0, //
            0.0, 54.0 * c, 13.0 * l * c, 0.0, 156.0 * c, -22.0 * l * c, //
            0.0, -13.0 * l * c, -3.0 * l * l * c, 0.0, -22.0 * l * c, 4.0 * l * l * c,
        ])
    }

    /// The rotation C of eq. (59) from global (x, y, θ) per node to local
    /// (axial, transverse, θ). Eq. (59) writes the same rotation with the
    /// angle measured from the other global axis (its sin/cos swapped).
    pub fn rotation(&self) -> Matrix6<f64> {
        let (s, c) = self.angle.sin_cos();
        let mut t = SMatrix::<f64, 6, 6>::zeros();
        for n in 0..2 {
            let o = 3 * n;
            t[(o, o)] = c;
            t[(o, o + 1)] = s;
            t[(o + 1, o)] = -s;
            t[(o + 1, o + 1)] = c;
            t[(o + 2, o + 2)] = 1.0;
        }
        t
    }

    /// Global stiffness `Cᵀ K C`, eq. (58).
    pub fn global_stiffness(&self, s: &StripSection) -> Matrix6<f64> {
        let c = self.rotation();
        c.transpose() * self.local_stiffness(s) * c
    }

    /// Global consistent mass `Cᵀ M C`.
    pub fn global_mass(&self, s: &StripSection) -> Matrix6<f64> {
        let c = self.rotation();
        c.transpose() * self.local_mass(s) * c
    }
}
