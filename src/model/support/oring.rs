//! Elastomer O-ring support (chapter V, eq. 78): the rings' complex stiffness
//! as a state-space relaxation model, isotropic in the radial plane.
//!
//! Per direction: `F = −n (D u + Σ_j r_j z_j)`, `ż_j = −p_j z_j + u`, where
//! `K(s) = D + Σ r_j/(s + p_j)` is one ring's fitted stiffness and n the number
//! of rings. Two states per relaxation term per direction.
//!
//! Each term is a Maxwell element: a spring k_j = −r_j/p_j in series with a
//! dashpot k_j/p_j whose displacement is w_j = p_j z_j (then
//! ẇ_j = p_j (u − w_j), the dashpot law), beside the static spring
//! k₀ = D − Σ k_j. The stored energy is that of the springs.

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
    /// `n [½ k₀ |u|² + Σ ½ k_j |u − p_j z_j|²]`: the static spring and the
    /// Maxwell springs; the dashpots store nothing.
    fn potential_energy(&self, u: [f64; 2], x: &[f64]) -> f64 {
        let mut static_stiffness = self.direct;
        let mut maxwell = 0.0;
        for (j, (p, r)) in self.rates.iter().zip(&self.residues).enumerate() {
            let k = -r / p;
            static_stiffness -= k;
            let (ex, ey) = (u[0] - p * x[2 * j], u[1] - p * x[2 * j + 1]);
            maxwell += 0.5 * k * (ex * ex + ey * ey);
        }
        self.n_rings * (0.5 * static_stiffness * (u[0] * u[0] + u[1] * u[1]) + maxwell)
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

    /// Energy balance: the work done on the rings equals the stored energy
    /// plus the dashpots' dissipation Σ (k_j/p_j) |ẇ_j|², and after a held step
    /// the energy relaxes to the static spring's ½ n k₀ u².
    #[test]
    fn stored_energy_balances_work_and_dissipation() {
        let m = OringMount { rates: vec![100.0, 3000.0], residues: vec![-1e8, -3e9], direct: 3e6, n_rings: 2.0 };
        let k: Vec<f64> = m.rates.iter().zip(&m.residues).map(|(p, r)| -r / p).collect();
        let k0 = m.direct - k.iter().sum::<f64>();
        let (dt, n) = (1e-7, 100_000);
        let (mut x, mut dx) = (vec![0.0; 4], vec![0.0; 4]);
        let (mut work, mut dissipated) = (0.0, 0.0);
        let u_of = |t: f64| [1e-4 * (2000.0 * t).sin() * (t / 2e-3).min(1.0), 5e-5 * (700.0 * t).cos() - 5e-5];
        let mut u_prev = u_of(0.0);
        for i in 0..n {
            let t = (i as f64 + 0.5) * dt;
            let u = u_of(t);
            let u_next = u_of((i + 1) as f64 * dt);
            let du = [u_next[0] - u_prev[0], u_next[1] - u_prev[1]];
            // Midpoint rule: force and dashpot rates at the midpoint of the step.
            let xm: Vec<f64> = { let mut d = vec![0.0; 4]; m.evaluate(u, [0.0; 2], &x, &mut d); x.iter().zip(&d).map(|(a, b)| a + 0.5 * dt * b).collect() };
            let f = m.evaluate(u, [0.0; 2], &xm, &mut dx).force;
            work -= f[0] * du[0] + f[1] * du[1];
            for (j, p) in m.rates.iter().enumerate() {
                let (wx, wy) = (p * dx[2 * j], p * dx[2 * j + 1]);
                dissipated += m.n_rings * k[j] / p * (wx * wx + wy * wy) * dt;
            }
            for s in 0..4 {
                x[s] += dt * dx[s];
            }
            u_prev = u_next;
        }
        let stored = m.potential_energy(u_prev, &x);
        assert!(dissipated > 0.1 * work, "the test must exercise the dashpots: {dissipated} of {work}");
        assert!(((stored + dissipated) / work - 1.0).abs() < 1e-3, "stored {stored} + dissipated {dissipated} vs work {work}");
        // Hold u: the Maxwell springs relax and only the static spring's energy stays.
        let u = u_prev;
        for _ in 0..200_000 {
            m.evaluate(u, [0.0; 2], &x, &mut dx);
            for s in 0..4 {
                x[s] += 1e-6 * dx[s];
            }
        }
        let relaxed = 0.5 * m.n_rings * k0 * (u[0] * u[0] + u[1] * u[1]);
        assert!((m.potential_energy(u, &x) / relaxed - 1.0).abs() < 1e-6, "{} vs {relaxed}", m.potential_energy(u, &x));
    }
}
