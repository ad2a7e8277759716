//! Linear spring–damper mount of the race (housing fit, squirrel cage, load
//! cells): stiffness per direction, so a mount may be anisotropic (the test
//! rig's load cells, Table 17: 5e8 N/m horizontal, 1.75e9 N/m vertical).

use super::{SupportLaw, SupportReaction};

/// `F = −K u − c u̇` with K = diag(k_y, k_z): y horizontal, z vertical (gravity along −z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMount {
    /// Stiffness [horizontal k_y, vertical k_z], N/m.
    pub stiffness: [f64; 2],
    /// Radial damping c, N·s/m.
    pub damping: f64,
}

impl LinearMount {
    /// The same stiffness in every radial direction.
    pub fn isotropic(stiffness: f64, damping: f64) -> Self {
        Self { stiffness: [stiffness; 2], damping }
    }
}

impl SupportLaw for LinearMount {
    fn evaluate(&self, u: [f64; 2], v: [f64; 2], _x: &[f64], _dx: &mut [f64]) -> SupportReaction {
        SupportReaction::force([
            -self.stiffness[0] * u[0] - self.damping * v[0],
            -self.stiffness[1] * u[1] - self.damping * v[1],
        ])
    }
    fn stiffness_jacobian(&self, _u: [f64; 2], _v: [f64; 2], _x: &[f64]) -> Option<[[f64; 2]; 2]> {
        Some([[-self.stiffness[0], 0.0], [0.0, -self.stiffness[1]]])
    }
    fn damping_jacobian(&self, _u: [f64; 2], _v: [f64; 2], _x: &[f64]) -> Option<[[f64; 2]; 2]> {
        Some([[-self.damping, 0.0], [0.0, -self.damping]])
    }
    fn potential_energy(&self, u: [f64; 2], _x: &[f64]) -> f64 {
        0.5 * (self.stiffness[0] * u[0] * u[0] + self.stiffness[1] * u[1] * u[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each direction has its own spring, and the force is the gradient of the energy.
    #[test]
    fn an_anisotropic_mount_pushes_back_per_direction() {
        let m = LinearMount { stiffness: [5e8, 1.75e9], damping: 3500.0 };
        let r = m.evaluate([1e-6, 2e-6], [0.0, 0.0], &[], &mut []);
        assert_eq!(r.force, [-500.0, -3500.0]);
        let h = 1e-9;
        for k in 0..2 {
            let mut up = [1e-6, 2e-6];
            up[k] += h;
            let grad = (m.potential_energy(up, &[]) - m.potential_energy([1e-6, 2e-6], &[])) / h;
            assert!((grad + r.force[k]).abs() < 1e-3 * r.force[k].abs(), "direction {k}: {grad} vs {}", r.force[k]);
        }
        let d = m.evaluate([0.0, 0.0], [0.1, -0.2], &[], &mut []);
        assert_eq!(d.force, [-350.0, 700.0]);
    }

    /// The Jacobians handed to a linearly implicit integrator are the force's
    /// derivatives (finite differences of `evaluate`).
    #[test]
    fn the_stiff_jacobians_are_the_forces_derivatives() {
        let m = LinearMount { stiffness: [5e8, 1.75e9], damping: 3500.0 };
        let (u, v) = ([1e-6, -2e-6], [0.03, 0.01]);
        let k = m.stiffness_jacobian(u, v, &[]).unwrap();
        let c = m.damping_jacobian(u, v, &[]).unwrap();
        let f = |u: [f64; 2], v: [f64; 2]| m.evaluate(u, v, &[], &mut []).force;
        for j in 0..2 {
            let (mut up, mut vp) = (u, v);
            up[j] += 1e-9;
            vp[j] += 1e-4;
            for i in 0..2 {
                let dk = (f(up, v)[i] - f(u, v)[i]) / 1e-9;
                let dc = (f(u, vp)[i] - f(u, v)[i]) / 1e-4;
                assert!((dk - k[i][j]).abs() <= 1e-6 * m.stiffness[1], "∂F{i}/∂u{j}: {dk} vs {}", k[i][j]);
                assert!((dc - c[i][j]).abs() <= 1e-6 * m.damping, "∂F{i}/∂v{j}: {dc} vs {}", c[i][j]);
            }
        }
    }
}
