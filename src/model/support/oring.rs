//! Elastomer O-ring support (chapter V, eq. 78): the rings' complex stiffness
//! as a state-space relaxation model, isotropic in the radial plane.
//!
//! Per direction: `F = −n (D u + Σ_j r_j z_j)`, `ż_j = −p_j z_j + u`, where
//! `K(s) = D + Σ r_j/(s + p_j)` is one ring's fitted stiffness and n the number
//! of rings. Two states per relaxation term per direction.

use super::{SupportLaw, SupportReaction};

/// O-rings between the outer-race cartridge and the housing.
#[derive(Debug, Clone, PartialEq)]
pub struct OringMount {
    /// Relaxation rates p_j, rad/s.
    pub rates: Vec<f64>,
    /// Residues r_j (≤ 0), N/(m·s).
    pub residues: Vec<f64>,
    /// Direct term D = K(∞), N/m.
    pub direct: f64,
    /// Number of rings acting in parallel.
    pub n_rings: f64,
}

impl SupportLaw for OringMount {
    fn n_states(&self) -> usize {
        2 * self.rates.len()
    }
    fn initial_state(&self, x: &mut [f64]) {
        x.fill(0.0);
    }
    fn state_scales(&self, scale: &mut [f64]) {
        for (j, p) in self.rates.iter().enumerate() {
            scale[2 * j] = 1e-5 / p;
            scale[2 * j + 1] = 1e-5 / p;
        }
    }
    #[inline]
    fn evaluate(&self, u: [f64; 2], _v: [f64; 2], x: &[f64], dx: &mut [f64]) -> SupportReaction {
        let mut f = [self.direct * u[0], self.direct * u[1]];
        for (j, (p, r)) in self.rates.iter().zip(&self.residues).enumerate() {
            f[0] += r * x[2 * j];
            f[1] += r * x[2 * j + 1];
            dx[2 * j] = -p * x[2 * j] + u[0];
            dx[2 * j + 1] = -p * x[2 * j + 1] + u[1];
        }
        SupportReaction::force([-self.n_rings * f[0], -self.n_rings * f[1]])
    }
    fn potential_energy(&self, u: [f64; 2], _x: &[f64]) -> f64 {
        // The relaxation states dissipate; this is the instantaneous spring energy only.
        0.5 * self.n_rings * self.direct * (u[0] * u[0] + u[1] * u[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic response of the state-space law equals the transfer function.
    #[test]
    fn steady_harmonic_force_matches_k_of_i_omega() {
        let m = OringMount { rates: vec![100.0, 3000.0], residues: vec![-1e8, -3e9], direct: 3e6, n_rings: 2.0 };
        let omega = 800.0;
        // z_j = u/(iω + p_j) for u = e^{iωt}: force F = −n (D + Σ r/(iω + p)) u.
        let k = nalgebra::Complex::new(m.direct, 0.0)
            + m.rates.iter().zip(&m.residues).map(|(p, r)| r / nalgebra::Complex::new(*p, omega)).sum::<nalgebra::Complex<f64>>();
        // Integrate u = cos ωt with small steps and compare the force after the transient.
        let (dt, n) = (1e-6, 200_000);
        let mut x = vec![0.0; 4];
        let mut dx = vec![0.0; 4];
        let mut f_last = 0.0;
        for i in 0..n {
            let t = i as f64 * dt;
            let u = [(omega * t).cos(), 0.0];
            let f = m.evaluate(u, [0.0, 0.0], &x, &mut dx).force;
            for s in 0..4 {
                x[s] += dt * dx[s];
            }
            f_last = f[0];
        }
        let t = (n - 1) as f64 * dt;
        let expected = -m.n_rings * (k * nalgebra::Complex::from_polar(1.0, omega * t)).re;
        assert!((f_last - expected).abs() < 2e-3 * k.norm() * m.n_rings, "{f_last} vs {expected}");
    }
}
