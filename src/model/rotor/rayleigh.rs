//! Proportional (Rayleigh) damping of the shaft, eqs. (86)–(87).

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
}
