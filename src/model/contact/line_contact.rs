//! Rotor–race Hertzian line contact with contact damping, eqs. (22)–(23).

use crate::model::material::Material;

/// Load–deflection exponent of a line contact (Palmgren), eq. (22).
pub const LINE_CONTACT_EXPONENT: f64 = 10.0 / 9.0;

/// Nonlinear line contact `F_N = K_l δ^(10/9) (1 + 3/2 β δ̇)`, eq. (22).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineContact {
    /// Contact coefficient K_l, N/m^(10/9).
    pub stiffness: f64,
    /// Hunt–Crossley damping factor β, s/m.
    pub damping: f64,
}

impl LineContact {
    /// Contact coefficient from contact length and the two materials, eq. (23):
    /// inverting Palmgren's `δ = 0.39 (4(1−ν1²)/E1 + 4(1−ν2²)/E2)^0.9 Q^0.9 / l^0.8`
    /// gives `K_l = l^(8/9) / (0.39^(10/9) (4(1−ν1²)/E1 + 4(1−ν2²)/E2))`.
    /// The relation is dimensionally consistent, so it holds in SI as written.
    pub fn palmgren_stiffness(length: f64, a: &Material, b: &Material) -> f64 {
        let compliance = a.line_contact_compliance() + b.line_contact_compliance();
        length.powf(8.0 / 9.0) / (0.39_f64.powf(LINE_CONTACT_EXPONENT) * compliance)
    }

    /// Normal force for penetration δ (m) and penetration rate δ̇ (m/s), N.
    /// Zero out of contact; the damped force is not allowed to pull (F_N ≥ 0),
    /// since a contact can only push.
    pub fn normal_force(&self, penetration: f64, rate: f64) -> f64 {
        if penetration <= 0.0 {
            return 0.0;
        }
        let elastic = self.stiffness * penetration.powf(LINE_CONTACT_EXPONENT);
        (elastic * (1.0 + 1.5 * self.damping * rate)).max(0.0)
    }

    /// Partial derivatives (∂F_N/∂δ, ∂F_N/∂δ̇) of [`LineContact::normal_force`], N/m and N·s/m;
    /// zero where the force is zero (apart, or the damped force would pull).
    pub fn normal_force_partials(&self, penetration: f64, rate: f64) -> (f64, f64) {
        if penetration <= 0.0 {
            return (0.0, 0.0);
        }
        let factor = 1.0 + 1.5 * self.damping * rate;
        if factor <= 0.0 {
            return (0.0, 0.0);
        }
        let elastic = self.stiffness * penetration.powf(LINE_CONTACT_EXPONENT);
        (LINE_CONTACT_EXPONENT * elastic / penetration * factor, 1.5 * self.damping * elastic)
    }

    /// Elastic energy stored at penetration δ: ∫ K_l δ^(10/9) dδ = (9/19) K_l δ^(19/9), J.
    pub fn potential_energy(&self, penetration: f64) -> f64 {
        if penetration <= 0.0 {
            return 0.0;
        }
        9.0 / 19.0 * self.stiffness * penetration.powf(19.0 / 9.0)
    }

    /// Tangent stiffness dF/dδ at penetration δ (undamped), N/m.
    pub fn tangent_stiffness(&self, penetration: f64) -> f64 {
        if penetration <= 0.0 {
            return 0.0;
        }
        LINE_CONTACT_EXPONENT * self.stiffness * penetration.powf(1.0 / 9.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steel_on_steel_matches_palmgren_constant() {
        // Palmgren for steel: Q = 8.06e4 l^(8/9) δ^(10/9) in N and mm (Harris, Rolling Bearing Analysis).
        let steel = Material { youngs_modulus: 2.075e11, poisson_ratio: 0.3, density: 7850.0 };
        let k_si = LineContact::palmgren_stiffness(0.022, &steel, &steel);
        let contact = LineContact { stiffness: k_si, damping: 0.0 };
        let q_si = contact.normal_force(10e-6, 0.0);
        let q_mm = 8.06e4 * 22.0_f64.powf(8.0 / 9.0) * 0.010_f64.powf(10.0 / 9.0);
        assert!((q_si / q_mm - 1.0).abs() < 0.01, "{q_si} vs {q_mm}");
    }

    #[test]
    fn force_is_push_only_and_energy_is_its_integral() {
        let c = LineContact { stiffness: 2.7e9, damping: 0.5 };
        assert_eq!(c.normal_force(-1e-6, 0.0), 0.0);
        assert_eq!(c.normal_force(1e-6, -10.0), 0.0);
        // Midpoint-rule integral of the force equals the stored energy.
        let (d, n) = (20e-6, 20_000);
        let h = d / n as f64;
        let work: f64 = (0..n).map(|i| c.normal_force((i as f64 + 0.5) * h, 0.0) * h).sum();
        assert!((work / c.potential_energy(d) - 1.0).abs() < 1e-6);
        let dk = (c.normal_force(5e-6 + 1e-10, 0.0) - c.normal_force(5e-6 - 1e-10, 0.0)) / 2e-10;
        assert!((dk / c.tangent_stiffness(5e-6) - 1.0).abs() < 1e-5);
    }
}
