//! The standard normal density and distribution in logarithmic forms that
//! stay finite far in the tails, as the acquisition functions need them.
//!
//! Expected improvement underflows to zero (and its logarithm to −∞) a few
//! standard deviations from the incumbent, where the acquisition optimiser
//! still needs a slope to follow; these forms follow Ament et al. (2023,
//! "Unexpected improvements to expected improvement") in spirit.

use std::f64::consts::{PI, SQRT_2};

/// ln φ(z).
pub fn ln_pdf(z: f64) -> f64 {
    -0.5 * z * z - 0.5 * (2.0 * PI).ln()
}

/// Φ(z) through erfc, accurate in the lower tail.
pub fn cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / SQRT_2)
}

/// Below this, erfc is replaced by its asymptotic series (erfc underflows near −37).
const TAIL: f64 = -25.0;

/// ln Φ(z), finite for every finite z.
pub fn ln_cdf(z: f64) -> f64 {
    if z >= TAIL {
        return cdf(z).ln();
    }
    // Φ(z) = φ(z)/|z| · (1 − 1/z² + 3/z⁴ − 15/z⁶ + …), z → −∞.
    let w = 1.0 / (z * z);
    ln_pdf(z) - (-z).ln() + (1.0 - w + 3.0 * w * w - 15.0 * w * w * w).ln()
}

/// ln h(z) with h(z) = φ(z) + z Φ(z): EI = σ h((best − μ)/σ) for minimisation.
pub fn ln_h(z: f64) -> f64 {
    if z > -1.0 {
        return (pdf(z) + z * cdf(z)).ln();
    }
    if z >= TAIL {
        // h = φ (1 + z Φ/φ); the bracket loses only ~2 log10(|z|) digits.
        let mills = cdf(z) / pdf(z);
        return ln_pdf(z) + (z * mills).ln_1p();
    }
    // 1 + z Φ/φ = 1/z² − 3/z⁴ + 15/z⁶ − 105/z⁸ + 945/z¹⁰ − …
    let w = 1.0 / (z * z);
    let series = w * (1.0 - w * (3.0 - w * (15.0 - w * (105.0 - 945.0 * w))));
    ln_pdf(z) + series.ln()
}

fn pdf(z: f64) -> f64 {
    ln_pdf(z).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdf_matches_known_values() {
        assert!((cdf(0.0) - 0.5).abs() < 1e-15);
        assert!((cdf(1.959963984540054) - 0.975).abs() < 1e-12);
        assert!((cdf(-3.0) - 1.349898031630094e-3).abs() < 1e-15);
    }

    #[test]
    fn logarithmic_forms_are_continuous_across_their_branches() {
        for &z in &[-1.0, TAIL] {
            let (a, b) = (ln_h(z - 1e-9), ln_h(z + 1e-9));
            assert!((a - b).abs() < 1e-6 * a.abs().max(1.0), "ln_h jumps at {z}: {a} vs {b}");
            let (a, b) = (ln_cdf(z - 1e-9), ln_cdf(z + 1e-9));
            assert!((a - b).abs() < 1e-6 * a.abs().max(1.0), "ln_cdf jumps at {z}: {a} vs {b}");
        }
    }

    #[test]
    fn ln_h_is_finite_and_increasing_far_in_the_tail() {
        let mut last = f64::NEG_INFINITY;
        for i in 0..400 {
            let z = -200.0 + i as f64;
            let v = ln_h(z);
            assert!(v.is_finite() && v > last, "ln_h({z}) = {v}");
            last = v;
        }
        // Direct value where nothing cancels: h(2) = φ(2) + 2Φ(2).
        assert!((ln_h(2.0) - (0.05399096651318806 + 2.0 * 0.9772498680518208f64).ln()).abs() < 1e-12);
        // Tail against the direct formula where both still work (z = −5).
        let direct = (pdf(-5.0) - 5.0 * cdf(-5.0)).ln();
        assert!((ln_h(-5.0) - direct).abs() < 1e-9);
    }
}
