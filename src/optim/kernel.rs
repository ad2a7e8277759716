//! The Matérn-5/2 covariance with one length scale per input dimension
//! (automatic relevance determination), on inputs scaled to the unit box.
//!
//! k(r) = σ² (1 + √5 r + 5r²/3) exp(−√5 r),  r² = Σ_j (Δ_j / ℓ_j)².
//! Twice differentiable sample paths: smooth enough for drop-simulation
//! responses, not as overconfident as the squared exponential.


const SQRT_5: f64 = 2.23606797749979;

/// Kernel hyperparameters, for standardised outputs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Hyperparameters {
    /// ℓ_j per input dimension (unit-box units).
    pub length_scales: Vec<f64>,
    /// σ², the prior variance of the latent function.
    pub signal_variance: f64,
    /// σ_n², the observation noise variance (a small nugget for deterministic simulations).
    pub noise_variance: f64,
}

impl Hyperparameters {
    /// The correlation part (1 + √5 r + 5r²/3) e^{−√5 r} at scaled distance r.
    pub fn correlation(r: f64) -> f64 {
        Self::correlation_and_factor(r).0
    }

    /// r between two points.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).zip(&self.length_scales).map(|((x, y), l)| ((x - y) / l).powi(2)).sum::<f64>().sqrt()
    }

    /// k(a, b) without the noise term.
    pub fn covariance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.signal_variance * Self::correlation(self.distance(a, b))
    }

    /// −(1/r) dρ/dr = (5/3)(1 + √5 r) e^{−√5 r}: the factor of every length-scale derivative,
    /// ∂k/∂ln ℓ_j = σ² · this · (Δ_j/ℓ_j)².
    pub fn length_scale_factor(r: f64) -> f64 {
        Self::correlation_and_factor(r).1
    }

    /// Both of the above from one exponential (the likelihood gradient needs both per pair).
    pub fn correlation_and_factor(r: f64) -> (f64, f64) {
        let s = SQRT_5 * r;
        let e = (-s).exp();
        ((1.0 + s + s * s / 3.0) * e, 5.0 / 3.0 * (1.0 + s) * e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlation_is_one_at_zero_and_decays() {
        assert_eq!(Hyperparameters::correlation(0.0), 1.0);
        assert!(Hyperparameters::correlation(1.0) < 0.6 && Hyperparameters::correlation(1.0) > 0.4);
        assert!(Hyperparameters::correlation(5.0) < 1e-3);
    }

    #[test]
    fn length_scale_derivative_matches_a_finite_difference() {
        let h = |l: f64| Hyperparameters { length_scales: vec![l, 0.7], signal_variance: 1.3, noise_variance: 0.0 };
        let (a, b) = ([0.1, 0.4], [0.5, 0.2]);
        let l = 0.3;
        let eps = 1e-6;
        let numeric = (h(l * (1.0 + eps)).covariance(&a, &b) - h(l * (1.0 - eps)).covariance(&a, &b)) / (2.0 * eps);
        let r = h(l).distance(&a, &b);
        let analytic = 1.3 * Hyperparameters::length_scale_factor(r) * ((a[0] - b[0]) / l).powi(2);
        assert!((numeric - analytic).abs() < 1e-6 * analytic.abs(), "{numeric} vs {analytic}");
    }
}
