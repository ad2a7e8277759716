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

impl ShearSnCurve {
    /// Default for through-hardened bearing steel (AISI 52100, ≈ 62 HRC):
    /// σ_f' ≈ 3.0 GPa in tension, τ_f' = σ_f'/√3 (von Mises) ≈ 1.73 GPa,
    /// b = −0.09, no endurance limit. Lives in catcher are relative to this
    /// curve until it is calibrated (docs/assumptions.md).
    pub fn bearing_steel() -> Self {
        Self { coefficient_pa: 3.0e9 / 3f64.sqrt(), exponent: -0.09, endurance_limit_pa: 0.0 }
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
            return Err(format!("coefficient_pa must be > 0, got {}", self.coefficient_pa));
        }
        if !(self.exponent.is_finite() && self.exponent < 0.0) {
            return Err(format!("exponent must be < 0, got {}", self.exponent));
        }
        if !(self.endurance_limit_pa.is_finite() && self.endurance_limit_pa >= 0.0) {
            return Err(format!("endurance_limit_pa must be ≥ 0, got {}", self.endurance_limit_pa));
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
}
