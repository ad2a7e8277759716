//! Shear (torsional) S–N curve for rolling-contact fatigue (section 2.4:
//! "the mechanism of failure similar to the torsional fatigue").

use serde::{Deserialize, Serialize};

/// Basquin law on the shear stress amplitude, `τ_a = τ_f' (2N)^b`, so
/// `N = ½ (τ_a/τ_f')^(1/b)`; below the endurance limit τ_e, N = ∞.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShearSnCurve {
    /// Shear fatigue strength coefficient τ_f', Pa.
    pub coefficient_pa: f64,
    /// Basquin exponent b (negative).
    pub exponent: f64,
    /// Shear endurance limit, Pa (0: none).
    pub endurance_limit_pa: f64,
}

/// Resistance stress σ_r of AISI 52100 in fully reversed torsion, Pa, and the
/// damage-rate exponent m: Raje, Sadeghi & Rateick (2008), "A statistical
/// damage mechanics model for subsurface initiated spalling in rolling
/// contacts", ASME J. Tribol. 130, 042201, fitted to the torsion S–N data of
/// Styri (1951, Proc. ASTM 51) for through-hardened 52100 (docs/assumptions.md).
pub const AISI_52100_RESISTANCE_STRESS_PA: f64 = 6113e6;
pub const AISI_52100_DAMAGE_EXPONENT: f64 = 10.1;

impl ShearSnCurve {
    /// The published torsion curve of through-hardened bearing steel (AISI 52100):
    /// [`ShearSnCurve::from_damage_law`] with Raje et al.'s σ_r = 6113 MPa, m = 10.1,
    /// i.e. τ_f' = 2.58 GPa, b = −1/10.1, no endurance limit.
    pub fn bearing_steel() -> Self {
        Self::from_damage_law(AISI_52100_RESISTANCE_STRESS_PA, AISI_52100_DAMAGE_EXPONENT)
    }

    /// The Basquin curve equal to the continuum-damage law
    /// `dD/dN = (Δτ / (σ_r (1 − D)))^m`, whose life at a constant shear range Δτ is
    /// `N = (σ_r/Δτ)^m / (m + 1)`. With Δτ = 2τ_a this is `τ_a = τ_f' (2N)^b` for
    /// `b = −1/m` and `τ_f' = (σ_r/2) (2/(m + 1))^(1/m)`.
    pub fn from_damage_law(resistance_stress_pa: f64, m: f64) -> Self {
        Self {
            coefficient_pa: 0.5 * resistance_stress_pa * (2.0 / (m + 1.0)).powf(1.0 / m),
            exponent: -1.0 / m,
            endurance_limit_pa: 0.0,
        }
    }

    /// The same curve with another coefficient τ_f' (a calibration).
    pub fn with_coefficient(&self, coefficient_pa: f64) -> Self {
        Self { coefficient_pa, ..*self }
    }

    /// Cycles to failure at shear amplitude `amplitude` (Pa).
    pub fn cycles_to_failure(&self, amplitude: f64) -> f64 {
        if amplitude <= 0.0 || amplitude <= self.endurance_limit_pa {
            return f64::INFINITY;
        }
        0.5 * (amplitude / self.coefficient_pa).powf(1.0 / self.exponent)
    }

    /// Checks the constants, naming the one at fault.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.coefficient_pa.is_finite() && self.coefficient_pa > 0.0) {
            return Err(format!("sn_coefficient_pa must be > 0, got {}", self.coefficient_pa));
        }
        if !(self.exponent.is_finite() && self.exponent < 0.0) {
            return Err(format!("sn_exponent must be < 0, got {}", self.exponent));
        }
        if !(self.endurance_limit_pa.is_finite() && self.endurance_limit_pa >= 0.0) {
            return Err(format!("sn_endurance_limit_pa must be ≥ 0, got {}", self.endurance_limit_pa));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basquin_inverts() {
        let c = ShearSnCurve::bearing_steel();
        let n: f64 = 1e6;
        let amp = c.coefficient_pa * (2.0 * n).powf(c.exponent);
        assert!((c.cycles_to_failure(amp) / n - 1.0).abs() < 1e-10);
        assert_eq!(c.cycles_to_failure(0.0), f64::INFINITY);
        assert!(c.validate().is_ok());
        assert!(ShearSnCurve { exponent: 0.1, ..c }.validate().unwrap_err().contains("exponent"));
    }

    #[test]
    fn published_curve_equals_the_damage_law_it_comes_from() {
        // N = (σ_r/Δτ)^m/(m + 1) at Δτ = 2τ_a, by hand at two amplitudes.
        let c = ShearSnCurve::bearing_steel();
        for tau_a in [0.6e9_f64, 1.0e9] {
            let hand = (6113e6 / (2.0 * tau_a)).powf(10.1) / 11.1;
            assert!((c.cycles_to_failure(tau_a) / hand - 1.0).abs() < 1e-9, "{tau_a}");
        }
        assert!((c.coefficient_pa / 2.579e9 - 1.0).abs() < 1e-3, "{}", c.coefficient_pa);
    }
}
